// Scoring of a transparency trial: the metrics of evaluation.md, Welch's test.

#include <s4c/scenarios/experiments.h>

#include <s4c/scenarios/config.h>
#include <s4c/scenarios/scenario_fields.h>
#include <s4c/controller/io/yaml_fields.h>
#include <s4c/sim/offscreen_renderer.h>

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>

namespace s4c::scenarios {

JointVector Nrmse(const Eigen::Ref<const Eigen::MatrixXd>& x, const Eigen::Ref<const Eigen::MatrixXd>& ref,
                  size_t from) {
  const int n = static_cast<int>(ref.cols());
  const size_t rows = static_cast<size_t>(ref.rows());
  JointVector out(n);
  for (int j = 0; j < n; ++j) {
    double se = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
    size_t count = 0;
    for (size_t k = from; k < rows; ++k, ++count) {
      const Eigen::Index r = static_cast<Eigen::Index>(k);
      se += (x(r, j) - ref(r, j)) * (x(r, j) - ref(r, j));
      lo = std::min(lo, ref(r, j));
      hi = std::max(hi, ref(r, j));
    }
    out(j) = hi - lo > 1e-9 && count ? 100.0 * std::sqrt(se / count) / (hi - lo) : std::nan("");
  }
  return out;
}

TrialMetrics Score(const ExperimentConfig& config, const TrialLog& trial) {
  TrialMetrics m;
  const Log& L = trial.log;
  const Eigen::MatrixXd q_l = L.Values("q_l"), q_f = L.Values("q_f"), dq_l = L.Values("dq_l"), dq_f = L.Values("dq_f"),
                        tau_h_hat = L.Values("tau_h_hat"), tau_e_hat = L.Values("tau_e_hat"),
                        tau_h_true = L.Values("tau_h_true"), tau_e_true = L.Values("tau_e_true");
  const Eigen::VectorXd scale = L.Values("scale").col(0);
  const size_t n = L.rows();
  const size_t from = std::min(n, static_cast<size_t>(std::lround(config.analysis_start / 0.002)));
  m.faults = trial.faults;
  m.fault_description = trial.fault_description;
  m.estimation_nrmse_leader = Nrmse(tau_h_hat, tau_h_true, from);
  m.estimation_nrmse_follower = Nrmse(tau_e_hat, tau_e_true, from);
  auto rms = [&](auto&& value, size_t begin, int j) {
    double s = 0;
    for (size_t k = begin; k < n; ++k) s += value(static_cast<Eigen::Index>(k), j) * value(static_cast<Eigen::Index>(k), j);
    return std::sqrt(s / std::max<size_t>(1, n - begin));
  };
  const int dof = static_cast<int>(q_l.cols());
  double energy = 0;
  for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(n); ++k) {
    energy += 0.002 * (tau_h_true.row(k).dot(dq_l.row(k)) - tau_e_true.row(k).dot(dq_f.row(k)));
    m.min_energy = std::min(m.min_energy, energy);
    const double e = (q_l.row(k) - q_f.row(k)).cwiseAbs().maxCoeff();
    m.max_position_error = std::isfinite(e) ? std::max(m.max_position_error, e) : 1e9;
  }
  if (config.kind == ExperimentKind::kFreeMotion) {
    m.tracking_nrmse = Nrmse(q_f, q_l, from);
    m.leader_impedance.resize(dof);
    for (int j = 0; j < dof; ++j) {
      const double torque = rms([&](Eigen::Index k, int i) { return tau_h_hat(k, i); }, from, j);
      const double motion = rms([&](Eigen::Index k, int i) { return q_l(k, i) - q_l(0, i); }, from, j);
      m.leader_impedance(j) = motion > 0 ? torque / motion : std::nan("");
    }
  } else {
    m.force_tracking_nrmse = Nrmse(tau_e_hat, tau_h_hat, from);
    const size_t steady = static_cast<size_t>(config.steady_start * n);
    m.z11.resize(dof);
    for (int j = 0; j < dof; ++j) {
      const double torque = rms([&](Eigen::Index k, int i) { return tau_h_hat(k, i); }, steady, j);
      const double error = rms([&](Eigen::Index k, int i) { return q_l(k, i) - q_f(k, i); }, steady, j);
      m.z11(j) = error > 0 ? torque / error : std::nan("");
    }
    double s = 0;
    for (size_t k = steady; k < n; ++k) s += scale(static_cast<Eigen::Index>(k));
    m.scale_mean_newton = s / std::max<size_t>(1, n - steady);
  }
  return m;
}

namespace {

// Regularized incomplete beta I_x(a, b) by its continued fraction (Lentz).
double BetaContinuedFraction(double a, double b, double x) {
  const double tiny = 1e-300;
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::fabs(d) < tiny) d = tiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 300; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((a + m2 - 1) * (a + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1));
    d = 1.0 + aa * d;
    if (std::fabs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) < 1e-14) break;
  }
  return h;
}

double IncompleteBeta(double a, double b, double x) {
  if (x <= 0) return 0.0;
  if (x >= 1) return 1.0;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1) / (a + b + 2)) return front * BetaContinuedFraction(a, b, x) / a;
  return 1.0 - front * BetaContinuedFraction(b, a, 1 - x) / b;
}

}  // namespace

double WelchP(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() < 2 || b.size() < 2) return 1.0;
  auto stats = [](const std::vector<double>& v, double* mean, double* var) {
    double s = 0;
    for (double x : v) s += x;
    *mean = s / v.size();
    double s2 = 0;
    for (double x : v) s2 += (x - *mean) * (x - *mean);
    *var = s2 / (v.size() - 1);
  };
  double ma, va, mb, vb;
  stats(a, &ma, &va);
  stats(b, &mb, &vb);
  const double sa = va / a.size(), sb = vb / b.size();
  if (sa + sb <= 0) return ma == mb ? 1.0 : 0.0;
  const double t = (ma - mb) / std::sqrt(sa + sb);
  const double nu = (sa + sb) * (sa + sb) / (sa * sa / (a.size() - 1) + sb * sb / (b.size() - 1));
  return IncompleteBeta(nu / 2, 0.5, nu / (nu + t * t));
}

}  // namespace s4c::scenarios

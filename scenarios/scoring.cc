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

JointVector Nrmse(const std::vector<JointVector>& x, const std::vector<JointVector>& ref, size_t from) {
  const int n = ref.empty() ? 0 : static_cast<int>(ref[0].size());
  JointVector out(n);
  for (int j = 0; j < n; ++j) {
    double se = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
    size_t count = 0;
    for (size_t k = from; k < ref.size(); ++k, ++count) {
      se += (x[k](j) - ref[k](j)) * (x[k](j) - ref[k](j));
      lo = std::min(lo, ref[k](j));
      hi = std::max(hi, ref[k](j));
    }
    out(j) = hi - lo > 1e-9 && count ? 100.0 * std::sqrt(se / count) / (hi - lo) : std::nan("");
  }
  return out;
}

TrialMetrics Score(const ExperimentConfig& config, const TrialLog& log) {
  TrialMetrics m;
  const size_t n = log.t.size();
  const size_t from = std::min(n, static_cast<size_t>(std::lround(config.analysis_start / 0.002)));
  m.faults = log.faults;
  if (log.fault_cycle >= 0) {
    // The last records before the fault: how the arms moved apart.
    std::ostringstream d;
    d << log.fault_description << "; last records (t, q_l - q_f per joint):";
    for (long k = std::max(0L, log.fault_cycle - 4); k <= log.fault_cycle; ++k) {
      d << " [" << log.t[k];
      for (int j = 0; j < 4; ++j) d << " " << log.q_l[k](j) - log.q_f[k](j);
      d << "]";
    }
    m.fault_description = d.str();
  }
  m.estimation_nrmse_leader = Nrmse(log.tau_h_hat, log.tau_h_true, from);
  m.estimation_nrmse_follower = Nrmse(log.tau_e_hat, log.tau_e_true, from);
  auto rms = [&](auto&& value, size_t begin, int j) {
    double s = 0;
    for (size_t k = begin; k < n; ++k) s += value(k, j) * value(k, j);
    return std::sqrt(s / std::max<size_t>(1, n - begin));
  };
  const int dof = 4;
  double energy = 0;
  for (size_t k = 0; k < n; ++k) {
    energy += 0.002 * (log.tau_h_true[k].dot(log.dq_l[k]) - log.tau_e_true[k].dot(log.dq_f[k]));
    m.min_energy = std::min(m.min_energy, energy);
    const double e = (log.q_l[k] - log.q_f[k]).cwiseAbs().maxCoeff();
    m.max_position_error = std::isfinite(e) ? std::max(m.max_position_error, e) : 1e9;
  }
  if (config.kind == ExperimentKind::kFreeMotion) {
    m.tracking_nrmse = Nrmse(log.q_f, log.q_l, from);
    m.leader_impedance.resize(dof);
    for (int j = 0; j < dof; ++j) {
      const double torque = rms([&](size_t k, int i) { return log.tau_h_hat[k](i); }, from, j);
      const double motion = rms([&](size_t k, int i) { return log.q_l[k](i) - log.q_l[0](i); }, from, j);
      m.leader_impedance(j) = motion > 0 ? torque / motion : std::nan("");
    }
  } else {
    m.force_tracking_nrmse = Nrmse(log.tau_e_hat, log.tau_h_hat, from);
    const size_t steady = static_cast<size_t>(config.steady_start * n);
    m.z11.resize(dof);
    for (int j = 0; j < dof; ++j) {
      const double torque = rms([&](size_t k, int i) { return log.tau_h_hat[k](i); }, steady, j);
      const double error = rms([&](size_t k, int i) { return log.q_l[k](i) - log.q_f[k](i); }, steady, j);
      m.z11(j) = error > 0 ? torque / error : std::nan("");
    }
    double s = 0;
    for (size_t k = steady; k < n; ++k) s += log.scale_newton[k];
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

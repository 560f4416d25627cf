// Scoring: the primitives of scoring.h, and the metrics of a transparency trial built from them.

#include <s4c/scenarios/scoring.h>

#include <s4c/scenarios/experiments.h>

#include <boost/math/distributions/students_t.hpp>

#include <cmath>
#include <limits>
#include <sstream>

namespace s4c::scenarios {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// a / b per entry, NaN where b is zero or NaN.
Eigen::VectorXd Ratio(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  Eigen::VectorXd r(a.size());
  for (Eigen::Index j = 0; j < a.size(); ++j) r(j) = b(j) > 0 ? a(j) / b(j) : kNaN;
  return r;
}

std::vector<double> Finite(const std::vector<double>& values) {
  std::vector<double> v;
  for (double x : values)
    if (std::isfinite(x)) v.push_back(x);
  return v;
}

}  // namespace

Eigen::VectorXd Rms(const Columns& x) {
  if (x.rows() == 0) return Eigen::VectorXd::Constant(x.cols(), kNaN);
  return (x.colwise().squaredNorm().transpose() / static_cast<double>(x.rows())).cwiseSqrt();
}

Eigen::VectorXd Nrmse(const Columns& x, const Columns& ref) {
  Eigen::VectorXd out = Eigen::VectorXd::Constant(ref.cols(), kNaN);
  if (ref.rows() == 0) return out;
  const Eigen::VectorXd rmse = Rms(x - ref);
  for (Eigen::Index j = 0; j < ref.cols(); ++j) {
    const double range = ref.col(j).maxCoeff() - ref.col(j).minCoeff();
    if (range > kFlatRange) out(j) = 100.0 * rmse(j) / range;
  }
  return out;
}

Eigen::MatrixXd SelectRows(const Columns& x, const std::vector<char>& mask) {
  Eigen::Index n = 0;
  for (Eigen::Index k = 0; k < x.rows(); ++k) n += mask[k] != 0;
  Eigen::MatrixXd out(n, x.cols());
  for (Eigen::Index k = 0, i = 0; k < x.rows(); ++k)
    if (mask[k]) out.row(i++) = x.row(k);
  return out;
}

Eigen::VectorXd LeaderImpedance(const Columns& tau_h_hat, const Columns& q_l, const Eigen::Ref<const Eigen::VectorXd>& q_l0) {
  return Ratio(Rms(tau_h_hat), Rms(q_l.rowwise() - q_l0.transpose()));
}

Eigen::VectorXd Z11(const Columns& tau_h_hat, const Columns& q_l, const Columns& q_f) {
  return Ratio(Rms(tau_h_hat), Rms(q_l - q_f));
}

MeanStd Summarize(const std::vector<double>& values) {
  const std::vector<double> v = Finite(values);
  MeanStd s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) {
    s.mean = s.std = kNaN;
    return s;
  }
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / v.size();
  if (v.size() < 2) {
    s.std = kNaN;
    return s;
  }
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(ss / (v.size() - 1));
  return s;
}

double WelchP(const std::vector<double>& a_values, const std::vector<double>& b_values) {
  const MeanStd a = Summarize(a_values), b = Summarize(b_values);
  if (a.n < 2 || b.n < 2) return kNaN;
  const double sa = a.std * a.std / a.n, sb = b.std * b.std / b.n;  // squared standard errors
  if (sa + sb <= 0) return a.mean == b.mean ? 1.0 : 0.0;
  const double t = (a.mean - b.mean) / std::sqrt(sa + sb);
  const double nu = (sa + sb) * (sa + sb) / (sa * sa / (a.n - 1) + sb * sb / (b.n - 1));
  const boost::math::students_t student(nu);
  return 2.0 * boost::math::cdf(boost::math::complement(student, std::fabs(t)));
}

namespace {

// Rows [from, end) of a log's channel as samples x joints.
Eigen::MatrixXd Stack(const std::vector<JointVector>& rows, size_t from) {
  const Eigen::Index cols = rows.empty() ? 0 : rows[0].size();
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size() - std::min(from, rows.size())), cols);
  for (size_t k = from; k < rows.size(); ++k) m.row(static_cast<Eigen::Index>(k - from)) = rows[k].transpose();
  return m;
}

}  // namespace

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
      for (int j = 0; j < log.q_l[k].size(); ++j) d << " " << log.q_l[k](j) - log.q_f[k](j);
      d << "]";
    }
    m.fault_description = d.str();
  }
  m.estimation_nrmse_leader = EstimationNrmse(Stack(log.tau_h_hat, from), Stack(log.tau_h_true, from));
  m.estimation_nrmse_follower = EstimationNrmse(Stack(log.tau_e_hat, from), Stack(log.tau_e_true, from));
  double energy = 0;
  for (size_t k = 0; k < n; ++k) {
    energy += 0.002 * (log.tau_h_true[k].dot(log.dq_l[k]) - log.tau_e_true[k].dot(log.dq_f[k]));
    m.min_energy = std::min(m.min_energy, energy);
    const double e = (log.q_l[k] - log.q_f[k]).cwiseAbs().maxCoeff();
    m.max_position_error = std::isfinite(e) ? std::max(m.max_position_error, e) : 1e9;
  }
  if (config.kind == ExperimentKind::kFreeMotion) {
    const Eigen::MatrixXd q_l = Stack(log.q_l, from);
    m.tracking_nrmse = TrackingNrmse(Stack(log.q_f, from), q_l);
    if (n > 0) m.leader_impedance = LeaderImpedance(Stack(log.tau_h_hat, from), q_l, log.q_l[0]);
  } else {
    m.force_tracking_nrmse = ForceTrackingNrmse(Stack(log.tau_e_hat, from), Stack(log.tau_h_hat, from));
    const size_t steady = static_cast<size_t>(config.steady_start * n);
    m.z11 = Z11(Stack(log.tau_h_hat, steady), Stack(log.q_l, steady), Stack(log.q_f, steady));
    double s = 0;
    for (size_t k = steady; k < n; ++k) s += log.scale_newton[k];
    m.scale_mean_newton = s / std::max<size_t>(1, n - steady);
  }
  return m;
}

bool Passive(const TrialMetrics& m) { return m.min_energy > -kPassivityTolerance; }

}  // namespace s4c::scenarios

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

Eigen::VectorXd MeanNormalizedRmse(const Columns& x, const Columns& ref, const Columns& norm) {
  Eigen::VectorXd out = Eigen::VectorXd::Constant(ref.cols(), kNaN);
  if (ref.rows() == 0 || norm.rows() == 0) return out;
  const Eigen::VectorXd rmse = Rms(x - ref);
  const Eigen::VectorXd mean = norm.colwise().mean().transpose();
  for (Eigen::Index j = 0; j < ref.cols(); ++j)
    if (std::fabs(mean(j)) > kFlatRange) out(j) = 100.0 * rmse(j) / std::fabs(mean(j));
  return out;
}

Eigen::MatrixXd RcLowPass(const Columns& x, double hz, double dt) {
  Eigen::MatrixXd y(x.rows(), x.cols());
  if (x.rows() == 0) return y;
  const double rc = 1.0 / (2 * M_PI * hz), a = dt / (rc + dt);
  y.row(0) = x.row(0);
  for (Eigen::Index k = 1; k < x.rows(); ++k) y.row(k) = y.row(k - 1) + a * (x.row(k) - y.row(k - 1));
  return y;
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

SaturationTime Saturation(const Columns& flags, double dt) {
  // Counted, not summed in seconds: a trial saturated throughout is a fraction of exactly 1.
  Eigen::VectorXd cycles = Eigen::VectorXd::Zero(flags.cols());
  for (Eigen::Index k = 0; k < flags.rows(); ++k)
    for (Eigen::Index j = 0; j < flags.cols(); ++j)
      if (flags(k, j) > 0.5) cycles(j) += 1;
  SaturationTime s;
  s.seconds = dt * cycles;
  s.fraction = flags.rows() > 0 ? Eigen::VectorXd(cycles / static_cast<double>(flags.rows()))
                                : Eigen::VectorXd(Eigen::VectorXd::Zero(flags.cols()));
  return s;
}

ChannelEnergy ScoreChannelEnergy(const Log& L) {
  ChannelEnergy e;
  const std::size_t n = L.rows();
  if (n == 0 || L.Find("ein_l") < 0) return e;
  const char* const names[2][4] = {{"ein_l", "eout_l", "w_l", "pcd_l"}, {"ein_f", "eout_f", "w_f", "pcd_f"}};
  double lowest = 0, observed[2] = {0, 0}, previous[2] = {0, 0};
  Eigen::Index damped[2] = {0, 0};
  // Chunk by chunk, so that a spilled log's scoring holds one chunk of these channels.
  for (std::size_t begin = 0; begin < n; begin += Log::kDefaultChunkRows) {
    const auto rows = [&](const char* name) { return L.Values(L.Index(name), begin, Log::kDefaultChunkRows); };
    Eigen::MatrixXd in[2], out[2], w[2], pcd[2];
    for (int side = 0; side < 2; ++side) {
      in[side] = rows(names[side][0]), out[side] = rows(names[side][1]);
      w[side] = rows(names[side][2]), pcd[side] = rows(names[side][3]);
    }
    if (!in[0].allFinite() || !in[1].allFinite()) return ChannelEnergy{};  // a controller without an observer
    lowest = std::min(lowest, (in[0] + in[1] - out[0] - out[1]).rowwise().sum().minCoeff());
    for (int side = 0; side < 2; ++side) {
      observed[side] = std::min(observed[side], w[side].minCoeff());
      const Eigen::VectorXd total = pcd[side].rowwise().sum();
      for (Eigen::Index k = 0; k < total.size(); ++k) {
        damped[side] += total(k) > previous[side];
        previous[side] = total(k);
      }
    }
  }
  e.min_energy = lowest;
  for (int side = 0; side < 2; ++side) {
    e.observed_min[side] = observed[side];
    e.dissipated[side] = previous[side];
    e.damping_fraction[side] = static_cast<double>(damped[side]) / static_cast<double>(n);
  }
  return e;
}

TrialMetrics Score(const ExperimentConfig& config, const TrialLog& trial) {
  TrialMetrics m;
  const Log& L = trial.log;
  const Eigen::MatrixXd q_l = L.Values("q_l"), q_f = L.Values("q_f"), dq_l = L.Values("dq_l"), dq_f = L.Values("dq_f"),
                        tau_h_hat = L.Values("tau_h_hat"), tau_e_hat = L.Values("tau_e_hat"),
                        tau_h_true = L.Values("tau_h_true"), tau_e_true = L.Values("tau_e_true");
  const Eigen::VectorXd scale = L.Values("scale").col(0);
  const Eigen::Index n = static_cast<Eigen::Index>(L.rows());
  const Eigen::Index from = std::min<Eigen::Index>(n, std::lround(config.analysis_start / 0.002));
  auto after = [](const Eigen::MatrixXd& x, Eigen::Index begin) { return x.bottomRows(x.rows() - begin); };
  m.faults = trial.faults;
  m.fault_description = trial.fault_description;  // the run loop's first fault, with the records before it
  m.saturation[0] = Saturation(L.Values("sat_l"), 0.002);
  m.saturation[1] = Saturation(L.Values("sat_f"), 0.002);
  m.estimation_nrmse_leader = EstimationNrmse(after(tau_h_hat, from), after(tau_h_true, from));
  m.estimation_nrmse_follower = EstimationNrmse(after(tau_e_hat, from), after(tau_e_true, from));
  double energy = 0;
  for (Eigen::Index k = 0; k < n; ++k) {
    energy += 0.002 * (tau_h_true.row(k).dot(dq_l.row(k)) - tau_e_true.row(k).dot(dq_f.row(k)));
    m.min_energy = std::min(m.min_energy, energy);
    const double e = (q_l.row(k) - q_f.row(k)).cwiseAbs().maxCoeff();
    m.max_position_error = std::isfinite(e) ? std::max(m.max_position_error, e) : 1e9;
  }
  const ChannelEnergy channel = ScoreChannelEnergy(L);
  m.channel_min_energy = channel.min_energy;
  for (int side = 0; side < 2; ++side) {
    m.observed_min[side] = channel.observed_min[side];
    m.dissipated[side] = channel.dissipated[side];
    m.damping_fraction[side] = channel.damping_fraction[side];
  }
  // The group's formulas (TrialMetrics) over the whole log. RMS(ext_L) = RMS(tau_h_hat), and
  // RMSE(ext_L + ext_F) = RMSE(tau_e_hat - tau_h_hat): only the normalizer's sign differs, which
  // MeanNormalizedRmse drops.
  if (config.kind == ExperimentKind::kFreeMotion) {
    m.tracking_nrmse = TrackingNrmse(after(q_f, from), after(q_l, from));
    if (n > 0) m.leader_impedance = LeaderImpedance(after(tau_h_hat, from), after(q_l, from), q_l.row(0).transpose());
    m.group_tracking_nrmse = Nrmse(q_l, q_f);  // RMSE(q_f - q_l) / range(q_f)
    if (n > 0) m.group_leader_impedance = LeaderImpedance(tau_h_hat, q_l, q_l.row(0).transpose());
  } else {
    const Eigen::MatrixXd ext_l = -tau_h_hat;
    m.group_force_tracking_nrmse = MeanNormalizedRmse(tau_e_hat, tau_h_hat, ext_l);
    m.group_z11 = Z11(tau_h_hat, q_l, q_f);
    const Eigen::MatrixXd lp_h = RcLowPass(tau_h_hat, 5.0, 0.002), lp_e = RcLowPass(tau_e_hat, 5.0, 0.002);
    m.group_estimation_nrmse_leader = MeanNormalizedRmse(tau_h_true, lp_h, lp_h);
    m.group_estimation_nrmse_follower = MeanNormalizedRmse(tau_e_true, lp_e, lp_e);
    if (n > 0) {
      m.scale_start_newton = scale(std::min<Eigen::Index>(from, n - 1));
      m.scale_end_newton = scale(n - 1);
    }
    m.force_tracking_nrmse = ForceTrackingNrmse(after(tau_e_hat, from), after(tau_h_hat, from));
    const Eigen::Index steady = static_cast<Eigen::Index>(config.steady_start * n);
    m.z11 = Z11(after(tau_h_hat, steady), after(q_l, steady), after(q_f, steady));
    double s = 0;
    for (Eigen::Index k = steady; k < n; ++k) s += scale(k);
    m.scale_mean_newton = s / std::max<Eigen::Index>(1, n - steady);
  }
  return m;
}

bool Passive(const TrialMetrics& m) { return m.faults == 0 && m.min_energy > -kPassivityTolerance; }

}  // namespace s4c::scenarios

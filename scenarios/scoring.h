#pragma once
// Scoring primitives: the metric definitions of the transparency evaluation, written once over
// plain column data (rows: samples of one 2 ms cycle each; columns: joints), and the statistics
// the reports use. Eigen only, so that any log that can hand out its channels as columns can be
// scored. Configure time (they allocate); not for the real-time step.
//
// Edge cases, defined here and nowhere else:
//  - NRMSE over a flat reference (max - min <= kFlatRange) or over no samples: NaN (undefined;
//    a metric normalized by a range that does not exist says nothing).
//  - RMS of no samples: NaN. A ratio of RMS values (leader impedance, Z11) whose denominator is
//    zero or NaN: NaN.
//  - Summarize: non-finite values (trials whose metric is undefined) are left out; the mean of
//    no values is NaN; the standard deviation is the sample one (n - 1) and NaN for fewer than
//    two values.
//  - WelchP: non-finite values are left out; fewer than two values in either sample gives NaN
//    (no test can be made, and "no p-value" must never read as "no difference"); two samples
//    without spread give 1 when their means are equal and 0 otherwise.

#include <Eigen/Core>

#include <vector>

namespace s4c::scenarios {

/// Samples x joints, any storage order (a row-major map is copied into a temporary).
using Columns = Eigen::Ref<const Eigen::MatrixXd>;

/// A reference whose range is at most this is flat (same unit as the data).
constexpr double kFlatRange = 1e-9;
/// The significance level of the paper's tests.
constexpr double kSignificance = 0.05;
/// A teleoperator is passive while the energy it has absorbed stays above -kPassivityTolerance [J].
constexpr double kPassivityTolerance = 0.05;

/// A joint whose torque the supervisor clamped at its limit for more than this fraction of a
/// trial gets a line in the trial's report (a run pinned at its torque limit is not the law
/// being evaluated; 1 % of an 8 s trial is 0.16 s, past a transient's few cycles).
constexpr double kSaturationReportFraction = 0.01;

/// How long each joint's torque was saturated (the supervisor's kLimit), from a log's 0/1
/// flags, one row per cycle of `dt` [s]. Unset (NaN) rows count as not saturated.
struct SaturationTime {
  Eigen::VectorXd fraction;  ///< of the rows, 0..1 (0 without rows)
  Eigen::VectorXd seconds;   ///< saturated rows x dt [s]
};
SaturationTime Saturation(const Columns& flags, double dt);

/// RMS per column: sqrt(mean over rows of x^2). NaN per column without rows.
Eigen::VectorXd Rms(const Columns& x);

/// NRMSE(x, ref) per column = RMS(x - ref) / (max(ref) - min(ref)) x 100 [%]; NaN where ref is
/// flat or there are no rows. x and ref have the same shape.
Eigen::VectorXd Nrmse(const Columns& x, const Columns& ref);

/// Rows of `x` where `mask` is non-zero (mask has one entry per row).
Eigen::MatrixXd SelectRows(const Columns& x, const std::vector<char>& mask);

/// Position tracking NRMSE(q_f, q_l) [%]. Ideal 0.
inline Eigen::VectorXd TrackingNrmse(const Columns& q_f, const Columns& q_l) { return Nrmse(q_f, q_l); }

/// Force tracking NRMSE(tau_e_hat, tau_h_hat) [%], signs such that a transparent system gives
/// equality. Ideal 0.
inline Eigen::VectorXd ForceTrackingNrmse(const Columns& tau_e_hat, const Columns& tau_h_hat) {
  return Nrmse(tau_e_hat, tau_h_hat);
}

/// External-torque estimation error NRMSE(tau_ext_hat, tau_ext_true) [%].
inline Eigen::VectorXd EstimationNrmse(const Columns& estimate, const Columns& truth) { return Nrmse(estimate, truth); }

/// Leader impedance RMS(tau_h_hat) / RMS(q_l - q_l0) [N m / rad] over the rows given, q_l0 the
/// leader's position at the start of the trial. Ideal 0.
Eigen::VectorXd LeaderImpedance(const Columns& tau_h_hat, const Columns& q_l, const Eigen::Ref<const Eigen::VectorXd>& q_l0);

/// Maximum transmittable impedance Z11 = RMS(tau_h_hat) / RMS(q_l - q_f) [N m / rad]. Ideal infinity.
Eigen::VectorXd Z11(const Columns& tau_h_hat, const Columns& q_l, const Columns& q_f);

/// RMSE(x - ref) / |mean(norm)| x 100 per column [%]: the paper's group's mean-normalized error.
/// NaN where |mean(norm)| <= kFlatRange or there are no rows. The absolute value keeps an error
/// positive where the normalizing estimate is negative on average (the leader's raw estimate is
/// minus the weight's torque).
Eigen::VectorXd MeanNormalizedRmse(const Columns& x, const Columns& ref, const Columns& norm);

/// A first-order RC low-pass of cut-off `hz` [Hz] run over the rows sampled every `dt` [s]:
/// y[k] = y[k-1] + dt / (RC + dt) (x[k] - y[k-1]), RC = 1 / (2 pi hz), y[0] = x[0] (the
/// discrete RC filter; the group's scripts low-pass the estimates at 5 Hz before Table III).
Eigen::MatrixXd RcLowPass(const Columns& x, double hz, double dt);

/// Mean and sample standard deviation of the finite values.
struct MeanStd {
  double mean = 0;
  double std = 0;
  int n = 0;  ///< finite values summarized
};
MeanStd Summarize(const std::vector<double>& values);

/// Welch's unequal-variance t-test: the two-sided p-value, from Student's t distribution
/// (Boost.Math) with the Welch-Satterthwaite degrees of freedom.
double WelchP(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace s4c::scenarios

#pragma once
// Excitation trajectories for identification: finite Fourier series (eq. 20),
//   q_i(t) = q0_i + sum_l [ a_il / (w_f l) sin(w_f l t) - b_il / (w_f l) cos(w_f l t) ],
// periodic with period 2 pi / w_f. Choosing a_i1 = -sum_{l>1} a_il and b_i1 = -sum_{l>1} l b_il
// makes dq(0) = ddq(0) = 0, so the trajectory starts and ends (after whole periods) at rest.
// The coefficients are optimized with NLopt (COBYLA, derivative-free with inequality
// constraints) to minimize the condition number of the stacked base regressor, subject to
// joint position, velocity and acceleration limits. Configure time.

#include "controller/ident/base_parameters.h"

#include <Eigen/Core>

#include <functional>

namespace s4c {

struct FourierTrajectory {
  double w_f = 0.1 * M_PI;  ///< fundamental frequency [rad/s]
  JointVector q0;           ///< offsets [rad]
  Eigen::MatrixXd a, b;     ///< dof x harmonics coefficients [rad/s]

  int dof() const noexcept { return static_cast<int>(q0.size()); }
  int harmonics() const noexcept { return static_cast<int>(a.cols()); }
  double period() const noexcept { return 2 * M_PI / w_f; }
  /// Position, velocity and acceleration at time t. Real-time safe.
  void Evaluate(double t, JointVector* q, JointVector* dq, JointVector* ddq) const noexcept;
  /// Builds a trajectory from free coefficients (the l >= 2 terms and q0); fills l = 1 so that
  /// it starts at rest. x = [q0_i, a_i2..a_iN, b_i2..b_iN] per joint.
  static FourierTrajectory FromFree(const Eigen::VectorXd& x, int dof, int harmonics, double w_f);
  /// Throws ConfigError unless dof, harmonics and coefficients are consistent and finite.
  void Validate() const;
};

/// Where an excitation trajectory may go.
struct ExcitationLimits {
  JointVector lower, upper;  ///< position range [rad]
  JointVector velocity;      ///< |dq| bound [rad/s]
  JointVector acceleration;  ///< |ddq| bound [rad/s^2]
  void Validate(int dof) const;
};

/// Largest violation of `limits` by `traj` over one period sampled at `samples` points
/// (<= 0 when inside), per constraint: for each joint [upper, lower, velocity, acceleration].
Eigen::VectorXd LimitViolations(const FourierTrajectory& traj, const ExcitationLimits& limits,
                                int samples = 400);

struct ExcitationOptions {
  int harmonics = 5;
  double w_f = 0.1 * M_PI;
  int condition_samples = 100;    ///< regressor samples per period for the condition number
  int max_evaluations = 4000;
  double max_seconds = 45.0;
  unsigned seed = 1;
};

struct ExcitationResult {
  FourierTrajectory trajectory;
  double condition_number = 0.0;  ///< of the stacked base regressor
  double initial_condition_number = 0.0;
  int evaluations = 0;
  double seconds = 0.0;
};

/// Condition number (largest / smallest singular value) of the base regressor stacked over
/// `samples` points of one period of `traj`.
double ExcitationCondition(const FourierTrajectory& traj, Regressor& regressor, const BaseParameters& base,
                           int samples);

/// Optimizes an excitation trajectory. `progress(evaluations, condition)` is called now and
/// then. Throws ConfigError on bad limits.
ExcitationResult OptimizeExcitation(Regressor& regressor, const BaseParameters& base,
                                    const ExcitationLimits& limits, const ExcitationOptions& options,
                                    const std::function<void(int, double)>& progress = {});

/// A random trajectory of the same family inside `limits` (coefficients drawn uniformly,
/// then each joint scaled to 90 % of the largest amplitude its limits allow), for validation.
FourierTrajectory RandomTrajectory(const ExcitationLimits& limits, int harmonics, double w_f, unsigned seed);

}  // namespace s4c

#pragma once
// Excitation trajectories for identification: finite Fourier series (eq. 20),
//   q_i(t) = q0_i + sum_l [ a_il / (w_f l) sin(w_f l t) - b_il / (w_f l) cos(w_f l t) ],
// periodic with period 2 pi / w_f. Choosing a_i1 = -sum_{l>1} a_il and b_i1 = -sum_{l>1} l b_il
// makes dq(0) = ddq(0) = 0, so the trajectory starts and ends (after whole periods) at rest.
// The coefficients are optimized with NLopt (COBYLA, derivative-free with inequality
// constraints) to minimize the condition number of the stacked base regressor, subject to
// joint position, velocity and acceleration limits. Configure time.

#include <s4c/controller/ident/base_parameters.h>
#include <s4c/controller/ident/fourier_trajectory.h>

#include <Eigen/Core>

#include <functional>

namespace s4c {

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

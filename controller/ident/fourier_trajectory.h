#pragma once
// Excitation trajectories for identification: finite Fourier series (eq. 20),
//   q_i(t) = q0_i + sum_l [ a_il / (w_f l) sin(w_f l t) - b_il / (w_f l) cos(w_f l t) ],
// periodic with period 2 pi / w_f, and the limits they must stay within. Evaluate is real-time
// safe; the optimizer that chooses the coefficients is in excitation.h.

#include <s4c/controller/common.h>
#include <s4c/controller/serialize.h>

#include <Eigen/Core>

#include <cmath>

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

  /// The `excitation:` block of an arm file; each bound is required, one entry per joint.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("lower", &lower, kRequired);                // [rad]
    a->Visit("upper", &upper, kRequired);                // [rad]
    a->Visit("velocity", &velocity, kRequired);          // [rad/s]
    a->Visit("acceleration", &acceleration, kRequired);  // [rad/s^2]
  }
  /// Throws FieldError naming the bound.
  void Validate(int dof) const;
};

}  // namespace s4c

#pragma once
// Base parameters by the numerical method (Gautier 1991): stack the regressor over random
// states, QR-factorize it with column pivoting, keep the r independent columns Y_1 and express
// the others as Y_2 = Y_1 K_d. Then Y pi = Y_1 (pi_1 + K_d pi_2) = Y_b pi_b, with
//   pi_b = K pi,   K = [I  K_d] in pivoted column order.
// Standard columns that are identically zero (parameters with no effect) are dropped first.
// Configure time only.

#include <s4c/controller/ident/regressor.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace s4c {

struct BaseParameters {
  std::vector<int> independent;        ///< standard indices of the base columns (pi_1), in base order
  std::vector<int> dependent;          ///< standard indices regrouped into them (pi_2)
  Eigen::MatrixXd K_d;                 ///< r x |dependent|: pi_b = pi_1 + K_d pi_2
  Eigen::MatrixXd K;                   ///< r x n_standard: pi_b = K pi
  std::vector<std::string> names;      ///< each base parameter as a combination of standard ones
  int standard_count = 0;

  int count() const noexcept { return static_cast<int>(independent.size()); }
  /// pi_b of a standard vector.
  Eigen::VectorXd Project(const Eigen::VectorXd& pi) const { return K * pi; }
  /// The standard vector with pi_b at the independent entries and zeros elsewhere: the same
  /// torques as any pi with K pi = pi_b, so RNEA on it evaluates Y_b pi_b without Y.
  Eigen::VectorXd EquivalentStandard(const Eigen::VectorXd& pi_b) const;
  /// Y_b (rows x r) from a stacked standard regressor Y (rows x n_standard).
  Eigen::MatrixXd Select(const RegressorMatrix& Y) const;
};

/// Computes the base parameters of `regressor`'s model from `samples` random states (q in
/// +-pi, dq in +-2 rad/s, ddq in +-5 rad/s^2), seeded. `tolerance` is relative to the largest
/// pivot of R.
BaseParameters ComputeBaseParameters(Regressor& regressor, int samples = 200,
                                     unsigned seed = 1, double tolerance = 1e-9);

}  // namespace s4c

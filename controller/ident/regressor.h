#pragma once
// The inverse-dynamics regressor of eq. 14-15: tau = Y(q, dq, ddq) pi, linear in the standard
// parameters pi. Per joint k (base to tip) the block of pi is
//   [L_xx, L_xy, L_xz, L_yy, L_yz, L_zz, l_x, l_y, l_z, m, F_v (, F_c) (, tau_off) (, I_a)]
// with the inertia tensor L about the origin of body k's frame (tensor entries: L_xy =
// -sum m x y), the first moment l = m c, the mass m, viscous friction F_v, and optionally
// Coulomb friction F_c (torque F_c sign(dq)), a torque offset and the rotor inertia I_a
// (torque I_a ddq). Body k's frame is RobotModel's: its z axis is joint k's axis, its origin
// on the axis (for the WAMs: DH frame k-1 turned by q_k).
//
// Y is computed by a Newton-Euler recursion linear in the parameters: body j's wrench about
// its origin is A_j(w, dw, a) pi_j, carried to joint i <= j by the force transforms.

#include <s4c/controller/model/dynamics.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace s4c {

/// Which drive terms the regressor carries besides inertia and viscous friction.
struct RegressorOptions {
  bool coulomb = false;
  bool offset = false;
  bool armature = false;

  /// Parameters per joint: 11 plus one per option.
  int per_joint() const noexcept { return 11 + coulomb + offset + armature; }
  /// "viscous", "viscous,coulomb", ... (the inverse of ParseRegressorOptions).
  std::string ToString() const;
};

/// Parses a comma-separated list of "viscous", "coulomb", "offset", "armature"; viscous is
/// always on. Throws ConfigError naming an unknown term.
RegressorOptions ParseRegressorOptions(const std::string& text);

/// Row-major dynamic matrix for stacked regressors.
using RegressorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class Regressor {
 public:
  /// Keeps a reference to `model`, which must outlive the regressor.
  Regressor(const RobotModel& model, RegressorOptions options);
  Regressor(RobotModel&&, RegressorOptions) = delete;
  const RobotModel& model() const noexcept { return model_; }
  const RegressorOptions& options() const noexcept { return options_; }
  int dof() const noexcept { return model_.dof(); }
  /// Number of standard parameters (dof x per_joint).
  int cols() const noexcept { return model_.dof() * options_.per_joint(); }
  /// Names of the standard parameters, e.g. "L2zz", "l3y", "m4", "Fv1", "Fc1", "off1", "Ia1".
  const std::vector<std::string>& names() const noexcept { return names_; }

  /// Y(q, dq, ddq) into the dof rows of `Y` starting at `row` (Y must have cols() columns).
  /// Real-time safe given a preallocated Y.
  Status Compute(const JointVector& q, const JointVector& dq, const JointVector& ddq,
                 RegressorMatrix* Y, int row = 0) noexcept;

  /// The standard parameter vector of `params`.
  Eigen::VectorXd ToStandard(const DynamicParameters& params) const;
  /// The DynamicParameters of a standard vector (options off -> those terms zero).
  DynamicParameters FromStandard(const Eigen::VectorXd& pi) const;

 private:
  const RobotModel& model_;
  RegressorOptions options_;
  std::vector<std::string> names_;
  DynamicsWorkspace ws_;
};

}  // namespace s4c

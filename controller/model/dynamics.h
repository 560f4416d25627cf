#pragma once
// Kinematics and dynamics of a RobotModel as free functions on a preallocated workspace.
//
// All functions here are real-time safe: no allocation, no exceptions, no I/O. They return
// Status::kBadSize if an input has the wrong size and Status::kNotFinite if an input or the
// result is not finite (outputs are then unspecified). Frames: W is the model's base link.

#include <s4c/controller/common.h>
#include <s4c/controller/model/robot_model.h>

#include <array>

namespace s4c {

/// Every buffer the dynamics functions need, sized for one model. Build once per model
/// (allocates nothing after construction; fixed capacity kMaxDof).
class DynamicsWorkspace {
 public:
  explicit DynamicsWorkspace(const RobotModel& model) : dof_(model.dof()) {}
  int dof() const noexcept { return dof_; }

  // Filled by ForwardKinematics: pose of each body in W.
  std::array<Eigen::Matrix3d, kMaxDof> R_WB;
  std::array<Eigen::Vector3d, kMaxDof> p_WB;
  // Scratch of the recursions (body frames).
  std::array<Eigen::Matrix3d, kMaxDof> R_PB;
  std::array<Eigen::Vector3d, kMaxDof> p_PB;
  std::array<Eigen::Vector3d, kMaxDof> w, dw, a, f, n;
  std::array<BodyInertia, kMaxDof> Ic;

 private:
  int dof_;
};

/// The dynamic parameters of a model, separate from its kinematics so that identified values
/// can replace the URDF's: per moving body its inertia (about the body origin, in the body
/// frame; need not be physically valid, since the dynamics are linear in it), per joint the
/// drive terms of the identification model. Fixed capacity: copies never allocate.
struct DynamicParameters {
  std::array<BodyInertia, kMaxDof> body;
  JointVector viscous;   ///< F_v [N m s/rad]
  JointVector coulomb;   ///< F_c [N m], torque F_c sign(dq)
  JointVector offset;    ///< constant torque [N m]
  JointVector armature;  ///< rotor inertia on the joint [kg m^2], torque I_a ddq

  /// The URDF's inertias and viscous friction; no Coulomb, offset or armature.
  static DynamicParameters Nominal(const RobotModel& model);
};

/// Forward kinematics: fills ws.R_WB, ws.p_WB for configuration q (size dof).
Status ForwardKinematics(const RobotModel& model, DynamicsWorkspace& ws,
                         const JointVector& q) noexcept;

/// Pose X_WL of link `link` (index into model.links()) from the last ForwardKinematics.
Eigen::Isometry3d LinkPose(const RobotModel& model, const DynamicsWorkspace& ws, int link) noexcept;

/// Geometric Jacobian (6 x dof; rows: linear velocity in W, then angular velocity in W) of the
/// point p_L (in link frame, [m]) rigidly attached to link `link`, from the last
/// ForwardKinematics. Columns of joints after the link's body are zero. A force F applied at
/// that point maps to joint torques tau = J.topRows<3>()^T F.
Status PointJacobian(const RobotModel& model, const DynamicsWorkspace& ws, int link,
                     const Eigen::Vector3d& p_L, Jacobian* J) noexcept;

/// Rigid-body inverse dynamics by the recursive Newton-Euler algorithm with gravity vector
/// `gravity` (in W, [m/s^2]): tau = M(q) ddq + C(q, dq) dq - tau_gravity. No friction.
Status Rnea(const RobotModel& model, DynamicsWorkspace& ws, const JointVector& q,
            const JointVector& dq, const JointVector& ddq, const Eigen::Vector3d& gravity,
            JointVector* tau) noexcept;

/// Inverse dynamics of eq. 12 with viscous friction only:
/// tau = M(q) ddq + b(q, dq) dq + g(q) + F_v dq, using model.gravity() and the model's
/// viscous friction coefficients [N m].
Status InverseDynamics(const RobotModel& model, DynamicsWorkspace& ws, const JointVector& q,
                       const JointVector& dq, const JointVector& ddq, JointVector* tau) noexcept;

/// Inverse dynamics with `params` in place of the model's own:
/// tau = M(q) ddq + b(q, dq) dq + g(q) + F_v dq + F_c sign(dq) + offset + I_a ddq  [N m].
Status InverseDynamics(const RobotModel& model, const DynamicParameters& params,
                       DynamicsWorkspace& ws, const JointVector& q, const JointVector& dq,
                       const JointVector& ddq, JointVector* tau) noexcept;

/// Mass matrix with `params`: M(q) + diag(I_a). Symmetric; positive definite only if the
/// parameters are physically consistent.
Status MassMatrix(const RobotModel& model, const DynamicParameters& params, DynamicsWorkspace& ws,
                  const JointVector& q, JointMatrix* M) noexcept;

/// Gravity torque g(q): the torque that holds the arm still at q [N m].
Status GravityTorque(const RobotModel& model, DynamicsWorkspace& ws, const JointVector& q,
                     JointVector* tau) noexcept;

/// Joint-space mass matrix M(q) (dof x dof, symmetric positive definite) by the composite
/// rigid-body algorithm.
Status MassMatrix(const RobotModel& model, DynamicsWorkspace& ws, const JointVector& q,
                  JointMatrix* M) noexcept;

}  // namespace s4c

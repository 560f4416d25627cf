#pragma once
// A simulated arm without a simulator, shipped with the library for controller tests and
// examples (ros2_control's fake hardware, with dynamics): the forward dynamics of a RobotModel
// behind the backend seam,
//   (M(q) + diag(I_a)) ddq = tau_drive + tau_ext - C(q, dq) dq - g(q) - F_v dq - tau_dry,
// integrated by semi-implicit Euler in `substeps` steps per control period. Dry friction is
// applied at the velocity level per joint (Karnopp): within a step it can stop a joint, and holds
// a resting joint against up to F_s (plant.stiction; F_c = plant.coulomb while sliding), through
// the joint's effective inertia 1 / (M^-1)_kk, one joint at a time (the joints' friction
// constraints are not solved together: an approximation for small steps).
// It reports what a WAM reports (positions at plant.encoder_resolution, libbarrett's velocity:
// backward difference then a plant.velocity_cutoff low-pass, the last command as the drives took
// it: saturated and quantized). Armature, viscous and dry friction come from the ArmPlant; torque
// noise and offsets are not modelled. The true state and the external torque it was given are
// kept for checks. Real-time safe after construction.

#include <s4c/controller/backend.h>
#include <s4c/controller/estimation/filters.h>
#include <s4c/controller/model/dynamics.h>
#include <s4c/controller/plant.h>
#include <s4c/controller/run/clock.h>

#include <Eigen/Cholesky>

#include <vector>

namespace s4c {

class FakeArm final : public ArmBackend {
 public:
  /// `model` must outlive the arm. Throws ConfigError on a bad plant, period, substep count or
  /// initial pose.
  FakeArm(const RobotModel& model, const ArmPlant& plant, double period, const JointVector& q0, int substeps = 4);
  FakeArm(RobotModel&&, const ArmPlant&, double, const JointVector&, int = 4) = delete;

  int dof() const noexcept override { return model_.dof(); }
  double period() const noexcept override { return period_; }
  Status Read(ArmState* state) noexcept override;
  Status Write(const JointVector& tau) noexcept override;
  void Hold() noexcept override { holding_ = true; }
  void Resume() noexcept override { holding_ = false; }
  bool holding() const noexcept override { return holding_; }

  /// Integrates one control period with the torque last written (zero torque plus
  /// plant.hold_damping while holding). Holds and returns kNotFinite if the state diverges.
  Status Step() noexcept;
  /// Joint torque from outside the arm (an operator, a contact) [N m], from the next Step on.
  void SetExternalTorque(const JointVector& tau) noexcept { tau_ext_ = tau; }
  const JointVector& external_torque() const noexcept { return tau_ext_; }

  // Ground truth.
  const JointVector& q() const noexcept { return q_; }
  const JointVector& dq() const noexcept { return dq_; }
  /// Acceleration of the last substep [rad/s^2].
  const JointVector& ddq() const noexcept { return ddq_; }
  /// Drive torque applied during the last period [N m].
  const JointVector& applied_torque() const noexcept { return tau_applied_; }
  double time() const noexcept { return t_; }

 private:
  const RobotModel& model_;
  ArmPlant plant_;
  double period_;
  int substeps_;
  DynamicsWorkspace ws_;
  Eigen::LDLT<JointMatrix> ldlt_;
  JointMatrix M_;
  JointVector q_, dq_, ddq_, tau_cmd_, tau_applied_, tau_ext_, tau_limit_, bias_, zero_, rhs_, unit_;
  JointVector q_meas_, dq_meas_;
  BackwardDifferenceVelocity velocity_;
  bool holding_ = false;
  std::uint64_t cycle_ = 0;
  double t_ = 0.0;
};

/// The clock of fake arms: each Tick steps every arm by one period.
class FakeClock final : public Clock {
 public:
  /// Throws ConfigError if the arms' periods differ or there is none.
  explicit FakeClock(std::vector<FakeArm*> arms);
  double period() const noexcept override { return period_; }
  double now() const noexcept override { return arms_[0]->time(); }
  Status Tick() noexcept override;

 private:
  std::vector<FakeArm*> arms_;
  double period_ = 0.0;
};

}  // namespace s4c

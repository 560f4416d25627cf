#pragma once
// The simplest controller that exercises a backend: hold (or track) a joint pose with a PID plus
// gravity compensation from the nominal model,
//   tau = g_hat(q) + PID(q_ref - q).
// Runs alone (no link): it ignores incoming messages and sends its own measured state. With a
// SupervisorConfig it runs the arm sides' safety supervisor too (position and velocity guards,
// torque saturation), as `s4c run` does: a hold far outside the joint limits faults instead of
// pushing the arm there.

#include <s4c/controller/model/dynamics.h>
#include <s4c/controller/run/controller.h>
#include <s4c/controller/teleop/joint_pid.h>
#include <s4c/controller/teleop/supervisor.h>

#include <optional>

namespace s4c {

class JointHoldController final : public Controller {
 public:
  /// Throws ConfigError if q_ref or the gains do not match the model's dof.
  JointHoldController(const RobotModel& model, const PidGains& gains, const JointVector& q_ref,
                      double period);
  JointHoldController(RobotModel&&, const PidGains&, const JointVector&, double) = delete;
  /// As above, guarded by `supervisor` (SupervisorConfig::FromModel for the arm's own limits).
  /// Throws ConfigError (FieldError) on a supervisor config that does not fit the model.
  JointHoldController(const RobotModel& model, const PidGains& gains, const JointVector& q_ref, double period,
                      const SupervisorConfig& supervisor);
  JointHoldController(RobotModel&&, const PidGains&, const JointVector&, double, const SupervisorConfig&) = delete;

  int dof() const noexcept override { return model_.dof(); }
  /// Clears the PID and the fault; keeps the reference. Real-time safe.
  void Reset(const ArmState& state) noexcept override;
  /// One cycle: torque from the measured state. A state of the wrong size or not finite latches
  /// Fault::kNonFiniteInput (tau = 0, kFault until Reset); with a supervisor, so does a state
  /// beyond its guards (kPositionLimit, kVelocityLimit, kArmFault), and a saturated torque
  /// returns kLimit. Real-time safe.
  Status Update(const ArmState& state, const Message* in, JointVector* tau, Message* out) noexcept override;
  Fault fault() const noexcept override { return fault_; }
  int fault_joint() const noexcept override { return fault_joint_; }
  /// The supervisor's saturated() of the last Update (0 without a supervisor).
  std::uint32_t saturated_joints() const noexcept override { return supervisor_ ? supervisor_->saturated() : 0; }
  const JointVector& reference() const noexcept { return q_ref_; }
  /// New reference pose [rad] (size dof). Real-time safe.
  void set_reference(const JointVector& q_ref) noexcept { q_ref_ = q_ref; }

 private:
  const RobotModel& model_;
  DynamicsWorkspace ws_;
  JointPid pid_;
  JointVector q_ref_, g_, u_;
  std::optional<SafetySupervisor> supervisor_;
  Fault fault_ = Fault::kNone;
  int fault_joint_ = -1;
  std::uint64_t sequence_ = 0;
};

}  // namespace s4c

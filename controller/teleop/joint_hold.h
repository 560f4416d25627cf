#pragma once
// The simplest controller that exercises a backend: hold a joint pose with a PID plus gravity
// compensation from the nominal model,
//   tau = g_hat(q) + PID(q_ref - q).

#include <s4c/controller/backend.h>
#include <s4c/controller/model/dynamics.h>
#include <s4c/controller/teleop/joint_pid.h>

namespace s4c {

class JointHoldController {
 public:
  /// Throws ConfigError if q_ref or the gains do not match the model's dof.
  JointHoldController(const RobotModel& model, const PidGains& gains, const JointVector& q_ref,
                      double period);
  JointHoldController(RobotModel&&, const PidGains&, const JointVector&, double) = delete;
  /// One cycle: torque from the measured state. Real-time safe; on a bad state returns its
  /// Status with tau = 0.
  Status Update(const ArmState& state, JointVector* tau) noexcept;
  const JointVector& reference() const noexcept { return q_ref_; }
  void set_reference(const JointVector& q_ref) noexcept { q_ref_ = q_ref; }

 private:
  const RobotModel& model_;
  DynamicsWorkspace ws_;
  JointPid pid_;
  JointVector q_ref_, g_, u_;
};

}  // namespace s4c

#pragma once
// The update contract of every controller the run loop drives (run_loop.h): the bilateral arm
// sides (teleop/arm_side.h), the joint-hold and trajectory-tracking controllers
// (teleop/joint_hold.h), and a researcher's own architecture, registered by name
// (teleop/registry.h). One shape for all, as libfranka's control callback:
//
//   Update(state, message in) -> (torque, message out)
//
// Real-time rules: Update and Reset are noexcept, allocate nothing, lock nothing, do no I/O, and
// check every output finite. A controller that returns Status::kFault has latched a fault: the
// loop makes its backend hold (sim: zero torque plus damping; hardware: gravity hold) and keeps
// calling Update, which keeps returning kFault until Reset.

#include <s4c/controller/backend.h>
#include <s4c/controller/teleop/link.h>
#include <s4c/controller/teleop/supervisor.h>

namespace s4c {

class PassivityObserver;

class Controller {
 public:
  virtual ~Controller() = default;
  /// Number of joints it commands.
  virtual int dof() const noexcept = 0;
  /// Restarts at `state`: filters at rest, integrators cleared, faults cleared. Real-time safe.
  virtual void Reset(const ArmState& state) noexcept = 0;
  /// One control cycle. `in` is the message from the other arm's controller received this
  /// cycle, or null (none arrived, or the controller runs alone). Writes the torque to apply
  /// [N m] (size dof; zero after a fault) and the outgoing message. Returns kOk, kLimit
  /// (saturated), kLinkLost (holding until the other side is heard) or kFault. Real-time safe.
  virtual Status Update(const ArmState& state, const Message* in, JointVector* tau, Message* out) noexcept = 0;
  /// The latched fault (Fault::kNone while running) and the joint it concerns (-1: none).
  virtual Fault fault() const noexcept = 0;
  virtual int fault_joint() const noexcept { return -1; }
  /// The joints whose torque this cycle's Update clamped at the arm's torque limit (the
  /// supervisor's kLimit): bit i for joint i; 0 for a controller that does not say. For logs
  /// and the reports' saturation time. Real-time safe.
  virtual std::uint32_t saturated_joints() const noexcept { return 0; }
  /// This cycle's external-torque estimate [N m] in the sign convention of
  /// estimation/external_torque.h (what the arm exerts on its surroundings), or null when the
  /// controller estimates none. For logs and scoring; the other side gets it in the message.
  virtual const JointVector* external_torque() const noexcept { return nullptr; }
  /// The channel's passivity observer at this side (controller/teleop/passivity.h), or null
  /// for a controller without one.
  virtual const PassivityObserver* passivity() const noexcept { return nullptr; }
};

}  // namespace s4c

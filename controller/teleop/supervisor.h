#pragma once
// The safety supervisor in the real-time step: finite checks on every input and output, joint
// position and velocity guards, torque saturation. A fault latches: the side then commands
// nothing and its backend holds the arm safely (sim: zero torque plus damping; hw: gravity
// hold) until Reset.

#include <s4c/controller/backend.h>

namespace s4c {

class RobotModel;

struct SupervisorConfig {
  JointVector torque_limit;      ///< |tau| saturation [N m]
  JointVector lower, upper;      ///< position guard [rad]: beyond it the step faults
  JointVector velocity_limit;    ///< |dq| guard [rad/s]: beyond it the step faults
  double position_margin = 0.05; ///< the guard sits this far outside the joint limits [rad]

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("torque_limit", &torque_limit);        // [N m], one per joint
    a->Visit("lower", &lower);                      // [rad]
    a->Visit("upper", &upper);                      // [rad]
    a->Visit("velocity_limit", &velocity_limit);    // [rad/s]
    a->Visit("position_margin", &position_margin);  // [rad]
  }
  /// Throws FieldError naming the field on a size mismatch or a non-positive limit.
  void Validate(int dof) const;
  /// The limits of an arm from its model: effort limits, joint limits, and velocity limits of
  /// 1.5 x the URDF's (the guard trips only on runaway motion). What both the lockstep sim and
  /// the per-arm programs use unless told otherwise.
  static SupervisorConfig FromModel(const RobotModel& model);
  /// Fills each empty limit from `defaults` (a deployment file may state only some).
  void FillFrom(const SupervisorConfig& defaults);
};

/// `flags` = 1 at each joint whose bit is set in `mask` (SafetySupervisor::saturated), else 0;
/// `dof` entries. For logging the saturation as a joint channel. Real-time safe.
inline void SaturationFlags(std::uint32_t mask, int dof, JointVector* flags) noexcept {
  flags->resize(dof);
  for (int i = 0; i < dof; ++i) (*flags)(i) = (mask >> i) & 1u ? 1.0 : 0.0;
}

/// kArmFault: the backend reports the arm faulted or holding (ArmState::status).
enum class Fault : std::uint8_t { kNone, kNonFiniteInput, kNonFiniteOutput, kPositionLimit, kVelocityLimit, kLinkLost, kArmFault };

/// Name of a fault for reports. Real-time safe (returns a literal).
const char* ToString(Fault f) noexcept;

class SafetySupervisor {
 public:
  SafetySupervisor(const SupervisorConfig& config, int dof);
  /// Checks the measured state; returns kFault (latched) if the backend reports a fault, or the
  /// state is not finite or outside the guards. Real-time safe.
  Status CheckState(const ArmState& state) noexcept;
  /// Checks and saturates the torque in place; kFault (latched) if not finite, kLimit if
  /// saturated. While faulted the torque is zeroed. Real-time safe.
  Status CheckTorque(JointVector* tau) noexcept;
  /// The joints whose torque the last CheckTorque clamped at torque_limit: bit i for joint i
  /// (0 before it ran this cycle, after a fault, or after CheckState started a new cycle). The
  /// reports' saturation time is made from it. Real-time safe.
  std::uint32_t saturated() const noexcept { return saturated_; }
  /// Latches an external fault (e.g. the link is lost). Real-time safe.
  void Trip(Fault f, int joint = -1) noexcept;
  bool faulted() const noexcept { return fault_ != Fault::kNone; }
  Fault fault() const noexcept { return fault_; }
  int fault_joint() const noexcept { return fault_joint_; }
  /// Clears the fault. Not called by the step itself.
  void Reset() noexcept;

 private:
  SupervisorConfig config_;
  Fault fault_ = Fault::kNone;
  int fault_joint_ = -1;
  std::uint32_t saturated_ = 0;
  static_assert(kMaxDof <= 32, "saturated() holds one bit per joint");
};

}  // namespace s4c

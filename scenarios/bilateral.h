#pragma once
// The bilateral system in the sim: the leader and follower ArmSides on the two simulated arms
// of a World, joined by an in-process link, stepped in lockstep. Each side loads its own model
// (from its URDF) and its identified parameters (models/ident/<arm>.yaml), as on the hardware.

#include <s4c/controller/teleop/arm_side.h>
#include <s4c/scenarios/parameter_file.h>
#include <s4c/sim/world.h>

#include <memory>

namespace s4c::scenarios {

struct BilateralConfig {
  Architecture architecture = Architecture::k4cDC;
  ArmSideConfig leader, follower;      ///< role and architecture are set from the fields above
  LinkConfig link;
  Estimate estimate = Estimate::kFeasible;
  std::string parameters_dir;          ///< default: models/ident
  /// Which parameter files: <arm><suffix>.yaml. The default files were identified with viscous
  /// and Coulomb friction, so that the viscous coefficients do not absorb the dry friction.
  std::string parameters_suffix = "_coulomb";
  /// Keep only viscous friction in the controllers' model (the paper: Coulomb and stiction
  /// compensation injects energy). The identified Coulomb coefficients are dropped.
  bool viscous_only = true;

  /// A scenario file's `controller:` block sets both sides; inside it, `leader:` and
  /// `follower:` override keys for one side (`controller: {force_gain: 0.5, leader:
  /// {force_gain: 0.4}}`). `link:` is the link between them.
  template <class Archive>
  void Serialize(Archive* a) {
    a->VisitShared("controller", {"leader", "follower"}, {&leader, &follower});
    a->Visit("link", &link);
  }
};

class Bilateral {
 public:
  /// The world must hold arms called "leader" and "follower". Throws ConfigError if a
  /// parameter file is missing or belongs to another robot.
  Bilateral(sim::World& world, BilateralConfig config);
  /// One 2 ms cycle: read both arms, update both sides with the latest messages, write the
  /// torques (a faulted side's arm holds), send the messages, step the world. Real-time safe.
  Status Cycle() noexcept;
  const ArmSide& leader() const noexcept { return *sides_[0]; }
  const ArmSide& follower() const noexcept { return *sides_[1]; }
  const ArmState& state(int side) const noexcept { return states_[side]; }
  const JointVector& torque(int side) const noexcept { return torques_[side]; }
  std::uint64_t cycle() const noexcept { return cycle_; }

 private:
  sim::World& world_;
  sim::SimArm* arms_[2];
  std::unique_ptr<RobotModel> models_[2];
  DynamicParameters params_[2];
  std::unique_ptr<ArmSide> sides_[2];
  std::unique_ptr<InProcessChannel> channels_[2];  // [0]: leader -> follower, [1]: follower -> leader
  ArmState states_[2];
  JointVector torques_[2];
  Message out_[2], in_[2];
  std::uint64_t cycle_ = 0;
};

/// Which side faulted, why, at which joint: "follower: velocity limit at joint 4, t = 1.44 s".
std::string DescribeFault(const Bilateral& system, double t);

/// The supervisor limits of an arm from its model: effort limits, joint limits, and velocity
/// limits of 1.5 x the URDF's (the guard trips only on runaway motion).
SupervisorConfig DefaultSupervisor(const RobotModel& model);

}  // namespace s4c::scenarios

#pragma once
// The smallest lockstep scenario: every arm of the scene holds its initial pose with
// JointHoldController (PID of the paper's Table II plus gravity compensation from the nominal
// URDF model). Used by `s4c run`, its test and the lockstep benchmark.

#include <s4c/controller/teleop/joint_hold.h>
#include <s4c/sim/recorder.h>
#include <s4c/sim/world.h>

#include <functional>
#include <memory>
#include <vector>

namespace s4c::scenarios {

/// The controllers of a hold run, one per arm, each with its own model loaded from the arm's
/// URDF (as a controller on the real arm would), sharing nothing with the sim.
class HoldControllers {
 public:
  /// Throws if an arm has no Table II gains for its dof.
  explicit HoldControllers(sim::World& world);
  /// One lockstep cycle: read every arm, update its controller, write the torque, then step
  /// the world. Records into `recorders` if given (one per arm). Returns the worst Status.
  /// Real-time safe.
  Status Cycle(std::vector<sim::ArmRecorder>* recorders) noexcept;

 private:
  sim::World& world_;
  std::vector<std::unique_ptr<RobotModel>> models_;
  std::vector<std::unique_ptr<JointHoldController>> controllers_;
  std::vector<ArmState> states_;
  std::vector<JointVector> torques_;
};

struct HoldRunResult {
  double simulated_seconds = 0.0;
  double wall_seconds = 0.0;
  std::vector<JointVector> max_error;  ///< per arm: max |q_true - q_ref| per joint over the run [rad]
  int faults = 0;                      ///< cycles that returned kFault
  int warnings = 0;                    ///< MuJoCo warnings
};

/// Runs HoldControllers for `duration` seconds, recording every cycle into `recorders` (sized
/// by the caller, or null). `progress(fraction)` is called about every simulated second.
HoldRunResult RunHold(sim::World& world, double duration, std::vector<sim::ArmRecorder>* recorders,
                      const std::function<void(double)>& progress = {});

}  // namespace s4c::scenarios

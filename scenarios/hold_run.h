#pragma once
// The smallest lockstep scenario: every arm of the scene holds its initial pose with
// JointHoldController (PID of the paper's Table II plus gravity compensation from the nominal
// URDF model), guarded by the arm sides' safety supervisor, through the run loop. Used by `s4c run`, its test and the lockstep benchmark.

#include <s4c/controller/run/log.h>
#include <s4c/controller/run/run_loop.h>
#include <s4c/controller/teleop/joint_hold.h>
#include <s4c/scenarios/scoring.h>
#include <s4c/sim/lockstep_clock.h>
#include <s4c/sim/world.h>

#include <functional>
#include <memory>
#include <vector>

namespace s4c::scenarios {

/// Per arm of a hold run: the loop's arm channels plus the sim's truth (q_true, dq_true,
/// tau_applied, tau_contact_true) and sat (the supervisor's saturated joints), one row per cycle. The log spills to a temporary file in
/// chunks (Log::ReserveSpilling), so its memory does not grow with `capacity`.
class HoldLog {
 public:
  HoldLog(int dof, std::size_t capacity);
  /// Records arm `i` of `loop` (a SimArm) into a new row. Real-time safe.
  void Record(const RunLoop& loop, int i, const sim::SimArm& arm) noexcept;
  /// Between cycles: writes a full chunk to the spill file (Log::Spill; throws Error on a write
  /// failure).
  void Spill() { log_.Spill(); }
  const Log& log() const noexcept { return log_; }

 private:
  Log log_;
  ArmChannels arm_;
  int q_true_ = -1, dq_true_ = -1, tau_applied_ = -1, tau_contact_ = -1, sat_ = -1;
  JointVector flags_;
};

/// The controllers of a hold run, one per arm, each with its own model loaded from the arm's
/// URDF (as a controller on the real arm would), sharing nothing with the sim.
class HoldControllers {
 public:
  /// Throws if an arm has no Table II gains for its dof.
  explicit HoldControllers(sim::World& world);
  /// One lockstep cycle of the run loop; records into `logs` (one per arm) if given. Returns the
  /// worst Status. Real-time safe.
  Status Cycle(std::vector<HoldLog>* logs = nullptr) noexcept;
  RunLoop& loop() noexcept { return *loop_; }
  /// Arm `i`'s controller (in the scene's order).
  const JointHoldController& controller(int i) const { return *controllers_[i]; }

 private:
  sim::World& world_;
  std::vector<std::unique_ptr<RobotModel>> models_;
  std::vector<std::unique_ptr<JointHoldController>> controllers_;
  std::unique_ptr<sim::LockstepClock> clock_;
  std::unique_ptr<RunLoop> loop_;
};

struct HoldRunResult {
  double simulated_seconds = 0.0;
  double wall_seconds = 0.0;
  std::vector<JointVector> max_error;  ///< per arm: max |q_true - q_ref| per joint over the run [rad]
  int faults = 0;                      ///< cycles that returned kFault (a fault latches: every cycle after it)
  std::string first_fault;             ///< RunLoop::DescribeFirstFault, "" without a fault
  int warnings = 0;                    ///< MuJoCo warnings
  /// Per arm: how long the supervisor clamped each joint's torque at its limit (kLimit),
  /// counted every cycle whether or not the run is logged.
  std::vector<SaturationTime> saturation;
};

/// Runs HoldControllers for `duration` seconds, recording every cycle into `logs` (one per arm,
/// sized by the caller, or null) and spilling them between cycles. `progress(fraction)` is called about every simulated second.
HoldRunResult RunHold(sim::World& world, double duration, std::vector<HoldLog>* logs,
                      const std::function<void(double)>& progress = {});

}  // namespace s4c::scenarios

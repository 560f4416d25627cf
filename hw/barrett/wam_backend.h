#pragma once
// The C++17 half of the libbarrett backend: s4c's ArmBackend and Clock over the WamCycle that
// libbarrett's side (WamAdapter, compiled as C++14) fills each cycle. No libbarrett header here.
//
// Inside WamCycleCallback::RunCycle, RunLoop::Cycle runs unchanged: WamBackend::Read returns the
// positions and velocities the adapter latched, Write stores the torque the adapter outputs once
// RunCycle returns, and ExternalClock::Tick returns at once (the execution manager, not s4c,
// paces the loop).

#include <s4c/controller/backend.h>
#include <s4c/controller/run/clock.h>
#include <s4c/controller/run/run_loop.h>
#include <s4c/controller/teleop/supervisor.h>
#include <s4c/hw/barrett/wam_cycle.h>

namespace s4c::hw {

/// An arm driven through libbarrett: the joints [0, io.controlled) of a WAM. Real-time safe
/// after construction.
class WamBackend final : public ArmBackend {
 public:
  /// `io` must outlive the backend; its dof and controlled are set (the adapter's constructor
  /// sets them). Throws ConfigError otherwise.
  explicit WamBackend(WamCycle* io);

  int dof() const noexcept override { return dof_; }
  /// The execution manager's period once the adapter ran; before that 0.002 s, libbarrett's
  /// default loop period (ProductManager::DEFAULT_LOOP_PERIOD).
  double period() const noexcept override { return io_.period > 0 ? io_.period : 0.002; }
  /// q, dq (libbarrett's filtered velocity) and the torque output last cycle of the controlled
  /// joints; status kFault while the adapter holds (or has been told to).
  Status Read(ArmState* state) noexcept override;
  /// Stores tau for the adapter. A wrong size or a non-finite entry makes the arm hold
  /// (kWamHoldNonFiniteTorque) and returns kBadSize / kNotFinite.
  Status Write(const JointVector& tau) noexcept override;
  void Hold() noexcept override { io_.Hold(kWamHoldRequested); }
  void Resume() noexcept override { io_.Resume(); }
  bool holding() const noexcept override { return io_.hold_requested(); }

 private:
  WamCycle& io_;
  int dof_;
};

/// The clock of a loop that libbarrett's execution manager calls: now() is the adapter's cycle
/// time (cycle * period), Tick() returns at once. Tick returns kFault, and makes the arm hold
/// (kWamHoldMissedCycle), when this cycle started more than WamAdapterConfig::max_cycle_gap
/// after the previous one. Real-time safe.
class ExternalClock final : public Clock {
 public:
  explicit ExternalClock(WamCycle* io) : io_(*io) {}
  double period() const noexcept override { return io_.period > 0 ? io_.period : 0.002; }
  double now() const noexcept override { return io_.t; }
  Status Tick() noexcept override;

 private:
  WamCycle& io_;
};

/// Runs one RunLoop cycle per execution-manager cycle (the loop and the hooks are not owned).
class RunLoopCallback final : public WamCycleCallback {
 public:
  explicit RunLoopCallback(RunLoop* loop, LoopHooks* hooks = nullptr) : loop_(*loop), hooks_(hooks) {}
  void RunCycle() noexcept override { last_ = Worse(last_, loop_.Cycle(hooks_)); }
  /// The worst Status of the cycles run so far.
  Status worst() const noexcept { return last_; }

 private:
  RunLoop& loop_;
  LoopHooks* hooks_;
  Status last_ = Status::kOk;
};

/// The safety board's limits derived from s4c's supervisor limits, so that the board faults
/// only when s4c's own saturation and guards have failed.
struct SafetyBoardLimits {
  double torque_fault = 0.0;     ///< the largest motor torque s4c's torque limits allow [N m at a motor]
  double velocity_fault = 0.0;   ///< an upper bound of the elbow-point speed s4c's velocity limits allow, capped [m/s]
};

/// Torque: joint torque to motor torque through the WAM's transmission (gear ratios 42, 28.25,
/// 28.25, 18 for J1-J4; J2/J3 share a cable differential with j2mp rows [28.25, -16.8155],
/// [-28.25, -16.8155], so |tau_m| <= L2 / (2 * 28.25) + L3 / (2 * 16.8155); wrist 9.7 (J5/J6
/// differential, bounded the same way) and 14.93: libbarrett config/wam7w.conf), times
/// `margin`. Velocity: the speed of the point 0.35 m beyond the elbow that the board watches,
/// bounded by sum_j |dq_max_j| r_j with r_j the largest distance of that point from joint j's
/// axis (upper arm 0.55 m, elbow offset 0.045 m: wam.md's DH table), times `margin`, capped at
/// `velocity_cap` (1.5 m/s: the value applications raise Barrett's 1 m/s default to).
/// Throws ConfigError on limits of the wrong size (dof 4 or 7).
SafetyBoardLimits SafetyBoardLimitsFor(const SupervisorConfig& limits, int dof, double margin = 1.2,
                                       double velocity_cap = 1.5);

}  // namespace s4c::hw

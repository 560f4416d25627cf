#pragma once
// The entry point of an s4c program on a WAM: brings the arm up through libbarrett (WamSession),
// builds the program's loop on it, lets libbarrett's execution manager run the loop each 2 ms
// cycle, and ends on Shift-idle, E-stop or a stop request. The controller, its safety
// supervisor and the synchronisation pose are the program's (its RunLoop); this file only
// connects them to the arm.

#include <s4c/controller/run/run_loop.h>
#include <s4c/controller/teleop/supervisor.h>
#include <s4c/hw/barrett/wam_backend.h>
#include <s4c/hw/barrett/wam_session.h>

#include <atomic>
#include <functional>
#include <memory>
#include <string>

namespace s4c::hw {

struct BarrettArmConfig {
  /// libbarrett's side (config file or bus, arm size, hold gains, prompts). Its torque_limit of
  /// the controlled joints and its safety-board limits are set from `limits` by RunOnWam.
  WamSessionConfig session;
  /// s4c's safety limits of the controlled joints (the arm side's supervisor config).
  SupervisorConfig limits;
};

/// What a program runs on the arm: its RunLoop (and whatever that points to), built once the
/// arm is up so that the loop resets at the arm's pose.
class WamProgram {
 public:
  virtual ~WamProgram() = default;
  virtual RunLoop& loop() = 0;
  virtual LoopHooks* hooks() { return nullptr; }
};

/// Builds the program on the arm's backend and clock (configure time: may allocate, throw).
using LoopFactory = std::function<std::unique_ptr<WamProgram>(ArmBackend& backend, Clock& clock)>;

struct WamRunReport {
  WamEvent event = WamEvent::kNone;   ///< what ended the run
  Status worst = Status::kOk;         ///< the worst Status of the loop's cycles
  std::uint64_t cycles = 0;           ///< cycles the loop ran
  std::uint32_t hold_reasons = 0;     ///< WamHoldReason bits when the run ended
  std::string first_fault;            ///< RunLoop::DescribeFirstFault, "" without one
};

/// Brings the arm up, runs `factory`'s loop until Shift-idle, E-stop or `stop`, then gives the
/// arm back to libbarrett's gravity compensation and position hold and (with
/// config.session.wait_for_shift_activate) waits for Shift-idle. Throws ConfigError on bad
/// limits, std::runtime_error from libbarrett's start-up.
WamRunReport RunOnWam(const BarrettArmConfig& config, const LoopFactory& factory, const std::atomic<bool>& stop);

/// The session config RunOnWam uses: config.session with the adapter's torque limits of the
/// controlled joints and the safety board's limits taken from config.limits. Throws ConfigError.
WamSessionConfig SessionConfigFor(const BarrettArmConfig& config);

}  // namespace s4c::hw

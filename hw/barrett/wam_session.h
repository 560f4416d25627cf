#pragma once
// WamSession: start-up, hand-over and shut-down of one WAM under libbarrett, outside the
// real-time path. C++14-clean (libbarrett stays inside wam_session.cc), so a C++17 program
// calls it directly.
//
// What happens, in order:
//   construction  ProductManager from the config file (or on a given bus: tests, an emulated
//                 bus); waitForWam (the safety module must be in IDLE; with prompt_on_zeroing,
//                 an unzeroed arm asks for [Enter] at its home pose); the safety module's torque
//                 and velocity fault limits set from s4c's limits (SafetyBoardLimitsFor); the
//                 Wam<4> or Wam<7> built, which waits for Shift-activate when asked, with
//                 libbarrett's gravity compensation on, so the arm floats until s4c takes it.
//                 cycle() is then primed with the arm's positions.
//   Connect       the WamAdapter is built on cycle() and wired to the Wam; in one step under
//                 the execution manager's lock its torque goes to wam.input and libbarrett's
//                 gravity compensation goes off: no cycle has both or neither.
//   Monitor       polls the safety module's mode every poll_period from the calling thread
//                 (never the real-time one) and returns the first of:
//                   Shift-idle (mode IDLE; also how the board reports its own torque, velocity
//                   or heartbeat faults): the pucks stop applying torque and the motors brake
//                   (the board's idle state); the adapter is told to hold;
//                   E-stop (mode ESTOP): the same, the board has already cut the motor power;
//                   a stop request (the `stop` flag, e.g. set on SIGINT): the adapter holds.
//   Stop          the adapter holds (gravity plus position hold) for two cycles; then, under
//                 the lock, the adapter is disconnected and libbarrett takes over with its own
//                 gravity compensation and a joint position hold at the current pose (moveTo
//                 the current position). With wait_for_idle the operator is asked for Shift-idle
//                 and the call returns once the arm is idle. The destructor stops without
//                 waiting, then libbarrett's ProductManager shuts the execution manager down.
// A controller fault, a non-finite value or a missed cycle never reaches this class: the adapter
// holds at once in the real-time cycle (wam_adapter.h); Monitor keeps running, so the operator
// ends the session with Shift-idle.
// Errors (no safety module, no WAM of the asked size, a config file libbarrett cannot read)
// throw std::runtime_error naming what was expected and what was found.

#include <s4c/hw/barrett/wam_cycle.h>

#include <atomic>
#include <memory>
#include <string>

namespace s4c {
namespace hw {

struct WamSessionConfig {
  /// libbarrett's configuration file; empty: $BARRETT_CONFIG_FILE, else /etc/barrett/default.conf.
  std::string config_file;
  /// A `barrett::bus::CommunicationsBus*` to use instead of opening the CAN socket (not owned;
  /// void* keeps libbarrett out of this header). Null: the CAN bus of config_file.
  void* bus = nullptr;
  /// Without `bus`: the SocketCAN port N of can<N> to open; -1: the config file's bus.port.
  /// A bus that cannot be opened throws "no CAN bus 'can<N>': <libbarrett's reason>".
  int can_port = -1;
  /// libbarrett's name of the arm's setting group in the config ("wam4", "wam7w"); empty:
  /// what ProductManager finds on the bus.
  std::string wam_setting;
  WamAdapterConfig adapter;
  /// Safety module limits set at start [N m at a motor], [m/s]; <= 0 keeps the board's.
  double torque_fault = 0.0;
  double velocity_fault = 0.0;
  bool prompt_on_zeroing = true;
  bool wait_for_shift_activate = true;
  double poll_period = 0.01;  ///< Monitor's polling period [s]
};

enum class WamEvent { kNone, kStopRequested, kShiftIdle, kEStop };
/// "stop requested", "Shift-idle", "E-stop", "none".
const char* ToString(WamEvent e) noexcept;

class WamSession {
 public:
  /// See the top of this file. Blocks for the operator (zeroing, Shift-activate). Throws
  /// std::runtime_error.
  explicit WamSession(const WamSessionConfig& config);
  ~WamSession();
  WamSession(const WamSession&) = delete;
  WamSession& operator=(const WamSession&) = delete;

  /// The cycle data the adapter fills; primed with the arm's positions (a RunLoop built on it
  /// resets at the arm's pose).
  WamCycle& cycle() noexcept;
  /// Hands the arm to `callback` (s4c's loop), which must outlive the session or Stop. `time`
  /// may be null (the monotonic clock). Throws std::runtime_error if already connected.
  void Connect(WamCycleCallback* callback, WamTimeSource* time = nullptr);
  bool connected() const noexcept;
  /// Blocks until Shift-idle, E-stop or `stop`; tells the adapter to hold on each.
  WamEvent Monitor(const std::atomic<bool>& stop);
  /// Gives the arm back to libbarrett's gravity compensation and position hold (see above).
  void Stop(bool wait_for_idle);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hw
}  // namespace s4c

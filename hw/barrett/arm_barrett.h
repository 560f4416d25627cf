#pragma once
// The per-arm program's `barrett` backend (s4c-arm-barrett): this side's WAM through libbarrett.
// The program core (hw/arm_program.h) is unchanged but for one thing: libbarrett's execution
// manager, not the program's real-time thread, calls the loop every 2 ms (drives_cycle).
//
// Start-up, all while the program is built (ArmProgram's constructor), so that a refusal ends
// the program before anything moves:
//   1. the CAN bus `barrett.bus` is opened ("no CAN bus 'can0': ..." when it cannot be);
//   2. libbarrett's ProductManager on it with `barrett.config`; waitForWam (an arm that is not
//      zeroed asks for [Enter] at its home pose);
//   3. the safety board's torque and velocity fault limits from the deployment's `safety`
//      block (SafetyBoardLimitsFor), the adapter's torque limits likewise;
//   4. with `wait_for_shift_activate`, libbarrett waits for Shift-activate, the arm floating in
//      libbarrett's gravity compensation. Until here SIGINT / SIGTERM end the process at once
//      (the program's handler only sets a flag the blocked libbarrett calls never read; the
//      arm is idle or in libbarrett's own hands).
// Start(): the loop resets at the arm's pose (ArmSide then moves to the sync pose along its
// quintic and links when the peer is there, on request if relink: request), and the adapter
// takes the arm from libbarrett in one execution-manager cycle. A monitor thread watches the
// safety module; with `link: key` another reads [Enter] presses on stdin.
// The end (docs/libbarrett.md, "The program on the WAMs"):
//   Shift-idle, E-stop: the board has idled the arm (E-stop: cut its power); the adapter holds,
//     the run ends with that arm event (summary's arm_event, exit code 4), the arm goes back to
//     libbarrett and the program exits without waiting: the pendant already stopped it;
//   SIGINT, SIGTERM, the deployment's duration: the adapter holds, libbarrett takes the arm
//     back (its gravity compensation and a joint position hold at the pose), and, with
//     wait_for_shift_activate, once the summary is written (the backend's destructor), the
//     operator is asked for Shift-idle before the program exits (during that wait SIGINT /
//     SIGTERM again end the process at once).
// In both cases the peer sees this side fall silent, unlinks and holds.

#include <s4c/hw/arm_program.h>

#include <memory>

namespace s4c::hw {

/// Builds the barrett backend: brings the arm up (see above; blocks for the operator). Throws
/// ConfigError naming the deployment file's field, std::runtime_error from libbarrett.
std::unique_ptr<ArmProgramBackend> MakeBarrettBackend(const ArmProgramContext& context);

}  // namespace s4c::hw

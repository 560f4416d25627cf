#pragma once
// The one header shared by the two halves of the libbarrett backend. libbarrett's headers need
// C++14 (they use dynamic exception specifications, which C++17 removed) and s4c's need C++17,
// so the translation units that include libbarrett are compiled as C++14 and include no s4c
// header but this one; the C++17 side (wam_backend.h) implements s4c's ArmBackend and Clock on
// top of it. Keep it C++14: plain structs, fixed-size arrays, no Eigen, no s4c types.
//
// One cycle, on libbarrett's execution-manager thread (WamAdapter::operate, wam_adapter.h):
//   1. the adapter latches the arm's joint positions and filtered velocities (libbarrett's
//      jpOutput, jvOutput) and its gravity torque into WamCycle, with the cycle's time;
//   2. it calls WamCycleCallback::RunCycle(), in which s4c's RunLoop reads WamCycle through
//      WamBackend, runs its controller and writes the torque of the controlled joints back;
//   3. it outputs the torque to the arm (libbarrett's Wam input), or, while holding, its own
//      gravity-plus-position hold.

#include <atomic>
#include <cstddef>
#include <cstdint>

namespace s4c {
namespace hw {

/// Joints of the largest WAM libbarrett drives here (the 7-DOF follower).
constexpr int kWamMaxDof = 7;

/// Why the adapter holds; bits, latched until WamCycle::Resume() (kWamHoldSafety: for the rest
/// of the session, since the operator, not the program, ended it).
enum WamHoldReason : std::uint32_t {
  kWamHoldRequested = 1u << 0,        ///< s4c asked (ArmBackend::Hold: a controller fault)
  kWamHoldNonFiniteInput = 1u << 1,   ///< a joint position, velocity or gravity torque was NaN/inf
  kWamHoldNonFiniteTorque = 1u << 2,  ///< s4c's torque was NaN/inf or of the wrong size
  kWamHoldMissedCycle = 1u << 3,      ///< a cycle came later than WamAdapterConfig::max_cycle_gap
  kWamHoldSafety = 1u << 4,           ///< the session saw Shift-idle, E-stop or a stop request
};

/// The adapter's configuration; validated by WamAdapter's constructor.
struct WamAdapterConfig {
  int dof = 4;          ///< libbarrett's arm: 4 (the leader) or 7 (the follower)
  int controlled = 4;   ///< s4c commands joints [0, controlled); the rest keep their start
                        ///< position under the hold's PD plus libbarrett's gravity torque
  /// The hold's joint PD [N m/rad], [N m s/rad]. Defaults: libbarrett's own joint position
  /// gains (config/wam7w.conf joint_position_control; wam4.conf has the same J1-J4 kp, and
  /// kd 10/20/10/2.5), without the integral term, which would wind up during a long hold.
  double hold_kp[kWamMaxDof] = {900, 2500, 600, 500, 50, 50, 8};
  double hold_kd[kWamMaxDof] = {10, 20, 5, 2, 0.5, 0.5, 0.05};
  /// |tau| bound of everything the adapter outputs [N m]. Defaults: libbarrett's joint
  /// position control_signal_limit (wam7w.conf); a program passes s4c's torque limits for the
  /// controlled joints.
  double torque_limit[kWamMaxDof] = {25, 20, 15, 15, 5, 5, 5};
  /// A cycle that starts later than this after the previous one is a missed deadline [s]:
  /// three 2 ms periods (a single late cycle is jitter; three lost cycles is the point where
  /// the velocity filter and the link's 20 ms silence budget start to suffer).
  double max_cycle_gap = 0.006;
};

/// Measures the time between cycles. The default reads the monotonic clock; tests substitute
/// their own. Real-time safe.
class WamTimeSource {
 public:
  virtual double Seconds() noexcept = 0;  ///< a monotonic time [s]
 protected:
  ~WamTimeSource() = default;
};

/// What the execution manager calls once per cycle (s4c's loop). Must be real-time safe.
class WamCycleCallback {
 public:
  virtual void RunCycle() noexcept = 0;
 protected:
  ~WamCycleCallback() = default;
};

/// The data of one cycle. Written by the adapter before RunCycle, read by s4c during it; `tau`
/// the other way. All on the execution manager's thread except the hold bits, which any thread
/// may set (the session's safety monitor).
struct WamCycle {
  // adapter -> s4c
  int dof = 0;                        ///< libbarrett's arm dof
  int controlled = 0;                 ///< joints s4c commands
  double period = 0.0;                ///< the execution manager's period [s]
  double t = 0.0;                     ///< this cycle's time: cycle * period [s]
  std::uint64_t cycle = 0;            ///< cycles since the adapter started (0 = the first)
  double gap = 0.0;                   ///< measured time since the previous cycle [s]
  bool missed = false;                ///< gap > max_cycle_gap in this cycle
  double q[kWamMaxDof] = {};          ///< joint positions (libbarrett jpOutput) [rad]
  double dq[kWamMaxDof] = {};         ///< filtered joint velocities (jvOutput) [rad/s]
  double gravity[kWamMaxDof] = {};    ///< libbarrett's gravity torque at q [N m]
  double tau_sent[kWamMaxDof] = {};   ///< torque the adapter output in the previous cycle [N m]
  bool holding = false;               ///< the adapter held in the previous cycle
  // s4c -> adapter
  double tau[kWamMaxDof] = {};        ///< torque of joints [0, controlled) [N m]
  // any thread
  std::atomic<std::uint32_t> hold_reasons{0};  ///< WamHoldReason bits; 0: s4c commands the arm

  void Hold(std::uint32_t reason) noexcept { hold_reasons.fetch_or(reason); }
  void Resume() noexcept { hold_reasons.fetch_and(kWamHoldSafety); }
  bool hold_requested() const noexcept { return hold_reasons.load() != 0; }
};

}  // namespace hw
}  // namespace s4c

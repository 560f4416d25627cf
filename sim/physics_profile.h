#pragma once
// Where MuJoCo's time goes, by its own timers (mjData::timer: collision, constraint building,
// solver, integration, ...), summed over every World of the process while profiling is on.
// MuJoCo only times when its clock callback mjcb_time is set, and that callback is global, so
// profiling is process-wide: EnablePhysicsProfile(true) before the Worlds are built, run them,
// TakePhysicsProfile() after they are destroyed (a World adds its timers when it is destroyed).
// The timers themselves cost some 0.5 us per step: real-time factors are measured with
// profiling off.

#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <string>

namespace s4c::sim {

struct PhysicsProfile {
  /// Per MuJoCo timer (mjtTimer): total wall time [s] and number of calls.
  std::array<double, mjNTIMER> seconds{};
  std::array<std::int64_t, mjNTIMER> calls{};
  /// Per physics substep, summed: substeps, contacts (ncon), constraint rows (nefc), solver
  /// iterations.
  std::int64_t substeps = 0;
  double contacts = 0, constraint_rows = 0, solver_iterations = 0;

  /// Adds another profile (of another World).
  void Add(const PhysicsProfile& other) noexcept;
  /// Microseconds per substep spent in timer `t`.
  double MicrosecondsPerSubstep(int timer) const noexcept;
  /// A table, one line per timer: us per substep and share of mj_step's time.
  std::string Table() const;
};

/// Name of MuJoCo timer `t` ("step", "collision", ...).
const char* TimerName(int timer) noexcept;

/// Turns MuJoCo's timers on (sets the global mjcb_time) or off for Worlds built from now on.
void EnablePhysicsProfile(bool on) noexcept;
bool PhysicsProfileEnabled() noexcept;
/// The profile summed over the Worlds destroyed since the last call, and clears it.
PhysicsProfile TakePhysicsProfile();
/// Adds a World's profile to the process's sum (the World's destructor calls it).
void AddPhysicsProfile(const PhysicsProfile& profile);

}  // namespace s4c::sim

#include <s4c/sim/physics_profile.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>

namespace s4c::sim {
namespace {

std::atomic<bool> g_enabled{false};
std::mutex g_mutex;
PhysicsProfile g_sum;

// MuJoCo subtracts two readings of this clock; its unit is the profile's (seconds).
mjtNum MonotonicSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

void PhysicsProfile::Add(const PhysicsProfile& o) noexcept {
  for (int t = 0; t < mjNTIMER; ++t) {
    seconds[t] += o.seconds[t];
    calls[t] += o.calls[t];
  }
  substeps += o.substeps;
  contacts += o.contacts;
  constraint_rows += o.constraint_rows;
  solver_iterations += o.solver_iterations;
}

double PhysicsProfile::MicrosecondsPerSubstep(int timer) const noexcept {
  return substeps > 0 ? 1e6 * seconds[timer] / static_cast<double>(substeps) : 0.0;
}

const char* TimerName(int timer) noexcept {
  static const char* const kNames[mjNTIMER] = {
      "step",         "forward",        "inverse",           "position",   "velocity",
      "actuation",    "acceleration",   "constraint solver", "kinematics", "inertia",
      "collision",    "make constraints", "project constraints"};
  return timer >= 0 && timer < mjNTIMER ? kNames[timer] : "?";
}

std::string PhysicsProfile::Table() const {
  std::string out;
  char line[160];
  const double step = MicrosecondsPerSubstep(mjTIMER_STEP);
  // Parents first, their parts indented: step > position > kinematics ..., velocity, ...
  const int order[] = {mjTIMER_STEP,         mjTIMER_POSITION,      mjTIMER_POS_KINEMATICS, mjTIMER_POS_INERTIA,
                       mjTIMER_POS_COLLISION, mjTIMER_POS_MAKE,     mjTIMER_POS_PROJECT,    mjTIMER_VELOCITY,
                       mjTIMER_ACTUATION,    mjTIMER_ACCELERATION, mjTIMER_CONSTRAINT};
  for (const int t : order) {
    const bool part = t >= mjTIMER_POS_KINEMATICS;
    const bool stage = t != mjTIMER_STEP && !part;
    std::snprintf(line, sizeof(line), "%-24s %8.3f us %6.1f %%\n",
                  (std::string(part ? "    " : stage ? "  " : "") + TimerName(t)).c_str(), MicrosecondsPerSubstep(t),
                  step > 0 ? 100.0 * MicrosecondsPerSubstep(t) / step : 0.0);
    out += line;
  }
  const double n = substeps > 0 ? static_cast<double>(substeps) : 1.0;
  std::snprintf(line, sizeof(line), "per substep: %.2f contacts, %.2f constraint rows, %.2f solver iterations (%lld substeps)\n",
                contacts / n, constraint_rows / n, solver_iterations / n, static_cast<long long>(substeps));
  out += line;
  return out;
}

void EnablePhysicsProfile(bool on) noexcept {
  g_enabled = on;
  mjcb_time = on ? MonotonicSeconds : nullptr;
}

bool PhysicsProfileEnabled() noexcept { return g_enabled; }

PhysicsProfile TakePhysicsProfile() {
  std::lock_guard<std::mutex> lock(g_mutex);
  PhysicsProfile p = g_sum;
  g_sum = PhysicsProfile{};
  return p;
}

void AddPhysicsProfile(const PhysicsProfile& profile) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_sum.Add(profile);
}

}  // namespace s4c::sim

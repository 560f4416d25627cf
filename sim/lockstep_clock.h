#pragma once
// The sim's clock: each Tick integrates the MuJoCo world over one control period, holding the
// torques the run loop has just written (World::Step). A run loop on this clock is the lockstep
// simulation: every arm's controller runs once per 2 ms of simulated time, however long the
// physics takes.

#include <s4c/controller/run/clock.h>
#include <s4c/sim/world.h>

namespace s4c::sim {

class LockstepClock final : public Clock {
 public:
  explicit LockstepClock(World& world) : world_(world) {}
  double period() const noexcept override { return world_.control_period(); }
  double now() const noexcept override { return world_.time(); }
  /// World::Step: kFault after a refused input or an unstable simulation (the arms then hold).
  Status Tick() noexcept override { return world_.Step(); }
  std::string DescribeFault() const override { return world_.DescribeFault(); }

 private:
  World& world_;
};

}  // namespace s4c::sim

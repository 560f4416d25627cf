#pragma once
// The clock seam: what says when the next control cycle starts. The run loop calls Tick() once
// per cycle, after every torque has been written:
//   - the sim's lockstep clock (sim/lockstep_clock.h) integrates MuJoCo over the period;
//   - the fake arm's clock (fake_arm.h) integrates the fake arms;
//   - a hardware clock waits for the next absolute deadline, or is driven from outside by
//     libbarrett's execution manager (the deployment).

#include <s4c/controller/common.h>

#include <string>

namespace s4c {

class Clock {
 public:
  virtual ~Clock() = default;
  /// Control period [s].
  virtual double period() const noexcept = 0;
  /// Time of the current cycle's start [s].
  virtual double now() const noexcept = 0;
  /// Ends the current cycle and starts the next. Returns kOk, or kFault when the time base
  /// failed (the simulation went unstable, a deadline was missed by more than allowed); the
  /// clock then made every arm hold. Real-time safe.
  virtual Status Tick() noexcept = 0;
  /// What made Tick return kFault, in words (the sim: which input was refused or what went
  /// unstable, and when), "" if nothing or unknown. Configure time (may allocate).
  virtual std::string DescribeFault() const { return ""; }
};

}  // namespace s4c

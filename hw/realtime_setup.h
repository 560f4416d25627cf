#pragma once
// What the per-arm program's real-time thread asks of the machine before its first cycle:
//   1. pinned to one CPU (default: the last one the process may use), so the cache stays warm
//      and the scheduler does not migrate it mid-cycle;
//   2. its memory locked (mlockall(MCL_CURRENT | MCL_FUTURE)) and its stack prefaulted, so no
//      page fault lands inside a cycle;
//   3. SCHED_FIFO at a priority (default 80: above the kernel's threaded interrupts at 50, below
//      the watchdogs at 99), so only higher real-time work preempts it.
// Each step the machine refuses is recorded with its errno, and ONE warning line names all of
// them and how to grant them; the loop then runs best-effort (the clock still keeps absolute
// deadlines and counts what the missing guarantees cost). `scheduling: false` skips step 3 on
// purpose (tests on a shared machine, where a runaway SCHED_FIFO thread would starve it).
// Configure time: call it once, from the thread that will run the loop.

#include <s4c/hw/realtime_clock.h>

#include <cstdio>
#include <string>
#include <vector>

namespace s4c::hw {

/// What RealTimeSetup::Apply obtained.
struct RealTimeReport {
  int cpu = -1;                 ///< the CPU the thread was pinned to; -1: not pinned
  bool memory_locked = false;   ///< mlockall succeeded (and the stack was prefaulted)
  bool scheduled = false;       ///< the thread runs SCHED_FIFO
  int priority = 0;             ///< its SCHED_FIFO priority when scheduled
  std::vector<std::string> refused;  ///< one entry per refused step: "what: errno text"
  /// The one warning line (empty when nothing was refused).
  std::string warning;
  bool best_effort() const noexcept { return !refused.empty(); }
};

class RealTimeSetup {
 public:
  /// Validates `config` (throws FieldError).
  explicit RealTimeSetup(const RealTimeConfig& config);

  /// The stack prefaulted after locking memory [bytes].
  static constexpr std::size_t kStackPrefault = 256 * 1024;

  /// Applies the steps to the calling thread, in the order above. Writes the warning line (if
  /// any) to `warnings` (nullptr: nowhere; it is in the report either way). Never throws for
  /// a refusal.
  RealTimeReport Apply(std::FILE* warnings = stderr) const;

 private:
  RealTimeConfig config_;
};

/// The highest-numbered CPU the calling thread may run on (its affinity mask), or -1.
int LastAllowedCpu();

}  // namespace s4c::hw

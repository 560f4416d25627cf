#pragma once
// The hardware clock: the per-arm program's control cycles start on a regular grid of absolute
// deadlines on CLOCK_MONOTONIC (clock_nanosleep with TIMER_ABSTIME). Absolute, because a relative
// sleep of one period after the work would stretch every cycle by the work and the wake-up
// latency, and the 500 Hz of the controller's filters and differentiators would drift.
//
// Cycle k is scheduled at start + k * period. now() is that scheduled time, so a log is on a
// regular grid whatever the wake-up jitter; wake_time() is when the cycle actually began.
// Tick() measures, per cycle:
//   - lateness = actual wake - scheduled start (what the operating system adds);
//   - work     = Tick() - actual wake (what the cycle's own code took);
//   - an overrun when the work ended after the next cycle's scheduled start;
//   - when the work ended more than a whole period after that start, the missed cycles are
//     skipped instead of run back to back (a burst of catch-up cycles would feed the
//     controller a cluster of samples 0 s apart): the next cycle is the newest one of the grid
//     that is already due, and the cycles jumped over are counted.
// Tick() returns kFault only when a cycle's lateness exceeds `fault_lateness`; unset (the
// default), lateness never faults and is only counted.
//
// Statistics are kept in preallocated histograms: Tick() is real-time safe (no allocation, no
// lock, no I/O, no exception). Summary() is configure time.

#include <s4c/controller/run/clock.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace s4c::hw {

/// The `realtime:` block of a deployment file: the clock's period and fault bound, and how the
/// program's real-time thread is set up (hw/realtime_setup.h).
struct RealTimeConfig {
  double period = 0.002;                ///< control period [s] (500 Hz, the WAM's bus rate)
  std::optional<double> fault_lateness;  ///< [s]; a cycle that starts later faults. Unset: never
  bool scheduling = true;               ///< request SCHED_FIFO; false on a shared machine (tests)
  int priority = 80;                    ///< SCHED_FIFO priority, 1..99
  int cpu = -1;                         ///< CPU to pin the thread to; -1: the last online core
  bool lock_memory = true;              ///< mlockall(MCL_CURRENT | MCL_FUTURE) and prefault the stack

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("period", &period);                  // [s], > 0
    a->Visit("fault_lateness", &fault_lateness);  // [s], > 0; absent: lateness never faults
    a->Visit("scheduling", &scheduling);          // SCHED_FIFO at `priority`
    a->Visit("priority", &priority);              // 1..99
    a->Visit("cpu", &cpu);                        // >= 0, or -1 for the last core
    a->Visit("lock_memory", &lock_memory);        // mlockall and stack prefault
  }
  /// Throws FieldError on a period outside (0, 1] s, a fault_lateness <= 0, a priority outside
  /// 1..99 or a cpu below -1. (Whether the machine has that CPU is the setup's to find out.)
  void Validate() const;
};

/// Counts of durations in 1 us bins from 0 to 20 ms, plus an overflow bin and the exact
/// maximum. Built once (allocates); Add is real-time safe.
class DurationHistogram {
 public:
  static constexpr std::int64_t kBinNs = 1000;  ///< bin width [ns]
  static constexpr int kBins = 20000;           ///< 20 ms of 1 us bins; beyond: overflow

  DurationHistogram();
  /// Counts one duration [ns]; negative durations count in the first bin. Real-time safe.
  void Add(std::int64_t ns) noexcept;
  void Clear() noexcept;
  std::uint64_t count() const noexcept { return count_; }
  std::uint64_t overflow() const noexcept { return counts_[kBins]; }
  /// Exact largest duration added [s]; 0 before any.
  double max() const noexcept { return static_cast<double>(max_ns_) * 1e-9; }
  /// Exact mean [s]; 0 before any.
  double mean() const noexcept;
  /// The p-quantile (0 < p <= 1) [s]: the upper edge of the bin holding the ceil(p n)-th
  /// smallest duration, capped by the exact maximum (so at most 1 us above the true value,
  /// never below it; beyond 20 ms, the maximum). 0 before any.
  double Quantile(double p) const noexcept;

 private:
  std::vector<std::uint64_t> counts_;  // kBins + 1
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
  long double sum_ns_ = 0;
};

/// What a run's timing was, for a report. Configure time.
struct RealTimeSummary {
  double period = 0;                  ///< [s]
  std::uint64_t cycles = 0;           ///< cycles started after the first
  std::uint64_t overruns = 0;         ///< cycles whose work ended after the next start
  std::uint64_t skipped = 0;          ///< cycles of the grid jumped over
  std::uint64_t faults = 0;           ///< cycles later than fault_lateness
  double lateness_median = 0, lateness_p99 = 0, lateness_p999 = 0, lateness_max = 0, lateness_mean = 0;  ///< [s]
  double work_median = 0, work_p99 = 0, work_p999 = 0, work_max = 0, work_mean = 0;                      ///< [s]
  /// One printable paragraph, times in us.
  std::string Text() const;
  /// A JSON object (times in s).
  std::string Json() const;
};

class RealTimeClock final : public Clock {
 public:
  /// Validates `config` (throws FieldError) and starts the clock now (cycle 0 is due now).
  explicit RealTimeClock(const RealTimeConfig& config);

  /// Restarts the grid now: cycle 0 is due now, the statistics are cleared. Call it from the
  /// real-time thread just before the loop's first cycle. Real-time safe.
  void Start() noexcept;

  double period() const noexcept override { return period_s_; }
  /// The current cycle's scheduled start, since Start() [s]: a multiple of the period.
  double now() const noexcept override;
  /// When the current cycle actually began, since Start() [s] (>= now()).
  double wake_time() const noexcept;
  /// Ends the current cycle (its work time is measured now), sleeps until the next cycle's
  /// absolute deadline and starts it. kFault when that cycle started more than fault_lateness
  /// late, else kOk. Real-time safe.
  Status Tick() noexcept override;

  /// For a loop paced from outside (a backend whose arm drives the cycle, e.g. libbarrett's
  /// execution manager): the current cycle started now. The first call after Start() puts the
  /// grid's cycle 0 here; later calls move to the cycle now due (counting the ones jumped over
  /// as skipped) and measure the lateness against it, so the summary reads as for Tick. Nothing
  /// sleeps and nothing faults: the pacer owns the deadline. Real-time safe.
  void Observe() noexcept;
  /// The current cycle's work ended now (the paced-from-outside counterpart of Tick's first
  /// half): its work time, and an overrun when it ended after the next cycle was due.
  void EndWork() noexcept;

  /// CLOCK_MONOTONIC time of the current cycle's scheduled start [ns] (MonotonicNanoseconds).
  std::int64_t deadline_ns() const noexcept { return start_ns_ + static_cast<std::int64_t>(cycle_) * period_ns_; }
  /// The current cycle's index on the grid (counts skipped cycles too).
  std::uint64_t cycle() const noexcept { return cycle_; }
  std::uint64_t overruns() const noexcept { return overruns_; }
  std::uint64_t skipped() const noexcept { return skipped_; }
  std::uint64_t faults() const noexcept { return faults_; }
  /// The current cycle's lateness [s]; the last finished cycle's work time [s].
  double last_lateness() const noexcept { return static_cast<double>(last_lateness_ns_) * 1e-9; }
  double last_work() const noexcept { return static_cast<double>(last_work_ns_) * 1e-9; }
  const DurationHistogram& lateness() const noexcept { return lateness_; }
  const DurationHistogram& work() const noexcept { return work_; }
  /// Configure time (allocates).
  RealTimeSummary Summary() const;

 private:
  std::int64_t period_ns_;
  double period_s_;
  std::int64_t fault_ns_;  // INT64_MAX: never
  std::int64_t start_ns_ = 0, wake_ns_ = 0;
  std::uint64_t cycle_ = 0, overruns_ = 0, skipped_ = 0, faults_ = 0;
  std::int64_t last_lateness_ns_ = 0, last_work_ns_ = 0;
  bool observed_ = false;  // Observe() has placed the grid since Start()
  DurationHistogram lateness_, work_;
};

/// CLOCK_MONOTONIC [ns]. Real-time safe (vDSO).
std::int64_t MonotonicNanoseconds() noexcept;

}  // namespace s4c::hw

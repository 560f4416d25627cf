#include <s4c/hw/realtime_clock.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>

namespace s4c::hw {

namespace {

constexpr std::int64_t kNsPerS = 1000000000;

timespec ToTimespec(std::int64_t ns) noexcept {
  timespec ts;
  ts.tv_sec = static_cast<time_t>(ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(ns % kNsPerS);
  return ts;
}

}  // namespace

std::int64_t MonotonicNanoseconds() noexcept {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

void RealTimeConfig::Validate() const {
  if (!(period > 0.0) || !(period <= 1.0))
    throw FieldError(&period, "realtime: period", "expected 0 < period <= 1 s, found " + FormatNumber(period));
  if (fault_lateness && !(*fault_lateness > 0.0))
    throw FieldError(&fault_lateness, "realtime: fault_lateness",
                     "expected > 0 s (or no key: never fault), found " + FormatNumber(*fault_lateness));
  if (priority < 1 || priority > 99)
    throw FieldError(&priority, "realtime: priority", "expected 1..99, found " + std::to_string(priority));
  if (cpu < -1)
    throw FieldError(&cpu, "realtime: cpu", "expected a CPU number >= 0 or -1 (the last core), found " + std::to_string(cpu));
}

// --- DurationHistogram ---------------------------------------------------------------------

DurationHistogram::DurationHistogram() : counts_(kBins + 1, 0) {}

void DurationHistogram::Add(std::int64_t ns) noexcept {
  if (ns < 0) ns = 0;
  const std::int64_t bin = ns / kBinNs;
  ++counts_[static_cast<std::size_t>(bin < kBins ? bin : kBins)];
  ++count_;
  if (ns > max_ns_) max_ns_ = ns;
  sum_ns_ += static_cast<long double>(ns);
}

void DurationHistogram::Clear() noexcept {
  for (auto& c : counts_) c = 0;
  count_ = 0;
  max_ns_ = 0;
  sum_ns_ = 0;
}

double DurationHistogram::mean() const noexcept {
  return count_ == 0 ? 0.0 : static_cast<double>(sum_ns_ / static_cast<long double>(count_)) * 1e-9;
}

double DurationHistogram::Quantile(double p) const noexcept {
  if (count_ == 0) return 0.0;
  if (!(p > 0.0)) p = std::numeric_limits<double>::min();
  if (p > 1.0) p = 1.0;
  // The rank in 1..n of the sample that is the p-quantile.
  auto rank = static_cast<std::uint64_t>(std::ceil(p * static_cast<double>(count_)));
  if (rank < 1) rank = 1;
  if (rank > count_) rank = count_;
  std::uint64_t seen = 0;
  for (int i = 0; i < kBins; ++i) {
    seen += counts_[static_cast<std::size_t>(i)];
    if (seen >= rank) {
      const std::int64_t upper = (static_cast<std::int64_t>(i) + 1) * kBinNs;
      return static_cast<double>(upper < max_ns_ ? upper : max_ns_) * 1e-9;
    }
  }
  return max();  // in the overflow bin: only the maximum is known
}

// --- RealTimeSummary -----------------------------------------------------------------------

std::string RealTimeSummary::Text() const {
  char buffer[768];
  std::snprintf(buffer, sizeof buffer,
                "%llu cycles of %.3f ms: lateness median %.1f us, p99 %.1f us, p99.9 %.1f us, max %.1f us "
                "(mean %.1f us); work median %.1f us, p99 %.1f us, p99.9 %.1f us, max %.1f us; "
                "%llu overruns, %llu skipped cycles, %llu late faults",
                static_cast<unsigned long long>(cycles), period * 1e3, lateness_median * 1e6, lateness_p99 * 1e6,
                lateness_p999 * 1e6, lateness_max * 1e6, lateness_mean * 1e6, work_median * 1e6, work_p99 * 1e6,
                work_p999 * 1e6, work_max * 1e6, static_cast<unsigned long long>(overruns),
                static_cast<unsigned long long>(skipped), static_cast<unsigned long long>(faults));
  return buffer;
}

std::string RealTimeSummary::Json() const {
  char buffer[1024];
  std::snprintf(buffer, sizeof buffer,
                "{\"period\": %.9g, \"cycles\": %llu, \"overruns\": %llu, \"skipped\": %llu, \"faults\": %llu, "
                "\"lateness\": {\"median\": %.9g, \"p99\": %.9g, \"p999\": %.9g, \"max\": %.9g, \"mean\": %.9g}, "
                "\"work\": {\"median\": %.9g, \"p99\": %.9g, \"p999\": %.9g, \"max\": %.9g, \"mean\": %.9g}}",
                period, static_cast<unsigned long long>(cycles), static_cast<unsigned long long>(overruns),
                static_cast<unsigned long long>(skipped), static_cast<unsigned long long>(faults), lateness_median,
                lateness_p99, lateness_p999, lateness_max, lateness_mean, work_median, work_p99, work_p999, work_max,
                work_mean);
  return buffer;
}

// --- RealTimeClock -------------------------------------------------------------------------

RealTimeClock::RealTimeClock(const RealTimeConfig& config)
    : period_ns_((config.Validate(), static_cast<std::int64_t>(std::llround(config.period * 1e9)))),
      period_s_(static_cast<double>(period_ns_) * 1e-9),
      fault_ns_(config.fault_lateness ? static_cast<std::int64_t>(std::llround(*config.fault_lateness * 1e9))
                                      : std::numeric_limits<std::int64_t>::max()) {
  Start();
}

void RealTimeClock::Start() noexcept {
  start_ns_ = wake_ns_ = MonotonicNanoseconds();
  cycle_ = overruns_ = skipped_ = faults_ = 0;
  last_lateness_ns_ = last_work_ns_ = 0;
  observed_ = false;
  lateness_.Clear();
  work_.Clear();
}

double RealTimeClock::now() const noexcept {
  return static_cast<double>(static_cast<std::int64_t>(cycle_) * period_ns_) * 1e-9;
}

double RealTimeClock::wake_time() const noexcept { return static_cast<double>(wake_ns_ - start_ns_) * 1e-9; }

Status RealTimeClock::Tick() noexcept {
  const std::int64_t done = MonotonicNanoseconds();
  last_work_ns_ = done - wake_ns_;
  work_.Add(last_work_ns_);

  std::uint64_t next = cycle_ + 1;
  std::int64_t deadline = start_ns_ + static_cast<std::int64_t>(next) * period_ns_;
  if (done > deadline) {
    ++overruns_;
    // Late by more than a whole period: jump to the newest cycle already due.
    const std::int64_t behind = (done - deadline) / period_ns_;
    if (behind > 0) {
      next += static_cast<std::uint64_t>(behind);
      skipped_ += static_cast<std::uint64_t>(behind);
      deadline += behind * period_ns_;
    }
  }

  const timespec ts = ToTimespec(deadline);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  wake_ns_ = MonotonicNanoseconds();
  cycle_ = next;
  last_lateness_ns_ = wake_ns_ - deadline;
  lateness_.Add(last_lateness_ns_);
  if (last_lateness_ns_ > fault_ns_) {
    ++faults_;
    return Status::kFault;
  }
  return Status::kOk;
}

void RealTimeClock::Observe() noexcept {
  const std::int64_t now = MonotonicNanoseconds();
  if (!observed_) {
    // The pacer's phase is not ours to choose: the grid starts at its first cycle.
    start_ns_ = wake_ns_ = now;
    observed_ = true;
    return;
  }
  std::uint64_t next = cycle_ + 1;
  std::int64_t deadline = start_ns_ + static_cast<std::int64_t>(next) * period_ns_;
  const std::int64_t behind = (now - deadline) / period_ns_;
  if (behind > 0) {
    next += static_cast<std::uint64_t>(behind);
    skipped_ += static_cast<std::uint64_t>(behind);
    deadline += behind * period_ns_;
  }
  wake_ns_ = now;
  cycle_ = next;
  // A pacer a little ahead of our grid (its clock's rate, its timer's phase) is not late.
  last_lateness_ns_ = std::max<std::int64_t>(0, now - deadline);
  lateness_.Add(last_lateness_ns_);
}

void RealTimeClock::EndWork() noexcept {
  const std::int64_t done = MonotonicNanoseconds();
  last_work_ns_ = done - wake_ns_;
  work_.Add(last_work_ns_);
  if (done > start_ns_ + static_cast<std::int64_t>(cycle_ + 1) * period_ns_) ++overruns_;
}

RealTimeSummary RealTimeClock::Summary() const {
  RealTimeSummary s;
  s.period = period_s_;
  s.cycles = lateness_.count();
  s.overruns = overruns_;
  s.skipped = skipped_;
  s.faults = faults_;
  s.lateness_median = lateness_.Quantile(0.5);
  s.lateness_p99 = lateness_.Quantile(0.99);
  s.lateness_p999 = lateness_.Quantile(0.999);
  s.lateness_max = lateness_.max();
  s.lateness_mean = lateness_.mean();
  s.work_median = work_.Quantile(0.5);
  s.work_p99 = work_.Quantile(0.99);
  s.work_p999 = work_.Quantile(0.999);
  s.work_max = work_.max();
  s.work_mean = work_.mean();
  return s;
}

}  // namespace s4c::hw

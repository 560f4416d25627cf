// The hardware clock (hw/realtime_clock.h): cycles keep to an absolute 2 ms grid under a 1 ms
// workload, a 10 ms stall skips the missed cycles instead of bursting through them, lateness
// faults only past the configured bound, the histogram's quantiles agree with a sorted sample,
// and Tick allocates nothing. Bounds are lenient: the machine running the tests is shared and
// nothing here runs at real-time priority.

#include <s4c/hw/realtime_clock.h>
#include "tests/support/alloc_guard.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <ctime>
#include <chrono>
#include <cmath>
#include <random>
#include <thread>
#include <vector>

namespace s4c::hw {
namespace {

using ::testing::HasSubstr;

void Sleep(double seconds) { std::this_thread::sleep_for(std::chrono::duration<double>(seconds)); }

// Sleeps until `seconds` after the clock's current deadline (absolute, so that a loaded
// machine's wake-up delay adds to the stall once, and is then known).
void StallUntil(const RealTimeClock& clock, double seconds) {
  const std::int64_t until = clock.deadline_ns() + static_cast<std::int64_t>(seconds * 1e9);
  timespec ts{static_cast<time_t>(until / 1000000000), static_cast<long>(until % 1000000000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

TEST(RealTimeClock, KeepsAnAbsoluteGridUnderAOneMillisecondWorkload) {
  RealTimeClock clock(RealTimeConfig{});
  ASSERT_EQ(clock.period(), 0.002);
  clock.Start();
  const int kCycles = 500;
  // The test's own time base: how far each cycle's start is from where a 2 ms grid from the
  // first cycle puts it. Relative sleeps (one period after the work) would drift by >= 1 ms
  // per cycle, 500 ms by the end.
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<double> offset;
  for (int k = 0; k < kCycles; ++k) {
    Sleep(0.001);  // the workload; a sleep overshoots, which a relative deadline would accumulate
    ASSERT_EQ(clock.Tick(), Status::kOk);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    offset.push_back(elapsed - static_cast<double>(clock.cycle()) * 0.002);
    EXPECT_GE(clock.wake_time(), clock.now());
  }
  // The mean period over the run, from the median offset of its last 100 cycles (a median, so
  // that one late wake-up on a loaded machine does not decide it).
  const double end_offset = Median(std::vector<double>(offset.end() - 100, offset.end()));
  const double mean_period = 0.002 + end_offset / static_cast<double>(clock.cycle());
  EXPECT_NEAR(mean_period, 0.002, 0.002 * 0.01);
  // And each cycle starts near its grid point: a sleep of one period counted from the work's
  // end, even one that renumbers its cycles onto the grid, starts them 1 ms or more late.
  EXPECT_LT(Median(offset), 0.0005);
  // (On a loaded machine the 1 ms sleep sometimes overshoots a whole period: those cycles are
  // skipped, and counted.)
  EXPECT_EQ(clock.cycle(), static_cast<std::uint64_t>(kCycles) + clock.skipped());
  // now() is the grid, exactly.
  EXPECT_DOUBLE_EQ(clock.now(), static_cast<double>(clock.cycle()) * 0.002);

  const RealTimeSummary s = clock.Summary();
  EXPECT_EQ(s.cycles, static_cast<std::uint64_t>(kCycles));
  EXPECT_GE(s.work_median, 0.001);  // the 1 ms sleep at least
  EXPECT_LT(s.work_median, 0.002);
  EXPECT_LT(s.lateness_median, 0.001);
  EXPECT_LE(s.lateness_median, s.lateness_p99);
  EXPECT_LE(s.lateness_p99, s.lateness_p999);
  EXPECT_LE(s.lateness_p999, s.lateness_max);
  EXPECT_THAT(s.Text(), HasSubstr("500 cycles of 2.000 ms"));
  EXPECT_THAT(s.Json(), HasSubstr("\"cycles\": 500"));
}

TEST(RealTimeClock, ATenMillisecondStallSkipsTheMissedCyclesInsteadOfBursting) {
  RealTimeClock clock(RealTimeConfig{});
  for (int k = 0; k < 5; ++k) ASSERT_EQ(clock.Tick(), Status::kOk);
  const std::uint64_t overruns = clock.overruns();
  const std::uint64_t before = clock.cycle(), skipped_before = clock.skipped();
  const std::int64_t next_deadline = clock.deadline_ns() + 2'000'000;
  const double late = clock.last_lateness();  // the work counts from the wake-up
  StallUntil(clock, 0.010);
  const std::int64_t done = MonotonicNanoseconds();
  ASSERT_EQ(clock.Tick(), Status::kOk);
  // The work ended 10 ms (plus the machine's delay) after cycle k's deadline: cycles k+1..k+4
  // (more if the delay was long) are past, and the newest of them due is run, at once.
  const std::uint64_t skipped = clock.skipped() - skipped_before;
  const auto behind = static_cast<std::uint64_t>((done - next_deadline) / 2'000'000);
  EXPECT_GE(skipped, 4u);
  EXPECT_GE(skipped, behind);
  EXPECT_LE(skipped, behind + 1);  // the Tick itself read the time a little later
  EXPECT_EQ(clock.cycle(), before + 1 + skipped);  // a burst would run cycle k+1, 8 ms late
  EXPECT_EQ(clock.overruns(), overruns + 1);
  EXPECT_GE(clock.last_work() + late, 0.010 - 1e-9);
  EXPECT_LE(clock.deadline_ns(), MonotonicNanoseconds());
  // Back on the grid: the next cycle sleeps to its deadline.
  ASSERT_EQ(clock.Tick(), Status::kOk);
  EXPECT_EQ(clock.cycle(), before + 2 + clock.skipped() - skipped_before);
  EXPECT_GE(clock.wake_time(), clock.now());
}

TEST(RealTimeClock, FaultsOnlyWhenLatenessExceedsTheBound) {
  RealTimeConfig config;
  config.fault_lateness = 0.0005;
  RealTimeClock bounded(config);
  RealTimeClock unbounded(RealTimeConfig{});
  // Work until 3 ms after a cycle's deadline: the next deadline (2 ms) is missed by about
  // 1 ms, less than a period, so that cycle starts at once, about 1 ms late: past the bound.
  // On a loaded machine a wake-up can be later still; whatever the lateness, Tick faults
  // exactly when it exceeds the bound.
  int faults = 0, inconsistent = 0;
  for (int k = 0; k < 5; ++k) {
    for (bool stall : {false, true}) {
      if (stall) StallUntil(bounded, 0.003);
      const bool fault = bounded.Tick() == Status::kFault;
      faults += fault;
      inconsistent += fault != (bounded.last_lateness() > 0.0005);
    }
  }
  EXPECT_GE(faults, 1);
  EXPECT_EQ(inconsistent, 0);
  EXPECT_EQ(bounded.faults(), static_cast<std::uint64_t>(faults));
  unbounded.Start();
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(unbounded.Tick(), Status::kOk);
    StallUntil(unbounded, 0.003);
    EXPECT_EQ(unbounded.Tick(), Status::kOk);  // unset: lateness is counted, never a fault
  }
  EXPECT_EQ(unbounded.faults(), 0u);
  EXPECT_GE(unbounded.overruns(), 3u);
}

TEST(RealTimeClock, StartRestartsTheGridAndTheStatistics) {
  RealTimeClock clock(RealTimeConfig{});
  for (int k = 0; k < 3; ++k) clock.Tick();
  clock.Start();
  EXPECT_EQ(clock.cycle(), 0u);
  EXPECT_EQ(clock.now(), 0.0);
  EXPECT_EQ(clock.lateness().count(), 0u);
  clock.Tick();
  EXPECT_EQ(clock.now(), 0.002);
}

TEST(RealTimeClock, TickAllocatesNothing) {
  if (!testing::kAllocationCounting) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  RealTimeClock clock(RealTimeConfig{});
  testing::NoAllocScope guard;
  for (int k = 0; k < 20; ++k) clock.Tick();
  EXPECT_EQ(guard.allocations(), 0);
}

TEST(RealTimeConfig, RefusesBadValuesByField) {
  auto refusal = [](RealTimeConfig c) {
    try {
      c.Validate();
    } catch (const FieldError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  RealTimeConfig c;
  EXPECT_EQ(refusal(c), "");
  c.period = 0;
  EXPECT_THAT(refusal(c), HasSubstr("realtime: period: expected 0 < period <= 1 s, found 0"));
  c = {};
  c.fault_lateness = -0.001;
  EXPECT_THAT(refusal(c), HasSubstr("realtime: fault_lateness: expected > 0 s"));
  c = {};
  c.priority = 100;
  EXPECT_THAT(refusal(c), HasSubstr("realtime: priority: expected 1..99, found 100"));
  c = {};
  c.cpu = -2;
  EXPECT_THAT(refusal(c), HasSubstr("realtime: cpu: expected a CPU number >= 0 or -1"));
  c = {};
  c.period = std::nan("");
  EXPECT_THROW(RealTimeClock{c}, FieldError);
}

// The histogram against the exact order statistics of a seeded sample: within one bin (1 us)
// above, never below; the overflow region reports the exact maximum.
TEST(DurationHistogram, QuantilesMatchTheSortedSampleWithinOneBin) {
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> d(std::log(60e3), 0.8);  // ~60 us median, long tail [ns]
  std::vector<std::int64_t> sample;
  for (int i = 0; i < 20000; ++i) sample.push_back(static_cast<std::int64_t>(d(rng)));
  sample.push_back(25'000'000);  // 25 ms: overflow
  sample.push_back(19'999'999);  // last bin
  DurationHistogram h;
  for (std::int64_t v : sample) h.Add(v);
  std::sort(sample.begin(), sample.end());
  const auto n = static_cast<double>(sample.size());
  for (double p : {0.01, 0.25, 0.5, 0.9, 0.99, 0.999}) {
    const std::size_t rank = static_cast<std::size_t>(std::ceil(p * n));
    const double exact = static_cast<double>(sample[rank - 1]) * 1e-9;
    EXPECT_GE(h.Quantile(p), exact) << "p = " << p;
    EXPECT_LE(h.Quantile(p), exact + 1e-6) << "p = " << p;
  }
  EXPECT_EQ(h.count(), sample.size());
  EXPECT_EQ(h.overflow(), 1u);
  EXPECT_DOUBLE_EQ(h.max(), 0.025);
  EXPECT_DOUBLE_EQ(h.Quantile(1.0), 0.025);
  long double sum = 0;
  for (std::int64_t v : sample) sum += v;
  EXPECT_NEAR(h.mean(), static_cast<double>(sum / sample.size()) * 1e-9, 1e-12);
  h.Clear();
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.Quantile(0.5), 0.0);
}

}  // namespace
}  // namespace s4c::hw

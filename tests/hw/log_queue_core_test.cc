// The real-time thread's log path (hw/log_queue.h): the ring keeps order and loses nothing
// across threads when its consumer keeps up, counts what it refuses when the consumer stalls,
// and the writer's file holds exactly the rows pushed; a full disk is an error. CI runs this
// file under ThreadSanitizer too (.ci/run).

#include <s4c/hw/log_queue.h>
#include "tests/support/alloc_guard.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace s4c::hw {
namespace {

using ::testing::HasSubstr;

// A record whose fields all derive from its sequence number, so a torn copy shows.
struct Sample {
  std::uint64_t sequence;
  double values[6];
};

Sample MakeSample(std::uint64_t i) {
  Sample s{i, {}};
  for (int j = 0; j < 6; ++j) s.values[j] = static_cast<double>(i) * (j + 1) + 0.25;
  return s;
}

bool Consistent(const Sample& s) {
  for (int j = 0; j < 6; ++j)
    if (s.values[j] != static_cast<double>(s.sequence) * (j + 1) + 0.25) return false;
  return true;
}

TEST(SpscQueue, RefusesACapacityThatIsNotAPowerOfTwo) {
  EXPECT_THROW(SpscQueue<Sample>(100), ConfigError);
  EXPECT_THROW(SpscQueue<Sample>(1), ConfigError);
  try {
    SpscQueue<Sample> q(100);
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "log queue: capacity: expected a power of two >= 2, found 100");
  }
}

TEST(SpscQueue, KeepsOrderAcrossManyWrapsOnOneThread) {
  SpscQueue<Sample> q(8);
  std::uint64_t next_in = 0, next_out = 0;
  Sample s;
  for (int round = 0; round < 1000; ++round) {
    for (int k = 0; k < 1 + round % 8; ++k) ASSERT_TRUE(q.Push(MakeSample(next_in++)));
    while (q.Pop(&s)) {
      ASSERT_EQ(s.sequence, next_out++);
      ASSERT_TRUE(Consistent(s));
    }
  }
  EXPECT_EQ(next_out, next_in);
  EXPECT_EQ(q.dropped(), 0u);
}

TEST(SpscQueue, CountsDropsWhileTheConsumerIsStalled) {
  SpscQueue<Sample> q(64);
  int refused = 0;
  for (std::uint64_t i = 0; i < 164; ++i) refused += !q.Push(MakeSample(i));
  EXPECT_EQ(refused, 100);
  EXPECT_EQ(q.dropped(), 100u);
  // The first 64 are kept, in order; the newest were the ones refused.
  Sample s;
  for (std::uint64_t i = 0; i < 64; ++i) {
    ASSERT_TRUE(q.Pop(&s));
    EXPECT_EQ(s.sequence, i);
  }
  EXPECT_FALSE(q.Pop(&s));
  EXPECT_TRUE(q.Push(MakeSample(500)));  // room again
  EXPECT_EQ(q.dropped(), 100u);
}

// Two threads, more than a million records: every record arrives once, in order, intact.
// The producer retries a refused push (so the consumer "keeps up" by definition) and the
// number of retries is exactly the drop count.
TEST(SpscQueue, LosesNothingAcrossThreadsWhenTheConsumerKeepsUp) {
  constexpr std::uint64_t kRecords = 1'200'000;
  SpscQueue<Sample> q(1024);
  std::uint64_t retries = 0;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kRecords; ++i)
      while (!q.Push(MakeSample(i))) {
        ++retries;
        std::this_thread::yield();
      }
  });
  std::uint64_t received = 0, out_of_order = 0, torn = 0;
  Sample s;
  while (received < kRecords) {
    if (!q.Pop(&s)) {
      std::this_thread::yield();
      continue;
    }
    out_of_order += s.sequence != received;
    torn += !Consistent(s);
    ++received;
  }
  producer.join();
  EXPECT_EQ(out_of_order, 0u);
  EXPECT_EQ(torn, 0u);
  EXPECT_FALSE(q.Pop(&s));
  EXPECT_EQ(q.pushed(), kRecords);
  EXPECT_EQ(q.dropped(), retries);
}

TEST(SpscQueue, PushAndPopAllocateNothing) {
  if (!testing::kAllocationCounting) GTEST_SKIP() << "allocation counting is off under a sanitizer";
  SpscQueue<Sample> q(16);
  Sample s;
  testing::NoAllocScope guard;
  for (std::uint64_t i = 0; i < 100; ++i) {
    q.Push(MakeSample(i));
    if (i % 3 == 0) q.Pop(&s);
  }
  EXPECT_EQ(guard.allocations(), 0);
}

std::string TempPath(const std::string& name) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir && *dir ? dir : "/tmp") + "/s4c_log_queue_" + std::to_string(getpid()) + "_" + name;
}

std::vector<std::string> ReadLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The file is the header and then every pushed row, values exact (%.17g reads back as the
// same double), when the producer runs at a pace the writer keeps up with.
TEST(LogWriter, TheFileHoldsEveryRowPushedExactly) {
  const std::string path = TempPath("exact.csv");
  constexpr int kRows = 100'000;
  LogWriterReport report;
  {
    // 200 000 rows/s at most, 400 times the arm's rate; the queue holds 0.3 s of them.
    LogWriter writer(path, {"t", "q1", "tau1"}, 1u << 16);
    int refused = 0;
    std::thread producer([&] {
      for (int i = 0; i < kRows; ++i) {
        const double row[3] = {i * 0.002, std::sin(i * 1e-3) / 3.0, -1.0 / (i + 1)};
        refused += !writer.Push(row, 3);
        if (i % 1000 == 999) std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    });
    producer.join();
    EXPECT_EQ(refused, 0);
    const double wrong[2] = {1, 2};
    EXPECT_FALSE(writer.Push(wrong, 2));
    report = writer.Close();
  }
  EXPECT_EQ(report.written, static_cast<std::uint64_t>(kRows));
  EXPECT_EQ(report.dropped, 0u);
  EXPECT_EQ(report.refused, 1u);
  const std::vector<std::string> lines = ReadLines(path);
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(kRows) + 1);
  EXPECT_EQ(lines[0], "t,q1,tau1");
  int mismatches = 0;
  for (int i = 0; i < kRows; ++i) {
    const double expected[3] = {i * 0.002, std::sin(i * 1e-3) / 3.0, -1.0 / (i + 1)};
    const char* p = lines[static_cast<std::size_t>(i) + 1].c_str();
    for (int j = 0; j < 3; ++j) {
      char* end = nullptr;
      mismatches += std::strtod(p, &end) != expected[j];
      p = end + (j < 2 ? 1 : 0);
    }
  }
  EXPECT_EQ(mismatches, 0);
  std::remove(path.c_str());
}

// A tiny queue and a producer far faster than the disk: the rows refused are counted, and the
// rows in the file are exactly the ones reported written, still in order.
TEST(LogWriter, RowsRefusedByAFullQueueAreCountedAndTheRestKeepOrder) {
  const std::string path = TempPath("drops.csv");
  constexpr int kRows = 100'000;
  LogWriter writer(path, {"i"}, 4);
  int refused = 0;
  for (int i = 0; i < kRows; ++i) {
    const double v = i;
    refused += !writer.Push(&v, 1);
  }
  const LogWriterReport report = writer.Close();
  EXPECT_GT(report.dropped, 0u);
  EXPECT_EQ(report.dropped, static_cast<std::uint64_t>(refused));
  EXPECT_EQ(report.written + report.dropped, static_cast<std::uint64_t>(kRows));
  const std::vector<std::string> lines = ReadLines(path);
  ASSERT_EQ(lines.size(), report.written + 1);
  double last = -1;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const double v = std::strtod(lines[k].c_str(), nullptr);
    ASSERT_GT(v, last) << "line " << k;
    last = v;
  }
  std::remove(path.c_str());
}

TEST(LogWriter, AFullDiskIsAnError) {
  if (access("/dev/full", W_OK) != 0) GTEST_SKIP() << "no /dev/full";
  LogWriter writer("/dev/full", {"a", "b"});
  for (int i = 0; i < 10000; ++i) {
    const double row[2] = {1.0 * i, 2.0};
    writer.Push(row, 2);
    if (i % 1000 == 999) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  try {
    writer.Close();
    ADD_FAILURE() << "Close() succeeded on a full disk";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("/dev/full: writing the log failed after"));
    EXPECT_THAT(e.what(), HasSubstr("No space left on device"));
  }
  EXPECT_NO_THROW(writer.Close());  // reported once
}

TEST(LogWriter, RefusesAFileItCannotCreate) {
  try {
    LogWriter writer("/nonexistent-dir/log.csv", {"a"});
    ADD_FAILURE() << "created a file in a missing folder";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent-dir/log.csv: cannot create"));
    EXPECT_THAT(e.what(), HasSubstr("No such file or directory"));
  }
  EXPECT_THROW(LogWriter(TempPath("none.csv"), {}), ConfigError);
}

TEST(LogWriter, PushAllocatesNothing) {
  if (!testing::kAllocationCounting) GTEST_SKIP() << "allocation counting is off under a sanitizer";
  const std::string path = TempPath("alloc.csv");
  LogWriter writer(path, {"a", "b"});
  long allocations = 0;
  {
    testing::NoAllocScope guard;
    for (int i = 0; i < 100; ++i) {
      const double row[2] = {1.0 * i, 2.0};
      writer.Push(row, 2);
    }
    allocations = guard.allocations();
  }
  EXPECT_EQ(allocations, 0);
  writer.Close();
  std::remove(path.c_str());
}

}  // namespace
}  // namespace s4c::hw

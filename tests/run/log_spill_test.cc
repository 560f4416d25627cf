// The log's bounded memory: a spilling log reads back exactly what an in-memory log holds, its
// memory stays flat with duration, a failed spill is an error naming the file, and the hold run
// spills its logs between cycles.

#include <s4c/controller/run/log.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/hold_run.h>
#include <s4c/scenarios/memory.h>
#include <s4c/sim/world.h>
#include "tests/support/alloc_guard.h"
#include "tests/support/error_message.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include <sys/resource.h>
#include <unistd.h>

namespace s4c {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// The door study's channel widths (46 columns): what a 2 ms row of the longest runs holds.
struct DoorLikeLog {
  Log log;
  std::vector<int> channels;
  explicit DoorLikeLog(std::size_t rows, bool spilling, std::size_t chunk = Log::kDefaultChunkRows) {
    channels.push_back(log.AddScalar("t", "s", "time"));
    for (const char* name : {"q_l", "q_f", "tau_h_hat", "tau_e_hat", "tau_h_true", "tau_e_true"})
      channels.push_back(log.AddJoints(name, "1", 4, name));
    for (const char* name : {"door_angle", "handle_angle", "latched"}) channels.push_back(log.AddScalar(name, "1", name));
    channels.push_back(log.AddColumns("contact", "N", {"a", "b", "c", "d"}, "contact"));
    for (const char* name : {"hand_force", "hand_torque", "hand_position", "hand_target"})
      channels.push_back(log.AddColumns(name, "1", {"x", "y", "z"}, name));
    channels.push_back(log.AddScalar("phase", "1", "phase"));
    channels.push_back(log.AddScalar("hand_power", "W", "power"));
    if (spilling) log.ReserveSpilling(rows, chunk);
    else log.Reserve(rows);
  }
  // Row r's values: distinct per row, channel and column; channel 3 left unset on every 5th row.
  void Append(std::size_t r) {
    ASSERT_TRUE(log.NewRow());
    for (std::size_t i = 0; i < channels.size(); ++i) {
      if (i == 3 && r % 5 == 0) continue;
      const int c = channels[i];
      Eigen::VectorXd v(log.width(c));
      for (int k = 0; k < v.size(); ++k) v(k) = std::sin(0.001 * static_cast<double>(r) + i) * (k + 1) + 1e-9 * r;
      log.Set(c, v);
    }
  }
};

bool SameBits(const Log::Series& a, const Log::Series& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(double)) == 0;
}

TEST(LogSpill, ReadsBackExactlyWhatAnInMemoryLogHolds) {
  const std::size_t rows = 100;  // 14 chunks of 7 spilled, 2 rows left in memory
  DoorLikeLog memory(rows, false), spilling(rows, true, 7);
  for (std::size_t r = 0; r < rows; ++r) {
    memory.Append(r);
    spilling.Append(r);
    spilling.log.Spill();
  }
  ASSERT_FALSE(spilling.log.spill_path().empty());
  EXPECT_TRUE(memory.log.spill_path().empty());
  EXPECT_EQ(spilling.log.rows(), rows);
  EXPECT_EQ(spilling.log.dropped(), 0u);
  EXPECT_EQ(spilling.log.spilled_bytes(), 98u * 46 * sizeof(double));
  EXPECT_FALSE(fs::exists(spilling.log.spill_path()));  // unlinked: nothing left behind
  for (int c = 0; c < memory.log.channel_count(); ++c) {
    EXPECT_TRUE(SameBits(memory.log.Values(c), spilling.log.Values(c))) << memory.log.channel(c).name;
    // Windows that start and end inside chunks, span several, reach into the rows in memory.
    for (const auto& [begin, count] : std::vector<std::pair<std::size_t, std::size_t>>{{3, 5}, {6, 30}, {90, 50}, {120, 3}})
      EXPECT_TRUE(SameBits(memory.log.Values(c, begin, count), spilling.log.Values(c, begin, count)));
  }
  EXPECT_TRUE(std::isnan(spilling.log.Value(spilling.channels[3], 10, 2)));  // unset stays unset
  // What is known after the run overwrites spilled rows and rows in memory alike.
  for (Log* L : {&memory.log, &spilling.log}) {
    L->SetAt(5, 8, 1, 42.0);
    L->SetAt(5, 99, 3, -1.5);
  }
  EXPECT_EQ(spilling.log.Value(5, 8, 1), 42.0);
  EXPECT_TRUE(SameBits(memory.log.Values(5), spilling.log.Values(5)));
  const fs::path dir = fs::temp_directory_path() / ("s4c_log_spill_test_" + std::to_string(getpid()));
  fs::create_directories(dir);
  WriteCsv(memory.log, (dir / "memory.csv").string());
  WriteCsv(spilling.log, (dir / "spilling.csv").string());
  EXPECT_EQ(Read(dir / "memory.csv"), Read(dir / "spilling.csv"));
  WriteJson(memory.log, (dir / "memory.json").string());
  WriteJson(spilling.log, (dir / "spilling.json").string());
  EXPECT_EQ(Read(dir / "memory.json"), Read(dir / "spilling.json"));
  fs::remove_all(dir);
}

// Memory flat with duration: a 1-minute and a 5-minute log at 500 Hz hold the same bytes, and the
// process's resident memory grows by less than 4 MB for both (in memory, these 46 columns take
// 11 MB a minute) and not at all over the four extra minutes.
TEST(LogSpill, MemoryStaysFlatWithDuration) {
  const std::size_t minute = 30000, five = 5 * minute;
  const std::size_t rss_before = scenarios::ResidentBytes();
  DoorLikeLog one(minute, true), log(five, true);
  for (std::size_t r = 0; r < minute; ++r) {
    one.Append(r);
    one.log.Spill();
  }
  for (std::size_t r = 0; r < minute; ++r) {
    log.Append(r);
    log.log.Spill();
  }
  const std::size_t rss_one_minute = scenarios::ResidentBytes();
  for (std::size_t r = minute; r < five; ++r) {
    log.Append(r);
    log.log.Spill();
  }
  const std::size_t rss_five_minutes = scenarios::ResidentBytes();
  ASSERT_GT(rss_before, 0u);
  EXPECT_LT(static_cast<double>(rss_five_minutes) - static_cast<double>(rss_before), 4e6);
  EXPECT_LT(static_cast<double>(rss_five_minutes) - static_cast<double>(rss_one_minute), 1e6);
  EXPECT_EQ(one.log.resident_bytes(), log.log.resident_bytes());
  EXPECT_LE(log.log.resident_bytes(), Log::kDefaultChunkRows * 46 * sizeof(double));
  EXPECT_EQ(log.log.rows(), five);
  EXPECT_EQ(log.log.Value(0, five - 1), std::sin(0.001 * (five - 1)) + 1e-9 * (five - 1));
  EXPECT_EQ(log.log.Value(0, 12345), std::sin(0.001 * 12345) + 1e-9 * 12345);
}

TEST(LogSpill, AFailedSpillIsAnErrorNamingTheFile) {
  DoorLikeLog log(100000, true, 64);
  // A file-size limit of 1 MB stands in for a full disk: the write fails as it would there.
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = 1 << 20;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  const std::string message = testing::ErrorMessage<Error>([&] {
    for (std::size_t r = 0; r < 100000; ++r) {
      log.Append(r);
      log.log.Spill();
    }
  });
  setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_THAT(message, HasSubstr(log.log.spill_path()));
  EXPECT_THAT(message, HasSubstr("cannot spill the log (File too large)"));
  EXPECT_THAT(message, HasSubstr("needs about 37 MB of disk for its 100000 rows"));
  EXPECT_THAT(testing::ErrorMessage<Error>([] {
                Log L;
                L.AddScalar("t", "s", "");
                L.ReserveSpilling(10, 2, "/nonexistent-dir");
              }),
              HasSubstr("/nonexistent-dir/s4c-log-"));
}

TEST(LogSpill, AChunkNotSpilledDropsRowsAndSaysSo) {
  DoorLikeLog log(100, true, 10);
  for (std::size_t r = 0; r < 10; ++r) log.Append(r);
  EXPECT_FALSE(log.log.NewRow());  // the chunk is full and nobody spilled it
  EXPECT_TRUE(log.log.Spill());
  EXPECT_FALSE(log.log.NewRow());  // a drop is final: no gap in the rows
  EXPECT_EQ(log.log.rows(), 10u);
  EXPECT_EQ(log.log.dropped(), 2u);
  EXPECT_FALSE(log.log.Spill());
}

TEST(LogSpill, AppendingAllocatesNothing) {
  if (!testing::kAllocationCounting) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  Log log;
  const int q = log.AddJoints("q", "rad", 4, "");
  log.ReserveSpilling(10000, 100);
  const JointVector v = JointVector::Ones(4);
  long allocations = 0;
  for (int r = 0; r < 1000; ++r) {
    {
      testing::NoAllocScope guard;
      log.NewRow();
      log.Set(q, v);
      allocations += guard.allocations();
    }
    log.Spill();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(log.rows(), 1000u);
}

TEST(LogSpill, HoldRunSpillsItsLogsBetweenCycles) {
  sim::World world(scenarios::LoadScene(std::string(S4C_MODELS_DIR) + "/scenes/teleop.yaml"));
  const std::size_t cycles = 2500;  // 5 s: more than one chunk
  std::vector<scenarios::HoldLog> logs;
  for (int i = 0; i < world.arm_count(); ++i) logs.emplace_back(world.arm(i).dof(), cycles);
  const scenarios::HoldRunResult r = scenarios::RunHold(world, 5.0, &logs);
  EXPECT_EQ(r.faults, 0);
  for (const auto& l : logs) {
    EXPECT_FALSE(l.log().spill_path().empty());
    EXPECT_EQ(l.log().rows(), cycles);
    EXPECT_EQ(l.log().dropped(), 0u);
    EXPECT_GT(l.log().spilled_bytes(), 0u);
    EXPECT_TRUE(l.log().Values("q_true").allFinite());
  }
}

TEST(Memory, OutOfMemoryNamesWhatRanAndWhatTheMachineHas) {
  EXPECT_GT(scenarios::PhysicalMemoryBytes(), 0u);
  EXPECT_GT(scenarios::PeakResidentBytes(), 0u);
  const std::string m = scenarios::OutOfMemoryMessage("running `s4c door`");
  EXPECT_THAT(m, HasSubstr("out of memory while running `s4c door` (peak resident "));
  EXPECT_THAT(m, HasSubstr("this machine has "));
  EXPECT_THAT(m, HasSubstr(" MB available now)"));
}

}  // namespace
}  // namespace s4c

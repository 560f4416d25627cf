// Runs whose logs would not fit are refused up front, naming the run, its duration, the
// estimate and what the machine has. The machine's room is faked through
// SetMachineRoomProbe, so nothing large is ever allocated or written.

#include <s4c/scenarios/config.h>
#include <s4c/scenarios/experiments.h>
#include <s4c/scenarios/hold_run.h>
#include <s4c/scenarios/memory.h>
#include "tests/support/scenario_files.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

namespace s4c::scenarios {
namespace {

using ::testing::HasSubstr;
using s4c::testing::ScenarioFile;

// Fakes the machine's room for the test's lifetime.
class FakeRoom {
 public:
  explicit FakeRoom(MachineRoom room) {
    SetMachineRoomProbe([this, room](const std::string& dir) {
      asked_ = dir;
      return room;
    });
  }
  ~FakeRoom() { SetMachineRoomProbe({}); }
  const std::string& asked() const { return asked_; }

 private:
  std::string asked_;
};

std::string Refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(not refused)";
}

constexpr std::size_t kGB = 1000u * 1000u * 1000u;

TEST(MemoryBudget, EstimateIsRowsTimesColumnsTimesEightWithTheStatedMargins) {
  const MachineRoom room{100u * 1000u * 1000u, 100u * 1000u * 1000u};  // 100 MB of each
  // 1e6 rows of 8 bytes: 8 MB, x2 read back = 16 MB <= 80 MB.
  EXPECT_EQ(LogFitsMessage("r", 2000, 1000000, 8, 0, "", room), "");
  // 44 MB x2 = 88 MB > 80 % of 100 MB.
  const std::string m = LogFitsMessage("evaluate x: trial y", 11000, 5500000, 8, 0, "", room);
  EXPECT_THAT(m, HasSubstr("evaluate x: trial y: 11000 s (5500000 log rows of 8 bytes) needs an estimated 88 MB of memory "
                           "(rows x columns x 8 bytes, x2 for reading it back)"));
  EXPECT_THAT(m, HasSubstr("this machine has 100 MB available (MemAvailable)"));
  // Spilled: memory holds one chunk; the disk every row (8 MB <= 80 MB; 88 MB > 80 MB).
  EXPECT_EQ(LogFitsMessage("r", 2000, 1000000, 8, 2048, "/spill", room), "");
  const std::string d = LogFitsMessage("door: 4c-DC", 22000, 11000000, 8, 2048, "/spill", room);
  EXPECT_THAT(d, HasSubstr("door: 4c-DC: 22000 s"));
  EXPECT_THAT(d, HasSubstr("needs an estimated 88 MB of disk for its spilled log (rows x columns x 8 bytes) in /spill, "
                           "which has 100 MB free"));
  // What the machine does not report is not refused on.
  EXPECT_EQ(LogFitsMessage("r", 1e9, 1000000000, 800, 2048, "/spill", MachineRoom{}), "");
}

TEST(MemoryBudget, ADayLongTrialIsRefusedBeforeItsLogIsAllocated) {
  ExperimentConfig e = LoadExperiment(ScenarioFile("free_motion.yaml"));
  FakeRoom room({16 * kGB, 0});
  // The stated limit, 24 h: 43.2 M rows of 42 columns, 14.5 GB in memory, 29 GB counted.
  e.duration = 86400;
  const std::string m = Refusal([&] { RunTrial(e, "2c-DC", 0, 0); });
  EXPECT_THAT(m, HasSubstr("evaluate " + e.name + ": trial 2c-DC m0 t0: 86400 s (43200000 log rows of 592 bytes) "
                           "needs an estimated 51149 MB of memory"));
  EXPECT_THAT(m, HasSubstr("this machine has 16000 MB available"));
  EXPECT_THAT(m, HasSubstr("shorten --duration"));
  // A short one fits the same machine and runs.
  e.duration = 0.2;
  EXPECT_EQ(RunTrial(e, "2c-DC", 0, 0).log.rows(), 100u);
}

TEST(MemoryBudget, AHoldRunThatWouldFillTheSpillFolderIsRefused) {
  FakeRoom room({16 * kGB, 1 * kGB});
  const std::string m = Refusal([] { HoldLog log(4, 43200001); });
  EXPECT_THAT(m, HasSubstr("run: hold: 86400 s (43200001 log rows of"));
  EXPECT_THAT(m, HasSubstr("of disk for its spilled log"));
  EXPECT_THAT(m, HasSubstr("which has 1000 MB free"));
  EXPECT_EQ(room.asked(), SpillFolder(""));
  // A minute of it fits the same folder.
  EXPECT_EQ(Refusal([] { HoldLog log(4, 30000); }), "(not refused)");
}

}  // namespace
}  // namespace s4c::scenarios

// The multi-trial commands on several workers (-j) and as shards (--shard K/N, s4c merge): the
// same files whatever the split, and clear errors for a split that does not add up.

#include <s4c/controller/common.h>
#include <s4c/scenarios/jobs.h>
#include <s4c/scenarios/memory.h>
#include <s4c/scenarios/shard.h>

#include "tests/support/run_command.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <thread>

namespace s4c::scenarios {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::RunCommand;
using testing::RunS4c;

fs::path TempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("s4c_parallel_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string Read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// metrics.json without its wall-clock fields (the only ones that may differ between splits).
json Metrics(const fs::path& dir) {
  json j = json::parse(std::ifstream(dir / "metrics.json"));
  j.erase("wall_seconds");
  if (j.contains("sweeps"))
    for (auto& [k, v] : j["sweeps"].items()) v.erase("wall_seconds");
  return j;
}

// Every file below `sub` of `a`, byte for byte equal to the one of `b`, and no file only in `b`.
// Returns how many were compared.
int ExpectSameFiles(const fs::path& a, const fs::path& b, const std::string& sub) {
  int n = 0;
  std::set<std::string> in_a;
  for (const auto& e : fs::recursive_directory_iterator(a / sub)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a);
    in_a.insert(rel.string());
    EXPECT_TRUE(fs::exists(b / rel)) << rel;
    EXPECT_TRUE(Read(e.path()) == Read(b / rel)) << rel << " differs between " << a << " and " << b;
    ++n;
  }
  for (const auto& e : fs::recursive_directory_iterator(b / sub)) {
    if (e.is_regular_file()) {
      EXPECT_TRUE(in_a.count(fs::relative(e.path(), b).string())) << e.path();
    }
  }
  return n;
}

// report.md without the line that states the wall time.
std::string ReportWithoutWallTime(const fs::path& dir) {
  std::istringstream in(Read(dir / "report.md"));
  std::string line, out;
  while (std::getline(in, line))
    if (line.find("Wall time") == std::string::npos) out += line + "\n";
  return out;
}

TEST(Shard, ParsesKOfNAndRefusesTheRest) {
  const Shard s = ParseShard("2/3");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 3);
  EXPECT_TRUE(ParseShard("").whole());
  for (const char* bad : {"3/2", "x", "0/2", "1/0", "/2", "2/", "1/2/3", "-1/2", "1.5/2"}) {
    try {
      ParseShard(bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("--shard: expected K/N with 1 <= K <= N"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(std::string("'") + bad + "'"), std::string::npos) << e.what();
    }
  }
}

TEST(Shard, TheShardsPartitionTheJobs) {
  for (int n = 1; n <= 5; ++n) {
    std::vector<int> seen(11, 0);
    for (int k = 1; k <= n; ++k)
      for (int i : ShardJobs(11, {k, n})) ++seen[static_cast<size_t>(i)];
    for (int count : seen) EXPECT_EQ(count, 1) << n << " shards";
  }
}

TEST(Jobs, EveryJobRunsOnceAndAFailureNamesItsJobAfterTheOthersFinish) {
  const std::vector<std::string> names{"a", "b", "c", "d", "e", "f"};
  std::vector<std::atomic<int>> runs(names.size());
  std::atomic<int> concurrent_logs{0};
  try {
    RunJobs(names, {0, 1, 2, 3, 4, 5}, 3, [&](int i) {
      ++runs[static_cast<size_t>(i)];
      concurrent_logs = ConcurrentLogs::Current();
      if (i == 1 || i == 4) throw ConfigError("broke at " + std::to_string(i));
    });
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("2 of 6 jobs failed"), std::string::npos) << what;
    EXPECT_NE(what.find("b: broke at 1"), std::string::npos) << what;
    EXPECT_NE(what.find("e: broke at 4"), std::string::npos) << what;
  }
  for (const auto& r : runs) EXPECT_EQ(r, 1);
  EXPECT_EQ(concurrent_logs, 3);            // the memory check counts every worker's log
  EXPECT_EQ(ConcurrentLogs::Current(), 1);  // and only while they run
  EXPECT_GE(ResolveWorkers(0), 1);
  EXPECT_THROW(ResolveWorkers(-1), ConfigError);
}

TEST(Jobs, TheLogMemoryCheckCountsTheWorkers) {
  MachineRoom room;
  room.memory_available = 1000000000;  // 1 GB
  // 20 MB of log rows, x2 for reading back: 40 MB alone fits, 30 of them at once do not.
  const std::size_t rows = 20000, row_bytes = 1000;
  EXPECT_EQ(LogFitsMessage("trial", 40, rows, row_bytes, 0, "", room, 1), "");
  const std::string refused = LogFitsMessage("trial", 40, rows, row_bytes, 0, "", room, 30);
  EXPECT_NE(refused.find("x30 for the workers running at once (-j)"), std::string::npos) << refused;
  EXPECT_NE(refused.find("run fewer workers (-j)"), std::string::npos) << refused;
}

TEST(Shard, TrialMetricsRoundTripExactly) {
  TrialMetrics m;
  m.controller = "4c-DC";
  m.magnitude = 1;
  m.trial = 2;
  m.z11 = JointVector::Constant(4, 1.0 / 3.0);
  m.z11(2) = std::nan("");
  m.tracking_nrmse = JointVector::Constant(4, 0.1);
  m.min_energy = -1e-300;
  m.channel_min_energy = std::numeric_limits<double>::infinity();
  m.saturation[1].fraction = Eigen::VectorXd::Constant(4, 0.7);
  m.saturation[1].seconds = Eigen::VectorXd::Constant(4, 2.0 / 7.0);
  m.faults = 3;
  m.fault_description = "follower: velocity limit";
  const json text = json::parse(TrialMetricsJson(m).dump());
  const TrialMetrics back = TrialMetricsFromJson(text, "test");
  EXPECT_EQ(TrialMetricsJson(back).dump(), TrialMetricsJson(m).dump());
  EXPECT_EQ(back.z11(0), 1.0 / 3.0);  // exactly, not to 17 digits of print
  EXPECT_TRUE(std::isnan(back.z11(2)));
  EXPECT_TRUE(std::isnan(back.observed_min[0]));
  EXPECT_EQ(back.saturation[1].seconds(3), 2.0 / 7.0);
  EXPECT_EQ(back.saturation[0].fraction.size(), 0);
  json broken = text;
  broken.erase("z11");
  EXPECT_THROW(TrialMetricsFromJson(broken, "test"), ConfigError);
}

// The short evaluation of the tests: 2 controllers x 2 magnitudes x 2 trials of 1.5 s, free motion.
const std::string kEvaluate =
    "evaluate scenarios/free_motion.yaml --trials 2 --duration 1.5 --controllers 2c-GC,4c-DC";

TEST(Parallel, EvaluateWritesTheSameFilesOnOneAndTwoWorkers) {
  const fs::path dir = TempDir("evaluate_j");
  const auto one = RunS4c(kEvaluate + " -j 1 --out " + (dir / "j1").string());
  ASSERT_EQ(one.code, 0) << one.out;
  const auto two = RunS4c(kEvaluate + " -j 2 --out " + (dir / "j2").string());
  ASSERT_EQ(two.code, 0) << two.out;
  EXPECT_NE(two.out.find("8/8"), std::string::npos) << two.out;  // progress: done of total
  EXPECT_EQ(Metrics(dir / "j1"), Metrics(dir / "j2"));
  // 8 trial CSVs and the two controllers' end frames, rendered on two threads at once.
  EXPECT_EQ(ExpectSameFiles(dir / "j1", dir / "j2", "trials"), 10);
  EXPECT_TRUE(fs::exists(dir / "j2" / "trials" / "free_motion" / "4c-DC_end.png"));
  EXPECT_EQ(ReportWithoutWallTime(dir / "j1"), ReportWithoutWallTime(dir / "j2"));
  fs::remove_all(dir);
}

TEST(Parallel, DelaySweepWritesTheSameFilesOnOneAndTwoWorkersAndAsShards) {
  const fs::path dir = TempDir("delay_j");
  // 2 experiments x 2 controllers x passivity off, on at 20 ms; 3.5 s: the shortest trial whose
  // steady window starts after the weight is hung on.
  const std::string args = "delay-sweep --delays 20 --controllers 2c-GC,4c-DC --passivity off,on --duration 3.5 --logs";
  const auto one = RunS4c(args + " -j 1 --out " + (dir / "j1").string());
  ASSERT_EQ(one.code, 0) << one.out;
  const auto two = RunS4c(args + " -j 2 --out " + (dir / "j2").string());
  ASSERT_EQ(two.code, 0) << two.out;
  EXPECT_EQ(Metrics(dir / "j1"), Metrics(dir / "j2"));
  EXPECT_EQ(Read(dir / "j1" / "delay_sweep.csv"), Read(dir / "j2" / "delay_sweep.csv"));
  EXPECT_EQ(ExpectSameFiles(dir / "j1", dir / "j2", "trials"), 8);
  // And as two shards, merged.
  for (const char* k : {"1", "2"}) {
    const auto r = RunS4c(args + " -j 1 --shard " + k + "/2 --out " + (dir / ("d" + std::string(k))).string());
    ASSERT_EQ(r.code, 0) << r.out;
  }
  const auto merged = RunS4c("merge --out " + (dir / "merged").string() + " " + (dir / "d1").string() + " " + (dir / "d2").string());
  ASSERT_EQ(merged.code, 0) << merged.out;
  EXPECT_EQ(Metrics(dir / "j1"), Metrics(dir / "merged"));
  EXPECT_EQ(Read(dir / "j1" / "delay_sweep.csv"), Read(dir / "merged" / "delay_sweep.csv"));
  EXPECT_EQ(ExpectSameFiles(dir / "j1", dir / "merged", "trials"), 8);
  fs::remove_all(dir);
}

bool HaveGnuParallel() { return RunCommand("parallel --version").out.find("GNU parallel") != std::string::npos; }

TEST(Parallel, EvaluateAsThreeShardsThroughGnuParallelMergesToTheUnshardedRun) {
  if (!HaveGnuParallel()) GTEST_SKIP() << "GNU parallel is not installed (scripts/setup installs it)";
  const fs::path dir = TempDir("evaluate_shards");
  const auto whole = RunS4c(kEvaluate + " -j 1 --out " + (dir / "whole").string());
  ASSERT_EQ(whole.code, 0) << whole.out;
  const std::string s4c = S4C_S4C_BINARY;
  const auto shards = RunCommand("cd " + dir.string() + " && parallel --will-cite -j 3 " + s4c + " " + kEvaluate +
                                 " -j 1 --shard {}/3 --out d{} ::: 1 2 3");
  ASSERT_EQ(shards.code, 0) << shards.out;
  for (const char* d : {"d1", "d2", "d3"}) {
    EXPECT_TRUE(fs::exists(dir / d / "shard.json")) << d;
    EXPECT_FALSE(fs::exists(dir / d / "metrics.json")) << d;  // a shard is not a result
  }
  // In any order.
  const auto merged = RunS4c("merge --out " + (dir / "merged").string() + " " + (dir / "d3").string() + " " +
                             (dir / "d1").string() + " " + (dir / "d2").string());
  ASSERT_EQ(merged.code, 0) << merged.out;
  EXPECT_EQ(Metrics(dir / "whole"), Metrics(dir / "merged"));
  EXPECT_EQ(ExpectSameFiles(dir / "whole", dir / "merged", "trials"), 10);
  EXPECT_EQ(ReportWithoutWallTime(dir / "whole"), ReportWithoutWallTime(dir / "merged"));
  fs::remove_all(dir);
}

TEST(Parallel, SweepAsTwoShardsMergesToTheUnshardedRun) {
  const fs::path dir = TempDir("sweep_shards");
  const std::string args = "sweep --parameter cf --values 0.2,0.5,1.0 --controller 4c-DC -j 1";
  // A fresh folder for the whole run (a sweep folder collects every parameter swept into it).
  ASSERT_EQ(RunS4c(args + " --out " + (dir / "whole").string()).code, 0);
  for (const char* k : {"1", "2"}) {
    const auto r = RunS4c(args + " --shard " + k + "/2 --out " + (dir / ("d" + std::string(k))).string());
    ASSERT_EQ(r.code, 0) << r.out;
  }
  const auto merged = RunS4c("merge --out " + (dir / "merged").string() + " " + (dir / "d1").string() + " " + (dir / "d2").string());
  ASSERT_EQ(merged.code, 0) << merged.out;
  EXPECT_EQ(Metrics(dir / "whole"), Metrics(dir / "merged"));
  EXPECT_EQ(Read(dir / "whole" / "sweep_cf.csv"), Read(dir / "merged" / "sweep_cf.csv"));
  EXPECT_EQ(Read(dir / "whole" / "sweep_cf.md"), Read(dir / "merged" / "sweep_cf.md"));
  fs::remove_all(dir);
}

TEST(Parallel, DoorSweepAsTwoShardsMergesToTheUnshardedRun) {
  const fs::path dir = TempDir("door_sweep_shards");
  // Two cells: 2c-GC (one run) and 4c-DC (a bisection over Cf), 3 s door runs.
  const std::string args = "door-sweep --stiffness 650 --damping 27.5 --mass 1 --gains 0,1 --controllers 2c-GC,4c-DC "
                           "--duration 3 -j 1";
  ASSERT_EQ(RunS4c(args + " --out " + (dir / "whole").string()).code, 0);
  for (const char* k : {"1", "2"}) {
    const auto r = RunS4c(args + " --shard " + k + "/2 --out " + (dir / ("d" + std::string(k))).string());
    ASSERT_EQ(r.code, 0) << r.out;
  }
  const auto merged = RunS4c("merge --out " + (dir / "merged").string() + " " + (dir / "d2").string() + " " + (dir / "d1").string());
  ASSERT_EQ(merged.code, 0) << merged.out;
  const json whole = Metrics(dir / "whole");
  EXPECT_EQ(whole["cells"].size(), 2u);
  EXPECT_EQ(whole, Metrics(dir / "merged"));
  for (const char* csv : {"door_sweep_2c-GC.csv", "door_sweep_4c-DC.csv"})
    EXPECT_EQ(Read(dir / "whole" / csv), Read(dir / "merged" / csv)) << csv;
  fs::remove_all(dir);
}

TEST(Parallel, MergeRefusesShardsThatDoNotAddUp) {
  const fs::path dir = TempDir("merge_errors");
  const std::string sweep = "sweep --parameter cf --controller 4c-DC -j 1 --values ";
  auto shard = [&](const std::string& values, const std::string& k, const std::string& name) {
    const auto r = RunS4c(sweep + values + " --shard " + k + " --out " + (dir / name).string());
    EXPECT_EQ(r.code, 0) << r.out;
  };
  shard("0.2,0.5", "1/2", "a1");
  shard("0.2,0.5", "2/2", "a2");
  shard("0.2,0.6", "2/2", "b2");
  shard("0.2,0.5", "1/3", "c1");
  auto merge = [&](const std::vector<std::string>& dirs) {
    std::string cmd = "merge --out " + (dir / "out").string();
    for (const auto& d : dirs) cmd += " " + (dir / d).string();
    return RunS4c(cmd);
  };
  auto expect = [](const testing::CommandResult& r, const std::string& says) {
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find(says), std::string::npos) << "expected '" << says << "' in: " << r.out;
  };
  expect(merge({"a1"}), "missing shard 2/2");
  expect(merge({"a1", "a1"}), "shard 1/2 given twice");
  expect(merge({"a1", "b2"}), "ran different configurations");
  expect(merge({"a1", "b2"}), "options differ: values");
  expect(merge({"a1", "c1"}), "expected shards of one split (the same N)");
  fs::create_directories(dir / "empty");
  expect(merge({"a1", "empty"}), "empty: no shard.json");
  expect(RunS4c("sweep --shard 3/2 --out " + (dir / "x").string()), "--shard: expected K/N with 1 <= K <= N (shard K of N), found '3/2'");
  expect(RunS4c("sweep --shard x --out " + (dir / "x").string()), "found 'x'");
  // A command whose results merge does not combine has no --shard.
  const auto door = RunS4c("door --shard 1/2 --out " + (dir / "x").string());
  EXPECT_NE(door.code, 0);
  EXPECT_NE(door.out.find("--shard"), std::string::npos) << door.out;
  // Shards of a command merge does not combine.
  for (const char* d : {"a1", "a2"}) {
    json j = json::parse(std::ifstream(dir / d / "shard.json"));
    j["command"] = "door";
    fs::create_directories(dir / (std::string("x") + d));
    std::ofstream(dir / (std::string("x") + d) / "shard.json") << j.dump();
  }
  expect(merge({"xa1", "xa2"}),
         "a shard of `s4c door`, which merge does not combine (it combines evaluate, sweep, door-sweep, delay-sweep)");
  EXPECT_EQ(merge({"a1", "a2"}).code, 0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace s4c::scenarios

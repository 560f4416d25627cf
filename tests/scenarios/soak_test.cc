// The soak run: a short one passes every check with flat memory and writes its summary; an
// unstable setting is caught; bad options are refused by flag.

#include <s4c/scenarios/soak.h>

#include <s4c/controller/common.h>
#include "tests/support/scenario_files.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace s4c::scenarios {
namespace {

namespace fs = std::filesystem;
using s4c::testing::MutatedScenario;
using s4c::testing::ScenarioFile;

SoakOptions Short(double duration) {
  SoakOptions o;
  o.duration = duration;
  o.controllers = {"4c-DC"};
  o.free_scenario = ScenarioFile("free_motion_cf0.3.yaml");
  o.door_scenario = ScenarioFile("door.yaml");
  o.door_hold = 6.0;
  // The file's hand: a check of the machinery and of the study's own door run. A random hand
  // can fault (docs/soak.md), which is what the long soak is for.
  o.randomize_hand = false;
  o.report_every = 5.0;
  return o;
}

TEST(Soak, ShortRunPassesWithFlatMemoryAndWritesItsSummary) {
  const SoakResult r = RunSoak(Short(30.0));
  ASSERT_EQ(r.runs.size(), 2u);
  for (const SoakRun& run : r.runs) {
    SCOPED_TRACE(run.part);
    EXPECT_NEAR(run.simulated_seconds, 30.0, 0.01);
    EXPECT_EQ(run.faulted_episodes, 0) << run.first_fault;
    EXPECT_EQ(run.mujoco_warnings, 0);
    EXPECT_GT(run.min_energy, -r.options.energy_bound);
    // The operator did move the arms: the two-port absorbed energy and the arms kept together.
    EXPECT_GT(run.final_energy, 0.5);
    EXPECT_LT(run.max_position_error, 0.2);
  }
  EXPECT_GT(r.runs[0].max_operator_torque, 0.5);  // free motion: the noise is not zero
  ASSERT_FALSE(r.runs[1].door_angles.empty());
  EXPECT_GT(r.runs[1].door_angles.front().first, 0.35);  // the door opened in the first episode
  EXPECT_TRUE(r.passed());
  // No per-cycle log: 60 s of simulation add no memory once the worlds are built (a log of
  // this run would hold 30 000 rows of about 40 values per part, 10 MB).
  ASSERT_GE(r.rss_mb.size(), 10u);
  const double first = r.rss_mb[1].second, last = r.rss_mb.back().second;
  EXPECT_LT(last - first, 4.0) << "resident " << first << " MB -> " << last << " MB";
  EXPECT_GE(r.peak_rss_mb, last - 1.0);

  const fs::path out = fs::temp_directory_path() / ("s4c_soak_" + std::to_string(getpid()));
  WriteSoak(out.string(), r);
  std::ifstream md(out / "soak.md");
  const std::string text((std::istreambuf_iterator<char>(md)), {});
  EXPECT_NE(text.find("**Passed**"), std::string::npos) << text;
  EXPECT_NE(text.find("| free_motion | 4c-DC | 30 |"), std::string::npos) << text;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(out / "soak.json"));
  EXPECT_TRUE(j["passed"].get<bool>());
  EXPECT_EQ(j["runs"].size(), 2u);
  EXPECT_FALSE(fs::exists(out / "soak.json.tmp"));
  fs::remove_all(out);
}

TEST(Soak, CatchesTheFourChannelRunawayAboveTheBoundary) {
  // Above the sim's free-motion boundary (0.46, docs/stability.md) the four-channel loop runs
  // away; the soak must say so, with its small operator torque too.
  SoakOptions o = Short(10.0);
  o.parts = {"free_motion"};
  o.free_scenario = MutatedScenario("free_motion.yaml", "force_gain: 0.5", "force_gain: 0.6");
  const SoakResult r = RunSoak(o);
  ASSERT_EQ(r.runs.size(), 1u);
  EXPECT_GT(r.runs[0].faulted_episodes, 0);
  EXPECT_NE(r.runs[0].first_fault.find("limit"), std::string::npos) << r.runs[0].first_fault;
  EXPECT_FALSE(r.passed());
  // Every faulted episode is listed, not only the first: each restart after a fault is one.
  const SoakRun& run = r.runs[0];
  ASSERT_EQ(run.faults.size(), static_cast<std::size_t>(run.faulted_episodes));
  EXPECT_EQ(run.unlisted_faults, 0);
  for (std::size_t k = 0; k < run.faults.size(); ++k) {
    EXPECT_NE(run.faults[k].description.find("limit"), std::string::npos) << run.faults[k].description;
    EXPECT_TRUE(std::isnan(run.faults[k].hand_stiffness)) << "free motion has no hand";
    if (k > 0) EXPECT_GT(run.faults[k].start, run.faults[k - 1].start);
  }
  const nlohmann::json j = SoakJson(r);
  EXPECT_EQ(j["runs"][0]["faults"].size(), run.faults.size());
  const std::string md = SoakMarkdown(j);
  EXPECT_NE(md.find("Faulted episodes of free_motion/4c-DC (" + std::to_string(run.faulted_episodes) + ")"),
            std::string::npos)
      << md;
  for (const SoakFault& f : run.faults) EXPECT_NE(md.find(f.description), std::string::npos);
}

TEST(Soak, ListsFaultsUpToTheCapAndCountsTheRest) {
  SoakResult r;
  SoakRun run;
  run.part = "door";
  run.controller = "2c-GC";
  const std::size_t total = kSoakListedFaults + 7;
  for (std::size_t k = 0; k < total; ++k) {
    run.episodes = static_cast<int>(k) + 1;
    NoteSoakFault(&run, {run.episodes, 10.0 * static_cast<double>(k), 200.0 + static_cast<double>(k), 5.0, 1.5,
                         "velocity limit at J3 (episode " + std::to_string(k + 1) + ")"});
  }
  EXPECT_EQ(run.faulted_episodes, static_cast<int>(total));
  ASSERT_EQ(run.faults.size(), kSoakListedFaults);
  EXPECT_EQ(run.unlisted_faults, 7);
  EXPECT_EQ(run.faults.back().episode, static_cast<int>(kSoakListedFaults));
  EXPECT_NE(run.first_fault.find("hand K 200 N/m"), std::string::npos) << run.first_fault;
  r.runs.push_back(run);
  const nlohmann::json j = SoakJson(r);
  const auto& jf = j["runs"][0]["faults"];
  ASSERT_EQ(jf.size(), kSoakListedFaults);
  EXPECT_DOUBLE_EQ(jf[3]["start_s"].get<double>(), 30.0);
  EXPECT_DOUBLE_EQ(jf[3]["hand"]["stiffness"].get<double>(), 203.0);
  EXPECT_EQ(j["runs"][0]["unlisted_faults"].get<int>(), 7);
  const std::string md = SoakMarkdown(j);
  EXPECT_NE(md.find("| 4 | 30 | 203 | 5 | 1.5 | velocity limit at J3 (episode 4) |"), std::string::npos) << md;
  EXPECT_NE(md.find("7 more faulted episodes not listed"), std::string::npos);
  EXPECT_EQ(md.find("(episode " + std::to_string(kSoakListedFaults + 1) + ")"), std::string::npos);
}

TEST(Soak, RefusesBadOptionsNamingTheFlag) {
  auto refused = [](SoakOptions o, const std::string& flag) {
    try {
      o.Validate();
      ADD_FAILURE() << flag << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(flag), std::string::npos) << e.what();
    }
  };
  SoakOptions o;
  o.duration = std::nan("");
  refused(o, "--duration");
  o = {};
  o.duration = -1;
  refused(o, "--duration");
  o = {};
  o.duration = INFINITY;
  refused(o, "--duration");
  o = {};
  o.parts = {"door", "walk"};
  refused(o, "--parts");
  o = {};
  o.controllers.clear();
  refused(o, "--controllers");
  o = {};
  o.energy_bound = 0;
  refused(o, "--energy-bound");
  o = {};
  o.door_hold = -3;
  refused(o, "--door-hold");
}

}  // namespace
}  // namespace s4c::scenarios

// `s4c delay-sweep`: a tiny grid run as a user runs it, its files, one of its values against the
// same trial run directly, and the options it refuses.

#include <s4c/scenarios/config.h>
#include <s4c/scenarios/delay_sweep.h>
#include <s4c/scenarios/experiments.h>
#include "tests/support/error_message.h"
#include "tests/support/run_command.h"
#include "tests/support/scenario_files.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace s4c::scenarios {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::ScenarioFile;

// 2 controllers x 2 delays x PC off/on x 2 experiments, 4 s trials (the shortest the hard
// contact's 2 s load time allows: it must end before 60 % of the trial).
const char* const kGrid = "--controllers 4c-DC,2c-GC --delays 0,50 --duration 4";

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}

DelaySweepOptions Files() {
  DelaySweepOptions o;
  o.free_scenario = ScenarioFile("free_motion_cf0.3.yaml");
  o.contact_scenario = ScenarioFile("hard_contact.yaml");
  o.door_scenario = ScenarioFile("door.yaml");
  return o;
}

std::string Refusal(const DelaySweepOptions& o) {
  DoorStudyConfig door;
  return testing::ErrorMessage<ConfigError>([&] { PrepareDelaySweep(o, &door); });
}

TEST(DelaySweep, WritesItsFilesAndAgreesWithTheTrialRunDirectly) {
  const fs::path out = fs::temp_directory_path() / ("s4c_delay_sweep_test_" + std::to_string(getpid()));
  fs::remove_all(out);
  const auto r = testing::RunS4c("delay-sweep " + std::string(kGrid) + " --free " + ScenarioFile("free_motion_cf0.3.yaml") +
                                 " --contact " + ScenarioFile("hard_contact.yaml") + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("delay sweep: 16 runs"));
  EXPECT_THAT(r.out, HasSubstr("delay-sweep"));  // progress on stderr
  for (const char* f : {"metrics.json", "delay_sweep.csv", "report.md"}) EXPECT_TRUE(fs::exists(out / f)) << f;

  const nlohmann::json j = nlohmann::json::parse(Slurp(out / "metrics.json"));
  ASSERT_EQ(j["runs"].size(), 16u);
  // Every point of the grid once, in both experiments.
  int on = 0;
  for (const auto& run : j["runs"]) on += run["passivity"] == "on";
  EXPECT_EQ(on, 8);
  // The CSV: a header and one row per run.
  const std::string csv = Slurp(out / "delay_sweep.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 17);
  const std::string md = Slurp(out / "report.md");
  EXPECT_THAT(md, HasSubstr("\"0 ms\" is the in-process link's floor of one cycle (2 ms)"));
  EXPECT_THAT(md, HasSubstr("max_delay"));
  EXPECT_THAT(md, HasSubstr("| 4c-DC | on |"));
  EXPECT_THAT(md, HasSubstr("Cf = 0.3"));

  // 4c-DC in free motion at 50 ms, PC on, run here as a scenario file would set it.
  const nlohmann::json* point = nullptr;
  for (const auto& run : j["runs"])
    if (run["experiment"] == "free_motion_cf0.3" && run["controller"] == "4c-DC" && run["passivity"] == "on" &&
        run["delay_ms"] == 50)
      point = &run;
  ASSERT_NE(point, nullptr);
  ExperimentConfig e = LoadExperiment(ScenarioFile("free_motion_cf0.3.yaml"));
  e.duration = 4;
  e.bilateral.link.delay_cycles = 25;  // 50 ms of 2 ms cycles
  for (ArmSideConfig* side : {&e.bilateral.leader, &e.bilateral.follower}) {
    side->passivity.controller = true;
    side->link_policy.max_delay = 1.0;
  }
  const TrialLog log = RunTrial(e, "4c-DC", 1, 0);
  const TrialMetrics m = Score(e, log);
  EXPECT_EQ((*point)["faults"].get<int>(), m.faults);
  EXPECT_DOUBLE_EQ((*point)["channel"]["min_energy"].get<double>(), m.channel_min_energy);
  EXPECT_DOUBLE_EQ((*point)["channel"]["dissipated"][0].get<double>(), m.dissipated[0]);
  EXPECT_DOUBLE_EQ((*point)["tracking_nrmse"][1].get<double>(), m.tracking_nrmse(1));
  EXPECT_DOUBLE_EQ((*point)["min_energy"].get<double>(), m.min_energy);
  EXPECT_GT(m.dissipated[0] + m.dissipated[1], 0.0);  // the controller acted at 50 ms

  // The same controller at 50 ms with the PC off, against its direct run: the fault (if any)
  // is the run loop's, joint and time.
  const nlohmann::json* off = nullptr;
  for (const auto& run : j["runs"])
    if (run["experiment"] == "free_motion_cf0.3" && run["controller"] == "4c-DC" && run["passivity"] == "off" &&
        run["delay_ms"] == 50)
      off = &run;
  ASSERT_NE(off, nullptr);
  for (ArmSideConfig* side : {&e.bilateral.leader, &e.bilateral.follower}) side->passivity.controller = false;
  const TrialLog off_log = RunTrial(e, "4c-DC", 1, 0);
  EXPECT_EQ((*off)["faults"].get<int>(), off_log.faults);
  EXPECT_EQ((*off)["stable"].get<bool>(), Score(e, off_log).stable());
  if (off_log.first_fault.happened) {
    EXPECT_EQ((*off)["first_fault"]["joint"].get<int>(), off_log.first_fault.joint + 1);
    EXPECT_DOUBLE_EQ((*off)["first_fault"]["time"].get<double>(), off_log.first_fault.t);
  } else {
    EXPECT_TRUE((*off)["first_fault"].is_null());
  }
  fs::remove_all(out);
}

TEST(DelaySweep, RaisesMaxDelayAndSetsTheLinkOfEachPoint) {
  BilateralConfig b;
  b.leader.link_policy.max_delay = 0.05;
  b.follower.link_policy.max_delay = 2.0;  // a larger one stays
  ApplyDelayPoint({100, 4, 0.1, true}, 0.002, &b);
  EXPECT_EQ(b.link.delay_cycles, 50);
  EXPECT_EQ(b.link.jitter_cycles, 2);
  EXPECT_DOUBLE_EQ(b.link.loss, 0.1);
  EXPECT_TRUE(b.leader.passivity.controller);
  EXPECT_TRUE(b.follower.passivity.controller);
  EXPECT_DOUBLE_EQ(b.leader.link_policy.max_delay, kSweepMaxDelay);
  EXPECT_DOUBLE_EQ(b.follower.link_policy.max_delay, 2.0);
  ApplyDelayPoint({0, 0, 0, false}, 0.002, &b);
  EXPECT_EQ(b.link.delay_cycles, 0);
  EXPECT_FALSE(b.leader.passivity.controller);
}

TEST(DelaySweep, RefusesBadOptions) {
  DelaySweepOptions o = Files();
  EXPECT_NO_THROW({
    DoorStudyConfig door;
    PrepareDelaySweep(o, &door);
  });
  o = Files(), o.delays_ms = {0, 3};
  EXPECT_THAT(Refusal(o), HasSubstr("--delays: expected non-negative multiples of the 2 ms control cycle"));
  EXPECT_THAT(Refusal(o), HasSubstr("found 3"));
  o = Files(), o.delays_ms = {-2};
  EXPECT_THAT(Refusal(o), HasSubstr("--delays: expected non-negative multiples"));
  o = Files(), o.delays_ms = {20, 20};
  EXPECT_THAT(Refusal(o), HasSubstr("--delays: expected each delay once, found 20 ms twice"));
  o = Files(), o.delays_ms = {600};
  EXPECT_THAT(Refusal(o), HasSubstr("300 cycles in flight; the in-process link holds fewer than 256 cycles (512 ms)"));
  o = Files(), o.delays_ms = {1e12};  // a typo: refused as too long, not converted out of range
  EXPECT_THAT(Refusal(o), HasSubstr("cycles in flight; the in-process link holds fewer than 256"));
  o = Files(), o.jitter_ms = 1e12;
  EXPECT_THAT(Refusal(o), HasSubstr("--jitter: expected less than the in-process link's queue of 256 cycles (512 ms), found 1e+12 ms"));
  o = Files(), o.delays_ms = {500}, o.jitter_ms = 20;
  EXPECT_THAT(Refusal(o), HasSubstr("260 cycles in flight"));
  o = Files(), o.delays_ms = {};
  EXPECT_THAT(Refusal(o), HasSubstr("--delays: expected at least one delay, found none"));
  o = Files(), o.jitter_ms = 1;
  EXPECT_THAT(Refusal(o), HasSubstr("--jitter: expected a non-negative multiple of the 2 ms control cycle"));
  o = Files(), o.loss = 1;
  EXPECT_THAT(Refusal(o), HasSubstr("--loss: expected 0 <= loss < 1, found 1"));
  o = Files(), o.loss = -0.1;
  EXPECT_THAT(Refusal(o), HasSubstr("--loss: expected 0 <= loss < 1, found -0.1"));
  o = Files(), o.controllers = {"4c-DC", "4c-XX"};
  EXPECT_THAT(Refusal(o), HasSubstr("--controllers: expected names of"));
  EXPECT_THAT(Refusal(o), HasSubstr("found '4c-XX'"));
  o = Files(), o.controllers = {"4c-DC", "4c-DC"};
  EXPECT_THAT(Refusal(o), HasSubstr("--controllers: expected each controller once"));
  o = Files(), o.passivity = {true, true};
  EXPECT_THAT(Refusal(o), HasSubstr("--passivity: expected off and on once each, found 'on' twice"));
  o = Files(), o.trials = 0;
  EXPECT_THAT(Refusal(o), HasSubstr("--trials: expected 1 to 100, found 0"));
  o = Files(), o.magnitude = 2;
  EXPECT_THAT(Refusal(o), HasSubstr("--magnitude: expected 0 to 1"));
  o = Files(), o.duration = -1;
  EXPECT_THAT(Refusal(o), HasSubstr("--duration: expected 0 (the file's) or > 0 and <= 86400 s (24 h), found -1"));
  o = Files(), o.duration = 2;  // ends before the hard contact's weight is on
  EXPECT_THAT(Refusal(o), HasSubstr("load_time"));
  EXPECT_THAT(Refusal(o), HasSubstr("(with --duration 2)"));
  o = Files(), o.free_scenario = ScenarioFile("hard_contact.yaml");
  EXPECT_THAT(Refusal(o), HasSubstr("--free: expected a free_motion scenario"));
  // The stated limits: 100 values an axis, 1000 runs a grid.
  o = Files(), o.delays_ms.clear();
  for (int k = 0; k <= 100; ++k) o.delays_ms.push_back(2.0 * k);
  EXPECT_THAT(Refusal(o), HasSubstr("--delays: expected at most 100 delays"));
  o.delays_ms.pop_back();  // 100 delays x 6 controllers x 2 x 2 experiments
  EXPECT_THAT(Refusal(o), HasSubstr("the grid: expected at most 1000 runs"));
  EXPECT_THAT(Refusal(o), HasSubstr("found 2400"));
  o = Files(), o.door = true, o.door_duration = 5;
  EXPECT_THAT(Refusal(o), HasSubstr("(with --door-duration 5)"));
}

TEST(DelaySweep, CommandLineRefusesBeforeRunning) {
  const fs::path out = fs::temp_directory_path() / ("s4c_delay_sweep_refused_" + std::to_string(getpid()));
  fs::remove_all(out);
  for (const auto& [args, says] : std::vector<std::pair<std::string, std::string>>{
           {"--passivity maybe", "--passivity: expected off, on or off,on, found 'maybe'"},
           {"--delays 0,twenty", "--delays: expected a finite number, found 'twenty'"},
           {"--delays 0,5", "--delays: expected non-negative multiples of the 2 ms control cycle"},
           {"--loss 1.5", "--loss: expected 0 <= loss < 1, found 1.5"}}) {
    const auto r = testing::RunS4c("delay-sweep " + args + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << args << ": " << r.out;
    EXPECT_THAT(r.out, HasSubstr(says)) << args;
    EXPECT_FALSE(fs::exists(out)) << args << ": nothing may be written";
  }
  const auto help = testing::RunS4c("delay-sweep --help");
  EXPECT_EQ(help.code, 0);
  for (const char* word : {"--delays", "--jitter", "--loss", "--passivity", "--door", "max_delay", "multiples of the 2 ms"})
    EXPECT_THAT(help.out, HasSubstr(word));
}

}  // namespace
}  // namespace s4c::scenarios

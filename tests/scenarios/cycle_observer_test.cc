// The runners' per-cycle observer (scenarios/cycle_observer.h), which the live viewer is: it
// sees every cycle with what the run applied, it can end a run early, and watching changes
// nothing about the run.

#include <s4c/scenarios/door_study.h>
#include <s4c/scenarios/experiments.h>
#include <s4c/sim/world.h>
#include "tests/support/scenario_files.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace s4c::scenarios {
namespace {

using testing::ScenarioFile;

// Records what it is told; ends the run after cycle `stop_after` (never when negative).
class Recorder final : public CycleObserver {
 public:
  explicit Recorder(long stop_after = -1) : stop_after_(stop_after) {}
  bool AfterCycle(const sim::World& world, const CycleInfo& info) override {
    cycles.push_back(info.cycle);
    total = info.cycles;
    t.push_back(info.t);
    world_t.push_back(world.time());
    if (info.phase) phases.emplace_back(info.phase);
    if (info.hand_target) target_x.push_back(info.hand_target->x);
    if (info.operator_torque) torque.push_back(*info.operator_torque);
    weight.push_back(info.weight_kg);
    return stop_after_ < 0 || static_cast<long>(info.cycle) < stop_after_;
  }
  std::vector<std::uint64_t> cycles;
  std::uint64_t total = 0;
  std::vector<double> t, world_t, weight;
  std::vector<std::string> phases;
  std::vector<Eigen::Vector3d> target_x;
  std::vector<JointVector> torque;

 private:
  long stop_after_;
};

void ExpectSameLog(const Log& a, const Log& b) {
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.channel_count(), b.channel_count());
  for (int c = 0; c < a.channel_count(); ++c)
    for (std::size_t r = 0; r < a.rows(); ++r)
      for (int k = 0; k < a.width(c); ++k) {
        const double x = a.Value(c, r, k), y = b.Value(c, r, k);
        if (std::isnan(x) && std::isnan(y)) continue;
        ASSERT_EQ(x, y) << a.channel(c).name << "[" << k << "] row " << r;
      }
}

TEST(CycleObserver, FreeMotionTrialIsTheSameWatchedAndSeesTheOperatorsTorque) {
  ExperimentConfig c = LoadExperiment(ScenarioFile("free_motion.yaml"));
  c.duration = 0.2;
  const TrialLog plain = RunTrial(c, "4c-DC", 0, 1);
  Recorder watch;
  const TrialLog watched = RunTrial(c, "4c-DC", 0, 1, "", &watch);
  ExpectSameLog(plain.log, watched.log);
  ASSERT_EQ(watch.cycles.size(), 100u);
  EXPECT_EQ(watch.total, 100u);
  const Log& L = watched.log;
  for (std::size_t i = 0; i < watch.cycles.size(); ++i) {
    EXPECT_EQ(watch.cycles[i], i);
    // The cycle's start time, as logged, and the world one control period on.
    EXPECT_EQ(watch.t[i], L.Value(L.Index("t"), i));
    EXPECT_NEAR(watch.world_t[i], watch.t[i] + 0.002, 1e-9);
    // The torque the run applied, as its log has it.
    for (int j = 0; j < 4; ++j) EXPECT_EQ(watch.torque[i](j), L.Value(L.Index("tau_h_true"), i, j)) << "cycle " << i;
    EXPECT_TRUE(std::isnan(watch.weight[i]));
  }
  EXPECT_TRUE(watch.phases.empty());
  EXPECT_TRUE(watch.target_x.empty());
}

TEST(CycleObserver, HardContactSeesTheWeightBeingHungOn) {
  ExperimentConfig c = LoadExperiment(ScenarioFile("hard_contact.yaml"));
  c.duration = 0.2;
  Recorder watch;
  RunTrial(c, "2c-GC", 0, 0, "", &watch);
  ASSERT_EQ(watch.weight.size(), 100u);
  for (std::size_t i = 0; i < watch.weight.size(); ++i)
    EXPECT_DOUBLE_EQ(watch.weight[i], WeightLoaded(c, watch.t[i]) * c.WeightKg(0));
  EXPECT_TRUE(watch.torque.empty());
}

TEST(CycleObserver, EndsATrialWhenItReturnsFalse) {
  ExperimentConfig c = LoadExperiment(ScenarioFile("free_motion.yaml"));
  c.duration = 0.2;
  Recorder watch(/*stop_after=*/9);
  const TrialLog log = RunTrial(c, "2c-GC", 0, 0, "", &watch);
  EXPECT_EQ(watch.cycles.size(), 10u);
  EXPECT_EQ(log.log.rows(), 10u);
}

TEST(CycleObserver, DoorRunIsTheSameWatchedAndSeesThePhaseAndTheHandTarget) {
  DoorStudyConfig c = LoadDoorStudy(ScenarioFile("door.yaml"));
  c.duration = 0.2;
  const DoorLog plain = RunDoorTrial(c, "4c-DC");
  Recorder watch;
  const DoorLog watched = RunDoorTrial(c, "4c-DC", {}, {}, false, &watch);
  ExpectSameLog(plain.log, watched.log);
  ASSERT_EQ(watch.target_x.size(), 100u);
  ASSERT_EQ(watch.phases.size(), 100u);
  const Log& L = watched.log;
  for (std::size_t i = 0; i < watch.target_x.size(); ++i) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(watch.target_x[i](k), L.Value(L.Index("hand_target"), i, k)) << "cycle " << i;
    const auto phase = static_cast<std::size_t>(L.Value(L.Index("phase"), i));
    EXPECT_EQ(watch.phases[i], c.hand.waypoints[phase].name);
  }
  Recorder stop(/*stop_after=*/4);
  EXPECT_EQ(RunDoorTrial(c, "4c-DC", {}, {}, false, &stop).log.rows(), 5u);
}

}  // namespace
}  // namespace s4c::scenarios

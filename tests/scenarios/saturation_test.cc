// Torque saturation in the reports: a trial whose follower is pinned at its torque limit says
// so, per joint and arm, in metrics.json and report.md; one that is not reports zero.

#include <s4c/controller/model/robot_model.h>
#include <s4c/scenarios/claims.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/data_paths.h>
#include <s4c/scenarios/evaluation.h>
#include <s4c/scenarios/experiments.h>
#include <s4c/sim/world.h>
#include "tests/support/scenario_files.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace s4c::scenarios {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

ExperimentConfig ShortFreeMotion() {
  ExperimentConfig e = LoadExperiment(testing::ScenarioFile("free_motion.yaml"));
  e.duration = 2.0;
  e.trials = 1;
  e.controllers = {"2c-GC"};
  return e;
}

// The follower's default limits (its URDF's), with every torque limit scaled by `scale`.
SupervisorConfig FollowerLimits(const ExperimentConfig& e, double scale) {
  sim::World world(LoadScene(ModelPath(e.scene)));
  const sim::SimArm& arm = world.arm("follower");
  const RobotModel model = RobotModel::FromUrdfFile(arm.urdf_path(), arm.chain());
  SupervisorConfig s = DefaultSupervisor(model);
  s.torque_limit *= scale;
  return s;
}

std::string Report(const ExperimentConfig& e, const TrialMetrics& m) {
  EvaluationResult r;
  r.experiments = {e};
  r.trials = {{m}};
  r.end_frames = {{}};
  return EvaluationReport(EvaluationMetrics(r), LoadPaperClaims(), false);
}

TEST(Saturation, AnUnsaturatedTrialReportsZero) {
  const ExperimentConfig e = ShortFreeMotion();
  const TrialMetrics m = Score(e, RunTrial(e, "2c-GC", 0, 0));
  for (int arm = 0; arm < 2; ++arm) {
    ASSERT_EQ(m.saturation[arm].fraction.size(), 4);
    EXPECT_EQ(m.saturation[arm].fraction.maxCoeff(), 0.0) << "arm " << arm;
    EXPECT_EQ(m.saturation[arm].seconds.maxCoeff(), 0.0) << "arm " << arm;
  }
  TrialMetrics named = m;
  named.controller = "2c-GC";
  const std::string md = Report(e, named);
  EXPECT_THAT(md, Not(HasSubstr("torque saturation of")));
  EXPECT_EQ(m.faults, 0);
  EXPECT_THAT(md, HasSubstr("| 2c-GC | 0 of 1 | 0 of 1 |"));
}

TEST(Saturation, AFollowerPinnedAtItsLimitIsReportedPerJoint) {
  ExperimentConfig e = ShortFreeMotion();
  // A twentieth of the follower's effort limits: tracking the leader, which the operator's 9 N m
  // moves at J2, asks the follower for more than that within the first period.
  e.bilateral.follower.supervisor = FollowerLimits(e, 0.05);
  TrialMetrics m = Score(e, RunTrial(e, "2c-GC", 0, 0));
  m.controller = "2c-GC";
  const SaturationTime& f = m.saturation[1];
  ASSERT_EQ(f.fraction.size(), 4);
  EXPECT_GT(f.fraction(1), kSaturationReportFraction) << "J2 of the follower";
  for (int j = 0; j < 4; ++j) {
    EXPECT_GE(f.fraction(j), 0.0);
    EXPECT_LE(f.fraction(j), 1.0);
    EXPECT_NEAR(f.seconds(j), f.fraction(j) * e.duration, 0.002 + 1e-9) << "seconds = fraction x the trial's length";
  }
  // The saturation is in the trial's metrics.json entry and in a line of the report.
  EvaluationResult r;
  r.experiments = {e};
  r.trials = {{m}};
  r.end_frames = {{}};
  const nlohmann::json j = EvaluationMetrics(r);
  const nlohmann::json& sat = j["experiments"][e.name]["trials"][0]["saturation"];
  ASSERT_TRUE(sat.contains("follower")) << sat.dump();
  EXPECT_DOUBLE_EQ(sat["follower"]["fraction"][1].get<double>(), f.fraction(1));
  EXPECT_DOUBLE_EQ(sat["follower"]["seconds"][1].get<double>(), f.seconds(1));
  const std::string md = EvaluationReport(j, LoadPaperClaims(), false);
  EXPECT_THAT(md, HasSubstr("torque saturation of 2c-GC"));
  EXPECT_THAT(md, HasSubstr("follower J2 "));
  EXPECT_THAT(md, HasSubstr(" of 1 | 1 of 1 |"));  // trials with a fault, then with a saturated joint
  // The leader runs at its own limits: the follower's saturation is not attributed to it.
  EXPECT_EQ(m.saturation[0].fraction.maxCoeff(), 0.0);
}

}  // namespace
}  // namespace s4c::scenarios

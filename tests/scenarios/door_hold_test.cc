// The door held open (docs/door.md, "Holding the door open"): a live four-channel arm holds it
// where the plan left it; a faulted arm, held by the sim's damping-only fault hold, sags under
// gravity and the closer swings the door onto it. Neither is a slow creep of the controllers.

#include <s4c/scenarios/door_study.h>
#include <s4c/scenarios/soak.h>
#include "tests/support/scenario_files.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace s4c::scenarios {
namespace {

using s4c::testing::ScenarioFile;

TEST(DoorHold, ALiveFourChannelArmHoldsTheDoorWhereThePlanLeftIt) {
  SoakOptions o;
  o.parts = {"door"};
  o.controllers = {"4c-DC"};
  o.door_scenario = ScenarioFile("door.yaml");
  o.randomize_hand = false;  // the study's own run, then its last waypoint held
  o.door_hold = 26.0;
  o.duration = 24.0 + o.door_hold;
  o.report_every = 5.0;
  const SoakResult r = RunSoak(o);
  ASSERT_EQ(r.runs.size(), 1u);
  const SoakRun& run = r.runs[0];
  EXPECT_EQ(run.faulted_episodes, 0) << run.first_fault;
  ASSERT_EQ(run.door_angles.size(), 1u);
  const auto [at_plan_end, at_hold_end] = run.door_angles[0];
  EXPECT_GT(at_plan_end, 0.35);
  // Over 30 minutes it moved 0.436 -> 0.455 rad (docs/door.md); here 26 s of it.
  EXPECT_GT(at_hold_end, at_plan_end - 0.005);
  EXPECT_LT(at_hold_end, at_plan_end + 0.03);
  EXPECT_LT(run.upper_arm_touch_after_plan, 0.0) << "the upper arm touched during the hold";
}

TEST(DoorHold, AFaultedArmSagsUnderItsHoldDampingAndTheDoorClosesOnIt) {
  DoorStudyConfig c = LoadDoorStudy(ScenarioFile("door.yaml"));
  c.duration = 60.0;
  const DoorLog log = RunDoorTrial(c, "2c-GC");
  ASSERT_GT(log.faults, 0) << "2c-GC no longer faults in the door; docs/door.md's long hold needs a new look";
  const Log& L = log.log;
  const int t = L.Index("t"), door = L.Index("door_angle"), qf = L.Index("q_f");
  // The run loop counts the cycles from the first fault to the end (the fault latches).
  const std::size_t fault = L.rows() - static_cast<std::size_t>(log.faults);
  double max_angle = 0;
  for (std::size_t k = 0; k < L.rows(); ++k) max_angle = std::max(max_angle, L.Value(door, k));
  const std::size_t last = L.rows() - 1;
  EXPECT_NEAR(L.Value(t, last), 60.0, 0.01);
  EXPECT_GT(max_angle, 0.6);               // the door was wide open when the arm faulted
  EXPECT_LT(L.Value(door, last), 0.3);     // and came back onto the sagging arm
  // The follower kept moving after its fault: J2 falls forward under gravity against the hold
  // damping alone (teleop_plant.yaml: hold_damping), as no gravity hold is simulated.
  EXPECT_GT(std::abs(L.Value(qf, last, 1) - L.Value(qf, fault, 1)), 0.1);
}

}  // namespace
}  // namespace s4c::scenarios

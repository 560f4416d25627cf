// The door case study: the latch, the operator plan, contact on the forearm in the follower's
// sensorless estimate, and the messages for bad input.

#include <s4c/scenarios/config.h>
#include <s4c/scenarios/door_study.h>
#include <s4c/scenarios/scenario_fields.h>
#include <s4c/sim/door.h>
#include "tests/support/alloc_guard.h"
#include "tests/support/error_message.h"
#include "tests/support/scenario_files.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace s4c::scenarios {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

using testing::ScenarioFile;

// The door alone: pushed hard while latched it stays within the bolt's play; with the handle
// pressed past the release angle it opens; released and pushed shut again it latches.
TEST(Door, LatchHoldsUntilTheHandleIsTurned) {
  sim::SceneConfig scene = LoadScene(ModelPath("scenes/door.yaml"));
  for (auto& arm : scene.arms) arm.q_initial = arm.q_initial.size() ? arm.q_initial : JointVector::Zero(4);
  sim::World world(scene);
  for (int i = 0; i < world.arm_count(); ++i) world.arm(i).Hold();
  sim::Door door(world, sim::DoorConfig{});
  const mjModel* m = world.model();
  const int panel = mj_name2id(m, mjOBJ_BODY, "door_panel");
  const int handle_dof = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, "door_handle")];
  ASSERT_GE(panel, 0);
  auto run = [&](double seconds, double push, double handle_torque) {
    double max_angle = 0;
    for (int k = 0; k < static_cast<int>(seconds / world.control_period()); ++k) {
      world.data()->xfrc_applied[6 * panel + 0] = push;  // +x: opening, 0.43 m from the hinge
      world.data()->qfrc_applied[handle_dof] = handle_torque;
      door.Update();
      world.Step();
      max_angle = std::max(max_angle, door.angle());
    }
    return max_angle;
  };
  // 30 N on the panel (about 13 N m about the hinge, three times the closer's preload).
  EXPECT_LE(run(1.0, 30.0, 0.0), door.config().play + 3e-3);  // the limit is a soft constraint
  EXPECT_TRUE(door.latched());
  // Handle pressed short of the release angle: still latched.
  EXPECT_LE(run(1.0, 30.0, 0.35), door.config().play + 3e-3);
  EXPECT_LT(door.handle_angle(), door.config().release_angle);
  EXPECT_TRUE(door.latched());
  // Pressed past it: the bolt retracts and the door swings open.
  EXPECT_GT(run(1.5, 30.0, 1.5), 0.2);
  EXPECT_FALSE(door.latched());
  // Handle released, door left to its closer: it shuts and latches again.
  run(6.0, 0.0, 0.0);
  EXPECT_LE(door.angle(), door.config().play + 3e-3);
  EXPECT_TRUE(door.latched());
}

// The 500 Hz loop of a door run, with the follower pressing on the door: latch, hand force,
// both controller sides, physics with contacts accumulated per body. No heap allocation.
TEST(Door, CycleWithContactAllocatesNothing) {
  if (!testing::kAllocationCounting) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  const DoorStudyConfig c = LoadDoorStudy(ScenarioFile("door.yaml"));
  sim::SceneConfig scene = LoadScene(ModelPath(c.scene));
  for (auto& arm : scene.arms) arm.q_initial = c.settings.start;
  sim::World world(scene);
  sim::Door door(world, c.door);
  Bilateral system(world, MakeBilateralConfig(c.settings, "4c-DC"));
  world.SetPointForce(0, "leader", "wam_tool", Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  // The operator's spring-damper hand pulls the leader's tool 0.25 m towards the door over 2 s,
  // as RunDoorTrial does; the follower's tool meets the latched door on the way.
  const int site = mj_name2id(world.model(), mjOBJ_SITE, "leader/wam_tool");
  ASSERT_GE(site, 0);
  const Eigen::Vector3d start(world.data()->site_xpos + 3 * site);
  mjtNum vel[6];
  auto cycle = [&] {
    const Eigen::Vector3d target = start + std::min(1.0, world.time() / 2.0) * Eigen::Vector3d(0.25, 0.0, 0.0);
    const Eigen::Vector3d x(world.data()->site_xpos + 3 * site);
    mj_objectVelocity(world.model(), world.data(), mjOBJ_SITE, site, vel, 0);
    world.UpdatePointForce(0, c.hand.stiffness * (target - x) - c.hand.damping * Eigen::Vector3d(vel[3], vel[4], vel[5]));
    door.Update();
    return system.Cycle();
  };
  for (int k = 0; k < 1500; ++k) ASSERT_NE(cycle(), Status::kFault) << system.loop().DescribeFirstFault();
  double touching = 0;
  long allocations = 0;
  {
    testing::NoAllocScope guard;
    for (int k = 0; k < 500; ++k) {
      EXPECT_EQ(cycle(), Status::kOk) << system.loop().DescribeFirstFault();
      for (double f : world.arm("follower").BodyContactForce()) touching += f;
    }
    allocations = guard.allocations();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(touching, 500.0);  // on average more than 1 N of contact on the follower
}

// One run of the default plan under 4c-DC (no rendering).
class DoorRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    config_ = LoadDoorStudy(ScenarioFile("door.yaml"));
    log_ = RunDoorTrial(config_, "4c-DC");
    metrics_ = ScoreDoor(config_, log_);
  }
  static DoorStudyConfig config_;
  static DoorLog log_;
  static DoorMetrics metrics_;
};
DoorStudyConfig DoorRun::config_;
DoorLog DoorRun::log_;
DoorMetrics DoorRun::metrics_;

TEST_F(DoorRun, LatchHoldsUntilTheHandleReleasesItThenTheDoorOpens) {
  EXPECT_EQ(metrics_.faults, 0) << metrics_.fault_description;
  ASSERT_TRUE(std::isfinite(metrics_.time_to_unlatch));
  bool pushed_while_latched = false;
  const Log& L = log_.log;
  const auto t = L.Values("t"), latched = L.Values("latched"), door = L.Values("door_angle"),
             handle = L.Values("handle_angle"), contact = L.Values("contact");
  for (Eigen::Index k = 0; k < t.rows(); ++k) {
    if (latched(k, 0) == 0.0) continue;
    EXPECT_LE(door(k, 0), config_.door.play + 1e-3) << "t = " << t(k, 0);
    EXPECT_LT(handle(k, 0), config_.door.release_angle + 0.02) << "t = " << t(k, 0);
    pushed_while_latched = pushed_while_latched || contact(k, static_cast<int>(BodyPart::kEndEffector)) > 1.0;
  }
  EXPECT_TRUE(pushed_while_latched);  // the tool was on the handle before the bolt gave
  EXPECT_TRUE(metrics_.opened());
  EXPECT_GT(metrics_.time_to_open, metrics_.time_to_unlatch);
}

TEST_F(DoorRun, ForearmContactShowsUpInTheFollowersEstimate) {
  // Samples where only the forearm touches: the closer presses the door onto it.
  const int fa = static_cast<int>(BodyPart::kForearm), ee = static_cast<int>(BodyPart::kEndEffector);
  JointVector mean_true = JointVector::Zero(4), mean_hat = JointVector::Zero(4);
  int n = 0;
  const Log& L = log_.log;
  const auto contact = L.Values("contact"), tau_e_true = L.Values("tau_e_true"), tau_e_hat = L.Values("tau_e_hat");
  for (Eigen::Index k = 0; k < contact.rows(); ++k) {
    if (contact(k, fa) < 2.0 || contact(k, ee) > 0.0) continue;
    mean_true += tau_e_true.row(k).transpose();
    mean_hat += tau_e_hat.row(k).transpose();
    ++n;
  }
  ASSERT_GT(n, 1000) << "less than two seconds of forearm-only contact";
  mean_true /= n;
  mean_hat /= n;
  // The door pushes the forearm sideways, mostly about J1; the estimate sees the push. The
  // part it misses at J1 is held by J1's stiction (3.7 N m), which no motor current shows.
  EXPECT_GT(mean_true(0), 3.0);
  EXPECT_GT(mean_hat(0), 0.5 * mean_true(0));
  EXPECT_NEAR(mean_hat(2), mean_true(2), 0.3 * std::fabs(mean_true(2)) + 0.1);
  EXPECT_LT((mean_hat - mean_true).norm(), 0.4 * mean_true.norm()) << "hat " << mean_hat.transpose() << ", true "
                                                                    << mean_true.transpose();
  for (int j = 0; j < 4; ++j) EXPECT_LT(metrics_.estimation_body(j), 25.0) << "J" << j + 1;
}

TEST_F(DoorRun, LogsTheChannelsEnergyAndScoresItsLowest) {
  // The passivity observer's columns, as a trial logs them; the score is their lowest sum.
  const Log& L = log_.log;
  const Eigen::MatrixXd in_l = L.Values("ein_l"), in_f = L.Values("ein_f"), out_l = L.Values("eout_l"),
                        out_f = L.Values("eout_f");
  ASSERT_TRUE(in_l.allFinite() && in_f.allFinite());
  EXPECT_GT(in_l.bottomRows(1).sum() + in_f.bottomRows(1).sum(), 0.0);  // the arms put energy into the channel
  const double lowest = std::min(0.0, (in_l + in_f - out_l - out_f).rowwise().sum().minCoeff());
  EXPECT_DOUBLE_EQ(metrics_.channel_min_energy, lowest);
  EXPECT_LE(metrics_.observed_min[0], 0.0);
  EXPECT_DOUBLE_EQ(metrics_.dissipated[0], 0.0);  // the passivity controller is off by default
  EXPECT_DOUBLE_EQ(metrics_.damping_fraction[1], 0.0);
  DoorStudyResult r;
  r.metrics = {metrics_};
  const nlohmann::json j = DoorStudyMetrics(config_, r);
  EXPECT_DOUBLE_EQ(j["controllers"]["4c-DC"]["channel"]["min_energy"].get<double>(), lowest);
}

std::string Mutated(const std::string& from, const std::string& to) {
  return testing::MutatedScenario("door.yaml", from, to);
}

TEST(DoorFiles, BadInputIsRefusedWithFileAndField) {
  // A waypoint beyond the arm's reach names the waypoint and says why.
  const std::string far = Mutated("position: [1.68, -0.59, 0.44]", "position: [2.4, -0.59, 0.44]");
  DoorStudyConfig c = LoadDoorStudy(far);
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { RunDoorTrial(c, "4c-DC"); }),
              ::testing::AllOf(HasSubstr(far), HasSubstr("(through)"), HasSubstr("outside the follower's workspace")));
  // A camera the scene does not have is refused at load, not when the first frame renders: the
  // message names the file, line and key, and lists the cameras.
  const std::string camera = Mutated("camera: door", "camera: kitchen");
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { LoadDoorStudy(camera); }),
              ::testing::AllOf(HasSubstr(camera + ":"), HasSubstr("render.camera"), HasSubstr("kitchen"), HasSubstr("door_top")));
  const std::string slow = Mutated("time: 3.0, hold: 2.0", "time: 3.0, hold: 50.0");
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { LoadDoorStudy(slow); }), HasSubstr("longer than duration"));
  const std::string soft = Mutated("stiffness: 600.0", "stiffness: -600.0");
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { LoadDoorStudy(soft); }), HasSubstr("operator.stiffness"));
  const std::string missing = Mutated("position: [1.03, -0.20, 0.86], ", "");
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { LoadDoorStudy(missing); }),
              HasSubstr("operator.waypoints[0].position: missing"));
  fs::remove(far);
}

}  // namespace
}  // namespace s4c::scenarios

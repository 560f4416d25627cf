// The simulator's input seams (external joint torque, point force, payload fraction) and its
// instability path: a value that is not finite is refused where it enters, and an unstable
// MuJoCo step is reported with the time before MuJoCo's own reset, which the World undoes. In
// both cases the run faults, the clock never goes back and the arms do not teleport.

#include <s4c/scenarios/config.h>
#include <s4c/scenarios/hold_run.h>
#include <s4c/sim/world.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace s4c::sim {
namespace {

using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kCyclesBefore = 50;  // 0.1 s of holding before the bad input

std::string ModelFile(const std::string& rel) { return std::string(S4C_MODELS_DIR) + "/" + rel; }

SceneConfig SceneWithPayload() {
  SceneConfig scene = scenarios::LoadScene(ModelFile("scenes/teleop.yaml"));
  Payload p;
  p.name = "test_weight";
  p.link = scene.arms[0].chain.tip_link;
  p.mass = 1.0;
  scene.arms[0].payloads.push_back(p);
  return scene;
}

// Holds both arms for kCyclesBefore cycles, then applies `bad` before one more cycle, then runs
// `after` cycles more. Records what a test checks.
struct SeamRun {
  Status bad_cycle = Status::kOk;
  double t_before = 0, t_after_bad = 0, t_end = 0;
  std::vector<JointVector> q_before, q_after;  // true positions, per arm
  SimFault fault;
  std::string description;
  int warnings = 0;
  std::uint64_t faulted_cycles = 0;
};

SeamRun RunWithBadInput(const std::function<void(World&)>& bad, int after = 20) {
  World world(SceneWithPayload());
  scenarios::HoldControllers hold(world);
  SeamRun r;
  for (int c = 0; c < kCyclesBefore; ++c) EXPECT_EQ(hold.Cycle(), Status::kOk) << hold.loop().DescribeFirstFault();
  r.t_before = world.time();
  for (int i = 0; i < world.arm_count(); ++i) r.q_before.push_back(world.arm(i).TrueQ());
  bad(world);
  r.bad_cycle = hold.Cycle();
  r.t_after_bad = world.time();
  for (int c = 0; c < after; ++c) hold.Cycle();
  r.t_end = world.time();
  for (int i = 0; i < world.arm_count(); ++i) r.q_after.push_back(world.arm(i).TrueQ());
  r.fault = world.fault();
  r.description = hold.loop().DescribeFirstFault();
  r.warnings = world.warning_count();
  r.faulted_cycles = hold.loop().faulted_cycles();
  return r;
}

// What every refused input must show: a fault in that very cycle at that cycle's time, the
// clock going on, the arms where they were (holding: damping only, so they sag a little but do
// not jump to MuJoCo's reference pose), and no MuJoCo warning (nothing reached MuJoCo).
void ExpectRefusedInPlace(const SeamRun& r, const char* what, int arm) {
  EXPECT_EQ(r.bad_cycle, Status::kFault);
  EXPECT_EQ(r.fault.kind, SimFault::Kind::kNonFiniteInput);
  EXPECT_STREQ(r.fault.what, what);
  EXPECT_EQ(r.fault.arm, arm);
  EXPECT_NEAR(r.fault.t, kCyclesBefore * 0.002, 1e-9);
  EXPECT_NEAR(r.t_after_bad, r.t_before + 0.002, 1e-9);
  EXPECT_NEAR(r.t_end, r.t_before + 21 * 0.002, 1e-9);
  EXPECT_EQ(r.warnings, 0);
  for (size_t i = 0; i < r.q_before.size(); ++i)
    EXPECT_LT((r.q_after[i] - r.q_before[i]).cwiseAbs().maxCoeff(), 0.05)
        << "arm " << i << " moved from " << r.q_before[i].transpose() << " to " << r.q_after[i].transpose();
  EXPECT_GE(r.faulted_cycles, 1u);
  EXPECT_THAT(r.description, HasSubstr("t = 0.100 s (cycle 50)"));
  EXPECT_THAT(r.description, HasSubstr(what));
  EXPECT_THAT(r.description, HasSubstr("t = 0.1000 s"));
}

TEST(WorldSeams, NonFiniteExternalJointTorqueIsRefusedNamingTheJoint) {
  for (const double bad : {kNaN, kInf, -kInf}) {
    const SeamRun r = RunWithBadInput([bad](World& w) {
      JointVector tau = JointVector::Zero(4);
      tau(2) = bad;
      w.arm("follower").SetExternalJointTorque(tau);
    });
    ExpectRefusedInPlace(r, "external joint torque", 1);
    EXPECT_EQ(r.fault.joint, 2);
    EXPECT_THAT(r.description, HasSubstr("follower external joint torque at joint 3 is"));
  }
}

TEST(WorldSeams, ExternalJointTorqueOfTheWrongSizeIsRefused) {
  const SeamRun r = RunWithBadInput([](World& w) { w.arm("leader").SetExternalJointTorque(JointVector::Zero(7)); });
  ExpectRefusedInPlace(r, "external joint torque of the wrong size", 0);
}

TEST(WorldSeams, NonFinitePointForceIsRefusedNamingTheSlotAndBody) {
  const SeamRun r = RunWithBadInput([](World& w) {
    w.SetPointForce(3, "leader", w.arm("leader").chain().tip_link, Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0));
    w.UpdatePointForce(3, Eigen::Vector3d(0, kNaN, 0));
  });
  ExpectRefusedInPlace(r, "point force", 0);
  EXPECT_EQ(r.fault.slot, 3);
  EXPECT_THAT(r.description, HasSubstr("slot 3"));
  EXPECT_THAT(r.description, HasSubstr("y component"));
}

TEST(WorldSeams, NonFinitePointForceAtSetIsRefusedToo) {
  const SeamRun r = RunWithBadInput([](World& w) {
    w.SetPointForce(0, "follower", w.arm("follower").chain().tip_link, Eigen::Vector3d::Zero(),
                    Eigen::Vector3d(0, 0, kInf));
  });
  ExpectRefusedInPlace(r, "point force", 1);
  EXPECT_THAT(r.description, HasSubstr("z component"));
}

TEST(WorldSeams, NonFinitePayloadFractionIsRefusedAndTheMassKept) {
  double mass_after = 0, mass_built = 0;
  const SeamRun r = RunWithBadInput([&](World& w) {
    const int id = w.PayloadId("leader", "test_weight");
    w.SetPayloadFraction(id, 0.5);
    mass_built = w.model()->body_mass[id];
    w.SetPayloadFraction(id, kNaN);
    mass_after = w.model()->body_mass[id];
  });
  ExpectRefusedInPlace(r, "payload fraction", 0);
  EXPECT_DOUBLE_EQ(mass_after, mass_built);
  EXPECT_THAT(r.description, HasSubstr("test_weight"));
}

TEST(WorldSeams, FirstRefusalIsKeptAndEveryArmHolds) {
  World world(SceneWithPayload());
  JointVector tau = JointVector::Zero(4);
  tau(0) = kNaN;
  world.arm("leader").SetExternalJointTorque(tau);
  tau(0) = 0;
  tau(1) = kInf;
  world.arm("follower").SetExternalJointTorque(tau);
  EXPECT_TRUE(world.arm("leader").holding());
  EXPECT_TRUE(world.arm("follower").holding());
  EXPECT_EQ(world.fault().arm, 0);
  EXPECT_EQ(world.fault().joint, 0);
  EXPECT_EQ(world.Step(), Status::kFault);
  // The fault is reported once; the arms keep holding (their supervisors latch it).
  EXPECT_EQ(world.Step(), Status::kOk);
  EXPECT_TRUE(world.arm("follower").holding());
  EXPECT_EQ(world.arm("leader").ExternalJointTorque().cwiseAbs().maxCoeff(), 0.0);
}

// A finite torque far beyond anything physical makes qacc exceed mjMAXVAL: MuJoCo warns
// mjWARN_BADQACC and resets mjData to qpos0 and t = 0. The World reports the substep's time
// before the reset and which joint, undoes the reset, and integrates no more.
TEST(WorldSeams, InstabilityReportsTheTimeBeforeMujocosResetAndUndoesIt) {
  const SeamRun r = RunWithBadInput([](World& w) {
    JointVector tau = JointVector::Zero(4);
    tau(1) = 1e30;
    w.arm("leader").SetExternalJointTorque(tau);
  });
  EXPECT_EQ(r.bad_cycle, Status::kFault);
  EXPECT_EQ(r.fault.kind, SimFault::Kind::kUnstable);
  EXPECT_STREQ(r.fault.what, "bad qacc");
  EXPECT_EQ(r.fault.arm, 0);
  EXPECT_GE(r.fault.joint, 0);
  EXPECT_NEAR(r.fault.t, kCyclesBefore * 0.002, 1e-9);  // the first substep of the cycle
  EXPECT_NEAR(r.t_after_bad, r.t_before + 0.002, 1e-9);  // not 0.0005: the clock did not go back
  EXPECT_NEAR(r.t_end, r.t_before + 21 * 0.002, 1e-9);
  EXPECT_GE(r.warnings, 1);
  for (size_t i = 0; i < r.q_before.size(); ++i)
    EXPECT_LT((r.q_after[i] - r.q_before[i]).cwiseAbs().maxCoeff(), 1e-12) << "arm " << i << " moved";
  EXPECT_EQ(r.faulted_cycles, 21u);  // the world stays faulted
  EXPECT_THAT(r.description, HasSubstr("clock: fault, t = 0.100 s (cycle 50)"));
  EXPECT_THAT(r.description, HasSubstr("leader unstable simulation: MuJoCo found a bad qacc at joint"));
  EXPECT_THAT(r.description, HasSubstr("from t = 0.1000 s"));
}

// The same path from inside the plant: a drive offset (finite, so the plant accepts it) far
// beyond anything physical is applied from the first substep on, with no setter involved.
TEST(WorldSeams, InstabilityFromThePlantIsReportedAtItsFirstSubstep) {
  SceneConfig scene = SceneWithPayload();
  scene.arms[1].plant.offset(3) = -1e25;
  World world(scene);
  EXPECT_EQ(world.Step(), Status::kFault);
  EXPECT_EQ(world.fault().kind, SimFault::Kind::kUnstable);
  EXPECT_EQ(world.fault().arm, 1);
  EXPECT_NEAR(world.fault().t, 0.0, 1e-12);
  EXPECT_NEAR(world.time(), 0.002, 1e-12);
  EXPECT_THAT(world.DescribeFault(), HasSubstr("follower unstable simulation"));
  EXPECT_EQ(world.Step(), Status::kFault);
  EXPECT_NEAR(world.time(), 0.004, 1e-12);
}

}  // namespace
}  // namespace s4c::sim

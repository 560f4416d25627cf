// The hold run counts how long the supervisor held each joint's torque at its limit, as the
// bilateral trials do: a joint whose hold needs more than its drive's effort limit is reported,
// the others and the other arm are not.

#include <s4c/scenarios/config.h>
#include <s4c/scenarios/hold_run.h>

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace s4c::scenarios {
namespace {

namespace fs = std::filesystem;

std::string Model(const std::string& rel) { return std::string(S4C_MODELS_DIR) + "/" + rel; }

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

TEST(HoldSaturation, AJointPushedPastItsEffortLimitIsCountedAndLogged) {
  // The Table II PID's output limits sit at or under follower.urdf's efforts, so the shipped
  // hold saturates only when gravity adds to a wound-up PID. The follower's J4 effort lowered
  // to 10 N m (supervisor limit 10 N m) and a 20 N m push on it: the hold needs more than its
  // limit while the arm is pushed away.
  const fs::path dir = fs::temp_directory_path() / ("s4c_hold_sat_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::string urdf = Slurp(Model("wam/follower.urdf"));
  const std::string j4 = R"(upper="3.141592653589793" effort="27.0")";
  ASSERT_NE(urdf.find(j4), std::string::npos);
  urdf.replace(urdf.find(j4), j4.size(), R"(upper="3.141592653589793" effort="10.0")");
  std::ofstream(dir / "follower.urdf") << urdf;
  std::string arm = Slurp(Model("wam/follower.yaml"));
  arm.replace(arm.find("urdf: follower.urdf"), 19, "urdf: " + (dir / "follower.urdf").string());
  std::ofstream(dir / "follower.yaml") << arm;
  std::ofstream(dir / "scene.yaml") << "mjcf: " << Model("scenes/teleop.xml") << "\nplant: "
                                    << Model("scenes/teleop_plant.yaml") << "\narms:\n"
                                    << "  - {name: leader, arm: " << Model("wam/leader.yaml")
                                    << ", include: leader_arm.xml}\n  - {name: follower, arm: "
                                    << (dir / "follower.yaml").string() << ", include: follower_arm.xml}\n";
  sim::World world(LoadScene((dir / "scene.yaml").string()));
  ASSERT_EQ(world.arm(1).name(), "follower");
  JointVector push = JointVector::Zero(world.arm(1).dof());
  push(3) = 20.0;
  world.arm(1).SetExternalJointTorque(push);
  std::vector<HoldLog> logs;
  for (int i = 0; i < world.arm_count(); ++i) logs.emplace_back(world.arm(i).dof(), 250);
  const HoldRunResult r = RunHold(world, 0.5, &logs);
  ASSERT_EQ(r.saturation.size(), 2u);
  const SaturationTime& follower = r.saturation[1];
  EXPECT_GT(follower.seconds(3), 0.0) << "first fault: " << r.first_fault;
  EXPECT_LE(follower.fraction(3), 1.0);
  EXPECT_EQ(follower.seconds(0), 0.0);
  EXPECT_DOUBLE_EQ(r.saturation[0].seconds.sum(), 0.0);  // the leader was not pushed
  // The log's sat channel holds the same cycles (its 250 rows are the whole 0.5 s).
  const Log::Series sat = logs[1].log().Values("sat");
  EXPECT_DOUBLE_EQ(sat.col(3).sum() * world.control_period(), follower.seconds(3));
  EXPECT_DOUBLE_EQ(logs[0].log().Values("sat").sum(), 0.0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace s4c::scenarios

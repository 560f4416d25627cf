// The per-arm program: its deployment file's refusals, the one-arm world of the sim backend,
// and a leader and a follower program in one test process (two real-time threads, two UDP
// links on localhost, two simulated arms paced in real time) that sync, link and track.

#include <s4c/hw/arm_program.h>
#include <s4c/hw/sim_backend.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/experiments.h>
#include <s4c/sim/world.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

namespace s4c::hw {
namespace {

namespace fs = std::filesystem;

std::string Models() { return S4C_MODELS_DIR; }
std::string Deploy(const std::string& name) { return Models() + "/deploy/" + name; }

// A deployment file in a temporary folder next to copies of nothing: paths inside are absolute.
std::string WriteFile(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "s4c_arm_program_test";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

std::string Minimal(const std::string& extra, const std::string& role = "leader", const std::string& peer = "127.0.0.1:15002") {
  return "role: " + role + "\narm: " + Models() + "/wam/" + (role == "follower" ? "follower" : "leader") +
         ".yaml\nlink:\n  peer: " + peer + "\n" + extra;
}

std::string LoadError(const std::string& path) {
  try {
    LoadDeployment(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Deployment, ExamplesLoad) {
  for (const char* f : {"leader_free_motion.yaml", "follower_free_motion.yaml", "leader_hard_contact.yaml",
                        "follower_hard_contact.yaml"}) {
    const Deployment d = LoadDeployment(Deploy(f));
    EXPECT_TRUE(fs::exists(d.arm)) << f;
    EXPECT_TRUE(fs::exists(d.parameters)) << f << ": " << d.parameters;
    EXPECT_TRUE(fs::exists(d.sim.scenario)) << f;
    EXPECT_EQ(d.controller.side.link_policy.steady_time, LinkPolicy::DeploymentDefaults().steady_time);
  }
  const Deployment l = LoadDeployment(Deploy("leader_free_motion.yaml"));
  EXPECT_EQ(l.side(), 0);
  EXPECT_EQ(l.sim.operator_kind, SimOperator::kFreeMotion);
  EXPECT_EQ(l.controller.architecture, "4c-DC");
  EXPECT_EQ(fs::path(l.parameters).filename(), "leader_coulomb.yaml");
}

TEST(Deployment, UnknownKeyNamesFileLineAndTheAllowedKeys) {
  const std::string path = WriteFile("unknown.yaml", Minimal("duraton: 3\n"));
  const std::string e = LoadError(path);
  EXPECT_NE(e.find(path + ":5: duraton: unknown key"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean duration?"), std::string::npos) << e;
}

TEST(Deployment, WrongRoleNamesTheLineAndTheRoles) {
  const std::string path = WriteFile("role.yaml", Minimal("", "folower"));
  const std::string e = LoadError(path);
  EXPECT_NE(e.find(path + ":1: role: expected leader or follower, found 'folower'"), std::string::npos) << e;
}

TEST(Deployment, BadAddressesAreRefusedWithTheirField) {
  std::string path = WriteFile("peer.yaml", Minimal("", "leader", "127.0.0:15002"));
  std::string e = LoadError(path);
  EXPECT_NE(e.find(path + ":4: link.peer: expected an IPv4 address"), std::string::npos) << e;
  path = WriteFile("port.yaml", Minimal("", "leader", "127.0.0.1:99999"));
  e = LoadError(path);
  EXPECT_NE(e.find(path + ":4: link.peer: expected a port 0..65535"), std::string::npos) << e;
  path = WriteFile("local.yaml", Minimal("  local: somewhere\n"));
  e = LoadError(path);
  EXPECT_NE(e.find(path + ":5: link.local: expected address:port"), std::string::npos) << e;
}

TEST(Deployment, ArmDependentSizesAndBlocksAreChecked) {
  std::string path = WriteFile("safety.yaml", Minimal("safety: {torque_limit: [10, 10]}\n"));
  std::string e = LoadError(path);
  EXPECT_NE(e.find(path + ":5: safety.torque_limit: expected 4 values"), std::string::npos) << e;
  path = WriteFile("arch.yaml", Minimal("controller: {architecture: 5c-XY}\n"));
  e = LoadError(path);
  EXPECT_NE(e.find(path + ":5: controller.architecture: expected one of 2c-GC"), std::string::npos) << e;
  path = WriteFile("gain.yaml", Minimal("controller: {force_gain: 1.5}\n"));
  e = LoadError(path);
  EXPECT_NE(e.find(path + ":5: controller.force_gain"), std::string::npos) << e;
  path = WriteFile("rt.yaml", Minimal("realtime: {priority: 120}\n"));
  e = LoadError(path);
  EXPECT_NE(e.find(path + ":5: realtime.priority"), std::string::npos) << e;
  path = WriteFile("op.yaml", Minimal("sim: {operator: free_motion}\n", "follower"));
  e = LoadError(path);
  EXPECT_NE(e.find(path + ":5: sim.operator"), std::string::npos) << e;
  path = WriteFile("arm.yaml", "role: leader\narm: nowhere.yaml\nlink: {peer: 127.0.0.1:1}\n");
  e = LoadError(path);
  EXPECT_NE(e.find(path + ":2: arm: "), std::string::npos) << e;
}

// The sim backend's world: the scene file's follower omitted, the leader alone moves as it
// does in the full scene (the arms do not touch; it keeps its random stream).
TEST(OneArmWorld, OmitsTheOtherArmAndKeepsThisOnesMotion) {
  sim::SceneConfig full = scenarios::LoadScene(Models() + "/scenes/teleop.yaml");
  for (auto& a : full.arms) a.plant.torque_noise = JointVector::Constant(4, 0.05);
  sim::SceneConfig one = full;
  one.omit_arms = {"follower"};
  sim::World both(full), alone(one);
  ASSERT_EQ(alone.arm_count(), 1);
  EXPECT_EQ(alone.arm(0).name(), "leader");
  EXPECT_THROW(alone.arm("follower"), ConfigError);
  EXPECT_LT(alone.model()->nbody, both.model()->nbody);
  const JointVector tau = (JointVector(4) << 1.0, -2.0, 0.5, 0.3).finished();
  ArmState s = ArmState::Zero(4);
  for (int k = 0; k < 250; ++k) {
    for (sim::World* w : {&both, &alone}) {
      w->arm("leader").Read(&s);
      w->arm("leader").Write(tau);
      ASSERT_EQ(w->Step(), Status::kOk);
    }
  }
  const JointVector a = both.arm("leader").TrueQ(), b = alone.arm("leader").TrueQ();
  EXPECT_GT((a - full.arms[0].q_initial).norm(), 1e-3);  // it moved
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-9);
  sim::SceneConfig bad = full;
  bad.omit_arms = {"folower"};
  EXPECT_THROW(sim::World{bad}, ConfigError);
}

// 2c-GC: in this free motion the lockstep's 4c-DC and 4c-GC trip the leader's velocity guard
// (J4, 0.82 and 0.86 s into trial 0), so they could not show the lockstep's tracking.
constexpr const char* kArchitecture = "2c-GC";

Deployment ForTest(const std::string& file, const std::string& log, double duration = 3.0) {
  Deployment d = LoadDeployment(Deploy(file));
  d.controller.architecture = kArchitecture;
  d.link.local = "127.0.0.1:0";  // any free port; the test joins the two
  d.duration = duration;
  d.log = log;
  d.realtime.scheduling = false;
  d.realtime.lock_memory = false;
  // Both arms start at the sync pose: a short (null) move leaves more of the 3 s linked.
  d.controller.side.link_policy.sync_min_time = 0.2;
  return d;
}

// Leader and follower as two programs of this process, each with its real-time thread, its UDP
// end on localhost and its own simulated arm paced at 500 Hz: 3 s of the free-motion scenario.
TEST(ArmPrograms, LeaderAndFollowerSyncLinkAndTrackOverUdp) {
  const fs::path out = fs::temp_directory_path() / "s4c_arm_program_test" / "free_motion";
  fs::remove_all(out);
  ArmProgram leader(ForTest("leader_free_motion.yaml", (out / "leader").string()), MakeSimBackend);
  ArmProgram follower(ForTest("follower_free_motion.yaml", (out / "follower").string()), MakeSimBackend);
  leader.SetPeer("127.0.0.1:" + std::to_string(follower.local_port()));
  follower.SetPeer("127.0.0.1:" + std::to_string(leader.local_port()));
  leader.Start();
  follower.Start();
  while (!leader.done() || !follower.done()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const ArmRunSummary l = leader.Finish(), f = follower.Finish();
  std::printf("%s\n%s\n", l.Text().c_str(), f.Text().c_str());
  for (const ArmRunSummary* s : {&l, &f}) {
    EXPECT_EQ(s->cycles, 1500u);
    EXPECT_TRUE(s->ever_linked) << s->role;
    EXPECT_GT(s->time_linked, 2.0) << s->role;  // the 0.2 s move, 0.2 s of steady reception, the 0.5 s ramp
    EXPECT_EQ(s->faulted_cycles, 0u) << s->first_fault;
    EXPECT_GT(s->packets_accepted, 1000u);
    EXPECT_EQ(s->log_rows, 1500u);
    EXPECT_EQ(s->log_dropped, 0u);
    EXPECT_GE(s->rtt_median, 0.0);
    // sync -> ready -> ramp -> linked, and after that only the hold of the end (the peer's
    // process stopping first: 20 ms of silence), in the last 0.1 s.
    const auto linked = std::find_if(s->transitions.begin(), s->transitions.end(),
                                     [](const LinkTransition& x) { return x.to == LinkState::kLinked; });
    ASSERT_NE(linked, s->transitions.end()) << s->role;
    EXPECT_LT(linked->t, 1.0) << s->role;
    for (auto x = linked + 1; x != s->transitions.end(); ++x) EXPECT_GT(x->t, 2.9) << s->role << " -> " << ToString(x->to);
    // No transition steps the torque by more than a small part of the arms' torques (tens of N m):
    // measured 0.4 to 1.4 N m at ramp -> linked, where the operator starts, the larger ones with
    // stalls of 30 ms on this loaded machine; the others below 0.5 N m.
    for (const LinkTransition& x : s->transitions) EXPECT_LT(x.max_torque_step, 3.0) << ToString(x.from) << " -> " << ToString(x.to);
  }
  EXPECT_TRUE(fs::exists(out / "leader" / kSummaryFile));

  // The metrics of the linked part, by the lockstep's scoring, against the lockstep trial of the
  // same scenario, magnitude, trial and seed over the same operator time.
  scenarios::ExperimentConfig config = scenarios::LoadExperiment(Models() + "/../scenarios/free_motion.yaml");
  const scenarios::TrialLog deployed = ArmLogsToTrial(config, (out / "leader").string(), (out / "follower").string());
  const double operated = static_cast<double>(deployed.log.rows()) * 0.002;
  ASSERT_GT(operated, 1.5);
  config.duration = operated;
  const scenarios::TrialMetrics m = scenarios::Score(config, deployed);
  const scenarios::TrialMetrics lockstep = scenarios::Score(config, scenarios::RunTrial(config, kArchitecture, 0, 0));
  std::printf("lockstep: %d faults %s; max |q_l - q_f| %.4f rad (deployed %.4f)\n", lockstep.faults,
              lockstep.fault_description.c_str(), lockstep.max_position_error, m.max_position_error);
  for (int j = 0; j < 4; ++j) {
    std::printf("J%d tracking NRMSE: deployed %.3f %%, lockstep %.3f %%\n", j + 1, m.tracking_nrmse(j), lockstep.tracking_nrmse(j));
    // The same controller over UDP in real time tracks as in lockstep: within a quarter of the
    // lockstep's figure plus one point (the deployed run links through a ramp, and its cycles
    // are paced by a shared machine's scheduler).
    EXPECT_NEAR(m.tracking_nrmse(j), lockstep.tracking_nrmse(j), 0.25 * lockstep.tracking_nrmse(j) + 1.0) << "J" << j + 1;
  }
  EXPECT_EQ(lockstep.faults, 0);
  EXPECT_LT(m.max_position_error, 2 * lockstep.max_position_error + 0.005);
}

// Hard contact, the same way: the weight hung on the leader once linked, the follower in the
// scene with the kitchen scale. The headline joint J2 transmits the weight as in lockstep.
TEST(ArmPrograms, HardContactTransmitsTheWeightAsTheLockstep) {
  const fs::path out = fs::temp_directory_path() / "s4c_arm_program_test" / "hard_contact";
  fs::remove_all(out);
  ArmProgram leader(ForTest("leader_hard_contact.yaml", (out / "leader").string(), 3.5), MakeSimBackend);
  ArmProgram follower(ForTest("follower_hard_contact.yaml", (out / "follower").string(), 3.5), MakeSimBackend);
  leader.SetPeer("127.0.0.1:" + std::to_string(follower.local_port()));
  follower.SetPeer("127.0.0.1:" + std::to_string(leader.local_port()));
  leader.Start();
  follower.Start();
  while (!leader.done() || !follower.done()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const ArmRunSummary l = leader.Finish(), f = follower.Finish();
  EXPECT_EQ(l.faulted_cycles + f.faulted_cycles, 0u) << l.first_fault << f.first_fault;
  scenarios::ExperimentConfig config = scenarios::LoadExperiment(Models() + "/../scenarios/hard_contact.yaml");
  const scenarios::TrialLog deployed = ArmLogsToTrial(config, (out / "leader").string(), (out / "follower").string());
  config.duration = static_cast<double>(deployed.log.rows()) * 0.002;
  ASSERT_GT(config.duration, 2.5);  // the weight fully hung (load_time 2 s) before the steady window
  const scenarios::TrialMetrics m = scenarios::Score(config, deployed);
  const scenarios::TrialMetrics lockstep = scenarios::Score(config, scenarios::RunTrial(config, kArchitecture, 0, 0));
  std::printf("J2: Z11 deployed %.1f, lockstep %.1f N m/rad; force tracking deployed %.3f %%, lockstep %.3f %%\n", m.z11(1),
              lockstep.z11(1), m.force_tracking_nrmse(1), lockstep.force_tracking_nrmse(1));
  EXPECT_EQ(lockstep.faults, 0);
  EXPECT_NEAR(m.z11(1), lockstep.z11(1), 0.1 * lockstep.z11(1));
  EXPECT_NEAR(m.force_tracking_nrmse(1), lockstep.force_tracking_nrmse(1), 0.5 * lockstep.force_tracking_nrmse(1) + 1.0);
}

}  // namespace
}  // namespace s4c::hw

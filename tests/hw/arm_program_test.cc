// The per-arm program: its deployment file's refusals, the one-arm world of the sim backend,
// and a leader and a follower program in one test process (two real-time threads, two UDP
// links on localhost, two simulated arms paced in real time) that sync, link and track.

#include <s4c/controller/run/fake_arm.h>
#include <s4c/hw/arm_program.h>
#include <s4c/hw/sim_backend.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/door_study.h>
#include <s4c/scenarios/experiments.h>
#include <s4c/sim/world.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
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
                        "follower_hard_contact.yaml", "leader_door.yaml", "follower_door.yaml", "leader_delayed.yaml",
                        "follower_delayed.yaml"}) {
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
  EXPECT_EQ(LoadDeployment(Deploy("leader_door.yaml")).sim.operator_kind, SimOperator::kDoor);
  for (const char* f : {"leader_delayed.yaml", "follower_delayed.yaml"}) {
    const Deployment d = LoadDeployment(Deploy(f));
    EXPECT_TRUE(d.controller.side.passivity.controller) << f;
    EXPECT_GT(d.controller.side.link_policy.max_delay, 0.05) << f;  // over the rehearsal's 50 ms
  }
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

// The passivity controller is off unless the controller block switches it on, as in a
// scenario's; a misspelt key in its block is refused by file, line and key.
TEST(Deployment, ThePassivityControllerIsSwitchedOnInTheControllerBlock) {
  EXPECT_FALSE(LoadDeployment(WriteFile("pc_default.yaml", Minimal(""))).controller.side.passivity.controller);
  const Deployment on = LoadDeployment(WriteFile("pc_on.yaml", Minimal("controller:\n  passivity: {controller: on}\n")));
  EXPECT_TRUE(on.controller.side.passivity.controller);
  const std::string path = WriteFile("pc_typo.yaml", Minimal("controller:\n  passivity: {controler: on}\n"));
  const std::string e = LoadError(path);
  EXPECT_NE(e.find(path + ":6: controller.passivity.controler: unknown key"), std::string::npos) << e;
  const std::string bad = WriteFile("pc_bad.yaml", Minimal("controller:\n  passivity: {controller: maybe}\n"));
  EXPECT_NE(LoadError(bad).find(bad + ":6: controller.passivity.controller: expected true or false"), std::string::npos)
      << LoadError(bad);
}

// The barrett block is checked where the other blocks are (s4c::arm, no libbarrett), by
// file:line:key, whichever program reads the file.
TEST(Deployment, BarrettBlockIsCheckedByFileLineAndKey) {
  std::string path = WriteFile("bus.yaml", Minimal("barrett:\n  bus: eth0\n"));
  std::string e = LoadError(path);
  EXPECT_NE(e.find(path + ":6: barrett.bus: expected a SocketCAN interface can<N>"), std::string::npos) << e;
  path = WriteFile("dof.yaml", Minimal("barrett: {dof: 6}\n"));
  e = LoadError(path);
  EXPECT_NE(e.find(path + ":5: barrett.dof: expected 4 or 7"), std::string::npos) << e;
  // The follower's WAM has 7 joints unless told otherwise: its hold gains are 7.
  path = WriteFile("kp.yaml", Minimal("barrett:\n  hold_kp: [900, 2500, 600, 500]\n", "follower"));
  e = LoadError(path);
  EXPECT_NE(e.find(path + ":6: barrett.hold_kp: expected 7 values"), std::string::npos) << e;
  path = WriteFile("kd.yaml", Minimal("barrett:\n  hold_kd: [10, 20, -5, 2]\n"));
  e = LoadError(path);
  EXPECT_NE(e.find(path + ":6: barrett.hold_kd: expected finite values >= 0"), std::string::npos) << e;
  path = WriteFile("key.yaml", Minimal("backend: barrett\nbarrett: {link: key}\n"));
  e = LoadError(path);
  EXPECT_NE(e.find(path + ":6: barrett.link: key and start ask to link, which needs controller.link_policy.relink: request"),
            std::string::npos) << e;
  path = WriteFile("request.yaml", Minimal("backend: barrett\ncontroller: {link_policy: {relink: request}}\n"));
  e = LoadError(path);
  EXPECT_NE(e.find("barrett.link: controller.link_policy.relink is request, so say when to ask"), std::string::npos) << e;
  path = WriteFile("conf.yaml", Minimal("backend: barrett\nbarrett: {config: no_such_wam4.conf}\n"));
  e = LoadError(path);
  EXPECT_NE(e.find(path + ":6: barrett.config: no libbarrett config file"), std::string::npos) << e;
  path = WriteFile("typo.yaml", Minimal("barrett: {buss: can0}\n"));
  e = LoadError(path);
  EXPECT_NE(e.find(path + ":5: barrett.buss: unknown key"), std::string::npos) << e;

  const Deployment ok = LoadDeployment(WriteFile("ok.yaml", Minimal("backend: barrett\ncontroller: {link_policy: {relink: request}}\n"
                                                                  "barrett: {bus: can1, link: start}\n", "follower")));
  EXPECT_EQ(ok.barrett.BusPort(), 1);
  EXPECT_EQ(ok.barrett.ArmDof(ok.leader()), 7);
  EXPECT_EQ(ok.barrett.link, BarrettLink::kStart);
}

TEST(Deployment, BarrettExamplesLoadUpToTheirLibbarrettConfig) {
  for (const char* f : {"leader_barrett.yaml", "follower_barrett.yaml"}) {
    // The examples name the lab PCs' /etc/barrett; where that is missing only that is refused.
    const std::string e = LoadError(Deploy(f));
    if (!e.empty()) {
      EXPECT_NE(e.find("barrett.config: no libbarrett config file '/etc/barrett/"), std::string::npos) << e;
    }
  }
}

// A backend whose arm drives the cycle, as libbarrett's execution manager does: a thread of the
// backend's calls RunCycle every 2 ms; the program starts no loop of its own.
class DrivenFakeBackend final : public ArmProgramBackend, public Clock {
 public:
  explicit DrivenFakeBackend(const ArmProgramContext& c)
      : arm_(c.model, ArmPlant::Ideal(c.model.dof()), 0.002, JointVector::Zero(c.model.dof())) {}
  ~DrivenFakeBackend() override { StopCycles(); }
  ArmBackend& arm() noexcept override { return arm_; }
  Clock& clock() noexcept override { return *this; }
  std::string Describe() const override { return "driven fake"; }
  bool drives_cycle() const noexcept override { return true; }
  void StartCycles(DrivenLoop* loop) override {
    loop_ = loop;
    thread_ = std::thread([this] {
      auto next = std::chrono::steady_clock::now();
      while (!stop_.load()) {
        loop_->RunCycle();
        ++calls_;
        if (arm_.holding()) held_calls_.store(held_calls_.load() + 1);
        next += std::chrono::milliseconds(2);
        std::this_thread::sleep_until(next);
      }
    });
  }
  void StopCycles() override {
    stop_.store(true);
    if (thread_.joinable()) {
      thread_.join();
      ++stops_;
    }
  }
  // Clock: the arm steps once per cycle; the pace is the thread's.
  double period() const noexcept override { return 0.002; }
  double now() const noexcept override { return static_cast<double>(ticks_) * 0.002; }
  Status Tick() noexcept override {
    ++ticks_;
    return arm_.Step();
  }

  DrivenLoop* loop_ = nullptr;
  std::atomic<int> held_calls_{0};
  int calls_ = 0, stops_ = 0;

 private:
  FakeArm arm_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::uint64_t ticks_ = 0;
};

Deployment DrivenDeployment(const std::string& log, double duration) {
  Deployment d = LoadDeployment(WriteFile("driven.yaml", Minimal("", "leader", "127.0.0.1:9")));
  d.link.local = "127.0.0.1:0";
  d.duration = duration;
  d.log = log;
  return d;
}

TEST(ArmProgramDriven, TheBackendsCyclesRunTheLoopAndAfterTheEndTheArmHolds) {
  const fs::path out = fs::temp_directory_path() / "s4c_arm_program_test" / "driven";
  fs::remove_all(out);
  DrivenFakeBackend* backend = nullptr;
  ArmProgram program(DrivenDeployment(out.string(), 0.4), [&](const ArmProgramContext& c) {
    auto b = std::make_unique<DrivenFakeBackend>(c);
    backend = b.get();
    return b;
  });
  program.Start();
  while (!program.done()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  // Calls that come between the run's end and StopCycles hold the arm.
  while (backend->held_calls_.load() < 5) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  const ArmRunSummary s = program.Finish();
  EXPECT_EQ(backend->stops_, 1);
  EXPECT_EQ(s.cycles, 200u);
  EXPECT_EQ(s.log_rows, 200u);
  EXPECT_GT(backend->calls_, 200);
  EXPECT_EQ(s.faulted_cycles, 0u) << s.first_fault;
  EXPECT_EQ(s.arm_event, "");
  // The program's clock observed the backend's cycles: 199 gaps of about 2 ms, none ticked by it.
  EXPECT_EQ(s.clock.cycles, 199u);
  EXPECT_LT(s.clock.lateness_median, 0.002);
  EXPECT_EQ(s.realtime_warning, "");
  std::ifstream json(out / kSummaryFile);
  const std::string text((std::istreambuf_iterator<char>(json)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"arm_event\": \"\""), std::string::npos) << text;
}

TEST(ArmProgramDriven, AnArmEventEndsTheRunAndIsInTheSummary) {
  const fs::path out = fs::temp_directory_path() / "s4c_arm_program_test" / "driven_event";
  fs::remove_all(out);
  DrivenFakeBackend* backend = nullptr;
  ArmProgram program(DrivenDeployment(out.string(), 0.0), [&](const ArmProgramContext& c) {
    auto b = std::make_unique<DrivenFakeBackend>(c);
    backend = b.get();
    return b;
  });
  program.Start();
  while (program.Progress().cycles < 50) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  EXPECT_FALSE(program.done());
  backend->loop_->End("E-stop");  // as the session's monitor thread does
  EXPECT_TRUE(program.done());
  const ArmRunSummary s = program.Finish();
  EXPECT_EQ(s.arm_event, "E-stop");
  EXPECT_GE(s.cycles, 50u);
  EXPECT_NE(s.Text().find("ended by the arm: E-stop"), std::string::npos);
  std::ifstream json(out / kSummaryFile);
  const std::string text((std::istreambuf_iterator<char>(json)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"arm_event\": \"E-stop\""), std::string::npos) << text;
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

  // The passivity observer at each side: its four energies per joint in the log, its smallest
  // W and dissipated energy in the summary. The controller is off by default: nothing is
  // dissipated. The leader's E_in reached the follower in the packets: what the follower took
  // last is at most what the leader had put in by its end, and not nothing.
  for (const ArmProgram* p : {&leader, &follower}) {
    const std::vector<std::string>& c = p->columns();
    for (const char* name : {"E_in.J1[J]", "E_out.J4[J]", "W.J2[J]", "dissipated.J3[J]"})
      EXPECT_NE(std::find(c.begin(), c.end(), name), c.end()) << name;
  }
  for (const ArmRunSummary* s : {&l, &f}) {
    EXPECT_FALSE(s->passivity_controller);
    ASSERT_EQ(s->min_observed.size(), 4u);
    ASSERT_EQ(s->dissipated.size(), 4u);
    EXPECT_EQ(s->dissipated_total, 0.0);
    for (int j = 0; j < 4; ++j) EXPECT_LE(s->min_observed[j], 0.0);  // W starts at 0
  }
  const JointVector& put_in = leader.side().passivity()->energy_in();
  const JointVector& received = follower.side().passivity()->peer_in();
  EXPECT_GT(put_in.sum(), 0.0);
  for (int j = 0; j < 4; ++j) EXPECT_LE(received(j), put_in(j)) << "J" << j + 1;
  EXPECT_GT(received.sum(), 0.5 * put_in.sum());
  const std::string json = l.Json();
  EXPECT_NE(json.find("\"passivity\": {\"controller\": false, \"min_observed\": ["), std::string::npos) << json;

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

// A side's log: its header and rows (NaN for empty cells).
struct SideLog {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int Column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i].rfind(name + "[", 0) == 0) return static_cast<int>(i);
    return -1;
  }
};

SideLog ReadSideLog(const fs::path& dir) {
  std::ifstream in(dir / kSideLogFile);
  SideLog log;
  std::string line, cell;
  std::getline(in, line);
  std::stringstream h(line);
  while (std::getline(h, cell, ',')) log.header.push_back(cell);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream r(line);
    while (std::getline(r, cell, ',')) row.push_back(cell.empty() ? std::nan("") : std::strtod(cell.c_str(), nullptr));
    row.resize(log.header.size(), std::nan(""));
    log.rows.push_back(std::move(row));
  }
  return log;
}

// The leader's operator: door needs the door study's plan; a trial scenario has none.
TEST(ArmPrograms, TheDoorOperatorNeedsADoorScenario) {
  Deployment d = ForTest("leader_door.yaml", "");
  d.sim.scenario = Models() + "/../scenarios/free_motion.yaml";
  try {
    ArmProgram program(d, MakeSimBackend);
    ADD_FAILURE() << "a door operator with a free-motion scenario was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sim.operator: door needs a door scenario"), std::string::npos) << e.what();
  }
}

// The door study split over two programs: the leader's world has the operator's hand, the
// follower's the door. 3 s: they link within 1 s, and the hand, holding its start until then,
// heads for the plan's first waypoint (the approach, 3 s away); the door stays latched and shut,
// and the follower's log says so in the door's columns.
TEST(ArmPrograms, DoorLeadersHandHeadsForTheFirstWaypointAndTheFollowerLogsTheDoor) {
  const fs::path out = fs::temp_directory_path() / "s4c_arm_program_test" / "door";
  fs::remove_all(out);
  Deployment dl = ForTest("leader_door.yaml", (out / "leader").string()), df = ForTest("follower_door.yaml", (out / "follower").string());
  dl.controller.architecture = df.controller.architecture = "4c-DC";  // the files' and the study's
  ArmProgram leader(dl, MakeSimBackend);
  ArmProgram follower(df, MakeSimBackend);
  leader.SetPeer("127.0.0.1:" + std::to_string(follower.local_port()));
  follower.SetPeer("127.0.0.1:" + std::to_string(leader.local_port()));
  leader.Start();
  follower.Start();
  while (!leader.done() || !follower.done()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const ArmRunSummary l = leader.Finish(), f = follower.Finish();
  for (const ArmRunSummary* s : {&l, &f}) {
    EXPECT_TRUE(s->ever_linked) << s->role;
    EXPECT_EQ(s->faulted_cycles, 0u) << s->first_fault;
  }

  // Where the plan's first waypoint puts the leader's tool, mapped as the lockstep run maps it.
  const scenarios::DoorStudyConfig study = scenarios::LoadDoorStudy(Models() + "/../scenarios/door.yaml");
  sim::SceneConfig scene = scenarios::LoadScene(Models() + "/" + study.scene);
  for (auto& a : scene.arms) a.q_initial = study.settings.start;
  sim::World both(scene);
  const Eigen::Vector3d approach = scenarios::MapPlanToLeader(study, both).leader_targets[0];

  const SideLog L = ReadSideLog(out / "leader");
  const int op = L.Column("operator_t"), x = L.Column("hand_position.x"), xd = L.Column("hand_target.x"), phase = L.Column("phase");
  ASSERT_GE(std::min({op, x, xd, phase}), 0);
  auto at = [&](std::size_t k, int c) { return Eigen::Vector3d(L.rows[k][c], L.rows[k][c + 1], L.rows[k][c + 2]); };
  std::size_t first = 0;
  while (first < L.rows.size() && !std::isfinite(L.rows[first][op])) ++first;
  ASSERT_LT(first + 500, L.rows.size()) << "the hand's plan ran less than 1 s";
  // Until linked, the hand holds the tool where the arm started: the plan's start.
  for (std::size_t k = 0; k < first; ++k) {
    ASSERT_LT((at(k, xd) - at(0, xd)).norm(), 1e-12) << "row " << k;
    ASSERT_EQ(L.rows[k][phase], 0.0);
  }
  EXPECT_LT((at(first, x) - at(0, xd)).norm(), 0.01);
  const double start = (at(first, x) - approach).norm(), end = (at(L.rows.size() - 1, x) - approach).norm();
  const double planned = start - (at(L.rows.size() - 1, xd) - approach).norm();
  std::printf("hand to the approach waypoint: %.3f m at the plan's start, %.3f m after %.2f s (the plan's target %.3f m nearer)\n",
              start, end, L.rows.back()[op], planned);
  EXPECT_GT(start, 0.05);  // there is a way to go
  EXPECT_GT(planned, 0.3 * start);
  EXPECT_LT(end, start - 0.5 * planned);  // the tool followed at least half of it

  const SideLog F = ReadSideLog(out / "follower");
  const int angle = F.Column("door_angle"), handle = F.Column("handle_angle"), latched = F.Column("latched");
  ASSERT_GE(std::min({angle, handle, latched}), 0) << "the follower's log has no door columns";
  ASSERT_FALSE(F.rows.empty());
  for (const auto& r : F.rows) {
    ASSERT_EQ(r[latched], 1.0);  // the approach stays clear of the handle
    ASSERT_LT(std::abs(r[angle]), 0.006);  // within the bolt's play (0.005 rad)
    ASSERT_LT(std::abs(r[handle]), 0.05);
  }
}

}  // namespace
}  // namespace s4c::hw

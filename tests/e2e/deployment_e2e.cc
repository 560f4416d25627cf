// End-to-end tests of the deployment: two s4c-arm processes with simulated arms paced in real
// time on localhost, talking through an s4c-relay process, as a lab would rehearse before it
// meets the arms. Each test starts the programs as children (killed by a guard if the test
// fails), gives them a fresh folder, and judges them by what they leave: summary.json, side.csv
// and the relay's counters. ctest label `e2e`.
//
//   - free motion and hard contact, 4c-DC and 2c-GC, through the relay unimpaired: the
//     lockstep's metrics (scenarios::RunTrial / Score over the same operator time);
//   - the leader killed (SIGKILL) mid-run, three times: the follower holds within the link's
//     20 ms timeout plus one cycle, without a torque step above the stated bound, and re-links
//     with the restarted leader on the same port;
//   - an impaired link (20 % loss, 50 ms + 10 ms jitter, 5 % corruption): nothing faults, the
//     sides hold, every corrupted packet is refused and the counters add up; a light impairment
//     (5 % loss, 10 ms + 2 ms) stays linked and tracks as the lockstep with the same link;
//   - 50 ms one way each way, 2c-GC and 4c-DC, with the passivity controller on (controller/
//     teleop/passivity.h): 20 s of free motion, linked throughout, no fault, and the energy each
//     side's observer logs (its E_in travelling in the packets) keeps W above -0.1 J at every
//     joint and cycle; with it off, the same 2c-GC run faults and the observer's W goes negative.

#include <s4c/hw/sim_backend.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/experiments.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <regex>
#include <sstream>
#include <thread>
#include <vector>

extern char** environ;

namespace s4c::hw {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using json = nlohmann::json;

constexpr double kPeriod = 0.002;
// The bound every link transition keeps (tests/teleop/link_life_test.cc): 1 N m per cycle.
constexpr double kStepBound = 1.0;

std::string Models() { return S4C_MODELS_DIR; }
std::string Scenario(const std::string& name) { return Models() + "/../scenarios/" + name; }

std::string Read(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Waits for `ready` with a deadline, looking every 5 ms; false on timeout.
bool WaitFor(const std::function<bool()>& ready, double seconds) {
  const auto until = Clock::now() + std::chrono::duration<double>(seconds);
  while (!ready()) {
    if (Clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

// A passing test's folder goes; a failing one's stays for a look (its path is in the output).
void RemoveIfPassed(const fs::path& dir) {
  if (::testing::Test::HasFailure())
    std::printf("kept for a look: %s\n", dir.c_str());
  else
    fs::remove_all(dir);
}

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("s4c_e2e_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A child process, its stdout and stderr in `dir`/`name`.{out,err}; killed and reaped when the
// guard goes out of scope, so a failing test leaves no arm running.
class Child {
 public:
  Child(const fs::path& dir, const std::string& name, std::vector<std::string> args)
      : out_(dir / (name + ".out")), err_(dir / (name + ".err")) {
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t io;
    posix_spawn_file_actions_init(&io);
    posix_spawn_file_actions_addopen(&io, 1, out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&io, 2, err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (posix_spawn(&pid_, argv[0], &io, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&io);
  }
  ~Child() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  bool running() const { return pid_ > 0; }
  void Signal(int sig) const {
    if (pid_ > 0) kill(pid_, sig);
  }
  /// The exit code (128 + signal when killed); -1 after `seconds` (the child is then killed).
  int Wait(double seconds) {
    int status = 0;
    const bool ended = pid_ > 0 && WaitFor([&] { return waitpid(pid_, &status, WNOHANG) == pid_; }, seconds);
    if (!ended) return -1;
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  std::string out() const { return Read(out_); }
  std::string err() const { return Read(err_); }

 private:
  fs::path out_, err_;
  pid_t pid_ = -1;
};

// The relay with its sockets on free ports (read from its ports file).
struct Relay {
  std::unique_ptr<Child> child;
  std::string leader_side, follower_side;
  fs::path summary;
};

Relay StartRelay(const fs::path& dir, std::vector<std::string> impairment, const std::string& leader_listen = "127.0.0.1:0",
                 const std::string& follower_listen = "127.0.0.1:0") {
  Relay r;
  r.summary = dir / "relay.json";
  std::vector<std::string> args = {S4C_RELAY_BINARY, "--leader-listen", leader_listen, "--follower-listen", follower_listen,
                                   "--ports-file", (dir / "relay.ports").string(), "--summary", r.summary.string()};
  args.insert(args.end(), impairment.begin(), impairment.end());
  r.child = std::make_unique<Child>(dir, "relay", args);
  const bool up = WaitFor([&] { return fs::exists(dir / "relay.ports"); }, 20.0);
  std::smatch m;
  const std::string ports = Read(dir / "relay.ports");
  if (!up || !std::regex_search(ports, m, std::regex("leader-side (\\S+) follower-side (\\S+)")))
    throw std::runtime_error("the relay did not name its ports: " + r.child->err());
  r.leader_side = m[1].str();
  r.follower_side = m[2].str();
  return r;
}

json StopRelay(Relay* r) {
  r->child->Signal(SIGTERM);
  const int code = r->child->Wait(10.0);
  if (code != 0) throw std::runtime_error("the relay ended with " + std::to_string(code) + ": " + r->child->err());
  return json::parse(Read(r->summary));
}

// One side's deployment file for the test, in `dir`: models/deploy/`base` with its paths made
// absolute, this run's log folder and peer, a free local port, no real-time priority (a shared
// machine), and a short sync (both arms start at the sync pose: the move is null).
fs::path WriteDeployment(const fs::path& dir, const std::string& base, const std::string& peer,
                         const std::function<void(YAML::Node&)>& tweak = {}) {
  const fs::path src = fs::path(Models()) / "deploy" / base;
  YAML::Node n = YAML::LoadFile(src.string());
  auto absolute = [&](YAML::Node node) { node = (src.parent_path() / node.as<std::string>()).lexically_normal().string(); };
  absolute(n["arm"]);
  absolute(n["sim"]["scenario"]);
  const std::string role = n["role"].as<std::string>();
  n["log"] = (dir / role).string();
  n["link"]["local"] = "127.0.0.1:0";
  n["link"]["peer"] = peer;
  n["realtime"]["scheduling"] = false;
  n["realtime"]["lock_memory"] = false;
  n["controller"]["link_policy"]["sync_min_time"] = 0.2;
  if (tweak) tweak(n);
  const fs::path out = dir / (role + ".yaml");
  std::ofstream(out) << n << "\n";
  return out;
}

// An s4c-arm child; waits for its start line and reads the port it bound.
struct Arm {
  std::unique_ptr<Child> child;
  int port = 0;
};

Arm StartArm(const fs::path& dir, const std::string& name, const fs::path& deployment, const std::string& architecture,
             double duration, const std::string& local = "127.0.0.1:0", const std::vector<std::string>& extra = {}) {
  Arm a;
  std::vector<std::string> args{S4C_ARM_BINARY, "-d",    deployment.string(), "--architecture", architecture, "--duration",
                                std::to_string(duration), "--local", local, "--no-progress"};
  args.insert(args.end(), extra.begin(), extra.end());
  a.child = std::make_unique<Child>(dir, name, args);
  std::smatch m;
  std::string out;
  const bool up = WaitFor(
      [&] {
        out = a.child->out();
        return std::regex_search(out, m, std::regex("bound 127\\.0\\.0\\.1:([0-9]+)"));
      },
      20.0);
  if (!up) throw std::runtime_error(name + " printed no start line: " + a.child->err());
  a.port = std::stoi(m[1].str());
  return a;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int Column(const std::string& prefix) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i].rfind(prefix + "[", 0) == 0) return static_cast<int>(i);
    throw std::runtime_error("no column " + prefix);
  }
};

Csv ReadCsv(const fs::path& p) {
  Csv c;
  std::ifstream f(p);
  std::string line;
  if (!std::getline(f, line)) throw std::runtime_error(p.string() + ": empty");
  std::stringstream h(line);
  for (std::string cell; std::getline(h, cell, ',');) c.header.push_back(cell);
  while (std::getline(f, line)) {
    std::vector<double> row;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) row.push_back(std::strtod(cell.c_str(), nullptr));
    if (row.size() == c.header.size()) c.rows.push_back(std::move(row));
  }
  return c;
}

json Summary(const fs::path& log) { return json::parse(Read(log / "summary.json")); }

std::string Describe(const json& s) {
  std::string t = s["role"].get<std::string>() + ": linked " + std::to_string(s["time_linked"].get<double>()) + " s, packets " +
                  s["packets"].dump() + ", rtt median " + s["rtt_median"].dump() + " s, faults " +
                  std::to_string(s["faulted_cycles"].get<int>()) + "\n";
  for (const json& x : s["transitions"])
    t += "  t = " + x["t"].dump() + " s " + x["from"].get<std::string>() + " -> " + x["to"].get<std::string>() +
         ", largest torque step " + x["max_torque_step"].dump() + " N m\n";
  return t;
}

// Entering `linked` the coupling is already 1 (the ramp ends with zero slope), and leaving it
// for `hold` the coupling starts falling from 1 with zero slope, so the summary's 20 ms window
// at those transitions measures the architecture's law, not the transition: in these free-motion
// logs the law's own per-cycle steps while linked, away from any transition, reach 3 to 5 N m
// (J2, the operator's motion; and a stall of this shared machine bunches the peer's messages).
// Those windows are printed, not bounded here; the transitions' continuity is tested where the
// law is quiet (tests/teleop/link_life_test.cc). The 1 N m bound holds for every transition
// at zero or rising coupling (sync, ready, ramp, and from hold), and for a hold on the peer's
// silence (the kill test: the law's input, the last message, stays still).
void ExpectTransitionsWithinBound(const json& s) {
  for (const json& x : s["transitions"]) {
    if (x["to"] == "linked" || x["from"] == "linked") continue;
    EXPECT_LT(x["max_torque_step"].get<double>(), kStepBound)
        << s["role"] << " at t = " << x["t"] << ": " << x["from"] << " -> " << x["to"];
  }
}

// A leader and a follower through the relay. The follower starts first and outlives the
// leader by `kTail`, so that it reads every packet the relay forwards to it (the counters then
// add up exactly) and its log covers the leader's last rows (the scoring matches them).
constexpr double kTail = 0.6;
struct Pair {
  fs::path dir;
  json leader, follower, relay;
  int leader_code = -1, follower_code = -1;
};

Pair RunPair(const std::string& name, const std::string& leader_file, const std::string& follower_file,
             const std::string& architecture, double leader_duration, const std::vector<std::string>& impairment = {},
             const std::function<void(YAML::Node&)>& tweak = {}) {
  Pair p;
  p.dir = TempDir(name);
  Relay relay = StartRelay(p.dir, impairment);
  Arm follower = StartArm(p.dir, "follower", WriteDeployment(p.dir, follower_file, relay.follower_side, tweak), architecture,
                          leader_duration + kTail + 0.5);
  Arm leader = StartArm(p.dir, "leader", WriteDeployment(p.dir, leader_file, relay.leader_side, tweak), architecture,
                        leader_duration);
  p.leader_code = leader.child->Wait(leader_duration + 30.0);
  p.follower_code = follower.child->Wait(kTail + 30.0);
  p.relay = StopRelay(&relay);
  p.leader = Summary(p.dir / "leader");
  p.follower = Summary(p.dir / "follower");
  std::printf("%s%s", Describe(p.leader).c_str(), Describe(p.follower).c_str());
  return p;
}

// The time of the leader's first hold after it linked, or a negative number: the follower
// outlives the leader, so the leader holds only when the link was lost during the run.
double LeaderLostTheLink(const Pair& p) {
  for (const json& x : p.leader["transitions"])
    if (x["to"] == "hold") return x["t"].get<double>();
  return -1.0;
}

// A stall of this shared machine over the 20 ms timeout (seen under the whole suite's load:
// both processes late at once, cycles skipped) unlinks a run, which then holds and ramps in
// again in the middle of the operator's time and no longer compares with the lockstep trial,
// which never unlinks. Such a run is run once more, and the test says so; a second fails it.
Pair RunLinkedPair(const std::string& name, const std::string& leader_file, const std::string& follower_file,
                   const std::string& architecture, double leader_duration, const std::vector<std::string>& impairment = {},
                   const std::function<void(YAML::Node&)>& tweak = {}) {
  Pair p = RunPair(name, leader_file, follower_file, architecture, leader_duration, impairment, tweak);
  const double lost = LeaderLostTheLink(p);
  if (lost < 0) return p;
  std::printf("the link was lost at t = %.3f s of the leader (a stall of the machine; its lateness: %s); running again\n", lost,
              p.leader["clock"]["lateness"].dump().c_str());
  fs::remove_all(p.dir);
  p = RunPair(name + "_again", leader_file, follower_file, architecture, leader_duration, impairment, tweak);
  EXPECT_LT(LeaderLostTheLink(p), 0.0) << "the link was lost in the second run too";
  return p;
}

// The lockstep's metrics of the same scenario, controller, magnitude 0, trial 0 and seed over
// the operator time the deployed leader logged (less the last 0.1 s, which the follower's log
// may not cover once the leader stopped).
struct Compared {
  scenarios::TrialMetrics deployed, lockstep;
  double operated = 0;
};

Compared CompareWithLockstep(const Pair& p, const std::string& scenario, const std::string& architecture,
                             const std::function<void(scenarios::ExperimentConfig&)>& lockstep_link = {}) {
  scenarios::ExperimentConfig config = scenarios::LoadExperiment(Scenario(scenario));
  const Csv leader = ReadCsv(p.dir / "leader" / "side.csv");
  const int op = leader.Column("operator_t");
  int operated_rows = 0;
  for (const auto& r : leader.rows) operated_rows += std::isfinite(r[op]) ? 1 : 0;
  Compared c;
  c.operated = operated_rows * kPeriod - 0.1;
  config.duration = c.operated;
  c.deployed = scenarios::Score(config, ArmLogsToTrial(config, (p.dir / "leader").string(), (p.dir / "follower").string()));
  if (lockstep_link) lockstep_link(config);
  c.lockstep = scenarios::Score(config, scenarios::RunTrial(config, architecture, 0, 0));
  std::printf("%s %s over %.2f s of operator time: lockstep %d faults %s\n", scenario.c_str(), architecture.c_str(), c.operated,
              c.lockstep.faults, c.lockstep.fault_description.substr(0, 200).c_str());
  return c;
}

void ExpectCleanRun(const Pair& p) {
  EXPECT_EQ(p.leader_code, 0) << p.leader["first_fault"];
  EXPECT_EQ(p.follower_code, 0) << p.follower["first_fault"];
  for (const json* s : {&p.leader, &p.follower}) {
    EXPECT_TRUE((*s)["ever_linked"].get<bool>()) << (*s)["role"];
    EXPECT_EQ((*s)["faulted_cycles"], 0) << (*s)["first_fault"];
    EXPECT_EQ((*s)["log_dropped"], 0);
  }
}

// Free motion, Cf = 0.3 (at the paper's 0.5, 4c-DC runs away in the lockstep sim too,
// docs/stability.md): the deployed tracking is the lockstep's within a quarter of the lockstep's
// figure plus one point per joint, as in arm_program_test (the deployed run links through a
// ramp, and a shared machine paces its cycles).
void FreeMotion(const std::string& architecture, const std::string& name) {
  auto cf = [](YAML::Node& n) {
    n["sim"]["scenario"] = Scenario("free_motion_cf0.3.yaml");
    n["controller"]["force_gain"] = 0.3;
  };
  const Pair p = RunLinkedPair(name, "leader_free_motion.yaml", "follower_free_motion.yaml", architecture, 4.5, {}, cf);
  ExpectCleanRun(p);
  ExpectTransitionsWithinBound(p.follower);
  ExpectTransitionsWithinBound(p.leader);
  const Compared c = CompareWithLockstep(p, "free_motion_cf0.3.yaml", architecture);
  ASSERT_GT(c.operated, 2.0);
  EXPECT_EQ(c.lockstep.faults, 0);
  for (int j = 0; j < 4; ++j) {
    std::printf("J%d tracking NRMSE: deployed %.3f %%, lockstep %.3f %%\n", j + 1, c.deployed.tracking_nrmse(j),
                c.lockstep.tracking_nrmse(j));
    EXPECT_NEAR(c.deployed.tracking_nrmse(j), c.lockstep.tracking_nrmse(j), 0.25 * c.lockstep.tracking_nrmse(j) + 1.0) << "J" << j + 1;
  }
  RemoveIfPassed(p.dir);
}

TEST(DeploymentE2e, FreeMotion4cDcTracksAsTheLockstep) { FreeMotion("4c-DC", "free_4cdc"); }
TEST(DeploymentE2e, FreeMotion2cGcTracksAsTheLockstep) { FreeMotion("2c-GC", "free_2cgc"); }

// Hard contact as the group ran it (scenarios/hard_contact_group.yaml: 3 lb mounted, the
// follower pressing the scale). J2 carries the weight: its Z11 within 10 % of the lockstep's.
void HardContact(const std::string& architecture, const std::string& name) {
  const Pair p = RunLinkedPair(name, "leader_hard_contact_group.yaml", "follower_hard_contact_group.yaml", architecture, 4.0);
  ExpectCleanRun(p);
  ExpectTransitionsWithinBound(p.follower);
  ExpectTransitionsWithinBound(p.leader);
  const Compared c = CompareWithLockstep(p, "hard_contact_group.yaml", architecture);
  ASSERT_GT(c.operated, 2.0);
  EXPECT_EQ(c.lockstep.faults, 0);
  for (int j = 0; j < 4; ++j)
    std::printf("J%d: Z11 deployed %.1f, lockstep %.1f N m/rad; force tracking deployed %.3f %%, lockstep %.3f %%\n", j + 1,
                c.deployed.z11(j), c.lockstep.z11(j), c.deployed.force_tracking_nrmse(j), c.lockstep.force_tracking_nrmse(j));
  EXPECT_NEAR(c.deployed.z11(1), c.lockstep.z11(1), 0.1 * c.lockstep.z11(1));
  EXPECT_NEAR(c.deployed.force_tracking_nrmse(1), c.lockstep.force_tracking_nrmse(1),
              0.5 * c.lockstep.force_tracking_nrmse(1) + 1.0);
  RemoveIfPassed(p.dir);
}

TEST(DeploymentE2e, HardContact4cDcTransmitsTheWeightAsTheLockstep) { HardContact("4c-DC", "hard_4cdc"); }
TEST(DeploymentE2e, HardContact2cGcTransmitsTheWeightAsTheLockstep) { HardContact("2c-GC", "hard_2cgc"); }

constexpr double kLinked = 3, kHold = 4;  // LinkState's values in side.csv

// The leader killed (SIGKILL) while linked, three times, and restarted each time as a new
// process on the same port. The follower's log times each loss: from the cycle that last
// received a message of the dead leader to the first cycle in hold; it must be the link's
// timeout plus one cycle at most (the silence is judged each cycle, so it is seen in the cycle
// after the timeout). Each restarted leader starts from the sync pose, the follower hears it
// (its decoder takes the lower sequence as a restart after 0.2 s of silence) and they re-link.
TEST(DeploymentE2e, AKilledLeaderMakesTheFollowerHoldAndARestartedOneRelinks) {
  const fs::path dir = TempDir("kill");
  Relay relay = StartRelay(dir, {});
  const std::string arch = "2c-GC";
  constexpr int kKills = 3;
  constexpr double kRunFor = 2.4;  // after a leader's start line: the link (about 1.2 s), then operated
  constexpr double kDeadFor = 0.4; // longer than the decoder's restart silence, 0.2 s
  Arm follower = StartArm(dir, "follower", WriteDeployment(dir, "follower_free_motion.yaml", relay.follower_side), arch, 0);
  const fs::path leader_file = WriteDeployment(dir, "leader_free_motion.yaml", relay.leader_side);
  int port = 0;
  for (int k = 0; k <= kKills; ++k) {
    const std::string log = (dir / ("leader" + std::to_string(k))).string();
    Arm leader = StartArm(dir, "leader" + std::to_string(k), leader_file, arch, k < kKills ? 0.0 : kRunFor,
                          "127.0.0.1:" + std::to_string(port), {"--log", log});
    if (k == 0) port = leader.port;
    ASSERT_EQ(leader.port, port);
    if (k == kKills) {
      ASSERT_EQ(leader.child->Wait(kRunFor + 20.0), 0) << leader.child->err();
      break;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(kRunFor));
    leader.child->Signal(SIGKILL);
    ASSERT_EQ(leader.child->Wait(5.0), 128 + SIGKILL);
    std::this_thread::sleep_for(std::chrono::duration<double>(kDeadFor));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  follower.child->Signal(SIGTERM);
  ASSERT_EQ(follower.child->Wait(20.0), 0) << follower.child->err();
  const json relayed = StopRelay(&relay);
  const json f = Summary(dir / "follower"), l = Summary(dir / ("leader" + std::to_string(kKills)));
  std::printf("%s%s", Describe(f).c_str(), Describe(l).c_str());
  EXPECT_EQ(f["faulted_cycles"], 0) << f["first_fault"];
  EXPECT_EQ(l["faulted_cycles"], 0) << l["first_fault"];
  EXPECT_EQ(f["packets"]["peer_restarts"], kKills);
  EXPECT_EQ(relayed["strangers"]["leader_side"], 0);  // every restarted leader came from the same port
  ExpectTransitionsWithinBound(f);
  ExpectTransitionsWithinBound(l);

  const Csv log = ReadCsv(dir / "follower" / "side.csv");
  const int c_t = log.Column("t"), c_state = log.Column("link_state"), c_received = log.Column("received");
  std::vector<double> to_hold;
  std::vector<std::size_t> holds;
  std::size_t last_received = 0;
  for (std::size_t i = 1; i < log.rows.size(); ++i) {
    const auto& r = log.rows[i];
    if (r[c_state] == kHold && log.rows[i - 1][c_state] == kLinked) {
      holds.push_back(i);
      to_hold.push_back(r[c_t] - log.rows[last_received][c_t]);
    }
    if (r[c_received] == 1.0) last_received = i;
  }
  // A hold on the leader's death is followed by silence (0.4 s of it); one on a stall of the
  // machine is not, and is only reported. The silent ones: the kills, then the end (the last
  // leader stopping).
  std::vector<std::size_t> silent;
  std::vector<double> silent_to_hold;
  for (std::size_t h = 0; h < holds.size(); ++h) {
    const std::size_t i = holds[h];
    bool heard = false;
    for (std::size_t k = i; k < std::min(log.rows.size(), i + 50); ++k) heard = heard || log.rows[k][c_received] == 1.0;
    if (heard) {
      std::printf("link lost at t = %.3f s with the leader alive (a stall of the machine), not a kill\n", log.rows[i][c_t]);
      continue;
    }
    silent.push_back(i);
    silent_to_hold.push_back(to_hold[h]);
  }
  holds = silent;
  to_hold = silent_to_hold;
  ASSERT_GE(holds.size(), static_cast<std::size_t>(kKills));
  for (int k = 0; k < kKills; ++k) {
    // The hold on a silence steps the torque by less than the transitions' bound.
    for (const json& x : f["transitions"]) {
      if (std::fabs(x["t"].get<double>() - log.rows[holds[k]][c_t]) < 1e-6) {
        EXPECT_LT(x["max_torque_step"].get<double>(), kStepBound) << "kill " << k + 1;
      }
    }
    std::printf("kill %d: last message of the leader to hold %.1f ms\n", k + 1, to_hold[k] * 1e3);
    EXPECT_LE(to_hold[k], 0.020 + kPeriod + 1e-9) << "kill " << k + 1;
    // and the restarted leader re-links with it
    const bool relinked = std::any_of(log.rows.begin() + static_cast<std::ptrdiff_t>(holds[k]), log.rows.end(),
                                      [&](const std::vector<double>& r) { return r[c_state] == kLinked; });
    EXPECT_TRUE(relinked) << "kill " << k + 1;
  }
  std::vector<double> sorted(to_hold.begin(), to_hold.begin() + kKills);
  std::sort(sorted.begin(), sorted.end());
  std::printf("last message to hold over %d kills: median %.1f ms, max %.1f ms\n", kKills, sorted[kKills / 2] * 1e3,
              sorted.back() * 1e3);
  RemoveIfPassed(dir);
}

std::uint64_t Reason(const json& s, const char* reason) {
  const json& r = s["packets"]["refused_by_reason"];
  return r.contains(reason) ? r[reason].get<std::uint64_t>() : 0;
}
// What a packet damaged in transit is refused as: the checksum, or the fields checked before it.
std::uint64_t DamageRefusals(const json& s) {
  return Reason(s, "bad checksum") + Reason(s, "wrong magic") + Reason(s, "wrong version");
}

// 20 % loss, 50 ms of delay with 10 ms of jitter and 5 % corrupted packets each way. The
// one-way delay (half the round trip) is at least 50 ms, over the policy's max_delay, so the
// sides must never link: they hold at the sync pose, without a fault. Every corrupted packet is
// refused by its checksum (or as wrong magic or version), and the follower's counters add up
// to what the relay forwarded to it.
TEST(DeploymentE2e, AHeavilyImpairedLinkHoldsAndRefusesEveryCorruptedPacket) {
  const Pair p = RunPair("impaired", "leader_free_motion.yaml", "follower_free_motion.yaml", "2c-GC", 3.0,
                         {"--loss", "0.2", "--delay", "50", "--jitter", "10", "--corrupt", "0.05", "--seed", "11"});
  std::printf("relay: to_follower %s\nrelay: to_leader %s\n", p.relay["to_follower"]["counters"].dump().c_str(),
              p.relay["to_leader"]["counters"].dump().c_str());
  EXPECT_EQ(p.leader_code, 0);
  EXPECT_EQ(p.follower_code, 0);
  for (const json* s : {&p.leader, &p.follower}) {
    EXPECT_EQ((*s)["faulted_cycles"], 0) << (*s)["first_fault"];
    EXPECT_FALSE((*s)["ever_linked"].get<bool>()) << (*s)["role"];
    for (const json& x : (*s)["transitions"]) {
      EXPECT_NE(x["to"], "ramp");
      EXPECT_NE(x["to"], "linked");
    }
    EXPECT_GE((*s)["rtt_median"].get<double>(), 0.100) << (*s)["role"];  // it was measured, and says why it holds
    ExpectTransitionsWithinBound(*s);
  }
  const json& tf = p.relay["to_follower"]["counters"];
  const json& tl = p.relay["to_leader"]["counters"];
  const std::uint64_t delivered = tf["forwarded"].get<std::uint64_t>() - tf["unaddressed"].get<std::uint64_t>() -
                                  tf["send_errors"].get<std::uint64_t>();
  const std::uint64_t f_accepted = p.follower["packets"]["accepted"], f_refused = p.follower["packets"]["refused"];
  EXPECT_EQ(tf["queued"], 0);
  EXPECT_EQ(tf["duplicated"], 0);
  EXPECT_EQ(f_accepted + f_refused, delivered);
  EXPECT_EQ(DamageRefusals(p.follower), tf["corrupted"].get<std::uint64_t>());
  EXPECT_EQ(f_refused, DamageRefusals(p.follower));  // nothing refused for any other reason
  EXPECT_GT(tf["corrupted"].get<std::uint64_t>(), 20u);
  // The leader stops first: what the relay forwarded to it after that was never read.
  const std::uint64_t l_accepted = p.leader["packets"]["accepted"], l_refused = p.leader["packets"]["refused"];
  EXPECT_LE(l_accepted + l_refused, tl["forwarded"].get<std::uint64_t>() - tl["unaddressed"].get<std::uint64_t>());
  EXPECT_LE(DamageRefusals(p.leader), tl["corrupted"].get<std::uint64_t>());
  EXPECT_EQ(l_refused, DamageRefusals(p.leader));
  for (const json* c : {&tf, &tl}) {
    const double received = (*c)["received"].get<double>(), lost = (*c)["lost"].get<double>();
    EXPECT_NEAR(lost / received, 0.2, 5.0 * std::sqrt(0.2 * 0.8 / received));
  }
  RemoveIfPassed(p.dir);
}

// 30 ms one way, no loss: over the 20 ms timeout, under the 50 ms max_delay, so the sides link
// and stay linked. Before the echo's age stopped counting its own travel (arm_side.cc), no delay
// over the timeout could link.
TEST(DeploymentE2e, ADelayUnderTheLimitLinksThroughTheRelay) {
  const Pair p = RunPair("delay30", "leader_free_motion.yaml", "follower_free_motion.yaml", "2c-GC", 2.5, {"--delay", "30"});
  ExpectCleanRun(p);
  for (const json* s : {&p.leader, &p.follower}) {
    EXPECT_GT((*s)["time_linked"].get<double>(), 1.0) << (*s)["role"];
    EXPECT_NEAR((*s)["rtt_median"].get<double>(), 0.062, 0.004) << (*s)["role"];  // 60 ms and up to a cycle at each end
  }
  RemoveIfPassed(p.dir);
}

// A light impairment (5 % loss, 10 ms with 2 ms of jitter): the link stays up (a 20 ms gap
// needs ten losses in a row) and tracks as the lockstep with the same link (delay 5 cycles,
// jitter 1 cycle, 5 % loss).
TEST(DeploymentE2e, ALightlyImpairedLinkStaysLinkedAndTracks) {
  const Pair p = RunLinkedPair("light", "leader_free_motion.yaml", "follower_free_motion.yaml", "2c-GC", 4.5,
                         {"--loss", "0.05", "--delay", "10", "--jitter", "2", "--seed", "12"});
  std::printf("relay: to_follower %s\nrelay: to_leader %s\n", p.relay["to_follower"]["counters"].dump().c_str(),
              p.relay["to_leader"]["counters"].dump().c_str());
  ExpectCleanRun(p);
  ExpectTransitionsWithinBound(p.follower);
  ExpectTransitionsWithinBound(p.leader);
  // From the leader's first linked cycle to its end (the follower outlives it), linked throughout.
  const Csv leader = ReadCsv(p.dir / "leader" / "side.csv");
  const int c_state = leader.Column("link_state");
  std::size_t first = 0, linked = 0;
  while (first < leader.rows.size() && leader.rows[first][c_state] != kLinked) ++first;
  for (std::size_t i = first; i < leader.rows.size(); ++i) linked += leader.rows[i][c_state] == kLinked ? 1 : 0;
  ASSERT_LT(first, leader.rows.size());
  const double fraction = static_cast<double>(linked) / static_cast<double>(leader.rows.size() - first);
  std::printf("leader linked %.1f %% of the time after it first linked; rtt median %s s\n", 100 * fraction,
              p.leader["rtt_median"].dump().c_str());
  // A loss to the impairment itself would come back in the run RunLinkedPair repeats, and fail
  // there; each loss costs 0.2 s of steady reception and the 0.5 s ramp.
  EXPECT_GT(fraction, 0.9);
  const Compared c = CompareWithLockstep(p, "free_motion.yaml", "2c-GC", [](scenarios::ExperimentConfig& config) {
    config.bilateral.link.delay_cycles = 5;
    config.bilateral.link.jitter_cycles = 1;
    config.bilateral.link.loss = 0.05;
  });
  ASSERT_GT(c.operated, 2.0);
  for (int j = 0; j < 4; ++j) {
    std::printf("J%d tracking NRMSE: deployed %.3f %%, lockstep with the same link %.3f %%\n", j + 1,
                c.deployed.tracking_nrmse(j), c.lockstep.tracking_nrmse(j));
    EXPECT_NEAR(c.deployed.tracking_nrmse(j), c.lockstep.tracking_nrmse(j), 0.25 * c.lockstep.tracking_nrmse(j) + 1.0) << "J" << j + 1;
  }
  RemoveIfPassed(p.dir);
}

// The passivity controller cuts every output it foresees that would take the observed W =
// E_in_peer - E_out below zero; W goes below zero only by work it did not foresee (the velocity
// changing within a cycle, the velocity filter's lag), which the exact balance of the held
// torques books afterwards (passivity.h). In the lockstep trials at 20 to 100 ms the channel's
// lowest summed energy was -0.09 J (docs/delay.md): kEnergyBound, per joint, is that bound.
constexpr double kEnergyBound = 0.1;  // [J]

struct Energies {
  double min_w = std::numeric_limits<double>::infinity();
  int min_joint = -1;
  double min_t = 0, e_in_final = 0, peer_in_final = 0, dissipated = 0;
  std::vector<double> e_in_last;  // per joint, the last row's E_in [J]
  std::vector<double> peer_in_last;  // per joint, the last row's W + E_out: the peer's E_in received [J]
};

// Reads one side's energy columns; fails the test on a non-finite value or an E_in, E_out or
// dissipated energy that ever decreases (the observer's counters only grow).
Energies ReadEnergies(const fs::path& log, const std::string& role) {
  const Csv c = ReadCsv(log / "side.csv");
  Energies e;
  const int t = c.Column("t");
  for (int j = 0; j < 4; ++j) {
    const std::string J = ".J" + std::to_string(j + 1);
    const int in = c.Column("E_in" + J), out = c.Column("E_out" + J), w = c.Column("W" + J), d = c.Column("dissipated" + J);
    double last_in = 0, last_out = 0, last_d = 0;
    for (const auto& r : c.rows) {
      EXPECT_TRUE(std::isfinite(r[in]) && std::isfinite(r[out]) && std::isfinite(r[w]) && std::isfinite(r[d])) << role << " t = " << r[t];
      EXPECT_GE(r[in], last_in) << role << " E_in" << J << " t = " << r[t];
      EXPECT_GE(r[out], last_out) << role << " E_out" << J << " t = " << r[t];
      EXPECT_GE(r[d], last_d) << role << " dissipated" << J << " t = " << r[t];
      last_in = r[in];
      last_out = r[out];
      last_d = r[d];
      if (r[w] < e.min_w) {
        e.min_w = r[w];
        e.min_joint = j;
        e.min_t = r[t];
      }
    }
    if (c.rows.empty()) continue;
    e.e_in_last.push_back(c.rows.back()[in]);
    e.peer_in_last.push_back(c.rows.back()[w] + c.rows.back()[out]);
    e.e_in_final += c.rows.back()[in];
    e.peer_in_final += e.peer_in_last.back();
    e.dissipated += c.rows.back()[d];
  }
  std::printf("%s: smallest W %.3g J (J%d at t = %.3f s); E_in %.3f J, peer's E_in received %.3f J, dissipated %.3f J\n",
              role.c_str(), e.min_w, e.min_joint + 1, e.min_t, e.e_in_final, e.peer_in_final, e.dissipated);
  return e;
}

// One-way delay through the relay, free motion at Cf = 0.3 (as FreeMotion above), 20 s of the
// operator's motion after linking, and the deployment files' passivity controller `pc`.
// link_policy.max_delay is raised to 0.2 s: the policy's 50 ms would hold at a 50 ms path
// (the measured one-way delay is half the round trip, a cycle or two over the path's).
constexpr double kOperated = 20.0;
std::function<void(YAML::Node&)> DelayedFreeMotion(bool pc) {
  return [pc](YAML::Node& n) {
    n["sim"]["scenario"] = Scenario("free_motion_cf0.3.yaml");
    n["controller"]["force_gain"] = 0.3;
    n["controller"]["passivity"]["controller"] = pc;
    n["controller"]["link_policy"]["max_delay"] = 0.2;
  };
}

// Linked once and never lost until the leader's end: the leader never holds (it stops first),
// the follower holds once, on the leader's silence at the end.
void ExpectLinkedThroughout(const Pair& p) {
  for (const json& x : p.leader["transitions"]) EXPECT_NE(x["to"], "hold") << "leader at t = " << x["t"];
  int holds = 0;
  for (const json& x : p.follower["transitions"]) holds += x["to"] == "hold" ? 1 : 0;
  EXPECT_LE(holds, 1) << "the follower held while the leader ran";
  if (holds == 1) {
    EXPECT_EQ(p.follower["transitions"].back()["to"], "hold");
  }
}

void DelayedWithPassivity(const std::string& architecture, const std::string& name) {
  // The link takes about 0.8 s (the sync move, 0.2 s of steady reception, the 0.5 s ramp, and
  // the delay at each step); then the operator's 20 s.
  const Pair p = RunLinkedPair(name, "leader_free_motion.yaml", "follower_free_motion.yaml", architecture, kOperated + 2.0,
                               {"--delay", "50"}, DelayedFreeMotion(true));
  ExpectCleanRun(p);
  ExpectLinkedThroughout(p);
  for (const json* s : {&p.leader, &p.follower}) {
    EXPECT_TRUE((*s)["passivity"]["controller"].get<bool>());
    // 100 ms of path, then up to a cycle's wait at each receiver and the relay's wake-up: medians
    // of 103 to 108 ms measured in six runs.
    EXPECT_GE((*s)["rtt_median"].get<double>(), 0.100) << (*s)["role"];
    EXPECT_LE((*s)["rtt_median"].get<double>(), 0.112) << (*s)["role"];
    EXPECT_GT((*s)["time_linked"].get<double>(), kOperated) << (*s)["role"];
  }
  const Energies l = ReadEnergies(p.dir / "leader", "leader"), f = ReadEnergies(p.dir / "follower", "follower");
  for (const auto* e : {&l, &f}) EXPECT_GE(e->min_w, -kEnergyBound);
  for (int j = 0; j < 4; ++j) {
    // The summary's smallest W is the log's.
    for (const json* s : {&p.leader, &p.follower}) EXPECT_GE((*s)["passivity"]["min_observed"][j].get<double>(), -kEnergyBound);
    // Each side's E_in reached the other through the packets: what the follower last received
    // of the leader's is at most what the leader had put in by its end, and most of it (the
    // leader's last 50 ms are in flight, and the follower's log covers the leader's end).
    EXPECT_LE(f.peer_in_last[j], l.e_in_last[j] + 1e-12) << "J" << j + 1;
    EXPECT_GE(f.peer_in_last[j], 0.9 * l.e_in_last[j] - 1e-6) << "J" << j + 1;
  }
  // The operator's motion put energy into the channel at the leader, so W was tested on a
  // working channel (the follower in free space puts in little: 0.01 J measured with 2c-GC).
  EXPECT_GT(l.e_in_final, 0.5);
  // Tracking, against the lockstep with the same delay (25 cycles) and the controller on.
  const Compared c = CompareWithLockstep(p, "free_motion_cf0.3.yaml", architecture, [](scenarios::ExperimentConfig& config) {
    config.bilateral.link.delay_cycles = 25;
    for (ArmSideConfig* side : {&config.bilateral.leader, &config.bilateral.follower}) {
      side->passivity.controller = true;
      side->link_policy.max_delay = 0.2;
    }
  });
  ASSERT_GT(c.operated, kOperated - 1.0);
  EXPECT_EQ(c.lockstep.faults, 0);
  for (int j = 0; j < 4; ++j) {
    std::printf("%s J%d tracking NRMSE at 50 ms, PC on: deployed %.3f %%, lockstep with the same delay %.3f %%\n",
                architecture.c_str(), j + 1, c.deployed.tracking_nrmse(j), c.lockstep.tracking_nrmse(j));
    // Not as close as the undelayed runs above: the passivity controller switches on the work
    // it foresees, so a cycle more or less of the relay's path (its round trip is 103 +- 4 ms
    // against the lockstep's 100) moves every cut; two 4c-DC runs measured J1 17.2 and 9.8 %
    // against the lockstep's 16.7 %. Bounded: no worse than twice the lockstep's plus 2 points.
    EXPECT_LT(c.deployed.tracking_nrmse(j), 2.0 * c.lockstep.tracking_nrmse(j) + 2.0) << "J" << j + 1;
  }
  RemoveIfPassed(p.dir);
}

TEST(DeploymentE2e, FreeMotion2cGcAt50msWithThePassivityControllerStaysLinkedAndPassive) {
  DelayedWithPassivity("2c-GC", "pc50_2cgc");
}
TEST(DeploymentE2e, FreeMotion4cDcAt50msWithThePassivityControllerStaysLinkedAndPassive) {
  DelayedWithPassivity("4c-DC", "pc50_4cdc");
}

// The same run without the passivity controller: the channel generates energy (the observer's
// W falls below zero: by 0.42 to 0.45 J at the leader's J4 and 1.1 to 1.3 J at the follower's,
// measured in 6 runs) and J4's velocity guard trips about 1.2 s after linking (leader time
// 1.99 to 2.00 s in 6 of 6 runs; the lockstep with the same delay at 1.18 s), first at the
// leader.
TEST(DeploymentE2e, FreeMotion2cGcAt50msWithoutThePassivityControllerFaults) {
  const Pair p = RunPair("pc50_off_2cgc", "leader_free_motion.yaml", "follower_free_motion.yaml", "2c-GC", 4.0, {"--delay", "50"},
                         DelayedFreeMotion(false));
  EXPECT_EQ(p.leader_code, 3);  // faulted cycles
  EXPECT_TRUE(p.leader["ever_linked"].get<bool>());
  EXPECT_GT(p.leader["faulted_cycles"].get<int>(), 0);
  EXPECT_NE(p.leader["first_fault"].get<std::string>().find("velocity limit"), std::string::npos) << p.leader["first_fault"];
  double smallest = 0;
  for (const json* s : {&p.leader, &p.follower}) {
    EXPECT_FALSE((*s)["passivity"]["controller"].get<bool>());
    EXPECT_EQ((*s)["passivity"]["dissipated_total"].get<double>(), 0.0);
    for (const json& w : (*s)["passivity"]["min_observed"]) smallest = std::min(smallest, w.get<double>());
  }
  const Energies l = ReadEnergies(p.dir / "leader", "leader"), f = ReadEnergies(p.dir / "follower", "follower");
  // The summary's smallest W is the log's (the summary prints 9 digits).
  EXPECT_NEAR(smallest, std::min(l.min_w, f.min_w), 1e-8 * std::fabs(smallest));
  EXPECT_LT(smallest, -0.1);
  RemoveIfPassed(p.dir);
}

}  // namespace
}  // namespace s4c::hw

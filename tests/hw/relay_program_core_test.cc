// The s4c-relay program as a child process between two UDP link ends: it reads a relay file with
// a per-direction override and the flags over it, names its sockets in the ports file, relays,
// ends cleanly on SIGTERM and writes settings and counters that match what the arms saw; a bad
// relay file is refused with its file, line and key.

#include <s4c/hw/udp_link.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>
#include <tuple>
#include <vector>

extern char** environ;

namespace s4c::hw {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string Read(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Starts s4c-relay with `args`, its stdout and stderr into files in `dir`.
pid_t Start(const fs::path& dir, std::vector<std::string> args) {
  args.insert(args.begin(), S4C_RELAY_BINARY);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t io;
  posix_spawn_file_actions_init(&io);
  posix_spawn_file_actions_addopen(&io, 1, (dir / "stdout").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&io, 2, (dir / "stderr").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int failed = posix_spawn(&pid, argv[0], &io, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&io);
  return failed ? -1 : pid;
}

int ExitCode(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("s4c_relay_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

Message MakeMessage(double t) {
  Message m;
  m.t = t;
  for (JointVector* v : {&m.q, &m.dq, &m.ddq, &m.tau_ext}) v->setConstant(4, t);
  return m;
}

TEST(RelayProgram, RelaysWithTheFileAndFlagsAndReportsOnSigterm) {
  const fs::path dir = TempDir("run");
  std::ofstream(dir / "relay.yaml") << "impairment:\n"
                                       "  delay: 0.002\n"
                                       "  loss: 0.3\n"
                                       "  to_follower:\n"
                                       "    loss: 0.0\n";
  const pid_t pid = Start(dir, {"--config", (dir / "relay.yaml").string(), "--duplicate", "0.2", "--seed", "9",
                                "--ports-file", (dir / "ports").string(), "--summary", (dir / "summary.json").string()});
  ASSERT_GT(pid, 0);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!fs::exists(dir / "ports") && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const std::string ports = Read(dir / "ports");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(ports, m, std::regex("^s4c-relay: leader-side (127\\.0\\.0\\.1:[0-9]+) "
                                                     "follower-side (127\\.0\\.0\\.1:[0-9]+)\n$")))
      << ports;
  UdpLink leader({PacketRole::kLeader, 4, "127.0.0.1:0", m[1].str()});
  UdpLink follower({PacketRole::kFollower, 4, "127.0.0.1:0", m[2].str()});
  constexpr int kN = 400;
  Message in;
  for (int k = 1; k <= kN; ++k) {
    leader.Send(0, MakeMessage(0.002 * k), 0);
    follower.Send(1, MakeMessage(0.002 * k), 0);
    std::this_thread::sleep_for(std::chrono::microseconds(500));
    leader.Receive(0, 0, &in);
    follower.Receive(1, 0, &in);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  leader.Receive(0, 0, &in);
  follower.Receive(1, 0, &in);
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  ASSERT_EQ(ExitCode(pid), 0) << Read(dir / "stderr");
  EXPECT_THAT(Read(dir / "stdout"), HasSubstr("s4c-relay: to_follower received"));

  const nlohmann::json s = nlohmann::json::parse(Read(dir / "summary.json"));
  const auto& tf = s["to_follower"], &tl = s["to_leader"];
  EXPECT_EQ(tf["settings"]["loss"], 0.0);  // the file's override
  EXPECT_EQ(tl["settings"]["loss"], 0.3);  // the file's shared block
  for (const auto* d : {&tf, &tl}) {
    EXPECT_EQ((*d)["settings"]["delay_s"], 0.002);
    EXPECT_EQ((*d)["settings"]["duplicate"], 0.2);  // the flag, over both
    EXPECT_EQ((*d)["settings"]["seed"], 9);
    EXPECT_EQ((*d)["counters"]["received"], kN);
    EXPECT_EQ((*d)["counters"]["queued"], 0);
    EXPECT_EQ((*d)["counters"]["send_errors"], 0);
  }
  // What each arm's decoder saw is what the relay says it did.
  const std::uint64_t f_dup = tf["counters"]["duplicated"], l_dup = tl["counters"]["duplicated"];
  const std::uint64_t l_lost = tl["counters"]["lost"];
  EXPECT_EQ(follower.decoder().count(PacketVerdict::kAccepted), static_cast<std::uint64_t>(kN));
  EXPECT_EQ(follower.decoder().count(PacketVerdict::kOldSequence), f_dup);
  EXPECT_EQ(leader.decoder().count(PacketVerdict::kAccepted), kN - l_lost);
  EXPECT_EQ(leader.decoder().count(PacketVerdict::kOldSequence), l_dup);
  EXPECT_NEAR(static_cast<double>(l_lost), 0.3 * kN, 5.0 * std::sqrt(kN * 0.3 * 0.7));
  EXPECT_GT(f_dup, 0u);
  EXPECT_EQ(s["leader_side"], m[1].str());
  fs::remove_all(dir);
}

TEST(RelayProgram, ABadRelayFileIsRefusedWithItsLineAndKey) {
  const fs::path dir = TempDir("bad");
  std::ofstream(dir / "relay.yaml") << "impairment:\n"
                                       "  to_leader:\n"
                                       "    loss: 1.5\n";
  const pid_t pid = Start(dir, {"--config", (dir / "relay.yaml").string(), "--duration", "1"});
  ASSERT_GT(pid, 0);
  EXPECT_EQ(ExitCode(pid), 2);
  EXPECT_THAT(Read(dir / "stderr"), HasSubstr("relay.yaml:3: impairment.to_leader.loss: expected 0 <= loss < 1, found 1.5"));
  std::ofstream(dir / "relay.yaml") << "impairment:\n"
                                       "  dealy: 0.1\n";
  const pid_t again = Start(dir, {"--config", (dir / "relay.yaml").string(), "--duration", "1"});
  ASSERT_GT(again, 0);
  EXPECT_EQ(ExitCode(again), 2);
  EXPECT_THAT(Read(dir / "stderr"), HasSubstr("relay.yaml:2: impairment.dealy: unknown key"));
  // A duration that is not a length would run until a signal, as 0 does.
  for (const char* bad : {"nan", "-1"}) {
    const pid_t flag = Start(dir, {"--duration", bad});
    ASSERT_GT(flag, 0);
    EXPECT_EQ(ExitCode(flag), 2) << bad;
    EXPECT_THAT(Read(dir / "stderr"),
                HasSubstr(std::string("--duration: expected a finite value >= 0 s (0: until a signal), found ") + bad));
  }
  fs::remove_all(dir);
}

TEST(RelayProgram, AnAddressFlagWithoutAPortIsRefusedUnderItsName) {
  // Before, these reached the socket code only; the message named the relay file's key, not the flag.
  const fs::path dir = TempDir("address");
  for (const auto& [flag, value, expected] :
       {std::tuple{"--leader-listen", "127.0.0.1", "--leader-listen: expected address:port, found '127.0.0.1'"},
        std::tuple{"--follower-listen", "localhost:abc", "--follower-listen: expected a port 0..65535 after ':', found 'abc'"},
        std::tuple{"--follower", "10.0.0.300:5000", "--follower: expected an IPv4 address before ':', found '10.0.0.300'"}}) {
    const pid_t pid = Start(dir, {flag, value, "--duration", "0.1"});
    ASSERT_GT(pid, 0);
    EXPECT_EQ(ExitCode(pid), 2) << flag;
    EXPECT_THAT(Read(dir / "stderr"), HasSubstr(expected));
  }
  fs::remove_all(dir);
}

TEST(RelayProgram, EndsByItselfAfterItsDuration) {
  const fs::path dir = TempDir("duration");
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = Start(dir, {"--duration", "0.2"});
  ASSERT_GT(pid, 0);
  EXPECT_EQ(ExitCode(pid), 0) << Read(dir / "stderr");
  EXPECT_GE(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(200));
  EXPECT_THAT(Read(dir / "stdout"), HasSubstr("s4c-relay: leader-side 127.0.0.1:"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace s4c::hw

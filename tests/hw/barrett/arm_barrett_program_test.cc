// s4c-arm-barrett as a user runs it, without an arm: its help, its refusal of a bad barrett
// block by file:line:key, and its refusal to start without the CAN bus. What happens once a bus
// answers is the session's and the adapter's tests' (wam_session_test.cc, wam_adapter_test.cc).

// run_command.h's RunS4c runs "the program under test": here it is s4c-arm-barrett.
#define S4C_S4C_BINARY S4C_ARM_BARRETT_BINARY
#include "tests/support/run_command.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace s4c::hw {
namespace {

namespace fs = std::filesystem;

std::string Models() { return S4C_MODELS_DIR; }

std::string Write(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "s4c_arm_barrett_test";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

// An example deployment file as on this machine: its relative paths made absolute, libbarrett's
// /etc/barrett replaced by the configs of the libbarrett this build uses.
std::string ExampleHere(const std::string& name) {
  std::ifstream in(Models() + "/deploy/" + name);
  std::stringstream b;
  b << in.rdbuf();
  std::string text = b.str();
  auto replace = [&](const std::string& from, const std::string& to) {
    for (auto p = text.find(from); p != std::string::npos; p = text.find(from, p + to.size())) text.replace(p, from.size(), to);
  };
  replace("../wam/", Models() + "/wam/");
  replace("../../results/deploy/", (fs::temp_directory_path() / "s4c_arm_barrett_test" / "log_").string());
  replace("/etc/barrett/", S4C_BARRETT_CONFIG_DIR "/");
  return text;
}

TEST(ArmBarrettProgram, HelpWorks) {
  const testing::CommandResult r = testing::RunS4c("--help");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("--deployment"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("barrett"), std::string::npos) << r.out;
}

TEST(ArmBarrettProgram, RefusesABadBarrettBlockByFileLineAndKey) {
  std::string text = ExampleHere("leader_barrett.yaml");
  const auto at = text.find("  bus: can0");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 11, "  bus: vcan-0");
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
  const std::string path = Write("bad_bus.yaml", text);
  const testing::CommandResult r = testing::RunS4c("--deployment " + path);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find(path + ":" + std::to_string(line) + ": barrett.bus: expected a SocketCAN interface can<N>"), std::string::npos)
      << r.out;
}

TEST(ArmBarrettProgram, RefusesTheSimBackend) {
  std::string text = ExampleHere("leader_barrett.yaml");
  text.replace(text.find("backend: barrett"), 16, "backend: sim");
  const testing::CommandResult r = testing::RunS4c("--deployment " + Write("sim.yaml", text));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("backend 'sim' is not in this program; it offers: barrett"), std::string::npos) << r.out;
}

TEST(ArmBarrettProgram, WithoutTheCanBusSaysSo) {
  if (fs::exists("/sys/class/net/can0")) GTEST_SKIP() << "this machine has a can0";
  for (const char* example : {"leader_barrett.yaml", "follower_barrett.yaml"}) {
    const std::string path = Write(example, ExampleHere(example));
    const testing::CommandResult r = testing::RunS4c("--deployment " + path + " --local 127.0.0.1:0 < /dev/null");
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_NE(r.out.find("s4c-arm: error: no CAN bus 'can0': "), std::string::npos) << r.out;
    // libbarrett's reason follows (which call refused: socket, ioctl or bind).
    EXPECT_NE(r.out.find("Could not open CAN port"), std::string::npos) << r.out;
  }
}

}  // namespace
}  // namespace s4c::hw

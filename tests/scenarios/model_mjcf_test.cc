// `s4c model mjcf` prints a model MuJoCo loads as it is, with the arm's controlled joints.

#include "tests/support/run_command.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

namespace {

// The program's stdout alone (its warnings go to stderr).
std::string S4c(const std::string& args) { return s4c::testing::RunCommand("{ " + std::string(S4C_S4C_BINARY) + " " + args + " 2>/dev/null; }").out; }

TEST(ModelMjcf, PrintsAModelMujocoLoads) {
  for (const char* arm : {"leader", "follower"}) {
    const std::string xml = S4c(std::string("model mjcf ") + S4C_MODELS_DIR + "/wam/" + arm + ".yaml");
    const auto path = std::filesystem::temp_directory_path() / ("s4c_mjcf_" + std::string(arm) + ".xml");
    std::ofstream(path) << xml;
    char error[1000] = "";
    mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
    ASSERT_NE(m, nullptr) << arm << ": " << error << "\n" << xml.substr(0, 400);
    EXPECT_EQ(m->njnt, 4) << arm;  // the controlled joints; a locked wrist is welded
    EXPECT_GT(m->nbody, 5) << arm;
    mj_deleteModel(m);
    std::filesystem::remove(path);
  }
  // The fragment alone is what a scene includes, not a model.
  const std::string fragment = S4c(std::string("model mjcf --fragment ") + S4C_MODELS_DIR + "/wam/leader.yaml");
  EXPECT_EQ(fragment.find("<worldbody>"), std::string::npos);
  EXPECT_NE(fragment.find("<body name=\"wam_mount\""), std::string::npos);
}

}  // namespace

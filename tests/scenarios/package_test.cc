// s4c as a package: the installed tree, the s4c program run outside the checkout and from any
// working directory, the main job's script, and files reported by the path the user typed.

#include "tests/support/run_command.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>

namespace s4c {
namespace {

namespace fs = std::filesystem;

using Result = testing::CommandResult;

// Runs `command` with /bin/sh, capturing stdout and stderr together. S4C_DATA and S4C_MODELS
// are unset, so that the programs find their data on their own.
Result Sh(const std::string& command) { return testing::RunCommand("unset S4C_DATA S4C_MODELS; " + command); }

std::string Quote(const fs::path& p) { return "'" + p.string() + "'"; }

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

fs::path TempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("s4c_package_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

const fs::path kSource = S4C_SOURCE_DIR;
const fs::path kBuild = S4C_BINARY_DIR;
const std::string kS4c = S4C_S4C_BINARY;

bool HaveMatplotlib() {
  return std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0;
}

// A short evaluation of the variant free_motion_cf0.3.yaml, whose other fields come from its
// `base: free_motion.yaml`, run by `s4c` in `dir` and written to dir/evaluate.
void ExpectEvaluationOfTheVariant(const std::string& s4c, const fs::path& dir) {
  const Result r = Sh("cd " + Quote(dir) + " && " + s4c +
                      " evaluate scenarios/free_motion_cf0.3.yaml --trials 1 --duration 1 --controllers 4c-DC"
                      " --out evaluate");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("plot script"), std::string::npos) << r.out;  // neither missing nor failing
  EXPECT_NE(Read(dir / "evaluate" / "metrics.json").find("free_motion_cf0.3"), std::string::npos);
  if (HaveMatplotlib()) {
    bool png = false;
    for (const auto& f : fs::directory_iterator(dir / "evaluate")) png = png || f.path().extension() == ".png";
    EXPECT_TRUE(png) << "no plot in " << dir / "evaluate";
  }
}

// `cmake --install` of this build tree into a temporary prefix, once per test program.
const fs::path& Prefix() {
  static const fs::path prefix = [] {
    const fs::path p = TempDir("prefix");
    const Result r = Sh(std::string("'") + S4C_CMAKE_COMMAND + "' --install " + Quote(kBuild) + " --prefix " + Quote(p));
    EXPECT_EQ(r.code, 0) << r.out;
    return p;
  }();
  return prefix;
}

TEST(Package, AMissingFileIsReportedAsTypedWithWhereItWasLookedFor) {
  const Result r = Sh("cd " + Quote(kSource) + " && " + kS4c + " model info models/nope.yaml");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("error: models/nope.yaml: file not found"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("models/models"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("looked for it in the working directory (" + kSource.string() + ")"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find((kBuild / "share" / "s4c" / "models").string()), std::string::npos) << r.out;
  // Scenario files the same way.
  const Result s = Sh("cd " + Quote(kSource) + " && " + kS4c + " evaluate scenarios/nope.yaml");
  EXPECT_EQ(s.code, 2) << s.out;
  EXPECT_NE(s.out.find("error: scenarios/nope.yaml: file not found"), std::string::npos) << s.out;
}

TEST(Package, TheProgramFindsItsDataFromAnyWorkingDirectory) {
  const fs::path dir = TempDir("elsewhere");
  const Result info = Sh("cd " + Quote(dir) + " && " + kS4c + " model info wam/leader.yaml");
  ASSERT_EQ(info.code, 0) << info.out;
  EXPECT_NE(info.out.find((kBuild / "share" / "s4c" / "models" / "wam" / "leader.urdf").string()), std::string::npos)
      << info.out;
  ExpectEvaluationOfTheVariant(kS4c, dir);
  fs::remove_all(dir);
}

TEST(Package, InstallsLibrariesHeadersDataAndTheCMakePackage) {
  const fs::path& p = Prefix();
  EXPECT_TRUE(fs::exists(p / "bin" / "s4c"));
  for (const char* lib : {"core", "urdf", "ident", "io", "sim", "scenarios"})
    EXPECT_TRUE(fs::exists(p / "lib" / ("libs4c_" + std::string(lib) + ".a"))) << lib;
  for (const char* f : {"s4cConfig.cmake", "s4cConfigVersion.cmake", "s4cTargets.cmake"})
    EXPECT_TRUE(fs::exists(p / "lib" / "cmake" / "s4c" / f)) << f;
  EXPECT_TRUE(fs::exists(p / "include" / "s4c" / "controller" / "model" / "dynamics.h"));
  EXPECT_TRUE(fs::exists(p / "include" / "s4c" / "sim" / "world.h"));
  EXPECT_TRUE(fs::exists(p / "include" / "s4c" / "scenarios" / "data_paths.h"));
  for (const auto& f : fs::recursive_directory_iterator(p / "include"))
    EXPECT_TRUE(f.is_directory() ? f.path().filename() != "cli" : f.path().extension() == ".h") << f.path();
  const fs::path share = p / "share" / "s4c";
  for (const char* f : {"models/wam/leader.urdf", "models/wam/leader.yaml", "models/scenes/teleop.xml",
                        "models/scenes/teleop_plant.yaml", "models/ident/leader_coulomb.yaml",
                        "scenarios/free_motion.yaml", "scenarios/door.yaml", "scripts/plot_evaluation.py"})
    EXPECT_TRUE(fs::exists(share / f)) << f;
  for (const auto& f : fs::directory_iterator(share / "scenarios")) EXPECT_EQ(f.path().extension(), ".yaml") << f.path();
  // The version file as find_package(s4c <version>) reads it: same major version, not newer.
  const fs::path check = TempDir("version") / "check.cmake";
  std::ofstream(check) << "string(REGEX MATCH \"^[0-9]+\" PACKAGE_FIND_VERSION_MAJOR ${PACKAGE_FIND_VERSION})\n"
                       << "include(" << (p / "lib" / "cmake" / "s4c" / "s4cConfigVersion.cmake").string() << ")\n"
                       << "message(\"${PACKAGE_FIND_VERSION}: ${PACKAGE_VERSION_COMPATIBLE}\")\n";
  for (const auto& [version, compatible] : {std::pair{"0.1", "TRUE"}, {"0.0.1", "TRUE"}, {"0.2", "FALSE"}, {"1.0", "FALSE"}}) {
    const Result r = Sh(std::string("'") + S4C_CMAKE_COMMAND + "' -DPACKAGE_FIND_VERSION=" + version +
                        " -P " + Quote(check));
    EXPECT_NE(r.out.find(std::string(version) + ": " + compatible), std::string::npos) << r.out;
  }
  fs::remove_all(check.parent_path());
}

TEST(Package, TheInstalledProgramRunsOutsideTheCheckout) {
  const fs::path& p = Prefix();
  const std::string s4c = Quote(p / "bin" / "s4c");
  const fs::path dir = TempDir("installed");
  const Result info = Sh("cd " + Quote(dir) + " && " + s4c + " model info wam/leader.yaml");
  ASSERT_EQ(info.code, 0) << info.out;
  EXPECT_NE(info.out.find((p / "share" / "s4c" / "models" / "wam" / "leader.urdf").string()), std::string::npos)
      << info.out;
  const Result help = Sh(s4c + " --help");
  EXPECT_NE(help.out.find((p / "share" / "s4c").string()), std::string::npos) << help.out;
  EXPECT_EQ(help.out.find(kSource.string()), std::string::npos) << help.out;  // no path into the checkout
  const Result render = Sh("cd " + Quote(dir) + " && " + s4c + " render --width 64 --height 48 --out x.png");
  ASSERT_EQ(render.code, 0) << render.out;
  EXPECT_TRUE(fs::exists(dir / "x.png"));
  ExpectEvaluationOfTheVariant(s4c, dir);
  // A build with the live viewer installs it next to s4c, where `s4c view` runs it from.
  if (fs::exists(kBuild / "bin" / "s4c-view")) {
    const Result view = Sh(s4c + " view --help");
    EXPECT_EQ(view.code, 0) << view.out;
    EXPECT_NE(view.out.find("pause / resume"), std::string::npos) << view.out;
  }
  fs::remove_all(dir);
}

// scripts/run passes --out results/ of the checkout unless the user gives one (it used to pass
// both, and CLI11 refused: "--out: At Most 1 required but received 2"). S4C_BIN runs the built
// program without setup and build.
TEST(Package, TheMainJobTakesTheUsersOut) {
  const fs::path dir = TempDir("run");
  for (const std::string form : {"--out ", "--out="}) {
    const fs::path out = dir / (form == "--out " ? "spaced" : "equals");
    // With identified parameters in <out>/identify/params, `--only identify` reuses them: quick.
    fs::create_directories(out / "identify" / "params");
    for (const char* f : {"leader.yaml", "follower.yaml", "leader_coulomb.yaml", "follower_coulomb.yaml"})
      fs::copy_file(kSource / "models" / "ident" / f, out / "identify" / "params" / f);
    const Result r = Sh("cd " + Quote(dir) + " && S4C_BIN=" + kS4c + " " + Quote(kSource / "scripts" / "run") + " " +
                        form + out.filename().string() + " --only identify");
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_EQ(r.out.find("At Most 1"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("reusing"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("read " + out.filename().string() + "/report.md"), std::string::npos) << r.out;
    EXPECT_TRUE(fs::exists(out / "report.md"));  // relative to where the script ran
  }
  fs::remove_all(dir);
}

// The main job builds the s4c program (scripts/build --target s4c), and in this build tree that
// target needs the libraries only: no test, no benchmark.
TEST(Package, TheMainJobBuildsOnlyTheProgram) {
  const std::string script = Read(kSource / "scripts" / "run");
  EXPECT_NE(script.find("\"$root/scripts/build\" --target s4c\n"), std::string::npos) << script;
  if (std::string(S4C_CMAKE_GENERATOR) != "Unix Makefiles") GTEST_SKIP() << "dry run needs make";
  const Result r = Sh(std::string("'") + S4C_CMAKE_COMMAND + "' --build " + Quote(kBuild) + " --target s4c -- -n");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* target : {"s4c_core.dir", "s4c_scenarios.dir", "s4c.dir"})
    EXPECT_NE(r.out.find(target), std::string::npos) << target << "\n" << r.out;
  for (const char* other : {"tests/CMakeFiles", "bench/CMakeFiles", "_test.dir", "bench_"})
    EXPECT_EQ(r.out.find(other), std::string::npos) << other << "\n" << r.out;
}

}  // namespace
}  // namespace s4c

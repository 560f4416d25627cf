// The s4c command line, run as a user would run it.

#include <s4c/controller/model/dynamics.h>
#include <s4c/scenarios/config.h>

#include "tests/support/run_command.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>

namespace s4c {
namespace {

namespace fs = std::filesystem;

using Result = testing::CommandResult;
// Runs `s4c args`, capturing stdout and stderr together.
Result S4c(const std::string& args) { return testing::RunS4c(args); }

std::string ModelFile(const std::string& rel) { return std::string(S4C_MODELS_DIR) + "/" + rel; }

fs::path TempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("s4c_cli_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

TEST(Cli, HelpListsTheCommands) {
  const Result r = S4c("--help");
  EXPECT_EQ(r.code, 0);
  for (const char* word : {"model", "render", "run", "identify", "evaluate", "sweep", "door", "reproduce"})
    EXPECT_NE(r.out.find(word), std::string::npos) << r.out;
  const Result rep = S4c("reproduce --help");
  for (const char* word : {"--only", "--reidentify", "--no-render"}) EXPECT_NE(rep.out.find(word), std::string::npos) << rep.out;
  const Result m = S4c("model --help");
  for (const char* word : {"info", "id", "mjcf"}) EXPECT_NE(m.out.find(word), std::string::npos) << m.out;
  const Result id = S4c("model id --help");
  EXPECT_NE(id.out.find("--ddq"), std::string::npos) << id.out;
}

TEST(Cli, ModelInfoJsonDescribesTheFollower) {
  const Result r = S4c("model info " + ModelFile("wam/follower.yaml") + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["dof"], 4);
  EXPECT_EQ(j["controlled_joints"].size(), 4u);
  EXPECT_EQ(j["controlled_joints"][1]["name"], "wam_j2");
  EXPECT_DOUBLE_EQ(j["controlled_joints"][1]["upper"].get<double>(), 2.0);
  EXPECT_EQ(j["locked_joints"].size(), 3u);  // the wrist
  // 10.7677 + 3.8749 + 1.8023 + 2.17266 + 0.35656 + 0.40916 + 0.07548 kg (wam7w.conf)
  // + the 1.21 kg hand (fitted to the paper's group's identified gravity, docs/models.md)
  EXPECT_NEAR(j["moving_mass_kg"].get<double>(), 19.4588 + 1.21, 1e-3);
}

TEST(Cli, ModelIdMatchesTheLibraryAndReadsBareUrdfs) {
  const std::string q = "0.1,-0.4,0.3,1.2", dq = "0.5,-0.2,0.1,0.3", ddq = "1,2,-1,0.5";
  const Result r = S4c("model id " + ModelFile("wam/leader.yaml") + " --q " + q + " --dq " + dq +
                       " --ddq " + ddq + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const ArmFile arm = LoadArmFile(ModelFile("wam/leader.yaml"));
  const RobotModel model = RobotModel::FromUrdfFile(arm.urdf_path, arm.chain);
  DynamicsWorkspace ws(model);
  JointVector tau;
  InverseDynamics(model, ws, scenarios::ParseVector(q, "q"), scenarios::ParseVector(dq, "dq"),
                  scenarios::ParseVector(ddq, "ddq"), &tau);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(j["tau"][k].get<double>(), tau(k), 1e-9);
  // A bare URDF with a side branch needs --tip; with it, all seven joints are controlled.
  const Result seven = S4c("model id " + ModelFile("wam/follower.urdf") + " --tip wam_tool --q 0,0,0,0,0,0,0");
  EXPECT_EQ(seven.code, 0) << seven.out;
  EXPECT_NE(seven.out.find("wam_j7"), std::string::npos);
}

TEST(Cli, BadInputNamesWhatIsWrong) {
  Result r = S4c("model id " + ModelFile("wam/leader.yaml") + " --q 0,0,0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("expected 4 values"), std::string::npos) << r.out;
  r = S4c("model info /nonexistent/arm.urdf");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("/nonexistent/arm.urdf"), std::string::npos) << r.out;
  r = S4c("model info " + ModelFile("wam/leader.urdf") + " --tip no_such_link");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("no_such_link"), std::string::npos) << r.out;
  r = S4c("render --camera no_such_camera --out /tmp/never.png");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("overview"), std::string::npos) << "should list the cameras: " << r.out;
}

TEST(Cli, CountsAndLengthsOutsideTheirRangeAreRefusedWithTheFlag) {
  // Each refused before anything runs, naming the flag, what it expects and what it got.
  struct Case {
    const char* args;
    const char* says;
  };
  // The upper bounds are the stated limits of controller/limits.h (docs/configuration.md).
  for (const Case& c : {Case{"evaluate --trials -1", "--trials: expected 1 to 100, found -1"},
                        Case{"evaluate --trials 0", "--trials: expected 1 to 100, found 0"},
                        Case{"evaluate --trials 101", "--trials: expected 1 to 100, found 101"},
                        Case{"evaluate --duration -1", "--duration: expected > 0 and <= 86400 s (24 h), found -1"},
                        Case{"evaluate --duration nan", "--duration: expected > 0 and <= 86400 s (24 h), found nan"},
                        Case{"evaluate --duration inf", "--duration: expected > 0 and <= 86400 s (24 h), found inf"},
                        Case{"evaluate --controllers ,", "--controllers: expected at least one"},
                        Case{"door --duration 0", "--duration: expected > 0 and <= 86400 s (24 h), found 0"},
                        Case{"door --duration 1e9", "--duration: expected > 0 and <= 86400 s (24 h), found 1e9"},
                        Case{"door-sweep --duration inf", "--duration: expected >= 0 (0: the study's) and <= 86400 s"},
                        Case{"door-sweep --mass 1,nan", "--mass: expected a finite number, found 'nan'"},
                        Case{"run --duration inf", "--duration: expected > 0 and <= 86400 s (24 h), found inf"},
                        Case{"run --duration 1e9", "--duration: expected > 0 and <= 86400 s (24 h), found 1e9"},
                        Case{"run --duration nan", "--duration: expected > 0 and <= 86400 s (24 h), found nan"},
                        Case{"identify --duration -3", "--duration: expected a finite length > the trims"},
                        Case{"identify --duration 1e9", "--duration: expected a finite length > the trims (4 s) and <= 1800 s, found 1e9"},
                        Case{"identify --duration inf", "and <= 1800 s, found inf"},
                        Case{"identify --validation-duration 1e5", "--validation-duration: expected a finite length > the trims (4 s) and <= 1800 s"},
                        Case{"identify --max-seconds 1e9", "--max-seconds: expected > 0 and <= 3600 s, found 1e9"},
                        Case{"identify --validation 0", "--validation: expected 1 to 100, found 0"},
                        Case{"sweep --values 0.1,nan", "--values: expected a finite number, found 'nan'"},
                        Case{"sweep --values 0.1,7", "--values[1]: cf = 7: expected"},
                        Case{"sweep --magnitude 9", "--magnitude: expected 0 to 1"},
                        Case{"sweep --controller 5c", "--controller: expected one of 2c-GC"}}) {
    const Result r = S4c(std::string(c.args) + " --out " + (fs::temp_directory_path() / "s4c_cli_never").string());
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.out;
    EXPECT_NE(r.out.find(c.says), std::string::npos) << c.args << ": " << r.out;
  }
  EXPECT_FALSE(fs::exists(fs::temp_directory_path() / "s4c_cli_never"));
}

TEST(Cli, LockedAndOmittedJointsAreStatedNotAssumed) {
  const std::string urdf = ModelFile("wam/follower.urdf") + " --tip wam_tool";
  // --lock without --controlled locks the joint (it used to be ignored: all 7 controlled).
  Result r = S4c("model info " + urdf + " --lock wam_j5=0.5,wam_j6=0,wam_j7=0 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["dof"], 4);
  ASSERT_EQ(j["locked_joints"].size(), 3u);
  EXPECT_EQ(j["locked_joints"][0]["name"], "wam_j5");
  EXPECT_DOUBLE_EQ(j["locked_joints"][0]["position"].get<double>(), 0.5);
  // An empty position is refused, not read as 0; so is a joint locked twice.
  r = S4c("model info " + urdf + " --lock wam_j5=,wam_j6=0,wam_j7=0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--lock wam_j5: expected one position [rad or m], found ''"), std::string::npos) << r.out;
  r = S4c("model info " + urdf + " --lock wam_j7=1,wam_j7=0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--lock: expected each joint once, found 'wam_j7' twice"), std::string::npos) << r.out;
  // A movable joint left out of --controlled and not locked is refused, not frozen at 0.
  r = S4c("model info " + urdf + " --controlled wam_j1,wam_j2,wam_j3,wam_j4 --lock wam_j5=0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--controlled: expected every movable joint controlled or locked, found wam_j6, wam_j7 in neither"),
            std::string::npos)
      << r.out;
  // The shipped arm files state every joint.
  for (const char* arm : {"wam/leader.yaml", "wam/follower.yaml", "wam/leader_haptic.yaml"})
    EXPECT_EQ(S4c("model info " + ModelFile(arm)).code, 0) << arm;
}

TEST(Cli, RunRefusesAHomeOutsideTheJointLimits) {
  // A home pose far outside J2's limits is refused when the arm file is read, naming the arm
  // file's line, before any run starts (it used to reach the hold controller, whose supervisor
  // faulted on the first cycle).
  const fs::path dir = TempDir("run_fault");
  std::ifstream arm_in(ModelFile("wam/leader.yaml"));
  std::string arm((std::istreambuf_iterator<char>(arm_in)), {});
  arm.replace(arm.find("urdf: leader.urdf"), 17, "urdf: " + ModelFile("wam/leader.urdf"));
  arm.replace(arm.find("home: [0.0, -2.0, 0.0, 3.13]"), 28, "home: [0.0, -20.0, 0.0, 3.13]");
  std::ofstream(dir / "leader.yaml") << arm;
  std::ofstream(dir / "scene.yaml") << "mjcf: " << ModelFile("scenes/teleop.xml") << "\nplant: "
                                    << ModelFile("scenes/teleop_plant.yaml") << "\narms:\n"
                                    << "  - {name: leader, arm: " << (dir / "leader.yaml").string()
                                    << ", include: leader_arm.xml}\n  - {name: follower, arm: "
                                    << ModelFile("wam/follower.yaml") << ", include: follower_arm.xml}\n";
  const Result r = S4c("run --scene " + (dir / "scene.yaml").string() + " --duration 0.2 --width 32 --height 32 --out " +
                       (dir / "out").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find((dir / "leader.yaml").string() +
                       ":8: home[1]: expected a position within wam_j2's limits [-2, 2] rad, found -20"),
            std::string::npos)
      << r.out;
  EXPECT_FALSE(fs::exists(dir / "out" / "metrics.json"));
}

TEST(Cli, AMistypedCommandIsNamedWithTheCommands) {
  Result r = S4c("evalute --trials 1");
  EXPECT_NE(r.code, 0);
  for (const char* says : {"'evalute' is not a command", "did you mean evaluate?",
                           "model, render, run, identify, evaluate, sweep, door, reproduce"})
    EXPECT_NE(r.out.find(says), std::string::npos) << r.out;
  r = S4c("model infoo " + ModelFile("wam/leader.yaml"));
  EXPECT_NE(r.code, 0);
  for (const char* says : {"s4c model: 'infoo' is not a command", "did you mean info?", "info, id, mjcf, base-params"})
    EXPECT_NE(r.out.find(says), std::string::npos) << r.out;
  r = S4c("");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("a command is required: model, render"), std::string::npos) << r.out;
}

TEST(Cli, RenderWritesAPng) {
  const fs::path dir = TempDir("render");
  const Result r = S4c("render --out " + (dir / "scene.png").string() + " --width 160 --height 120");
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream png(dir / "scene.png", std::ios::binary);
  char magic[8] = {};
  png.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
}

TEST(Cli, RunWritesLogsMetricsRendersAndAReport) {
  const fs::path dir = TempDir("run");
  const Result r = S4c("run --duration 1 --out " + dir.string() + " --width 160 --height 120");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"leader.csv", "follower.csv", "metrics.json", "report.md", "start.png", "end.png"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const auto metrics = nlohmann::json::parse(std::ifstream(dir / "metrics.json"));
  EXPECT_NEAR(metrics["duration_s"].get<double>(), 1.0, 1e-9);
  EXPECT_LT(metrics["arms"]["leader"]["max_hold_error_rad"][1].get<double>(), 1e-3);
  // Saturation per joint of each arm, as every other run reports it; holding home saturates none.
  for (const char* arm : {"leader", "follower"}) {
    const auto& sat = metrics["saturation"][arm];
    ASSERT_EQ(sat["seconds"].size(), 4u) << metrics.dump();
    for (const auto& v : sat["seconds"]) EXPECT_EQ(v.get<double>(), 0.0);
  }
  std::ifstream report_in(dir / "report.md");
  const std::string report((std::istreambuf_iterator<char>(report_in)), {});
  EXPECT_NE(report.find("torque saturated per joint [s]"), std::string::npos) << report;
  EXPECT_NE(report.find("No joint's torque was at the supervisor's limit"), std::string::npos) << report;
  // 500 cycles, plus the header line.
  std::ifstream csv(dir / "follower.csv");
  int lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, 501);
}

}  // namespace
}  // namespace s4c

namespace s4c {
namespace {

TEST(Cli, EvaluateWritesMetricsReportAndTrialLogs) {
  const fs::path dir = TempDir("evaluate");
  const Result r = S4c("evaluate --trials 1 --duration 3.5 --controllers 2c-GC,4c-DC --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto metrics = nlohmann::json::parse(std::ifstream(dir / "metrics.json"));
  EXPECT_EQ(metrics["experiments"]["free_motion"]["trials"].size(), 4u);  // 2 controllers x 2 magnitudes
  EXPECT_EQ(metrics["experiments"]["hard_contact"]["trials"].size(), 4u);
  // The settings the reports and claims read, and Welch's p between every pair of controllers.
  const auto& hc = metrics["experiments"]["hard_contact"];
  EXPECT_EQ(hc["settings"]["force_gain"].get<double>(), 0.5);
  EXPECT_EQ(hc["settings"]["position_gains"]["kp"][1].get<double>(), 1000.0);
  EXPECT_EQ(hc["summary"]["z11"]["2c-GC"]["p"]["4c-DC"].size(), 4u);
  EXPECT_EQ(hc["end_frames"]["4c-DC"].get<std::string>(), "trials/hard_contact/4c-DC_end.png");
  EXPECT_TRUE(fs::exists(dir / "report.md"));
  EXPECT_TRUE(fs::exists(dir / "trials" / "hard_contact" / "4c-DC_m1_t0.csv"));
  const Result bad = S4c("evaluate --controllers 2c-GC,9c-XX --out " + dir.string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("9c-XX"), std::string::npos) << bad.out;
}

TEST(Cli, DoorWithoutFfmpegRendersKeyFramesAndSaysSoOnce) {
  const fs::path dir = TempDir("door");
  // An empty PATH hides any ffmpeg; the plots use /usr/bin/python3 by its full path.
  const std::string cmd = "PATH=/nonexistent " + std::string(S4C_S4C_BINARY) + " door --controllers 2c-GC,4c-DC --out " +
                          dir.string() + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), &pclose);
  std::string out;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe.get())) > 0) out.append(buf.data(), n);
  ASSERT_EQ(WEXITSTATUS(pclose(pipe.release())), 0) << out;
  size_t notes = 0;
  for (size_t at = out.find("ffmpeg not found"); at != std::string::npos; at = out.find("ffmpeg not found", at + 1)) ++notes;
  EXPECT_EQ(notes, 1u) << out;
  for (const char* f : {"report.md", "metrics.json", "trials/4c-DC.csv", "renders/4c-DC_approach.png",
                        "renders/4c-DC_handle.png", "renders/4c-DC_contact.png", "renders/4c-DC_open.png"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  EXPECT_FALSE(fs::exists(dir / "renders" / "4c-DC.mp4"));
  const Result camera = S4c("door --controllers 4c-DC --camera nowhere --out " + dir.string());
  EXPECT_EQ(camera.code, 2);
  EXPECT_NE(camera.out.find("nowhere"), std::string::npos) << camera.out;
  fs::remove_all(dir);
}

TEST(Cli, ReproduceRunsTheChosenPartsAndRefusesUnknownOnes) {
  const fs::path dir = TempDir("reproduce");
  const Result bad = S4c("reproduce --only identify,doors --out " + dir.string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("doors"), std::string::npos) << bad.out;
  // An earlier run's key frames are on disk; a --no-render run must not show them.
  fs::create_directories(dir / "door" / "renders");
  std::ofstream(dir / "door" / "renders" / "4c-DC_approach.png") << "an earlier run's frame";
  const Result r = S4c("reproduce --only door --no-render --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("shipped parameters"), std::string::npos) << r.out;  // nothing identified in dir
  std::ifstream in(dir / "report.md");
  const std::string report((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(report.find("## Door opening"), std::string::npos);
  EXPECT_EQ(report.find("## Transparency"), std::string::npos);  // not asked for
  EXPECT_EQ(report.find("renders/"), std::string::npos) << report;
  EXPECT_NE(report.find("Renders were off"), std::string::npos) << report;
  std::ifstream door_in(dir / "door" / "report.md");
  const std::string door_report((std::istreambuf_iterator<char>(door_in)), {});
  EXPECT_EQ(door_report.find("renders/"), std::string::npos) << door_report;
  // Every claim is there; the evaluation's and identification's are not run, with their command.
  EXPECT_NE(report.find("44 claims of the paper"), std::string::npos) << report;
  EXPECT_NE(report.find("`s4c evaluate --out " + (dir / "evaluate").string() + "`"), std::string::npos) << report;
  EXPECT_NE(report.find("`s4c reproduce --only identify --out " + dir.string() + "`"), std::string::npos) << report;
  EXPECT_NE(report.find("| The operator drives the follower to turn the handle and push the door open | "),
            std::string::npos) << report;
  const auto top = nlohmann::json::parse(std::ifstream(dir / "metrics.json"));
  EXPECT_TRUE(top["parts"]["door"]["this_run"].get<bool>());
  EXPECT_FALSE(top["parts"]["evaluate"]["present"].get<bool>());
  EXPECT_GT(top["claims"]["counts"]["not run"].get<int>(), 0);
  const auto door = nlohmann::json::parse(std::ifstream(dir / "door" / "metrics.json"));
  EXPECT_FALSE(door["render"].get<bool>());
  EXPECT_TRUE(door["key_frames"].empty());
  EXPECT_TRUE(fs::exists(dir / "door" / "report.md"));
  // Parameters already in <out>/identify/params are reused, and then the controllers load them.
  fs::create_directories(dir / "identify" / "params");
  for (const char* f : {"leader.yaml", "follower.yaml", "leader_coulomb.yaml", "follower_coulomb.yaml"})
    fs::copy_file(ModelFile(std::string("ident/") + f), dir / "identify" / "params" / f);
  const Result again = S4c("reproduce --only identify --out " + dir.string());
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_NE(again.out.find("reusing"), std::string::npos) << again.out;
  EXPECT_EQ(again.out.find("shipped parameters"), std::string::npos) << again.out;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace s4c

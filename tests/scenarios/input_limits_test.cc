// Inputs that used to be accepted silently or ran without end: duplicate keys at any depth of
// any YAML file, integers that are not whole or out of their type, lengths, steps, counts and
// file sizes beyond the stated limits (controller/limits.h), and the hold run's guards. Each
// refusal must name the file (or object), the field, what was expected and what was found.

#include <s4c/controller/io/arm_file.h>
#include <s4c/controller/io/yaml_fields.h>
#include <s4c/controller/limits.h>
#include <s4c/controller/model/robot_model.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/door_study.h>
#include <s4c/scenarios/experiments.h>
#include <s4c/scenarios/hold_run.h>
#include <s4c/scenarios/identification.h>
#include "tests/support/error_message.h"
#include "tests/support/scenario_files.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

namespace s4c::scenarios {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using s4c::testing::ErrorMessage;
using s4c::testing::MutatedScenario;

fs::path TempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("s4c_limits_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string Write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p.string();
}

std::string Model(const std::string& rel) { return std::string(S4C_MODELS_DIR) + "/" + rel; }

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

TEST(InputLimits, DuplicateKeysAreRefusedAtAnyDepthOfAnyFile) {
  const fs::path dir = TempDir("duplicates");
  // A plant file's arm block given twice: the loader picks a block by name, not through the
  // archive, and used to take the last one silently.
  const std::string plant = Write(dir / "plant.yaml", "leader: {}\nfollower: {}\nleader: {}\n");
  EXPECT_THAT(ErrorMessage<ConfigError>([&] { LoadPlant(plant, "leader", 4); }),
              HasSubstr(plant + ":3: leader: duplicate key (first on line 1); expected each key once"));
  // A name: number map (an arm file's locked joints) and a mapping inside a list.
  const std::string arm = Write(dir / "arm.yaml", "urdf: x.urdf\nlocked_joints: {wam_j5: 0.0, wam_j5: 1.0}\n");
  EXPECT_THAT(ErrorMessage<ConfigError>([&] { LoadArmFile(arm); }),
              HasSubstr(arm + ":2: locked_joints.wam_j5: duplicate key (first on line 2)"));
  const std::string list = Write(dir / "list.yaml", "arms:\n  - name: a\n    name: b\n");
  EXPECT_THAT(ErrorMessage<ConfigError>([&] { yaml::LoadMap(list); }),
              HasSubstr(list + ":3: arms[0].name: duplicate key (first on line 2)"));
  // A scenario file (through `base:` too: the base is walked as well).
  const std::string scenario = MutatedScenario("free_motion.yaml", "trials: 3", "trials: 3\ntrials: 4");
  EXPECT_THAT(ErrorMessage<ConfigError>([&] { LoadExperiment(scenario); }),
              AllOf(HasSubstr(scenario + ":"), HasSubstr(": trials: duplicate key (first on line")));
}

TEST(InputLimits, IntegersMustBeWholeAndFitTheirField) {
  const std::string trials = MutatedScenario("free_motion.yaml", "trials: 3", "trials: 1.7");
  EXPECT_THAT(ErrorMessage<ConfigError>([&] { LoadExperiment(trials); }),
              HasSubstr(trials + ":9: trials: expected a whole number, found '1.7'"));
  const std::string negative = MutatedScenario("free_motion.yaml", "trials: 3", "trials: 3\nseed: -1");
  EXPECT_THAT(ErrorMessage<ConfigError>([&] { LoadExperiment(negative); }),
              HasSubstr(": seed: expected a whole number >= 0, found '-1'"));
  const std::string huge = MutatedScenario("free_motion.yaml", "trials: 3", "trials: 3\nseed: 99999999999");
  EXPECT_THAT(ErrorMessage<ConfigError>([&] { LoadExperiment(huge); }),
              HasSubstr(": seed: expected a whole number <= 4294967295, found '99999999999'"));
}

TEST(InputLimits, LengthsAndCountsBeyondTheLimitsAreRefused) {
  std::string f = MutatedScenario("free_motion.yaml", "duration: 8.0", "duration: 1e9");
  EXPECT_THAT(ErrorMessage<ConfigError>([&] { LoadExperiment(f); }),
              HasSubstr(f + ":7: duration: expected > 0 and <= 86400 s (24 h), found 1000000000"));
  f = MutatedScenario("free_motion.yaml", "trials: 3", "trials: 101");
  EXPECT_THAT(ErrorMessage<ConfigError>([&] { LoadExperiment(f); }),
              HasSubstr(f + ":9: trials: expected 1 to 100, found 101"));
  f = MutatedScenario("door.yaml", "sweep:", "sweep:\n  duration: .inf");
  EXPECT_THAT(ErrorMessage<ConfigError>([&] { LoadDoorStudy(f); }), HasSubstr("sweep.duration: expected a finite number"));
  f = MutatedScenario("door.yaml", "sweep:", "sweep:\n  duration: 1e6");
  EXPECT_THAT(ErrorMessage<ConfigError>([&] { LoadDoorStudy(f); }),
              HasSubstr("sweep.duration: expected >= 0 (0: the study's) and <= 86400 s (24 h), found 1000000"));
  f = MutatedScenario("door.yaml", "  width: 640", "  width: 100000");
  EXPECT_THAT(ErrorMessage<ConfigError>([&] { LoadDoorStudy(f); }),
              HasSubstr("render.width: expected an even size of 16 to 1280 px, found 100000"));

  IdentificationConfig c;
  c.duration = 1e9;
  EXPECT_THAT(ErrorMessage<FieldError>([&] { c.Validate(); }),
              HasSubstr("duration: expected a finite length > the trims (4 s) and <= 1800 s, found 1000000000"));
  c = IdentificationConfig{};
  c.validation_trajectories = 1000;
  EXPECT_THAT(ErrorMessage<FieldError>([&] { c.Validate(); }),
              HasSubstr("validation_trajectories: expected 1 to 100, found 1000"));
  c = IdentificationConfig{};
  c.excitation.max_seconds = 1e7;
  EXPECT_THAT(ErrorMessage<FieldError>([&] { c.Validate(); }),
              HasSubstr("excitation.max_seconds: expected > 0 and <= 3600 s, found 10000000"));
  EXPECT_NO_THROW(IdentificationConfig{}.Validate());
}

TEST(InputLimits, TimestepsThatWouldNeverFinishAreRefused) {
  const fs::path dir = TempDir("timestep");
  const std::string teleop = Slurp(Model("scenes/teleop.yaml"));
  using Edits = std::vector<std::pair<std::string, std::string>>;
  auto scene = [&](const Edits& edits) {
    std::string text = teleop;
    for (const auto& [from, to] : edits) text.replace(text.find(from), from.size(), to);
    // Absolute paths: the copy lives elsewhere.
    for (const std::string rel : {"teleop.xml", "teleop_plant.yaml", "../wam/leader.yaml", "../wam/follower.yaml"})
      text.replace(text.find(rel), rel.size(), Model("scenes/" + rel));
    return Write(dir / "scene.yaml", text);
  };
  std::string s = scene({{"timestep: 0.0005", "timestep: 1e-9"}});
  EXPECT_THAT(ErrorMessage<ConfigError>([&] { LoadScene(s); }),
              HasSubstr(s + ":5: timestep: expected 1e-05 to 0.002 s and <= control_period (0.002 s), found 1e-09"));
  s = scene({{"timestep: 0.0005", "timestep: 0.0007"}});
  EXPECT_THAT(ErrorMessage<ConfigError>([&] { LoadScene(s); }),
              HasSubstr(s + ":5: timestep: expected a divisor of the control period 0.002 s, found 0.0007 s"));
  s = scene({{"control_period: 0.002", "control_period: 3600"}});
  EXPECT_THAT(ErrorMessage<ConfigError>([&] { LoadScene(s); }),
              HasSubstr(s + ":4: control_period: expected 0.0001 to 0.01 s, found 3600"));
  s = scene({{"control_period: 0.002", "control_period: 0.004"}, {"timestep: 0.0005", "timestep: 0.00001"}});
  EXPECT_THAT(ErrorMessage<ConfigError>([&] { LoadScene(s); }),
              HasSubstr(s + ":5: timestep: expected at most 200 substeps per control period, found 400"));
  EXPECT_NO_THROW(LoadScene(Model("scenes/teleop.yaml")));
}

TEST(InputLimits, FilesLargerThanTheLimitAreRefusedBeforeParsing) {
  const fs::path dir = TempDir("size");
  // A valid scenario padded with a comment past the limit: refused on its size alone.
  const std::string text = Slurp(MutatedScenario("free_motion.yaml", "trials: 3", "trials: 3"));
  const std::string big = Write(dir / "big.yaml", text + "# " + std::string(limits::kMaxInputFileBytes, 'x') + "\n");
  const std::string size = std::to_string(fs::file_size(big));
  EXPECT_THAT(ErrorMessage<ConfigError>([&] { LoadExperiment(big); }),
              AllOf(HasSubstr(big + ": the scenario file is 2.0 MiB (" + size + " bytes)"),
                    HasSubstr("expected at most 2 MiB (2097152 bytes")));
  const std::string urdf = Slurp(Model("wam/leader.urdf"));
  const std::string big_urdf = Write(dir / "big.urdf", urdf + "<!-- " + std::string(limits::kMaxInputFileBytes, 'x') + " -->\n");
  EXPECT_THAT(ErrorMessage<ModelError>([&] { ParseUrdfFile(big_urdf); }),
              HasSubstr(big_urdf + ": the URDF file is 2.0 MiB (" + std::to_string(fs::file_size(big_urdf)) +
                        " bytes); expected at most 2 MiB"));
}

TEST(InputLimits, TheHoldRunFaultsOutsideTheJointLimits) {
  // A home pose of -20 rad at J2 used to be held regardless and reported 0 faults.
  sim::SceneConfig scene = LoadScene(Model("scenes/teleop.yaml"));
  {
    sim::World world(scene);
    const HoldRunResult ok = RunHold(world, 0.2, nullptr);
    EXPECT_EQ(ok.faults, 0) << ok.first_fault;
  }
  scene.arms[1].q_initial(1) = -20.0;
  sim::World world(scene);
  const HoldRunResult r = RunHold(world, 0.2, nullptr);
  EXPECT_EQ(r.faults, 100);  // latched from the first cycle: every cycle of 0.2 s
  EXPECT_THAT(r.first_fault, HasSubstr("follower: position limit at joint 2, t = 0.000 s"));
}

}  // namespace
}  // namespace s4c::scenarios

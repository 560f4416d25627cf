// Bad input the probe table cannot pin to a line: an arm file's chain or home pose that the URDF
// contradicts is reported at the arm file's own line (and names the URDF); a plant file's
// top-level keys; the shape of a URDF (control bytes, trailing content, nesting depth) and of a
// YAML file (nesting depth) is refused before a parser sees it; the claims file is read as
// strictly as the others. Each bad file is a one-line change from a shipped one.

#include <s4c/controller/io/arm_file.h>
#include <s4c/controller/io/yaml_fields.h>
#include <s4c/controller/limits.h>
#include <s4c/controller/model/robot_model.h>
#include <s4c/scenarios/claims.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/error_message.h"

#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>
#include <string>

namespace s4c {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

std::string ModelFile(const std::string& rel) { return std::string(S4C_MODELS_DIR) + "/" + rel; }

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' is not in the file";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

class InputShape : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("s4c_input_shape_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  // The shipped arm file `name` (models/wam), with `from` replaced by `to`, pointing at the
  // shipped URDF.
  std::string ArmFile(const std::string& name, const std::string& from, const std::string& to) const {
    std::string text = Read(ModelFile("wam/" + name));
    const std::string urdf = name.substr(0, name.find('.')) + ".urdf";
    text = Replace(text, "urdf: " + urdf, "urdf: " + ModelFile("wam/" + urdf));
    if (!from.empty()) text = Replace(text, from, to);
    return Write(name, text);
  }
  std::string Write(const std::string& name, const std::string& text) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  fs::path dir_;
};

std::string ConfigErrorOf(const std::function<void()>& f) { return testing::ErrorMessage<ConfigError>(f); }
std::string ModelErrorOf(const std::function<void()>& f) { return testing::ErrorMessage<ModelError>(f); }

TEST_F(InputShape, TheShippedArmFilesLoad) {
  for (const char* name : {"leader.yaml", "follower.yaml", "leader_haptic.yaml"})
    EXPECT_NO_THROW(LoadArmFile(ModelFile(std::string("wam/") + name))) << name;
}

TEST_F(InputShape, AMisspelledControlledJointIsReportedAtTheArmFilesLine) {
  const std::string arm = ArmFile("leader.yaml", "wam_j2, wam_j3,", "wam_j2, wam_jj3,");
  const std::string e = ConfigErrorOf([&] { LoadArmFile(arm); });
  EXPECT_THAT(e, HasSubstr(arm + ":6: controlled_joints[2]: 'wam_jj3' not in " + ModelFile("wam/leader.urdf")));
  EXPECT_THAT(e, HasSubstr("(joints: "));
  EXPECT_THAT(e, HasSubstr("wam_j3"));
}

TEST_F(InputShape, AControlledJointListedTwiceIsReportedAtItsEntry) {
  const std::string arm = ArmFile("leader.yaml", "wam_j2, wam_j3,", "wam_j2, wam_j2,");
  EXPECT_THAT(ConfigErrorOf([&] { LoadArmFile(arm); }),
              HasSubstr(arm + ":6: controlled_joints[2]: 'wam_j2' is listed twice"));
}

TEST_F(InputShape, AnUnknownBaseOrTipLinkIsReportedAtTheArmFilesLine) {
  const std::string base = ArmFile("leader.yaml", "base_link: wam_base", "base_link: wam_bas");
  EXPECT_THAT(ConfigErrorOf([&] { LoadArmFile(base); }), HasSubstr(base + ":4: base_link: 'wam_bas' not in "));
  const std::string tip = ArmFile("leader.yaml", "tip_link: wam_tool ", "tip_link: wam_mount ");
  EXPECT_THAT(ConfigErrorOf([&] { LoadArmFile(tip); }),
              HasSubstr(tip + ":5: tip_link: 'wam_mount' is not below base link 'wam_base'"));
}

TEST_F(InputShape, ALockedJointIsCheckedAgainstTheUrdfAtTheArmFilesLine) {
  const std::string missing = ArmFile("follower.yaml", "wam_j7: 0.0", "wam_j99: 0.0");
  EXPECT_THAT(ConfigErrorOf([&] { LoadArmFile(missing); }),
              HasSubstr(missing + ":6: locked_joints: 'wam_j99' not in "));
  const std::string outside = ArmFile("follower.yaml", "wam_j6: 0.0", "wam_j6: 40.0");
  const std::string e = ConfigErrorOf([&] { LoadArmFile(outside); });
  EXPECT_THAT(e, HasSubstr(outside + ":6: locked_joints: wam_j6: expected a position within its limits ["));
  EXPECT_THAT(e, HasSubstr("found 40"));
}

TEST_F(InputShape, AHomeOfTheWrongLengthNamesHomeNotTheExcitation) {
  const std::string three = ArmFile("leader.yaml", "home: [0.0, -2.0, 0.0, 3.13]", "home: [0.0, -2.0, 0.0]");
  const std::string e = ConfigErrorOf([&] { LoadArmFile(three); });
  EXPECT_THAT(e, HasSubstr(three + ":8: home: expected 4 values (one per controlled joint: wam_j1, wam_j2, wam_j3, "
                                   "wam_j4), found 3"));
  EXPECT_THAT(e, Not(HasSubstr("excitation")));
}

TEST_F(InputShape, AHomeOutsideTheJointLimitsIsRefused) {
  const std::string arm = ArmFile("leader.yaml", "home: [0.0, -2.0, 0.0, 3.13]", "home: [0.0, -20.0, 0.0, 3.13]");
  EXPECT_THAT(ConfigErrorOf([&] { LoadArmFile(arm); }),
              HasSubstr(arm + ":8: home[1]: expected a position within wam_j2's limits [-2, 2] rad, found -20"));
}

TEST_F(InputShape, APlantFileHoldsOnlyLeaderAndFollower) {
  const std::string text = Read(ModelFile("scenes/teleop_plant.yaml"));
  const std::string typo = Write("typo_plant.yaml", Replace(text, "leader:\n", "leadr:\n"));
  const std::string e = ConfigErrorOf([&] { LoadPlant(typo, "follower", 4); });
  EXPECT_THAT(e, HasSubstr(typo + ":"));
  EXPECT_THAT(e, HasSubstr(": leadr: unknown key; allowed: leader, follower; did you mean leader?"));
  const std::string third = Write("third_plant.yaml", text + "\nthird:\n  armature: [1, 1, 1, 1]\n");
  EXPECT_THAT(ConfigErrorOf([&] { LoadPlant(third, "leader", 4); }), HasSubstr("third: unknown key"));
}

TEST(UrdfShape, ControlBytesAndTrailingContentAreRefused) {
  const std::string urdf = Read(ModelFile("wam/leader.urdf"));
  ASSERT_NO_THROW(ParseUrdfString(urdf, "leader.urdf"));
  EXPECT_NO_THROW(ParseUrdfString(urdf + "\n<!-- a comment after the root is fine -->\n  \n", "leader.urdf"));
  EXPECT_THAT(ModelErrorOf([&] { ParseUrdfString(urdf + "junk", "leader.urdf"); }),
              HasSubstr("content after the closing </robot>; expected nothing but comments"));
  EXPECT_THAT(ModelErrorOf([&] { ParseUrdfString(urdf + "<robot name=\"second\"/>", "leader.urdf"); }),
              HasSubstr("content after the closing </robot>"));
  std::string binary = urdf;
  binary.insert(binary.find("<link"), std::string(1, '\x01'));
  EXPECT_THAT(ModelErrorOf([&] { ParseUrdfString(binary, "leader.urdf"); }), HasSubstr("byte 0x01 is not allowed in XML"));
}

TEST(UrdfShape, NestingDeeperThanTheLimitIsRefusedBeforeParsing) {
  const std::string urdf = Read(ModelFile("wam/leader.urdf"));
  const auto nested = [&](int levels) {
    std::string open, close;
    for (int i = 0; i < levels; ++i) open += "<a>", close += "</a>";
    std::string text = urdf;
    const std::size_t at = text.find("<visual>") + 8;
    text.insert(at, open + close);
    return text;
  };
  // <robot> <link> <visual> hold the nest: 3 levels above it.
  EXPECT_NO_THROW(ParseUrdfString(nested(limits::kMaxUrdfNesting - 3), "leader.urdf"));
  const std::string e = ModelErrorOf([&] { ParseUrdfString(nested(limits::kMaxUrdfNesting - 2), "leader.urdf"); });
  EXPECT_THAT(e, HasSubstr("leader.urdf:"));
  EXPECT_THAT(e, HasSubstr("<a> is nested 65 elements deep; expected a depth of at most 64"));
}

TEST_F(InputShape, YamlNestingDeeperThanTheLimitIsRefusedWithItsLine) {
  const auto nested = [&](int levels) {
    return std::string("a: 1\nb: ") + std::string(static_cast<std::size_t>(levels), '[') +
           std::string(static_cast<std::size_t>(levels), ']') + "\n";
  };
  EXPECT_NO_THROW(yaml::LoadMap(Write("ok.yaml", nested(limits::kMaxYamlNesting))));
  const std::string deep = Write("deep.yaml", nested(limits::kMaxYamlNesting + 1));
  EXPECT_THAT(ConfigErrorOf([&] { yaml::LoadMap(deep); }),
              HasSubstr(deep + ":2: lists or mappings nested 201 deep; expected a nesting depth of at most 200"));
  // Brackets inside quotes and comments are text, not nesting.
  const std::string quoted = "a: '" + std::string(300, '[') + "'\nb: \"" + std::string(300, '{') + "\" # " +
                             std::string(300, '[') + "\n";
  EXPECT_NO_THROW(yaml::LoadMap(Write("quoted.yaml", quoted)));
}

TEST_F(InputShape, TheClaimsFileIsReadStrictly) {
  const std::string text = Read(ModelFile("../scenarios/paper_claims.yaml"));
  const std::string typo = Write("typo.yaml", Replace(text, "{force_gain: 0.5}", "{force_gian: 0.5}"));
  EXPECT_THAT(ConfigErrorOf([&] { scenarios::LoadPaperClaims(typo); }),
              HasSubstr("setting.force_gian: unknown key; allowed: force_gain, acceleration_scale, assist_gain, "
                        "model_friction, protocol, implementation; did you mean force_gain?"));
  const std::string word = Write("word.yaml", Replace(text, "{force_gain: 0.5}", "{force_gain: half}"));
  EXPECT_THAT(ConfigErrorOf([&] { scenarios::LoadPaperClaims(word); }), HasSubstr("setting.force_gain: expected a number"));
  const std::string list = Write("list.yaml", Replace(text, "    significant: true\n", "    significant: [true]\n"));
  EXPECT_THAT(ConfigErrorOf([&] { scenarios::LoadPaperClaims(list); }), HasSubstr("significant: expected a string"));
  const std::string defaults = Write("defaults.yaml", Replace(text, "  definition: group\n", "  defintion: group\n"));
  EXPECT_THAT(ConfigErrorOf([&] { scenarios::LoadPaperClaims(defaults); }),
              HasSubstr("defaults.defintion: unknown key; allowed: definition, setting; did you mean definition?"));
}

}  // namespace
}  // namespace s4c

// Identified-parameter files (models/ident/*.yaml): the shipped ones load, and a file that is
// not finite, belongs to another robot or regressor, or whose feasible estimate is not a mass
// distribution that can exist is refused naming the file, the line and the parameter.

#include <s4c/controller/ident/regressor.h>
#include <s4c/controller/io/arm_file.h>
#include <s4c/controller/io/parameter_file.h>
#include "tests/support/error_message.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace s4c {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

std::string ModelFile(const std::string& rel) { return std::string(S4C_MODELS_DIR) + "/" + rel; }

RobotModel ArmModel(const std::string& arm) {
  const ArmFile a = LoadArmFile(ModelFile("wam/" + arm + ".yaml"));
  return RobotModel::FromUrdfFile(a.urdf_path, a.chain);
}

std::string Read(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The line (1-based) of the first occurrence of `text` in `file`.
int LineOf(const std::string& file, const std::string& text) {
  const size_t at = file.find(text);
  EXPECT_NE(at, std::string::npos) << text;
  return 1 + static_cast<int>(std::count(file.begin(), file.begin() + static_cast<long>(at), '\n'));
}

class ParameterFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("s4c_parameter_file_" + std::to_string(getpid()));
    fs::create_directories(dir_);
    shipped_ = Read(ModelFile("ident/leader.yaml"));
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The shipped leader file with `from` replaced by `to` (once), written to a temporary file.
  std::string Mutated(const std::string& from, const std::string& to) {
    std::string text = shipped_;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return Write(text);
  }
  // The shipped leader file with entry `index` of `feasible` replaced by `value`.
  std::string WithFeasible(int index, const std::string& value) {
    std::string text = shipped_;
    const size_t open = text.find("feasible: [") + 11;
    size_t begin = open;
    for (int i = 0; i < index; ++i) begin = text.find(", ", begin) + 2;
    const size_t end = text.find_first_of(",]", begin);
    text.replace(begin, end - begin, value);
    return Write(text);
  }
  std::string Write(const std::string& text) {
    const std::string path = (dir_ / ("leader_" + std::to_string(count_++) + ".yaml")).string();
    std::ofstream(path) << text;
    return path;
  }
  std::string ErrorOf(const std::string& path, const RobotModel& model) {
    return testing::ErrorMessage<ConfigError>([&] { LoadParameterFile(path, model); });
  }

  fs::path dir_;
  std::string shipped_;
  int count_ = 0;
  RobotModel leader_ = ArmModel("leader");
};

TEST_F(ParameterFileTest, EveryShippedFileLoadsAndItsFeasibleEstimateIsPhysical) {
  for (const std::string arm : {"leader", "follower", "leader_haptic"}) {
    const RobotModel model = ArmModel(arm);
    for (const std::string suffix : {"", "_coulomb"}) {
      const std::string path = ModelFile("ident/" + arm + suffix + ".yaml");
      if (!fs::exists(path)) continue;
      const ParameterFile p = LoadParameterFile(path, model);
      Regressor regressor(model, p.options);
      const DynamicParameters feasible = p.Parameters(regressor, Estimate::kFeasible);
      EXPECT_EQ(feasible.viscous.size(), model.dof()) << path;
      for (int k = 0; k < model.dof(); ++k) EXPECT_GT(feasible.body[k].mass, 0.0) << path;
    }
  }
}

TEST_F(ParameterFileTest, NonFiniteOrMistypedValuesAreRefusedWithFileAndLine) {
  const std::string value = "value: -0.247673964113";
  const int line = LineOf(shipped_, value);
  for (const std::string bad : {".nan", ".inf", "-.inf", "abc", "[1, 2]"}) {
    const std::string path = Mutated(value, "value: " + bad);
    const std::string message = ErrorOf(path, leader_);
    EXPECT_THAT(message, HasSubstr(path + ":" + std::to_string(line) + ": base_parameters[0].value: expected a"))
        << bad;
  }
  const std::string std_path = Mutated("std: 0.000442936363682", "std: .nan");
  EXPECT_THAT(ErrorOf(std_path, leader_), HasSubstr("base_parameters[0].std"));
  const std::string feasible_path = WithFeasible(7, ".nan");
  EXPECT_THAT(ErrorOf(feasible_path, leader_), HasSubstr("feasible[7]: expected a finite number"));
  EXPECT_THAT(ErrorOf(Mutated("terms: viscous", "terms: [viscous]"), leader_), HasSubstr(":6: terms: expected"));
}

TEST_F(ParameterFileTest, AnotherRobotOrAnotherKinematicsIsRefused) {
  // The leader's file for the follower's model: the robot name differs.
  const std::string leader_file = Mutated("robot: wam4_leader", "robot: wam4_leader");
  const std::string other = ErrorOf(leader_file, ArmModel("follower"));
  EXPECT_THAT(other, HasSubstr(leader_file + ":2: robot: expected 'wam7_follower'"));
  EXPECT_THAT(other, HasSubstr("found 'wam4_leader'"));
  // Same robot name, another fingerprint: its joints or frames were changed since.
  const std::string moved = Mutated("kinematic_fingerprint: 6fb989ca9f94efa9", "kinematic_fingerprint: 0123456789abcdef");
  const std::string message = ErrorOf(moved, leader_);
  EXPECT_THAT(message, HasSubstr(moved + ":5: kinematic_fingerprint: expected 6fb989ca9f94efa9"));
  EXPECT_THAT(message, HasSubstr("found 0123456789abcdef"));
}

TEST_F(ParameterFileTest, BaseDefinitionsOfAnotherRegressorAreRefused) {
  const std::string edited = Mutated("name: l3x + 0.045 m4", "name: l3x + 0.046 m4");
  EXPECT_THAT(ErrorOf(edited, leader_),
              HasSubstr(":" + std::to_string(LineOf(shipped_, "l3x + 0.045 m4")) + ": base_parameters[7].name"));
  const std::string twice = Mutated("name: l4x,", "name: l4y,");
  EXPECT_THAT(ErrorOf(twice, leader_), HasSubstr("a second base parameter led by 'l4y'"));
  const std::string negative_std = Mutated("std: 0.000442936363682", "std: -0.1");
  EXPECT_THAT(ErrorOf(negative_std, leader_), HasSubstr("base_parameters[0].std: expected a standard deviation >= 0"));
}

TEST_F(ParameterFileTest, FeasibleEstimateMustBeAMassDistributionThatCanExist) {
  const int line = LineOf(shipped_, "feasible: [");
  // Per joint: L(6), l(3), m, Fv. Body 2's mass is entry 11 + 9.
  const std::string negative_mass = WithFeasible(20, "-4.3");
  std::string message = ErrorOf(negative_mass, leader_);
  EXPECT_THAT(message, HasSubstr(negative_mass + ":" + std::to_string(line) + ": feasible[20]: m2 of body 2"));
  EXPECT_THAT(message, HasSubstr("expected a mass > 0 kg, found -4.3"));
  EXPECT_THAT(ErrorOf(WithFeasible(9, "0"), leader_), HasSubstr("feasible[9]: m1 of body 1"));
  // L1zz far above L1xx + L1yy: the triangle inequality fails, so the pseudo-inertia has a
  // negative eigenvalue although the mass is positive.
  message = ErrorOf(WithFeasible(5, "10"), leader_);
  EXPECT_THAT(message, HasSubstr("feasible[0]: inertial parameters of body 1"));
  EXPECT_THAT(message, HasSubstr("expected a positive semidefinite pseudo-inertia"));
  // A first moment too large for the mass (the centre of mass 10 m off the axis, inertia as is).
  message = ErrorOf(WithFeasible(11 * 3 + 6, "50"), leader_);
  EXPECT_THAT(message, HasSubstr("feasible[33]: inertial parameters of body 4"));
  // Negative friction in the feasible estimate.
  message = ErrorOf(WithFeasible(10, "-0.5"), leader_);
  EXPECT_THAT(message, HasSubstr("feasible[10]: Fv1: expected >= 0, found -0.5"));
  // Within the stated tolerance: the shipped values themselves, printed to 12 digits.
  EXPECT_NO_THROW(LoadParameterFile(WithFeasible(0, "0.281747179283"), leader_));
}

TEST_F(ParameterFileTest, NonPhysicalOlsValuesLoadButAreRefusedAsTheControllersModel) {
  const std::string value = "{name: Fv1, value: 2.12503474116";
  const std::string path = Mutated(value, "{name: Fv1, value: -1.5");
  const ParameterFile p = LoadParameterFile(path, leader_);
  EXPECT_THAT(p.ols_nonphysical, HasSubstr("Fv1 = -1.5 on line " + std::to_string(LineOf(shipped_, value))));
  Regressor regressor(leader_, p.options);
  EXPECT_NO_THROW(p.Parameters(regressor, Estimate::kFeasible));
  const std::string message = testing::ErrorMessage<ConfigError>([&] { p.Parameters(regressor, Estimate::kOls); });
  EXPECT_THAT(message, HasSubstr(path + ": the OLS estimate is not physical (Fv1 = -1.5"));
  EXPECT_THAT(message, HasSubstr("use the feasible estimate"));
  // A regrouped base parameter has no sign to check.
  const ParameterFile regrouped = LoadParameterFile(Mutated("value: 0.0678366925026", "value: -5"), leader_);
  EXPECT_EQ(regrouped.ols_nonphysical, "");
  // The shipped leader Coulomb file is such a fit: its J4 stiction fitted by a line.
  const ParameterFile coulomb = LoadParameterFile(ModelFile("ident/leader_coulomb.yaml"), leader_);
  EXPECT_THAT(coulomb.ols_nonphysical, HasSubstr("Fv4 = -0.180"));
  EXPECT_THAT(coulomb.ols_nonphysical, HasSubstr("L4zz = -0.0361"));
  EXPECT_THAT(LoadParameterFile(ModelFile("ident/leader.yaml"), leader_).ols_nonphysical, Not(HasSubstr("=")));
}

}  // namespace
}  // namespace s4c

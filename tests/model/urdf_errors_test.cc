// RobotModel refuses bad URDFs and bad chain selections with a ModelError that names the source
// (file path or `source` string), the offending link or joint, and what was expected. Each case
// mutates one thing in a small valid 2-joint URDF template, so a refusal can only come from
// that one change.
//
// Two layers can refuse an input: urdfdom's parser (malformed XML, text that is not a number,
// a revolute joint without <limit>) and s4c's own checks in RobotModel::FromUrdf. Where urdfdom
// refuses first, s4c's check behind it is exercised by mutating the parsed urdfdom model and
// calling FromUrdf directly.

#include <s4c/controller/io/arm_file.h>
#include <s4c/controller/model/robot_model.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/error_message.h"
#include <urdf_model/model.h>

#include <Eigen/Geometry>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <string>

namespace s4c {
namespace {

using ::testing::HasSubstr;

constexpr const char* kSource = "test://two_joint.urdf";

// base --j1 (revolute z)--> link1 --j2 (revolute y)--> link2 --tool_joint (fixed)--> tool.
// ${KEY} placeholders are filled from Urdf()'s defaults unless overridden.
constexpr const char* kTemplate = R"(<?xml version="1.0"?>
<robot name="two_joint">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="${J1_XYZ}" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    ${J1_LIMIT}
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <mass value="${L1_MASS}"/>
      <inertia ${L1_INERTIA}/>
    </inertial>
  </link>
  <joint name="j2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    ${J2_LIMIT}
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.004"/>
    </inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link2"/>
    <child link="tool"/>
    <origin xyz="0 0 0.25" rpy="0 0 0"/>
  </joint>
  <link name="tool"/>
  ${EXTRA}
</robot>
)";

std::string Urdf(const std::map<std::string, std::string>& overrides = {}) {
  std::map<std::string, std::string> values = {
      {"J1_XYZ", "0 0 0.1"},
      {"J1_LIMIT", R"(<limit lower="-2.6" upper="2.6" effort="60" velocity="2"/>)"},
      {"J2_LIMIT", R"(<limit lower="-2.0" upper="2.0" effort="40" velocity="2"/>)"},
      {"L1_MASS", "3.0"},
      {"L1_INERTIA", R"(ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01")"},
      {"EXTRA", ""},
  };
  for (const auto& [k, v] : overrides) {
    EXPECT_TRUE(values.count(k)) << "unknown placeholder " << k;
    values[k] = v;
  }
  std::string xml = kTemplate;
  for (const auto& [k, v] : values) {
    const std::string key = "${" + k + "}";
    for (size_t at = xml.find(key); at != std::string::npos; at = xml.find(key, at + v.size()))
      xml.replace(at, key.size(), v);
  }
  EXPECT_EQ(xml.find("${"), std::string::npos) << "unfilled placeholder";
  return xml;
}

ChainSpec Spec() {
  ChainSpec spec;
  spec.base_link = "base";
  spec.tip_link = "tool";
  spec.controlled_joints = {"j1", "j2"};
  return spec;
}

std::string ModelErrorOf(const std::function<void()>& f) { return testing::ErrorMessage<ModelError>(f); }

std::string FromString(const std::string& xml, const ChainSpec& spec = Spec()) {
  return ModelErrorOf([&] { RobotModel::FromUrdfString(xml, spec, kSource); });
}

// As FromString, but on the urdfdom model after `mutate`: reaches s4c's checks for inputs
// that urdfdom's text parser would refuse first.
std::string FromMutated(const std::function<void(urdf::ModelInterface&)>& mutate,
                        const ChainSpec& spec = Spec()) {
  std::shared_ptr<urdf::ModelInterface> parsed = ParseUrdfString(Urdf(), kSource);
  mutate(*parsed);
  return ModelErrorOf([&] { RobotModel::FromUrdf(*parsed, spec, kSource); });
}

TEST(UrdfErrors, ValidTemplateLoads) {
  const RobotModel model = RobotModel::FromUrdfString(Urdf(), Spec(), kSource);
  EXPECT_EQ(model.dof(), 2);
  EXPECT_EQ(model.source(), kSource);
  ASSERT_EQ(model.joints().size(), 2u);
  EXPECT_EQ(model.joints()[0].name, "j1");
  EXPECT_EQ(model.joints()[1].name, "j2");
  // Both moving bodies carry their link (3 + 1.5 kg), the base link has no inertial.
  EXPECT_NEAR(model.moving_mass(), 4.5, 1e-12);
  EXPECT_DOUBLE_EQ(model.lower_limits()(1), -2.0);
  EXPECT_DOUBLE_EQ(model.upper_limits()(0), 2.6);
}

TEST(UrdfErrors, MalformedXml) {
  std::string xml = Urdf();
  // Drop the closing tag of the root element.
  xml.erase(xml.rfind("</robot>"));
  const std::string message = FromString(xml);
  EXPECT_THAT(message, HasSubstr(kSource));
  EXPECT_THAT(message, HasSubstr("not a valid URDF"));
}

TEST(UrdfErrors, MissingFile) {
  const std::string path = ::testing::TempDir() + "/s4c_no_such_dir/no_such.urdf";
  const std::string message = ModelErrorOf([&] { RobotModel::FromUrdfFile(path, Spec()); });
  EXPECT_THAT(message, HasSubstr(path));
}

TEST(UrdfErrors, MissingBaseLink) {
  ChainSpec spec = Spec();
  spec.base_link = "no_such_base";
  const std::string message = FromString(Urdf(), spec);
  EXPECT_THAT(message, HasSubstr(kSource));
  EXPECT_THAT(message, HasSubstr("base link 'no_such_base'"));
  EXPECT_THAT(message, HasSubstr("not found"));
}

TEST(UrdfErrors, MissingTipLink) {
  ChainSpec spec = Spec();
  spec.tip_link = "no_such_tip";
  const std::string message = FromString(Urdf(), spec);
  EXPECT_THAT(message, HasSubstr(kSource));
  EXPECT_THAT(message, HasSubstr("tip link 'no_such_tip'"));
  EXPECT_THAT(message, HasSubstr("not found"));
}

TEST(UrdfErrors, UnknownControlledJoint) {
  ChainSpec spec = Spec();
  spec.controlled_joints = {"j1", "j_typo"};
  const std::string message = FromString(Urdf(), spec);
  EXPECT_THAT(message, HasSubstr(kSource));
  EXPECT_THAT(message, HasSubstr("controlled joint 'j_typo'"));
  EXPECT_THAT(message, HasSubstr("not found"));
}

TEST(UrdfErrors, UnknownLockedJoint) {
  ChainSpec spec = Spec();
  spec.controlled_joints = {"j1"};
  spec.locked_joints = {{"j_typo", 0.0}};
  const std::string message = FromString(Urdf(), spec);
  EXPECT_THAT(message, HasSubstr(kSource));
  EXPECT_THAT(message, HasSubstr("locked joint 'j_typo'"));
  EXPECT_THAT(message, HasSubstr("not found"));
}

TEST(UrdfErrors, ControlledJointOnSideBranch) {
  // A revolute joint hanging off link1 that is not between base and tool.
  const std::string side = R"(
  <joint name="side_joint" type="revolute">
    <parent link="link1"/>
    <child link="side"/>
    <origin xyz="0.1 0 0.2" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <link name="side"/>)";
  ChainSpec spec = Spec();
  spec.controlled_joints = {"j1", "side_joint"};
  const std::string xml = Urdf({{"EXTRA", side}});
  // Sanity: the branch itself is fine, the model loads with it frozen.
  EXPECT_EQ(RobotModel::FromUrdfString(xml, Spec(), kSource).dof(), 2);
  const std::string message = FromString(xml, spec);
  EXPECT_THAT(message, HasSubstr(kSource));
  EXPECT_THAT(message, HasSubstr("'side_joint'"));
  EXPECT_THAT(message, HasSubstr("not on the path"));
}

TEST(UrdfErrors, ZeroAndNegativeMass) {
  for (const char* mass : {"0", "-1"}) {
    SCOPED_TRACE(std::string("mass = ") + mass);
    const std::string message = FromString(Urdf({{"L1_MASS", mass}}));
    EXPECT_THAT(message, HasSubstr(kSource));
    EXPECT_THAT(message, HasSubstr("link 'link1'"));
    EXPECT_THAT(message, HasSubstr("mass > 0"));
  }
}

TEST(UrdfErrors, InertiaNotPositiveDefinite) {
  const std::string message = FromString(
      Urdf({{"L1_INERTIA", R"(ixx="-0.1" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01")"}}));
  EXPECT_THAT(message, HasSubstr(kSource));
  EXPECT_THAT(message, HasSubstr("link 'link1'"));
  EXPECT_THAT(message, HasSubstr("positive definite"));
}

TEST(UrdfErrors, InertiaViolatesTriangleInequality) {
  // Principal moments 0.01, 0.01, 0.05: 0.05 > 0.01 + 0.01, no rigid body has these.
  const std::string message = FromString(
      Urdf({{"L1_INERTIA", R"(ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.05")"}}));
  EXPECT_THAT(message, HasSubstr(kSource));
  EXPECT_THAT(message, HasSubstr("link 'link1'"));
  EXPECT_THAT(message, HasSubstr("triangle inequality"));
}

TEST(UrdfErrors, BaseAndTipNotJoined) {
  // Swapped: the "tip" is the root, above the "base".
  ChainSpec spec = Spec();
  spec.base_link = "tool";
  spec.tip_link = "base";
  spec.controlled_joints.clear();
  const std::string message = FromString(Urdf(), spec);
  EXPECT_THAT(message, HasSubstr(kSource));
  EXPECT_THAT(message, HasSubstr("'tool'"));
  EXPECT_THAT(message, HasSubstr("'base'"));
  EXPECT_THAT(message, HasSubstr("no path"));
}

TEST(UrdfErrors, NanInJointOriginText) {
  // urdfdom's strToDouble (istream >> double) does not read "nan", so urdfdom refuses the text
  // at parse time; s4c only wraps its reason, so only the source name is guaranteed.
  const std::string message = FromString(Urdf({{"J1_XYZ", "nan 0 0"}}));
  EXPECT_THAT(message, HasSubstr(kSource));
}

TEST(UrdfErrors, NanInInertiaText) {
  // urdfdom 3.0 logs "inertia element ixx is not a valid double", zeroes the whole <inertial>
  // and still returns a model; s4c refuses on urdfdom's logged error, which names the link.
  const std::string message = FromString(
      Urdf({{"L1_INERTIA", R"(ixx="nan" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01")"}}));
  EXPECT_THAT(message, HasSubstr(kSource));
  EXPECT_THAT(message, HasSubstr("link1"));
}

TEST(UrdfErrors, NanInInertiaTextMessageSaysWhy) {
  const std::string message = FromString(
      Urdf({{"L1_INERTIA", R"(ixx="nan" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01")"}}));
  EXPECT_THAT(message, HasSubstr("ixx"));
}

TEST(UrdfErrors, UrdfdomErrorInCollisionIsNotSwallowed) {
  const std::string collision = R"(
  <link name="bumper">
    <collision><geometry><box size="nan 0.1 0.1"/></geometry></collision>
  </link>
  <joint name="bumper_joint" type="fixed">
    <parent link="link2"/>
    <child link="bumper"/>
  </joint>)";
  const std::string message = FromString(Urdf({{"EXTRA", collision}}));
  EXPECT_THAT(message, HasSubstr(kSource));
  EXPECT_THAT(message, HasSubstr("bumper"));
}

TEST(UrdfErrors, NanInJointOriginValue) {
  // s4c's own check, behind urdfdom's: a NaN that reached the parsed model.
  const std::string message = FromMutated([](urdf::ModelInterface& m) {
    m.joints_.at("j2")->parent_to_joint_origin_transform.position.x =
        std::numeric_limits<double>::quiet_NaN();
  });
  EXPECT_THAT(message, HasSubstr(kSource));
  EXPECT_THAT(message, HasSubstr("joint 'j2'"));
  EXPECT_THAT(message, HasSubstr("<origin>"));
}

TEST(UrdfErrors, NanInInertiaValue) {
  const std::string message = FromMutated([](urdf::ModelInterface& m) {
    m.links_.at("link2")->inertial->ixx = std::numeric_limits<double>::quiet_NaN();
  });
  EXPECT_THAT(message, HasSubstr(kSource));
  EXPECT_THAT(message, HasSubstr("link 'link2'"));
  EXPECT_THAT(message, HasSubstr("finite"));
}

TEST(UrdfErrors, RevoluteJointWithoutLimitText) {
  // urdfdom itself requires <limit> on revolute joints and names the joint in its reason,
  // which s4c passes on.
  const std::string message = FromString(Urdf({{"J2_LIMIT", ""}}));
  EXPECT_THAT(message, HasSubstr(kSource));
  EXPECT_THAT(message, HasSubstr("j2"));
}

TEST(UrdfErrors, RevoluteJointWithoutLimitValue) {
  // s4c's own check, behind urdfdom's.
  const std::string message =
      FromMutated([](urdf::ModelInterface& m) { m.joints_.at("j2")->limits.reset(); });
  EXPECT_THAT(message, HasSubstr(kSource));
  EXPECT_THAT(message, HasSubstr("joint 'j2'"));
  EXPECT_THAT(message, HasSubstr("<limit>"));
}

// A controlled joint's effort and velocity limits are its supervisor's guards and its drive's
// saturation: zero, negative, infinite or missing ones are refused, naming the attribute.
TEST(UrdfErrors, ControlledJointLimitsMustBePositiveAndFinite) {
  struct Case {
    const char* limit;
    const char* expected;
  };
  for (const Case& c : {
           Case{R"(<limit lower="-2" upper="2" effort="0" velocity="2"/>)",
                "joint 'j2' <limit effort>: expected a finite torque [N m] > 0, found 0"},
           Case{R"(<limit lower="-2" upper="2" effort="-5" velocity="2"/>)",
                "joint 'j2' <limit effort>: expected a finite torque [N m] > 0, found -5"},
           Case{R"(<limit lower="-2" upper="2" effort="40" velocity="0"/>)",
                "joint 'j2' <limit velocity>: expected a finite speed [rad/s] > 0, found 0"},
           Case{R"(<limit lower="-2" upper="2" effort="40" velocity="-1"/>)",
                "joint 'j2' <limit velocity>: expected a finite speed [rad/s] > 0, found -1"},
           Case{R"(<limit lower="1" upper="1" effort="40" velocity="2"/>)",
                "joint 'j2' <limit lower upper>: expected finite lower < upper rad, found 1, 1"},
           Case{R"(<limit lower="1.5" upper="-1" effort="40" velocity="2"/>)",
                "joint 'j2' <limit lower upper>: expected finite lower < upper rad, found 1.5, -1"},
       }) {
    const std::string message = FromString(Urdf({{"J2_LIMIT", c.limit}}));
    EXPECT_THAT(message, HasSubstr(kSource)) << c.limit;
    EXPECT_THAT(message, HasSubstr(c.expected)) << c.limit;
  }
  // Infinite values, past urdfdom's text parser.
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THAT(FromMutated([&](urdf::ModelInterface& m) { m.joints_.at("j1")->limits->effort = inf; }),
              HasSubstr("joint 'j1' <limit effort>: expected a finite torque [N m] > 0, found inf"));
  EXPECT_THAT(FromMutated([&](urdf::ModelInterface& m) { m.joints_.at("j1")->limits->velocity = inf; }),
              HasSubstr("joint 'j1' <limit velocity>: expected a finite speed [rad/s] > 0, found inf"));
  EXPECT_THAT(FromMutated([&](urdf::ModelInterface& m) { m.joints_.at("j1")->limits->upper = inf; }),
              HasSubstr("joint 'j1' <limit lower upper>: expected finite lower < upper"));
}

TEST(UrdfErrors, ContinuousControlledJointNeedsEffortAndVelocity) {
  // A continuous joint has no position limits, but its drive and guard still need the others.
  const std::string message = FromMutated([](urdf::ModelInterface& m) {
    m.joints_.at("j1")->type = urdf::Joint::CONTINUOUS;
    m.joints_.at("j1")->limits.reset();
  });
  EXPECT_THAT(message, HasSubstr("joint 'j1': a controlled continuous joint needs a <limit> element"));
  // With them it loads, unbounded in position.
  std::shared_ptr<urdf::ModelInterface> parsed = ParseUrdfString(Urdf(), kSource);
  parsed->joints_.at("j1")->type = urdf::Joint::CONTINUOUS;
  const RobotModel model = RobotModel::FromUrdf(*parsed, Spec(), kSource);
  EXPECT_TRUE(model.joints()[0].continuous);
  EXPECT_EQ(model.effort_limits()(0), 60.0);
}

TEST(UrdfErrors, LimitsOfLockedJointsAreNotTheSupervisorsAndMayBeZero) {
  // j2 locked: its limits guard nothing (no drive, no supervisor), so effort 0 is accepted.
  ChainSpec spec = Spec();
  spec.controlled_joints = {"j1"};
  spec.locked_joints = {{"j2", 0.5}};
  const RobotModel model =
      RobotModel::FromUrdfString(Urdf({{"J2_LIMIT", R"(<limit lower="-2" upper="2" effort="0" velocity="0"/>)"}}),
                                 spec, kSource);
  EXPECT_EQ(model.dof(), 1);
}

TEST(UrdfErrors, ShippedWamModelsHavePositiveLimitsOnEveryControlledJoint) {
  std::vector<std::pair<std::string, ChainSpec>> arms;
  for (const char* arm : {"wam/leader.yaml", "wam/follower.yaml", "wam/leader_haptic.yaml"}) {
    const ArmFile a = LoadArmFile(std::string(S4C_MODELS_DIR) + "/" + arm);
    arms.emplace_back(a.urdf_path, a.chain);
  }
  // The follower with its wrist joints controlled too (the arm file locks them).
  ChainSpec wrist = arms[1].second;
  wrist.controlled_joints.clear();
  wrist.locked_joints.clear();
  arms.emplace_back(arms[1].first, wrist);
  for (const auto& [urdf, spec] : arms) {
    const RobotModel model = RobotModel::FromUrdfFile(urdf, spec);
    for (int k = 0; k < model.dof(); ++k) {
      EXPECT_GT(model.effort_limits()(k), 0.0) << urdf;
      EXPECT_GT(model.joints()[k].velocity_limit, 0.0) << urdf;
      EXPECT_LT(model.lower_limits()(k), model.upper_limits()(k)) << urdf;
    }
  }
  EXPECT_EQ(RobotModel::FromUrdfFile(arms[3].first, arms[3].second).dof(), 7);
}

TEST(UrdfErrors, LockedJointOutsideItsLimits) {
  ChainSpec spec = Spec();
  spec.controlled_joints = {"j1"};
  // j2's limits are [-2, 2].
  spec.locked_joints = {{"j2", 2.5}};
  const std::string message = FromString(Urdf(), spec);
  EXPECT_THAT(message, HasSubstr(kSource));
  EXPECT_THAT(message, HasSubstr("joint 'j2'"));
  EXPECT_THAT(message, HasSubstr("outside its limits"));
  // Sanity: at the limit itself it is accepted.
  spec.locked_joints = {{"j2", 2.0}};
  EXPECT_EQ(RobotModel::FromUrdfString(Urdf(), spec, kSource).dof(), 1);
}

TEST(UrdfErrors, FixedJointNamedAsControlled) {
  ChainSpec spec = Spec();
  spec.controlled_joints = {"j1", "tool_joint"};
  const std::string message = FromString(Urdf(), spec);
  EXPECT_THAT(message, HasSubstr(kSource));
  EXPECT_THAT(message, HasSubstr("'tool_joint'"));
  EXPECT_THAT(message, HasSubstr("fixed"));
  EXPECT_THAT(message, HasSubstr("expected revolute"));
}

// --- ValidateInertial ---------------------------------------------------------------------

// Inertia of a solid box of mass m and sides a, b, c about its centre, axes along the sides.
Eigen::Matrix3d BoxInertia(double m, double a, double b, double c) {
  return Eigen::Vector3d(m / 12 * (b * b + c * c), m / 12 * (a * a + c * c),
                         m / 12 * (a * a + b * b))
      .asDiagonal();
}

std::string InertialErrorOf(double mass, const Eigen::Vector3d& com, const Eigen::Matrix3d& I) {
  return ModelErrorOf([&] { ValidateInertial(mass, com, I, "box_where"); });
}

TEST(ValidateInertial, AcceptsBoxInertias) {
  const Eigen::Vector3d com(0.01, -0.02, 0.1);
  EXPECT_NO_THROW(ValidateInertial(2.0, com, BoxInertia(2.0, 0.1, 0.2, 0.3), "box"));
  // The same box rotated: I' = R I R^T has the same principal moments.
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3d I_rot = R * BoxInertia(2.0, 0.1, 0.2, 0.3) * R.transpose();
  // Symmetrize away rounding so only the physics is under test.
  EXPECT_NO_THROW(ValidateInertial(2.0, com, 0.5 * (I_rot + I_rot.transpose()), "rotated box"));
  // A flat plate (c -> 0) meets the triangle inequality with equality: Izz = Ixx + Iyy.
  EXPECT_NO_THROW(ValidateInertial(1.0, com, BoxInertia(1.0, 0.4, 0.3, 0.0), "plate"));
}

TEST(ValidateInertial, RefusesBadInertials) {
  const Eigen::Vector3d com = Eigen::Vector3d::Zero();
  const Eigen::Matrix3d good = BoxInertia(2.0, 0.1, 0.2, 0.3);
  const double nan = std::numeric_limits<double>::quiet_NaN();

  EXPECT_THAT(InertialErrorOf(0.0, com, good), HasSubstr("mass > 0"));
  EXPECT_THAT(InertialErrorOf(-1.0, com, good), HasSubstr("mass > 0"));
  EXPECT_THAT(InertialErrorOf(nan, com, good), HasSubstr("finite"));
  EXPECT_THAT(InertialErrorOf(2.0, Eigen::Vector3d(nan, 0, 0), good), HasSubstr("finite"));

  Eigen::Matrix3d not_pd = good;
  not_pd(0, 0) = -0.1;
  EXPECT_THAT(InertialErrorOf(2.0, com, not_pd), HasSubstr("positive definite"));

  // Positive diagonal but an off-diagonal large enough to make it indefinite:
  // eigenvalues of [[0.01, 0.02], [0.02, 0.01]] are 0.03 and -0.01.
  Eigen::Matrix3d indefinite = Eigen::Vector3d(0.01, 0.01, 0.01).asDiagonal();
  indefinite(0, 1) = indefinite(1, 0) = 0.02;
  EXPECT_THAT(InertialErrorOf(2.0, com, indefinite), HasSubstr("positive definite"));

  const Eigen::Matrix3d triangle = Eigen::Vector3d(0.01, 0.01, 0.05).asDiagonal();
  EXPECT_THAT(InertialErrorOf(2.0, com, triangle), HasSubstr("triangle inequality"));

  Eigen::Matrix3d asymmetric = good;
  asymmetric(0, 1) = 0.001;
  EXPECT_THAT(InertialErrorOf(2.0, com, asymmetric), HasSubstr("symmetric"));

  // Every refusal names `where`.
  EXPECT_THAT(InertialErrorOf(0.0, com, good), HasSubstr("box_where"));
  EXPECT_THAT(InertialErrorOf(2.0, com, triangle), HasSubstr("box_where"));
}

}  // namespace
}  // namespace s4c

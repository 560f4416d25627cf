// The real-time dynamics of a two-link planar arm against its closed-form Lagrangian dynamics.
// This program links only s4c::core and s4c::urdf (the model is built from a URDF string), so
// it also shows that the real-time path builds and runs without the simulator, the renderer,
// the optimizer or the YAML loader (Package.CoreTestsLinkOnlyTheRealTimeLibraries checks the
// linked program).

#include <s4c/controller/model/dynamics.h>
#include <s4c/controller/model/robot_model.h>

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace s4c {
namespace {

// Two revolute joints about y; link 1 reaches l1 along x to joint 2. Rotating by q about +y
// turns x towards -z, so the arm hangs lower as q grows. Gravity -z in the base frame.
constexpr double kL1 = 0.5, kC1 = 0.2, kC2 = 0.3;  // joint 2 offset, centres of mass [m]
constexpr double kM1 = 2.0, kM2 = 1.5;             // masses [kg]
constexpr double kI1 = 0.03, kI2 = 0.02;           // inertia about the COM, y axis [kg m^2]
constexpr double kG = 9.81;

std::string Urdf() {
  auto inertial = [](double c, double m, double i) {
    return "<inertial><origin xyz=\"" + std::to_string(c) + " 0 0\" rpy=\"0 0 0\"/><mass value=\"" +
           std::to_string(m) + "\"/><inertia ixx=\"" + std::to_string(i) + "\" ixy=\"0\" ixz=\"0\" iyy=\"" +
           std::to_string(i) + "\" iyz=\"0\" izz=\"" + std::to_string(i) + "\"/></inertial>";
  };
  const std::string limit = "<limit lower=\"-3\" upper=\"3\" effort=\"50\" velocity=\"5\"/>";
  return "<?xml version=\"1.0\"?><robot name=\"planar\"><link name=\"base\"/>"
         "<joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"link1\"/>"
         "<origin xyz=\"0 0 0\" rpy=\"0 0 0\"/><axis xyz=\"0 1 0\"/>" + limit + "</joint>"
         "<link name=\"link1\">" + inertial(kC1, kM1, kI1) + "</link>"
         "<joint name=\"j2\" type=\"revolute\"><parent link=\"link1\"/><child link=\"link2\"/>"
         "<origin xyz=\"" + std::to_string(kL1) + " 0 0\" rpy=\"0 0 0\"/><axis xyz=\"0 1 0\"/>" + limit +
         "</joint><link name=\"link2\">" + inertial(kC2, kM2, kI2) + "</link></robot>";
}

RobotModel Model() {
  ChainSpec spec;
  spec.base_link = "base";
  spec.tip_link = "link2";
  return RobotModel::FromUrdfString(Urdf(), spec, "planar_arm_core_test");
}

JointVector Vec(double a, double b) {
  JointVector v(2);
  v << a, b;
  return v;
}

// Closed form from the potential V = -g (m1 c1 sin q1 + m2 (l1 sin q1 + c2 sin(q1 + q2))) and
// the kinetic energy of the two bodies.
JointVector Gravity(const JointVector& q) {
  const double c1 = std::cos(q(0)), c12 = std::cos(q(0) + q(1));
  return Vec(-kG * (kM1 * kC1 * c1 + kM2 * (kL1 * c1 + kC2 * c12)), -kG * kM2 * kC2 * c12);
}

JointMatrix Mass(const JointVector& q) {
  const double c2 = std::cos(q(1));
  JointMatrix M(2, 2);
  M(0, 0) = kI1 + kI2 + kM1 * kC1 * kC1 + kM2 * (kL1 * kL1 + kC2 * kC2 + 2 * kL1 * kC2 * c2);
  M(0, 1) = M(1, 0) = kI2 + kM2 * (kC2 * kC2 + kL1 * kC2 * c2);
  M(1, 1) = kI2 + kM2 * kC2 * kC2;
  return M;
}

JointVector Coriolis(const JointVector& q, const JointVector& dq) {
  const double h = kM2 * kL1 * kC2 * std::sin(q(1));
  return Vec(-h * (2 * dq(0) * dq(1) + dq(1) * dq(1)), h * dq(0) * dq(0));
}

const JointVector kPoses[] = {Vec(0, 0), Vec(0.7, -0.4), Vec(-1.2, 2.1), Vec(2.5, 1.0)};

TEST(PlanarArm, GravityTorqueMatchesTheClosedForm) {
  const RobotModel model = Model();
  ASSERT_EQ(model.dof(), 2);
  DynamicsWorkspace ws(model);
  for (const JointVector& q : kPoses) {
    JointVector g;
    ASSERT_EQ(GravityTorque(model, ws, q, &g), Status::kOk);
    EXPECT_TRUE(g.isApprox(Gravity(q), 1e-9)) << "q = " << q.transpose() << ": " << g.transpose()
                                               << " vs " << Gravity(q).transpose();
  }
}

TEST(PlanarArm, MassMatrixMatchesTheClosedForm) {
  const RobotModel model = Model();
  DynamicsWorkspace ws(model);
  for (const JointVector& q : kPoses) {
    JointMatrix M;
    ASSERT_EQ(MassMatrix(model, ws, q, &M), Status::kOk);
    EXPECT_TRUE(M.isApprox(Mass(q), 1e-9)) << "q = " << q.transpose() << "\n" << M << "\nvs\n" << Mass(q);
  }
}

TEST(PlanarArm, InverseDynamicsMatchesTheClosedForm) {
  const RobotModel model = Model();
  DynamicsWorkspace ws(model);
  const JointVector dq = Vec(1.3, -0.8), ddq = Vec(-2.0, 3.5);
  for (const JointVector& q : kPoses) {
    JointVector tau;
    ASSERT_EQ(InverseDynamics(model, ws, q, dq, ddq, &tau), Status::kOk);
    const JointVector expected = Mass(q) * ddq + Coriolis(q, dq) + Gravity(q);
    EXPECT_TRUE(tau.isApprox(expected, 1e-9)) << "q = " << q.transpose() << ": " << tau.transpose()
                                               << " vs " << expected.transpose();
  }
}

}  // namespace
}  // namespace s4c

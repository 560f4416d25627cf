// The regressor against RNEA, and the base parameters of the WAMs.

#include <s4c/controller/ident/base_parameters.h>
#include <s4c/scenarios/config.h>
#include "tests/support/random_urdf.h"

#include <gtest/gtest.h>

#include <random>

namespace s4c {
namespace {

std::string ModelFile(const std::string& rel) { return std::string(S4C_MODELS_DIR) + "/" + rel; }

RobotModel Arm(const char* file) {
  const ArmFile arm = LoadArmFile(ModelFile(file));
  return RobotModel::FromUrdfFile(arm.urdf_path, arm.chain);
}

JointVector Random(std::mt19937& rng, int n, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  JointVector v(n);
  for (int i = 0; i < n; ++i) v(i) = u(rng);
  return v;
}

// Random standard parameters: not physically valid, which the linearity does not need.
Eigen::VectorXd RandomParameters(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-2, 2);
  Eigen::VectorXd pi(n);
  for (int i = 0; i < n; ++i) pi(i) = u(rng);
  return pi;
}

void ExpectRegressorTimesParametersIsRnea(const RobotModel& model, RegressorOptions options, std::mt19937& rng) {
  Regressor regressor(model, options);
  DynamicsWorkspace ws(model);
  RegressorMatrix Y(model.dof(), regressor.cols());
  for (int s = 0; s < 20; ++s) {
    const Eigen::VectorXd pi = RandomParameters(rng, regressor.cols());
    const DynamicParameters params = regressor.FromStandard(pi);
    const JointVector q = Random(rng, model.dof(), 3), dq = Random(rng, model.dof(), 2), ddq = Random(rng, model.dof(), 5);
    ASSERT_EQ(regressor.Compute(q, dq, ddq, &Y), Status::kOk);
    JointVector tau;
    ASSERT_EQ(InverseDynamics(model, params, ws, q, dq, ddq, &tau), Status::kOk);
    const Eigen::VectorXd Ypi = Y * pi;
    EXPECT_LT((Ypi - Eigen::VectorXd(tau)).cwiseAbs().maxCoeff(), 1e-10 * (1 + tau.cwiseAbs().maxCoeff()))
        << model.name() << " " << options.ToString();
    // Round trip of the parameter layout.
    EXPECT_EQ(regressor.ToStandard(params), pi);
  }
}

TEST(Regressor, TimesParametersEqualsRneaOnTheWams) {
  std::mt19937 rng(1);
  for (const char* file : {"wam/leader.yaml", "wam/follower.yaml"})
    for (RegressorOptions o : {RegressorOptions{}, RegressorOptions{true, true, true}})
      ExpectRegressorTimesParametersIsRnea(Arm(file), o, rng);
}

TEST(Regressor, TimesParametersEqualsRneaOnRandomChains) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 30; ++trial) {
    const testing::RandomUrdf r = testing::MakeRandomSerialUrdf(rng, 1 + trial % 7);
    const RobotModel model = RobotModel::FromUrdfString(r.xml, {r.base_link, r.tip_link, {}, {}, Random(rng, 3, 10)}, "random");
    ExpectRegressorTimesParametersIsRnea(model, RegressorOptions{trial % 2 == 0, trial % 3 == 0, true}, rng);
  }
}

TEST(Regressor, NominalParametersReproduceTheUrdfDynamics) {
  std::mt19937 rng(3);
  const RobotModel model = Arm("wam/follower.yaml");
  Regressor regressor(model, {});
  const Eigen::VectorXd pi = regressor.ToStandard(DynamicParameters::Nominal(model));
  DynamicsWorkspace ws(model);
  RegressorMatrix Y(4, regressor.cols());
  const JointVector q = Random(rng, 4, 2), dq = Random(rng, 4, 2), ddq = Random(rng, 4, 2);
  regressor.Compute(q, dq, ddq, &Y);
  JointVector tau;
  InverseDynamics(model, ws, q, dq, ddq, &tau);
  EXPECT_LT((Y * pi - Eigen::VectorXd(tau)).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(BaseParameters, TheFourDofWamHas26WithViscousAnd30WithCoulomb) {
  for (const char* file : {"wam/leader.yaml", "wam/follower.yaml"}) {
    const RobotModel model = Arm(file);
    Regressor viscous(model, {});
    EXPECT_EQ(viscous.cols(), 44);
    EXPECT_EQ(ComputeBaseParameters(viscous).count(), 26) << file;
    Regressor coulomb(model, ParseRegressorOptions("viscous,coulomb"));
    EXPECT_EQ(coulomb.cols(), 48);
    EXPECT_EQ(ComputeBaseParameters(coulomb).count(), 30) << file;
  }
}

TEST(BaseParameters, BaseRegressorReproducesTheFullOne) {
  std::mt19937 rng(4);
  const RobotModel model = Arm("wam/leader.yaml");
  Regressor regressor(model, ParseRegressorOptions("coulomb,offset,armature"));
  const BaseParameters base = ComputeBaseParameters(regressor);
  ASSERT_EQ(static_cast<int>(base.names.size()), base.count());
  DynamicsWorkspace ws(model);
  RegressorMatrix Y(4, regressor.cols());
  for (int s = 0; s < 50; ++s) {
    const Eigen::VectorXd pi = RandomParameters(rng, regressor.cols());
    const JointVector q = Random(rng, 4, 3), dq = Random(rng, 4, 2), ddq = Random(rng, 4, 5);
    regressor.Compute(q, dq, ddq, &Y);
    const Eigen::VectorXd pi_b = base.Project(pi);
    // Y pi = Y_b pi_b at states the base parameters were not computed from...
    EXPECT_LT((Y * pi - base.Select(Y) * pi_b).cwiseAbs().maxCoeff(), 1e-9);
    // ...and the equivalent standard vector gives the same torques through RNEA.
    JointVector tau;
    InverseDynamics(model, regressor.FromStandard(base.EquivalentStandard(pi_b)), ws, q, dq, ddq, &tau);
    EXPECT_LT((Y * pi - Eigen::VectorXd(tau)).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(BaseParameters, NamesShowTheRegrouping) {
  const RobotModel model = Arm("wam/leader.yaml");
  Regressor regressor(model, {});
  const BaseParameters base = ComputeBaseParameters(regressor);
  // Link 1 only rotates about its z axis: L1zz is identifiable only as part of a combination
  // and the rest of link 1's inertia (L1xx, m1, ...) has no effect at all.
  int with_l1zz = 0;
  for (const auto& n : base.names) with_l1zz += n.find("L1zz") != std::string::npos;
  EXPECT_EQ(with_l1zz, 1);
  for (const auto& n : base.names) EXPECT_EQ(n.find("m1"), std::string::npos) << n;
}

}  // namespace
}  // namespace s4c

// The transparency experiments: scenario files, and the hard-contact findings
// that must hold (4c-DC transmits the operator's torque; force feedback doubles Z11).

#include <s4c/scenarios/config.h>
#include <s4c/scenarios/experiments.h>
#include <s4c/scenarios/scenario_fields.h>
#include <s4c/scenarios/settings.h>
#include "tests/support/error_message.h"
#include "tests/support/scenario_files.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

namespace s4c::scenarios {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

using testing::ScenarioFile;

TEST(ScenarioFiles, ShippedFilesLoad) {
  const ExperimentConfig fm = LoadExperiment(ScenarioFile("free_motion.yaml"));
  EXPECT_EQ(fm.kind, ExperimentKind::kFreeMotion);
  EXPECT_EQ(fm.magnitudes(), 2);
  EXPECT_EQ(fm.trials, 3);
  EXPECT_EQ(fm.controllers.size(), 6u);
  const ExperimentConfig hc = LoadExperiment(ScenarioFile("hard_contact.yaml"));
  EXPECT_EQ(hc.kind, ExperimentKind::kHardContact);
  EXPECT_EQ(hc.weights.size(), 2u);
  // A variant takes what it does not set from its base.
  const ExperimentConfig cf = LoadExperiment(ScenarioFile("free_motion_cf0.3.yaml"));
  EXPECT_EQ(cf.bilateral.leader.force_gain, 0.3);
  EXPECT_EQ(cf.bilateral.follower.force_gain, 0.3);
  EXPECT_EQ(cf.amplitudes.size(), fm.amplitudes.size());
  EXPECT_EQ(cf.duration, fm.duration);
  // ... down to single keys of a block: the base's estimator settings stay.
  EXPECT_EQ(fm.bilateral.leader.force_gain, 0.5);
  EXPECT_EQ(cf.bilateral.leader.estimator.acceleration_scale, fm.bilateral.leader.estimator.acceleration_scale);
  EXPECT_EQ(cf.bilateral.follower.estimator.output_low_pass, 180.0);
  const ExperimentConfig mo = LoadExperiment(ScenarioFile("free_motion_momentum_observer.yaml"));
  EXPECT_EQ(mo.bilateral.leader.estimator.kind, EstimatorKind::kMomentumObserver);
  EXPECT_EQ(mo.bilateral.follower.estimator.kind, EstimatorKind::kMomentumObserver);
  EXPECT_EQ(mo.bilateral.follower.estimator.acceleration_scale, 0.25);
  EXPECT_EQ(mo.bilateral.leader.force_gain, 0.5);
}

// The group's protocols as their code runs them: zero phase at 0.3 Hz from upright, two periods;
// weights in pounds mounted from the start.
TEST(ScenarioFiles, GroupProtocols) {
  const ExperimentConfig fm = LoadExperiment(ScenarioFile("free_motion_group.yaml"));
  EXPECT_EQ(fm.protocol, Protocol::kGroup);
  EXPECT_EQ(fm.start, JointVector::Zero(4));
  EXPECT_NEAR(fm.duration, 2 / 0.3, 1e-3);
  EXPECT_EQ(fm.amplitudes[0], (JointVector(4) << 0, 9, 0, 3).finished());
  EXPECT_EQ(fm.phase_per_trial, 0.0);
  EXPECT_EQ(fm.phase_per_joint, 0.0);
  EXPECT_EQ(fm.trials, 3);
  EXPECT_EQ(ImplementationOf(fm), Implementation::kPaper);
  const ExperimentConfig hc = LoadExperiment(ScenarioFile("hard_contact_group.yaml"));
  EXPECT_EQ(hc.protocol, Protocol::kGroup);
  EXPECT_EQ(hc.weight_unit, MassUnit::kPound);
  EXPECT_NEAR(hc.WeightKg(0), 3 * 0.45359237, 1e-12);
  EXPECT_EQ(hc.load_time, 0.0);
  EXPECT_EQ(LoadExperiment(ScenarioFile("hard_contact.yaml")).protocol, Protocol::kProject);
}

// `implementation: group` switches its settings; a key stated beside it, or in one side's block,
// overrides the implementation's choice for that key only.
TEST(ScenarioFiles, ImplementationSwitchesAndStatedKeysOverride) {
  const fs::path dir = fs::temp_directory_path() / ("s4c_impl_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "v.yaml") << "base: " << ScenarioFile("free_motion_group.yaml") << "\nname: v\n"
                                << "controller:\n  implementation: group\n  feedforward_at: other\n"
                                << "  follower: {estimator: {output_low_pass: 90}}\n";
  const ExperimentConfig e = LoadExperiment((dir / "v.yaml").string());
  for (const ArmSideConfig* side : {&e.bilateral.leader, &e.bilateral.follower}) {
    EXPECT_EQ(side->implementation, Implementation::kGroup);
    EXPECT_EQ(side->feedforward_at, FeedForwardAt::kOtherArm);  // stated
    EXPECT_EQ(side->estimate_from, EstimateFrom::kLastOutput);
    EXPECT_EQ(side->gravity, GravityFrom::kArmModel);
    EXPECT_EQ(side->gains.kd, GroupLoggedKd());
  }
  EXPECT_EQ(e.bilateral.leader.estimator.output_low_pass, 0.0);
  EXPECT_EQ(e.bilateral.follower.estimator.output_low_pass, 90.0);
  std::ofstream(dir / "w.yaml") << "base: " << ScenarioFile("free_motion_group.yaml") << "\nname: w\n"
                                << "controller: {implementation: grop}\n";
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { LoadExperiment((dir / "w.yaml").string()); }),
              ::testing::AllOf(HasSubstr("implementation"), HasSubstr("grop")));
  fs::remove_all(dir);
}

TEST(ScenarioFiles, BaseFileErrorsNameTheirFile) {
  const fs::path dir = fs::temp_directory_path() / ("s4c_base_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "variant.yaml") << "base: missing.yaml\ncontroller: {force_gain: 0.2}\n";
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { LoadExperiment((dir / "variant.yaml").string()); }),
              HasSubstr("missing.yaml: cannot read"));
  std::ofstream(dir / "base.yaml") << "name: b\nkind: free_motion\nduration: -1\nstart: [0, 0, 0, 0]\n"
                                      "free_motion: {amplitudes: [[1, 1, 1, 1]], frequencies: [1, 1, 1, 1]}\n";
  std::ofstream(dir / "variant.yaml") << "base: base.yaml\nduration: x\n";
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { LoadExperiment((dir / "variant.yaml").string()); }),
              ::testing::AllOf(HasSubstr("variant.yaml"), HasSubstr("duration")));
  // A bad value the variant inherits names the base file and its line.
  std::ofstream(dir / "variant.yaml") << "base: base.yaml\nname: v\n";
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { LoadExperiment((dir / "variant.yaml").string()); }),
              HasSubstr((dir / "base.yaml").string() + ":3: duration: expected > 0 and <= 86400 s (24 h), found -1"));
  fs::remove_all(dir);
}

TEST(ScenarioFiles, AMisspelledKeyInAVariantIsRefusedNotIgnored) {
  // The base sets Cf = 0.5; a variant's `force_gian: 0.3` used to run silently at 0.5.
  const fs::path dir = fs::temp_directory_path() / ("s4c_typo_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string variant = (dir / "free_motion_cf0.3.yaml").string();
  std::ofstream(variant) << "base: " << ScenarioFile("free_motion.yaml") << "\nname: typo\ncontroller:\n  force_gian: 0.3\n";
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { LoadExperiment(variant); }),
              HasSubstr(variant + ":4: controller.force_gian: unknown key; allowed: implementation, force_gain, "
                                  "assist_gain, gains, feedforward_at, estimate_from, gravity, estimator, link_policy, passivity, "
                                  "leader, follower; did you mean force_gain?"));
  fs::remove_all(dir);
}

TEST(ScenarioFiles, LeaderAndFollowerOverridesReachTheirSidesOnly) {
  const fs::path dir = fs::temp_directory_path() / ("s4c_sides_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string variant = (dir / "sides.yaml").string();
  std::ofstream(variant) << "base: " << ScenarioFile("hard_contact.yaml") << "\nname: sides\n"
                         << "controller:\n  leader: {force_gain: 0.4}\n"
                         << "  follower: {gains: {kp: [750, 900, 400, 200]}, estimator: {output_low_pass: 90}}\n"
                         << "link: {delay_cycles: 2}\n";
  const ExperimentConfig c = LoadExperiment(variant);
  const BilateralConfig b = MakeBilateralConfig(c, "4c-GC");
  EXPECT_EQ(b.controller, "4c-GC");
  EXPECT_EQ(b.leader.force_gain, 0.4);
  EXPECT_EQ(b.follower.force_gain, 0.5);  // the base's shared value
  EXPECT_EQ(b.leader.gains.kp(1), 1000.0);
  EXPECT_EQ(b.follower.gains.kp(1), 900.0);
  EXPECT_EQ(b.follower.gains.kd(1), 8.0);  // kd stays Table II's
  EXPECT_EQ(b.leader.estimator.output_low_pass, 180.0);
  EXPECT_EQ(b.follower.estimator.output_low_pass, 90.0);
  EXPECT_EQ(b.follower.estimator.acceleration_scale, 0.25);
  EXPECT_EQ(b.link.delay_cycles, 2);
  EXPECT_EQ(b.link.loss, 0.0);
  // ... and on into the arm sides the bilateral system runs.
  sim::SceneConfig scene = LoadScene(ModelPath(c.scene));
  for (auto& arm : scene.arms) arm.q_initial = c.start;
  sim::World world(scene);
  const Bilateral system(world, b);
  const auto& leader = dynamic_cast<const ArmSide&>(system.leader());
  const auto& follower = dynamic_cast<const ArmSide&>(system.follower());
  EXPECT_EQ(leader.config().force_gain, 0.4);
  EXPECT_EQ(follower.config().force_gain, 0.5);
  EXPECT_EQ(follower.config().gains.kp(1), 900.0);
  EXPECT_EQ(leader.config().architecture, Architecture::k4cGC);
  // A bad override names its own key path.
  std::ofstream(variant) << "base: " << ScenarioFile("hard_contact.yaml") << "\nname: sides\n"
                         << "controller:\n  follower:\n    force_gain: 1.2\n";
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { LoadExperiment(variant); }),
              HasSubstr(variant + ":5: controller.follower.force_gain: expected Cf in 0..1, found 1.2"));
  fs::remove_all(dir);
}

std::string Mutated(const std::string& from, const std::string& to) {
  return testing::MutatedScenario("hard_contact.yaml", from, to);
}

TEST(ScenarioFiles, BadValuesAreRefusedWithFileAndField) {
  const std::string unknown = Mutated("controllers: [2c-GC,", "controllers: [2c-XY,");
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { LoadExperiment(unknown); }),
              ::testing::AllOf(HasSubstr(unknown), HasSubstr("2c-XY")));
  const std::string heavy = Mutated("weights: [0.5, 1.0]", "weights: [0.5, 5.0]");
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { LoadExperiment(heavy); }),
              ::testing::AllOf(HasSubstr("hard_contact.weights"), HasSubstr("payload")));
  const std::string negative = Mutated("weights: [0.5, 1.0]", "weights: [-0.5, 1.0]");
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { LoadExperiment(negative); }), HasSubstr("weights"));
  const std::string missing = Mutated("duration: 6.0", "");
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { LoadExperiment(missing); }), HasSubstr("duration: missing"));
  const std::string cf = Mutated("force_gain: 0.5", "force_gain: 1.5");
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { LoadExperiment(cf); }), HasSubstr("force_gain"));
  const std::string short_gain = Mutated("force_gain: 0.5", "force_gain: 0.5\n  gains: {kp: [750, 1000, 400]}");
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { LoadExperiment(short_gain); }),
              ::testing::AllOf(HasSubstr(short_gain), HasSubstr("controller.gains.kp"), HasSubstr("expected 4 values, found 3")));
  const std::string negative_gain = Mutated("force_gain: 0.5", "force_gain: 0.5\n  gains: {kd: [8.3, 8, -3.3, 0.8]}");
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { LoadExperiment(negative_gain); }),
              ::testing::AllOf(HasSubstr("gains.kd"), HasSubstr("J3"), HasSubstr(">= 0")));
  const std::string typo = Mutated("force_gain: 0.5", "force_gain: 0.5\n  gains: {kpp: [1, 1, 1, 1]}");
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { LoadExperiment(typo); }),
              ::testing::AllOf(HasSubstr(typo), HasSubstr("controller.gains.kpp: unknown key"),
                               HasSubstr("allowed: kp, ki, kd, integrator_limit, output_limit"),
                               HasSubstr("did you mean kp?")));
  const std::string stiff = Mutated("force_gain: 0.5", "force_gain: 0.5\n  gains: {kp: [750, 2000, 400, 200]}");
  EXPECT_EQ(LoadExperiment(stiff).bilateral.leader.gains.kp(1), 2000.0);
  EXPECT_EQ(LoadExperiment(stiff).bilateral.follower.gains.kp(1), 2000.0);
  fs::remove(unknown);
}

// One short hard-contact trial per controller, 1 kg on the leader.
class HardContact : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    config_ = LoadExperiment(ScenarioFile("hard_contact.yaml"));
    config_.duration = 4.0;
    for (const char* c : {"2c-GC", "4c-GC", "4c-DC", "2c-GC-FF"}) metrics_[c] = Score(config_, RunTrial(config_, c, 1, 0));
  }
  static ExperimentConfig config_;
  static std::map<std::string, TrialMetrics> metrics_;
};
ExperimentConfig HardContact::config_;
std::map<std::string, TrialMetrics> HardContact::metrics_;

TEST_F(HardContact, FollowerPressesTheScaleAndNothingFaults) {
  for (const auto& [name, m] : metrics_) {
    EXPECT_EQ(m.faults, 0) << name;
    // 1 kg on the leader's tool, about 0.53 m from J2, comes out at the follower's flange
    // 0.53 m from its J2: the scale reads close to the weight, 9.8 N.
    EXPECT_GT(m.scale_mean_newton, 6.0) << name;
  }
}

TEST_F(HardContact, FourChannelDcTransmitsTheOperatorsTorque) {
  // Steady hard contact: tau_h_hat = tau_e_hat for a transparent system (headline joints).
  const TrialMetrics& m = metrics_["4c-DC"];
  EXPECT_LT(m.force_tracking_nrmse(1), 3.0);
  // J4: the light leader's stiction (0.726 N m, teleop_plant.yaml) holds part of the operator's
  // torque while the arm is still, and the estimate (viscous friction only) cannot see it.
  // MuJoCo's soft friction constraint delivered only part of that stiction at rest (measured
  // 4.15 % here); the plant's hard law gives 7.7 %.
  EXPECT_LT(m.force_tracking_nrmse(3), 9.0);
}

TEST_F(HardContact, ForceFeedbackDoublesTheTransmittableImpedance) {
  // Z11 = Cp / (1 - Cf) in hard contact: Cf = 0.5 doubles the two-channel Z11 (J2, kp 1000).
  const double two = metrics_["2c-GC"].z11(1), four = metrics_["4c-GC"].z11(1);
  EXPECT_NEAR(two, 1000.0, 150.0);
  EXPECT_NEAR(four / two, 2.0, 0.2);
  EXPECT_GT(metrics_["4c-DC"].z11(1), 1.7 * two);
  // Force feedforward degrades it (the paper's finding).
  EXPECT_LT(metrics_["2c-GC-FF"].z11(1), two);
}

}  // namespace
}  // namespace s4c::scenarios

#include <s4c/scenarios/evaluation.h>

namespace s4c::scenarios {
namespace {

// The paper: Cf = 0.5 passive, Cf = 1 unstable; raw accelerations (alpha = 1) unstable. The
// sim agrees on Cf but not on alpha: since its dry friction is the plant's hard law (sim/
// world.cc), 4c-DC in hard contact is stable and passive at alpha = 1 (min energy -2.6e-6 J at
// magnitude 0, -5.1e-6 J at 1; with MuJoCo's soft friction it was unstable from 0.8). The
// paper's cause, the noise of the differenced acceleration, is not reproduced by the sim's
// sensing; docs/teleoperation.md says so. This asserts what the sim does.
TEST(Sweeps, StabilityAndPassivityLimitsOnHardContact) {
  ExperimentConfig e = LoadExperiment(ScenarioFile("hard_contact.yaml"));
  const auto cf = RunSweep(e, "4c-DC", "cf", {0.5, 1.0}, 1);
  EXPECT_TRUE(cf[0].metrics.stable());
  EXPECT_GT(cf[0].metrics.min_energy, -0.05);
  EXPECT_FALSE(cf[1].metrics.stable());
  const auto alpha = RunSweep(e, "4c-DC", "alpha", {0.25, 1.0}, 1);
  EXPECT_TRUE(alpha[0].metrics.stable());
  EXPECT_TRUE(alpha[1].metrics.stable());
  EXPECT_THROW(RunSweep(e, "4c-DC", "kp", {1.0}, 0), ConfigError);
}

}  // namespace
}  // namespace s4c::scenarios

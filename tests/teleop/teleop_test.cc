// External-torque estimation, the link, the supervisor and the bilateral arm sides.

#include <s4c/controller/teleop/passivity.h>
#include <s4c/scenarios/bilateral.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/hold_run.h>
#include "tests/support/alloc_guard.h"
#include "tests/support/error_message.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace s4c {
namespace {

using ::testing::HasSubstr;

std::string ModelFile(const std::string& rel) { return std::string(S4C_MODELS_DIR) + "/" + rel; }

sim::SceneConfig Scene(bool ideal) {
  sim::SceneConfig s = scenarios::LoadScene(ModelFile("scenes/teleop.yaml"));
  if (ideal)
    for (auto& a : s.arms) a.plant = ArmPlant::Ideal(4);
  return s;
}

// --- estimation ---------------------------------------------------------------------------

// The follower holds a pose while a known force pushes one of its links; at rest the estimate
// must equal minus J^T F of that force (the arm pushes back on its surroundings).
void ExpectEstimateMatchesForce(EstimatorKind kind, const std::string& link, const Eigen::Vector3d& p_L) {
  sim::SceneConfig scene = Scene(true);
  scene.arms[1].q_initial << 0.3, 0.6, -0.2, 1.4;
  sim::World world(scene);
  sim::SimArm& arm = world.arm("follower");
  const RobotModel& model = arm.model();
  const DynamicParameters params = DynamicParameters::Nominal(model);  // the ideal plant's truth
  EstimatorConfig config;
  config.kind = kind;
  ExternalTorqueEstimator estimator(model, params, config, world.control_period());
  JointHoldController hold(model, PidGains::PaperTableII(), scene.arms[1].q_initial, world.control_period());
  JointHoldController hold_leader(world.arm("leader").model(), PidGains::PaperTableII(), scene.arms[0].q_initial,
                                  world.control_period());
  const Eigen::Vector3d F(15.0, -10.0, -20.0);
  world.SetPointForce(0, "follower", link, p_L, F);
  // The estimator watches the follower: each cycle it sees the state its controller saw.
  struct Watch final : LoopHooks {
    ExternalTorqueEstimator& estimator;
    explicit Watch(ExternalTorqueEstimator& e) : estimator(e) {}
    void AfterUpdate(const RunLoop& loop) override {
      const ArmState& s = loop.state(1);
      estimator.Update(s.q, s.dq, s.tau_cmd);
    }
  } watch(estimator);
  sim::LockstepClock clock(world);
  RunLoop loop({{"leader", &world.arm("leader"), &hold_leader}, {"follower", &arm, &hold}}, clock);
  loop.Run(2500, &watch);
  DynamicsWorkspace ws(model);
  ForwardKinematics(model, ws, arm.TrueQ());
  Jacobian J;
  PointJacobian(model, ws, model.LinkIndex(link), p_L, &J);
  const JointVector expected = -(J.topRows<3>().transpose() * F);
  EXPECT_LT((estimator.tau_ext() - expected).cwiseAbs().maxCoeff(), 0.05 + 0.01 * expected.cwiseAbs().maxCoeff())
      << link << "\nestimate " << estimator.tau_ext().transpose() << "\nexpected " << expected.transpose();
  EXPECT_GT(expected.cwiseAbs().maxCoeff(), 2.0);
}

TEST(ExternalTorque, ContactOnTheForearmShowsUp) {
  ExpectEstimateMatchesForce(EstimatorKind::kInverseDynamics, "wam_link4", Eigen::Vector3d(0, 0, 0.2));
}

TEST(ExternalTorque, ContactOnTheUpperArmShowsUp) {
  ExpectEstimateMatchesForce(EstimatorKind::kInverseDynamics, "wam_link3", Eigen::Vector3d(-0.045, 0.3, 0));
}

TEST(ExternalTorque, MomentumObserverAgreesWithoutAcceleration) {
  ExpectEstimateMatchesForce(EstimatorKind::kMomentumObserver, "wam_link4", Eigen::Vector3d(0, 0, 0.2));
  ExpectEstimateMatchesForce(EstimatorKind::kMomentumObserver, "wam_link3", Eigen::Vector3d(-0.045, 0.3, 0));
}

// The momentum observer forms the model torque from its own M(q) and bias, for a feed-forward at
// the arm's own state; it must equal the inverse dynamics at (q, dq, alpha ddq_hat).
TEST(ExternalTorque, MomentumObserverModelTorqueIsTheInverseDynamics) {
  sim::World world(Scene(false));
  const RobotModel& model = world.arm("follower").model();
  DynamicParameters params = DynamicParameters::Nominal(model);
  params.coulomb = JointVector::Constant(4, 0.7);
  params.armature = JointVector::Constant(4, 0.1);
  EstimatorConfig id_config, mo_config;
  mo_config.kind = EstimatorKind::kMomentumObserver;
  ExternalTorqueEstimator id(model, params, id_config, 0.002), mo(model, params, mo_config, 0.002);
  DynamicsWorkspace ws(model);
  JointVector q(4), dq(4), tau(4), expected(4);
  for (int k = 0; k < 200; ++k) {
    const double t = 0.002 * k;
    for (int j = 0; j < 4; ++j) {
      q(j) = 0.4 * std::sin(2.0 * t + j) + (j == 3 ? 1.5 : 0.0);
      dq(j) = 0.8 * std::cos(2.0 * t + j);
      tau(j) = 3.0 * std::sin(t + j);
    }
    ASSERT_EQ(id.Update(q, dq, tau), Status::kOk);
    ASSERT_EQ(mo.Update(q, dq, tau), Status::kOk);
  }
  ASSERT_EQ(InverseDynamics(model, params, ws, q, dq, JointVector(id_config.acceleration_scale * mo.ddq()), &expected), Status::kOk);
  EXPECT_LT((mo.model_torque() - expected).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((mo.model_torque() - id.model_torque()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ExternalTorque, BadConfigurationIsRefused) {
  EstimatorConfig c;
  c.acceleration_scale = 1.5;
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { c.Validate(); }), HasSubstr("acceleration_scale"));
}

// --- link ---------------------------------------------------------------------------------

Message At(std::uint64_t seq) {
  Message m;
  m.sequence = seq;
  m.q.setConstant(4, static_cast<double>(seq));
  return m;
}

TEST(Link, DelaysByTheConfiguredCyclesAndDeliversTheNewest) {
  LinkConfig c;
  c.delay_cycles = 3;
  InProcessChannel ch(c);
  Message got;
  for (std::uint64_t t = 1; t <= 10; ++t) {
    ch.Send(At(t), t);
    if (t < 4) {
      EXPECT_FALSE(ch.Receive(t, &got));
    } else {
      ASSERT_TRUE(ch.Receive(t, &got));
      EXPECT_EQ(got.sequence, t - 3);
    }
  }
  EXPECT_FALSE(ch.Receive(10, &got));  // nothing new in the same cycle
}

TEST(Link, LosesTheConfiguredFractionReproducibly) {
  LinkConfig c;
  c.loss = 0.2;
  c.seed = 3;
  InProcessChannel a(c), b(c);
  for (std::uint64_t t = 1; t <= 5000; ++t) {
    a.Send(At(t), t);
    b.Send(At(t), t);
  }
  EXPECT_NEAR(a.lost() / 5000.0, 0.2, 0.03);
  EXPECT_EQ(a.lost(), b.lost());
  c.loss = 1.0;
  EXPECT_THROW(c.Validate(), ConfigError);
}

TEST(Link, JitterNeverDeliversAnOlderMessage) {
  LinkConfig c;
  c.delay_cycles = 1;
  c.jitter_cycles = 4;
  InProcessChannel ch(c);
  Message got;
  std::uint64_t last = 0;
  for (std::uint64_t t = 1; t <= 2000; ++t) {
    ch.Send(At(t), t);
    if (ch.Receive(t, &got)) {
      EXPECT_GT(got.sequence, last);
      EXPECT_LE(got.sequence + 1, t);
      last = got.sequence;
    }
  }
  EXPECT_GT(last, 1990u);
}

// --- supervisor ---------------------------------------------------------------------------

TEST(Supervisor, FaultsOnNanAndLimitsAndSaturates) {
  SupervisorConfig c;
  c.torque_limit = JointVector::Constant(2, 10.0);
  c.lower = JointVector::Constant(2, -1.0);
  c.upper = JointVector::Constant(2, 1.0);
  c.velocity_limit = JointVector::Constant(2, 2.0);
  SafetySupervisor s(c, 2);
  ArmState st = ArmState::Zero(2);
  EXPECT_EQ(s.CheckState(st), Status::kOk);
  JointVector tau(2);
  tau << 25.0, -3.0;
  EXPECT_EQ(s.CheckTorque(&tau), Status::kLimit);
  EXPECT_EQ(tau(0), 10.0);
  st.dq(1) = 3.0;
  EXPECT_EQ(s.CheckState(st), Status::kFault);
  EXPECT_EQ(s.fault(), Fault::kVelocityLimit);
  EXPECT_EQ(s.fault_joint(), 1);
  EXPECT_EQ(s.CheckTorque(&tau), Status::kFault);
  EXPECT_EQ(tau.cwiseAbs().maxCoeff(), 0.0);  // latched: nothing commanded
  s.Reset();
  st.dq(1) = 0.0;
  st.q(0) = std::nan("");
  EXPECT_EQ(s.CheckState(st), Status::kFault);
  EXPECT_EQ(s.fault(), Fault::kNonFiniteInput);
  s.Reset();
  st.q(0) = 0.0;
  st.status = Status::kFault;  // the backend holds the arm
  EXPECT_EQ(s.CheckState(st), Status::kFault);
  EXPECT_EQ(s.fault(), Fault::kArmFault);
  c.torque_limit(1) = -1;
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { c.Validate(2); }), HasSubstr("torque_limit[1]"));
}

TEST(Supervisor, SaysWhichJointsItClampedThisCycle) {
  SupervisorConfig c;
  c.torque_limit = JointVector::Constant(3, 10.0);
  c.lower = JointVector::Constant(3, -1.0);
  c.upper = JointVector::Constant(3, 1.0);
  c.velocity_limit = JointVector::Constant(3, 2.0);
  SafetySupervisor s(c, 3);
  const ArmState st = ArmState::Zero(3);
  JointVector tau(3), flags;
  EXPECT_EQ(s.CheckState(st), Status::kOk);
  tau << 25.0, -3.0, -10.5;
  EXPECT_EQ(s.CheckTorque(&tau), Status::kLimit);
  EXPECT_EQ(s.saturated(), 0b101u);
  SaturationFlags(s.saturated(), 3, &flags);
  EXPECT_EQ(flags, (JointVector(3) << 1.0, 0.0, 1.0).finished());
  EXPECT_EQ(s.CheckState(st), Status::kOk);
  EXPECT_EQ(s.saturated(), 0u) << "a new cycle clears the flags";
  tau << 10.0, -9.0, 0.0;  // at the limit is not beyond it
  EXPECT_EQ(s.CheckTorque(&tau), Status::kOk);
  EXPECT_EQ(s.saturated(), 0u);
  tau << 25.0, 0.0, std::nan("");
  EXPECT_EQ(s.CheckTorque(&tau), Status::kFault);
  EXPECT_EQ(s.saturated(), 0u) << "a faulted cycle commands nothing, so nothing is saturated";
}

// --- architectures and the bilateral system ------------------------------------------------

TEST(Architecture, NamesRoundTripAndUnknownNamesAreListed) {
  for (const char* n : {"2c-GC", "2c-DC", "4c-GC", "4c-DC", "2c-GC-FF", "2c-GC-LFB"})
    EXPECT_STREQ(ToString(ParseArchitecture(n)), n);
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([] { ParseArchitecture("4c-XX"); }),
              ::testing::AllOf(HasSubstr("4c-XX"), HasSubstr("2c-GC-LFB")));
  ArmSideConfig c;
  c.gains.kp.resize(3);
  c.supervisor.torque_limit = JointVector::Ones(4);
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { c.Validate(4); }), HasSubstr("kp"));
  c = ArmSideConfig{};
  c.gains.kd(2) = -1;
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { c.Validate(4); }), HasSubstr("kd[2]"));
}

TEST(Bilateral, FollowerTracksTheLeaderPushedByAKnownTorque) {
  sim::World world(Scene(false));
  scenarios::BilateralConfig config;
  scenarios::Bilateral system(world, config);
  JointVector human = JointVector::Zero(4);
  double max_error = 0, max_q = 0;
  for (int c = 0; c < 1500; ++c) {
    human(0) = 8.0 * std::sin(2 * M_PI * 0.5 * c * 0.002);  // the "operator" swings the leader about J1
    world.arm("leader").SetExternalJointTorque(human);
    max_q = std::max(max_q, std::fabs(world.arm("leader").TrueQ()(0)));
    ASSERT_NE(system.Cycle(), Status::kFault) << "cycle " << c << ": " << system.loop().DescribeFirstFault();
    if (c > 250) max_error = std::max(max_error, std::fabs(world.arm("leader").TrueQ()(0) - world.arm("follower").TrueQ()(0)));
  }
  EXPECT_GT(max_q, 0.1) << "the leader should have moved";
  EXPECT_LT(max_error, 0.05);
  EXPECT_TRUE(dynamic_cast<const ArmSide&>(system.leader()).linked());
  EXPECT_TRUE(dynamic_cast<const ArmSide&>(system.follower()).linked());
}

TEST(Bilateral, SilenceUnlinksAndHolds) {
  sim::World world(Scene(false));
  scenarios::BilateralConfig config;
  config.link.loss = 0.999999;  // almost nothing arrives
  scenarios::Bilateral system(world, config);
  Status last = Status::kOk;
  for (int c = 0; c < 500; ++c) last = system.Cycle();
  EXPECT_EQ(last, Status::kLinkLost);
  EXPECT_FALSE(dynamic_cast<const ArmSide&>(system.leader()).linked());
  // Holding: the arms stay at home.
  EXPECT_LT((world.arm("leader").TrueQ() - Scene(false).arms[0].q_initial).cwiseAbs().maxCoeff(), 5e-3);
}

TEST(Bilateral, FullCycleOfEveryArchitectureAllocatesNothing) {
  if (!testing::kAllocationCounting) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  for (const char* name : {"2c-GC", "2c-DC", "4c-GC", "4c-DC", "2c-GC-FF", "2c-GC-LFB"}) {
    sim::World world(Scene(false));
    scenarios::BilateralConfig config;
    config.controller = name;
    config.link.jitter_cycles = 2;
    config.link.loss = 0.05;
    scenarios::Bilateral system(world, config);
    for (int c = 0; c < 20; ++c) system.Cycle();
    testing::NoAllocScope guard;
    for (int c = 0; c < 200; ++c) system.Cycle();
    EXPECT_EQ(guard.allocations(), 0) << name;
  }
}

// The other estimator and the feed-forward at the arm's own state take other branches.
TEST(Bilateral, MomentumObserverAndOwnStateFeedForwardAllocateNothing) {
  if (!testing::kAllocationCounting) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  for (const EstimatorKind kind : {EstimatorKind::kInverseDynamics, EstimatorKind::kMomentumObserver}) {
    sim::World world(Scene(false));
    scenarios::BilateralConfig config;
    config.controller = "4c-DC";
    for (ArmSideConfig* side : {&config.leader, &config.follower}) {
      side->estimator.kind = kind;
      side->feedforward_at = FeedForwardAt::kOwnArm;
    }
    scenarios::Bilateral system(world, config);
    for (int c = 0; c < 20; ++c) system.Cycle();
    testing::NoAllocScope guard;
    for (int c = 0; c < 200; ++c) system.Cycle();
    EXPECT_EQ(guard.allocations(), 0) << static_cast<int>(kind);
  }
}

// --- the group's implementation, switch by switch -------------------------------------------

TEST(Implementation, GroupSwitchesEverySettingTogetherAndPaperRestoresThem) {
  ArmSideConfig c;
  c.ApplyImplementation(Implementation::kGroup);
  EXPECT_EQ(c.feedforward_at, FeedForwardAt::kOwnArm);
  EXPECT_EQ(c.estimate_from, EstimateFrom::kLastOutput);
  EXPECT_EQ(c.gravity, GravityFrom::kArmModel);
  EXPECT_EQ(c.estimator.output_low_pass, 0.0);
  EXPECT_EQ(c.gains.kd, GroupLoggedKd());
  EXPECT_DOUBLE_EQ(c.gains.kd(0), 10.0);
  EXPECT_EQ(c.gains.kp, PidGains::PaperTableII().kp);  // only kd differs in their log
  c.ApplyImplementation(Implementation::kPaper);
  const ArmSideConfig d;
  EXPECT_EQ(c.feedforward_at, d.feedforward_at);
  EXPECT_EQ(c.estimate_from, d.estimate_from);
  EXPECT_EQ(c.gravity, d.gravity);
  EXPECT_EQ(c.estimator.output_low_pass, d.estimator.output_low_pass);
  EXPECT_EQ(c.gains.kd, d.gains.kd);
}

// One arm side driven by hand-made states and messages, so that each switch shows alone. The
// identified parameters are the URDF's plus a 2 N m offset on J2: the identified gravity then
// differs from the arm model's by exactly that.
class OneSide : public ::testing::Test {
 protected:
  OneSide() : world_(Scene(false)), model_(world_.arm("leader").model()), params_(DynamicParameters::Nominal(model_)) {
    params_.offset.setZero(4);
    params_.offset(1) = 2.0;
    q_.resize(4);
    q_ << 0.1, 0.7, -0.2, 1.3;
  }
  ArmSideConfig Config(Implementation impl, Architecture a) const {
    ArmSideConfig c;
    c.ApplyImplementation(impl);
    c.architecture = a;
    c.supervisor.torque_limit = JointVector::Constant(4, 100.0);
    c.supervisor.velocity_limit = JointVector::Constant(4, 10.0);
    c.supervisor.lower = JointVector::Constant(4, -3.0);
    c.supervisor.upper = JointVector::Constant(4, 3.0);
    return c;
  }
  ArmState State(const JointVector& tau_cmd, double t) const {
    ArmState s = ArmState::Zero(4);
    s.q = q_;
    s.tau_cmd = tau_cmd;
    s.t = t;
    return s;
  }
  // The other arm at the same position (no PID error) but moving: only where the feed-forward
  // is evaluated tells the laws apart.
  Message Other() const {
    Message m;
    m.q = q_;
    m.dq = JointVector::Constant(4, 0.8);
    m.ddq = JointVector::Constant(4, 3.0);
    m.tau_ext.setZero(4);
    return m;
  }
  JointVector ArmGravity() {
    DynamicsWorkspace ws(model_);
    JointVector g;
    GravityTorque(model_, ws, q_, &g);
    return g;
  }
  sim::World world_;
  const RobotModel& model_;
  DynamicParameters params_;
  JointVector q_;
};

TEST_F(OneSide, GroupGravityIsTheArmModelsAndItsFeedForwardIsAtTheOwnState) {
  const JointVector g = ArmGravity(), v = JointVector::Zero(4);
  const Message other = Other();
  for (const Architecture a : {Architecture::k2cGC, Architecture::k2cDC}) {
    ArmSide side(model_, params_, Config(Implementation::kGroup, a), 0.002);
    side.Reset(State(v, 0));
    JointVector tau;
    Message out;
    ASSERT_NE(side.Update(State(v, 0), &other, &tau, &out), Status::kFault);
    // At rest the own-state model is the identified gravity: ff - g_identified is zero, and what
    // remains is the URDF's gravity, not the identified one (which is 2 N m off at J2).
    EXPECT_LT((tau - g).cwiseAbs().maxCoeff(), 1e-9) << ToString(a) << "\n" << tau.transpose() << "\n" << g.transpose();
  }
  // The paper's text: 2c-GC holds with the identified gravity, 2c-DC evaluates the model at the
  // other arm's (moving) state.
  ArmSide gc(model_, params_, Config(Implementation::kPaper, Architecture::k2cGC), 0.002);
  ArmSide dc(model_, params_, Config(Implementation::kPaper, Architecture::k2cDC), 0.002);
  JointVector tau_gc, tau_dc, expected;
  Message out;
  gc.Reset(State(v, 0));
  dc.Reset(State(v, 0));
  gc.Update(State(v, 0), &other, &tau_gc, &out);
  dc.Update(State(v, 0), &other, &tau_dc, &out);
  EXPECT_NEAR(tau_gc(1) - g(1), 2.0, 1e-9);
  DynamicsWorkspace ws(model_);
  const JointVector scaled = 0.25 * other.ddq;
  InverseDynamics(model_, params_, ws, other.q, other.dq, scaled, &expected);
  EXPECT_LT((tau_dc - expected).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT((tau_dc - tau_gc).cwiseAbs().maxCoeff(), 0.1);
}

TEST_F(OneSide, GroupSendsTheUnfilteredEstimateOfItsOwnLastOutput) {
  // The drives report a torque the controller never commanded: the group's estimate ignores it.
  const JointVector reported = JointVector::Constant(4, 5.0), g = ArmGravity();
  JointVector g_identified;
  DynamicsWorkspace ws(model_);
  InverseDynamics(model_, params_, ws, q_, JointVector::Zero(4), JointVector::Zero(4), &g_identified);
  ArmSide group(model_, params_, Config(Implementation::kGroup, Architecture::k2cGC), 0.002);
  group.Reset(State(reported, 0));
  JointVector tau;
  Message out;
  group.Update(State(reported, 0), nullptr, &tau, &out);  // unlinked: holds with the arm's gravity
  EXPECT_LT((tau - g).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((out.tau_ext + g_identified).cwiseAbs().maxCoeff(), 1e-9);  // last output zero, no filter
  group.Update(State(reported, 0.002), nullptr, &tau, &out);
  // From its own last output g: g - g_identified = minus the offset, sent as it is.
  EXPECT_LT((out.tau_ext - (g - g_identified)).cwiseAbs().maxCoeff(), 1e-9) << out.tau_ext.transpose();
  EXPECT_NEAR(out.tau_ext(1), -2.0, 1e-9);

  // The paper's text: the reported torque, through the 180 rad/s low-pass (a step reaches a
  // fraction of its size in the first cycle).
  ArmSide paper(model_, params_, Config(Implementation::kPaper, Architecture::k2cGC), 0.002);
  paper.Reset(State(reported, 0));
  paper.Update(State(reported, 0), nullptr, &tau, &out);
  const JointVector raw = reported - g_identified;
  for (int j = 0; j < 4; ++j) {
    EXPECT_LT(std::fabs(out.tau_ext(j)), 0.5 * std::fabs(raw(j)) + 1e-12) << j;
    EXPECT_GT(out.tau_ext(j) * raw(j), 0.0) << j;
  }
  // Each switch alone: the reported torque, unfiltered, is exactly the raw estimate.
  ArmSideConfig only_unfiltered = Config(Implementation::kPaper, Architecture::k2cGC);
  only_unfiltered.estimator.output_low_pass = 0;
  ArmSide side(model_, params_, only_unfiltered, 0.002);
  side.Reset(State(reported, 0));
  side.Update(State(reported, 0), nullptr, &tau, &out);
  EXPECT_LT((out.tau_ext - raw).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Bilateral, GroupImplementationAllocatesNothing) {
  if (!testing::kAllocationCounting) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  for (const char* name : {"2c-GC", "2c-DC", "4c-GC", "4c-DC", "2c-GC-FF", "2c-GC-LFB"}) {
    sim::World world(Scene(false));
    scenarios::BilateralConfig config;
    config.controller = name;
    config.leader.ApplyImplementation(Implementation::kGroup);
    config.follower.ApplyImplementation(Implementation::kGroup);
    scenarios::Bilateral system(world, config);
    for (int c = 0; c < 20; ++c) system.Cycle();
    testing::NoAllocScope guard;
    for (int c = 0; c < 200; ++c) system.Cycle();
    EXPECT_EQ(guard.allocations(), 0) << name;
  }
}

// The passivity controller's branch under delay, exercised: the leader pushed, the follower 50 ms
// behind, so the controller has output to cut.
TEST(Bilateral, PassivityControllerUnderDelayAllocatesNothing) {
  if (!testing::kAllocationCounting) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  for (const char* name : {"2c-GC", "2c-DC", "4c-GC", "4c-DC", "2c-GC-FF", "2c-GC-LFB"}) {
    sim::World world(Scene(false));
    scenarios::BilateralConfig config;
    config.controller = name;
    config.link.delay_cycles = 25;
    for (ArmSideConfig* side : {&config.leader, &config.follower}) {
      side->passivity.controller = true;
      side->link_policy.max_delay = 1.0;
    }
    scenarios::Bilateral system(world, config);
    JointVector push = JointVector::Zero(4);
    push << 2.0, 4.0, 1.0, 0.5;
    world.arm("leader").SetExternalJointTorque(push);
    for (int c = 0; c < 60; ++c) system.Cycle();
    double before = 0;
    for (int side = 0; side < 2; ++side) before += system.side(side).passivity()->dissipated().sum();
    testing::NoAllocScope guard;
    for (int c = 0; c < 200; ++c) system.Cycle();
    EXPECT_EQ(guard.allocations(), 0) << name;
    double after = 0;
    for (int side = 0; side < 2; ++side) after += system.side(side).passivity()->dissipated().sum();
    EXPECT_GT(after, before) << name << ": the controller did not act";
  }
}

}  // namespace
}  // namespace s4c

// The run loop, the log, the fake arm, the controller registry, and the estimator and arm sides
// on fake arms (no simulator).

#include <s4c/controller/io/arm_file.h>
#include <s4c/controller/run/fake_arm.h>
#include <s4c/controller/run/log.h>
#include <s4c/controller/run/run_loop.h>
#include <s4c/controller/teleop/joint_hold.h>
#include <s4c/controller/teleop/registry.h>
#include "tests/support/alloc_guard.h"
#include "tests/support/error_message.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>

namespace s4c {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::string ModelFile(const std::string& rel) { return std::string(S4C_MODELS_DIR) + "/" + rel; }

RobotModel LoadModel(const std::string& arm) {
  const ArmFile f = LoadArmFile(ModelFile("wam/" + arm + ".yaml"));
  return RobotModel::FromUrdfFile(f.urdf_path, f.chain);
}

const JointVector& Home() {
  static const JointVector q = (JointVector(4) << 0.0, 0.8, 0.0, 1.6).finished();
  return q;
}

// A plant with some viscous friction and nothing else: the rigid body the models describe.
ArmPlant Smooth(int dof, double viscous = 0.5) {
  ArmPlant p = ArmPlant::Ideal(dof);
  p.viscous.setConstant(dof, viscous);
  return p;
}

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// --- log ------------------------------------------------------------------------------------

TEST(Log, ChannelsOfAnyWidthWithUnitsInTheCsvHeader) {
  Log log;
  const int t = log.AddScalar("t", "s", "time");
  const int q = log.AddJoints("q", "rad", 7, "positions");
  const int f = log.AddColumns("force", "N", {"x", "y", "z"}, "a force");
  log.Reserve(3);
  JointVector v(7);
  for (int r = 0; r < 3; ++r) {
    ASSERT_TRUE(log.NewRow());
    log.Set(t, 0.002 * r);
    for (int j = 0; j < 7; ++j) v(j) = r + 0.1 * j;
    log.Set(q, v);
    if (r != 1) log.Set(f, Eigen::Vector3d(1, 2, 3 + r));
  }
  EXPECT_FALSE(log.NewRow());  // full: counted, not written
  EXPECT_EQ(log.rows(), 3u);
  EXPECT_EQ(log.dropped(), 1u);
  EXPECT_EQ(log.Values("q").cols(), 7);
  EXPECT_DOUBLE_EQ(log.Values(q)(2, 6), 2.6);
  EXPECT_TRUE(std::isnan(log.Value(f, 1, 0)));  // never set
  const fs::path csv = fs::temp_directory_path() / ("s4c_log_test_" + std::to_string(getpid()) + ".csv");
  WriteCsv(log, csv.string());
  const std::string text = Read(csv);
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "t[s],q.J1[rad],q.J2[rad],q.J3[rad],q.J4[rad],q.J5[rad],q.J6[rad],q.J7[rad],force.x[N],force.y[N],force.z[N]");
  EXPECT_NE(text.find("\n0.002,1,1.1,1.2,1.3,1.4,1.5,1.6,,,\n"), std::string::npos) << text;
  const fs::path json = csv.string() + ".json";
  WriteJson(log, json.string());
  EXPECT_NE(Read(json).find("\"name\": \"force\", \"unit\": \"N\""), std::string::npos);
  EXPECT_NE(Read(json).find("[null, null, null]"), std::string::npos);
  EXPECT_THAT(DescribeChannels(log), HasSubstr("| `q.J1[rad] .. q.J7[rad]` | rad | positions |"));
  fs::remove(csv);
  fs::remove(json);
}

TEST(Log, RefusesDuplicateAndLateChannelsAndNamesTheMissingOne) {
  Log log;
  log.AddScalar("t", "s", "");
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { log.AddScalar("t", "s", ""); }), HasSubstr("twice"));
  log.Reserve(1);
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { log.AddScalar("u", "s", ""); }), HasSubstr("after"));
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { log.Index("q"); }), HasSubstr("channels: t"));
  EXPECT_THAT(testing::ErrorMessage<Error>([&] { WriteCsv(log, "/nonexistent-dir/x.csv"); }),
              HasSubstr("/nonexistent-dir/x.csv"));
}

TEST(Log, AppendingARowAllocatesNothing) {
  if (!testing::kAllocationCounting) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  Log log;
  const int q = log.AddJoints("q", "rad", 4, "");
  log.Reserve(1000);
  const JointVector v = JointVector::Ones(4);
  testing::NoAllocScope guard;
  for (int r = 0; r < 1200; ++r) {
    log.NewRow();
    log.Set(q, v);
  }
  EXPECT_EQ(guard.allocations(), 0);
}

// --- fake arm -------------------------------------------------------------------------------

TEST(FakeArm, GravityCompensationHoldsAndZeroTorqueFalls) {
  const RobotModel model = LoadModel("follower");
  FakeArm arm(model, Smooth(4), 0.002, Home());
  DynamicsWorkspace ws(model);
  JointVector g;
  for (int c = 0; c < 500; ++c) {
    ASSERT_EQ(GravityTorque(model, ws, arm.q(), &g), Status::kOk);
    arm.Write(g);
    ASSERT_EQ(arm.Step(), Status::kOk);
  }
  EXPECT_LT((arm.q() - Home()).cwiseAbs().maxCoeff(), 1e-6);  // exact gravity: no drift
  FakeArm falling(model, Smooth(4), 0.002, Home());
  for (int c = 0; c < 100; ++c) falling.Step();
  EXPECT_GT((falling.q() - Home()).cwiseAbs().maxCoeff(), 0.05);
}

TEST(FakeArm, EnergyIsConservedWithoutFriction) {
  // A swinging arm without friction: kinetic plus potential energy stays put (semi-implicit
  // Euler at 0.5 ms keeps it within a small fraction of the swing's energy).
  const RobotModel model = LoadModel("leader");
  FakeArm arm(model, ArmPlant::Ideal(4), 0.002, Home(), 4);
  DynamicsWorkspace ws(model);
  JointMatrix M;
  auto energy = [&] {
    MassMatrix(model, ws, arm.q(), &M);
    ForwardKinematics(model, ws, arm.q());
    double potential = 0;
    for (int b = 0; b < model.dof(); ++b) {
      const BodyInertia& I = model.bodies()[b].inertia;
      potential -= I.mass * model.gravity().dot(ws.p_WB[b] + ws.R_WB[b] * I.com());
    }
    return 0.5 * arm.dq().dot(M * arm.dq()) + potential;
  };
  const double e0 = energy();
  double swing = 0;
  for (int c = 0; c < 1000; ++c) {
    arm.Step();
    swing = std::max(swing, 0.5 * arm.dq().dot(M * arm.dq()));
  }
  EXPECT_GT(swing, 1.0);
  EXPECT_LT(std::fabs(energy() - e0), 0.02 * swing);
}

TEST(FakeArm, DryFrictionHoldsBelowStictionAndSlidesAbove) {
  const RobotModel model = LoadModel("leader");
  ArmPlant plant = ArmPlant::Ideal(4);
  plant.coulomb.setConstant(4, 2.0);
  plant.stiction.setConstant(4, 3.0);
  DynamicsWorkspace ws(model);
  for (const double push : {2.5, 4.0}) {
    FakeArm arm(model, plant, 0.002, Home());
    JointVector g, tau;
    for (int c = 0; c < 250; ++c) {
      GravityTorque(model, ws, arm.q(), &g);
      tau = g;
      tau(3) += push;  // J4 pushed beyond gravity
      arm.Write(tau);
      arm.Step();
    }
    if (push < 3.0)
      EXPECT_LT(std::fabs(arm.q()(3) - Home()(3)), 1e-9) << "stiction holds " << push << " N m";
    else
      EXPECT_GT(arm.q()(3) - Home()(3), 0.01) << "slides at " << push << " N m";
  }
}

TEST(FakeArm, ReportsAsTheDrivesDoAndHoldsOnBadTorque) {
  const RobotModel model = LoadModel("leader");
  ArmPlant plant = Smooth(4);
  plant.encoder_resolution.setConstant(4, 1e-3);
  plant.torque_limit.setConstant(4, 5.0);
  FakeArm arm(model, plant, 0.002, Home());
  ArmState s = ArmState::Zero(4);
  EXPECT_EQ(arm.Write(JointVector::Constant(4, 9.0)), Status::kLimit);
  arm.Read(&s);
  EXPECT_DOUBLE_EQ(s.tau_cmd(0), 5.0);
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(s.q(j) / 1e-3, std::round(s.q(j) / 1e-3), 1e-9);
  JointVector bad = JointVector::Zero(4);
  bad(2) = std::nan("");
  EXPECT_EQ(arm.Write(bad), Status::kNotFinite);
  EXPECT_TRUE(arm.holding());
  arm.Read(&s);
  EXPECT_EQ(s.status, Status::kFault);
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { FakeArm(model, plant, 0.002, JointVector::Zero(3)); }),
              HasSubstr("initial pose"));
}

// --- run loop -------------------------------------------------------------------------------

// A controller that faults at a given cycle, for the loop's bookkeeping.
class FaultAt final : public Controller {
 public:
  FaultAt(int dof, int at) : dof_(dof), at_(at) {}
  int dof() const noexcept override { return dof_; }
  void Reset(const ArmState&) noexcept override { n_ = 0, fault_ = Fault::kNone; }
  Status Update(const ArmState& s, const Message* in, JointVector* tau, Message* out) noexcept override {
    tau->setZero(dof_);
    heard_ += in != nullptr;
    out->sequence = ++n_;
    out->t = s.t;
    out->q = s.q;
    if (n_ > static_cast<std::uint64_t>(at_)) fault_ = Fault::kVelocityLimit;
    return fault_ == Fault::kNone ? Status::kOk : Status::kFault;
  }
  Fault fault() const noexcept override { return fault_; }
  int fault_joint() const noexcept override { return 2; }
  int heard_ = 0;

 private:
  int dof_, at_;
  std::uint64_t n_ = 0;
  Fault fault_ = Fault::kNone;
};

TEST(RunLoop, RecordsTheFirstFaultWithItsCycleAndTheRecordsBeforeIt) {
  const RobotModel model = LoadModel("leader");
  FakeArm a(model, Smooth(4), 0.002, Home()), b(model, Smooth(4), 0.002, Home());
  FakeClock clock({&a, &b});
  FaultAt ok(4, 1000), faulty(4, 7);
  LinkConfig lc;
  lc.delay_cycles = 1;
  InProcessLink link(lc);
  RunLoop loop({{"leader", &a, &ok}, {"follower", &b, &faulty}}, clock, &link);
  struct Count final : LoopHooks {
    int before = 0, after_update = 0, after = 0;
    void BeforeCycle(const RunLoop&) override { ++before; }
    void AfterUpdate(const RunLoop&) override { ++after_update; }
    void AfterCycle(const RunLoop&) override { ++after; }
  } hooks;
  EXPECT_EQ(loop.Run(20, &hooks), Status::kFault);
  EXPECT_EQ(hooks.before, 20);
  EXPECT_EQ(hooks.after_update, 20);
  EXPECT_EQ(hooks.after, 20);
  EXPECT_EQ(loop.cycle(), 20u);
  EXPECT_EQ(loop.faulted_cycles(), 13u);  // cycles 7..19
  const FirstFault& f = loop.first_fault();
  ASSERT_TRUE(f.happened);
  EXPECT_EQ(f.arm, 1);
  EXPECT_EQ(f.cycle, 7u);
  EXPECT_EQ(f.fault, Fault::kVelocityLimit);
  EXPECT_EQ(f.history, FirstFault::kHistory);
  EXPECT_NEAR(f.t_history[FirstFault::kHistory - 1], 7 * 0.002, 1e-12);
  EXPECT_TRUE(b.holding());  // the faulted side's arm holds
  EXPECT_FALSE(a.holding());
  EXPECT_EQ(ok.heard_, 19);  // a one-cycle delay: nothing in the first cycle
  EXPECT_THAT(loop.DescribeFirstFault(), HasSubstr("follower: velocity limit at joint 3, t = 0.014 s (cycle 7)"));
  EXPECT_THAT(loop.DescribeFirstFault(), HasSubstr("last records (t, q_leader - q_follower per joint): [0.006"));
  loop.Reset();
  EXPECT_FALSE(loop.first_fault().happened);
  EXPECT_EQ(loop.cycle(), 0u);
}

TEST(RunLoop, RefusesMismatchedArms) {
  const RobotModel leader = LoadModel("leader");
  FakeArm a(leader, Smooth(4), 0.002, Home());
  FakeClock clock({&a});
  FaultAt three(3, 10), four(4, 10);
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { RunLoop({{"leader", &a, &three}}, clock); }),
              HasSubstr("3"));
  InProcessLink link({});
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { RunLoop({{"leader", &a, &four}}, clock, &link); }),
              HasSubstr("alone on a link: it must name its side"));
  FakeArm b(leader, Smooth(4), 0.002, Home());
  FaultAt other(4, 10);
  LoopArm x{"leader", &a, &four, 1}, y{"follower", &b, &other, 1};
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { RunLoop({x, y}, clock, &link); }), HasSubstr("on the same side"));
  x.side = 2;
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { RunLoop({x}, clock, &link); }), HasSubstr("side 2, expected 0 or 1"));
}

// A per-arm program's loop: one arm, the follower's side of a link whose other end is another
// process (here: the test, sending as side 0 before each cycle).
TEST(RunLoop, OneArmOnALinkSendsAndReceivesAsItsSide) {
  const RobotModel model = LoadModel("leader");
  FakeArm a(model, Smooth(4), 0.002, Home());
  FakeClock clock({&a});
  FaultAt follower(4, 1000);
  InProcessLink link({});
  RunLoop loop({{"follower", &a, &follower, 1}}, clock, &link);
  struct Peer final : LoopHooks {
    InProcessLink* link;
    Message m;
    int heard = 0;
    void BeforeCycle(const RunLoop& l) override {
      m.sequence = l.cycle() + 1;
      m.q = m.dq = m.ddq = m.tau_ext = Home();
      link->Send(0, m, l.cycle());
    }
    void AfterCycle(const RunLoop& l) override {
      Message in;
      if (link->Receive(0, l.cycle(), &in)) ++heard;
    }
  } peer;
  peer.link = &link;
  loop.Run(10, &peer);
  EXPECT_EQ(follower.heard_, 10);  // side 1 took what side 0 sent, every cycle
  EXPECT_EQ(peer.heard, 10);       // and its messages went to side 0
}

// --- estimation on a fake arm -----------------------------------------------------------------

// A known external torque pushes the follower while it holds a pose: the estimate (the arm's
// torque on its surroundings) is minus that torque, for both estimators.
TEST(ExternalTorqueOnFakeArm, EstimateIsMinusTheAppliedTorque) {
  const RobotModel model = LoadModel("follower");
  const DynamicParameters params = DynamicParameters::Nominal(model);  // the fake arm's truth
  for (const EstimatorKind kind : {EstimatorKind::kInverseDynamics, EstimatorKind::kMomentumObserver}) {
    FakeArm arm(model, ArmPlant::Ideal(4), 0.002, Home());
    FakeClock clock({&arm});
    JointHoldController hold(model, PidGains::PaperTableII(), Home(), 0.002);
    EstimatorConfig config;
    config.kind = kind;
    ExternalTorqueEstimator estimator(model, params, config, 0.002);
    struct Push final : LoopHooks {
      FakeArm& arm;
      ExternalTorqueEstimator& estimator;
      JointVector tau;
      Push(FakeArm& a, ExternalTorqueEstimator& e) : arm(a), estimator(e), tau(JointVector::Zero(4)) {}
      void BeforeCycle(const RunLoop& loop) override {
        // Ramped on over 1 s (minimum jerk), then held.
        const double s = std::min(1.0, loop.clock().now());
        tau << 4.0, -6.0, 1.5, 2.0;
        tau *= s * s * s * (10 - 15 * s + 6 * s * s);
        arm.SetExternalTorque(tau);
      }
      void AfterUpdate(const RunLoop& loop) override {
        const ArmState& s = loop.state(0);
        estimator.Update(s.q, s.dq, s.tau_cmd);
      }
    } push(arm, estimator);
    RunLoop loop({{"follower", &arm, &hold}}, clock);
    estimator.Reset(arm.q(), arm.dq());
    double worst_moving = 0, worst_held = 0;
    for (int c = 0; c < 1500; ++c) {
      loop.Cycle(&push);
      const double e = (estimator.tau_ext() + arm.external_torque()).cwiseAbs().maxCoeff();
      // Held from 2 s: when the ramp ends (1 s) the hold PID's J1 and J3 ring, and the inverse-
      // dynamics estimator, which sees only alpha = 0.25 of the acceleration, reports
      // (1 - alpha) M ddq of that ringing as torque. With the follower's 1.21 kg hand (a larger
      // M11 against the same Table II gains) it decays over about a second: measured 0.032 N m
      // at 1.1 s, 0.015 at 1.5 s, at most 0.0085 from 2 s (the momentum observer: 0.006 at 1 s).
      double& worst = c < 1000 ? worst_moving : worst_held;
      worst = std::max(worst, c > 50 ? e : 0.0);
    }
    // While the torque ramps and the arm settles, the model sees only alpha of its acceleration.
    EXPECT_LT(worst_moving, 1.0) << "estimator " << static_cast<int>(kind);
    EXPECT_LT(worst_held, 0.02) << "estimator " << static_cast<int>(kind);
    EXPECT_EQ(loop.faulted_cycles(), 0u);
  }
}

// --- arm sides on fake arms -------------------------------------------------------------------

// Both arms on fake arms, joined by the in-process link: the system of the paper without a
// simulator.
struct FakePair {
  RobotModel lm = LoadModel("leader"), fm = LoadModel("follower");
  DynamicParameters lp = DynamicParameters::Nominal(lm), fp = DynamicParameters::Nominal(fm);
  FakeArm leader{lm, Smooth(4), 0.002, Home()}, follower{fm, Smooth(4), 0.002, Home()};
  FakeClock clock{{&leader, &follower}};
  std::unique_ptr<Controller> sides[2];
  std::unique_ptr<InProcessLink> link;
  std::unique_ptr<RunLoop> loop;

  explicit FakePair(const std::string& controller, const LinkConfig& lc = {},
                    EstimatorKind kind = EstimatorKind::kInverseDynamics, FeedForwardAt at = FeedForwardAt::kOtherArm,
                    double force_gain = 0.5) {
    for (int i = 0; i < 2; ++i) {
      ArmSideConfig c;
      c.force_gain = force_gain;
      c.estimator.kind = kind;
      c.feedforward_at = at;
      const RobotModel& m = i ? fm : lm;
      c.supervisor.torque_limit = JointVector::Constant(4, 100.0);
      c.supervisor.lower = m.lower_limits();
      c.supervisor.upper = m.upper_limits();
      c.supervisor.velocity_limit = JointVector::Constant(4, 5.0);
      sides[i] = MakeController(controller, {i ? Role::kFollower : Role::kLeader, m, i ? fp : lp, c, 0.002});
    }
    link = std::make_unique<InProcessLink>(lc);
    loop = std::make_unique<RunLoop>(
        std::vector<LoopArm>{{"leader", &leader, sides[0].get()}, {"follower", &follower, sides[1].get()}}, clock,
        link.get());
  }
};

// The "operator" swings the leader about J1 with a known torque.
struct Swing final : LoopHooks {
  FakeArm& arm;
  JointVector tau = JointVector::Zero(4);
  explicit Swing(FakeArm& a) : arm(a) {}
  void BeforeCycle(const RunLoop& loop) override {
    tau(0) = 8.0 * std::sin(2 * M_PI * 0.5 * loop.clock().now());
    arm.SetExternalTorque(tau);
  }
};

// At Cf = 0.3: at the paper's 0.5, 4c-GC runs away on these frictionless fake arms as it does in
// the simulated free motion (docs/teleoperation.md).
TEST(ArmSidesOnFakeArms, FollowerTracksTheLeaderUnderEveryArchitecture) {
  for (const char* name : {"2c-GC", "2c-DC", "4c-GC", "4c-DC", "2c-GC-FF", "2c-GC-LFB"}) {
    FakePair pair(name, {}, EstimatorKind::kInverseDynamics, FeedForwardAt::kOtherArm, 0.3);
    Swing swing(pair.leader);
    double max_error = 0, max_q = 0;
    for (int c = 0; c < 1500; ++c) {
      ASSERT_NE(pair.loop->Cycle(&swing), Status::kFault) << name << ": " << pair.loop->DescribeFirstFault();
      max_q = std::max(max_q, std::fabs(pair.leader.q()(0)));
      if (c > 250) max_error = std::max(max_error, std::fabs(pair.leader.q()(0) - pair.follower.q()(0)));
    }
    EXPECT_GT(max_q, 0.1) << name;
    EXPECT_LT(max_error, 0.05) << name;
    EXPECT_TRUE(dynamic_cast<const ArmSide&>(*pair.sides[1]).linked()) << name;
  }
}

TEST(ArmSidesOnFakeArms, SilenceUnlinksAndHolds) {
  LinkConfig lc;
  lc.loss = 0.999999;  // almost nothing arrives
  FakePair pair("4c-DC", lc);
  Swing swing(pair.leader);
  Status last = Status::kOk;
  for (int c = 0; c < 500; ++c) last = pair.loop->Cycle();
  EXPECT_EQ(last, Status::kLinkLost);
  EXPECT_FALSE(dynamic_cast<const ArmSide&>(*pair.sides[0]).linked());
  EXPECT_LT((pair.follower.q() - Home()).cwiseAbs().maxCoeff(), 5e-3);
}

TEST(ArmSidesOnFakeArms, EveryCycleOfEveryBranchAllocatesNothing) {
  if (!testing::kAllocationCounting) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  LinkConfig lc;
  lc.jitter_cycles = 2;
  lc.loss = 0.05;
  for (const char* name : {"2c-GC", "2c-DC", "4c-GC", "4c-DC", "2c-GC-FF", "2c-GC-LFB"})
    for (const EstimatorKind kind : {EstimatorKind::kInverseDynamics, EstimatorKind::kMomentumObserver})
      for (const FeedForwardAt at : {FeedForwardAt::kOtherArm, FeedForwardAt::kOwnArm}) {
        FakePair pair(name, lc, kind, at);
        Swing swing(pair.leader);
        for (int c = 0; c < 20; ++c) pair.loop->Cycle(&swing);
        testing::NoAllocScope guard;
        for (int c = 0; c < 200; ++c) pair.loop->Cycle(&swing);
        EXPECT_EQ(guard.allocations(), 0) << name;
      }
}

// --- registry -------------------------------------------------------------------------------

TEST(Registry, AnOwnControllerRunsUnderItsNameAndNamesAreChecked) {
  const auto names = ControllerNames();
  ASSERT_GE(names.size(), 6u);
  EXPECT_EQ(names[3], "4c-DC");
  // A "controller" that is 2c-GC with half the force gain range, under a name of its own.
  RegisterController("test-soft-4c", [](const ArmSideContext& c) -> std::unique_ptr<Controller> {
    ArmSideConfig config = c.config;
    config.role = c.role;
    config.architecture = Architecture::k4cGC;
    config.force_gain = 0.25;
    return std::make_unique<ArmSide>(c.model, c.params, config, c.period);
  });
  EXPECT_TRUE(IsRegisteredController("test-soft-4c"));
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([] { RegisterController("4c-DC", [](const ArmSideContext&) {
                return std::unique_ptr<Controller>();
              }); }),
              HasSubstr("already registered"));
  FakePair pair("test-soft-4c");
  Swing swing(pair.leader);
  EXPECT_NE(pair.loop->Run(500, &swing), Status::kFault);
  EXPECT_DOUBLE_EQ(dynamic_cast<const ArmSide&>(*pair.sides[0]).config().force_gain, 0.25);
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([] { FakePair("no-such-controller"); }),
              ::testing::AllOf(HasSubstr("no-such-controller"), HasSubstr("2c-GC-LFB"), HasSubstr("test-soft-4c")));
}

}  // namespace
}  // namespace s4c

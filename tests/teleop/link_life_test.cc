// The link's life (controller/teleop/link_life.h): the state machine on synthetic peers, and the
// arm sides on fake arms through it: a peer's fault and a long round trip make a side hold, the
// deployment's sync, ramp, loss and re-link, and the largest torque step at each transition.

#include <s4c/controller/io/arm_file.h>
#include <s4c/controller/run/fake_arm.h>
#include <s4c/controller/run/run_loop.h>
#include <s4c/controller/teleop/arm_side.h>
#include <s4c/controller/teleop/link_life.h>
#include <s4c/controller/teleop/registry.h>
#include "tests/support/alloc_guard.h"
#include "tests/support/error_message.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <memory>

namespace s4c {
namespace {

using ::testing::HasSubstr;

constexpr double kT = 0.002;

// --- the state machine alone ----------------------------------------------------------------

struct Peer {
  LinkLife life;
  double t = 0.0;
  JointVector q = JointVector::Zero(2);
  explicit Peer(const LinkPolicy& p) : life(p, 2) { life.Reset(0.0, q); }
  // `cycles` cycles hearing a peer with `status`, `delay` and pose gap `gap` (or silence).
  void Run(int cycles, bool heard, Status status = Status::kLinkLost, double delay = 0.004, double gap = 0.0,
           double echo_age = 0.002) {
    for (int c = 0; c < cycles; ++c) {
      t += kT;
      PeerView v;
      v.received = heard;
      v.heard_ever = heard || v.heard_ever || heard_ever;
      heard_ever = v.heard_ever;
      v.status = status;
      v.delay = delay;
      v.pose_gap = gap;
      v.echo_age = echo_age < 0 ? echo_age : echo_age + (echo_age > 0.01 ? t - t_echo_ : 0.0);
      life.Update(t, q, v);
    }
  }
  bool heard_ever = false;
  double t_echo_ = 0.0;  // when the peer stopped hearing this side (echo ages above 10 ms grow)
};

TEST(LinkLife, SyncsThenLinksOnlyAfterSteadyReceptionWithThePosesClose) {
  LinkPolicy p = LinkPolicy::DeploymentDefaults();
  p.sync_pose = (JointVector(2) << 0.6, -0.3).finished();
  Peer side(p);
  EXPECT_EQ(side.life.state(), LinkState::kSync);
  // 0.6 rad at a 0.3 rad/s peak: 1.875 * 0.6 / 0.3 = 3.75 s.
  double peak = 0;
  JointVector last = side.life.target();
  for (int c = 0; c < 1874; ++c) {
    side.Run(1, false);
    peak = std::max(peak, (side.life.target() - last).cwiseAbs().maxCoeff() / kT);
    last = side.life.target();
  }
  EXPECT_EQ(side.life.state(), LinkState::kSync);
  EXPECT_NEAR(peak, 0.3, 0.003);
  side.Run(2, false);
  EXPECT_EQ(side.life.state(), LinkState::kReady);
  EXPECT_TRUE(side.life.target().isApprox(p.sync_pose));
  // Heard, but the poses 0.1 rad apart: no link.
  side.Run(200, true, Status::kLinkLost, 0.004, 0.1);
  EXPECT_EQ(side.life.state(), LinkState::kReady);
  // Close now: 0.2 s of steady reception counts from when the peer became healthy (it was),
  // so the side links at once and ramps over 0.5 s.
  side.Run(1, true, Status::kLinkLost, 0.004, 0.01);
  EXPECT_EQ(side.life.state(), LinkState::kRamp);
  side.Run(125, true, Status::kOk, 0.004, 0.01);
  EXPECT_GT(side.life.coupling(), 0.4);
  EXPECT_LT(side.life.coupling(), 0.6);
  side.Run(123, true, Status::kOk, 0.004, 0.01);
  EXPECT_EQ(side.life.state(), LinkState::kRamp);
  side.Run(2, true, Status::kOk, 0.004, 0.01);
  EXPECT_EQ(side.life.state(), LinkState::kLinked);
  EXPECT_EQ(side.life.coupling(), 1.0);
}

TEST(LinkLife, SteadyTimeCountsFromTheFirstHealthyCycleAndNeedsAMeasuredRoundTrip) {
  LinkPolicy p = LinkPolicy::DeploymentDefaults();
  Peer side(p);
  side.Run(1, false);
  EXPECT_EQ(side.life.state(), LinkState::kReady);
  side.Run(300, true, Status::kLinkLost, -1.0);  // no echo yet: delay unknown
  EXPECT_EQ(side.life.state(), LinkState::kReady);
  // 0.2 s from the first healthy cycle: the 101st.
  side.Run(100, true, Status::kLinkLost, 0.004);
  EXPECT_EQ(side.life.state(), LinkState::kReady);
  side.Run(1, true, Status::kLinkLost, 0.004);
  EXPECT_EQ(side.life.state(), LinkState::kRamp);
}

TEST(LinkLife, SilenceAPeerFaultAndALongDelayEachMakeItHold) {
  for (int cause = 0; cause < 3; ++cause) {
    LinkPolicy p;  // the lockstep's: links at the first message
    Peer side(p);
    side.Run(5, true, Status::kOk);
    ASSERT_EQ(side.life.state(), LinkState::kLinked);
    if (cause == 0) {
      side.Run(10, false);  // 20 ms of silence: still linked
      EXPECT_EQ(side.life.state(), LinkState::kLinked);
      side.Run(1, false);
    } else if (cause == 1) {
      side.Run(1, true, Status::kFault);
    } else {
      side.Run(1, true, Status::kOk, 0.0502);
    }
    EXPECT_EQ(side.life.state(), LinkState::kHold) << cause;
    EXPECT_FALSE(side.life.linked());
    // The coupling falls over ramp_out (0.1 s), not at once.
    EXPECT_GT(side.life.coupling(), 0.95) << cause;
    side.Run(51, cause == 1, Status::kFault, 0.1);
    EXPECT_EQ(side.life.coupling(), 0.0) << cause;
  }
}

// Lost one way is lost both ways: a peer that still sends but no longer hears this side (its
// echo ages) is left once the echo is older than the timeout, and not re-linked while it stays so.
TEST(LinkLife, APeerThatNoLongerHearsThisSideIsLeft) {
  Peer side(LinkPolicy{});
  side.Run(5, true, Status::kOk);
  ASSERT_EQ(side.life.state(), LinkState::kLinked);
  side.t_echo_ = side.t;
  side.Run(4, true, Status::kLinkLost, 0.004, 0.0, 0.012);  // 12 ms old, growing 2 ms per cycle
  EXPECT_EQ(side.life.state(), LinkState::kLinked);
  side.Run(1, true, Status::kLinkLost, 0.004, 0.0, 0.012);
  EXPECT_EQ(side.life.state(), LinkState::kHold);
  side.Run(100, true, Status::kLinkLost, 0.004, 0.0, 0.012);
  EXPECT_EQ(side.life.state(), LinkState::kHold);
  side.Run(1, true, Status::kLinkLost);  // heard again
  EXPECT_EQ(side.life.state(), LinkState::kLinked);
}

TEST(LinkLife, AutoRelinksInPlaceOrMeetsAtTheSyncPoseAndRequestWaits) {
  LinkPolicy p = LinkPolicy::DeploymentDefaults();
  Peer side(p);
  side.Run(150, true, Status::kLinkLost, 0.004, 0.0);
  side.Run(300, true, Status::kOk, 0.004, 0.0);
  ASSERT_EQ(side.life.state(), LinkState::kLinked);
  side.Run(20, false);
  ASSERT_EQ(side.life.state(), LinkState::kHold);
  // Back, close: re-links in place after the steady time.
  side.Run(100, true, Status::kLinkLost, 0.004, 0.01);
  EXPECT_EQ(side.life.state(), LinkState::kHold);
  side.Run(1, true, Status::kLinkLost, 0.004, 0.01);
  EXPECT_EQ(side.life.state(), LinkState::kRamp);
  side.Run(300, true, Status::kOk, 0.004, 0.01);
  side.Run(20, false);
  ASSERT_EQ(side.life.state(), LinkState::kHold);
  // Back, apart, the peer holding too: both go to the sync pose.
  side.Run(101, true, Status::kLinkLost, 0.004, 0.3);
  EXPECT_EQ(side.life.state(), LinkState::kSync);

  p.relink = Relink::kRequest;
  Peer asked(p);
  asked.Run(500, true, Status::kLinkLost, 0.004, 0.0);
  EXPECT_EQ(asked.life.state(), LinkState::kReady);
  asked.life.RequestLink();
  asked.Run(1, true, Status::kLinkLost, 0.004, 0.0);
  EXPECT_EQ(asked.life.state(), LinkState::kRamp);
}

TEST(LinkLife, BadPoliciesAreRefusedByName) {
  LinkPolicy p;
  p.timeout = 0;
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { p.Validate(4); }), HasSubstr("link_policy: timeout"));
  p = LinkPolicy{};
  p.sync_pose = JointVector::Zero(3);
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { p.Validate(4); }),
              HasSubstr("link_policy: sync_pose: expected 4 joint positions (or none), found 3"));
  p = LinkPolicy{};
  p.ramp_in = -1;
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { p.Validate(4); }), HasSubstr("ramp_in"));
}

// --- arm sides on fake arms -----------------------------------------------------------------

std::string ModelFile(const std::string& rel) { return std::string(S4C_MODELS_DIR) + "/" + rel; }

RobotModel LoadModel(const std::string& arm) {
  const ArmFile f = LoadArmFile(ModelFile("wam/" + arm + ".yaml"));
  return RobotModel::FromUrdfFile(f.urdf_path, f.chain);
}

JointVector Home() { return (JointVector(4) << 0.0, 0.8, 0.0, 1.6).finished(); }

ArmPlant Smooth(int dof) {
  ArmPlant p = ArmPlant::Ideal(dof);
  p.viscous.setConstant(dof, 0.5);
  return p;
}

// A backend that reports NaN at one joint for one cycle: a bad encoder sample.
class GlitchingArm final : public ArmBackend {
 public:
  GlitchingArm(ArmBackend& arm, std::uint64_t at) : arm_(arm), at_(at) {}
  int dof() const noexcept override { return arm_.dof(); }
  double period() const noexcept override { return arm_.period(); }
  Status Read(ArmState* s) noexcept override {
    const Status r = arm_.Read(s);
    if (reads_++ == at_) s->q(3) = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  Status Write(const JointVector& tau) noexcept override { return arm_.Write(tau); }
  void Hold() noexcept override { arm_.Hold(); }
  void Resume() noexcept override { arm_.Resume(); }
  bool holding() const noexcept override { return arm_.holding(); }

 private:
  ArmBackend& arm_;
  std::uint64_t at_, reads_ = 0;
};

// A link that can be cut (nothing passes either way) and restored.
class CuttableLink final : public Link {
 public:
  explicit CuttableLink(const LinkConfig& c) : link_(c) {}
  void Send(int from, const Message& m, std::uint64_t now) noexcept override {
    if (!cut) link_.Send(from, m, now);
  }
  bool Receive(int to, std::uint64_t now, Message* out) noexcept override { return link_.Receive(to, now, out); }
  bool cut = false;

 private:
  InProcessLink link_;
};

struct Pair {
  RobotModel lm = LoadModel("leader"), fm = LoadModel("follower");
  DynamicParameters lp = DynamicParameters::Nominal(lm), fp = DynamicParameters::Nominal(fm);
  FakeArm leader, follower;
  std::unique_ptr<GlitchingArm> glitch;
  FakeClock clock{{&leader, &follower}};
  std::unique_ptr<Controller> sides[2];
  CuttableLink link;
  std::unique_ptr<RunLoop> loop;

  Pair(const std::string& controller, const LinkPolicy& policy, const LinkConfig& lc = {},
       const JointVector& leader_q = Home(), const JointVector& follower_q = Home(), std::int64_t glitch_at = -1)
      : leader(lm, Smooth(4), kT, leader_q), follower(fm, Smooth(4), kT, follower_q), link(lc) {
    for (int i = 0; i < 2; ++i) {
      ArmSideConfig c;
      c.force_gain = 0.3;
      c.link_policy = policy;
      const RobotModel& m = i ? fm : lm;
      c.supervisor.torque_limit = JointVector::Constant(4, 100.0);
      c.supervisor.lower = m.lower_limits();
      c.supervisor.upper = m.upper_limits();
      c.supervisor.velocity_limit = JointVector::Constant(4, 5.0);
      sides[i] = MakeController(controller, {i ? Role::kFollower : Role::kLeader, m, i ? fp : lp, c, kT});
    }
    ArmBackend* l = &leader;
    if (glitch_at >= 0) {
      glitch = std::make_unique<GlitchingArm>(leader, static_cast<std::uint64_t>(glitch_at));
      l = glitch.get();
    }
    loop = std::make_unique<RunLoop>(
        std::vector<LoopArm>{{"leader", l, sides[0].get()}, {"follower", &follower, sides[1].get()}}, clock, &link);
  }
  const ArmSide& side(int i) const { return dynamic_cast<const ArmSide&>(*sides[i]); }
};

struct Swing final : LoopHooks {
  FakeArm& arm;
  double amplitude;
  JointVector tau = JointVector::Zero(4);
  Swing(FakeArm& a, double amp = 8.0) : arm(a), amplitude(amp) {}
  void BeforeCycle(const RunLoop& loop) override {
    tau(0) = amplitude * std::sin(2 * M_PI * 0.5 * loop.clock().now());
    arm.SetExternalTorque(tau);
  }
};

// The issue this fixes: a NaN encoder sample latched the leader's fault correctly, but the
// leader kept sending q and dq, and the follower followed the collapsing leader into its own
// velocity fault 0.35 s later. Now the fault crosses the link and the follower holds.
TEST(FaultsCrossTheLink, ALeadersEncoderGlitchMakesTheFollowerHoldNotFollow) {
  for (const char* name : {"2c-GC", "4c-DC"}) {
    Pair pair(name, LinkPolicy{}, {}, Home(), Home(), 600);
    Swing swing(pair.leader);
    JointVector at_fault;
    for (int c = 0; c < 1600; ++c) {
      pair.loop->Cycle(&swing);
      if (c == 601) at_fault = pair.follower.q();
    }
    EXPECT_EQ(pair.side(0).fault(), Fault::kNonFiniteInput) << name;
    EXPECT_EQ(pair.side(1).fault(), Fault::kNone) << name << ": " << pair.loop->DescribeFirstFault();
    EXPECT_EQ(pair.side(1).link_life().state(), LinkState::kHold) << name;
    EXPECT_EQ(pair.loop->status(1), Status::kLinkLost) << name;
    // Held where it was (within the 0.1 s ramp-out's drift), while the leader falls.
    EXPECT_LT((pair.follower.q() - at_fault).cwiseAbs().maxCoeff(), 0.05) << name;
    EXPECT_GT((pair.leader.q() - pair.follower.q()).cwiseAbs().maxCoeff(), 0.2) << name;
  }
}

// With 100 ms one way both sides used to count themselves linked every cycle; the round trip
// they now measure from the echo is over the policy's 50 ms limit, and both hold.
TEST(FaultsCrossTheLink, ARoundTripOverTheLimitHoldsAndIsMeasured) {
  LinkConfig lc;
  lc.delay_cycles = 50;  // 100 ms one way
  Pair pair("2c-GC", LinkPolicy{}, lc);
  for (int c = 0; c < 1000; ++c) pair.loop->Cycle();
  for (int i = 0; i < 2; ++i) {
    EXPECT_FALSE(pair.side(i).linked()) << i;
    EXPECT_EQ(pair.side(i).link_life().state(), LinkState::kHold) << i;
    EXPECT_NEAR(pair.side(i).round_trip(), 0.2, 1e-9) << i;
  }
  // 20 ms one way stays linked.
  lc.delay_cycles = 10;
  Pair near("2c-GC", LinkPolicy{}, lc);
  for (int c = 0; c < 1000; ++c) near.loop->Cycle();
  EXPECT_TRUE(near.side(1).linked());
  EXPECT_NEAR(near.side(1).round_trip(), 0.04, 1e-9);
}

// A one-way delay under max_delay (50 ms) but over the 20 ms timeout links and stays linked:
// the echo's age counted the echo's own travel too, so no delay above the timeout could link.
TEST(FaultsCrossTheLink, ADelayOverTheTimeoutButUnderTheLimitStaysLinked) {
  LinkConfig lc;
  lc.delay_cycles = 20;  // 40 ms one way
  Pair pair("2c-GC", LinkPolicy{}, lc);
  for (int c = 0; c < 1000; ++c) {
    pair.loop->Cycle();
    if (c > 100) {
      ASSERT_TRUE(pair.side(0).linked() && pair.side(1).linked()) << "cycle " << c;
    }
  }
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(pair.side(i).round_trip(), 0.08, 1e-9) << i;
}

// The deployment's life on fake arms: the arms start apart, move to the sync pose, link with the
// coupling ramped in, lose the link (cut), hold, and re-link when it is back. Every transition
// is continuous; the test measures the largest per-cycle torque step within 10 cycles of each
// (and, for scale, the largest step of 4c-DC's own law while linked on these fake arms).
struct Steps {
  std::map<LinkState, double> into;  // largest step near entering each state
  double linked_max = 0;             // largest step while linked, away from transitions
};

Steps RunLife(const LinkPolicy& policy, int* links) {
  JointVector a = Home(), b = Home();
  a(0) = 0.25;
  b(0) = -0.2;
  b(2) = 0.1;
  Pair pair("4c-DC", policy, {}, a, b);
  Swing swing(pair.leader, 4.0);
  Steps steps;
  JointVector last[2] = {JointVector::Zero(4), JointVector::Zero(4)};
  LinkState state[2] = {LinkState::kSync, LinkState::kSync};
  int since[2] = {1000, 1000};
  LinkState recent[2] = {LinkState::kSync, LinkState::kSync};
  *links = 0;
  const int cycles = 5500;
  for (int c = 0; c < cycles; ++c) {
    pair.link.cut = c >= 4000 && c < 4100;  // 0.2 s without packets
    pair.loop->Cycle(pair.side(0).linked() ? &swing : nullptr);
    for (int i = 0; i < 2; ++i) {
      const LinkState s = pair.side(i).link_life().state();
      if (s != state[i]) {
        if (s == LinkState::kRamp) ++*links;
        state[i] = recent[i] = s;
        since[i] = 0;
      }
      const double step = c > 0 ? (pair.loop->torque(i) - last[i]).cwiseAbs().maxCoeff() : 0.0;
      last[i] = pair.loop->torque(i);
      if (c > 0 && since[i] <= 10) steps.into[recent[i]] = std::max(steps.into[recent[i]], step);
      if (s == LinkState::kLinked && since[i] > 10) steps.linked_max = std::max(steps.linked_max, step);
      ++since[i];
    }
    EXPECT_EQ(pair.loop->faulted_cycles(), 0u) << pair.loop->DescribeFirstFault();
    if (pair.loop->faulted_cycles()) break;
  }
  EXPECT_EQ(pair.side(0).link_life().state(), LinkState::kLinked);
  EXPECT_EQ(pair.side(1).link_life().state(), LinkState::kLinked);
  return steps;
}

TEST(LinkLifeOnFakeArms, SyncRampLossAndRelinkEachStepTheTorqueByLessThanOneNewtonMetre) {
  LinkPolicy p = LinkPolicy::DeploymentDefaults();
  p.sync_pose = Home();
  int links = 0;
  const Steps smooth = RunLife(p, &links);
  EXPECT_EQ(links, 4);  // both sides, twice
  for (const auto& [state, step] : smooth.into) {
    std::printf("largest torque step entering %-6s %.3f N m (linked, away from transitions: %.3f)\n", ToString(state),
                step, smooth.linked_max);
    // The stated bound (docs/deploy.md): 1 N m per 2 ms cycle at any joint.
    EXPECT_LT(step, 1.0) << ToString(state);
  }
  // Without the ramps the same life steps the torque by the whole coupling at once: the test
  // can tell.
  p.ramp_in = p.ramp_out = 0;
  Steps abrupt = RunLife(p, &links);
  EXPECT_GT(std::max(abrupt.into[LinkState::kLinked], abrupt.into[LinkState::kHold]), 1.0);
}

// The real-time rule on every branch of the life: sync, ready, ramp (the blended law), linked,
// hold with the coupling ramping out, and the re-link, all without an allocation.
TEST(LinkLifeOnFakeArms, EveryStateAndTransitionAllocatesNothing) {
  if (!testing::kAllocationCounting) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  LinkPolicy p = LinkPolicy::DeploymentDefaults();
  p.sync_pose = Home();
  JointVector a = Home();
  a(0) = 0.1;
  Pair pair("4c-DC", p, {}, a, Home());
  Swing swing(pair.leader, 4.0);
  for (int c = 0; c < 5; ++c) pair.loop->Cycle(&swing);
  std::array<int, 5> seen{};  // cycles in each state, either side (the leader syncs, the follower waits)
  testing::NoAllocScope guard;
  for (int c = 0; c < 3000; ++c) {
    pair.link.cut = c >= 2000 && c < 2100;
    pair.loop->Cycle(&swing);
    for (int i = 0; i < 2; ++i) ++seen[static_cast<int>(pair.side(i).link_life().state())];
  }
  EXPECT_EQ(guard.allocations(), 0);
  for (const LinkState s : {LinkState::kSync, LinkState::kReady, LinkState::kRamp, LinkState::kLinked, LinkState::kHold})
    EXPECT_GT(seen[static_cast<int>(s)], 0) << ToString(s);
}

}  // namespace
}  // namespace s4c

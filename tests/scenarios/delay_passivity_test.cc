// Time delay on the bilateral link (issue 13): the channel's passivity observer and controller
// (controller/teleop/passivity.h) in whole trials of the shipped scenario files, free motion at
// Cf = 0.3 and hard contact, at 20, 50 and 100 ms one-way delay (delay_cycles 10, 25, 50 of the
// in-process link). Trial 0 of both magnitudes, every controller: one trial takes some 0.25 s.
//  - PC on: no trial faults, and the observer's energies stay above the bounds below;
//  - PC off: the same trials run away (the faults the issue reports, as this sim gives them);
//  - at no delay, where the law already kept the channel passive, the PC costs little; off
//    (the default) the sides observe only: the trajectory is bit for bit that of the code
//    before the observer existed;
//  - a scenario file's `controller: passivity: {controller: on}` is read, a typo in it refused.

#include <s4c/controller/common.h>
#include <s4c/scenarios/experiments.h>
#include <s4c/scenarios/scoring.h>
#include "tests/support/error_message.h"
#include "tests/support/scenario_files.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ostream>
#include <string>
#include <vector>

namespace s4c::scenarios {
namespace {

using s4c::testing::MutatedScenario;
using s4c::testing::ScenarioFile;
using ::testing::HasSubstr;

const char* const kFreeMotion = "free_motion_cf0.3.yaml";
const char* const kHardContact = "hard_contact.yaml";
const std::vector<std::string> kControllers{"2c-GC", "2c-DC", "4c-GC", "4c-DC", "2c-GC-FF", "2c-GC-LFB"};

// How far below zero the observer's energies may go with the PC on, over a trial of the shipped
// length (8 s free motion, 6 s hard contact) [J]. W goes below zero only by work the controller
// could not foresee: it predicts a cycle's work as tau_c dq dt from the measured velocity, while
// the arm does tau_c (q(k+1) - q(k)); the velocity changes within the cycle and the measured one
// lags it, so one cycle mispredicts about |tau_c| |ddq| dt^2. In these trials |tau_c| reaches
// 30 N m (the largest estimated operator torque of a PC-on run, which the channel torque
// balances) and |ddq| 210 rad/s^2 (the largest velocity step / dt), so one cycle mispredicts
// 30 x 210 x (2 ms)^2 = 25 mJ at worst. While W is below zero every output the controller
// foresees is cut, so only unforeseen cycles (after a velocity reversal, which the measured
// velocity still reads with the old sign) deepen the deficit; the bound allows eight of the
// worst. Only the peer's new input raises W again, so where the peer gives little (the follower
// in slow motion or pressing on the scale) the deficit accumulates over the trial: the bound is
// per trial length. Measured (trial 0, both magnitudes, 0-100 ms): W -0.13 J at worst (the
// leader's J2, hard contact 1 kg, 2c-GC-LFB, 100 ms), the channel's sum -0.09 J (free motion,
// 2c-GC-LFB, 100 ms, magnitude 0). Longer trials go further: in static contact the PC keeps
// the leader's J2 in an oscillation of about one encoder count at about 50 Hz, and its W falls
// by about 0.03 J/s once the weight is on, at no delay and at 50 ms alike (-0.86 J after 30 s,
// 4c-DC; the true two-port energy stays positive); in slow free motion (magnitude 0) by up to
// 0.01 J/s (-0.34 J after 40 s, 2c-GC-LFB, 100 ms). With the PC off the delayed trials reach
// -1 to -8 J within a second or two and fault.
constexpr double kObservedBound = 0.2;
// The channel's sum E_in_l + E_in_f - E_out_l - E_out_f is at least W_l + W_f (a side's
// received E_in_peer is never more than the peer's own); the deficits are the leader's (the
// follower's W stays above -0.03 J in these trials), so one side's bound holds for the sum.
constexpr double kChannelBound = 0.2;

ExperimentConfig Delayed(const char* file, int delay_cycles, bool pc) {
  ExperimentConfig e = LoadExperiment(ScenarioFile(file));
  e.bilateral.link.delay_cycles = delay_cycles;
  for (ArmSideConfig* side : {&e.bilateral.leader, &e.bilateral.follower}) {
    side->passivity.controller = pc;
    // The default 50 ms makes a side hold above it: run the law at every delay here.
    side->link_policy.max_delay = 1.0;
  }
  return e;
}

struct Trial {
  TrialLog log;
  TrialMetrics m;
};

Trial RunOne(const ExperimentConfig& e, const std::string& controller, int magnitude) {
  Trial r;
  r.log = RunTrial(e, controller, magnitude, 0);
  r.m = Score(e, r.log);
  return r;
}

// The time of the first fault [s] from RunLoop::DescribeFirstFault ("..., t = 0.260 s (cycle
// 130); ..."); negative if none.
double FaultTime(const TrialLog& log) {
  const auto at = log.fault_description.find(", t = ");
  return at == std::string::npos ? -1.0 : std::atof(log.fault_description.c_str() + at + 6);
}

// The energy the arms put into the channel over the trial, both sides, all joints [J].
double Throughput(const TrialLog& log) {
  double e = 0;
  for (const char* name : {"ein_l", "ein_f"}) {
    const Eigen::MatrixXd v = log.log.Values(name);
    e += v.row(v.rows() - 1).sum();
  }
  return e;
}

// The largest |dq_l - dq_f| at joint `j` over the 100 ms up to time `t` [rad/s].
double RelativeSpeedBefore(const TrialLog& log, double t, int j) {
  const Log& L = log.log;
  const int time = L.Index("t"), dql = L.Index("dq_l"), dqf = L.Index("dq_f");
  double v = 0;
  for (std::size_t r = 0; r < L.rows(); ++r) {
    const double at = L.Value(time, r);
    if (at > t - 0.1 && at <= t) v = std::max(v, std::abs(L.Value(dql, r, j) - L.Value(dqf, r, j)));
  }
  return v;
}

struct Case {
  const char* file;
  int delay_cycles;
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.file << ", " << 2 * c.delay_cycles << " ms"; }
std::string Name(const ::testing::TestParamInfo<Case>& info) {
  return std::string(info.param.file == kFreeMotion ? "FreeMotion" : "HardContact") + "_" +
         std::to_string(2 * info.param.delay_cycles) + "ms";
}
const Case kCases[] = {{kFreeMotion, 10}, {kFreeMotion, 25}, {kFreeMotion, 50},
                       {kHardContact, 10}, {kHardContact, 25}, {kHardContact, 50}};

class PassivityControllerOn : public ::testing::TestWithParam<Case> {};

TEST_P(PassivityControllerOn, NoFaultAndTheChannelNeverGeneratesMoreThanTheBound) {
  const ExperimentConfig e = Delayed(GetParam().file, GetParam().delay_cycles, true);
  for (const auto& c : kControllers)
    for (int m = 0; m < e.magnitudes(); ++m) {
      SCOPED_TRACE(c + " magnitude " + std::to_string(m));
      const Trial r = RunOne(e, c, m);
      EXPECT_EQ(r.log.faults, 0) << r.log.fault_description;
      EXPECT_TRUE(r.m.stable()) << "max |q_l - q_f| " << r.m.max_position_error;
      EXPECT_GT(r.m.observed_min[0], -kObservedBound);
      EXPECT_GT(r.m.observed_min[1], -kObservedBound);
      EXPECT_GT(r.m.channel_min_energy, -kChannelBound);
      // The law ran coupled (the sides did not hold on the delay): the operator's motion went
      // through the channel.
      if (e.kind == ExperimentKind::kFreeMotion) {
        EXPECT_GT(Throughput(r.log), 0.1);
      }
    }
}

INSTANTIATE_TEST_SUITE_P(Delay, PassivityControllerOn, ::testing::ValuesIn(kCases), Name);

// With the PC off, the runaways measured with this file's trials (trial 0; `s4c evaluate` of the
// shipped files with the link's delay_cycles set and link_policy.max_delay 1.0 gives the same
// trials): every fault is the velocity guard at J4, within 0.26-1.57 s in free motion, 2.5-4.3
// s in hard contact (the weight goes on over the first 2 s), with the two arms' J4 swinging
// against each other: |dq_l - dq_f| reaches 3.5-7 rad/s in the 100 ms before the fault (at the
// fault one arm at the 3 rad/s guard, the other 0.2-3.6 rad/s the other way, or the leader still
// slow). The one fault of these files without delay (free motion 4c-DC, magnitude 1, 5.3 s:
// docs/stability.md, "Long runs") has both arms at the guard together. The issue's "at 20 ms 5 of 6 controllers
// trip, only 2c-GC-FF survives" is magnitude 1 of an earlier sim; now 2c-GC-FF trips too (1.41
// s). The PC-on test above runs these very trials through.
struct Expected {
  const char* file;
  int delay_cycles, magnitude;
  std::vector<std::string> faulting;
  double latest;  // every fault before this [s]: the latest measured plus some margin
};
const std::vector<std::string> kFourChannel{"4c-GC", "4c-DC"};
const Expected kRunaways[] = {
    // Free motion, magnitude 1: all six at every delay (measured 0.26-1.41 s).
    {kFreeMotion, 10, 1, kControllers, 2.0},
    {kFreeMotion, 25, 1, kControllers, 2.0},
    {kFreeMotion, 50, 1, kControllers, 2.0},
    // Magnitude 0: the four-channel laws and 2c-GC-LFB at 20 ms (0.46-0.52 s), all six at
    // 50 ms (0.52-1.18 s), all but 2c-GC and 2c-DC at 100 ms (0.83-1.57 s).
    {kFreeMotion, 10, 0, {"4c-GC", "4c-DC", "2c-GC-LFB"}, 1.0},
    {kFreeMotion, 25, 0, kControllers, 1.7},
    {kFreeMotion, 50, 0, {"4c-GC", "4c-DC", "2c-GC-FF", "2c-GC-LFB"}, 2.2},
    // Hard contact, 1 kg: the four-channel laws at 20 and 50 ms (2.5-3.0 s), 2c-GC-LFB at 50
    // and 100 ms (3.1, 4.3 s). 0.5 kg runs through at every delay.
    {kHardContact, 10, 1, kFourChannel, 3.6},
    {kHardContact, 25, 1, {"4c-GC", "4c-DC", "2c-GC-LFB"}, 3.8},
    {kHardContact, 50, 1, {"2c-GC-LFB"}, 5.0},
};

void PrintTo(const Expected& x, std::ostream* os) {
  *os << x.file << ", " << 2 * x.delay_cycles << " ms, magnitude " << x.magnitude;
}

class PassivityControllerOff : public ::testing::TestWithParam<Expected> {};

TEST_P(PassivityControllerOff, TheDelayedTrialsRunAwayAsMeasured) {
  const Expected& x = GetParam();
  ExperimentConfig e = Delayed(x.file, x.delay_cycles, false);
  // Up to the fault is what counts; a trial goes on (both sides holding) after it.
  e.duration = std::min(e.duration, x.latest + 0.5);
  for (const auto& c : x.faulting) {
    SCOPED_TRACE(c);
    const Trial r = RunOne(e, c, x.magnitude);
    ASSERT_GT(r.log.faults, 0) << "ran through";
    EXPECT_THAT(r.log.fault_description, HasSubstr("velocity limit at joint 4"));
    EXPECT_LT(FaultTime(r.log), x.latest) << r.log.fault_description;
    // A runaway of the loop, not the operator's motion reaching the guard: the arms' J4 move
    // against each other.
    EXPECT_GT(RelativeSpeedBefore(r.log, FaultTime(r.log), 3), 2.5);
    // The observer saw it: the channel generated energy, far beyond the PC-on bound.
    EXPECT_LT(r.m.channel_min_energy, -0.1);
  }
}

// The contrast the runaway check above relies on: the fault without delay is the operator's motion
// reaching the guard with the arms together (|dq_l - dq_f| at J4 0.06 rad/s at most over the last
// 100 ms, both arms at 2.9-3.0 rad/s).
TEST(PassivityControllerOff, TheFaultWithoutDelayHasTheArmsMovingTogether) {
  const Trial r = RunOne(Delayed(kFreeMotion, 0, false), "4c-DC", 1);
  ASSERT_GT(r.log.faults, 0);
  EXPECT_GT(FaultTime(r.log), 5.0);
  EXPECT_LT(RelativeSpeedBefore(r.log, FaultTime(r.log), 3), 1.0) << RelativeSpeedBefore(r.log, FaultTime(r.log), 3);
}

std::string RunawayName(const ::testing::TestParamInfo<Expected>& info) {
  return std::string(info.param.file == kFreeMotion ? "FreeMotion" : "HardContact") + "_" +
         std::to_string(2 * info.param.delay_cycles) + "ms_m" + std::to_string(info.param.magnitude);
}
INSTANTIATE_TEST_SUITE_P(Delay, PassivityControllerOff, ::testing::ValuesIn(kRunaways), RunawayName);

// At no delay in free motion, 2c-GC, 4c-GC and 2c-GC-LFB keep the channel passive by
// themselves (its summed energy never below zero with the PC off). The PC is not inert there:
// a window's input counts only once booked (PassivityObserver::kWindowCycles), so a side's
// budget trails the energy already given to it and the controller damps in 16-39 % of the
// leader's cycles. It costs little: measured (trial 0), it dissipates 0.5-5.3 % of the energy
// through the channel and changes the tracking NRMSE by at most 11 % of itself (2c-GC-LFB,
// magnitude 1: 1.08 -> 1.20 %). In hard contact it is not cheap and not tested as such: with the
// 1 kg weight the PC's oscillation of the leader's J2 (kObservedBound) lowers Z11 at J2 from 1004
// to 584 N m/rad (2c-GC) and from 1997 to 1023 (4c-GC) at no delay.
TEST(PassivityControllerAtNoDelay, CostsLittleWhereTheLawWasPassive) {
  const ExperimentConfig off = Delayed(kFreeMotion, 0, false), on = Delayed(kFreeMotion, 0, true);
  for (const std::string c : {"2c-GC", "4c-GC", "2c-GC-LFB"})
    for (int m = 0; m < off.magnitudes(); ++m) {
      SCOPED_TRACE(c + " magnitude " + std::to_string(m));
      const Trial a = RunOne(off, c, m), b = RunOne(on, c, m);
      ASSERT_EQ(a.log.faults, 0) << a.log.fault_description;
      ASSERT_EQ(a.m.channel_min_energy, 0.0) << "the law alone no longer keeps the channel passive";
      EXPECT_EQ(b.log.faults, 0) << b.log.fault_description;
      EXPECT_EQ(b.m.channel_min_energy, 0.0);
      EXPECT_LT(b.m.dissipated[0] + b.m.dissipated[1], 0.08 * Throughput(b.log));
      EXPECT_NEAR(b.m.tracking_nrmse.mean(), a.m.tracking_nrmse.mean(), 0.15 * a.m.tracking_nrmse.mean());
    }
}

// Where the observer never finds a deficit it can foresee, the PC does nothing at all: with the
// 0.5 kg weight at no delay, 2c-GC and 2c-DC never damp, and the trial is the PC-off trial to
// the last bit.
TEST(PassivityControllerAtNoDelay, IsInertWhereItNeverFindsADeficit) {
  const ExperimentConfig off = Delayed(kHardContact, 0, false), on = Delayed(kHardContact, 0, true);
  for (const std::string c : {"2c-GC", "2c-DC"}) {
    SCOPED_TRACE(c);
    const Trial a = RunOne(off, c, 0), b = RunOne(on, c, 0);
    EXPECT_EQ(a.m.channel_min_energy, 0.0);
    EXPECT_EQ(b.m.dissipated[0] + b.m.dissipated[1], 0.0);
    EXPECT_EQ(b.m.damping_fraction[0] + b.m.damping_fraction[1], 0.0);
    for (const char* name : {"q_l", "q_f", "tau_h_hat", "tau_e_hat"})
      EXPECT_TRUE(a.log.log.Values(name) == b.log.log.Values(name)) << name;
  }
}

// With the PC off (the default) the sides only observe: the trajectory is that of the code before
// the observer existed, to the last bit. The sums below of |tau_h_hat| and |tau_e_hat| over every
// cycle and joint of trial 0, magnitude 1 (the logged torques: the estimates depend on every
// position, velocity and command of the run) were computed by this same computation on a build
// of commit 6ab936e, the last before the observer, with the same settings (the in-process delay;
// link_policy.max_delay 1.0, which the code then had too), and are the same on this build in all
// 17 digits, the runaways at 20 ms included. Bit for bit holds for one compiler and set of flags
// (the project's Release build with GCC); another may round differently and need them measured
// again (build 6ab936e, run the same trials, print the sums with %.17g).
struct Before {
  const char* file;
  const char* controller;
  int delay_cycles, faults;
  double tau_h_hat, tau_e_hat;  // sum over the log of |.| [N m]
};
const Before kBefore[] = {
    {kFreeMotion, "2c-GC", 0, 0, 51574.325308145853, 29902.20036570185},
    {kFreeMotion, "2c-GC", 10, 3380, 92548.293993732004, 17120.607461353538},
    {kFreeMotion, "2c-DC", 0, 0, 49721.663702159254, 35364.076861350448},
    {kFreeMotion, "2c-DC", 10, 3610, 60303.293878770441, 16670.080421411243},
    {kFreeMotion, "4c-GC", 0, 0, 50806.234636077541, 31607.164682887837},
    {kFreeMotion, "4c-GC", 10, 3866, 93129.723809331932, 23672.379356753412},
    {kFreeMotion, "4c-DC", 0, 1341, 53133.659370886533, 104640.01018990701},
    {kFreeMotion, "4c-DC", 10, 3870, 98247.548559894218, 22964.151113556065},
    {kFreeMotion, "2c-GC-FF", 0, 0, 47670.618869573838, 42146.401777991727},
    {kFreeMotion, "2c-GC-FF", 10, 3294, 111438.0185954375, 25335.249791832892},
    {kFreeMotion, "2c-GC-LFB", 0, 0, 50137.536780162103, 33146.121538359759},
    {kFreeMotion, "2c-GC-LFB", 10, 3852, 80364.964613878401, 16926.577451506386},
    {kHardContact, "2c-GC", 0, 0, 11109.589052968558, 11049.467740622993},
    {kHardContact, "2c-GC", 10, 0, 12143.983510921771, 11557.394297388229},
    {kHardContact, "2c-DC", 0, 0, 11163.729564587433, 11144.362312057987},
    {kHardContact, "2c-DC", 10, 0, 12342.046310482712, 11870.517233043036},
    {kHardContact, "4c-GC", 0, 0, 13504.787803627205, 13465.454553695345},
    {kHardContact, "4c-GC", 10, 1738, 105800.77716665293, 67048.467195987469},
    {kHardContact, "4c-DC", 0, 0, 12939.429891526184, 12943.19802185872},
    {kHardContact, "4c-DC", 10, 1511, 19637.907887191977, 63967.411994699905},
    {kHardContact, "2c-GC-FF", 0, 0, 11007.888220400775, 19169.349635277129},
    {kHardContact, "2c-GC-FF", 10, 0, 13170.097679554274, 22381.833752844286},
    {kHardContact, "2c-GC-LFB", 0, 0, 12161.44581899375, 12134.576156846286},
    {kHardContact, "2c-GC-LFB", 10, 0, 13241.043778280145, 12932.308848444727},
};

TEST(PassivityControllerOff, ObservingLeavesTheTrajectoryOfTheCodeBeforeTheObserver) {
  for (const Before& b : kBefore) {
    SCOPED_TRACE(std::string(b.file) + " " + b.controller + " " + std::to_string(2 * b.delay_cycles) + " ms");
    const ExperimentConfig e = Delayed(b.file, b.delay_cycles, false);
    const TrialLog log = RunTrial(e, b.controller, 1, 0);
    EXPECT_EQ(log.faults, b.faults);
    EXPECT_NEAR(log.log.Values("tau_h_hat").cwiseAbs().sum(), b.tau_h_hat, 1e-12 * b.tau_h_hat);
    EXPECT_NEAR(log.log.Values("tau_e_hat").cwiseAbs().sum(), b.tau_e_hat, 1e-12 * b.tau_e_hat);
  }
}

// A scenario file's `controller:` block carries the PC to both sides, `leader:` inside it to one;
// a typo in the block is refused, naming the file and the key.
TEST(PassivityConfig, AScenarioFileTurnsTheControllerOnAndATypoIsRefused) {
  EXPECT_FALSE(LoadExperiment(ScenarioFile(kHardContact)).bilateral.leader.passivity.controller) << "off by default";
  const ExperimentConfig both =
      LoadExperiment(MutatedScenario(kHardContact, "  force_gain: 0.5", "  passivity: {controller: on}\n  force_gain: 0.5"));
  EXPECT_TRUE(both.bilateral.leader.passivity.controller);
  EXPECT_TRUE(both.bilateral.follower.passivity.controller);
  const ExperimentConfig leader = LoadExperiment(
      MutatedScenario(kHardContact, "  force_gain: 0.5", "  leader: {passivity: {controller: on}}\n  force_gain: 0.5"));
  EXPECT_TRUE(leader.bilateral.leader.passivity.controller);
  EXPECT_FALSE(leader.bilateral.follower.passivity.controller);
  const std::string typo =
      MutatedScenario(kHardContact, "  force_gain: 0.5", "  passivity: {controler: on}\n  force_gain: 0.5");
  const std::string message = testing::ErrorMessage<ConfigError>([&] { LoadExperiment(typo); });
  EXPECT_THAT(message, HasSubstr(typo));
  EXPECT_THAT(message, HasSubstr("controller.passivity.controler: unknown key"));
  const std::string value =
      MutatedScenario(kHardContact, "  force_gain: 0.5", "  passivity: {controller: maybe}\n  force_gain: 0.5");
  EXPECT_THAT(testing::ErrorMessage<ConfigError>([&] { LoadExperiment(value); }), HasSubstr("controller.passivity.controller"));
}

}  // namespace
}  // namespace s4c::scenarios

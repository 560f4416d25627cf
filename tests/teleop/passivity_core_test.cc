// The passivity observer's bookkeeping and the controller's damping on hand-made motions,
// where every energy is known in closed form.
#include <s4c/controller/teleop/passivity.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace s4c {
namespace {

constexpr double kDt = 0.002;
constexpr int kWindow = PassivityObserver::kWindowCycles;

JointVector Vec(double a, double b) {
  JointVector v(2);
  v << a, b;
  return v;
}

// One cycle: the observer sees q and dq, the side applies what comes out.
void Cycle(PassivityObserver* o, const JointVector& g, const JointVector& q, const JointVector& dq,
           const JointVector* peer, bool enforce, JointVector* tau) {
  o->Update(g, q, dq, peer, true, enforce, tau);
  o->Applied(*tau, g);
}

TEST(PassivityObserver, BooksTheNetWorkOfEachWindowOfLastCyclesTorqueAndTheMotionItMade) {
  PassivityObserver o(2, kDt);
  const JointVector g = Vec(1.0, -2.0);  // gravity compensation is not the channel's
  JointVector q = Vec(0, 0);
  const JointVector step = Vec(0.001, 0.0005);
  o.Reset(q);
  for (int k = 1; k <= kWindow; ++k) {
    JointVector tau = g + Vec(-3.0, 4.0);  // channel torque -3 and 4
    Cycle(&o, g, q, step / kDt, nullptr, false, &tau);
    EXPECT_EQ(tau, g + Vec(-3.0, 4.0));  // observing changes nothing
    if (k < kWindow) {
      EXPECT_EQ(o.energy_out(), Vec(0, 0)) << k;  // not booked yet
      EXPECT_NEAR(o.observed()[1], -4.0 * 0.0005 * (k - 1), 1e-15) << k;  // but counted against W
    }
    q += step;
  }
  // The first cycle had no torque behind it: kWindow - 1 cycles of work.
  EXPECT_NEAR(o.energy_in()[0], 3.0 * 0.001 * (kWindow - 1), 1e-15);   // the arm pushed against the channel
  EXPECT_DOUBLE_EQ(o.energy_out()[0], 0.0);
  EXPECT_DOUBLE_EQ(o.energy_in()[1], 0.0);
  EXPECT_NEAR(o.energy_out()[1], 4.0 * 0.0005 * (kWindow - 1), 1e-15);  // the channel drove the arm
  EXPECT_NEAR(o.observed()[1], -4.0 * 0.0005 * (kWindow - 1), 1e-15);   // nothing received: W < 0
}

TEST(PassivityObserver, MotionBackAndForthWithinAWindowBooksNothing) {
  PassivityObserver o(1, kDt);
  JointVector g(1), q(1), dq(1), tau(1);
  g << 0;
  q << 0;
  dq << 0;
  o.Reset(q);
  for (int k = 0; k < 4 * kWindow; ++k) {
    tau << 50;  // a large steady channel torque
    Cycle(&o, g, q, dq, nullptr, false, &tau);
    q << ((k / 2) % 2 == 0 ? 5.4e-5 : 0.0);  // one encoder count up, down, up, ...
  }
  EXPECT_LT(o.energy_in()[0], 50 * 5.4e-5 + 1e-12);  // at most one count left over per window edge
  EXPECT_LT(o.energy_out()[0], 4 * 50 * 5.4e-5 + 1e-12);
  EXPECT_LT(o.energy_out()[0], 0.1 * (2 * kWindow) * 50 * 5.4e-5);  // a tenth of booking every count
}

TEST(PassivityObserver, ChargesTheTorqueAppliedAfterTheLimitsNotTheCommand) {
  PassivityObserver o(1, kDt);
  JointVector g(1), q(1), dq(1), tau(1);
  g << 0;
  q << 0;
  dq << 0;
  o.Reset(q);
  tau << 10;
  o.Update(g, q, dq, nullptr, true, false, &tau);
  tau << 4;  // the supervisor clamped it
  o.Applied(tau, g);
  q << 0.01;
  o.Update(g, q, dq, nullptr, true, false, &tau);
  EXPECT_DOUBLE_EQ(o.observed()[0], -0.04);
}

TEST(PassivityObserver, NotCoupledAccountsNothing) {
  PassivityObserver o(2, kDt);
  JointVector q = Vec(0, 0);
  o.Reset(q);
  for (int k = 0; k < 2 * kWindow; ++k) {
    JointVector tau = Vec(5, 5);
    q += Vec(0.01, 0.01);
    o.Update(Vec(0, 0), q, Vec(5, 5), nullptr, false, true, &tau);
    EXPECT_EQ(tau, Vec(5, 5));
  }
  EXPECT_EQ(o.energy_in(), Vec(0, 0));
  EXPECT_EQ(o.energy_out(), Vec(0, 0));
}

TEST(PassivityController, DissipatesExactlyThePredictedExcess) {
  PassivityObserver o(2, kDt);
  const JointVector g = Vec(0, 0), v = Vec(1.0, 1.0);
  const JointVector peer = Vec(0.01, 0.0);  // joint 0 may give out 10 mJ, joint 1 nothing
  JointVector q = Vec(0, 0);
  o.Reset(q);
  // 1 rad/s, predicted exactly: 2 N m gives 4 mJ per cycle. Cycles 0 and 1 pass (8 mJ given),
  // cycle 2 is cut to the 2 mJ left, from cycle 3 on nothing is left.
  for (int k = 0; k < 5; ++k) {
    JointVector tau = Vec(2.0, 3.0);
    Cycle(&o, g, q, v, &peer, true, &tau);
    if (k <= 1) {
      EXPECT_DOUBLE_EQ(tau[0], 2.0) << k;
    } else if (k == 2) {
      EXPECT_NEAR(tau[0], 1.0, 1e-12);         // half the cycle's output is allowed
      EXPECT_NEAR(o.damping()[0], 1.0, 1e-9);  // alpha = excess / (dt v^2) = 2 mJ / (2 ms 1)
    } else {
      EXPECT_NEAR(tau[0], 0.0, 1e-12) << k;
    }
    EXPECT_DOUBLE_EQ(tau[1], 0.0) << k;  // no energy received: no channel torque
    q += v * kDt;
  }
  JointVector tau = Vec(0, 0);
  Cycle(&o, g, q, v, &peer, true, &tau);
  EXPECT_NEAR(o.observed()[0], 0.0, 1e-15);  // the 10 mJ, given out exactly
  EXPECT_NEAR(o.dissipated()[0], 0.002 + 0.004 + 0.004, 1e-15);
  EXPECT_NEAR(o.dissipated()[1], 5 * 3.0 * kDt, 1e-15);
  EXPECT_NEAR(o.observed()[1], 0.0, 1e-15);
}

// Random smooth motion and torques (bounded acceleration and torque rate, as a 500 Hz loop on an
// arm sees them), random gravity, the peer's input growing slowly, the velocity the controller
// sees exact: the damping only scales the channel torque toward zero, and W dips below zero by
// mispredicted work only, |tau_c| |dv| dt <= 10 N m x 0.05 rad/s x 2 ms = 1 mJ in a cycle.
TEST(PassivityController, NeverReversesOrRaisesTheChannelTorqueAndWDipsOnlyByMispredictedWork) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PassivityObserver o(2, kDt);
  JointVector peer = Vec(0, 0), q = Vec(0, 0), v = Vec(0, 0), channel = Vec(0, 0);
  o.Reset(q);
  double worst_dip = 0;
  int cut = 0;
  for (int k = 0; k < 20000; ++k) {
    peer += Vec(0.2 * (u(rng) + 1), 0.1 * (u(rng) + 1)) * kDt;
    const JointVector g = Vec(3 * u(rng), 3 * u(rng));
    channel = (channel + Vec(0.5 * u(rng), 0.5 * u(rng))).cwiseMax(-10).cwiseMin(10);
    JointVector tau = g + channel;
    const JointVector v_next = (v + Vec(0.05 * u(rng), 0.05 * u(rng))).cwiseMax(-3).cwiseMin(3);
    Cycle(&o, g, q, v, &peer, true, &tau);
    for (int i = 0; i < 2; ++i) {
      const double after = tau[i] - g[i];
      ASSERT_GE(after * channel[i], -1e-12) << k;  // same sign or zero
      ASSERT_LE(std::abs(after), std::abs(channel[i]) + 1e-12) << k;
      ASSERT_TRUE(std::isfinite(tau[i])) << k;
      worst_dip = std::min(worst_dip, o.observed()[i]);
      cut += std::abs(after) < std::abs(channel[i]) - 1e-12;
    }
    v = v_next;
    q += v * kDt;  // the cycle's motion is at the next velocity: the prediction misses by dv
  }
  EXPECT_GE(worst_dip, -10 * 1e-3);  // ten cycles' worst misprediction
  EXPECT_GT(cut, 1000);              // the controller did act
}

TEST(PassivityController, AStalePeerValueDoesNotLowerWhatWasReceived) {
  PassivityObserver o(1, kDt);
  JointVector g(1), tau(1), q(1), dq(1), peer(1);
  g << 0;
  q << 0;
  dq << 0;
  o.Reset(q);
  peer << 1.0;
  tau << 0;
  o.Update(g, q, dq, &peer, true, true, &tau);
  peer << 0.5;  // reordered, or the peer restarted
  o.Update(g, q, dq, &peer, true, true, &tau);
  EXPECT_DOUBLE_EQ(o.peer_in()[0], 1.0);
}

}  // namespace
}  // namespace s4c

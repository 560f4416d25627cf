// The passivity observer's bookkeeping and the controller's damping on hand-made power flows,
// where every energy is known in closed form.
#include <s4c/controller/teleop/passivity.h>

#include <gtest/gtest.h>

#include <random>

namespace s4c {
namespace {

constexpr double kDt = 0.002;

JointVector Vec(double a, double b) {
  JointVector v(2);
  v << a, b;
  return v;
}

TEST(PassivityObserver, SplitsPortPowerIntoInputAndOutput) {
  PassivityObserver o(2, kDt);
  const JointVector g = Vec(1.0, -2.0);  // gravity compensation is not the channel's
  JointVector tau = g + Vec(-3.0, 4.0);  // channel torque -3 and 4
  const JointVector dq = Vec(0.5, 0.25);
  o.Update(g, dq, nullptr, true, false, &tau);
  EXPECT_DOUBLE_EQ(o.energy_in()[0], 3.0 * 0.5 * kDt);   // the arm pushed against the channel
  EXPECT_DOUBLE_EQ(o.energy_out()[0], 0.0);
  EXPECT_DOUBLE_EQ(o.energy_in()[1], 0.0);
  EXPECT_DOUBLE_EQ(o.energy_out()[1], 4.0 * 0.25 * kDt);  // the channel drove the arm
  EXPECT_DOUBLE_EQ(o.observed()[1], -4.0 * 0.25 * kDt);   // nothing received: W < 0
  EXPECT_EQ(tau, g + Vec(-3.0, 4.0));                      // observing changes nothing
}

TEST(PassivityObserver, NotCoupledAccountsNothing) {
  PassivityObserver o(2, kDt);
  JointVector tau = Vec(5, 5);
  o.Update(Vec(0, 0), Vec(1, 1), nullptr, false, true, &tau);
  EXPECT_EQ(o.energy_in(), Vec(0, 0));
  EXPECT_EQ(o.energy_out(), Vec(0, 0));
  EXPECT_EQ(tau, Vec(5, 5));
}

TEST(PassivityController, DissipatesExactlyTheExcess) {
  PassivityObserver o(2, kDt);
  const JointVector g = Vec(0, 0);
  const JointVector peer = Vec(0.01, 0.0);  // joint 0 may give out 10 mJ, joint 1 nothing
  // Joint 0: 2 N m at 1 rad/s gives 4 mJ per cycle: two cycles pass, the third is cut to 2 mJ.
  for (int k = 0; k < 3; ++k) {
    JointVector tau = Vec(2.0, 3.0);
    o.Update(g, Vec(1.0, 1.0), &peer, true, true, &tau);
    if (k < 2) {
      EXPECT_DOUBLE_EQ(tau[0], 2.0);
    } else {
      EXPECT_NEAR(tau[0], 1.0, 1e-12);  // half the cycle's output is allowed
      EXPECT_NEAR(o.damping()[0], 1.0, 1e-9);  // alpha = excess / (dt dq^2) = 2 mJ / 2 ms
    }
    EXPECT_DOUBLE_EQ(tau[1], 0.0);  // no energy received: the channel torque goes to zero
  }
  EXPECT_NEAR(o.energy_out()[0], 0.01, 1e-15);
  EXPECT_NEAR(o.observed()[0], 0.0, 1e-15);
  EXPECT_NEAR(o.dissipated()[0], 0.002, 1e-15);
  EXPECT_NEAR(o.dissipated()[1], 3 * 3.0 * kDt, 1e-15);
}

TEST(PassivityController, NeverReversesOrRaisesTheChannelTorqueAndKeepsWNonNegative) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PassivityObserver o(2, kDt);
  JointVector peer = Vec(0, 0);
  for (int k = 0; k < 20000; ++k) {
    peer += Vec(0.002 * (u(rng) + 1), 0.001 * (u(rng) + 1)) * kDt;  // the peer's input grows
    const JointVector g = Vec(3 * u(rng), 3 * u(rng));
    const JointVector channel = Vec(10 * u(rng), 10 * u(rng));
    const JointVector dq = Vec(2 * u(rng), k % 7 == 0 ? 0.0 : 2 * u(rng));
    JointVector tau = g + channel;
    o.Update(g, dq, &peer, true, true, &tau);
    for (int i = 0; i < 2; ++i) {
      const double after = tau[i] - g[i];
      ASSERT_GE(after * channel[i], -1e-12) << k;  // same sign or zero
      ASSERT_LE(std::abs(after), std::abs(channel[i]) + 1e-12) << k;
      ASSERT_GE(o.observed()[i], -1e-12) << k;
      ASSERT_TRUE(std::isfinite(tau[i])) << k;
    }
  }
}

TEST(PassivityController, AStalePeerValueDoesNotLowerWhatWasReceived) {
  PassivityObserver o(1, kDt);
  JointVector g(1), tau(1), dq(1), peer(1);
  g << 0;
  dq << 1;
  peer << 1.0;
  tau << 0;
  o.Update(g, dq, &peer, true, true, &tau);
  peer << 0.5;  // reordered, or the peer restarted
  o.Update(g, dq, &peer, true, true, &tau);
  EXPECT_DOUBLE_EQ(o.peer_in()[0], 1.0);
}

}  // namespace
}  // namespace s4c

// The libbarrett-style filters and joint PID against responses derived by hand from their
// difference equations (closed forms of the recursions, the exact frequency response of the
// discretized filter, and its continuous-time asymptotes), not against recorded outputs.

#include <s4c/controller/estimation/filters.h>
#include <s4c/controller/teleop/joint_pid.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/error_message.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <string>

namespace s4c {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

JointVector Vec(std::initializer_list<double> values) {
  JointVector v(static_cast<int>(values.size()));
  int i = 0;
  for (double x : values) v(i++) = x;
  return v;
}

// --- FirstOrderFilter -----------------------------------------------------------------------

// Backward Euler of H(s) = (a s + b)/(s + c): y_k (1 + cT) = y_{k-1} + a (x_k - x_{k-1}) + b T x_k.
// Low-pass (a = 0, b = c), at rest (y_0 = 0), unit step x_k = 1 for k >= 1:
//   y_k = (y_{k-1} + cT) / (1 + cT)  =>  y_k - 1 = (y_{k-1} - 1) / (1 + cT)
//   =>  y_k = 1 - p^k,  p = 1 / (1 + cT).
TEST(FirstOrderFilter, LowPassStepMatchesBackwardEulerClosedForm) {
  const double c = 50.0, T = 0.002;
  FirstOrderFilter f = FirstOrderFilter::LowPass(c, T, 2);
  f.Reset(JointVector::Zero(2));
  const JointVector step = Vec({1.0, -3.0});  // channels are independent and linear
  const double p = 1.0 / (1.0 + c * T);
  for (int k = 1; k <= 400; ++k) {
    const JointVector& y = f.Step(step);
    const double expected = 1.0 - std::pow(p, k);
    ASSERT_NEAR(y(0), expected, 1e-12) << "k = " << k;
    ASSERT_NEAR(y(1), -3.0 * expected, 3e-12) << "k = " << k;
  }
  // p^400 ~ 3e-17: settled at the unit DC gain.
  EXPECT_NEAR(f.output()(0), 1.0, 1e-12);
  EXPECT_NEAR(f.output()(1), -3.0, 3e-12);
}

TEST(FirstOrderFilter, FirstStepStartsInSteadyState) {
  // The first call after construction primes with x, so a low-pass outputs H(0) x = x.
  FirstOrderFilter f = FirstOrderFilter::LowPass(10.0, 0.002, 2);
  const JointVector x = Vec({0.7, -2.0});
  const JointVector& y = f.Step(x);
  EXPECT_DOUBLE_EQ(y(0), 0.7);
  EXPECT_DOUBLE_EQ(y(1), -2.0);
}

// Dirty derivative (a = w, b = 0, c = w) of a ramp x_k = r k T from rest:
//   y_k (1 + wT) = y_{k-1} + w r T  =>  y_k = r (1 - p^k),  p = 1 / (1 + wT)  ->  r.
TEST(FirstOrderFilter, DirtyDerivativeOfRampConvergesToSlope) {
  const double w = 100.0, T = 0.002, r = 0.8;
  FirstOrderFilter f(w, 0.0, w, T, 1);
  f.Reset(JointVector::Zero(1));
  const double p = 1.0 / (1.0 + w * T);
  for (int k = 1; k <= 300; ++k) {
    const double y = f.Step(Vec({r * k * T}))(0);
    ASSERT_NEAR(y, r * (1.0 - std::pow(p, k)), 1e-12) << "k = " << k;
  }
  EXPECT_NEAR(f.output()(0), r, 1e-12);
}

// Amplitude of the steady-state response of a low-pass (cutoff c) to sin(omega t), measured by
// projecting the output on sin and cos over whole periods.
double MeasuredGain(double c, double T, double omega, int samples_per_period) {
  FirstOrderFilter f = FirstOrderFilter::LowPass(c, T, 1);
  int k = 0;
  // Settle for at least 20 time constants 1/c and 2 periods.
  const double period = samples_per_period * T;
  const int settle_periods = std::max(2, static_cast<int>(std::ceil(20.0 / c / period)));
  for (; k < settle_periods * samples_per_period; ++k) f.Step(Vec({std::sin(omega * k * T)}));
  double s = 0.0, co = 0.0;
  const int n = 4 * samples_per_period;
  for (int i = 0; i < n; ++i, ++k) {
    const double y = f.Step(Vec({std::sin(omega * k * T)}))(0);
    s += y * std::sin(omega * k * T);
    co += y * std::cos(omega * k * T);
  }
  return 2.0 / n * std::hypot(s, co);
}

// Exact gain of the discretized low-pass: Y/X = cT / (1 + cT - z^-1), z = exp(j omega T).
double BackwardEulerGain(double c, double T, double omega) {
  const std::complex<double> z_inv = std::exp(std::complex<double>(0.0, -omega * T));
  return std::abs(c * T / (1.0 + c * T - z_inv));
}

TEST(FirstOrderFilter, SinusoidBelowCutoffPasses) {
  const double c = 100.0, T = 1e-4;
  const double omega = 2 * kPi * 1.0;  // 1 Hz, omega / c = 0.063; 10000 samples per period
  const double gain = MeasuredGain(c, T, omega, 10000);
  EXPECT_NEAR(gain, 1.0, 0.01);
  // Continuous |H| = 1 / sqrt(1 + (omega/c)^2) = 0.998; the discretization barely matters here.
  EXPECT_NEAR(gain, 1.0 / std::sqrt(1.0 + std::pow(omega / c, 2)), 1e-3);
  EXPECT_NEAR(gain, BackwardEulerGain(c, T, omega), 1e-9);
}

TEST(FirstOrderFilter, SinusoidAboveCutoffIsAttenuatedAsCOverOmega) {
  const double c = 100.0, T = 1e-4;
  const double omega = 2 * kPi * 200.0;  // omega / c = 12.6, omega T = 0.13; 50 samples per period
  const double gain = MeasuredGain(c, T, omega, 50);
  EXPECT_LT(gain, 0.1);
  // First-order roll-off: |H| ~ c / omega well above cutoff.
  EXPECT_NEAR(gain / (c / omega), 1.0, 0.05);
  EXPECT_NEAR(gain, BackwardEulerGain(c, T, omega), 1e-9);
}

TEST(FirstOrderFilter, RefusesBadParameters) {
  EXPECT_THROW(FirstOrderFilter(0.0, 1.0, 1.0, 0.0, 1), ConfigError);
  EXPECT_THROW(FirstOrderFilter(0.0, 1.0, 1.0, -0.002, 1), ConfigError);
  EXPECT_THROW(FirstOrderFilter(0.0, 1.0, -1.0, 0.002, 1), ConfigError);
  EXPECT_THROW(FirstOrderFilter(kNan, 1.0, 1.0, 0.002, 1), ConfigError);
  EXPECT_THROW(FirstOrderFilter::LowPass(0.0, 0.002, 1), ConfigError);
  EXPECT_THROW(BackwardDifferenceVelocity(-180.0, 0.002, 1), ConfigError);
  EXPECT_THROW(BackwardDifferenceVelocity(180.0, 0.0, 1), ConfigError);
}

// --- BackwardDifferenceVelocity -------------------------------------------------------------

// A ramp q_k = q_0 + v k T has backward difference exactly v from the first step, which the
// low-pass (from rest) turns into v (1 - p^k), p = 1 / (1 + cutoff T).
TEST(BackwardDifferenceVelocity, RampGivesItsVelocityAfterSettling) {
  const double cutoff = 180.0, T = 0.002;
  BackwardDifferenceVelocity vel(cutoff, T, 2);
  const JointVector q0 = Vec({0.3, -1.1}), v = Vec({0.5, -1.2});
  vel.Reset(q0);
  const double p = 1.0 / (1.0 + cutoff * T);
  JointVector dq;
  for (int k = 1; k <= 200; ++k) {
    dq = vel.Step(q0 + v * (k * T));
    if (k == 1) {
      // One step from rest: v cT / (1 + cT).
      EXPECT_NEAR(dq(0), v(0) * (1.0 - p), 1e-9);
      EXPECT_NEAR(dq(1), v(1) * (1.0 - p), 1e-9);
    }
  }
  EXPECT_NEAR(dq(0), v(0), 1e-9);
  EXPECT_NEAR(dq(1), v(1), 1e-9);
}

TEST(BackwardDifferenceVelocity, ConstantPositionGivesExactlyZero) {
  BackwardDifferenceVelocity vel(180.0, 0.002, 3);
  const JointVector q = Vec({0.123456789, -2.0, 3.13});
  // No Reset: the first Step primes from rest at q.
  for (int k = 0; k < 100; ++k) {
    const JointVector& dq = vel.Step(q);
    ASSERT_EQ(dq.size(), 3);
    for (int i = 0; i < 3; ++i) ASSERT_EQ(dq(i), 0.0) << "k = " << k << ", joint " << i;
  }
}

// --- JointPid -------------------------------------------------------------------------------

constexpr double kT = 0.002;

PidGains Gains(const JointVector& kp, const JointVector& ki, const JointVector& kd) {
  PidGains g;
  g.kp = kp;
  g.ki = ki;
  g.kd = kd;
  g.integrator_limit = JointVector::Constant(kp.size(), kInf);
  g.output_limit = JointVector::Constant(kp.size(), kInf);
  return g;
}

TEST(JointPid, FirstStepHasNoDerivativeKick) {
  // Large kd: a kick kd e / T would dwarf kp e.
  JointPid pid(Gains(Vec({10, 20}), Vec({0, 0}), Vec({5, 7})), kT);
  JointVector u;
  const JointVector ref = Vec({0.1, -0.2}), fb = Vec({0.0, 0.05});
  EXPECT_EQ(pid.Step(ref, fb, &u), Status::kOk);
  EXPECT_DOUBLE_EQ(u(0), 10 * 0.1);
  EXPECT_DOUBLE_EQ(u(1), 20 * -0.25);
}

TEST(JointPid, FirstStepDoesNotIntegrate) {
  JointPid pid(Gains(Vec({10, 20}), Vec({100, 50}), Vec({0, 0})), kT);
  JointVector u;
  const JointVector e = Vec({0.1, -0.25});
  pid.Step(e, JointVector::Zero(2), &u);
  EXPECT_DOUBLE_EQ(u(0), 10 * 0.1);
  EXPECT_DOUBLE_EQ(u(1), 20 * -0.25);
  // Second step: I_2 = I_1 + ki T e_1 = ki T e.
  pid.Step(e, JointVector::Zero(2), &u);
  EXPECT_NEAR(u(0), 10 * 0.1 + 100 * kT * 0.1, 1e-12);
  EXPECT_NEAR(u(1), 20 * -0.25 + 50 * kT * -0.25, 1e-12);
}

TEST(JointPid, IntegralGrowsByKiTePerStepUnderConstantError) {
  const JointVector kp = Vec({2, 3}), ki = Vec({40, 25}), kd = Vec({1, 4});
  JointPid pid(Gains(kp, ki, kd), kT);
  const JointVector ref = Vec({0.5, 0.2}), fb = Vec({0.2, 0.6});
  const JointVector e = ref - fb;
  JointVector u, u_prev;
  pid.Step(ref, fb, &u_prev);
  for (int k = 2; k <= 50; ++k) {
    pid.Step(ref, fb, &u);
    // Constant error: no derivative, P unchanged, so u moves only by the integral increment.
    for (int i = 0; i < 2; ++i)
      ASSERT_NEAR(u(i) - u_prev(i), ki(i) * kT * e(i), 1e-12) << "k = " << k << ", joint " << i;
    u_prev = u;
  }
}

TEST(JointPid, DerivativeOfStepChangeInError) {
  const JointVector kp = Vec({10, 20}), kd = Vec({0.5, 0.2});
  JointPid pid(Gains(kp, Vec({0, 0}), kd), kT);
  const JointVector zero = JointVector::Zero(2), ref = Vec({0.01, -0.02});
  JointVector u;
  ASSERT_EQ(pid.Step(zero, zero, &u), Status::kOk);
  EXPECT_EQ(u(0), 0.0);
  EXPECT_EQ(u(1), 0.0);
  // e jumps 0 -> ref: kd (e_k - e_{k-1}) / T = 0.5 * 0.01 / 0.002 = 2.5
  // and 0.2 * -0.02 / 0.002 = -2.
  pid.Step(ref, zero, &u);
  EXPECT_NEAR(u(0), 10 * 0.01 + 2.5, 1e-12);
  EXPECT_NEAR(u(1), 20 * -0.02 - 2.0, 1e-12);
  // Error held: the derivative term vanishes.
  pid.Step(ref, zero, &u);
  EXPECT_NEAR(u(0), 10 * 0.01, 1e-12);
  EXPECT_NEAR(u(1), 20 * -0.02, 1e-12);
}

TEST(JointPid, OutputSaturatesAtLimit) {
  PidGains g = Gains(Vec({1000, 1000}), Vec({0, 0}), Vec({0, 0}));
  g.output_limit = Vec({5, 8});
  JointPid pid(g, kT);
  JointVector u;
  // kp e = +100 and -100, far beyond both limits.
  EXPECT_EQ(pid.Step(Vec({0.1, -0.1}), JointVector::Zero(2), &u), Status::kLimit);
  EXPECT_DOUBLE_EQ(u(0), 5.0);
  EXPECT_DOUBLE_EQ(u(1), -8.0);
  // Only one joint beyond its limit still reports kLimit.
  EXPECT_EQ(pid.Step(Vec({0.001, -0.1}), JointVector::Zero(2), &u), Status::kLimit);
  EXPECT_DOUBLE_EQ(u(0), 1.0);
  EXPECT_DOUBLE_EQ(u(1), -8.0);
  // Both inside: kOk and the plain kp e.
  EXPECT_EQ(pid.Step(Vec({0.001, -0.002}), JointVector::Zero(2), &u), Status::kOk);
  EXPECT_DOUBLE_EQ(u(0), 1.0);
  EXPECT_DOUBLE_EQ(u(1), -2.0);
}

TEST(JointPid, IntegratorClampedAgainstWindup) {
  // Pure I: ki T e = 100 * 0.002 * 1 = 0.2 per step.
  PidGains g = Gains(Vec({0, 0}), Vec({100, 100}), Vec({0, 0}));
  g.integrator_limit = Vec({0.5, 1.0});
  JointPid pid(g, kT);
  JointVector u;
  const JointVector zero = JointVector::Zero(2);
  for (int k = 0; k < 40; ++k) pid.Step(Vec({1, -1}), zero, &u);
  // Unclamped, the integral would be ~8; it sits at the bound.
  EXPECT_DOUBLE_EQ(u(0), 0.5);
  EXPECT_DOUBLE_EQ(u(1), -1.0);
  // Reverse the error. I_k uses e_{k-1}: the first step still pushes (clamped, no change), the
  // next one already unwinds by 0.2, which it could not if the integral had wound up to 8.
  pid.Step(Vec({-1, 1}), zero, &u);
  EXPECT_DOUBLE_EQ(u(0), 0.5);
  EXPECT_DOUBLE_EQ(u(1), -1.0);
  pid.Step(Vec({-1, 1}), zero, &u);
  EXPECT_NEAR(u(0), 0.3, 1e-12);
  EXPECT_NEAR(u(1), -0.8, 1e-12);
}

TEST(JointPid, WrongSizesGiveBadSizeAndZeroOutput) {
  JointPid pid(Gains(Vec({10, 20}), Vec({1, 1}), Vec({1, 1})), kT);
  JointVector u = Vec({7, 7});
  EXPECT_EQ(pid.Step(Vec({1, 2, 3}), Vec({0, 0}), &u), Status::kBadSize);
  ASSERT_EQ(u.size(), 2);
  EXPECT_EQ(u(0), 0.0);
  EXPECT_EQ(u(1), 0.0);
  u = Vec({7, 7});
  EXPECT_EQ(pid.Step(Vec({1, 2}), Vec({0}), &u), Status::kBadSize);
  ASSERT_EQ(u.size(), 2);
  EXPECT_EQ(u(0), 0.0);
  EXPECT_EQ(u(1), 0.0);
}

TEST(JointPid, NonFiniteInputGivesNotFiniteAndZeroOutput) {
  JointPid pid(Gains(Vec({10, 20}), Vec({1, 1}), Vec({1, 1})), kT);
  JointVector u = Vec({7, 7});
  EXPECT_EQ(pid.Step(Vec({kNan, 0}), Vec({0, 0}), &u), Status::kNotFinite);
  ASSERT_EQ(u.size(), 2);
  EXPECT_EQ(u(0), 0.0);
  EXPECT_EQ(u(1), 0.0);
  u = Vec({7, 7});
  EXPECT_EQ(pid.Step(Vec({0, 0}), Vec({0, kInf}), &u), Status::kNotFinite);
  EXPECT_EQ(u(0), 0.0);
  EXPECT_EQ(u(1), 0.0);
}

std::string ConfigErrorOf(const std::function<void()>& f) { return testing::ErrorMessage<ConfigError>(f); }

TEST(PidGains, ValidateNamesTheBadField) {
  const PidGains good = Gains(Vec({10, 20}), Vec({1, 1}), Vec({1, 1}));
  EXPECT_NO_THROW(good.Validate(2));

  PidGains negative = good;
  negative.ki(1) = -1.0;
  std::string message = ConfigErrorOf([&] { negative.Validate(2); });
  EXPECT_THAT(message, HasSubstr("ki"));
  EXPECT_THAT(message, Not(HasSubstr("kp")));

  PidGains nan_kp = good;
  nan_kp.kp(0) = kNan;
  EXPECT_THAT(ConfigErrorOf([&] { nan_kp.Validate(2); }), HasSubstr("kp"));

  PidGains negative_limit = good;
  negative_limit.output_limit(0) = -5.0;
  EXPECT_THAT(ConfigErrorOf([&] { negative_limit.Validate(2); }), HasSubstr("output_limit"));

  PidGains wrong_length = good;
  wrong_length.kd = Vec({1, 1, 1});
  message = ConfigErrorOf([&] { wrong_length.Validate(2); });
  EXPECT_THAT(message, HasSubstr("kd"));
  EXPECT_THAT(message, HasSubstr("3"));

  // The whole gain set against the wrong dof: the first field checked is named.
  EXPECT_THAT(ConfigErrorOf([&] { good.Validate(4); }), HasSubstr("kp"));

  // JointPid refuses what Validate refuses, and a bad period.
  EXPECT_THROW(JointPid(negative, kT), ConfigError);
  EXPECT_THROW(JointPid(wrong_length, kT), ConfigError);
  EXPECT_THROW(JointPid(good, 0.0), ConfigError);
  EXPECT_THROW(JointPid(good, -kT), ConfigError);
}

TEST(PidGains, PaperTableII) {
  // Table II of the paper, J1-J4.
  const PidGains g = PidGains::PaperTableII();
  ASSERT_EQ(g.kp.size(), 4);
  ASSERT_EQ(g.ki.size(), 4);
  ASSERT_EQ(g.kd.size(), 4);
  const double kp[] = {750, 1000, 400, 200}, ki[] = {2.5, 1, 2.5, 0.5}, kd[] = {8.3, 8, 3.3, 0.8};
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(g.kp(i), kp[i]) << "J" << i + 1;
    EXPECT_DOUBLE_EQ(g.ki(i), ki[i]) << "J" << i + 1;
    EXPECT_DOUBLE_EQ(g.kd(i), kd[i]) << "J" << i + 1;
  }
  EXPECT_NO_THROW(g.Validate(4));
  EXPECT_NO_THROW(JointPid(g, kT));
}

}  // namespace
}  // namespace s4c

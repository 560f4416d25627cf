// The WamAdapter on a hand-stepped libbarrett graph (WamBench): torque routing, the wrist hold,
// the fault holds and the cycle timing. Compiled as C++14, as every file that sees the adapter's
// C++14-clean interface may be.
#include "wam_bench.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace s4c {
namespace hw {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// Commands a torque that changes every cycle, and records what the adapter gave it.
class Recorder final : public WamCycleCallback {
 public:
  explicit Recorder(WamCycle* io) : io_(*io) {}
  void RunCycle() noexcept override {
    ++calls;
    t = io_.t;
    for (int j = 0; j < kWamMaxDof; ++j) {
      q[j] = io_.q[j];
      dq[j] = io_.dq[j];
      g[j] = io_.gravity[j];
      sent[j] = io_.tau_sent[j];
    }
    for (int j = 0; j < io_.controlled; ++j) io_.tau[j] = Command(j, calls);
    if (calls == hold_at) io_.Hold(kWamHoldRequested);
    if (calls == nan_at) io_.tau[1] = kNaN;
  }
  static double Command(int j, int call) { return 0.5 * (j + 1) * (j % 2 ? -1 : 1) + 0.01 * call; }
  int calls = 0, hold_at = -1, nan_at = -1;
  double t = -1, q[kWamMaxDof] = {}, dq[kWamMaxDof] = {}, g[kWamMaxDof] = {}, sent[kWamMaxDof] = {};

 private:
  WamCycle& io_;
};

class FakeTime final : public WamTimeSource {
 public:
  double Seconds() noexcept override { return now; }
  double now = 100.0;
};

WamAdapterConfig Config(int dof, int controlled) {
  WamAdapterConfig c;
  c.dof = dof;
  c.controlled = controlled;
  for (int j = 0; j < kWamMaxDof; ++j) c.torque_limit[j] = 100.0;
  return c;
}

TEST(WamAdapter, OutputsTheCallbacksTorqueInJointOrderOncePerCycle) {
  WamCycle io;
  Recorder rec(&io);
  WamBench bench(Config(4, 4), &io, &rec, nullptr);
  const double q[4] = {0.1, -1.9, 0.2, 3.0}, dq[4] = {0.01, -0.02, 0.03, -0.04}, g[4] = {0.0, 11.0, 0.5, 2.0};
  bench.SetInputs(q, dq, g);
  for (int k = 1; k <= 25; ++k) {
    bench.Step();
    ASSERT_EQ(rec.calls, k);
    ASSERT_EQ(bench.sink_cycles(), k);
    for (int j = 0; j < 4; ++j) ASSERT_EQ(bench.torque(j), Recorder::Command(j, k)) << "joint " << j + 1 << " cycle " << k;
  }
  // What the callback saw: this cycle's inputs, last cycle's output, gravity passed through.
  for (int j = 0; j < 4; ++j) {
    EXPECT_EQ(rec.q[j], q[j]);
    EXPECT_EQ(rec.dq[j], dq[j]);
    EXPECT_EQ(rec.g[j], g[j]);
    EXPECT_EQ(rec.sent[j], Recorder::Command(j, 24));
  }
  EXPECT_EQ(io.hold_reasons.load(), 0u);
}

TEST(WamAdapter, CycleTimeAdvancesWithTheExecutionManagersPeriod) {
  WamCycle io;
  Recorder rec(&io);
  WamBench bench(Config(4, 4), &io, &rec, nullptr, 0.002);
  for (int k = 0; k < 10; ++k) {
    bench.Step();
    EXPECT_EQ(io.cycle, static_cast<std::uint64_t>(k));
    EXPECT_DOUBLE_EQ(rec.t, 0.002 * k);
    EXPECT_EQ(io.period, 0.002);
  }
}

TEST(WamAdapter, FollowerWristHeldAtItsStartPositionPlusGravity) {
  WamCycle io;
  Recorder rec(&io);
  const WamAdapterConfig c = Config(7, 4);
  WamBench bench(c, &io, &rec, nullptr);
  double q[7] = {0, -2, 0, 3.1, 0.3, -0.2, 0.1}, dq[7] = {}, g[7] = {0, 10, 0, 3, 0.2, -0.4, 0.05};
  bench.SetInputs(q, dq, g);
  bench.Step();
  // The wrist drifts; the controlled joints still get s4c's torque.
  q[4] = 0.35;
  q[5] = -0.25;
  dq[4] = 0.5;
  dq[6] = -0.1;
  bench.SetInputs(q, dq, nullptr);
  bench.Step();
  for (int j = 0; j < 4; ++j) EXPECT_EQ(bench.torque(j), Recorder::Command(j, 2));
  const double q0[3] = {0.3, -0.2, 0.1};
  for (int j = 4; j < 7; ++j)
    EXPECT_NEAR(bench.torque(j), g[j] + c.hold_kp[j] * (q0[j - 4] - q[j]) - c.hold_kd[j] * dq[j], 1e-12) << "joint " << j + 1;
  EXPECT_LT(bench.torque(4), g[4]);  // pushed back towards 0.3
}

TEST(WamAdapter, HoldsAtThePoseOfTheFaultWithGravity) {
  WamCycle io;
  Recorder rec(&io);
  rec.hold_at = 3;
  const WamAdapterConfig c = Config(4, 4);
  WamBench bench(c, &io, &rec, nullptr);
  double q[4] = {0.1, -1.5, 0.2, 2.0}, dq[4] = {}, g[4] = {0.5, 12.0, -0.3, 2.5};
  bench.SetInputs(q, dq, g);
  for (int k = 0; k < 3; ++k) bench.Step();
  // The cycle that faulted already holds: gravity, no position error.
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(bench.torque(j), g[j], 1e-12);
  EXPECT_NE(io.hold_reasons.load() & kWamHoldRequested, 0u);
  // Pushed away from the held pose, the hold pulls back; s4c's torque is ignored.
  q[1] = -1.495;
  dq[1] = 0.2;
  bench.SetInputs(q, dq, nullptr);
  bench.Step();
  EXPECT_NEAR(bench.torque(1), g[1] + c.hold_kp[1] * (-1.5 - -1.495) - c.hold_kd[1] * 0.2, 1e-12);
  EXPECT_LT(bench.torque(1), g[1]);
  // Resume gives the arm back to s4c.
  io.Resume();
  bench.Step();
  for (int j = 0; j < 4; ++j) EXPECT_EQ(bench.torque(j), Recorder::Command(j, 5));
}

TEST(WamAdapter, ASafetyHoldOutlastsResume) {
  WamCycle io;
  Recorder rec(&io);
  WamBench bench(Config(4, 4), &io, &rec, nullptr);
  const double q[4] = {0, -2, 0, 3}, dq[4] = {}, g[4] = {0.5, 9, 0.1, 1};
  bench.SetInputs(q, dq, g);
  bench.Step();
  io.Hold(kWamHoldSafety | kWamHoldRequested);  // Shift-idle seen by the session's monitor
  io.Resume();                                  // a RunLoop::Reset
  bench.Step();
  EXPECT_EQ(io.hold_reasons.load(), static_cast<std::uint32_t>(kWamHoldSafety));
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(bench.torque(j), g[j], 1e-12);
}

TEST(WamAdapter, RefusesANonFiniteTorqueByHolding) {
  WamCycle io;
  Recorder rec(&io);
  rec.nan_at = 2;
  WamBench bench(Config(4, 4), &io, &rec, nullptr);
  const double q[4] = {0, -2, 0, 3}, dq[4] = {}, g[4] = {0, 9, 0, 1};
  bench.SetInputs(q, dq, g);
  bench.Step();
  EXPECT_EQ(bench.torque(1), Recorder::Command(1, 1));
  bench.Step();
  EXPECT_EQ(io.hold_reasons.load(), static_cast<std::uint32_t>(kWamHoldNonFiniteTorque));
  for (int j = 0; j < 4; ++j) {
    EXPECT_TRUE(std::isfinite(bench.torque(j)));
    EXPECT_NEAR(bench.torque(j), g[j], 1e-12);
  }
  bench.Step();  // latched: later finite commands do not release it
  EXPECT_NEAR(bench.torque(0), g[0], 1e-12);
}

TEST(WamAdapter, HoldsOnNonFiniteInputsAndStaysFinite) {
  WamCycle io;
  Recorder rec(&io);
  const WamAdapterConfig c = Config(4, 4);
  WamBench bench(c, &io, &rec, nullptr);
  double q[4] = {0.2, -1.0, 0.1, 1.5}, dq[4] = {}, g[4] = {0, 8, 0, 2};
  bench.SetInputs(q, dq, g);
  bench.Step();
  // Velocity of J3 lost: hold at the last pose, J3 without its damping term.
  dq[2] = kNaN;
  q[0] = 0.25;
  bench.SetInputs(q, dq, nullptr);
  bench.Step();
  EXPECT_EQ(io.hold_reasons.load(), static_cast<std::uint32_t>(kWamHoldNonFiniteInput));
  EXPECT_TRUE(std::isnan(rec.dq[2]));  // s4c saw it (its supervisor faults on it too)
  for (int j = 0; j < 4; ++j) EXPECT_TRUE(std::isfinite(bench.torque(j))) << j;
  EXPECT_NEAR(bench.torque(2), g[2], 1e-12);
  // Everything lost: zero torque, still finite.
  const double nan4[4] = {kNaN, kNaN, kNaN, kNaN};
  bench.SetInputs(nan4, nan4, nan4);
  bench.Step();
  for (int j = 0; j < 4; ++j) EXPECT_EQ(bench.torque(j), 0.0);
  // Positions back: held at the last finite pose seen when the hold began (0.25 for J1).
  const double dq_back[4] = {0.1, 0.1, 0.1, 0.1};
  q[0] = 0.3;
  bench.SetInputs(q, dq_back, g);
  bench.Step();
  EXPECT_NEAR(bench.torque(0), g[0] + c.hold_kp[0] * (0.25 - 0.3) - c.hold_kd[0] * 0.1, 1e-12);
}

TEST(WamAdapter, SaturatesAtTheTorqueLimit) {
  WamCycle io;
  Recorder rec(&io);
  WamAdapterConfig c = Config(4, 4);
  c.torque_limit[0] = 0.2;
  c.torque_limit[1] = 0.3;
  WamBench bench(c, &io, &rec, nullptr);
  bench.Step();
  EXPECT_EQ(bench.torque(0), 0.2);   // commanded 0.51
  EXPECT_EQ(bench.torque(1), -0.3);  // commanded -0.99
  EXPECT_EQ(bench.torque(2), Recorder::Command(2, 1));
}

TEST(WamAdapter, FlagsACycleThatCameLaterThanTheBound) {
  WamCycle io;
  Recorder rec(&io);
  FakeTime time;
  WamAdapterConfig c = Config(4, 4);
  c.max_cycle_gap = 0.006;
  WamBench bench(c, &io, &rec, &time);
  bench.Step();
  EXPECT_FALSE(io.missed);
  time.now += 0.0059;
  bench.Step();
  EXPECT_FALSE(io.missed);
  EXPECT_NEAR(io.gap, 0.0059, 1e-9);
  time.now += 0.0061;
  bench.Step();
  EXPECT_TRUE(io.missed);
  time.now += 0.002;
  bench.Step();
  EXPECT_FALSE(io.missed);
}

TEST(WamAdapter, RefusesAConfigThatDoesNotFitTheArm) {
  WamCycle io;
  Recorder rec(&io);
  EXPECT_THROW(WamBench(Config(4, 5), &io, &rec, nullptr), std::invalid_argument);
  EXPECT_THROW(WamBench(Config(7, 0), &io, &rec, nullptr), std::invalid_argument);
  WamAdapterConfig c = Config(4, 4);
  c.hold_kp[2] = kNaN;
  EXPECT_THROW(WamBench(c, &io, &rec, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace hw
}  // namespace s4c

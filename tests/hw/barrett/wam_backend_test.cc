// s4c's RunLoop running unchanged inside libbarrett's execution cycle: WamBackend and
// ExternalClock over a WamAdapter on a hand-stepped graph (WamBench), with a controller whose
// torque is known. And the safety board limits derived from s4c's.
#include "wam_bench.h"

#include <s4c/hw/barrett/run_on_wam.h>
#include <s4c/hw/barrett/wam_backend.h>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace s4c::hw {
namespace {

// tau = a + b q, joint by joint; faults or outputs NaN on a given cycle.
class LinearController final : public Controller {
 public:
  explicit LinearController(int dof) : dof_(dof) {}
  int dof() const noexcept override { return dof_; }
  void Reset(const ArmState&) noexcept override { fault_ = Fault::kNone; }
  Status Update(const ArmState& s, const Message*, JointVector* tau, Message* out) noexcept override {
    ++calls;
    times.push_back(s.t);  // reserved: no allocation in the cycle
    tau->resize(dof_);
    if (s.status == Status::kFault || fault_ != Fault::kNone || calls == fault_at) {
      fault_ = s.status == Status::kFault ? Fault::kArmFault : Fault::kNonFiniteOutput;
      tau->setZero();
      return Status::kFault;
    }
    for (int j = 0; j < dof_; ++j) (*tau)(j) = Torque(j, s.q(j));
    if (calls == nan_at) (*tau)(2) = std::numeric_limits<double>::infinity();
    out->t = s.t;
    return Status::kOk;
  }
  Fault fault() const noexcept override { return fault_; }
  static double Torque(int j, double q) { return 1.0 + 0.5 * j + 2.0 * q; }
  int calls = 0, fault_at = -1, nan_at = -1;
  std::vector<double> times;

 private:
  int dof_;
  Fault fault_ = Fault::kNone;
};

class FakeTime final : public WamTimeSource {
 public:
  double Seconds() noexcept override { return now += step; }
  double now = 0.0, step = 0.002;
};

// The rig: the graph of a follower (7 joints, s4c controls 4) and a RunLoop on it.
struct Rig {
  explicit Rig(int cycles_reserved = 64) : backend(Prime(&io)), clock(&io), controller(4) {
    controller.times.reserve(cycles_reserved);
    loop = std::make_unique<RunLoop>(std::vector<LoopArm>{{"follower", &backend, &controller}}, clock);
    callback = std::make_unique<RunLoopCallback>(loop.get());
    WamAdapterConfig c;
    c.dof = 7;
    c.controlled = 4;
    for (double& l : c.torque_limit) l = 100.0;
    config = c;
    bench = std::make_unique<WamBench>(c, &io, callback.get(), &time);
    bench->SetInputs(q, dq, g);
  }
  static WamCycle* Prime(WamCycle* io) {
    io->dof = 7;
    io->controlled = 4;
    return io;
  }
  WamCycle io;
  FakeTime time;
  WamBackend backend;
  ExternalClock clock;
  LinearController controller;
  std::unique_ptr<RunLoop> loop;
  std::unique_ptr<RunLoopCallback> callback;
  std::unique_ptr<WamBench> bench;
  WamAdapterConfig config;
  double q[7] = {0.1, -1.9, 0.2, 2.9, 0.0, 0.1, 0.0};
  double dq[7] = {0.0, 0.1, 0.0, -0.1, 0.0, 0.0, 0.0};
  double g[7] = {0.0, 14.0, -0.2, 3.1, 0.1, 0.3, 0.0};
};

TEST(WamBackend, TheLoopsTorqueReachesTheArmAndTheClockFollowsTheCycles) {
  Rig rig;
  for (int k = 0; k < 20; ++k) {
    rig.q[0] = 0.1 + 0.001 * k;
    rig.bench->SetInputs(rig.q, nullptr, nullptr);
    rig.bench->Step();
    ASSERT_EQ(rig.controller.calls, k + 1);
    for (int j = 0; j < 4; ++j)
      ASSERT_DOUBLE_EQ(rig.bench->torque(j), LinearController::Torque(j, rig.q[j])) << "joint " << j + 1;
    EXPECT_DOUBLE_EQ(rig.clock.now(), 0.002 * k);
    EXPECT_DOUBLE_EQ(rig.controller.times.back(), 0.002 * k);
    EXPECT_EQ(rig.loop->state(0).tau_cmd.size(), 4);
  }
  EXPECT_EQ(rig.loop->cycle(), 20u);
  EXPECT_EQ(rig.loop->faulted_cycles(), 0u);
  EXPECT_EQ(rig.clock.period(), 0.002);
  EXPECT_EQ(rig.backend.period(), 0.002);
  // The loop saw last cycle's output as tau_cmd.
  EXPECT_DOUBLE_EQ(rig.loop->state(0).tau_cmd(0), LinearController::Torque(0, 0.1 + 0.001 * 18));
  EXPECT_EQ(rig.callback->worst(), Status::kOk);
}

TEST(WamBackend, AControllerFaultHoldsTheArmWithGravity) {
  Rig rig;
  rig.controller.fault_at = 5;
  for (int k = 0; k < 8; ++k) rig.bench->Step();
  EXPECT_TRUE(rig.backend.holding());
  EXPECT_EQ(rig.io.hold_reasons.load(), static_cast<std::uint32_t>(kWamHoldRequested));
  for (int j = 0; j < 7; ++j) {
    EXPECT_TRUE(std::isfinite(rig.bench->torque(j)));
    EXPECT_NEAR(rig.bench->torque(j), rig.g[j] - rig.config.hold_kd[j] * rig.dq[j], 1e-12) << "joint " << j + 1;
  }
  EXPECT_EQ(rig.loop->first_fault().cycle, 4u);
  EXPECT_EQ(rig.callback->worst(), Status::kFault);
}

TEST(WamBackend, ANonFiniteTorqueIsRefusedAndTheArmHolds) {
  Rig rig;
  rig.controller.nan_at = 3;
  for (int k = 0; k < 3; ++k) rig.bench->Step();
  EXPECT_EQ(rig.io.hold_reasons.load(), static_cast<std::uint32_t>(kWamHoldNonFiniteTorque));
  EXPECT_TRUE(rig.loop->first_fault().happened);
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(rig.bench->torque(j), rig.g[j] - rig.config.hold_kd[j] * rig.dq[j], 1e-12);
  // The next cycle's state reports the hold, so the controller's supervisor latches.
  rig.bench->Step();
  EXPECT_EQ(rig.loop->state(0).status, Status::kFault);
}

TEST(WamBackend, AWrongSizeTorqueIsRefused) {
  WamCycle io;
  Rig::Prime(&io);
  WamBackend backend(&io);
  EXPECT_EQ(backend.Write(JointVector::Zero(7)), Status::kBadSize);
  EXPECT_TRUE(backend.holding());
  backend.Resume();
  EXPECT_EQ(backend.Write(JointVector::Constant(4, 1.5)), Status::kOk);
  EXPECT_EQ(io.tau[3], 1.5);
  EXPECT_FALSE(backend.holding());
}

TEST(WamBackend, AMissedCycleFaultsTheClockAndHolds) {
  Rig rig;
  for (int k = 0; k < 3; ++k) rig.bench->Step();
  rig.time.step = 0.0065;  // beyond the 6 ms bound
  rig.bench->Step();
  EXPECT_TRUE(rig.io.missed);
  EXPECT_EQ(rig.loop->clock_status(), Status::kFault);
  EXPECT_NE(rig.io.hold_reasons.load() & kWamHoldMissedCycle, 0u);
  EXPECT_EQ(rig.loop->first_fault().arm, -1);  // the clock's fault
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(rig.bench->torque(j), rig.g[j] - rig.config.hold_kd[j] * rig.dq[j], 1e-12);
}

TEST(WamBackend, RefusesACycleThatNoAdapterDescribes) {
  WamCycle io;
  EXPECT_THROW(WamBackend{&io}, ConfigError);
}

// The board limits against the transmission solved directly: tau_j = j2mp^T tau_m on the
// J2/J3 differential, the worst sign combination of s4c's limits.
TEST(SafetyBoardLimits, MatchTheTransmissionSolvedDirectly) {
  SupervisorConfig s;
  s.torque_limit = JointVector::Zero(4);
  s.torque_limit << 50, 80, 50, 30;
  s.velocity_limit = JointVector::Zero(4);
  s.velocity_limit << 0.4, 0.4, 0.4, 0.4;
  Eigen::Matrix2d j2mp;
  j2mp << 28.25, -16.8155, -28.25, -16.8155;
  double worst = std::max(50.0 / 42, 30.0 / 18);
  for (double s2 : {-1.0, 1.0})
    for (double s3 : {-1.0, 1.0}) {
      const Eigen::Vector2d m = j2mp.transpose().fullPivLu().solve(Eigen::Vector2d(80 * s2, 50 * s3));
      worst = std::max(worst, m.cwiseAbs().maxCoeff());
    }
  const SafetyBoardLimits b = SafetyBoardLimitsFor(s, 4, 1.2, 1.5);
  EXPECT_NEAR(b.torque_fault, 1.2 * worst, 1e-12);
  EXPECT_NEAR(b.velocity_fault, 1.2 * 0.4 * (0.99 + 0.99 + 0.44 + 0.395), 1e-12);
  s.velocity_limit << 2, 2, 2, 2;
  EXPECT_EQ(SafetyBoardLimitsFor(s, 4, 1.2, 1.5).velocity_fault, 1.5);  // capped
  EXPECT_THROW(SafetyBoardLimitsFor(s, 5), ConfigError);
}

TEST(SessionConfig, TakesTheControlledJointsTorqueLimitsFromS4c) {
  BarrettArmConfig c;
  c.session.adapter.dof = 7;
  c.session.adapter.controlled = 4;
  c.limits.torque_limit = JointVector::Constant(4, 40.0);
  c.limits.velocity_limit = JointVector::Constant(4, 1.0);
  c.limits.lower = JointVector::Constant(4, -3.0);
  c.limits.upper = JointVector::Constant(4, 3.0);
  const WamSessionConfig s = SessionConfigFor(c);
  for (int j = 0; j < 4; ++j) EXPECT_EQ(s.adapter.torque_limit[j], 40.0);
  EXPECT_EQ(s.adapter.torque_limit[4], WamAdapterConfig{}.torque_limit[4]);  // the wrist keeps libbarrett's
  EXPECT_GT(s.torque_fault, 0.0);
  EXPECT_GT(s.velocity_fault, 0.0);
  c.limits.torque_limit = JointVector::Constant(3, 40.0);
  EXPECT_THROW(SessionConfigFor(c), Error);
}

}  // namespace
}  // namespace s4c::hw

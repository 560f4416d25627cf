#include <s4c/controller/run/fake_arm.h>

#include <cmath>
#include <limits>
#include <string>

namespace s4c {
FakeArm::FakeArm(const RobotModel& model, const ArmPlant& plant, double period, const JointVector& q0, int substeps)
    : model_(model), plant_(plant), period_(period), substeps_(substeps), ws_(model), ldlt_(model.dof()) {
  const int n = model.dof();
  plant.Validate(n, "fake arm '" + model.name() + "' plant");
  if (!(period > 0) || !std::isfinite(period))
    throw ConfigError("fake arm: period: expected > 0 s, found " + std::to_string(period));
  if (substeps < 1) throw ConfigError("fake arm: substeps: expected >= 1, found " + std::to_string(substeps));
  if (q0.size() != n || !q0.allFinite())
    throw ConfigError("fake arm '" + model.name() + "': initial pose: expected " + std::to_string(n) +
                      " finite values, found " + std::to_string(q0.size()));
  q_ = q0;
  for (JointVector* v : {&dq_, &ddq_, &tau_cmd_, &tau_applied_, &tau_ext_, &bias_, &zero_, &rhs_, &unit_, &dq_meas_}) v->setZero(n);
  M_.setZero(n, n);
  tau_limit_ = DriveTorqueLimits(plant, model.effort_limits());
  velocity_ = BackwardDifferenceVelocity(plant.velocity_cutoff, period, n);
  q_meas_.resize(n);
  for (int k = 0; k < n; ++k) q_meas_(k) = Quantize(q_(k), plant_.encoder_resolution(k));
  velocity_.Reset(q_meas_);
}

Status FakeArm::Read(ArmState* state) noexcept {
  state->t = t_;
  state->q = q_meas_;
  state->dq = dq_meas_;
  state->tau_cmd = tau_cmd_;
  state->cycle = cycle_;
  state->status = holding_ ? Status::kFault : Status::kOk;
  return state->status;
}

Status FakeArm::Write(const JointVector& tau) noexcept {
  const Status s = DriveCommand(plant_, tau_limit_, tau, &tau_cmd_);
  if (s == Status::kBadSize || s == Status::kNotFinite) Hold();
  return s;
}

Status FakeArm::Step() noexcept {
  const int n = dof();
  const double h = period_ / substeps_;
  for (int s = 0; s < substeps_; ++s) {
    for (int k = 0; k < n; ++k) tau_applied_(k) = holding_ ? -plant_.hold_damping(k) * dq_(k) : tau_cmd_(k);
    if (MassMatrix(model_, ws_, q_, &M_) != Status::kOk ||
        Rnea(model_, ws_, q_, dq_, zero_, model_.gravity(), &bias_) != Status::kOk) {
      Hold();
      return Status::kNotFinite;
    }
    M_.diagonal() += plant_.armature;
    const int m = static_cast<int>(tau_ext_.size()) == n ? n : 0;
    rhs_ = tau_applied_ - bias_ - plant_.viscous.cwiseProduct(dq_);
    if (m) rhs_ += tau_ext_;
    ldlt_.compute(M_);
    ddq_ = ldlt_.solve(rhs_);
    for (int k = 0; k < n; ++k) {
      double v = dq_(k) + h * ddq_(k);
      const bool resting = dq_(k) == 0.0;
      const double dry = resting ? plant_.stiction(k) : plant_.coulomb(k);
      if (dry <= 0) {
        dq_(k) = v;
        q_(k) += h * v;
        continue;
      }
      // The velocity change dry friction can cause in one step: its torque over the joint's
      // effective inertia, 1 / (M^-1)_kk.
      unit_.setZero(n);
      unit_(k) = 1.0;
      const double stop = h * dry * ldlt_.solve(unit_)(k);
      v = std::fabs(v) <= stop ? 0.0 : v - std::copysign(stop, v);
      ddq_(k) = (v - dq_(k)) / h;
      dq_(k) = v;
      q_(k) += h * v;
    }
  }
  t_ += period_;
  ++cycle_;
  if (!q_.allFinite() || !dq_.allFinite()) {
    Hold();
    return Status::kNotFinite;
  }
  for (int k = 0; k < n; ++k) q_meas_(k) = Quantize(q_(k), plant_.encoder_resolution(k));
  dq_meas_ = velocity_.Step(q_meas_);
  return Status::kOk;
}

FakeClock::FakeClock(std::vector<FakeArm*> arms) : arms_(std::move(arms)) {
  if (arms_.empty()) throw ConfigError("fake clock: no arms");
  period_ = arms_[0]->period();
  for (const FakeArm* a : arms_)
    if (a->period() != period_) throw ConfigError("fake clock: the arms' control periods differ");
}

Status FakeClock::Tick() noexcept {
  Status worst = Status::kOk;
  for (FakeArm* a : arms_)
    if (a->Step() != Status::kOk) worst = Status::kFault;
  return worst;
}

}  // namespace s4c

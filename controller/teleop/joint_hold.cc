#include <s4c/controller/teleop/joint_hold.h>

#include <string>

namespace s4c {

JointHoldController::JointHoldController(const RobotModel& model, const PidGains& gains,
                                         const JointVector& q_ref, double period)
    : model_(model), ws_(model), pid_(gains, period), q_ref_(q_ref) {
  if (pid_.dof() != model.dof())
    throw ConfigError("hold controller: gains for " + std::to_string(pid_.dof()) +
                      " joints, model '" + model.name() + "' has " + std::to_string(model.dof()));
  if (q_ref.size() != model.dof() || !q_ref.allFinite())
    throw ConfigError("hold controller: reference pose: expected " + std::to_string(model.dof()) +
                      " finite values, found " + std::to_string(q_ref.size()));
  g_.setZero(model.dof());
  u_.setZero(model.dof());
}

JointHoldController::JointHoldController(const RobotModel& model, const PidGains& gains, const JointVector& q_ref,
                                         double period, const SupervisorConfig& supervisor)
    : JointHoldController(model, gains, q_ref, period) {
  supervisor_.emplace(supervisor, model.dof());
}

void JointHoldController::Reset(const ArmState&) noexcept {
  pid_.Reset();
  if (supervisor_) supervisor_->Reset();
  fault_ = Fault::kNone;
  fault_joint_ = -1;
  sequence_ = 0;
}

Status JointHoldController::Update(const ArmState& state, const Message*, JointVector* tau, Message* out) noexcept {
  tau->setZero(model_.dof());
  if (out) {
    out->sequence = ++sequence_;
    out->t = state.t;
    out->q = state.q;
    out->dq = state.dq;
    out->ddq.setZero(model_.dof());
    out->tau_ext.setZero(model_.dof());
  }
  if (fault_ != Fault::kNone) return Status::kFault;
  if (supervisor_ && supervisor_->CheckState(state) == Status::kFault) {
    fault_ = supervisor_->fault();
    fault_joint_ = supervisor_->fault_joint();
    return Status::kFault;
  }
  Status s = GravityTorque(model_, ws_, state.q, &g_);
  if (s == Status::kOk) s = pid_.Step(q_ref_, state.q, &u_);
  if (s == Status::kBadSize || s == Status::kNotFinite) {
    fault_ = Fault::kNonFiniteInput;
    return Status::kFault;
  }
  *tau = g_ + u_;
  if (!tau->allFinite()) {
    tau->setZero(model_.dof());
    fault_ = Fault::kNonFiniteOutput;
    return Status::kFault;
  }
  if (supervisor_) {
    const Status t = supervisor_->CheckTorque(tau);
    if (t == Status::kLimit && s == Status::kOk) s = Status::kLimit;
  }
  return s;
}

}  // namespace s4c

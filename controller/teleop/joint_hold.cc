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

Status JointHoldController::Update(const ArmState& state, JointVector* tau) noexcept {
  tau->setZero(model_.dof());
  Status s = GravityTorque(model_, ws_, state.q, &g_);
  if (s != Status::kOk) return s;
  s = pid_.Step(q_ref_, state.q, &u_);
  if (s == Status::kBadSize || s == Status::kNotFinite) return s;
  *tau = g_ + u_;
  return tau->allFinite() ? s : Status::kNotFinite;
}

}  // namespace s4c

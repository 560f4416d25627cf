#include <s4c/controller/teleop/supervisor.h>

#include <s4c/controller/model/robot_model.h>

#include <cmath>
#include <string>

namespace s4c {

SupervisorConfig SupervisorConfig::FromModel(const RobotModel& model) {
  SupervisorConfig s;
  s.torque_limit = model.effort_limits();
  s.lower = model.lower_limits();
  s.upper = model.upper_limits();
  s.velocity_limit.resize(model.dof());
  for (int k = 0; k < model.dof(); ++k) {
    // RobotModel refuses a controlled joint without positive finite limits (urdf_model.cc); a
    // default here would be a guard nobody chose.
    const double v = model.joints()[k].velocity_limit;
    if (!(v > 0) || !(s.torque_limit(k) > 0) || !std::isfinite(v) || !std::isfinite(s.torque_limit(k)))
      throw ModelError(model.source() + ": joint '" + model.joints()[k].name +
                       "': no positive finite effort and velocity limits for the supervisor");
    s.velocity_limit(k) = 1.5 * v;
  }
  return s;
}

void SupervisorConfig::FillFrom(const SupervisorConfig& d) {
  if (torque_limit.size() == 0) torque_limit = d.torque_limit;
  if (lower.size() == 0) lower = d.lower;
  if (upper.size() == 0) upper = d.upper;
  if (velocity_limit.size() == 0) velocity_limit = d.velocity_limit;
}

void SupervisorConfig::Validate(int dof) const {
  auto check = [dof](const JointVector& v, const char* name, bool positive) {
    const std::string field = std::string("supervisor: ") + name;
    if (v.size() != dof)
      throw FieldError(&v, field, "expected " + std::to_string(dof) + " values, found " + std::to_string(v.size()));
    for (int i = 0; i < dof; ++i)
      if (std::isnan(v(i)) || (positive && !(v(i) > 0)))
        throw FieldError(&v, field, std::string("expected a value ") + (positive ? "> 0" : "that is a number") +
                                        " at J" + std::to_string(i + 1) + ", found " + FormatNumber(v(i)), i);
  };
  check(torque_limit, "torque_limit", true);
  check(velocity_limit, "velocity_limit", true);
  check(lower, "lower", false);
  check(upper, "upper", false);
  for (int i = 0; i < dof; ++i)
    if (!(lower(i) < upper(i)))
      throw FieldError(&lower, "supervisor: lower", "must be below upper at joint " + std::to_string(i + 1), i);
  if (!(position_margin >= 0))
    throw FieldError(&position_margin, "supervisor: position_margin", "must be >= 0, found " + FormatNumber(position_margin));
}

const char* ToString(Fault f) noexcept {
  switch (f) {
    case Fault::kNone:
      return "none";
    case Fault::kNonFiniteInput:
      return "non-finite input";
    case Fault::kNonFiniteOutput:
      return "non-finite output";
    case Fault::kPositionLimit:
      return "position limit";
    case Fault::kVelocityLimit:
      return "velocity limit";
    case Fault::kLinkLost:
      return "link lost";
    case Fault::kArmFault:
      return "arm fault";
  }
  return "unknown";
}

SafetySupervisor::SafetySupervisor(const SupervisorConfig& config, int dof) : config_(config) { config.Validate(dof); }

void SafetySupervisor::Trip(Fault f, int joint) noexcept {
  if (fault_ != Fault::kNone) return;  // keep the first cause
  fault_ = f;
  fault_joint_ = joint;
}

void SafetySupervisor::Reset() noexcept {
  fault_ = Fault::kNone;
  fault_joint_ = -1;
  saturated_ = 0;
}

Status SafetySupervisor::CheckState(const ArmState& s) noexcept {
  const int n = static_cast<int>(config_.torque_limit.size());
  saturated_ = 0;  // a new cycle: nothing clamped yet
  if (s.q.size() != n || s.dq.size() != n || s.tau_cmd.size() != n) {
    Trip(Fault::kNonFiniteInput);
    return Status::kFault;
  }
  // An arm that holds (its backend faulted, e.g. an unstable simulation) runs no controller.
  if (s.status == Status::kFault) Trip(Fault::kArmFault);
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(s.q(i)) || !std::isfinite(s.dq(i)) || !std::isfinite(s.tau_cmd(i))) {
      Trip(Fault::kNonFiniteInput, i);
    } else if (s.q(i) < config_.lower(i) - config_.position_margin ||
               s.q(i) > config_.upper(i) + config_.position_margin) {
      Trip(Fault::kPositionLimit, i);
    } else if (std::fabs(s.dq(i)) > config_.velocity_limit(i)) {
      Trip(Fault::kVelocityLimit, i);
    }
  }
  return faulted() ? Status::kFault : Status::kOk;
}

Status SafetySupervisor::CheckTorque(JointVector* tau) noexcept {
  const int n = static_cast<int>(config_.torque_limit.size());
  saturated_ = 0;
  if (tau->size() != n) {
    Trip(Fault::kNonFiniteOutput);
    tau->setZero(n);
    return Status::kFault;
  }
  if (!tau->allFinite()) Trip(Fault::kNonFiniteOutput);
  if (faulted()) {
    tau->setZero();
    return Status::kFault;
  }
  return Saturate(tau, config_.torque_limit, &saturated_);
}

}  // namespace s4c

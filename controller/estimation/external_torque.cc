#include <s4c/controller/estimation/external_torque.h>

#include <cmath>
#include <string>

namespace s4c {

void AccelerationEstimatorConfig::Validate() const {
  if (!(derivative_bandwidth > 0) || !std::isfinite(derivative_bandwidth))
    throw FieldError(&derivative_bandwidth, "acceleration estimator: derivative_bandwidth",
                     "expected > 0 rad/s, found " + FormatNumber(derivative_bandwidth));
  if (!(low_pass > 0) || !std::isfinite(low_pass))
    throw FieldError(&low_pass, "acceleration estimator: low_pass", "expected > 0 rad/s, found " + FormatNumber(low_pass));
}

AccelerationEstimator::AccelerationEstimator(const AccelerationEstimatorConfig& c, double period, int dof)
    : derivative_((c.Validate(), c.derivative_bandwidth), 0.0, c.derivative_bandwidth, period, dof),
      low_pass_(FirstOrderFilter::LowPass(c.low_pass, period, dof)) {}

void AccelerationEstimator::Reset(const JointVector& dq) noexcept {
  derivative_.Reset(dq);
  low_pass_.Reset(JointVector::Zero(dq.size()));
}

const JointVector& AccelerationEstimator::Step(const JointVector& dq) noexcept {
  return low_pass_.Step(derivative_.Step(dq));
}

void EstimatorConfig::Validate() const {
  acceleration.Validate();
  if (!(acceleration_scale >= 0) || acceleration_scale > 1)
    throw FieldError(&acceleration_scale, "estimator: acceleration_scale",
                     "expected alpha in 0..1, found " + FormatNumber(acceleration_scale));
  if (!(output_low_pass >= 0) || !std::isfinite(output_low_pass))
    throw FieldError(&output_low_pass, "estimator: output_low_pass",
                     "expected >= 0 rad/s (0 disables), found " + FormatNumber(output_low_pass));
  if (!(observer_gain > 0) || !std::isfinite(observer_gain))
    throw FieldError(&observer_gain, "estimator: observer_gain", "expected > 0 1/s, found " + FormatNumber(observer_gain));
}

ExternalTorqueEstimator::ExternalTorqueEstimator(const RobotModel& model, const DynamicParameters& params,
                                                 const EstimatorConfig& config, double period)
    : model_(model),
      params_(params),
      config_((config.Validate(), config)),
      T_(period),
      ws_(model),
      acceleration_(config.acceleration, period, model.dof()),
      output_(FirstOrderFilter::LowPass(config.output_low_pass > 0 ? config.output_low_pass : 1.0, period,
                                        model.dof())),
      filter_output_(config.output_low_pass > 0) {
  const int n = model.dof();
  for (JointVector* v : {&ddq_, &model_tau_, &raw_, &tau_ext_, &zero_, &p0_, &integral_, &r_, &bias_, &coriolis_})
    v->setZero(n);
  M_.setZero(n, n);
  M_prev_.setZero(n, n);
}

Status ExternalTorqueEstimator::Reset(const JointVector& q, const JointVector& dq) noexcept {
  acceleration_.Reset(dq);
  ddq_.setZero(model_.dof());
  tau_ext_.setZero(model_.dof());
  output_.Reset(tau_ext_);
  const Status s = MassMatrix(model_, params_, ws_, q, &M_);
  M_prev_ = M_;
  p0_ = M_ * dq;
  integral_.setZero(model_.dof());
  r_.setZero(model_.dof());
  primed_ = s == Status::kOk;
  return s;
}

Status ExternalTorqueEstimator::Update(const JointVector& q, const JointVector& dq,
                                       const JointVector& tau_cmd) noexcept {
  const int n = model_.dof();
  if (q.size() != n || dq.size() != n || tau_cmd.size() != n) return Status::kBadSize;
  if (!q.allFinite() || !dq.allFinite() || !tau_cmd.allFinite()) return Status::kNotFinite;
  if (!primed_) {
    const Status s = Reset(q, dq);
    if (s != Status::kOk) return s;
  }
  ddq_ = acceleration_.Step(dq);
  Status s;
  if (config_.kind == EstimatorKind::kInverseDynamics) {
    // eq. 23: tau_ext = tau - Y_b(q, dq, alpha ddq) pi_b.
    const JointVector scaled = config_.acceleration_scale * ddq_;
    s = InverseDynamics(model_, params_, ws_, q, dq, scaled, &model_tau_);
    if (s != Status::kOk) return s;
    raw_ = tau_cmd - model_tau_;
  } else {
    // Momentum observer: dp/dt = tau_cmd - tau_ext + dM/dt dq - bias, bias = C dq + g + drive terms.
    s = MassMatrix(model_, params_, ws_, q, &M_);
    if (s != Status::kOk) return s;
    s = InverseDynamics(model_, params_, ws_, q, dq, zero_, &bias_);
    if (s != Status::kOk) return s;
    coriolis_ = ((M_ - M_prev_) / T_) * dq;  // dM/dt dq by a backward difference
    M_prev_ = M_;
    integral_ += T_ * (tau_cmd + coriolis_ - bias_ + r_);
    r_ = config_.observer_gain * (M_ * dq - p0_ - integral_);
    raw_ = -r_;
    // The model torque at alpha ddq_hat from the same pieces (inverse dynamics is M ddq + bias),
    // so that a feed-forward at the arm's own state needs no third dynamics pass.
    model_tau_ = bias_ + M_ * (config_.acceleration_scale * ddq_);
  }
  tau_ext_ = filter_output_ ? output_.Step(raw_) : raw_;
  return tau_ext_.allFinite() ? Status::kOk : Status::kNotFinite;
}

}  // namespace s4c

#include <s4c/controller/teleop/arm_side.h>

#include <algorithm>
#include <cmath>

namespace s4c {

namespace {
bool FourChannel(Architecture a) { return a == Architecture::k4cGC || a == Architecture::k4cDC; }
bool DynamicsCompensated(Architecture a) { return a == Architecture::k2cDC || a == Architecture::k4cDC; }
}  // namespace

Architecture ParseArchitecture(const std::string& name) {
  Architecture a;
  if (!TryParseEnum(name, &a))
    throw ConfigError("controller: unknown architecture '" + name + "' (expected one of " +
                      EnumNameList<Architecture>() + ")");
  return a;
}

const char* ToString(Architecture a) noexcept { return EnumToString(a); }

JointVector GroupLoggedKd() {
  JointVector kd(4);
  kd << 10, 6, 3.3, 0.8;  // the leader's config.txt of the group's runs
  return kd;
}

void ArmSideConfig::ApplyImplementation(Implementation i) {
  implementation = i;
  const bool group = i == Implementation::kGroup;
  feedforward_at = group ? FeedForwardAt::kOwnArm : FeedForwardAt::kOtherArm;
  estimate_from = group ? EstimateFrom::kLastOutput : EstimateFrom::kReportedTorque;
  gravity = group ? GravityFrom::kArmModel : GravityFrom::kIdentified;
  estimator.output_low_pass = group ? 0.0 : EstimatorConfig{}.output_low_pass;
  const JointVector kd = group ? GroupLoggedKd() : PidGains::PaperTableII().kd;
  // Only where the gains are the four joints the presets are written for; Validate names a
  // size mismatch otherwise.
  if (gains.kd.size() == kd.size()) gains.kd = kd;
}

void ArmSideConfig::Validate(int dof) const {
  gains.Validate(dof);
  if (!(force_gain >= 0) || force_gain > 1)
    throw FieldError(&force_gain, "controller: force_gain", "expected Cf in 0..1, found " + FormatNumber(force_gain));
  if (!(assist_gain >= 0) || assist_gain > 1)
    throw FieldError(&assist_gain, "controller: assist_gain", "expected K in 0..1, found " + FormatNumber(assist_gain));
  link_policy.Validate(dof, "controller: link_policy: ");
  estimator.Validate();
}

ArmSide::ArmSide(const RobotModel& model, const DynamicParameters& params, const ArmSideConfig& config,
                 double period)
    : model_(model),
      params_(params),
      config_((config.Validate(model.dof()), config)),
      period_(period),
      ws_(model),
      estimator_(model, params, config.estimator, period),
      pid_(config.gains, period),
      supervisor_(config.supervisor, model.dof()),
      life_(config.link_policy, model.dof()),
      passivity_(model.dof(), period) {
  const int n = model.dof();
  for (JointVector* v : {&target_, &base_, &u_, &tau_h_, &tau_e_, &zero_, &scaled_, &gravity_, &own_gravity_,
                         &last_tau_, &last_q_, &last_dq_})
    v->setZero(n);
  other_.q.setZero(n);
  other_.dq.setZero(n);
  other_.ddq.setZero(n);
  other_.tau_ext.setZero(n);
  other_.energy_in.setZero(n);
}

void ArmSide::Reset(const ArmState& s) noexcept {
  estimator_.Reset(s.q, s.dq);
  pid_.Reset();
  supervisor_.Reset();
  heard_ = false;
  peer_status_ = Status::kOk;
  round_trip_ = -1.0;
  echo_sequence_ = 0;
  echo_t_ = echo_taken_at_ = 0.0;
  life_.Reset(s.t, s.q);
  passivity_.Reset(s.q);
  last_q_ = s.q;
  last_dq_ = s.dq;
  sequence_ = 0;
  last_tau_.setZero(model_.dof());
}

Status ArmSide::Update(const ArmState& own, const Message* other, JointVector* tau, Message* out) noexcept {
  const int n = model_.dof();
  tau->setZero(n);
  Status status = supervisor_.CheckState(own);
  if (status == Status::kOk) {
    const bool own_output = config_.estimate_from == EstimateFrom::kLastOutput;
    const Status e = estimator_.Update(own.q, own.dq, own_output ? last_tau_ : own.tau_cmd);
    if (e != Status::kOk) {
      supervisor_.Trip(Fault::kNonFiniteInput);
      status = Status::kFault;
    }
  }
  if (status == Status::kOk) {
    last_q_ = own.q;  // finite: CheckState passed
    last_dq_ = own.dq;
  }
  // The other side: take a fresh, complete, finite message.
  bool taken = false;
  if (other && other->q.size() == n && other->dq.size() == n && other->ddq.size() == n &&
      other->tau_ext.size() == n && (other->energy_in.size() == n || other->energy_in.size() == 0) &&
      other->q.allFinite() && other->dq.allFinite() && other->ddq.allFinite() && other->tau_ext.allFinite() &&
      other->energy_in.allFinite()) {
    other_ = *other;
    if (other_.energy_in.size() == 0) other_.energy_in.setZero(n);  // a sender that does not observe
    heard_ = taken = true;
    peer_status_ = other->status;
    echo_sequence_ = other->sequence;
    echo_t_ = other->t;
    echo_taken_at_ = own.t;
    if (other->echo_sequence > 0) {
      const double rtt = own.t - other->echo_t - other->echo_hold;
      if (std::isfinite(rtt) && rtt >= 0) round_trip_ = rtt;
    }
  }
  PeerView view;
  view.received = taken;
  view.heard_ever = heard_;
  view.status = peer_status_;
  view.delay = round_trip_ >= 0 ? 0.5 * round_trip_ : -1.0;
  // How long the peer had gone without a message of this side when it last said so (its hold),
  // plus how long this side has had that word. Not the travel of the word itself: the delay is
  // judged on its own (max_delay), and counting it here too made every one-way delay above the
  // timeout (20 ms) unlinkable, below the policy's 50 ms max_delay (tests/e2e, a 30 ms relay).
  if (heard_ && other_.echo_sequence > 0) view.echo_age = other_.echo_hold + (own.t - echo_taken_at_);
  if (heard_) view.pose_gap = (other_.q - last_q_).cwiseAbs().maxCoeff();
  life_.Update(own.t, last_q_, view);
  // The coupling: 1 while linked (the law exactly), 0 while holding or moving to the sync pose,
  // in between while ramping in or out.
  const double c = life_.coupling();
  const bool coupled = c > 0;

  if (status == Status::kOk) {
    const Architecture a = config_.architecture;
    const bool leader = config_.role == Role::kLeader;
    const JointVector& own_ext = estimator_.tau_ext();
    if (coupled) {
      tau_h_ = leader ? JointVector(-own_ext) : JointVector(-other_.tau_ext);
      tau_e_ = leader ? other_.tau_ext : own_ext;
    } else {
      tau_h_.setZero(n);
      tau_e_.setZero(n);
    }
    Status s;
    const bool at_other = config_.feedforward_at == FeedForwardAt::kOtherArm;
    const bool arm_gravity = config_.gravity == GravityFrom::kArmModel;
    const bool dc = coupled && DynamicsCompensated(a);
    const JointVector& q_x = at_other ? other_.q : own.q;  // where ff is evaluated
    if (dc && !at_other) {
      base_ = estimator_.model_torque();  // ff at the own state is the estimator's model torque
      s = Status::kOk;
    } else if (dc) {
      scaled_ = config_.estimator.acceleration_scale * other_.ddq;
      s = InverseDynamics(model_, params_, ws_, other_.q, other_.dq, scaled_, &base_);
    } else if (!arm_gravity) {
      s = InverseDynamics(model_, params_, ws_, own.q, zero_, zero_, &base_);  // g(q) = Y_b(q, 0, 0) pi_b
    } else {
      base_.setZero(n);
      s = Status::kOk;
    }
    if (s == Status::kOk && arm_gravity) {
      // libbarrett's gravity compensation of the own arm always; the dynamics-compensated laws
      // add what their model has beyond its own gravity, at the state it is evaluated at.
      if (dc) {
        s = InverseDynamics(model_, params_, ws_, q_x, zero_, zero_, &gravity_);
        base_ -= gravity_;
      }
      if (s == Status::kOk) s = GravityTorque(model_, ws_, own.q, &gravity_);
      base_ += gravity_;
    }
    // The own gravity compensation: the hold's torque the ramp blends from, and the local part
    // of the command the passivity observer leaves out of the channel. Without the dynamics
    // term base_ is exactly it, and with libbarrett-style gravity gravity_ already holds it.
    if (s == Status::kOk && coupled) {
      if (!dc)
        own_gravity_ = base_;
      else if (arm_gravity)
        own_gravity_ = gravity_;
      else
        s = InverseDynamics(model_, params_, ws_, own.q, zero_, zero_, &own_gravity_);
    }
    if (s == Status::kOk && coupled && c < 1) base_ = own_gravity_ + c * (base_ - own_gravity_);  // ramping
    if (!coupled)
      target_ = life_.target();
    else if (c < 1)
      target_ = (1.0 - c) * life_.target() + c * other_.q;
    const Status p = pid_.Step(coupled && c >= 1 ? other_.q : target_, own.q, &u_);
    if (s != Status::kOk || (p != Status::kOk && p != Status::kLimit)) {
      supervisor_.Trip(Fault::kNonFiniteOutput);
      status = Status::kFault;
    } else {
      *tau = base_ + u_;
      if (coupled) {
        // c * x is x exactly at c = 1: linked, the law is unchanged by the coupling.
        if (FourChannel(a)) *tau += c * (leader ? JointVector(-config_.force_gain * tau_e_) : JointVector(config_.force_gain * tau_h_));
        if (leader && a == Architecture::k2cGCFF) *tau += c * (config_.assist_gain * tau_h_);
        if (leader && a == Architecture::k2cGCLFB) *tau += c * (config_.assist_gain * (tau_h_ - tau_e_));
      }
      // Before the limits: the passivity controller only scales channel torque toward zero.
      passivity_.Update(own_gravity_, own.q, own.dq, heard_ ? &other_.energy_in : nullptr, coupled,
                        config_.passivity.controller, tau);
      const Status t = supervisor_.CheckTorque(tau);
      status = t == Status::kFault ? Status::kFault
                                   : (!life_.linked() ? Status::kLinkLost
                                                      : (t == Status::kLimit || p == Status::kLimit ? Status::kLimit : Status::kOk));
    }
  }
  if (status == Status::kFault) tau->setZero(n);
  passivity_.Applied(*tau, own_gravity_);  // charged only if this cycle was coupled
  last_tau_ = *tau;

  out->sequence = ++sequence_;
  out->t = own.t;
  out->status = status;
  out->echo_sequence = echo_sequence_;
  out->echo_t = echo_t_;
  out->echo_hold = echo_sequence_ ? own.t - echo_taken_at_ : 0.0;
  // A faulted side's measurement may be what faulted (NaN): it sends its last finite one, so
  // the fault itself reaches the other side (a packet with NaN would be refused).
  const bool measured = own.q.size() == n && own.dq.size() == n && own.q.allFinite() && own.dq.allFinite();
  out->q = measured ? own.q : last_q_;
  out->dq = measured ? own.dq : last_dq_;
  // A faulted side's estimator has stopped: it sends no acceleration and no force, so the other
  // side does not keep applying a stale one.
  out->ddq = estimator_.ddq();
  out->tau_ext = estimator_.tau_ext();
  out->energy_in = passivity_.energy_in();
  if (status == Status::kFault) {
    out->ddq.setZero(n);
    out->tau_ext.setZero(n);
  }
  return status;
}

}  // namespace s4c

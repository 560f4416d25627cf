#include <s4c/controller/teleop/link_life.h>

#include <algorithm>
#include <cmath>

namespace s4c {

const char* ToString(LinkState s) noexcept { return EnumToString(s); }

double Smoothstep5(double u) noexcept {
  if (!(u > 0)) return 0.0;
  if (u >= 1) return 1.0;
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}

LinkPolicy LinkPolicy::DeploymentDefaults() {
  LinkPolicy p;
  p.steady_time = 0.2;
  p.pose_tolerance = 0.05;
  p.ramp_in = 0.5;
  return p;
}

void LinkPolicy::Validate(int dof, const std::string& prefix) const {
  auto positive = [&](const double& v, const char* key) {
    if (!(v > 0) || !std::isfinite(v))
      throw FieldError(&v, prefix + key, "expected a finite value > 0 s, found " + FormatNumber(v));
  };
  auto non_negative = [&](const double& v, const char* key, const char* unit) {
    if (!(v >= 0) || !std::isfinite(v))
      throw FieldError(&v, prefix + key, std::string("expected a finite value >= 0 ") + unit + ", found " + FormatNumber(v));
  };
  positive(timeout, "timeout");
  positive(max_delay, "max_delay");
  non_negative(steady_time, "steady_time", "s");
  non_negative(ramp_in, "ramp_in", "s");
  non_negative(ramp_out, "ramp_out", "s");
  non_negative(sync_min_time, "sync_min_time", "s");
  if (!(pose_tolerance > 0))
    throw FieldError(&pose_tolerance, prefix + "pose_tolerance", "expected > 0 rad (.inf: no check), found " + FormatNumber(pose_tolerance));
  if (!(sync_speed > 0) || !std::isfinite(sync_speed))
    throw FieldError(&sync_speed, prefix + "sync_speed", "expected a finite value > 0 rad/s, found " + FormatNumber(sync_speed));
  if (sync_pose.size() != 0 && sync_pose.size() != dof)
    throw FieldError(&sync_pose, prefix + "sync_pose",
                     "expected " + std::to_string(dof) + " joint positions (or none), found " + std::to_string(sync_pose.size()));
  if (!sync_pose.allFinite()) throw FieldError(&sync_pose, prefix + "sync_pose", "expected finite joint positions");
}

LinkLife::LinkLife(const LinkPolicy& policy, int dof) : policy_((policy.Validate(dof), policy)), dof_(dof) {
  for (JointVector* v : {&target_, &sync_from_, &sync_to_, &reset_pose_}) v->setZero(dof);
}

void LinkLife::Enter(LinkState s, double t) noexcept {
  if (s == state_) return;
  state_ = s;
  t_state_ = t;
  s_from_ = s_;
  ++transitions_;
  last_transition_ = t;
}

void LinkLife::StartSync(double t, const JointVector& from) noexcept {
  sync_from_ = from;
  sync_to_ = policy_.sync_pose.size() == dof_ ? policy_.sync_pose : reset_pose_;
  // A quintic's peak speed is 15/8 of its mean.
  const double distance = (sync_to_ - sync_from_).cwiseAbs().maxCoeff();
  sync_duration_ = distance > 0 ? std::max(policy_.sync_min_time, 1.875 * distance / policy_.sync_speed) : 0.0;
  Enter(LinkState::kSync, t);
  t_state_ = t;  // also when already syncing: the new move starts now
  target_ = sync_from_;
}

void LinkLife::Reset(double t, const JointVector& q) noexcept {
  state_ = LinkState::kSync;
  s_ = s_from_ = 0.0;
  requested_ = healthy_ = hearing_ = false;
  last_heard_ = -1e300;
  healthy_since_ = t;
  transitions_ = 0;
  last_transition_ = t;
  reset_pose_ = q;
  StartSync(t, q);
  transitions_ = 0;
}

void LinkLife::Update(double t, const JointVector& q, const PeerView& peer) noexcept {
  constexpr double kEps = 1e-9;  // cycle times are sums of periods: compare with slack
  if (peer.received) last_heard_ = t;
  hearing_ = peer.heard_ever && t - last_heard_ <= policy_.timeout + kEps;
  const bool delay_ok = peer.delay < 0 ? policy_.steady_time == 0 : peer.delay <= policy_.max_delay + kEps;
  const bool heard_back = peer.echo_age < 0 ? policy_.steady_time == 0 : peer.echo_age <= policy_.timeout + kEps;
  const bool healthy = hearing_ && heard_back && peer.status != Status::kFault && delay_ok;
  if (healthy && !healthy_) healthy_since_ = t;
  healthy_ = healthy;
  const bool steady = healthy_ && t - healthy_since_ >= policy_.steady_time - kEps;
  const bool peer_unlinked = hearing_ && peer.status == Status::kLinkLost;
  const bool close = peer.pose_gap <= policy_.pose_tolerance;
  const bool may_link = steady && close && (policy_.relink == Relink::kAuto || requested_);

  // Losses first: a linked side lets go as soon as the peer is unhealthy.
  if (linked() && !healthy_) {
    Enter(LinkState::kHold, t);
    target_ = q;
  }
  switch (state_) {
    case LinkState::kSync: {
      const double u = sync_duration_ > 0 ? (t - t_state_) / sync_duration_ : 1.0;
      target_ = sync_from_ + Smoothstep5(u) * (sync_to_ - sync_from_);
      if (u >= 1.0 - kEps) {
        target_ = sync_to_;
        Enter(LinkState::kReady, t);
        if (may_link) Enter(LinkState::kRamp, t);
      }
      break;
    }
    case LinkState::kReady:
      if (may_link) Enter(LinkState::kRamp, t);
      break;
    case LinkState::kHold:
      if (may_link) {
        Enter(LinkState::kRamp, t);
      } else if (steady && !close && peer_unlinked &&
                 (policy_.relink == Relink::kAuto || requested_)) {
        StartSync(t, target_);  // both sides apart and holding: meet at the sync pose
      }
      break;
    case LinkState::kRamp:
    case LinkState::kLinked:
      break;
  }
  // The coupling follows the state, continuously.
  if (state_ == LinkState::kRamp) {
    const double u = policy_.ramp_in > 0 ? (t - t_state_) / policy_.ramp_in : 1.0;
    s_ = s_from_ + (1.0 - s_from_) * Smoothstep5(u);
    if (u >= 1.0 - kEps) {
      s_ = 1.0;
      Enter(LinkState::kLinked, t);
      requested_ = false;
    }
  } else if (state_ == LinkState::kLinked) {
    s_ = 1.0;
  } else {
    const double u = policy_.ramp_out > 0 ? (t - last_transition_) / policy_.ramp_out : 1.0;
    s_ = s_ > 0 ? s_from_ * (1.0 - Smoothstep5(u)) : 0.0;
  }
}

}  // namespace s4c

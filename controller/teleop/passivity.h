#pragma once
// Time-domain passivity of the bilateral channel under delay: one side's passivity observer and
// passivity controller, per joint (Hannaford and Ryu 2002; the time-delay power network of Ryu,
// Artigas and Preusche 2010).
//
// The channel is everything between the two arms' joint ports: both controllers' coupling
// terms (PID on the other arm's pose, the four-channel force terms, the assist terms, the
// feed-forward evaluated at the other arm's state) and the link. At each side's port joint i
// the channel applies the torque tau_c = tau - g(q) (the side's command less its own gravity
// compensation, which is local and conservative) and the arm moves at dq. The power the
// channel puts into the arm is p = tau_c dq; it splits into
//   E_in(k)  = sum dt max(0, -p)   (energy the arm put into the channel at this port)
//   E_out(k) = sum dt max(0,  p)   (energy the channel gave out at this port).
// Each side sends its E_in with every message. Energy that enters at one port can only leave at
// the other after the link's delay, so the channel is passive if at each side
//   W(k) = E_in_peer(k - D) - E_out(k) >= 0,
// with E_in_peer the newest value received; then E_in_l + E_in_f - E_out_l - E_out_f >= 0 for
// any delay, jitter or loss (the inputs only grow, so a late value is a smaller one).
//
// The passivity controller keeps W >= 0 by a variable damping on the side that would otherwise
// give out more than it was given: when this cycle's output p dt would take W below zero, the
// joint's channel torque is replaced by tau_c - alpha dq with alpha = (-W_candidate) / (dt dq^2),
// which dissipates exactly the excess. alpha dq is at most tau_c (the excess is at most this
// cycle's output once W was non-negative), so the damping only scales the channel torque toward
// zero: it never reverses it, never raises it, and never divides by a vanishing velocity.
//
// The observer runs only while the side is coupled (the channel exists); the counters keep
// their values across a hold and a relink. Real-time safe: no allocation after construction.

#include <s4c/controller/common.h>
#include <s4c/controller/serialize.h>

namespace s4c {

struct PassivityConfig {
  /// The passivity controller: false (default) leaves the law as the paper states it and only
  /// observes; true enforces W >= 0 at every joint of this side.
  bool controller = false;

  /// The `passivity:` block of a scenario's `controller:` block or of a deployment file.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("controller", &controller);  // on: dissipate what the observer finds generated
  }
};

class PassivityObserver {
 public:
  explicit PassivityObserver(int dof, double period);

  /// One cycle at one side. `tau` is the side's command, `gravity` its own gravity
  /// compensation in it, `dq` the measured velocity, `peer_in` the newest E_in received from
  /// the other side (per joint, or null if none yet). While `coupled`, accounts the port's
  /// power and, with the controller on, scales the channel part of `tau` where W would go
  /// negative. Not coupled: changes nothing. Real-time safe.
  void Update(const JointVector& gravity, const JointVector& dq, const JointVector* peer_in, bool coupled,
              bool enforce, JointVector* tau) noexcept;
  /// Counters back to zero (a new run).
  void Reset() noexcept;

  const JointVector& energy_in() const noexcept { return in_; }    ///< E_in per joint [J]
  const JointVector& energy_out() const noexcept { return out_; }  ///< E_out per joint [J]
  const JointVector& peer_in() const noexcept { return peer_; }    ///< E_in of the peer, newest [J]
  /// W = E_in_peer - E_out per joint [J]: what this side may still give out.
  const JointVector& observed() const noexcept { return observed_; }
  /// Energy the controller has dissipated at each joint [J].
  const JointVector& dissipated() const noexcept { return dissipated_; }
  /// The damping alpha applied this cycle per joint [N m s/rad] (0: none).
  const JointVector& damping() const noexcept { return damping_; }

 private:
  double period_;
  JointVector in_, out_, peer_, observed_, dissipated_, damping_;
};

}  // namespace s4c

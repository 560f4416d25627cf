#pragma once
// Time-domain passivity of the bilateral channel under delay: one side's passivity observer and
// passivity controller, per joint (Hannaford and Ryu 2002; the time-delay power network of Ryu,
// Artigas and Preusche 2010).
//
// The channel is everything between the two arms' joint ports: both controllers' coupling
// terms (PID on the other arm's pose, the four-channel force terms, the assist terms, the
// feed-forward evaluated at the other arm's state) and the link. At each side's port joint i
// the channel applies the torque tau_c = tau - g(q) (the side's command less its own gravity
// compensation, which is local and conservative). A command is held over the cycle that follows
// it, so the work the channel did on the arm in that cycle is exactly tau_c(k-1) (q(k) - q(k-1)),
// from two encoder readings: no velocity filter's lag enters the balance. (The WAM's velocity,
// a backward difference low-passed at 180 rad/s, lags a 10 Hz oscillation by about 23 degrees;
// a balance on it let the channel pump the leader's J4 into its velocity guard at 50 ms.) The
// net work of each window of kWindowCycles cycles splits into
//   E_in(k)  = sum max(0, -work)   (energy the arm put into the channel at this port)
//   E_out(k) = sum max(0,  work)   (energy the channel gave out at this port).
// Each side sends its E_in with every message. Energy that enters at one port can only leave at
// the other after the link's delay, so the channel is passive if at each side
//   W(k) = E_in_peer(k - D) - E_out(k) >= 0,
// with E_in_peer the newest value received; then E_in_l + E_in_f - E_out_l - E_out_f >= 0 for
// any delay, jitter or loss (the inputs only grow, so a late value is a smaller one).
//
// The passivity controller keeps W >= 0 by a variable damping on the side that would otherwise
// give out more than it was given. This cycle's work is predicted as tau_c dq dt from the
// measured velocity (filtered, so it resolves slow motion below one encoder count per cycle,
// which a position difference reads as 0 or 1 count); where it would take W below zero, the
// joint's channel torque becomes tau_c - alpha dq with alpha = excess / (dt dq^2), which
// dissipates the predicted excess exactly. alpha dq is at most tau_c, so the damping only
// scales the channel torque toward zero: it never reverses it, never raises it, and never
// divides by a vanishing velocity. What the prediction misses (the velocity changes within the
// cycle, the filter's lag) is in the exact balance afterwards: W goes below zero only by
// mispredicted work, and while it is below, every output it can foresee is cut. Torque that
// absorbs energy is never cut, even in deficit: it is this side's input, the budget the other
// side gives back from (cutting it too would decouple both sides for good).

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
  /// Work is booked into E_in and E_out as the net of windows of this many cycles (50 ms), so
  /// that motion back and forth within a window books its net only: an encoder dithering by a
  /// count, or the leader's J2 chattering by two counts at about 40 Hz under a 50 N m channel
  /// torque (seen at 50 ms delay), would otherwise book equal spurious input at this side and
  /// output at the other. Until booked, a window's output already counts against W, its input
  /// not yet: the window only ever makes the controller more careful.
  static constexpr int kWindowCycles = 25;

  explicit PassivityObserver(int dof, double period);

  /// One cycle at one side. `tau` is the side's command, `gravity` its own gravity
  /// compensation in it, `q` and `dq` the measured position and velocity, `peer_in` the newest
  /// E_in received from the
  /// other side (per joint, or null if none yet). Accounts the work of the last cycle's channel
  /// torque; while `coupled` and with `enforce`, scales the channel part of `tau` where W would
  /// go negative. Not coupled: no channel torque this cycle, `tau` unchanged. Real-time safe.
  void Update(const JointVector& gravity, const JointVector& q, const JointVector& dq, const JointVector* peer_in, bool coupled,
              bool enforce, JointVector* tau) noexcept;
  /// The torque this side applied in the end (after the supervisor's limits; zero after a
  /// fault), whose channel part the next cycle's balance charges. Real-time safe.
  void Applied(const JointVector& tau, const JointVector& gravity) noexcept;
  /// Counters back to zero (a new run) from the position `q`.
  void Reset(const JointVector& q) noexcept;

  const JointVector& energy_in() const noexcept { return in_; }    ///< E_in per joint [J]
  const JointVector& energy_out() const noexcept { return out_; }  ///< E_out per joint [J]
  const JointVector& peer_in() const noexcept { return peer_; }    ///< E_in of the peer, newest [J]
  /// W = E_in_peer - E_out - the window's output not yet booked, per joint [J]: what this side
  /// may still give out.
  const JointVector& observed() const noexcept { return observed_; }
  /// Energy the controller has dissipated at each joint [J].
  const JointVector& dissipated() const noexcept { return dissipated_; }
  /// The damping alpha applied this cycle per joint [N m s/rad] (0: none).
  const JointVector& damping() const noexcept { return damping_; }

 private:
  double period_;
  JointVector in_, out_, peer_, observed_, dissipated_, damping_;
  JointVector q_prev_, channel_prev_;  // the last cycle's position and applied channel torque
  JointVector pending_;                // net work of the window so far
  int window_ = 0;                     // cycles into the window
  bool coupled_ = false;
};

}  // namespace s4c

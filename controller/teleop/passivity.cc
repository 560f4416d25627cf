#include <s4c/controller/teleop/passivity.h>

#include <algorithm>

namespace s4c {

PassivityObserver::PassivityObserver(int dof, double period) : period_(period) {
  for (JointVector* v : {&in_, &out_, &peer_, &observed_, &dissipated_, &damping_, &q_prev_, &channel_prev_, &pending_})
    v->setZero(dof);
}

void PassivityObserver::Reset(const JointVector& q) noexcept {
  for (JointVector* v : {&in_, &out_, &peer_, &observed_, &dissipated_, &damping_, &channel_prev_, &pending_}) v->setZero();
  window_ = 0;
  coupled_ = false;
  if (q.size() == q_prev_.size()) q_prev_ = q;
}

void PassivityObserver::Update(const JointVector& gravity, const JointVector& q, const JointVector& dq, const JointVector* peer_in,
                               bool coupled, bool enforce, JointVector* tau) noexcept {
  damping_.setZero();
  coupled_ = coupled;
  // The inputs only grow: a smaller value (reordered, or the peer restarted) is not taken, which
  // can only make this side more careful.
  if (peer_in && peer_in->size() == peer_.size())
    for (int i = 0; i < peer_.size(); ++i)
      if ((*peer_in)[i] > peer_[i]) peer_[i] = (*peer_in)[i];
  const bool book = ++window_ >= kWindowCycles;
  if (book) window_ = 0;
  for (int i = 0; i < in_.size(); ++i) {
    // The exact work of last cycle's channel torque, held over the cycle, joins the window's.
    pending_[i] += channel_prev_[i] * (q[i] - q_prev_[i]);
    q_prev_[i] = q[i];
    if (book) {
      if (pending_[i] > 0)
        out_[i] += pending_[i];
      else
        in_[i] -= pending_[i];
      pending_[i] = 0;
    }
    // What this side may still give out: output not yet booked counts already, input not yet.
    const double budget = peer_[i] - out_[i] - std::max(0.0, pending_[i]);
    observed_[i] = budget;
    if (!coupled) {
      channel_prev_[i] = 0;
      continue;
    }
    double channel = (*tau)[i] - gravity[i];
    const double ahead = dq[i] * period_;
    const double predicted = channel * ahead;  // this cycle's work if the velocity holds
    if (enforce && predicted > budget && predicted > 0) {
      // Remove the predicted excess, at most the whole predicted output: tau_c -> tau_c (1 - r).
      const double removed = std::min(predicted - budget, predicted);
      channel *= 1.0 - removed / predicted;
      (*tau)[i] = gravity[i] + channel;
      damping_[i] = removed * period_ / (ahead * ahead);  // alpha = removed / (dt v^2), v = dq
      dissipated_[i] += removed;
    }
    channel_prev_[i] = channel;
  }
}

void PassivityObserver::Applied(const JointVector& tau, const JointVector& gravity) noexcept {
  if (coupled_ && tau.size() == channel_prev_.size() && gravity.size() == channel_prev_.size())
    channel_prev_ = tau - gravity;
}

}  // namespace s4c

#include <s4c/controller/teleop/passivity.h>

#include <algorithm>
#include <cmath>

namespace s4c {

PassivityObserver::PassivityObserver(int dof, double period) : period_(period) {
  for (JointVector* v : {&in_, &out_, &peer_, &observed_, &dissipated_, &damping_}) v->setZero(dof);
}

void PassivityObserver::Reset() noexcept {
  for (JointVector* v : {&in_, &out_, &peer_, &observed_, &dissipated_, &damping_}) v->setZero();
}

void PassivityObserver::Update(const JointVector& gravity, const JointVector& dq, const JointVector* peer_in,
                               bool coupled, bool enforce, JointVector* tau) noexcept {
  damping_.setZero();
  // The inputs only grow: a smaller value (reordered, or the peer restarted) is not taken, which
  // can only make this side more careful.
  if (peer_in && peer_in->size() == peer_.size())
    for (int i = 0; i < peer_.size(); ++i)
      if ((*peer_in)[i] > peer_[i]) peer_[i] = (*peer_in)[i];
  if (!coupled) {
    observed_ = peer_ - out_;
    return;
  }
  const double dt = period_;
  for (int i = 0; i < in_.size(); ++i) {
    const double channel = (*tau)[i] - gravity[i];
    const double power = channel * dq[i];
    if (power <= 0) {
      in_[i] -= power * dt;
      continue;
    }
    const double given = power * dt;
    const double excess = out_[i] + given - peer_[i];
    if (enforce && excess > 0) {
      // Remove exactly the excess, at most this cycle's whole output: tau_c -> tau_c (1 - r).
      const double removed = std::min(excess, given);
      const double r = removed / given;
      (*tau)[i] = gravity[i] + channel * (1.0 - r);
      damping_[i] = removed / (dt * dq[i] * dq[i]);
      dissipated_[i] += removed;
      out_[i] += given - removed;
    } else {
      out_[i] += given;
    }
  }
  observed_ = peer_ - out_;
}

}  // namespace s4c

#include <s4c/controller/estimation/filters.h>

#include <cmath>
#include <string>

namespace s4c {

FirstOrderFilter::FirstOrderFilter(double a, double b, double c, double T, int size)
    : a_(a), b_(b), c_(c), T_(T) {
  if (!(T > 0) || !std::isfinite(T))
    throw ConfigError("filter: expected a period T > 0, found " + std::to_string(T));
  if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(c) || c < 0)
    throw ConfigError("filter: expected finite a, b and c >= 0");
  if (size < 0 || size > kMaxDof)
    throw ConfigError("filter: size " + std::to_string(size) + " outside 0.." +
                      std::to_string(kMaxDof));
  x_prev_.setZero(size);
  y_.setZero(size);
}

FirstOrderFilter FirstOrderFilter::LowPass(double omega, double T, int size) {
  if (!(omega > 0)) throw ConfigError("low-pass: expected a cutoff > 0 rad/s, found " +
                                      std::to_string(omega));
  return FirstOrderFilter(0.0, omega, omega, T, size);
}

void FirstOrderFilter::Reset(const JointVector& x) noexcept {
  x_prev_ = x;
  // Steady state of H for constant x: H(0) = b / c (0 if c = 0, a pure integrator-free case).
  y_ = c_ > 0 ? JointVector(x * (b_ / c_)) : JointVector(JointVector::Zero(x.size()));
  primed_ = true;
}

const JointVector& FirstOrderFilter::Step(const JointVector& x) noexcept {
  if (!primed_) Reset(x);
  y_ = (y_ + a_ * (x - x_prev_) + (b_ * T_) * x) / (1.0 + c_ * T_);
  x_prev_ = x;
  return y_;
}

BackwardDifferenceVelocity::BackwardDifferenceVelocity(double cutoff, double T, int size)
    : T_(T), low_pass_(FirstOrderFilter::LowPass(cutoff, T, size)) {
  q_prev_.setZero(size);
  raw_.setZero(size);
}

void BackwardDifferenceVelocity::Reset(const JointVector& q) noexcept {
  q_prev_ = q;
  raw_.setZero(q.size());
  low_pass_.Reset(raw_);
  primed_ = true;
}

const JointVector& BackwardDifferenceVelocity::Step(const JointVector& q) noexcept {
  if (!primed_) Reset(q);
  raw_ = (q - q_prev_) / T_;
  q_prev_ = q;
  return low_pass_.Step(raw_);
}

}  // namespace s4c

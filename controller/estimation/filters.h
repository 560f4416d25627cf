#pragma once
// Online filters with libbarrett's discretization, per joint. Real-time safe.

#include <s4c/controller/common.h>

namespace s4c {

/// First-order filter H(s) = (a s + b) / (s + c), discretized by backward Euler with period T:
///   y_k (1 + c T) = y_{k-1} + a (x_k - x_{k-1}) + b T x_k.
/// Low-pass at w rad/s: a = 0, b = c = w. Dirty derivative: a = w, b = 0, c = w.
/// Each of the `size` channels is filtered independently.
class FirstOrderFilter {
 public:
  FirstOrderFilter() = default;
  /// Throws ConfigError if T <= 0, c < 0 or a value is not finite.
  FirstOrderFilter(double a, double b, double c, double T, int size);
  /// Low-pass with cutoff `omega` [rad/s], unit DC gain.
  static FirstOrderFilter LowPass(double omega, double T, int size);

  /// Sets the state as if x had been constant forever (y = H(0) x for a low-pass). Real-time safe.
  void Reset(const JointVector& x) noexcept;
  /// One step; returns y_k. The first call after construction resets to x. Real-time safe.
  const JointVector& Step(const JointVector& x) noexcept;
  const JointVector& output() const noexcept { return y_; }

 private:
  double a_ = 0, b_ = 0, c_ = 0, T_ = 0;
  JointVector x_prev_, y_;
  bool primed_ = false;
};

/// Velocity as libbarrett computes it from encoder positions: backward difference over the
/// period, then a first-order low-pass at `cutoff` rad/s (180 rad/s on the WAM).
class BackwardDifferenceVelocity {
 public:
  BackwardDifferenceVelocity() = default;
  /// Throws ConfigError on a non-positive period or cutoff.
  BackwardDifferenceVelocity(double cutoff, double T, int size);
  /// Starts from rest at position q. Real-time safe.
  void Reset(const JointVector& q) noexcept;
  /// Feeds the position of this cycle; returns the filtered velocity. Real-time safe.
  const JointVector& Step(const JointVector& q) noexcept;

 private:
  double T_ = 0;
  JointVector q_prev_, raw_;
  FirstOrderFilter low_pass_;
  bool primed_ = false;
};

}  // namespace s4c

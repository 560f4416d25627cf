#pragma once
// The viewer's clock: when a simulated instant is due on the wall clock at a slow-motion factor,
// whether the machine keeps up, and the real-time factor it achieves. No window, no GL: the
// pacing is tested on its own (tests/viewer/pacer_test.cc).

#include <algorithm>
#include <cstddef>
#include <deque>
#include <utility>

namespace s4c::viewer {

/// Slow-motion factors: 1/16 .. 1 (real time is the cap), halved and doubled by `[` and `]`.
constexpr double kSlowest = 1.0 / 16.0;
constexpr double kFastest = 1.0;

/// Maps simulated time to wall time: simulated time runs at `slow` x the wall clock from an
/// anchor (a wall instant and the simulated instant shown then). Times in seconds.
class Pacer {
 public:
  /// A run that fell this far behind its schedule [s] is re-anchored instead of let catch up
  /// (which would run it faster than real time until it had).
  static constexpr double kMaxLag = 0.1;
  /// How long the overlay keeps saying the machine did not keep up after the last lag [s].
  static constexpr double kBehindShown = 1.0;

  explicit Pacer(double slow = kFastest) : slow_(std::clamp(slow, kSlowest, kFastest)) {}

  /// From now on simulated time `sim` is due at wall time `wall`.
  void Anchor(double wall, double sim) {
    wall0_ = wall;
    sim0_ = sim;
  }
  /// Changes the factor (clamped to kSlowest..kFastest) without a jump: re-anchors at (wall, sim).
  void SetSlow(double slow, double wall, double sim) {
    slow_ = std::clamp(slow, kSlowest, kFastest);
    Anchor(wall, sim);
  }
  double slow() const { return slow_; }

  /// The wall time at which simulated time `sim` is due.
  double Due(double sim) const { return wall0_ + (sim - sim0_) / slow_; }

  /// After a cycle that ended at simulated time `sim`, at wall time `wall`: whether the run is
  /// more than kMaxLag + `pause` behind its schedule, where `pause` [s] is how long the run was
  /// held up by something it makes up for (drawing a frame); if so, re-anchors at (wall, sim)
  /// and remembers when.
  bool CatchUp(double wall, double sim, double pause = 0) {
    if (wall - Due(sim) <= kMaxLag + pause) return false;
    Anchor(wall, sim);
    last_lag_ = wall;
    lagged_ = true;
    return true;
  }
  /// Whether the run lagged within the last kBehindShown seconds before `wall`.
  bool Behind(double wall) const { return lagged_ && wall - last_lag_ < kBehindShown; }

 private:
  double slow_;
  double wall0_ = 0, sim0_ = 0;
  double last_lag_ = 0;
  bool lagged_ = false;
};

/// The real-time factor over the last `window` wall seconds: simulated seconds advanced per wall
/// second, from (wall, sim) samples; Clear() drops the history (a pause, a restart).
class RateMeter {
 public:
  explicit RateMeter(double window = 1.0) : window_(window) {}
  void Add(double wall, double sim) {
    samples_.emplace_back(wall, sim);
    while (samples_.size() > 2 && wall - samples_[1].first >= window_) samples_.pop_front();
  }
  void Clear() { samples_.clear(); }
  /// Simulated / wall seconds over the window; negative when there are not two samples yet or
  /// they span no wall time.
  double Factor() const {
    if (samples_.size() < 2) return -1;
    const double dw = samples_.back().first - samples_.front().first;
    if (dw <= 0) return -1;
    return (samples_.back().second - samples_.front().second) / dw;
  }

 private:
  double window_;
  std::deque<std::pair<double, double>> samples_;
};

}  // namespace s4c::viewer

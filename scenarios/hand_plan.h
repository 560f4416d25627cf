#pragma once
// The door operator's plan in time: where the hand wants the leader's tool at each instant.
// Shared by the lockstep door trial (scenarios/door_trial.cc) and the per-arm program's sim
// backend (hw/sim_backend.cc), which runs the same plan on a leader of its own.

#include <s4c/scenarios/door_study.h>

#include <vector>

namespace s4c::scenarios {

/// The hand's desired pose over time: minimum-jerk moves between the mapped waypoints, the
/// orientation turned about one fixed axis (of the segment's start frame) with the same profile.
class HandPlan {
 public:
  HandPlan(const Eigen::Vector3d& start, const Eigen::Matrix3d& start_R, const std::vector<Waypoint>& waypoints,
           const MappedPlan& targets);
  /// Desired pose and twist at t [s of plan]; `phase` = the waypoint being approached or held.
  /// Before 0: the start pose. Real-time safe.
  void At(double t, sim::HandTarget* target, int* phase) const noexcept;
  /// When the tool should reach waypoint i [s of plan].
  double ArrivalTime(int i) const { return segments_[i].start + segments_[i].move; }

 private:
  struct Segment {
    double start, move, hold;
    Eigen::Vector3d from, to;
    Eigen::Matrix3d from_R;
    Eigen::Vector3d turn;  // rotation vector from from_R to the waypoint's, in from_R's axes
  };
  std::vector<Segment> segments_;
};

/// The plan of `config`'s operator from where `world`'s leader holds its hand link now (its
/// site's pose), to `mapped` (MapPlanToLeader). `world` needs the leader; the follower may be
/// omitted. Throws ConfigError on an unknown hand link.
HandPlan MakeHandPlan(const DoorStudyConfig& config, const sim::World& world, const MappedPlan& mapped);

}  // namespace s4c::scenarios

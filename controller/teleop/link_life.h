#pragma once
// The life of one side's bilateral link: when a side couples to its peer, when it lets go, and
// how it gets back. The same rules run in the lockstep sim (in-process link) and in the per-arm
// programs (UDP link); only the policy's numbers differ (docs/deploy.md).
//
//   kSync    after Reset: gravity plus PID along a quintic from the pose at reset to the sync
//            pose (no motion when the policy names none);
//   kReady   at the sync pose, holding, waiting for the link condition;
//   kRamp    the coupling s rises smoothly from its current value to 1 over ramp_in;
//   kLinked  s = 1: the architecture's law in full;
//   kHold    the link was lost: gravity plus PID at the own pose where it was lost, the
//            coupling falling smoothly to 0 over ramp_out (on the last message heard).
//
// The peer is *healthy* while it is heard (no gap above `timeout`), hears this side (its echo
// is no older than `timeout`: a link lost in one direction is lost for both sides), does not
// report a fault, and its one-way delay (half the measured round trip) is within `max_delay`.
// A round trip is measured once the peer echoes one of this side's messages; until then the
// delay is unknown, which counts as healthy only for a policy without a steady time (the
// lockstep trials, which start linked as the paper's trials do).
//
// Link condition (kReady, or kHold with relink: auto): healthy without a break for
// `steady_time`, every joint within `pose_tolerance` of the peer's last pose, and, for relink:
// request, a pending request. From kHold with the peer also unlinked and the poses apart,
// relink: auto sends both sides to the sync pose (each side decides alone from the same facts),
// where they meet and link. Unlinking: the peer unhealthy.
//
// Every transition is continuous in the PID's target and in the coupling, so no transition
// steps the torque by more than the gains times one cycle's motion (tests/teleop measure it).
// Real-time safe after construction: no allocation, no exceptions.

#include <s4c/controller/common.h>
#include <s4c/controller/serialize.h>

#include <array>
#include <cstdint>
#include <limits>

namespace s4c {

enum class LinkState : std::uint8_t { kSync, kReady, kRamp, kLinked, kHold };
constexpr std::array<EnumName<LinkState>, 5> NamesOf(LinkState) {
  return {{{LinkState::kSync, "sync"},
           {LinkState::kReady, "ready"},
           {LinkState::kRamp, "ramp"},
           {LinkState::kLinked, "linked"},
           {LinkState::kHold, "hold"}}};
}
const char* ToString(LinkState s) noexcept;

/// auto: re-link by itself when the link condition holds; request: link (first time and
/// after a loss) only after RequestLink(), a key or a start-up flag of the per-arm program.
enum class Relink : std::uint8_t { kAuto, kRequest };
constexpr std::array<EnumName<Relink>, 2> NamesOf(Relink) {
  return {{{Relink::kAuto, "auto"}, {Relink::kRequest, "request"}}};
}

/// The numbers of the link's life. The defaults are the lockstep trials' (they start at one
/// shared pose, linked from the first message, as the paper's recorded trials); the per-arm
/// programs' deployment files default to DeploymentDefaults().
struct LinkPolicy {
  double timeout = 0.020;         ///< silence that unlinks [s] (the paper's system: 20 ms)
  double max_delay = 0.050;       ///< one-way delay (round trip / 2) that unlinks [s]
  double steady_time = 0.0;       ///< healthy this long before linking [s]
  double pose_tolerance = std::numeric_limits<double>::infinity();  ///< [rad], every joint
  double ramp_in = 0.0;           ///< coupling 0 -> 1 [s]
  double ramp_out = 0.1;          ///< coupling -> 0 after a loss [s]
  Relink relink = Relink::kAuto;
  JointVector sync_pose;          ///< [rad]; empty: the pose at Reset
  double sync_speed = 0.3;        ///< peak joint speed of the move to the sync pose [rad/s]
  double sync_min_time = 1.0;     ///< shortest move to the sync pose [s]

  /// What a per-arm program uses unless its deployment file says otherwise: link after 0.2 s
  /// of steady reception with the poses within 0.05 rad, ramping over 0.5 s.
  static LinkPolicy DeploymentDefaults();

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("timeout", &timeout);                // [s] of silence before holding
    a->Visit("max_delay", &max_delay);            // [s] one-way (round trip / 2) before holding
    a->Visit("steady_time", &steady_time);        // [s] healthy before linking
    a->Visit("pose_tolerance", &pose_tolerance);  // [rad] every joint, to link
    a->Visit("ramp_in", &ramp_in);                // [s]
    a->Visit("ramp_out", &ramp_out);              // [s]
    a->Visit("relink", &relink);                  // auto or request
    a->Visit("sync_pose", &sync_pose);            // [rad], one per joint; empty: stay
    a->Visit("sync_speed", &sync_speed);          // [rad/s] peak
    a->Visit("sync_min_time", &sync_min_time);    // [s]
  }
  /// Throws FieldError naming the field (`prefix` + key) on a non-positive timeout, negative
  /// times, a sync pose of the wrong size or not finite, a non-positive sync speed.
  void Validate(int dof, const std::string& prefix = "link_policy: ") const;
};

/// What a side knows about its peer this cycle.
struct PeerView {
  bool received = false;          ///< a message was taken this cycle
  bool heard_ever = false;        ///< any message was ever taken
  Status status = Status::kOk;    ///< the newest message's sender status
  double delay = -1.0;            ///< one-way delay estimate [s]; negative: not measured yet
  double echo_age = -1.0;         ///< how long ago the peer last took a message of this side [s]; negative: never
  double pose_gap = std::numeric_limits<double>::infinity();  ///< max_j |q_peer - q_own| [rad]
};

class LinkLife {
 public:
  /// Throws FieldError on an invalid policy.
  LinkLife(const LinkPolicy& policy, int dof);

  /// Starts over at `q` (time `t`): kSync towards the sync pose.
  void Reset(double t, const JointVector& q) noexcept;
  /// One cycle at time `t` with the own measured pose `q`. Real-time safe.
  void Update(double t, const JointVector& q, const PeerView& peer) noexcept;
  /// Asks to link (relink: request); the request stays until the side links. Real-time safe.
  void RequestLink() noexcept { requested_ = true; }

  LinkState state() const noexcept { return state_; }
  /// kRamp or kLinked: the architecture's law is on (with coupling()).
  bool linked() const noexcept { return state_ == LinkState::kRamp || state_ == LinkState::kLinked; }
  /// How much of the architecture's law is applied, 0..1 (smooth in time).
  double coupling() const noexcept { return s_; }
  /// The PID's target while not (fully) coupled: the sync trajectory's point, or the hold pose.
  const JointVector& target() const noexcept { return target_; }
  /// Whether the peer is healthy this cycle (see the top of the file).
  bool healthy() const noexcept { return healthy_; }
  /// Transitions since Reset, and the time of the newest.
  std::uint64_t transitions() const noexcept { return transitions_; }
  double last_transition() const noexcept { return last_transition_; }
  const LinkPolicy& policy() const noexcept { return policy_; }

 private:
  void Enter(LinkState s, double t) noexcept;
  void StartSync(double t, const JointVector& from) noexcept;

  LinkPolicy policy_;
  int dof_;
  LinkState state_ = LinkState::kSync;
  double s_ = 0.0, s_from_ = 0.0, t_state_ = 0.0;
  bool requested_ = false, healthy_ = false, hearing_ = false;
  double last_heard_ = -1e300, healthy_since_ = 0.0;
  JointVector target_, sync_from_, sync_to_, reset_pose_;
  double sync_duration_ = 0.0;
  std::uint64_t transitions_ = 0;
  double last_transition_ = 0.0;
};

/// 10 u^3 - 15 u^4 + 6 u^5 for u in [0, 1] (0 below, 1 above): zero velocity and acceleration at
/// both ends.
double Smoothstep5(double u) noexcept;

}  // namespace s4c

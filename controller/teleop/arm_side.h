#pragma once
// One side (leader or follower) of the bilateral system: reads its own ArmState and the latest
// Message from the other side, estimates its acceleration and external torque, computes its
// torque by one of the architectures below, runs the safety supervisor and produces its
// outgoing Message. The two sides share nothing but messages.
//
// Notation of the paper (eq. 25-27). ff(q, dq, ddq) = Y_b(q, dq, alpha ddq) pi_b is an arm's
// identified inverse dynamics, g(q) = Y_b(q, 0, 0) pi_b its gravity part, Cp the Table II PID on
// the position error, Cf the force gain. tau_h_hat = -(leader's estimate) is the operator's
// torque, tau_e_hat = (follower's estimate) the environment's (external_torque.h):
//
//   name       leader torque                               follower torque
//   2c-GC      g_l(q_l) + Cp (q_f - q_l)                   g_f(q_f) + Cp (q_l - q_f)
//   2c-DC      ff_l(x_f) + Cp (q_f - q_l)                  ff_f(x_l) + Cp (q_l - q_f)
//   4c-GC      2c-GC - Cf tau_e_hat                        2c-GC + Cf tau_h_hat
//   4c-DC      2c-DC - Cf tau_e_hat          (eq. 26)      2c-DC + Cf tau_h_hat
//   2c-GC-FF   2c-GC + K tau_h_hat    (Fahmi 2018)         as 2c-GC
//   2c-GC-LFB  2c-GC + K (tau_h_hat - tau_e_hat) (Hashtrudi-Zaad & Salcudean 1999)  as 2c-GC
//
// x_f = (q_f, dq_f, ddq_f): eq. 26 evaluates each arm's model at the *other* arm's state (the
// default); FeedForwardAt::kOwnArm evaluates it at the arm's own state, as the paper's group's code.
// When a side couples to the other and lets go is the link's life (link_life.h, the
// `link_policy:` block): unlinked, a side holds its position (or moves to the sync pose) with
// gravity compensation plus the PID, as the paper's system; the coupling s ramps the law in and
// out: the PID's target is (1 - s) q_hold + s q_other and every other term is scaled by s.
// A side whose peer reports a fault, has been silent for the policy's timeout, or whose
// round trip exceeds the policy's limit holds. A faulted side sends its last finite q, dq,
// zero ddq and tau_ext, and status kFault.
//
// `implementation` switches together what the paper's group's code does differently from the
// paper's text (their repository's controllers, as their logs show them):
//   setting          paper (default)                 group
//   feedforward_at   other (eq. 26)                  own
//   estimate_from    reported (the drives' torque)   last_output (this side's own last output:
//                                                    libbarrett's algebraic loop broken by a
//                                                    one-cycle-old value)
//   estimator.output_low_pass  180 rad/s             0 (the low-pass is built but not connected)
//   gravity          identified: g(q) is Y_b(q,0,0) pi_b   arm_model: libbarrett's calibrated gravity
//                                                    compensation always added, which the sim
//                                                    stands in for by the gravity of the arm's
//                                                    own URDF model; 2c-DC / 4c-DC add
//                                                    ff(x) - g_identified(q_x) on top
//   gains.kd         Table II 8.3/8/3.3/0.8          logged 10/6/3.3/0.8
// Each of these stays settable on its own: a key stated next to `implementation` (or in a
// base: file's block) overrides the implementation's choice.

#include <s4c/controller/estimation/external_torque.h>
#include <s4c/controller/run/controller.h>
#include <s4c/controller/teleop/joint_pid.h>
#include <s4c/controller/teleop/link.h>
#include <s4c/controller/teleop/link_life.h>
#include <s4c/controller/teleop/passivity.h>
#include <s4c/controller/teleop/supervisor.h>
#include <s4c/controller/serialize.h>

#include <array>
#include <string>

namespace s4c {

enum class Role { kLeader, kFollower };
enum class Architecture { k2cGC, k2cDC, k4cGC, k4cDC, k2cGCFF, k2cGCLFB };
enum class FeedForwardAt { kOtherArm, kOwnArm };
enum class Implementation { kPaper, kGroup };
enum class EstimateFrom { kReportedTorque, kLastOutput };
enum class GravityFrom { kIdentified, kArmModel };

/// The architectures' names: "2c-GC", "2c-DC", "4c-GC", "4c-DC", "2c-GC-FF", "2c-GC-LFB".
constexpr std::array<EnumName<Architecture>, 6> NamesOf(Architecture) {
  return {{{Architecture::k2cGC, "2c-GC"},
           {Architecture::k2cDC, "2c-DC"},
           {Architecture::k4cGC, "4c-GC"},
           {Architecture::k4cDC, "4c-DC"},
           {Architecture::k2cGCFF, "2c-GC-FF"},
           {Architecture::k2cGCLFB, "2c-GC-LFB"}}};
}
/// "other" (eq. 26: each model at the other arm's state) or "own" (the paper's group's code).
constexpr std::array<EnumName<FeedForwardAt>, 2> NamesOf(FeedForwardAt) {
  return {{{FeedForwardAt::kOtherArm, "other"}, {FeedForwardAt::kOwnArm, "own"}}};
}

/// "paper" (the paper's text) or "group" (the paper's group's code).
constexpr std::array<EnumName<Implementation>, 2> NamesOf(Implementation) {
  return {{{Implementation::kPaper, "paper"}, {Implementation::kGroup, "group"}}};
}
/// "reported" (the torque the drives report as commanded last cycle) or "last_output" (this
/// side's own output of the last cycle).
constexpr std::array<EnumName<EstimateFrom>, 2> NamesOf(EstimateFrom) {
  return {{{EstimateFrom::kReportedTorque, "reported"}, {EstimateFrom::kLastOutput, "last_output"}}};
}
/// "identified" (the identified model's gravity) or "arm_model" (the gravity of the arm's own
/// URDF model, as libbarrett's calibrated gravity compensation).
constexpr std::array<EnumName<GravityFrom>, 2> NamesOf(GravityFrom) {
  return {{{GravityFrom::kIdentified, "identified"}, {GravityFrom::kArmModel, "arm_model"}}};
}

/// The damping the paper's group logged on the leader, J1..J4 [N m s/rad] (Table II prints
/// 8.3/8/3.3/0.8).
JointVector GroupLoggedKd();

/// The architecture called `name` (NamesOf). Throws ConfigError listing the names on an
/// unknown one.
Architecture ParseArchitecture(const std::string& name);
const char* ToString(Architecture a) noexcept;

struct ArmSideConfig {
  Role role = Role::kLeader;
  Architecture architecture = Architecture::k4cDC;
  PidGains gains = PidGains::PaperTableII();
  double force_gain = 0.5;   ///< Cf of the four-channel architectures, 0..1
  double assist_gain = 0.75; ///< K of 2c-GC-FF and 2c-GC-LFB, 0..1
  Implementation implementation = Implementation::kPaper;
  FeedForwardAt feedforward_at = FeedForwardAt::kOtherArm;
  EstimateFrom estimate_from = EstimateFrom::kReportedTorque;
  GravityFrom gravity = GravityFrom::kIdentified;
  EstimatorConfig estimator;
  LinkPolicy link_policy;       ///< when to couple and let go (link_life.h)
  PassivityConfig passivity;    ///< the channel's passivity observer and controller (passivity.h)
  /// The safety limits; the bilateral system fills them from the arm's model when empty.
  /// SafetySupervisor validates them.
  SupervisorConfig supervisor;

  /// The `controller:` block of a scenario file. Role and architecture are set by whoever runs
  /// the side (the scenario names the architectures in `controllers:`), the supervisor's
  /// limits come from the arm's model.
  template <class Archive>
  void Serialize(Archive* a) {
    // First, so that the keys after it override the implementation's choices.
    const Implementation before = implementation;
    a->Visit("implementation", &implementation);  // paper (default) or group
    if (implementation != before) ApplyImplementation(implementation);
    a->Visit("force_gain", &force_gain);          // Cf, 0..1
    a->Visit("assist_gain", &assist_gain);        // K of 2c-GC-FF / 2c-GC-LFB, 0..1
    a->Visit("gains", &gains);                    // position PID (default: Table II)
    a->Visit("feedforward_at", &feedforward_at);  // other (eq. 26) or own
    a->Visit("estimate_from", &estimate_from);    // reported or last_output
    a->Visit("gravity", &gravity);                // identified or arm_model
    a->Visit("estimator", &estimator);            // external-torque estimator
    a->Visit("link_policy", &link_policy);        // timeout, max_delay, ramps, sync pose (link_life.h)
    a->Visit("passivity", &passivity);            // passivity controller on/off (passivity.h)
  }
  /// Sets `implementation` and every setting it switches (the table above) to its choices.
  void ApplyImplementation(Implementation i);
  /// Throws FieldError naming the field (gains of the wrong length or sign, Cf outside [0, 1],
  /// non-positive timeout, ...); the estimator and gains by their own Validate.
  void Validate(int dof) const;
};

class ArmSide final : public Controller {
 public:
  /// `model` and `params` (the identified parameters) must outlive the side.
  ArmSide(const RobotModel& model, const DynamicParameters& params, const ArmSideConfig& config, double period);
  ArmSide(RobotModel&&, const DynamicParameters&, const ArmSideConfig&, double) = delete;

  /// One cycle. `other` is the message received this cycle, or null. Writes the torque to
  /// apply (zero after a fault: the backend must hold) and the outgoing message. Returns kOk,
  /// kLimit (saturated), kLinkLost (holding until the other side is heard again) or kFault.
  /// Real-time safe: no allocation, no exceptions.
  Status Update(const ArmState& own, const Message* other, JointVector* tau, Message* out) noexcept override;

  /// Restarts at `state`: estimators at rest, PID cleared, unlinked until heard from.
  void Reset(const ArmState& state) noexcept override;
  int dof() const noexcept override { return model_.dof(); }
  Fault fault() const noexcept override { return supervisor_.fault(); }
  int fault_joint() const noexcept override { return supervisor_.fault_joint(); }
  std::uint32_t saturated_joints() const noexcept override { return supervisor_.saturated(); }
  const JointVector* external_torque() const noexcept override { return &estimator_.tau_ext(); }

  const ArmSideConfig& config() const noexcept { return config_; }
  /// This side's raw external-torque estimate (sign convention of external_torque.h).
  const JointVector& tau_ext() const noexcept { return estimator_.tau_ext(); }
  /// The operator's and the environment's torque estimates as this side sees them.
  const JointVector& tau_h_hat() const noexcept { return tau_h_; }
  const JointVector& tau_e_hat() const noexcept { return tau_e_; }
  /// The estimator's model torque Y_b(q, dq, alpha ddq_hat) pi_b of this cycle [N m].
  const JointVector& model_torque() const noexcept { return estimator_.model_torque(); }
  /// Whether the law is on (ramping or linked; link_life.h).
  bool linked() const noexcept { return life_.linked(); }
  const LinkLife& link_life() const noexcept { return life_; }
  /// Asks to link (relink: request). Real-time safe.
  void RequestLink() noexcept { life_.RequestLink(); }
  /// The last round trip measured from the peer's echo [s]; negative before the first.
  double round_trip() const noexcept { return round_trip_; }
  const SafetySupervisor& supervisor() const noexcept { return supervisor_; }
  /// The channel's passivity observer at this side (and its controller, if on).
  const PassivityObserver* passivity() const noexcept override { return &passivity_; }

 private:
  const RobotModel& model_;
  const DynamicParameters& params_;
  ArmSideConfig config_;
  double period_;
  DynamicsWorkspace ws_;
  ExternalTorqueEstimator estimator_;
  JointPid pid_;
  SafetySupervisor supervisor_;
  LinkLife life_;
  PassivityObserver passivity_;
  Message other_;
  bool heard_ = false;
  Status peer_status_ = Status::kOk;
  double round_trip_ = -1.0;
  // The echo this side sends: the newest message taken from the peer and when.
  std::uint64_t echo_sequence_ = 0;
  double echo_t_ = 0.0, echo_taken_at_ = 0.0;
  std::uint64_t sequence_ = 0;
  JointVector target_, base_, u_, tau_h_, tau_e_, zero_, scaled_, gravity_, own_gravity_, last_tau_, last_q_, last_dq_;
};

}  // namespace s4c

#pragma once
// The deployment file of a per-arm program (s4c-arm): which side this process runs, on which
// arm, with which controller, safety limits, link and real-time settings, and which backend
// drives the arm. One file per side; the two sides' files name each other's addresses.
//
//   role: leader                      # or follower
//   arm: ../wam/leader.yaml           # an arm file (URDF, chain, home pose)
//   parameters: ../ident/leader_coulomb.yaml   # default: <arm file's folder>/../ident/<role>_coulomb.yaml
//   viscous_only: true                # drop the identified Coulomb terms (as the lockstep sim)
//   controller: {architecture: 4c-DC, force_gain: 0.5, link_policy: {...}, ...}
//   safety: {torque_limit: [...]}     # SupervisorConfig; what it leaves out: from the arm's model
//   link: {local: 127.0.0.1:15001, peer: 127.0.0.1:15002, restart_silence: 0.2}
//   realtime: {period: 0.002, scheduling: true, cpu: -1, priority: 80}
//   duration: 0                       # [s]; 0: until SIGINT or SIGTERM
//   log: out/leader                   # folder: side.csv and summary.json
//   backend: sim                      # or barrett (its own program)
//   sim: {scene: ..., scenario: ..., operator: free_motion, magnitude: 0, trial: 0}   # or weights, door
//   barrett: {config: /etc/barrett/wam4.conf, bus: can0, link: key, ...}   # s4c-arm-barrett
//
// Relative paths are resolved against the deployment file's folder. Configure time only.

#include <s4c/controller/teleop/arm_side.h>
#include <s4c/controller/teleop/supervisor.h>
#include <s4c/hw/realtime_clock.h>

#include <array>
#include <optional>
#include <string>

namespace s4c::hw {

/// What acts on a simulated leader: nothing, the free-motion operator torques of a scenario
/// (its magnitude and trial: the lockstep trial's torques, phases included), the weights of
/// a hard-contact scenario hung on its tool, or the door study's operator hand (sim/door_hand.h)
/// following its plan.
enum class SimOperator { kNone, kFreeMotion, kWeights, kDoor };
constexpr std::array<EnumName<SimOperator>, 4> NamesOf(SimOperator) {
  return {{{SimOperator::kNone, "none"},
           {SimOperator::kFreeMotion, "free_motion"},
           {SimOperator::kWeights, "weights"},
           {SimOperator::kDoor, "door"}}};
}

/// The `sim:` block: a simulated arm of its own, paced in real time.
struct SimBackendConfig {
  std::string scene;      ///< scene file; default: the scenario's scene, else models' scenes/teleop.yaml
  std::string scenario;   ///< a free-motion, hard-contact or door scenario file (the operator, the start pose, the seed)
  SimOperator operator_kind = SimOperator::kNone;  ///< leader only; the follower has the scene
  int magnitude = 0;      ///< row of the scenario's amplitudes or weights
  int trial = 0;          ///< the trial (its phase and its scene seed)
  JointVector start;      ///< initial pose [rad]; default: the scenario's start, else the arm's home
  /// [s] after linking before the operator starts (the paper's protocol starts just after).
  double operator_delay = 0.0;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("scene", &scene);
    a->Visit("scenario", &scenario);
    a->Visit("operator", &operator_kind);         // none, free_motion, weights or door (leader)
    a->Visit("magnitude", &magnitude);            // 0-based row of amplitudes / weights
    a->Visit("trial", &trial);                    // 0-based
    a->Visit("start", &start);                    // [rad], one per joint
    a->Visit("operator_delay", &operator_delay);  // [s] after linking
  }
};

/// When a side on a WAM asks to link: never (controller.link_policy.relink: auto links by
/// itself), at each [Enter] on the program's stdin, or once at start (as --link-now).
enum class BarrettLink { kAuto, kKey, kStart };
constexpr std::array<EnumName<BarrettLink>, 3> NamesOf(BarrettLink) {
  return {{{BarrettLink::kAuto, "auto"}, {BarrettLink::kKey, "key"}, {BarrettLink::kStart, "start"}}};
}

/// The `barrett:` block: the arm through libbarrett (s4c-arm-barrett, docs/libbarrett.md).
/// Plain data: this library does not link libbarrett.
struct BarrettBackendConfig {
  /// libbarrett's configuration of the arm (its wam4.conf, wam7w.conf, or a default.conf that
  /// includes them; installed under /etc/barrett or <prefix>/share/barrett/config). Empty:
  /// libbarrett's own choice ($BARRETT_CONFIG_FILE, else /etc/barrett/default.conf).
  std::string config;
  std::string bus = "can0";  ///< the SocketCAN interface of the arm's bus, can<N>
  /// libbarrett's arm: 4 or 7 joints; 0: the paper's arms, a 4-DOF leader and a 7-DOF follower.
  int dof = 0;
  /// The adapter's joint PD for the joints s4c does not command and for its holds [N m/rad],
  /// [N m s/rad], one per libbarrett joint; empty: libbarrett's joint position gains.
  JointVector hold_kp, hold_kd;
  /// Wait for the operator's Shift-activate before the loop starts, and for Shift-idle after
  /// a stop (false: an emulated bus with no pendant).
  bool wait_for_shift_activate = true;
  BarrettLink link = BarrettLink::kAuto;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("config", &config);    // libbarrett config file
    a->Visit("bus", &bus);          // can0, can1, ...
    a->Visit("dof", &dof);          // 4 or 7; 0: leader 4, follower 7
    a->Visit("hold_kp", &hold_kp);  // [N m/rad], one per libbarrett joint
    a->Visit("hold_kd", &hold_kd);  // [N m s/rad]
    a->Visit("wait_for_shift_activate", &wait_for_shift_activate);
    a->Visit("link", &link);        // auto, key or start
  }

  /// dof, with 0 resolved by the role.
  int ArmDof(bool leader) const noexcept { return dof != 0 ? dof : leader ? 4 : 7; }
  /// The N of can<N>, or -1 when `bus` is not spelled so.
  int BusPort() const noexcept;
};

/// The `link:` block: this side's UDP end.
struct DeploymentLink {
  std::string local = "0.0.0.0:0";  ///< address:port to bind (port 0: any free one)
  std::string peer;                 ///< the other side's address:port
  double restart_silence = 0.2;     ///< [s] of silence after which a lower sequence is a restarted peer

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("local", &local);
    a->Visit("peer", &peer, kRequired);
    a->Visit("restart_silence", &restart_silence);  // [s]
  }
};

/// The `controller:` block: an architecture (a registered controller name) and the keys of a
/// scenario's controller block (ArmSideConfig) for this side.
struct DeploymentController {
  std::string architecture = "4c-DC";
  ArmSideConfig side;

  DeploymentController() { side.link_policy = LinkPolicy::DeploymentDefaults(); }
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("architecture", &architecture);  // 2c-GC, 2c-DC, 4c-GC, 4c-DC, 2c-GC-FF, 2c-GC-LFB, or a registered one
    side.Serialize(a);
  }
};

struct Deployment {
  std::string file;            ///< the deployment file (for messages); not a key
  std::string role;            ///< "leader" or "follower"
  std::string arm;             ///< arm file
  std::string parameters;      ///< identified-parameter file
  bool viscous_only = true;
  DeploymentController controller;
  SupervisorConfig safety;
  DeploymentLink link;
  RealTimeConfig realtime;
  double duration = 0.0;       ///< [s]; 0: until a signal
  std::string log;             ///< output folder; empty: no log
  std::string backend = "sim";
  SimBackendConfig sim;
  BarrettBackendConfig barrett;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("role", &role, kRequired);           // leader or follower
    a->Visit("arm", &arm, kRequired);             // arm file
    a->Visit("parameters", &parameters);          // identified-parameter file
    a->Visit("viscous_only", &viscous_only);
    a->Visit("controller", &controller);
    a->Visit("safety", &safety);                  // supervisor limits
    a->Visit("link", &link, kRequired);
    a->Visit("realtime", &realtime);
    a->Visit("duration", &duration);              // [s]; 0: until SIGINT / SIGTERM
    a->Visit("log", &log);                        // output folder
    a->Visit("backend", &backend);                // sim or barrett
    a->Visit("sim", &sim);
    a->Visit("barrett", &barrett);
  }

  bool leader() const noexcept { return role == "leader"; }
  /// 0 for the leader, 1 for the follower: the side of the link.
  int side() const noexcept { return leader() ? 0 : 1; }
  /// Throws FieldError on a role other than leader or follower, a malformed address, a
  /// negative duration or restart_silence, an unknown architecture, the realtime block's own
  /// errors. Sizes that depend on the arm are checked when the program is built.
  void Validate() const;
  /// What depends on the arm's `dof`: the controller block (ArmSideConfig::Validate), the
  /// stated safety limits' and the sim start pose's sizes. Throws FieldError.
  void ValidateFor(int dof) const;
};

/// Reads a deployment file; relative paths become paths relative to the working directory.
/// Loads the arm file and its URDF to check what depends on the arm. Throws ConfigError
/// "<file>:<line>: <key path>: ..." (unknown key, wrong type, bad value).
Deployment LoadDeployment(const std::string& path);

/// Checks "host:port" (an IPv4 address, port 0..65535); throws FieldError on `field` otherwise.
void CheckAddress(const std::string& address, const void* field, const std::string& name);

}  // namespace s4c::hw

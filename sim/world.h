#pragma once
// The simulated world: one MuJoCo model holding both arms (and, later, the environment),
// stepped in lockstep with the controllers. Each control period (2 ms) the caller reads every
// arm's state, runs the controllers and writes their torques; World::Step then integrates
// physics substeps (0.5 ms by default) holding those torques.
//
// Each arm sits behind the backend seam (SimArm implements ArmBackend): it reports what a WAM
// reports (encoder-quantized positions, libbarrett velocities, the torque commanded last
// cycle) and applies torques as a WAM does (saturated, quantized, optional noise; drive
// friction from the plant). The true state and the true external (contact) torques are kept
// for scoring; the controller-facing interface never shows them.

#include <s4c/controller/backend.h>
#include <s4c/controller/estimation/filters.h>
#include <s4c/controller/model/robot_model.h>
#include <s4c/sim/mjcf_from_urdf.h>
#include <s4c/controller/plant.h>
#include <s4c/controller/serialize.h>
#include <s4c/sim/physics_profile.h>

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace s4c::sim {

/// Impedance of the arms' dry-friction constraints (see HardenDryFriction).
inline constexpr double kDryFrictionImpedance = 0.999;

/// Makes dof's frictionloss the hard Coulomb/stiction law the plant states, as far as MuJoCo
/// integrates it safely: solref timeconst two physics substeps (MuJoCo's own floor), impedance
/// `impedance`. Below the friction limit MuJoCo's soft constraint is a damper of
/// c = 2 d A / ((1 - d) d_max timeconst), A the dof's effective inertia, and short of F_s
/// while |a0 + b v| is small (b = 2 / (d_max timeconst)); world.cc says why the defaults were
/// not acceptable.
void HardenDryFriction(mjModel* m, int dof, double impedance = kDryFrictionImpedance) noexcept;

/// One arm of the scene.
struct ArmSetup {
  std::string name;          ///< "leader", "follower"; also the MJCF name prefix ("leader/")
  std::string urdf_path;     ///< URDF file (the arm's rigid-body source of truth)
  ChainSpec chain;           ///< base, tip, controlled and locked joints (gravity is set by the scene)
  ArmPlant plant;            ///< friction, armature, quantization, limits, noise
  JointVector q_initial;     ///< initial joint positions [rad]
  std::string include_file;  ///< the name the scene MJCF uses in <include file="..."/> for this arm
  std::string arm_file;      ///< the arm file it came from (for messages), if any
  std::vector<Payload> payloads;  ///< masses mounted on links (plant only; the controller does not know them)
};

/// MuJoCo's constraint solver, as a scene file may set it over the MJCF's <option>.
enum class SolverKind : std::uint8_t { kScene, kNewton, kCG, kPGS };
constexpr std::array<EnumName<SolverKind>, 4> NamesOf(SolverKind) {
  return {{{SolverKind::kScene, "scene"}, {SolverKind::kNewton, "newton"}, {SolverKind::kCG, "cg"}, {SolverKind::kPGS, "pgs"}}};
}

/// A scene file's `solver:` block; each field left at its default keeps the MJCF's setting.
/// docs/benchmarks.md has the accuracy check that chose the scenes' settings.
struct SolverSettings {
  SolverKind kind = SolverKind::kScene;
  int iterations = 0;      ///< most solver iterations per substep; 0: the MJCF's
  double tolerance = -1;   ///< MuJoCo's stopping tolerance (relative cost improvement); < 0: the MJCF's
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("kind", &kind);              // scene (the MJCF's), newton, cg or pgs
    a->Visit("iterations", &iterations);  // 1..10000, 0: the MJCF's
    a->Visit("tolerance", &tolerance);    // 0 (never stop early) to 1e-2; < 0: the MJCF's
  }
  /// Throws FieldError naming the field.
  void Validate() const;
  /// Writes the settings that are set into the model's options.
  void Apply(mjOption* opt) const noexcept;
};

struct SceneConfig {
  std::string mjcf_path;          ///< the scene MJCF (floor, lights, cameras, mounts with includes)
  std::vector<ArmSetup> arms;
  double control_period = 0.002;  ///< [s]
  double timestep = 0.0005;       ///< physics substep [s]; must divide the control period
  std::uint64_t seed = 1;         ///< seeds every random source of the plant
  SolverSettings solver;          ///< over the MJCF's <option>
  /// FilterUnreachableContacts when built (off only to check that it changes nothing).
  bool filter_contacts = true;
  /// Arms of `arms` not to build (a per-arm program simulates only its own arm): each one's
  /// include becomes an empty MJCF, so the scene file and its MJCF serve one arm as well as
  /// both. The arms kept draw from the random streams they draw from in the full scene.
  std::vector<std::string> omit_arms;

  /// Throws ConfigError on a bad period, timestep, missing arm field or duplicate name.
  void Validate() const;
};

class World;

/// What FilterUnreachableContacts did.
struct ContactFilter {
  int pairs_before = 0;         ///< geom pairs the scene's contype/conaffinity let collide
  int pairs_after = 0;          ///< of those, the pairs that can touch
  std::vector<int> unreachable; ///< geoms left with no pair
  bool exact = false;           ///< the masks now let exactly pairs_after collide (else: only unreachable geoms are off)
  bool contacts_off = false;    ///< no pair left: MuJoCo's contact phase is off
  std::vector<int> contype_before, conaffinity_before;  ///< the scene's masks, per geom
};

/// Rewrites the geoms' contype/conaffinity so that only the geom pairs that some motion of the
/// model's joints can bring into contact collide (of those the scene's masks let collide), so that
/// MuJoCo's collision phase never tests the others; with no pair left, turns the contact phase
/// off. `d` must hold mj_forward's kinematics.
/// The test is a bound, never a guess: each geom's reach is a sphere about the anchor of the
/// first hinge of its kinematic chain whose radius adds the fixed distances between successive
/// hinge anchors, the geom's centre and its bounding radius (so joint limits are ignored, and a
/// chain with a slide, ball or free joint reaches everywhere). A plane is reached only if the
/// sphere's lowest point passes it; hinges whose axis is the plane's normal do not change a
/// point's height, so such a chain's sphere starts at its first other hinge. Two geoms of one
/// rigid body, or both fixed to the world, never collide in MuJoCo and are not counted.
ContactFilter FilterUnreachableContacts(mjModel* m, const mjData* d);

/// Why World::Step returned kFault: the first fault of the world (later ones are not kept).
struct SimFault {
  enum class Kind : std::uint8_t {
    kNone,
    kNonFiniteInput,  ///< a setter (external joint torque, point force, payload) got a NaN or Inf: refused
    kUnstable,        ///< MuJoCo found a bad qpos, qvel or qacc (and reset its data; the World undid that)
  };
  Kind kind = Kind::kNone;
  double t = 0.0;         ///< simulated time of the cycle (kUnstable: of the substep before MuJoCo's reset) [s]
  const char* what = "";  ///< the seam ("external joint torque", ...) or MuJoCo's warning ("bad qacc", ...)
  int arm = -1;           ///< index of the arm concerned, or -1
  int joint = -1;         ///< 0-based controlled joint of that arm, or -1
  int slot = -1;          ///< point-force slot or payload body id, or -1
  int dof = -1;           ///< kUnstable: MuJoCo's index of the bad dof (or qpos entry), -1 if none
  double value = 0.0;     ///< the refused value (kNonFiniteInput)
};

/// A simulated WAM behind the backend seam.
class SimArm final : public ArmBackend {
 public:
  int dof() const noexcept override { return dof_; }
  double period() const noexcept override { return period_; }
  Status Read(ArmState* state) noexcept override;
  Status Write(const JointVector& tau) noexcept override;
  void Hold() noexcept override { holding_ = true; }
  void Resume() noexcept override { holding_ = false; }
  bool holding() const noexcept override { return holding_; }

  const std::string& name() const noexcept { return name_; }
  /// A torque on the joints from outside the arm, applied from the next period on (the
  /// "operator" of the experiments, known exactly in the sim) [N m]. A torque that is not
  /// finite (or of the wrong size) is refused: the external torque becomes zero, every arm of
  /// the world holds and the next World::Step returns kFault (World::fault() names the joint
  /// and the time). Real-time safe.
  void SetExternalJointTorque(const JointVector& tau) noexcept;
  const JointVector& ExternalJointTorque() const noexcept { return tau_external_; }
  /// The nominal rigid-body model of this arm (from the URDF, gravity in the base frame as
  /// mounted in the scene). Controllers build their own copy from the same URDF and chain.
  const RobotModel& model() const noexcept { return *model_; }
  /// The chain spec a controller should load the URDF with (gravity as mounted).
  const ChainSpec& chain() const noexcept { return model_->spec(); }
  const std::string& urdf_path() const noexcept { return urdf_path_; }
  const ArmPlant& plant() const noexcept { return plant_; }

  // Ground truth, for scoring only.
  /// True joint positions and velocities now.
  JointVector TrueQ() const noexcept;
  JointVector TrueDq() const noexcept;
  /// True joint acceleration at the start of the last period (MuJoCo's qacc of its first
  /// substep, with that period's torque applied) [rad/s^2].
  const JointVector& TrueDdqAtPeriodStart() const noexcept { return ddq_true_; }
  /// Torque the drives applied during the last period (saturated, quantized, with noise) [N m].
  const JointVector& AppliedTorque() const noexcept { return tau_applied_; }
  /// Joint torques of all contact forces on this arm, averaged over the last period [N m].
  const JointVector& TrueContactTorque() const noexcept { return tau_contact_; }
  /// The arm's MuJoCo bodies, by URDF link name (without the "<arm>/" prefix).
  const std::vector<std::string>& body_names() const noexcept { return body_names_; }
  /// Index into body_names(); throws ConfigError listing them if there is no such body.
  int BodyIndex(const std::string& link) const;
  /// Normal force of all contacts on each body, averaged over the last period [N]: which
  /// link touches the environment, and how hard.
  const std::vector<double>& BodyContactForce() const noexcept { return body_contact_; }
  /// MuJoCo joint ids of the controlled joints, in model order.
  const std::vector<int>& joint_ids() const noexcept { return joint_ids_; }

 private:
  friend class World;
  SimArm() = default;
  void Sample(const mjModel* m, const mjData* d) noexcept;
  void ApplySubstep(const mjModel* m, mjData* d) noexcept;

  std::string name_, urdf_path_;
  World* world_ = nullptr;           // the owner, told of a refused input
  int index_ = 0;                    // in the world's arms
  const mjData* mj_data_ = nullptr;  // owned by the World
  std::unique_ptr<RobotModel> model_;
  ArmPlant plant_;
  int dof_ = 0;
  double period_ = 0.002;
  std::vector<int> joint_ids_, qpos_adr_, dof_adr_;
  JointVector q_meas_, ddq_true_, tau_external_, tau_cmd_, tau_applied_, tau_limit_, tau_noise_now_, tau_contact_;
  BackwardDifferenceVelocity velocity_;
  JointVector dq_meas_;
  std::vector<std::string> body_names_;
  std::vector<double> body_contact_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  bool holding_ = false;
  std::uint64_t cycle_ = 0;
  double t_ = 0.0;
};

class World {
 public:
  /// Loads the scene, generates each arm's MJCF from its URDF and plant, places the arms at
  /// their initial poses. Throws ConfigError / ModelError naming the file and field.
  explicit World(const SceneConfig& config);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// One control period: substeps of mj_step1, drive torques + plant friction, mj_step2.
  /// Returns kFault, with every arm holding, in the period after a setter refused a value that
  /// is not finite (physics goes on), and from the substep in which MuJoCo found a bad qpos,
  /// qvel or qacc: MuJoCo then resets its data to the model's reference pose and time 0, which
  /// would teleport the arms and turn the clock back, so the World restores the state before
  /// that substep and integrates no more (the world stays at its last finite state, the clock
  /// advances by the period, every later Step returns kFault). fault() says which and when.
  /// Real-time safe (MuJoCo does not allocate while stepping).
  Status Step() noexcept;
  /// The world's first fault (kind kNone without one).
  const SimFault& fault() const noexcept { return fault_; }
  /// fault() in words: "leader external joint torque at joint 2 is nan, t = 1.234 s (refused;
  /// the arms hold)", "" without a fault. Configure time (allocates).
  std::string DescribeFault() const;

  double time() const noexcept { return data_->time; }
  double control_period() const noexcept { return config_.control_period; }
  int substeps() const noexcept { return substeps_; }
  int arm_count() const noexcept { return static_cast<int>(arms_.size()); }
  SimArm& arm(int i) noexcept { return *arms_[i]; }
  /// The arm called `name`; throws ConfigError listing the arms if there is none.
  SimArm& arm(const std::string& name);
  const mjModel* model() const noexcept { return model_; }
  /// The model, for scene mechanisms that change it between steps (the door latch, a payload).
  mjModel* mutable_model() noexcept { return model_; }
  mjData* data() noexcept { return data_; }
  const mjData* data() const noexcept { return data_; }
  /// Applies force `F_W` [N, world frame] at point `p_L` [m] of link `link` of arm `arm`
  /// (following the link as it moves) until cleared; slot 0..7. A link merged into its parent's
  /// body is found through its site. Throws ConfigError on an unknown arm, link or slot.
  void SetPointForce(int slot, const std::string& arm, const std::string& link, const Eigen::Vector3d& p_L,
                     const Eigen::Vector3d& F_W);
  void ClearPointForces() noexcept;
  /// Changes the force of a slot set by SetPointForce [N, world frame]. A force that is not
  /// finite is refused (the slot's force becomes zero, the arms hold, the next Step faults; see
  /// SetExternalJointTorque). Real-time safe.
  void UpdatePointForce(int slot, const Eigen::Vector3d& F_W) noexcept;
  /// Id of payload `payload` of arm `arm` (a body of the scene); throws ConfigError listing the
  /// arm's payloads if there is none.
  int PayloadId(const std::string& arm, const std::string& payload) const;
  /// Sets the payload's mass to `fraction` (0..1) of the mass it was built with, inertia
  /// scaled alike: a weight being hung on the tool. A finite fraction outside 0..1 is clamped;
  /// one that is not finite is refused (the payload keeps its mass, the arms hold, the next
  /// Step faults). Real-time safe.
  void SetPayloadFraction(int payload_id, double fraction) noexcept;
  /// Index of the scene's sensor `name` into mjData::sensordata; throws ConfigError listing
  /// the sensors if there is none.
  int SensorAddress(const std::string& name) const;
  /// Total count of MuJoCo warnings so far (instability, contact buffer full, ...). A World
  /// keeps MuJoCo from printing them inside the step (no I/O on the control path).
  int warning_count() const noexcept;
  /// The generated MJCF fragment of each arm, by include name (for inspection and debugging).
  const std::vector<std::pair<std::string, std::string>>& generated_mjcf() const noexcept {
    return generated_;
  }
  /// The collision pairs the World left to MuJoCo (FilterUnreachableContacts, run when built).
  const ContactFilter& contact_filter() const noexcept { return contact_filter_; }
  /// The scene configuration this world was built from (without the omitted arms).
  const SceneConfig& config() const noexcept { return config_; }

 private:
  void AccumulateContacts(double weight) noexcept;
  void ApplyPointForces() noexcept;

  friend class SimArm;
  // Latches the first fault, makes every arm hold and the next Step return kFault.
  void Refuse(const SimFault& f) noexcept;
  // The arm and controlled joint of MuJoCo dof `dof` (or qpos entry, with `qpos`), -1 if none.
  std::pair<int, int> ArmJointOf(int index, bool qpos) const noexcept;

  struct PointForce {
    int body = -1;
    int arm = -1;  // the arm the force acts on (for a fault's report)
    Eigen::Vector3d p_B = Eigen::Vector3d::Zero(), F_W = Eigen::Vector3d::Zero();
  };
  SimFault fault_;
  bool fault_pending_ = false;  // a refused input: the next Step returns kFault
  bool frozen_ = false;         // after an instability: no more integration
  // The state before each substep, to undo MuJoCo's reset after an instability.
  std::vector<mjtNum> saved_qpos_, saved_qvel_, saved_act_;
  double saved_time_ = 0.0;
  std::array<PointForce, 8> point_forces_;
  std::vector<double> built_body_mass_, built_body_inertia_;  // as compiled, for SetPayloadFraction
  std::vector<std::pair<int, int>> body_owner_;  // per MuJoCo body: (arm, index into its bodies) or (-1, -1)

  SceneConfig config_;
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  // Frees model_ and data_, also when the constructor throws half-way (a member's destructor
  // runs then; the World's own would not).
  struct MujocoOwner {
    World* world;
    ~MujocoOwner();
  } mujoco_owner_{this};
  int substeps_ = 4;
  std::vector<std::unique_ptr<SimArm>> arms_;
  std::vector<std::pair<std::string, std::string>> generated_;
  std::vector<mjtNum> efc_contact_, qfrc_contact_;
  // Counts of the physics profile (physics_profile.h), kept only while profiling was on when the
  // World was built; MuJoCo's timers are in data_.
  ContactFilter contact_filter_;
  bool profiling_ = false;
  PhysicsProfile profile_;
};

}  // namespace s4c::sim

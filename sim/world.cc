#include <s4c/sim/world.h>

#include <s4c/controller/limits.h>
#include <s4c/sim/mjcf_from_urdf.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <set>

namespace s4c::sim {
namespace {

// MuJoCo's default warning handler prints and appends to MUJOCO_LOG.TXT on the first warning of
// each kind, from inside mj_step: I/O on the control path. Warnings are still counted in
// mjData::warning (World::warning_count(), and Step's instability check).
void CountOnlyWarning(const char*) {}

void AddToVfs(mjVFS* vfs, const std::string& name, const std::string& text) {
  if (mj_makeEmptyFileVFS(vfs, name.c_str(), static_cast<int>(text.size())) != 0)
    throw ConfigError("scene: cannot add '" + name + "' to MuJoCo's virtual file system (duplicate name?)");
  const int i = mj_findFileVFS(vfs, name.c_str());
  std::memcpy(vfs->filedata[i], text.data(), text.size());
}

}  // namespace

namespace {

using Vec3 = Eigen::Vector3d;

Vec3 At(const mjtNum* p) { return Vec3(p[0], p[1], p[2]); }

// A geom's reach: every point it can ever occupy lies within `radius` of `centre`; with
// `plane_normal` set, the chain's hinges about that normal were skipped, so the bound only holds
// for heights along it (the sphere is valid for a plane with that normal only).
struct Reach {
  Vec3 centre = Vec3::Zero();
  double radius = 0;
  bool everywhere = false;
};

// The hinges from the world down to `body`, outermost first.
std::vector<int> ChainHinges(const mjModel* m, int body, bool* other_joint) {
  std::vector<int> chain;
  for (int b = body; b > 0; b = m->body_parentid[b]) {
    if (m->body_mocapid[b] >= 0) *other_joint = true;  // moved by the caller, anywhere
    for (int j = m->body_jntadr[b] + m->body_jntnum[b] - 1; j >= m->body_jntadr[b]; --j) {
      if (m->jnt_type[j] == mjJNT_HINGE) chain.push_back(j);
      else *other_joint = true;
    }
  }
  std::reverse(chain.begin(), chain.end());
  return chain;
}

double Extent(const mjModel* m, const mjData* d, int g, const Vec3& n);

// `skip_about`: hinges at the chain's start whose axis is parallel to it are skipped (null: none).
Reach GeomReach(const mjModel* m, const mjData* d, int g, const Vec3* skip_about) {
  Reach r;
  bool other = false;
  std::vector<int> chain = ChainHinges(m, m->geom_bodyid[g], &other);
  if (other) {
    r.everywhere = true;
    return r;
  }
  std::size_t first = 0;
  if (skip_about)
    while (first < chain.size() && std::fabs(std::fabs(At(d->xaxis + 3 * chain[first]).dot(*skip_about)) - 1.0) < 1e-9) ++first;
  const Vec3 c = At(d->geom_xpos + 3 * g);
  r.radius = m->geom_rbound[g] + m->geom_margin[g];
  if (first == chain.size()) {
    // Fixed, or turning only about the normal: its height and its extent along the normal never
    // change.
    r.centre = c;
    if (skip_about) r.radius = Extent(m, d, g, *skip_about) + m->geom_margin[g];
    return r;
  }
  r.centre = At(d->xanchor + 3 * chain[first]);
  Vec3 from = r.centre;
  for (std::size_t i = first + 1; i < chain.size(); ++i) {
    const Vec3 a = At(d->xanchor + 3 * chain[i]);
    r.radius += (a - from).norm();
    from = a;
  }
  r.radius += (c - from).norm();
  return r;
}

bool MayCollide(const mjModel* m, int g1, int g2) {
  const bool bits = (m->geom_contype[g1] & m->geom_conaffinity[g2]) || (m->geom_contype[g2] & m->geom_conaffinity[g1]);
  return bits && m->body_weldid[m->geom_bodyid[g1]] != m->body_weldid[m->geom_bodyid[g2]];
}

// Distance from point `p` to geom `g` if `g` is a box fixed in the world, else to its bounding
// sphere.
double DistanceToFixed(const mjModel* m, const mjData* d, int g, const Vec3& p) {
  const Vec3 c = At(d->geom_xpos + 3 * g);
  if (m->geom_type[g] != mjGEOM_BOX) return std::max(0.0, (p - c).norm() - m->geom_rbound[g]);
  const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R(d->geom_xmat + 9 * g);
  const Vec3 local = R.transpose() * (p - c), half = At(m->geom_size + 3 * g);
  return (local - local.cwiseMax(-half).cwiseMin(half)).norm();
}

// Welded to the world and not a mocap body (which MuJoCo also welds to the world, but the caller
// moves).
bool Fixed(const mjModel* m, int g) {
  const int b = m->geom_bodyid[g];
  return m->body_weldid[b] == 0 && m->body_mocapid[b] < 0;
}

// Half the extent of geom `g` along unit vector `n` (its support), or its bounding radius for a
// shape without a closed form here.
double Extent(const mjModel* m, const mjData* d, int g, const Vec3& n) {
  const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R(d->geom_xmat + 9 * g);
  const Vec3 l = R.transpose() * n, s = At(m->geom_size + 3 * g);
  switch (m->geom_type[g]) {
    case mjGEOM_SPHERE: return s.x();
    case mjGEOM_CAPSULE: return s.x() + std::fabs(l.z()) * s.y();
    case mjGEOM_CYLINDER: return s.x() * std::sqrt(std::max(0.0, 1 - l.z() * l.z())) + std::fabs(l.z()) * s.y();
    case mjGEOM_BOX: return l.cwiseAbs().dot(s);
    case mjGEOM_ELLIPSOID: return l.cwiseProduct(s).norm();
    default: return m->geom_rbound[g];
  }
}

bool MayTouch(const mjModel* m, const mjData* d, int g1, int g2) {
  if (m->geom_type[g2] == mjGEOM_PLANE) std::swap(g1, g2);
  if (m->geom_type[g1] == mjGEOM_PLANE) {
    if (!Fixed(m, g1)) return true;  // a moving plane: no bound here
    const Vec3 n(d->geom_xmat[9 * g1 + 2], d->geom_xmat[9 * g1 + 5], d->geom_xmat[9 * g1 + 8]);
    const Reach r = GeomReach(m, d, g2, &n);
    // A plane collides with what is below its surface (MuJoCo's plane is one-sided).
    return r.everywhere || n.dot(r.centre - At(d->geom_xpos + 3 * g1)) - r.radius <= m->geom_margin[g1];
  }
  if (Fixed(m, g2)) std::swap(g1, g2);
  const Reach b = GeomReach(m, d, g2, nullptr);
  if (b.everywhere) return true;
  if (Fixed(m, g1)) return DistanceToFixed(m, d, g1, b.centre) - m->geom_margin[g1] <= b.radius;
  const Reach a = GeomReach(m, d, g1, nullptr);
  return a.everywhere || (a.centre - b.centre).norm() <= a.radius + b.radius;
}

}  // namespace

ContactFilter FilterUnreachableContacts(mjModel* m, const mjData* d) {
  ContactFilter f;
  const int n = m->ngeom;
  f.contype_before.assign(m->geom_contype, m->geom_contype + n);
  f.conaffinity_before.assign(m->geom_conaffinity, m->geom_conaffinity + n);
  std::vector<std::vector<int>> pairs(n);  // the pairs that may touch, both ways
  for (int g1 = 0; g1 < n; ++g1)
    for (int g2 = g1 + 1; g2 < n; ++g2) {
      if (!MayCollide(m, g1, g2)) continue;
      ++f.pairs_before;
      if (!MayTouch(m, d, g1, g2)) continue;
      ++f.pairs_after;
      pairs[g1].push_back(g2);
      pairs[g2].push_back(g1);
    }
  for (int g = 0; g < n; ++g)
    if (pairs[g].empty() && (m->geom_contype[g] || m->geom_conaffinity[g])) f.unreachable.push_back(g);
  if (f.pairs_after == 0) {
    for (int g = 0; g < n; ++g) m->geom_contype[g] = m->geom_conaffinity[g] = 0;
    m->opt.disableflags |= mjDSBL_CONTACT;
    f.contacts_off = true;
    return f;
  }
  // New masks that let exactly the pairs left collide: each geom of a vertex cover of those pairs
  // (picked greedily, most uncovered pairs first) gets a bit of its own as its conaffinity, and
  // every geom that may touch it carries that bit in its contype. Geoms i and k then collide iff
  // one carries the other's bit, i.e. iff (i, k) is a pair left. 31 bits: beyond that, only the
  // geoms with no pair at all are turned off.
  std::vector<int> cover;
  std::vector<std::vector<bool>> covered(n);
  for (int g = 0; g < n; ++g) covered[g].assign(pairs[g].size(), false);
  std::vector<int> open(n);
  for (int g = 0; g < n; ++g) open[g] = static_cast<int>(pairs[g].size());
  while (true) {
    const int g = static_cast<int>(std::max_element(open.begin(), open.end()) - open.begin());
    if (open[g] == 0) break;
    cover.push_back(g);
    for (std::size_t i = 0; i < pairs[g].size(); ++i) {
      if (covered[g][i]) continue;
      covered[g][i] = true;
      const int k = pairs[g][i];
      const auto back = std::find(pairs[k].begin(), pairs[k].end(), g) - pairs[k].begin();
      covered[k][back] = true;
      --open[g];
      --open[k];
    }
  }
  if (cover.size() <= 31) {
    std::vector<int> type(n, 0), affinity(n, 0);
    for (std::size_t b = 0; b < cover.size(); ++b) {
      const int bit = 1 << b, g = cover[b];
      affinity[g] |= bit;
      for (const int k : pairs[g]) type[k] |= bit;
    }
    for (int g = 0; g < n; ++g) {
      m->geom_contype[g] = type[g];
      m->geom_conaffinity[g] = affinity[g];
    }
    f.exact = true;
  } else {
    for (const int g : f.unreachable) m->geom_contype[g] = m->geom_conaffinity[g] = 0;
  }
  return f;
}

// MuJoCo's frictionloss is a soft constraint. While it holds (|force| < F_s) it acts as the
// damper c of world.h, so a joint "sticking" under a torque below F_s creeps at tau / c; and
// its force only reaches F_s once |a0 + b v| d A > F_s, b = 2 / (d_max timeconst) (a0 the
// unconstrained acceleration), so while a joint decelerates through low speed the friction
// falls short of F_s over a speed band of about |a0| / b. With MuJoCo's defaults (timeconst
// 0.02 s, d 0.9 of 0.95) b is 105 /s: at the light leader J4's accelerations of tens of
// rad/s^2 that band is tenths of rad/s, dry friction turned into a speed-dependent (viscous-
// looking) term the plant does not have; identification from the sim's exact signals returned
// J4 F_v 0.42 N m s/rad against the plant's 0.056. That is a numerical artifact, not the plant.
// Timeconst two substeps (1 ms; MuJoCo raises anything lower to that unless its integrator
// safety is disabled) and d = 0.999 make b 2000 /s and c 2000 times the default: on the
// leader's J4 the sticking slope goes from 71 to 1.5e5 N m s/rad (tests/sim/world_test.cc,
// DryFriction.*), and the exact-signal identification returns F_v4 -0.13 (the stiction hump
// of the plant, fitted by a line). No measurable step-time cost (bench_lockstep).
void HardenDryFriction(mjModel* m, int dof, double impedance) noexcept {
  m->dof_solref[mjNREF * dof + 0] = 2.0 * m->opt.timestep;
  m->dof_solref[mjNREF * dof + 1] = 1.0;
  mjtNum* imp = m->dof_solimp + mjNIMP * dof;
  imp[0] = impedance;  // d at zero violation: a friction constraint has no position error
  imp[1] = impedance;
}

void SolverSettings::Validate() const {
  if (iterations < 0 || iterations > 10000)
    throw FieldError(&iterations, "solver: iterations", "expected 0 (the MJCF's) or 1 to 10000, found " + std::to_string(iterations));
  if (!(tolerance < 0 || (tolerance >= 0 && tolerance <= 1e-2)))
    throw FieldError(&tolerance, "solver: tolerance",
                     "expected 0 to 0.01 (or < 0: the MJCF's), found " + FormatNumber(tolerance));
}

void SolverSettings::Apply(mjOption* opt) const noexcept {
  switch (kind) {
    case SolverKind::kScene: break;
    case SolverKind::kNewton: opt->solver = mjSOL_NEWTON; break;
    case SolverKind::kCG: opt->solver = mjSOL_CG; break;
    case SolverKind::kPGS: opt->solver = mjSOL_PGS; break;
  }
  if (iterations > 0) opt->iterations = iterations;
  if (tolerance >= 0) opt->tolerance = tolerance;
}

void SceneConfig::Validate() const {
  solver.Validate();
  if (mjcf_path.empty()) throw ConfigError("scene: mjcf: no scene file given");
  // Stated limits (controller/limits.h, docs/configuration.md): a timestep of 1e-9 s divides
  // 2 ms exactly and would take two million substeps per cycle.
  if (!(control_period >= limits::kMinControlPeriod && control_period <= limits::kMaxControlPeriod))
    throw FieldError(&control_period, "scene: control_period",
                     "expected " + FormatNumber(limits::kMinControlPeriod) + " to " +
                         FormatNumber(limits::kMaxControlPeriod) + " s, found " + FormatNumber(control_period));
  if (!(timestep >= limits::kMinTimestep && timestep <= limits::kMaxTimestep) || timestep > control_period)
    throw FieldError(&timestep, "scene: timestep",
                     "expected " + FormatNumber(limits::kMinTimestep) + " to " + FormatNumber(limits::kMaxTimestep) +
                         " s and <= control_period (" + FormatNumber(control_period) + " s), found " +
                         FormatNumber(timestep));
  const double n = control_period / timestep;
  if (std::fabs(n - std::round(n)) > 1e-9)
    throw FieldError(&timestep, "scene: timestep",
                     "expected a divisor of the control period " + FormatNumber(control_period) + " s, found " +
                         FormatNumber(timestep) + " s (" + FormatNumber(n) + " substeps)");
  if (std::round(n) > limits::kMaxSubsteps)
    throw FieldError(&timestep, "scene: timestep",
                     "expected at most " + std::to_string(limits::kMaxSubsteps) +
                         " substeps per control period, found " + FormatNumber(std::round(n)) + " (" +
                         FormatNumber(control_period) + " s / " + FormatNumber(timestep) + " s)");
  std::set<std::string> names;
  for (const auto& a : arms) {
    if (a.name.empty()) throw ConfigError("scene: arms: an arm has no name");
    if (!names.insert(a.name).second) throw ConfigError("scene: arms: '" + a.name + "' appears twice");
    if (a.urdf_path.empty()) throw ConfigError("scene: arm '" + a.name + "': no URDF given");
    if (a.include_file.empty()) throw ConfigError("scene: arm '" + a.name + "': no include file name");
  }
}

World::World(const SceneConfig& config) : config_(config) {
  config_.Validate();
  // Once per process: MuJoCo's handler is a global, and Worlds are built on several threads at
  // once by the parallel commands (-j), where even writing the same pointer twice is a race.
  static std::once_flag quiet;
  std::call_once(quiet, [] { mju_user_warning = CountOnlyWarning; });
  substeps_ = static_cast<int>(std::lround(config_.control_period / config_.timestep));

  // An omitted arm leaves its include empty and takes its random stream with it: stream i stays
  // the i-th arm of the scene file's, whichever arms are built.
  std::vector<std::uint64_t> streams;
  std::vector<std::string> empty_includes;
  {
    std::vector<ArmSetup> kept;
    for (const std::string& name : config_.omit_arms)
      if (std::none_of(config_.arms.begin(), config_.arms.end(), [&](const ArmSetup& a) { return a.name == name; })) {
        std::string names;
        for (const auto& a : config_.arms) names += (names.empty() ? "" : ", ") + a.name;
        throw ConfigError("scene: omit_arms: no arm '" + name + "'; the scene's arms: " + names);
      }
    for (std::size_t i = 0; i < config_.arms.size(); ++i) {
      const ArmSetup& a = config_.arms[i];
      if (std::find(config_.omit_arms.begin(), config_.omit_arms.end(), a.name) != config_.omit_arms.end()) {
        empty_includes.push_back(a.include_file);
      } else {
        kept.push_back(a);
        streams.push_back(i);
      }
    }
    config_.arms = std::move(kept);
    config_.omit_arms.clear();
  }
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  try {
    // MuJoCo refuses an include without elements, and the arms are included inside their
    // mounts' bodies: a massless, invisible site stands in for the omitted arm.
    for (const std::string& include : empty_includes)
      AddToVfs(vfs.get(), include, "<mujoco><site name=\"omitted/" + include + "\" group=\"5\" size=\"0.001\"/></mujoco>\n");
    for (size_t i = 0; i < config_.arms.size(); ++i) {
      const ArmSetup& setup = config_.arms[i];
      auto arm = std::unique_ptr<SimArm>(new SimArm());
      arm->name_ = setup.name;
      arm->urdf_path_ = setup.urdf_path;
      arm->world_ = this;
      arm->index_ = static_cast<int>(i);
      auto urdf = ParseUrdfFile(setup.urdf_path);
      RobotModel model = RobotModel::FromUrdf(*urdf, setup.chain, setup.urdf_path);
      setup.plant.Validate(model.dof(), setup.name + " plant");
      ArmMjcf mjcf = ArmMjcfFromUrdf(*urdf, model, setup.plant, setup.name + "/", setup.payloads);
      AddToVfs(vfs.get(), setup.include_file, mjcf.xml);
      generated_.emplace_back(setup.include_file, mjcf.xml);
      arm->model_ = std::make_unique<RobotModel>(std::move(model));
      arm->plant_ = setup.plant;
      arm->dof_ = arm->model_->dof();
      arm->period_ = config_.control_period;
      std::seed_seq seq{static_cast<std::uint64_t>(config_.seed), streams[i]};
      arm->rng_.seed(seq);
      arms_.push_back(std::move(arm));
    }
    char error[1024] = "";
    {
      // mj_loadXML keeps the last parsed model in a process-wide global (mj_saveLastXML's) and
      // frees the previous one: Worlds built on several threads at once (-j) take turns.
      static std::mutex loading;
      std::lock_guard<std::mutex> lock(loading);
      model_ = mj_loadXML(config_.mjcf_path.c_str(), vfs.get(), error, sizeof(error));
    }
    mj_deleteVFS(vfs.get());
    if (!model_) throw ConfigError(config_.mjcf_path + ": MuJoCo cannot load the scene: " + error);
  } catch (...) {
    mj_deleteVFS(vfs.get());
    throw;
  }
  if (model_->opt.integrator != mjINT_EULER) {
    mj_deleteModel(model_);
    model_ = nullptr;
    throw ConfigError(config_.mjcf_path +
                      ": <option integrator>: lockstep stepping (mj_step1/mj_step2) needs \"Euler\"");
  }
  model_->opt.timestep = config_.timestep;
  config_.solver.Apply(&model_->opt);
  data_ = mj_makeData(model_);
  profiling_ = PhysicsProfileEnabled();
  body_owner_.assign(model_->nbody, {-1, -1});
  for (int b = 0; b < model_->nbody; ++b) {
    const char* name = mj_id2name(model_, mjOBJ_BODY, b);
    if (!name) continue;
    const std::string n(name);
    for (size_t a = 0; a < arms_.size(); ++a) {
      const std::string prefix = arms_[a]->name_ + "/";
      if (n.compare(0, prefix.size(), prefix) != 0) continue;
      body_owner_[b] = {static_cast<int>(a), static_cast<int>(arms_[a]->body_names_.size())};
      arms_[a]->body_names_.push_back(n.substr(prefix.size()));
    }
  }
  for (auto& arm : arms_) arm->body_contact_.assign(arm->body_names_.size(), 0.0);
  built_body_mass_.assign(model_->body_mass, model_->body_mass + model_->nbody);
  built_body_inertia_.assign(model_->body_inertia, model_->body_inertia + 3 * model_->nbody);

  for (size_t i = 0; i < arms_.size(); ++i) {
    SimArm& arm = *arms_[i];
    const ArmSetup& setup = config_.arms[i];
    const int n = arm.dof_;
    arm.mj_data_ = data_;
    for (const auto& joint : arm.model_->joints()) {
      const std::string name = setup.name + "/" + joint.name;
      const int id = mj_name2id(model_, mjOBJ_JOINT, name.c_str());
      if (id < 0)
        throw ConfigError(config_.mjcf_path + ": joint '" + name + "' not in the scene; does it have <include file=\"" +
                          setup.include_file + "\"/>?");
      arm.joint_ids_.push_back(id);
      arm.qpos_adr_.push_back(model_->jnt_qposadr[id]);
      arm.dof_adr_.push_back(model_->jnt_dofadr[id]);
      HardenDryFriction(model_, model_->jnt_dofadr[id]);
    }
    if (setup.q_initial.size() != n || !setup.q_initial.allFinite())
      throw ConfigError("scene: arm '" + setup.name + "': initial pose: expected " + std::to_string(n) +
                        " finite values, found " + std::to_string(setup.q_initial.size()));
    for (int k = 0; k < n; ++k) data_->qpos[arm.qpos_adr_[k]] = setup.q_initial(k);
  }
  mj_forward(model_, data_);
  if (config_.filter_contacts) contact_filter_ = FilterUnreachableContacts(model_, data_);

  for (size_t i = 0; i < arms_.size(); ++i) {
    SimArm& arm = *arms_[i];
    const ArmSetup& setup = config_.arms[i];
    // The controller's model wants gravity in its base frame, as the arm is mounted.
    const std::string base = setup.name + "/" + setup.chain.base_link;
    const int body = mj_name2id(model_, mjOBJ_BODY, base.c_str());
    if (body < 0) throw ConfigError(config_.mjcf_path + ": body '" + base + "' not in the scene");
    Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R_WB(data_->xmat + 9 * body);
    const Eigen::Vector3d g_W(model_->opt.gravity[0], model_->opt.gravity[1], model_->opt.gravity[2]);
    ChainSpec chain = setup.chain;
    chain.gravity = R_WB.transpose() * g_W;
    arm.model_ = std::make_unique<RobotModel>(RobotModel::FromUrdfFile(setup.urdf_path, chain));
    const int n = arm.dof_;
    arm.tau_cmd_.setZero(n);
    arm.tau_applied_.setZero(n);
    arm.tau_noise_now_.setZero(n);
    arm.tau_contact_.setZero(n);
    arm.ddq_true_.setZero(n);
    arm.tau_external_.setZero(n);
    arm.tau_limit_ = DriveTorqueLimits(arm.plant_, arm.model_->effort_limits());
    arm.velocity_ = BackwardDifferenceVelocity(arm.plant_.velocity_cutoff, config_.control_period, n);
    arm.q_meas_.setZero(n);
    arm.dq_meas_.setZero(n);
    arm.Sample(model_, data_);
    arm.velocity_.Reset(arm.q_meas_);
    arm.dq_meas_.setZero(n);
    arm.cycle_ = 0;
  }
  saved_qpos_.assign(static_cast<size_t>(std::max(model_->nq, 1)), 0.0);
  saved_qvel_.assign(static_cast<size_t>(std::max(model_->nv, 1)), 0.0);
  saved_act_.assign(static_cast<size_t>(std::max(model_->na, 1)), 0.0);
  efc_contact_.assign(static_cast<size_t>(std::max(model_->njmax, 1)), 0.0);
  qfrc_contact_.assign(static_cast<size_t>(std::max(model_->nv, 1)), 0.0);
}

World::~World() {
  if (!profiling_ || !data_) return;
  for (int t = 0; t < mjNTIMER; ++t) {
    profile_.seconds[t] = data_->timer[t].duration;
    profile_.calls[t] = data_->timer[t].number;
  }
  AddPhysicsProfile(profile_);
}

World::MujocoOwner::~MujocoOwner() {
  if (world->data_) mj_deleteData(world->data_);
  if (world->model_) mj_deleteModel(world->model_);
}

SimArm& World::arm(const std::string& name) {
  for (auto& a : arms_)
    if (a->name_ == name) return *a;
  std::string names;
  for (auto& a : arms_) names += (names.empty() ? "" : ", ") + a->name_;
  throw ConfigError("scene: no arm called '" + name + "' (arms: " + names + ")");
}

void World::SetPointForce(int slot, const std::string& arm_name, const std::string& link, const Eigen::Vector3d& p_L,
                          const Eigen::Vector3d& F_W) {
  if (slot < 0 || slot >= static_cast<int>(point_forces_.size()))
    throw ConfigError("point force: slot " + std::to_string(slot) + " outside 0..7");
  arm(arm_name);  // throws on an unknown arm
  const std::string name = arm_name + "/" + link;
  int body = mj_name2id(model_, mjOBJ_BODY, name.c_str());
  Eigen::Vector3d p_B = p_L;
  if (body < 0) {
    // A link merged into another body (a fixed tool plate, say) keeps its frame as a site.
    const int site = mj_name2id(model_, mjOBJ_SITE, name.c_str());
    if (site < 0) throw ConfigError("point force: '" + name + "' is neither a body nor a link site of the scene");
    body = model_->site_bodyid[site];
    mjtNum R[9];
    mju_quat2Mat(R, model_->site_quat + 4 * site);
    p_B = Eigen::Map<const Eigen::Vector3d>(model_->site_pos + 3 * site) +
          Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(R) * p_L;
  }
  int owner = -1;
  for (size_t a = 0; a < arms_.size(); ++a)
    if (arms_[a]->name_ == arm_name) owner = static_cast<int>(a);
  point_forces_[slot] = {body, owner, p_B, Eigen::Vector3d::Zero()};
  UpdatePointForce(slot, F_W);
}

void World::UpdatePointForce(int slot, const Eigen::Vector3d& F_W) noexcept {
  if (slot < 0 || slot >= static_cast<int>(point_forces_.size())) return;
  PointForce& f = point_forces_[slot];
  if (F_W.allFinite()) {
    f.F_W = F_W;
    return;
  }
  f.F_W.setZero();
  int axis = 0;
  while (axis < 2 && std::isfinite(F_W(axis))) ++axis;
  SimFault e;
  e.kind = SimFault::Kind::kNonFiniteInput;
  e.what = "point force";
  e.arm = f.arm;
  e.joint = -1;
  e.slot = slot;
  e.dof = axis;  // the force's axis (x, y, z)
  e.value = F_W(axis);
  Refuse(e);
}

void SimArm::SetExternalJointTorque(const JointVector& tau) noexcept {
  if (tau.size() == dof_ && tau.allFinite()) {
    tau_external_ = tau;
    return;
  }
  int k = 0;
  while (k < tau.size() && std::isfinite(tau(k))) ++k;
  tau_external_.setZero(dof_);
  SimFault e;
  e.kind = SimFault::Kind::kNonFiniteInput;
  e.what = tau.size() == dof_ ? "external joint torque" : "external joint torque of the wrong size";
  e.arm = index_;
  e.joint = k < tau.size() ? k : -1;
  e.value = k < tau.size() ? tau(k) : static_cast<double>(tau.size());
  if (world_) world_->Refuse(e);
  Hold();
}

void World::Refuse(const SimFault& f) noexcept {
  for (auto& arm : arms_) arm->Hold();
  fault_pending_ = true;
  if (fault_.kind != SimFault::Kind::kNone) return;  // keep the first cause
  fault_ = f;
  fault_.t = data_->time;
}

std::pair<int, int> World::ArmJointOf(int index, bool qpos) const noexcept {
  for (size_t a = 0; a < arms_.size(); ++a) {
    const std::vector<int>& adr = qpos ? arms_[a]->qpos_adr_ : arms_[a]->dof_adr_;
    for (size_t k = 0; k < adr.size(); ++k)
      if (adr[k] == index) return {static_cast<int>(a), static_cast<int>(k)};
  }
  return {-1, -1};
}

std::string World::DescribeFault() const {
  if (fault_.kind == SimFault::Kind::kNone) return "";
  char b[96];
  std::string d = fault_.arm >= 0 ? arms_[fault_.arm]->name_ + " " : std::string();
  if (fault_.kind == SimFault::Kind::kNonFiniteInput) {
    d += fault_.what;
    if (fault_.joint >= 0) d += " at joint " + std::to_string(fault_.joint + 1);
    if (fault_.slot >= 0 && std::string(fault_.what) == "point force") {
      const char* body = fault_.slot < static_cast<int>(point_forces_.size()) && point_forces_[fault_.slot].body >= 0
                             ? mj_id2name(model_, mjOBJ_BODY, point_forces_[fault_.slot].body)
                             : nullptr;
      d += " (slot " + std::to_string(fault_.slot) + (body ? ", on body " + std::string(body) : "") + ", " +
           std::string(1, "xyz"[std::clamp(fault_.dof, 0, 2)]) + " component)";
    }
    if (fault_.slot >= 0 && std::string(fault_.what) == "payload fraction") {
      const char* body = mj_id2name(model_, mjOBJ_BODY, fault_.slot);
      d += std::string(" of ") + (body ? body : "body " + std::to_string(fault_.slot));
    }
    std::snprintf(b, sizeof(b), " is %g, t = %.4f s", fault_.value, fault_.t);
    d += b;
    d += " (refused: not applied; the arms hold)";
  } else {
    d += "unstable simulation: MuJoCo found a ";
    d += fault_.what;
    if (fault_.joint >= 0) d += " at joint " + std::to_string(fault_.joint + 1);
    else if (fault_.dof >= 0) d += " at MuJoCo index " + std::to_string(fault_.dof);
    std::snprintf(b, sizeof(b), " in the substep from t = %.4f s", fault_.t);
    d += b;
    d += " (its reset undone: the world stays at its state before that substep and is no longer integrated)";
  }
  return d;
}

int World::SensorAddress(const std::string& name) const {
  const int id = mj_name2id(model_, mjOBJ_SENSOR, name.c_str());
  if (id >= 0) return model_->sensor_adr[id];
  std::string names;
  for (int i = 0; i < model_->nsensor; ++i) names += (names.empty() ? "" : ", ") + std::string(mj_id2name(model_, mjOBJ_SENSOR, i));
  throw ConfigError(config_.mjcf_path + ": no sensor '" + name + "' (sensors: " + (names.empty() ? "none" : names) + ")");
}

int SimArm::BodyIndex(const std::string& link) const {
  for (size_t i = 0; i < body_names_.size(); ++i)
    if (body_names_[i] == link) return static_cast<int>(i);
  std::string names;
  for (const auto& n : body_names_) names += (names.empty() ? "" : ", ") + n;
  throw ConfigError("arm '" + name_ + "': no body '" + link + "' (bodies: " + names + ")");
}

int World::PayloadId(const std::string& arm, const std::string& payload) const {
  for (const ArmSetup& setup : config_.arms) {
    if (setup.name != arm) continue;
    std::string names;
    for (const auto& p : setup.payloads) {
      if (p.name == payload) return mj_name2id(model_, mjOBJ_BODY, (arm + "/" + payload).c_str());
      names += (names.empty() ? "" : ", ") + p.name;
    }
    throw ConfigError("arm '" + arm + "': no payload '" + payload + "' (payloads: " + (names.empty() ? "none" : names) + ")");
  }
  throw ConfigError("no arm '" + arm + "' in the scene");
}

void World::SetPayloadFraction(int payload_id, double fraction) noexcept {
  if (payload_id <= 0 || payload_id >= model_->nbody) return;
  if (!std::isfinite(fraction)) {
    SimFault e;
    e.kind = SimFault::Kind::kNonFiniteInput;
    e.what = "payload fraction";
    e.arm = body_owner_[payload_id].first;
    e.slot = payload_id;
    e.value = fraction;
    Refuse(e);
    return;
  }
  fraction = std::clamp(fraction, 0.0, 1.0);
  model_->body_mass[payload_id] = fraction * built_body_mass_[payload_id];
  for (int k = 0; k < 3; ++k) model_->body_inertia[3 * payload_id + k] = fraction * built_body_inertia_[3 * payload_id + k];
}

void World::ClearPointForces() noexcept {
  for (auto& f : point_forces_) f.body = -1;
  for (int i = 0; i < 6 * model_->nbody; ++i) data_->xfrc_applied[i] = 0.0;
}

void World::ApplyPointForces() noexcept {
  for (const auto& f : point_forces_)
    if (f.body >= 0)
      for (int i = 0; i < 6; ++i) data_->xfrc_applied[6 * f.body + i] = 0.0;
  for (const auto& f : point_forces_) {
    if (f.body < 0) continue;
    // xfrc_applied is a force and a torque about the body's centre of mass, in world axes.
    Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R(data_->xmat + 9 * f.body);
    const Eigen::Vector3d p_W = Eigen::Map<const Eigen::Vector3d>(data_->xpos + 3 * f.body) + R * f.p_B;
    const Eigen::Vector3d com = Eigen::Map<const Eigen::Vector3d>(data_->xipos + 3 * f.body);
    const Eigen::Vector3d torque = (p_W - com).cross(f.F_W);
    for (int i = 0; i < 3; ++i) {
      data_->xfrc_applied[6 * f.body + i] += f.F_W(i);
      data_->xfrc_applied[6 * f.body + 3 + i] += torque(i);
    }
  }
}

int World::warning_count() const noexcept {
  int n = 0;
  for (int i = 0; i < mjNWARNING; ++i) n += data_->warning[i].number;
  return n;
}

void World::AccumulateContacts(double weight) noexcept {
  if (data_->ncon == 0) return;
  const int nefc = data_->nefc;
  bool any = false;
  for (int r = 0; r < nefc; ++r) {
    const int type = data_->efc_type[r];
    const bool contact = type == mjCNSTR_CONTACT_FRICTIONLESS || type == mjCNSTR_CONTACT_PYRAMIDAL ||
                         type == mjCNSTR_CONTACT_ELLIPTIC;
    efc_contact_[r] = contact ? data_->efc_force[r] : 0.0;
    any = any || contact;
  }
  if (!any) return;
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    if (c.efc_address < 0) continue;
    mjtNum f[6];
    mj_contactForce(model_, data_, i, f);
    for (const int g : {c.geom1, c.geom2}) {
      const auto [a, k] = body_owner_[model_->geom_bodyid[g]];
      if (a >= 0) arms_[a]->body_contact_[k] += weight * f[0];
    }
  }
  mj_mulJacTVec(model_, data_, qfrc_contact_.data(), efc_contact_.data());
  for (auto& arm : arms_)
    for (int k = 0; k < arm->dof_; ++k) arm->tau_contact_(k) += weight * qfrc_contact_[arm->dof_adr_[k]];
}

namespace {

// MuJoCo's checks (mj_checkPos, mj_checkVel in mj_step1; mj_checkAcc in mj_step2) that reset
// mjData when they find a NaN or a value beyond mjMAXVAL.
constexpr std::array<std::pair<int, const char*>, 3> kInstability{
    {{mjWARN_BADQPOS, "bad qpos"}, {mjWARN_BADQVEL, "bad qvel"}, {mjWARN_BADQACC, "bad qacc"}}};

}  // namespace

Status World::Step() noexcept {
  if (frozen_) {
    // The state is the last finite one; only the clock moves, so a run ends with its record.
    data_->time += config_.control_period;
    for (auto& arm : arms_) arm->Sample(model_, data_);
    return Status::kFault;
  }
  for (auto& arm : arms_) {
    arm->tau_contact_.setZero();
    std::fill(arm->body_contact_.begin(), arm->body_contact_.end(), 0.0);
    for (int k = 0; k < arm->dof_; ++k)
      arm->tau_noise_now_(k) = arm->plant_.torque_noise(k) > 0 ? arm->plant_.torque_noise(k) * arm->normal_(arm->rng_) : 0.0;
  }
  std::array<int, kInstability.size()> before{};
  for (size_t i = 0; i < kInstability.size(); ++i) before[i] = data_->warning[kInstability[i].first].number;
  const double weight = 1.0 / substeps_;
  for (int s = 0; s < substeps_; ++s) {
    std::copy(data_->qpos, data_->qpos + model_->nq, saved_qpos_.begin());
    std::copy(data_->qvel, data_->qvel + model_->nv, saved_qvel_.begin());
    std::copy(data_->act, data_->act + model_->na, saved_act_.begin());
    saved_time_ = data_->time;
    mj_step1(model_, data_);
    ApplyPointForces();
    for (auto& arm : arms_) arm->ApplySubstep(model_, data_);
    mj_step2(model_, data_);
    // A check that fired has reset mjData (qpos0, time 0): undo it and stop integrating.
    int fired = -1;
    for (size_t i = 0; i < kInstability.size() && fired < 0; ++i)
      if (data_->warning[kInstability[i].first].number != before[i]) fired = static_cast<int>(i);
    if (fired >= 0) {
      const int index = data_->warning[kInstability[fired].first].lastinfo;
      std::copy(saved_qpos_.begin(), saved_qpos_.begin() + model_->nq, data_->qpos);
      std::copy(saved_qvel_.begin(), saved_qvel_.begin() + model_->nv, data_->qvel);
      std::copy(saved_act_.begin(), saved_act_.begin() + model_->na, data_->act);
      data_->time = saved_time_;
      mju_zero(data_->qfrc_applied, model_->nv);
      mju_zero(data_->xfrc_applied, 6 * model_->nbody);
      mj_forward(model_, data_);
      data_->time = saved_time_ + (substeps_ - s) * model_->opt.timestep;  // the period ends on time
      const bool qpos = kInstability[fired].first == mjWARN_BADQPOS;
      const auto [a, k] = ArmJointOf(index, qpos);
      SimFault e;
      e.kind = SimFault::Kind::kUnstable;
      e.what = kInstability[fired].second;
      e.arm = a;
      e.joint = k;
      e.dof = index;
      Refuse(e);
      if (fault_.kind == SimFault::Kind::kUnstable) fault_.t = saved_time_;
      frozen_ = true;
      fault_pending_ = false;
      for (auto& arm : arms_) arm->Sample(model_, data_);
      return Status::kFault;
    }
    if (s == 0)
      for (auto& arm : arms_)
        for (int k = 0; k < arm->dof_; ++k) arm->ddq_true_(k) = data_->qacc[arm->dof_adr_[k]];
    AccumulateContacts(weight);
    if (profiling_) {
      ++profile_.substeps;
      profile_.contacts += data_->ncon;
      profile_.constraint_rows += data_->nefc;
      profile_.solver_iterations += data_->solver_iter;
    }
  }
  for (auto& arm : arms_) arm->Sample(model_, data_);
  if (fault_pending_) {
    fault_pending_ = false;
    return Status::kFault;
  }
  return Status::kOk;
}

void SimArm::ApplySubstep(const mjModel*, mjData* d) noexcept {
  for (int k = 0; k < dof_; ++k) {
    const double v = d->qvel[dof_adr_[k]];
    const double drive = holding_ ? -plant_.hold_damping(k) * v
                                  : tau_cmd_(k) + tau_noise_now_(k) - plant_.offset(k);
    const double outside = k < tau_external_.size() ? tau_external_(k) : 0.0;
    // Dry friction up to F_s is MuJoCo's frictionloss; sliding lowers it towards F_c.
    const double x = v / plant_.stribeck_velocity;
    const double sign = (v > 0) - (v < 0);
    const double relief = (plant_.stiction(k) - plant_.coulomb(k)) * (1.0 - std::exp(-x * x)) * sign;
    d->qfrc_applied[dof_adr_[k]] = drive + outside - plant_.viscous(k) * v + relief;
    tau_applied_(k) = drive;
  }
}

void SimArm::Sample(const mjModel*, const mjData* d) noexcept {
  for (int k = 0; k < dof_; ++k)
    q_meas_(k) = Quantize(d->qpos[qpos_adr_[k]], plant_.encoder_resolution(k));
  dq_meas_ = velocity_.Step(q_meas_);
  t_ = d->time;
  ++cycle_;
}

Status SimArm::Read(ArmState* state) noexcept {
  state->t = t_;
  state->q = q_meas_;
  state->dq = dq_meas_;
  state->tau_cmd = tau_cmd_;
  state->cycle = cycle_;
  state->status = holding_ ? Status::kFault : Status::kOk;
  return state->status;
}

Status SimArm::Write(const JointVector& tau) noexcept {
  const Status s = DriveCommand(plant_, tau_limit_, tau, &tau_cmd_);
  if (s == Status::kBadSize || s == Status::kNotFinite) Hold();
  return s;
}

JointVector SimArm::TrueQ() const noexcept {
  JointVector q(dof_);
  for (int k = 0; k < dof_; ++k) q(k) = mj_data_->qpos[qpos_adr_[k]];
  return q;
}

JointVector SimArm::TrueDq() const noexcept {
  JointVector dq(dof_);
  for (int k = 0; k < dof_; ++k) dq(k) = mj_data_->qvel[dof_adr_[k]];
  return dq;
}

}  // namespace s4c::sim

#include <s4c/hw/sim_backend.h>

#include <s4c/controller/io/archive.h>
#include <s4c/controller/io/atomic_file.h>
#include <s4c/controller/model/dynamics.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/door_study.h>
#include <s4c/scenarios/hand_plan.h>
#include <s4c/sim/door.h>
#include <s4c/sim/door_hand.h>
#include <s4c/sim/world.h>

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <optional>
#include <limits>
#include <sstream>

namespace s4c::hw {

namespace {

// A door-study file, not a trial scenario: it has the door study's door: or operator: block
// (in itself or in a base file it extends).
bool IsDoorScenario(const std::string& path) {
  const yaml::Document doc = yaml::Document::Open(path, "scenario file", /*allow_base=*/true);
  for (const yaml::Layer& layer : doc.layers())
    if (layer.node.IsMap() && (layer.node["door"] || layer.node["operator"])) return true;
  return false;
}

constexpr double kGravity = 9.81;                      // as the lockstep trial's weight torque
constexpr double kScaleResolution = 1e-4 * kGravity;   // 0.1 g in newtons, as the lockstep's scale
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Tick = the world's step over the period (holding the torques just written), then the wait
// for the next absolute deadline. The cycle's work therefore includes the physics.
class PacedClock final : public Clock {
 public:
  PacedClock(sim::World& world, RealTimeClock& rt) : world_(world), rt_(rt) {}
  double period() const noexcept override { return rt_.period(); }
  double now() const noexcept override { return rt_.now(); }
  Status Tick() noexcept override {
    const Status stepped = world_.Step();
    return Worse(stepped, rt_.Tick());
  }
  std::string DescribeFault() const override {
    const std::string sim = world_.DescribeFault();
    const std::string rt = rt_.DescribeFault();
    return sim.empty() ? rt : rt.empty() ? sim : sim + "; " + rt;
  }

 private:
  sim::World& world_;
  RealTimeClock& rt_;
};

class SimBackend final : public ArmProgramBackend, public LoopHooks {
 public:
  explicit SimBackend(const ArmProgramContext& c) : side_(c.side), leader_(c.deployment.leader()) {
    const Deployment& d = c.deployment;
    const SimBackendConfig& s = d.sim;
    const bool has_scenario = !s.scenario.empty();
    door_scenario_ = has_scenario && IsDoorScenario(s.scenario);
    if (door_scenario_)
      door_study_ = scenarios::LoadDoorStudy(s.scenario);
    else if (has_scenario)
      experiment_ = scenarios::LoadExperiment(s.scenario);
    kind_ = s.operator_kind;
    const std::string what = door_scenario_ ? "door"
                             : experiment_.kind == scenarios::ExperimentKind::kFreeMotion ? "free_motion"
                                                                                         : "hard_contact";
    if (kind_ == SimOperator::kFreeMotion && what != "free_motion")
      throw ConfigError(d.file + ": sim.operator: free_motion needs a free-motion scenario; " + s.scenario + " is " + what);
    if (kind_ == SimOperator::kWeights && what != "hard_contact")
      throw ConfigError(d.file + ": sim.operator: weights needs a hard-contact scenario; " + s.scenario + " is " + what);
    if (kind_ == SimOperator::kDoor && !door_scenario_)
      throw ConfigError(d.file + ": sim.operator: door needs a door scenario (its operator: block); " + s.scenario + " is " + what);
    if ((kind_ == SimOperator::kFreeMotion || kind_ == SimOperator::kWeights) && s.magnitude >= experiment_.magnitudes())
      throw ConfigError(d.file + ": sim.magnitude: " + std::to_string(s.magnitude) + ", but " + s.scenario + " has " +
                        std::to_string(experiment_.magnitudes()) + " magnitudes");
    magnitude_ = s.magnitude;
    trial_ = s.trial;
    delay_ = s.operator_delay;

    const std::string scene_path = !s.scene.empty()   ? s.scene
                                   : door_scenario_  ? scenarios::ModelPath(door_study_.scene)
                                   : has_scenario    ? scenarios::ModelPath(experiment_.scene)
                                                     : scenarios::ModelPath("scenes/teleop.yaml");
    sim::SceneConfig scene = scenarios::LoadScene(scene_path);
    if (door_scenario_)
      scene.seed = door_study_.settings.seed;  // the lockstep door run's
    else if (has_scenario)
      scene.seed = scenarios::TrialSeed(experiment_, magnitude_, trial_);
    const JointVector start = s.start.size()    ? s.start
                              : door_scenario_ ? door_study_.settings.start
                              : has_scenario   ? experiment_.start
                                               : JointVector();
    for (sim::ArmSetup& a : scene.arms)
      if (start.size()) a.q_initial = start;
    // The hand plan is mapped through both arms' kinematics and the door's world frame, as the
    // lockstep run maps it: in a world of the whole scene, built here once and dropped.
    scenarios::MappedPlan mapped;
    if (kind_ == SimOperator::kDoor) {
      sim::World both(scene);
      mapped = scenarios::MapPlanToLeader(door_study_, both);
    }
    bool found = false;
    for (sim::ArmSetup& a : scene.arms) {
      if (a.name == d.role) {
        found = true;
        // The lockstep hangs the weight on the leader's tool in every hard-contact trial.
        if (kind_ == SimOperator::kWeights) scenarios::AddTrialWeight(experiment_, magnitude_, &a);
        if (kind_ == SimOperator::kDoor) sim::AddHandPayload(&a, door_study_.hand.hand_link, door_study_.hand);
      } else {
        scene.omit_arms.push_back(a.name);
      }
    }
    if (!found) throw ConfigError(scene_path + ": arms: no arm '" + d.role + "' for this side");
    world_ = std::make_unique<sim::World>(scene);
    arm_ = &world_->arm(d.role);
    if (arm_->dof() != c.model.dof())
      throw ConfigError(d.file + ": arm: the controller's arm has " + std::to_string(c.model.dof()) + " joints, the scene's '" +
                        d.role + "' " + std::to_string(arm_->dof()));
    if (std::abs(world_->control_period() - d.realtime.period) > 1e-12)
      throw ConfigError(d.file + ": realtime.period: " + FormatNumber(d.realtime.period) + " s, the scene's control period " +
                        FormatNumber(world_->control_period()) + " s");
    clock_ = std::make_unique<PacedClock>(*world_, c.clock);
    ws_ = std::make_unique<DynamicsWorkspace>(arm_->model());
    const int n = arm_->dof();
    human_.setZero(n);
    truth_.setZero(n);
    q_true_.setZero(n);
    if (kind_ == SimOperator::kWeights) {
      weight_link_ = arm_->model().LinkIndex(experiment_.weight_link);
      weight_body_ = world_->PayloadId(d.role, "weight");
      weight_ = experiment_.WeightKg(magnitude_);
      world_->SetPayloadFraction(weight_body_, 0.0);
    }
    if (kind_ == SimOperator::kDoor) {
      plan_.emplace(scenarios::MakeHandPlan(door_study_, *world_, mapped));
      hand_ = std::make_unique<sim::OperatorHand>(*world_, d.role, door_study_.hand.hand_link, door_study_.hand);
    }
    if (!leader_) {
      for (int i = 0; i < world_->model()->nsensor; ++i) {
        const char* name = mj_id2name(world_->model(), mjOBJ_SENSOR, i);
        if (name && std::string(name) == "kitchen_scale") scale_ = world_->SensorAddress("kitchen_scale");
      }
      // The follower's side of the door study: the latch is this world's to keep.
      if (door_scenario_) door_ = std::make_unique<sim::Door>(*world_, door_study_.door);
    }
    const char* names[] = {"none", "free_motion", "weights", "door"};
    std::string op = "no operator";
    if (kind_ == SimOperator::kDoor)
      op = "operator door: the hand plan of " + s.scenario + " (" + std::to_string(door_study_.hand.waypoints.size()) +
           " waypoints, " + FormatNumber(door_study_.duration) + " s)";
    else if (kind_ != SimOperator::kNone)
      op = std::string("operator ") + names[static_cast<int>(kind_)] + " of " + s.scenario + " magnitude " +
           std::to_string(magnitude_) + " trial " + std::to_string(trial_);
    if (kind_ != SimOperator::kNone) op += ", from " + FormatNumber(delay_) + " s after linking";
    describe_ = "sim: scene " + scene_path + " (seed " + std::to_string(scene.seed) + ", '" + d.role + "' alone), " + op +
                (door_ ? "; " + door_->Describe() : std::string());
  }

  ArmBackend& arm() noexcept override { return *arm_; }
  Clock& clock() noexcept override { return *clock_; }
  LoopHooks* hooks() noexcept override { return this; }
  std::string Describe() const override { return describe_; }

  std::vector<std::string> ExtraColumns() const override {
    std::vector<std::string> c;
    const int n = arm_->dof();
    if (leader_) c.push_back("operator_t[s]");
    for (int j = 0; j < n; ++j) c.push_back("q_true.J" + std::to_string(j + 1) + "[rad]");
    const std::string truth = leader_ ? "tau_h_true" : "tau_e_true";
    for (int j = 0; j < n; ++j) c.push_back(truth + ".J" + std::to_string(j + 1) + "[N m]");
    if (!leader_) c.push_back("scale[N]");
    if (hand_) {
      // The door log's names (scenarios::MakeDoorLog), world frame.
      for (const char* x : {"x", "y", "z"}) c.push_back(std::string("hand_position.") + x + "[m]");
      for (const char* x : {"x", "y", "z"}) c.push_back(std::string("hand_target.") + x + "[m]");
      for (const char* x : {"x", "y", "z"}) c.push_back(std::string("hand_force.") + x + "[N]");
      c.push_back("phase[1]");
    }
    if (door_) {
      c.push_back("door_angle[rad]");
      c.push_back("handle_angle[rad]");
      c.push_back("latched[1]");
    }
    return c;
  }
  void RecordExtra(const RunLoop&, double* v) const noexcept override {
    int k = 0;
    if (leader_) v[k++] = started_ ? t_op_ : kNaN;
    for (int j = 0; j < q_true_.size(); ++j) v[k++] = q_true_(j);
    for (int j = 0; j < truth_.size(); ++j) v[k++] = truth_(j);
    if (!leader_) v[k++] = scale_ >= 0 ? kScaleResolution * std::nearbyint(world_->data()->sensordata[scale_] / kScaleResolution) : kNaN;
    if (hand_) {
      for (int i = 0; i < 3; ++i) v[k++] = hand_->position()(i);
      for (int i = 0; i < 3; ++i) v[k++] = target_.x(i);
      for (int i = 0; i < 3; ++i) v[k++] = hand_->force()(i);
      v[k++] = static_cast<double>(phase_);
    }
    if (door_) {
      v[k++] = door_->angle();
      v[k++] = door_->handle_angle();
      v[k++] = door_->latched() ? 1.0 : 0.0;
    }
  }

  // The operator starts once the side is fully linked (plus the configured delay), so that its
  // torques meet the follower as the lockstep trial's do, which start linked.
  void BeforeCycle(const RunLoop&) override {
    const double t = world_->time();
    if (!started_ && kind_ != SimOperator::kNone && side_.link_life().state() == LinkState::kLinked) {
      if (linked_at_ < 0) linked_at_ = t;
      if (t - linked_at_ >= delay_ - 1e-12) {
        started_ = true;
        t0_ = t;
      }
    }
    t_op_ = started_ ? t - t0_ : 0.0;
    if (kind_ == SimOperator::kFreeMotion) {
      if (started_)
        scenarios::OperatorTorque(experiment_, magnitude_, trial_, t_op_, &human_);
      else
        human_.setZero();
      arm_->SetExternalJointTorque(human_);
    } else if (kind_ == SimOperator::kWeights) {
      loaded_ = started_ ? scenarios::WeightLoaded(experiment_, t_op_) : 0.0;
      world_->SetPayloadFraction(weight_body_, loaded_);
    } else if (kind_ == SimOperator::kDoor) {
      // Until then the hand holds the plan's start: the tool where the arm stood at start-up.
      plan_->At(t_op_, &target_, &phase_);
      hand_->Apply(target_);
    }
    if (door_) door_->Update();
  }
  // The truth of the cycle, as the lockstep trial records it (the state at the cycle's start
  // for the operator's torque; after the step for the arm's position).
  void AfterCycle(const RunLoop&) override {
    q_true_ = arm_->TrueQ();
    if (!leader_) {
      truth_ = -arm_->TrueContactTorque();  // what the follower pushes on its surroundings with
    } else if (kind_ == SimOperator::kDoor) {
      truth_ = hand_->joint_torque();  // the grasp force and wrist torque through J^T, as the door log's
    } else if (kind_ == SimOperator::kWeights) {
      ForwardKinematics(arm_->model(), *ws_, q_true_);
      PointJacobian(arm_->model(), *ws_, weight_link_, experiment_.weight_offset, &J_);
      truth_ = J_.topRows<3>().transpose() * Eigen::Vector3d(0, 0, -loaded_ * weight_ * kGravity);
    } else {
      truth_ = human_;
    }
  }

 private:
  const ArmSide& side_;
  bool leader_;
  scenarios::ExperimentConfig experiment_;
  SimOperator kind_ = SimOperator::kNone;
  int magnitude_ = 0, trial_ = 0;
  double delay_ = 0;
  std::unique_ptr<sim::World> world_;
  sim::SimArm* arm_ = nullptr;
  std::unique_ptr<PacedClock> clock_;
  std::unique_ptr<DynamicsWorkspace> ws_;
  Jacobian J_;
  JointVector human_, truth_, q_true_;
  int weight_link_ = -1, weight_body_ = -1, scale_ = -1;
  double weight_ = 0, loaded_ = 0;
  bool started_ = false;
  double linked_at_ = -1, t0_ = 0, t_op_ = 0;
  std::string describe_;
  // The door study (a door scenario): the leader's hand and its plan, the follower's latch.
  bool door_scenario_ = false;
  scenarios::DoorStudyConfig door_study_;
  std::optional<scenarios::HandPlan> plan_;
  std::unique_ptr<sim::OperatorHand> hand_;
  std::unique_ptr<sim::Door> door_;
  sim::HandTarget target_;
  int phase_ = 0;
};

// A per-arm log (ArmProgram's CSV): its header and rows; empty cells and "nan" read as NaN.
struct Csv {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int Column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name || header[i].rfind(name + "[", 0) == 0) return static_cast<int>(i);
    throw ConfigError(path + ": no column '" + name + "'");
  }
  double At(std::size_t row, int col) const { return rows[row][col]; }
};

Csv ReadCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot read the side's log");
  Csv c;
  c.path = path;
  std::string line, cell;
  if (!std::getline(in, line)) throw ConfigError(path + ": empty log");
  std::stringstream h(line);
  while (std::getline(h, cell, ',')) c.header.push_back(cell);
  std::size_t number = 1;
  while (std::getline(in, line)) {
    ++number;
    std::vector<double> row;
    std::stringstream r(line);
    while (std::getline(r, cell, ',')) {
      char* end = nullptr;
      const double v = cell.empty() ? kNaN : std::strtod(cell.c_str(), &end);
      if (!cell.empty() && end == cell.c_str()) throw ConfigError(path + ":" + std::to_string(number) + ": expected a number, found '" + cell + "'");
      row.push_back(v);
    }
    while (row.size() < c.header.size()) row.push_back(kNaN);  // a trailing empty cell
    c.rows.push_back(std::move(row));
  }
  return c;
}

Eigen::VectorXd Joints(const Csv& c, std::size_t row, const std::string& name, int n) {
  Eigen::VectorXd v(n);
  for (int j = 0; j < n; ++j) v(j) = c.At(row, c.Column(name + ".J" + std::to_string(j + 1)));
  return v;
}

}  // namespace

std::unique_ptr<ArmProgramBackend> MakeSimBackend(const ArmProgramContext& context) {
  return std::make_unique<SimBackend>(context);
}

scenarios::TrialLog ArmLogsToTrial(const scenarios::ExperimentConfig& config, const std::string& leader_dir,
                                   const std::string& follower_dir) {
  const Csv L = ReadCsv(leader_dir + "/" + kSideLogFile);
  int n = 0;
  while (std::any_of(L.header.begin(), L.header.end(), [&](const std::string& h) { return h.rfind("q.J" + std::to_string(n + 1) + "[", 0) == 0; })) ++n;
  if (n == 0) throw ConfigError(L.path + ": no joint columns q.J1...");
  const int op = L.Column("operator_t");
  std::vector<std::size_t> rows;
  for (std::size_t k = 0; k < L.rows.size(); ++k) {
    const double t = L.At(k, op);
    if (std::isfinite(t) && t < config.duration - 1e-9) rows.push_back(k);
  }
  if (rows.empty()) throw ConfigError(L.path + ": the operator never started (the side never linked?)");
  std::optional<Csv> F;
  if (!follower_dir.empty()) F = ReadCsv(follower_dir + "/" + kSideLogFile);
  if (F) {
    // The leader's last messages may never have reached the follower before it stopped (the
    // programs stop on their own clocks, the follower a one-way delay behind): those rows have
    // no follower row to pair with and are left out of the score.
    const int f_peer_t = F->Column("peer_t"), l_t = L.Column("t");
    double heard = -std::numeric_limits<double>::infinity();
    for (std::size_t f = 0; f < F->rows.size(); ++f)
      if (std::isfinite(F->At(f, f_peer_t))) heard = std::max(heard, F->At(f, f_peer_t));
    while (!rows.empty() && L.At(rows.back(), l_t) > heard + 1e-9) rows.pop_back();
    if (rows.empty()) throw ConfigError(F->path + ": the follower heard none of the leader's operated cycles");
  }
  scenarios::TrialLog out;
  out.log = scenarios::MakeTrialLog(n, rows.size());
  Log& log = out.log;
  const int c_t = log.Index("t"), c_ql = log.Index("q_l"), c_qf = log.Index("q_f"), c_dql = log.Index("dq_l"),
            c_dqf = log.Index("dq_f"), c_h = log.Index("tau_h_hat"), c_e = log.Index("tau_e_hat"), c_ht = log.Index("tau_h_true"),
            c_et = log.Index("tau_e_true"), c_s = log.Index("scale"), c_sat_l = log.Index("sat_l"),
            c_sat_f = log.Index("sat_f");
  // A side's `saturated` bit mask as the trial log's 0/1 flags (unknown without the column).
  JointVector flags;
  const auto saturated = [&](const Csv& c, std::size_t row, int channel) {
    SaturationFlags(static_cast<std::uint32_t>(c.At(row, c.Column("saturated"))), n, &flags);
    log.Set(channel, flags);
  };
  const int l_t = L.Column("t"), l_status = L.Column("status");
  std::size_t f = 0;
  for (std::size_t k : rows) {
    log.NewRow();
    log.Set(c_t, L.At(k, op));
    log.Set(c_ql, Joints(L, k, "q_true", n));
    log.Set(c_dql, Joints(L, k, "dq", n));
    log.Set(c_h, -Joints(L, k, "tau_ext", n));
    log.Set(c_ht, Joints(L, k, "tau_h_true", n));
    if (L.At(k, l_status) == static_cast<double>(Status::kFault)) ++out.faults;
    saturated(L, k, c_sat_l);
    if (F) {
      // The follower's first row that had the leader's message of this time (or a newer one).
      const int f_peer_t = F->Column("peer_t");
      const double t_l = L.At(k, l_t);
      while (f < F->rows.size() && !(F->At(f, f_peer_t) >= t_l - 1e-9)) ++f;
      if (f >= F->rows.size()) throw ConfigError(F->path + ": ends before the leader's time " + FormatNumber(t_l) + " s");
      log.Set(c_qf, Joints(*F, f, "q_true", n));
      log.Set(c_dqf, Joints(*F, f, "dq", n));
      log.Set(c_e, Joints(*F, f, "tau_ext", n));
      log.Set(c_et, Joints(*F, f, "tau_e_true", n));
      log.Set(c_s, F->At(f, F->Column("scale")));
      if (F->At(f, F->Column("status")) == static_cast<double>(Status::kFault)) ++out.faults;
      saturated(*F, f, c_sat_f);
    } else {
      log.Set(c_qf, Joints(L, k, "peer_q", n));
      log.Set(c_dqf, Eigen::VectorXd::Constant(n, kNaN));
      log.Set(c_e, Joints(L, k, "peer_tau_ext", n));
      log.Set(c_et, Eigen::VectorXd::Constant(n, kNaN));
      log.Set(c_s, 0.0);
    }
  }
  if (out.faults) out.fault_description = std::to_string(out.faults) + " faulted cycles in the per-arm logs";
  return out;
}

int ScoreArmLogsCommand(const std::vector<std::string>& args) {
  if (args.size() < 2 || args.size() > 3) {
    std::fprintf(stderr, "s4c-arm score: expected SCENARIO LEADER_DIR [FOLLOWER_DIR]\n");
    return 2;
  }
  const scenarios::ExperimentConfig config = scenarios::LoadExperiment(scenarios::ModelPath(args[0]));
  const scenarios::TrialLog trial = ArmLogsToTrial(config, args[1], args.size() > 2 ? args[2] : "");
  const scenarios::TrialMetrics m = scenarios::Score(config, trial);
  const bool F_given = args.size() > 2;  // without the follower's log its saturation is unknown
  auto vec = [](const JointVector& v) {
    std::string s = "[";
    for (int j = 0; j < v.size(); ++j) s += (j ? ", " : "") + (std::isfinite(v(j)) ? FormatNumber(v(j)) : std::string("null"));
    return s + "]";
  };
  std::string json = "{\"scenario\": \"" + config.name + "\", \"rows\": " + std::to_string(trial.log.rows()) +
                     ", \"faults\": " + std::to_string(trial.faults);
  if (config.kind == scenarios::ExperimentKind::kFreeMotion) {
    json += ", \"tracking_nrmse\": " + vec(m.tracking_nrmse) + ", \"leader_impedance\": " + vec(m.leader_impedance) +
            ", \"group_tracking_nrmse\": " + vec(m.group_tracking_nrmse);
  } else {
    json += ", \"force_tracking_nrmse\": " + vec(m.force_tracking_nrmse) + ", \"z11\": " + vec(m.z11) +
            ", \"group_z11\": " + vec(m.group_z11) + ", \"scale_mean_newton\": " + FormatNumber(m.scale_mean_newton);
  }
  json += ", \"max_position_error\": " + FormatNumber(m.max_position_error);
  json += ", \"saturation\": {\"leader\": {\"fraction\": " + vec(m.saturation[0].fraction) + ", \"seconds\": " +
          vec(m.saturation[0].seconds) + "}";
  if (F_given) json += ", \"follower\": {\"fraction\": " + vec(m.saturation[1].fraction) + ", \"seconds\": " +
                       vec(m.saturation[1].seconds) + "}";
  json += "}}";
  std::printf("%s\n", json.c_str());
  WriteFileAtomically(args[1] + "/metrics.json", json + "\n");
  return 0;
}

}  // namespace s4c::hw

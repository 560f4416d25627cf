#include <s4c/scenarios/identification.h>

#include <s4c/controller/ident/signal.h>
#include <s4c/controller/limits.h>
#include <s4c/controller/run/run_loop.h>
#include <s4c/controller/teleop/joint_hold.h>
#include <s4c/sim/lockstep_clock.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/memory.h>
#include <s4c/scenarios/scoring.h>

#include <Eigen/Cholesky>

#include <chrono>
#include <cmath>
#include <memory>
#include <random>

namespace s4c::scenarios {

void ProcessingOptions::Validate() const {
  if (filter_order < 1 || filter_order > 8) throw ConfigError("processing: filter_order must be in 1..8");
  if (!(cutoff_hz > 0)) throw ConfigError("processing: cutoff_hz must be > 0");
  if (!(trim_start >= 0) || !(trim_end >= 0)) throw ConfigError("processing: trim_start and trim_end must be >= 0 s");
  if (source != "measured" && source != "truth")
    throw ConfigError("processing: source: expected 'measured' or 'truth', found '" + source + "'");
}

void IdentificationConfig::Validate() const {
  processing.Validate();
  const double trims = processing.trim_start + processing.trim_end;
  // Identification keeps every sample, so the lengths bound its memory (controller/limits.h).
  const double longest = limits::kMaxIdentificationSeconds;
  if (!(duration > trims && duration <= longest))
    throw FieldError(&duration, "duration", "expected a finite length > the trims (" + FormatNumber(trims) +
                                                " s) and <= " + FormatNumber(longest) + " s, found " + FormatNumber(duration));
  if (validation_trajectories < 1 || validation_trajectories > limits::kMaxTrials)
    throw FieldError(&validation_trajectories, "validation_trajectories",
                     "expected 1 to " + std::to_string(limits::kMaxTrials) + ", found " +
                         std::to_string(validation_trajectories));
  if (!(validation_duration > trims && validation_duration <= longest))
    throw FieldError(&validation_duration, "validation_duration",
                     "expected a finite length > the trims (" + FormatNumber(trims) + " s) and <= " +
                         FormatNumber(longest) + " s, found " + FormatNumber(validation_duration));
  if (excitation.max_evaluations < 1)
    throw FieldError(&excitation.max_evaluations, "excitation.max_evaluations",
                     "expected >= 1, found " + std::to_string(excitation.max_evaluations));
  if (!(excitation.max_seconds > 0 && excitation.max_seconds <= limits::kMaxOptimizerSeconds))
    throw FieldError(&excitation.max_seconds, "excitation.max_seconds",
                     "expected > 0 and <= " + FormatNumber(limits::kMaxOptimizerSeconds) + " s, found " +
                         FormatNumber(excitation.max_seconds));
}

Log MakeIdentLog(int n, std::size_t rows, const std::string& run, double duration) {
  Log log;
  log.AddScalar("t", "s", "time of the measurement");
  log.AddJoints("q", "rad", n, "measured joint positions");
  log.AddJoints("dq", "rad/s", n, "reported joint velocities");
  log.AddJoints("tau", "N m", n, "commanded torque of the cycle, as the drives took it");
  log.AddJoints("q_true", "rad", n, "true joint positions");
  log.AddJoints("dq_true", "rad/s", n, "true joint velocities");
  log.AddJoints("ddq_true", "rad/s^2", n, "true joint accelerations at the start of the period");
  log.AddJoints("tau_applied", "N m", n, "torque the drives applied");
  log.AddJoints("tau_contact_true", "N m", n, "joint torques of contact forces (should stay zero)");
  ReserveLog(&log, rows, run, duration < 0 ? 0.002 * static_cast<double>(rows) : duration);
  return log;
}

namespace {

// The hold controller with its reference moved along the excitation trajectory each cycle.
class ExcitationTracker final : public Controller {
 public:
  ExcitationTracker(const RobotModel& model, const FourierTrajectory& traj, double t0, const JointVector& q0, double period)
      : hold_(model, PidGains::PaperTableII(), q0, period), traj_(traj), t0_(t0) {}
  int dof() const noexcept override { return hold_.dof(); }
  void Reset(const ArmState& s) noexcept override { hold_.Reset(s); }
  Status Update(const ArmState& s, const Message* in, JointVector* tau, Message* out) noexcept override {
    traj_.Evaluate(s.t - t0_, &q_ref_, &dq_ref_, &ddq_ref_);
    hold_.set_reference(q_ref_);
    return hold_.Update(s, in, tau, out);
  }
  Fault fault() const noexcept override { return hold_.fault(); }

 private:
  JointHoldController hold_;
  const FourierTrajectory& traj_;
  double t0_;
  JointVector q_ref_, dq_ref_, ddq_ref_;
};

// Logs the tracked arm: what it reports and its truth before the step, then what the step did.
struct IdentHooks final : LoopHooks {
  Log& log;
  sim::SimArm& arm;
  int target;
  bool failed = false;
  ArmState next;
  int t, q, dq, tau, q_true, dq_true, ddq_true, applied, contact;
  IdentHooks(Log& l, sim::SimArm& a, int i)
      : log(l), arm(a), target(i), next(ArmState::Zero(a.dof())), t(l.Index("t")), q(l.Index("q")), dq(l.Index("dq")),
        tau(l.Index("tau")), q_true(l.Index("q_true")), dq_true(l.Index("dq_true")), ddq_true(l.Index("ddq_true")),
        applied(l.Index("tau_applied")), contact(l.Index("tau_contact_true")) {}
  void AfterUpdate(const RunLoop& loop) override {
    log.NewRow();
    const ArmState& s = loop.state(target);
    log.Set(t, s.t);
    log.Set(q, s.q);
    log.Set(dq, s.dq);
    log.Set(q_true, arm.TrueQ());
    log.Set(dq_true, arm.TrueDq());
  }
  void AfterCycle(const RunLoop& loop) override {
    if (loop.clock_status() == Status::kFault || arm.holding()) {
      failed = true;
      return;
    }
    log.Set(ddq_true, arm.TrueDdqAtPeriodStart());
    log.Set(applied, arm.AppliedTorque());
    log.Set(contact, arm.TrueContactTorque());
    arm.Read(&next);
    log.Set(tau, next.tau_cmd);  // the command of this cycle, as the drives took it
  }
};

}  // namespace

Log CollectLog(sim::World& world, const std::string& arm_name, const FourierTrajectory& traj, double duration) {
  sim::SimArm& arm = world.arm(arm_name);
  if (traj.dof() != arm.dof())
    throw ConfigError("identification: trajectory for " + std::to_string(traj.dof()) + " joints, arm '" + arm_name +
                      "' has " + std::to_string(arm.dof()));
  std::vector<std::unique_ptr<RobotModel>> models;
  std::vector<std::unique_ptr<Controller>> controllers;
  std::vector<LoopArm> arms;
  int target = -1;
  const double t0 = world.time();
  for (int i = 0; i < world.arm_count(); ++i) {
    sim::SimArm& a = world.arm(i);
    if (&a == &arm) target = i;
    models.push_back(std::make_unique<RobotModel>(RobotModel::FromUrdfFile(a.urdf_path(), a.chain())));
    ArmState s = ArmState::Zero(a.dof());
    a.Read(&s);
    if (i == target)
      controllers.push_back(std::make_unique<ExcitationTracker>(*models.back(), traj, t0, s.q, world.control_period()));
    else
      controllers.push_back(
          std::make_unique<JointHoldController>(*models.back(), PidGains::PaperTableII(), s.q, world.control_period()));
    arms.push_back({a.name(), &a, controllers.back().get()});
  }
  sim::LockstepClock clock(world);
  RunLoop loop(std::move(arms), clock);
  const long cycles = std::lround(duration / world.control_period());
  Log log = MakeIdentLog(arm.dof(), static_cast<std::size_t>(cycles), "identify: arm '" + arm_name + "'", duration);
  IdentHooks hooks(log, arm, target);
  for (long c = 0; c < cycles; ++c) {
    loop.Cycle(&hooks);
    if (hooks.failed)
      throw Error("identification: arm '" + arm_name + "' faulted at t = " + std::to_string(world.time()) + " s" +
                  (loop.first_fault().happened ? " (" + loop.DescribeFirstFault() + ")" : ""));
  }
  return log;
}

namespace {

Eigen::MatrixXd Stack(const Log& log, const char* what) {
  const Eigen::MatrixXd m = log.Values(log.Index(what));
  for (Eigen::Index k = 0; k < m.rows(); ++k)
    if (!m.row(k).allFinite())
      throw ConfigError(std::string("identification data: ") + what + " holds a NaN or infinity at sample " +
                        std::to_string(k));
  return m;
}

}  // namespace

IdentData Process(const Log& log, double period, const ProcessingOptions& o) {
  o.Validate();
  const int n = static_cast<int>(log.rows());
  const int start = static_cast<int>(std::lround(o.trim_start / period));
  const int end = static_cast<int>(std::lround(o.trim_end / period));
  if (n - start - end < 50)
    throw ConfigError("identification data: " + std::to_string(n) + " samples (" + std::to_string(n * period) +
                      " s) leave fewer than 50 after trimming " + std::to_string(o.trim_start) + " s and " +
                      std::to_string(o.trim_end) + " s");
  IdentData d;
  if (o.source == "truth") {
    d.q = Stack(log, "q_true");
    d.dq = Stack(log, "dq_true");
    d.ddq = Stack(log, "ddq_true");
    d.tau = Stack(log, "tau_applied");
  } else {
    const IirFilter f = ButterworthLowPass(o.filter_order, o.cutoff_hz, 1.0 / period);
    const Eigen::MatrixXd dq = Stack(log, "dq");
    d.q = FiltFilt(f, Stack(log, "q"));
    d.dq = FiltFilt(f, dq);
    d.ddq = FiltFilt(f, CentralDifference(dq, period));
    d.tau = FiltFilt(f, Stack(log, "tau"));
    d.parallel_filter = f;
  }
  const int keep = n - start - end;
  d.q = d.q.middleRows(start, keep).eval();
  d.dq = d.dq.middleRows(start, keep).eval();
  d.ddq = d.ddq.middleRows(start, keep).eval();
  d.tau = d.tau.middleRows(start, keep).eval();
  return d;
}

void StackBaseRegressor(Regressor& regressor, const BaseParameters& base, const IdentData& data,
                        Eigen::MatrixXd* W_b, Eigen::VectorXd* tau) {
  const int n = regressor.dof(), m = data.samples();
  W_b->resize(static_cast<Eigen::Index>(m) * n, base.count());
  tau->resize(static_cast<Eigen::Index>(m) * n);
  RegressorMatrix Y(n, regressor.cols());
  JointVector q(n), dq(n), ddq(n);
  for (int s = 0; s < m; ++s) {
    q = data.q.row(s).transpose();
    dq = data.dq.row(s).transpose();
    ddq = data.ddq.row(s).transpose();
    if (regressor.Compute(q, dq, ddq, &Y) != Status::kOk)
      throw ConfigError("identification data: regressor not finite at sample " + std::to_string(s));
    for (int j = 0; j < base.count(); ++j) W_b->block(s * n, j, n, 1) = Y.col(base.independent[j]);
    tau->segment(s * n, n) = data.tau.row(s).transpose();
  }
  if (!data.parallel_filter) return;
  // Rows are sample-major, joint-minor: filter each joint's rows over time.
  Eigen::MatrixXd joint(m, W_b->cols());
  for (int j = 0; j < n; ++j) {
    for (int s = 0; s < m; ++s) joint.row(s) = W_b->row(s * n + j);
    joint = FiltFilt(*data.parallel_filter, joint);
    for (int s = 0; s < m; ++s) W_b->row(s * n + j) = joint.row(s);
  }
}

JointVector TorqueNrmse(const Eigen::MatrixXd& W_b, const Eigen::VectorXd& tau, const Eigen::VectorXd& pi_b, int n) {
  // Stacked sample-major, joint-minor: a row-major samples x joints view of each.
  using RowMajor = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;
  const Eigen::VectorXd pred = W_b * pi_b;
  const Eigen::Index m = tau.size() / n;
  return Nrmse(RowMajor(pred.data(), m, n), RowMajor(tau.data(), m, n));
}

Eigen::VectorXd PlantStandardParameters(const Regressor& regressor, const ArmPlant& plant) {
  DynamicParameters p = DynamicParameters::Nominal(regressor.model());
  p.viscous = plant.viscous;
  p.coulomb = plant.coulomb;
  p.offset = plant.offset;  // the drives lose `offset`, so the command carries it
  p.armature = plant.armature;
  return regressor.ToStandard(p);
}

double MassMatrixNotPdFraction(const RobotModel& model, const DynamicParameters& params, int poses, unsigned seed) {
  std::mt19937 rng(seed);
  DynamicsWorkspace ws(model);
  JointVector q(model.dof());
  JointMatrix M;
  int bad = 0;
  const JointVector lo = model.lower_limits(), hi = model.upper_limits();
  for (int s = 0; s < poses; ++s) {
    for (int i = 0; i < model.dof(); ++i) {
      const double a = std::isfinite(lo(i)) ? lo(i) : -M_PI, b = std::isfinite(hi(i)) ? hi(i) : M_PI;
      q(i) = std::uniform_real_distribution<double>(a, b)(rng);
    }
    MassMatrix(model, params, ws, q, &M);
    if (Eigen::LLT<Eigen::MatrixXd>(Eigen::MatrixXd(M)).info() != Eigen::Success) ++bad;
  }
  return static_cast<double>(bad) / poses;
}

namespace {

ExcitationLimits LimitsOf(const std::string& arm_file, int dof) {
  const ArmFile arm = LoadArmFile(arm_file);
  if (!arm.excitation)
    throw ConfigError(arm_file + ": excitation: missing (lower, upper, velocity, acceleration per joint)");
  ExcitationLimits l = *arm.excitation;
  try {
    l.Validate(dof);
  } catch (const ConfigError& e) {
    throw ConfigError(arm_file + ": " + e.what());
  }
  return l;
}

}  // namespace

namespace {
// Typical costs on the project's 2-core machines, for the ETA only.
constexpr double kIdentificationWallPerSimulatedSecond = 0.05;
constexpr double kIdentificationSecondsPerEvaluation = 6e-4;  // excitation optimizer
constexpr double kIdentificationFeasibleSeconds = 1.0;
}  // namespace

IdentificationResult RunIdentification(const IdentificationConfig& config,
                                       const std::function<void(double, const std::string&)>& progress) {
  // The expected share of each stage, for the progress ETA: the optimizer's budget, the
  // simulated seconds at the sim's usual pace, and the feasible estimate.
  const double sim_cost = kIdentificationWallPerSimulatedSecond;
  const double optimize = std::min(config.excitation.max_seconds,
                                   kIdentificationSecondsPerEvaluation * config.excitation.max_evaluations),
               excite = sim_cost * config.duration,
               fit = config.feasible ? kIdentificationFeasibleSeconds : 0.0,
               validate = sim_cost * config.validation_duration * config.validation_trajectories;
  const double total = optimize + excite + fit + validate;
  double done = 0;
  auto say = [&](const std::string& s) {
    if (progress) progress(done / total, s);
  };
  config.Validate();
  sim::SceneConfig scene = LoadScene(ModelPath(config.scene));
  scene.seed = config.seed;
  int index = -1;
  for (size_t i = 0; i < scene.arms.size(); ++i)
    if (scene.arms[i].name == config.arm) index = static_cast<int>(i);
  if (index < 0) throw ConfigError(config.scene + ": no arm called '" + config.arm + "'");
  sim::ArmSetup& setup = scene.arms[index];
  if (config.ideal_plant) {
    const JointVector viscous = setup.plant.viscous;
    setup.plant = ArmPlant::Ideal(static_cast<int>(viscous.size()));
    setup.plant.viscous = viscous;
  }
  const RobotModel model = RobotModel::FromUrdfFile(setup.urdf_path, setup.chain);
  Regressor regressor(model, config.regressor);

  IdentificationResult r;
  r.config = config;
  r.arm = config.arm;
  r.robot = model.name();
  r.urdf = setup.urdf_path;
  r.fingerprint = model.KinematicFingerprint();
  r.regressor_options = config.regressor;
  r.base = ComputeBaseParameters(regressor);
  r.pi_true_b = r.base.Project(PlantStandardParameters(regressor, setup.plant));
  const ExcitationLimits limits = LimitsOf(setup.arm_file, model.dof());

  say("optimizing the excitation (" + std::to_string(r.base.count()) + " base parameters)");
  const auto optimize_start = std::chrono::steady_clock::now();
  r.excitation = OptimizeExcitation(regressor, r.base, limits, config.excitation, [&](int evals, double cond) {
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - optimize_start).count();
    done = optimize * std::min(1.0, std::max(static_cast<double>(evals) / config.excitation.max_evaluations,
                                             seconds / config.excitation.max_seconds));
    say("excitation: " + std::to_string(evals) + " evaluations, condition number " + std::to_string(cond));
  });
  done = optimize;

  auto run = [&](const FourierTrajectory& traj, double duration) {
    sim::SceneConfig s = scene;
    JointVector q0, dq0, ddq0;
    traj.Evaluate(0.0, &q0, &dq0, &ddq0);
    s.arms[index].q_initial = q0;
    sim::World world(s);
    const Log log = CollectLog(world, config.arm, traj, duration);
    const double contact = log.rows() ? log.Values("tau_contact_true").cwiseAbs().maxCoeff() : 0.0;
    if (contact > 1e-6)
      throw ConfigError("identification: arm '" + config.arm + "' touched the environment (contact torque " +
                        std::to_string(contact) + " N m); narrow the excitation limits in " + setup.arm_file);
    return Process(log, world.control_period(), config.processing);
  };

  say("collecting " + std::to_string(config.duration) + " s of excitation");
  const IdentData data = run(r.excitation.trajectory, config.duration);
  r.excitation_samples = data.samples();
  Eigen::MatrixXd W_b;
  Eigen::VectorXd tau;
  StackBaseRegressor(regressor, r.base, data, &W_b, &tau);
  done += excite;
  say("estimating (OLS by QR, " + std::to_string(W_b.rows()) + " x " + std::to_string(W_b.cols()) + ")");
  const auto t0 = std::chrono::steady_clock::now();
  r.ols = SolveOls(W_b, tau);
  r.ols_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const DynamicParameters ols_params = regressor.FromStandard(r.base.EquivalentStandard(r.ols.pi_b));
  r.ols_mass_matrix_not_pd_fraction = MassMatrixNotPdFraction(model, ols_params, 10000, config.seed);

  if (config.feasible) {
    say("physically feasible estimate");
    Eigen::VectorXd prior = regressor.ToStandard(DynamicParameters::Nominal(model));
    const int p = regressor.options().per_joint();
    for (int j = 0; j < model.dof(); ++j)
      for (int k = 10; k < p; ++k) prior(j * p + k) = 0.1;  // small positive drive terms
    r.feasible = SolveFeasible(regressor, r.base, r.ols, prior);
    r.has_feasible = true;
    r.feasible_pseudo_inertia_min_eigenvalues = PseudoInertiaMinEigenvalues(regressor, r.feasible.pi);
    r.feasible_mass_matrix_not_pd_fraction =
        MassMatrixNotPdFraction(model, regressor.FromStandard(r.feasible.pi), 10000, config.seed);
  }

  done = optimize + excite + fit;
  for (int v = 0; v < config.validation_trajectories; ++v) {
    if (v > 0) done += validate / config.validation_trajectories;
    say("validation trajectory " + std::to_string(v + 1) + " of " + std::to_string(config.validation_trajectories));
    const FourierTrajectory traj =
        RandomTrajectory(limits, config.excitation.harmonics, config.excitation.w_f, config.seed * 7919 + v + 1);
    ValidationRun vr;
    vr.data = run(traj, config.validation_duration);
    Eigen::MatrixXd Wv;
    StackBaseRegressor(regressor, r.base, vr.data, &Wv, &vr.tau);
    vr.nrmse_ols = TorqueNrmse(Wv, vr.tau, r.ols.pi_b, model.dof());
    vr.predicted_ols = Wv * r.ols.pi_b;
    vr.nrmse_feasible = r.has_feasible ? TorqueNrmse(Wv, vr.tau, r.feasible.pi_b, model.dof()) : vr.nrmse_ols;
    r.validation.push_back(std::move(vr));
  }
  done = total;
  say("done");
  return r;
}

}  // namespace s4c::scenarios

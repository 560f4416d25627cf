#include <s4c/scenarios/identification.h>

#include <s4c/controller/ident/signal.h>
#include <s4c/controller/teleop/joint_hold.h>
#include <s4c/scenarios/config.h>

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
  if (!(duration > trims) || !std::isfinite(duration))
    throw FieldError(&duration, "duration", "expected a finite length > the trims (" + FormatNumber(trims) +
                                                " s), found " + FormatNumber(duration));
  if (validation_trajectories < 1)
    throw FieldError(&validation_trajectories, "validation_trajectories",
                     "expected >= 1, found " + std::to_string(validation_trajectories));
  if (!(validation_duration > trims) || !std::isfinite(validation_duration))
    throw FieldError(&validation_duration, "validation_duration",
                     "expected a finite length > the trims (" + FormatNumber(trims) + " s), found " +
                         FormatNumber(validation_duration));
  if (excitation.max_evaluations < 1)
    throw FieldError(&excitation.max_evaluations, "excitation.max_evaluations",
                     "expected >= 1, found " + std::to_string(excitation.max_evaluations));
  if (!(excitation.max_seconds > 0) || !std::isfinite(excitation.max_seconds))
    throw FieldError(&excitation.max_seconds, "excitation.max_seconds",
                     "expected > 0 s, found " + FormatNumber(excitation.max_seconds));
}

IdentLog CollectLog(sim::World& world, const std::string& arm_name, const FourierTrajectory& traj, double duration) {
  sim::SimArm& arm = world.arm(arm_name);
  std::vector<std::unique_ptr<RobotModel>> models;
  std::vector<std::unique_ptr<JointHoldController>> controllers;
  std::vector<ArmState> states;
  int target = -1;
  for (int i = 0; i < world.arm_count(); ++i) {
    sim::SimArm& a = world.arm(i);
    if (&a == &arm) target = i;
    models.push_back(std::make_unique<RobotModel>(RobotModel::FromUrdfFile(a.urdf_path(), a.chain())));
    ArmState s = ArmState::Zero(a.dof());
    a.Read(&s);
    controllers.push_back(std::make_unique<JointHoldController>(*models.back(), PidGains::PaperTableII(), s.q,
                                                                world.control_period()));
    states.push_back(s);
  }
  if (traj.dof() != arm.dof())
    throw ConfigError("identification: trajectory for " + std::to_string(traj.dof()) + " joints, arm '" + arm_name +
                      "' has " + std::to_string(arm.dof()));
  IdentLog log;
  log.period = world.control_period();
  const long cycles = std::lround(duration / world.control_period());
  const double t0 = world.time();
  JointVector q_ref, dq_ref, ddq_ref, tau;
  for (long c = 0; c < cycles; ++c) {
    for (int i = 0; i < world.arm_count(); ++i) {
      sim::SimArm& a = world.arm(i);
      a.Read(&states[i]);
      if (i == target) {
        traj.Evaluate(states[i].t - t0, &q_ref, &dq_ref, &ddq_ref);
        controllers[i]->set_reference(q_ref);
      }
      if (controllers[i]->Update(states[i], &tau) == Status::kNotFinite) a.Hold();
      a.Write(tau);
    }
    const ArmState& s = states[target];
    log.q.push_back(s.q);
    log.dq.push_back(s.dq);
    log.q_true.push_back(arm.TrueQ());
    log.dq_true.push_back(arm.TrueDq());
    if (world.Step() == Status::kFault || arm.holding())
      throw Error("identification: arm '" + arm_name + "' faulted at t = " + std::to_string(world.time()) + " s");
    log.ddq_true.push_back(arm.TrueDdqAtPeriodStart());
    log.tau_applied.push_back(arm.AppliedTorque());
    ArmState next;
    arm.Read(&next);
    log.tau.push_back(next.tau_cmd);  // the command of this cycle, as the drives took it
    log.max_contact_torque = std::max(log.max_contact_torque, arm.TrueContactTorque().cwiseAbs().maxCoeff());
  }
  return log;
}

namespace {

Eigen::MatrixXd Stack(const std::vector<JointVector>& rows, const char* what) {
  const int n = rows.empty() ? 0 : static_cast<int>(rows[0].size());
  Eigen::MatrixXd m(rows.size(), n);
  for (size_t k = 0; k < rows.size(); ++k) {
    if (!rows[k].allFinite())
      throw ConfigError(std::string("identification data: ") + what + " holds a NaN or infinity at sample " +
                        std::to_string(k));
    m.row(static_cast<Eigen::Index>(k)) = rows[k].transpose();
  }
  return m;
}

}  // namespace

IdentData Process(const IdentLog& log, const ProcessingOptions& o) {
  o.Validate();
  const int n = static_cast<int>(log.size());
  const int start = static_cast<int>(std::lround(o.trim_start / log.period));
  const int end = static_cast<int>(std::lround(o.trim_end / log.period));
  if (n - start - end < 50)
    throw ConfigError("identification data: " + std::to_string(n) + " samples (" + std::to_string(n * log.period) +
                      " s) leave fewer than 50 after trimming " + std::to_string(o.trim_start) + " s and " +
                      std::to_string(o.trim_end) + " s");
  IdentData d;
  if (o.source == "truth") {
    d.q = Stack(log.q_true, "q_true");
    d.dq = Stack(log.dq_true, "dq_true");
    d.ddq = Stack(log.ddq_true, "ddq_true");
    d.tau = Stack(log.tau_applied, "tau_applied");
  } else {
    const IirFilter f = ButterworthLowPass(o.filter_order, o.cutoff_hz, 1.0 / log.period);
    const Eigen::MatrixXd dq = Stack(log.dq, "dq");
    d.q = FiltFilt(f, Stack(log.q, "q"));
    d.dq = FiltFilt(f, dq);
    d.ddq = FiltFilt(f, CentralDifference(dq, log.period));
    d.tau = FiltFilt(f, Stack(log.tau, "tau"));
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
}

JointVector TorqueNrmse(const Eigen::MatrixXd& W_b, const Eigen::VectorXd& tau, const Eigen::VectorXd& pi_b, int n) {
  const Eigen::VectorXd pred = W_b * pi_b;
  const Eigen::Index m = tau.size() / n;
  JointVector nrmse(n);
  for (int j = 0; j < n; ++j) {
    double se = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (Eigen::Index s = 0; s < m; ++s) {
      const double t = tau(s * n + j);
      se += (pred(s * n + j) - t) * (pred(s * n + j) - t);
      lo = std::min(lo, t);
      hi = std::max(hi, t);
    }
    nrmse(j) = 100.0 * std::sqrt(se / m) / (hi - lo);
  }
  return nrmse;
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

IdentificationResult RunIdentification(const IdentificationConfig& config,
                                       const std::function<void(const std::string&)>& progress) {
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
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
  r.excitation = OptimizeExcitation(regressor, r.base, limits, config.excitation, [&](int evals, double cond) {
    say("  excitation: " + std::to_string(evals) + " evaluations, condition number " + std::to_string(cond));
  });

  auto run = [&](const FourierTrajectory& traj, double duration) {
    sim::SceneConfig s = scene;
    JointVector q0, dq0, ddq0;
    traj.Evaluate(0.0, &q0, &dq0, &ddq0);
    s.arms[index].q_initial = q0;
    sim::World world(s);
    const IdentLog log = CollectLog(world, config.arm, traj, duration);
    if (log.max_contact_torque > 1e-6)
      throw ConfigError("identification: arm '" + config.arm + "' touched the environment (contact torque " +
                        std::to_string(log.max_contact_torque) + " N m); narrow the excitation limits in " +
                        setup.arm_file);
    return Process(log, config.processing);
  };

  say("collecting " + std::to_string(config.duration) + " s of excitation");
  const IdentData data = run(r.excitation.trajectory, config.duration);
  r.excitation_samples = data.samples();
  Eigen::MatrixXd W_b;
  Eigen::VectorXd tau;
  StackBaseRegressor(regressor, r.base, data, &W_b, &tau);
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

  for (int v = 0; v < config.validation_trajectories; ++v) {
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
  return r;
}

}  // namespace s4c::scenarios

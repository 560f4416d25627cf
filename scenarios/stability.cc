#include <s4c/scenarios/stability.h>

#include <s4c/controller/ident/regressor.h>
#include <s4c/controller/io/atomic_file.h>
#include <s4c/controller/io/parameter_file.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/data_paths.h>
#include <s4c/scenarios/format.h>
#include <s4c/scenarios/scenario_fields.h>
#include <s4c/sim/world.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>

namespace s4c::scenarios {
namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;
const char* kArms[2] = {"leader", "follower"};

// The arm's rows and columns of an nv x nv matrix.
Eigen::MatrixXd Sub(const Eigen::MatrixXd& full, const std::vector<int>& dofs) {
  const int n = static_cast<int>(dofs.size());
  Eigen::MatrixXd m(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m(i, j) = full(dofs[i], dofs[j]);
  return m;
}

std::vector<int> DofAddresses(const mjModel* m, const sim::SimArm& arm) {
  std::vector<int> dofs;
  for (int id : arm.joint_ids()) dofs.push_back(m->jnt_dofadr[id]);
  return dofs;
}

// The slope of the controller model's torque in q and dq at (q, 0, 0): gravity and viscous
// terms by central differences (both are what the model evaluates, Coriolis vanishes at rest).
void ModelSlopes(const RobotModel& model, const DynamicParameters& params, const JointVector& q, Eigen::MatrixXd* G,
                 Eigen::MatrixXd* D) {
  const int n = model.dof();
  DynamicsWorkspace ws(model);
  JointVector zero = JointVector::Zero(n), plus(n), minus(n);
  G->resize(n, n);
  D->resize(n, n);
  const double h = 1e-6, hv = 1e-4;
  for (int k = 0; k < n; ++k) {
    JointVector qp = q, qm = q;
    qp(k) += h;
    qm(k) -= h;
    InverseDynamics(model, params, ws, qp, zero, zero, &plus);
    InverseDynamics(model, params, ws, qm, zero, zero, &minus);
    G->col(k) = (plus - minus) / (2 * h);
    JointVector vp = zero, vm = zero;
    vp(k) = hv;
    vm(k) = -hv;
    InverseDynamics(model, params, ws, q, vp, zero, &plus);
    InverseDynamics(model, params, ws, q, vm, zero, &minus);
    D->col(k) = (plus - minus) / (2 * hv);
  }
}

// MuJoCo's contact between the follower and the environment: the follower is lowered from
// the start pose along its shoulder until MuJoCo reports one, and the contact's own
// (mixed) solref and solimp and point are read. Its 3 x n point Jacobian goes into `c`.
bool FindContact(sim::World& world, const std::vector<int>& dofs, const sim::SimArm& follower,
                 ContactLinearization* c, std::string* note) {
  const mjModel* m = world.model();
  mjData* d = world.data();
  std::vector<mjtNum> qpos0(d->qpos, d->qpos + m->nq);
  const int q2 = m->jnt_qposadr[follower.joint_ids()[1]];
  const std::string prefix = follower.name() + "/";
  auto follower_body = [&](int geom) {
    const char* name = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[geom]);
    return name && std::string(name).compare(0, prefix.size(), prefix) == 0;
  };
  for (const double dir : {+1.0, -1.0}) {
    for (int step = 1; step <= 400; ++step) {
      std::copy(qpos0.begin(), qpos0.end(), d->qpos);
      d->qpos[q2] += dir * 0.0005 * step;
      mj_forward(m, d);
      for (int i = 0; i < d->ncon; ++i) {
        const mjContact& con = d->contact[i];
        const bool f1 = follower_body(con.geom1), f2 = follower_body(con.geom2);
        if (f1 == f2) continue;
        const int body = m->geom_bodyid[f1 ? con.geom1 : con.geom2];
        std::vector<mjtNum> jacp(3 * m->nv);
        mj_jac(m, d, jacp.data(), nullptr, con.pos, body);
        c->J.resize(3, static_cast<int>(dofs.size()));
        for (int r = 0; r < 3; ++r)
          for (size_t k = 0; k < dofs.size(); ++k) c->J(r, static_cast<int>(k)) = jacp[r * m->nv + dofs[k]];
        const double dmax = con.solimp[1];
        if (con.solref[0] > 0) {
          c->stiffness = 1.0 / (dmax * dmax * con.solref[0] * con.solref[0] * con.solref[1] * con.solref[1]);
          c->damping = 2.0 / (dmax * con.solref[0]);
        } else {
          c->stiffness = -con.solref[0];
          c->damping = -con.solref[1];
        }
        c->impedance = dmax;
        c->enabled = true;
        if (note) {
          const char* g1 = mj_id2name(m, mjOBJ_GEOM, con.geom1);
          const char* g2 = mj_id2name(m, mjOBJ_GEOM, con.geom2);
          *note = std::string("contact ") + (g1 ? g1 : "?") + " / " + (g2 ? g2 : "?") + ": solref (" +
                  Num(con.solref[0]) + ", " + Num(con.solref[1]) + "), impedance d = " + Num(dmax) +
                  " (MuJoCo's mix of the two geoms), at q2 " + (dir > 0 ? "+" : "-") + Num(0.0005 * step) + " rad";
        }
        std::copy(qpos0.begin(), qpos0.end(), d->qpos);
        mj_forward(m, d);
        return true;
      }
    }
  }
  std::copy(qpos0.begin(), qpos0.end(), d->qpos);
  mj_forward(m, d);
  return false;
}

}  // namespace

LoopLinearization LinearizeExperiment(const ExperimentConfig& e, const std::string& controller, std::string* note) {
  sim::SceneConfig scene = LoadScene(ModelPath(e.scene));
  for (auto& arm : scene.arms) arm.q_initial = e.start;
  if (e.kind == ExperimentKind::kHardContact && !e.weights.empty()) {
    sim::Payload p;
    p.name = "weight";
    p.link = e.weight_link;
    p.pos = e.weight_offset;
    p.mass = e.weights[0];
    scene.arms[0].payloads.push_back(p);
  }
  sim::World world(scene);
  const BilateralConfig bc = MakeBilateralConfig(e, controller);
  const mjModel* m = world.model();
  mjData* d = world.data();
  for (int i = 0; i < m->nv; ++i) d->qvel[i] = 0;
  mj_forward(m, d);
  Eigen::MatrixXd M_full(m->nv, m->nv);
  {
    std::vector<mjtNum> dense(m->nv * m->nv);
    mj_fullM(m, dense.data(), d->qM);
    for (int i = 0; i < m->nv; ++i)
      for (int j = 0; j < m->nv; ++j) M_full(i, j) = dense[i * m->nv + j];
  }
  // Gravity slope of the plant: MuJoCo's bias force at rest, by central differences.
  Eigen::MatrixXd G_full(m->nv, m->nv);
  {
    std::vector<mjtNum> qpos0(d->qpos, d->qpos + m->nq);
    const double h = 1e-6;
    for (int k = 0; k < m->nv; ++k) {
      const int jnt = m->dof_jntid[k], adr = m->jnt_qposadr[jnt];
      Eigen::VectorXd b[2];
      for (int s = 0; s < 2; ++s) {
        std::copy(qpos0.begin(), qpos0.end(), d->qpos);
        d->qpos[adr] += s == 0 ? h : -h;
        mj_forward(m, d);
        b[s] = Eigen::Map<const Eigen::VectorXd>(d->qfrc_bias, m->nv);
      }
      G_full.col(k) = (b[0] - b[1]) / (2 * h);
    }
    std::copy(qpos0.begin(), qpos0.end(), d->qpos);
    mj_forward(m, d);
  }

  LoopLinearization loop;
  loop.architecture = ParseArchitecture(controller);
  loop.period = world.control_period();
  loop.substeps = world.substeps();
  loop.link_delay = bc.link.delay_cycles;
  const std::string dir = bc.parameters_dir.empty() ? (fs::path(ModelsDir()) / "ident").string() : bc.parameters_dir;
  for (int i = 0; i < 2; ++i) {
    const sim::SimArm& arm = world.arm(kArms[i]);
    const ArmSideConfig& side = i == 0 ? bc.leader : bc.follower;
    ArmLinearization& a = i == 0 ? loop.leader : loop.follower;
    const std::vector<int> dofs = DofAddresses(m, arm);
    a.M = Sub(M_full, dofs);
    a.G = Sub(G_full, dofs);
    a.D = Eigen::VectorXd(arm.plant().viscous).asDiagonal();
    a.velocity_cutoff = arm.plant().velocity_cutoff;
    RobotModel model = RobotModel::FromUrdfFile(arm.urdf_path(), arm.chain());
    const ParameterFile file = LoadParameterFile((fs::path(dir) / (std::string(kArms[i]) + bc.parameters_suffix + ".yaml")).string(), model);
    Regressor regressor(model, file.options);
    DynamicParameters params = file.Parameters(regressor, bc.estimate);
    // Dry friction has no slope away from rest; the linear model keeps the viscous part only.
    params.coulomb.setZero();
    DynamicsWorkspace ws(model);
    JointMatrix Mh;
    MassMatrix(model, params, ws, e.start, &Mh);
    a.M_hat = Mh;
    ModelSlopes(model, params, e.start, &a.G_hat, &a.D_hat);
    a.kp = side.gains.kp, a.ki = side.gains.ki, a.kd = side.gains.kd;
    a.derivative_bandwidth = side.estimator.acceleration.derivative_bandwidth;
    a.acceleration_low_pass = side.estimator.acceleration.low_pass;
    a.alpha = side.estimator.acceleration_scale;
    a.output_low_pass = side.estimator.output_low_pass;
    if (i == 0) {
      loop.force_gain = side.force_gain;
      loop.assist_gain = side.assist_gain;
      loop.feedforward_at = side.feedforward_at;
    }
  }
  if (e.kind == ExperimentKind::kHardContact) {
    const std::vector<int> dofs = DofAddresses(m, world.arm("follower"));
    if (!FindContact(world, dofs, world.arm("follower"), &loop.contact, note))
      throw ConfigError(e.file + ": scene " + e.scene + ": the follower touches nothing when lowered from its start pose");
  }
  return loop;
}

namespace {

struct CaseResult {
  std::string experiment, controller;
  bool filter = true;
  double cf = 0.5;
  Mode full;
  int mode_joint = 0;          // the joint where |q_l - q_f| of the dominant mode is largest
  double boundary = 0;         // Cf boundary of the 4-joint model
  std::vector<Mode> joints;    // decoupled models
  std::vector<double> joint_boundary;
  // The sim at the same settings.
  bool simulated = false, faulted = false;
  std::string fault;
  OscillationFit fit;
  double psd_peak = 0;         // [Hz] of q_l - q_f at mode_joint, above 2 Hz
  double sim_boundary = std::numeric_limits<double>::quiet_NaN();
};

// The joint in which the dominant mode's relative motion q_l - q_f is largest.
int ModeJoint(const LoopLinearization& loop, const Mode& mode) {
  const Eigen::MatrixXd A = ClosedLoopMatrix(loop);
  Eigen::EigenSolver<Eigen::MatrixXd> solver(A, true);
  int best = 0;
  double dist = std::numeric_limits<double>::infinity();
  for (int i = 0; i < solver.eigenvalues().size(); ++i) {
    const double dd = std::abs(solver.eigenvalues()(i) - mode.z);
    if (dd < dist) dist = dd, best = i;
  }
  const Eigen::VectorXcd v = solver.eigenvectors().col(best);
  const int n = loop.leader.dof(), per_arm = static_cast<int>(A.rows()) / 2;
  int joint = 0;
  double largest = -1;
  for (int j = 0; j < n; ++j) {
    const double rel = std::abs(v(j) - v(per_arm + j));
    if (rel > largest) largest = rel, joint = j;
  }
  return joint;
}

LoopLinearization JointLoop(const LoopLinearization& loop, int j) {
  LoopLinearization one = loop;
  one.leader = loop.leader.Joint(j);
  one.follower = loop.follower.Joint(j);
  // The joint moves its contact point along one direction only: the constraint along it (the
  // other two rows would constrain nothing and make A + R singular).
  if (loop.contact.enabled) one.contact.J = Eigen::MatrixXd::Constant(1, 1, loop.contact.J.col(j).norm());
  return one;
}

// The sim's trial truncated at its first fault (the hold after it is not the loop's motion).
struct TrialSignals {
  std::vector<double> t;
  std::vector<std::vector<double>> error;  // q_l - q_f per joint
  bool faulted = false;
  std::string fault;
};

TrialSignals RunSignals(const ExperimentConfig& e, const std::string& controller) {
  const TrialLog log = RunTrial(e, controller, 0, 0);
  TrialSignals s;
  s.faulted = log.faults > 0;
  s.fault = log.fault_description;
  double t_fault = std::numeric_limits<double>::infinity();
  const std::size_t at = s.fault.find("t = ");
  if (at != std::string::npos) t_fault = std::atof(s.fault.c_str() + at + 4);
  const auto t = log.log.Values("t");
  const auto ql = log.log.Values("q_l");
  const auto qf = log.log.Values("q_f");
  s.error.resize(ql.cols());
  for (Eigen::Index r = 0; r < t.rows(); ++r) {
    if (!std::isfinite(t(r, 0)) || t(r, 0) >= t_fault) break;
    s.t.push_back(t(r, 0));
    for (Eigen::Index j = 0; j < ql.cols(); ++j) s.error[j].push_back(ql(r, j) - qf(r, j));
  }
  return s;
}

ExperimentConfig WithSettings(ExperimentConfig e, double cf, double low_pass) {
  for (ArmSideConfig* side : {&e.bilateral.leader, &e.bilateral.follower}) {
    side->force_gain = cf;
    side->estimator.output_low_pass = low_pass;
  }
  return e;
}

void SetLowPass(LoopLinearization* loop, double w) { loop->leader.output_low_pass = loop->follower.output_low_pass = w; }

std::string Hz(double f) { return std::isfinite(f) && f > 0 ? Num(f, 3) : "-"; }
std::string Cf(double c) { return std::isnan(c) ? "> 1" : Num(c, 3); }

nlohmann::json ModeJson(const Mode& m) {
  return {{"magnitude", JsonNumber(m.magnitude)}, {"frequency_hz", JsonNumber(m.frequency)},
          {"growth_rate", JsonNumber(m.growth_rate)}, {"re", JsonNumber(m.z.real())}, {"im", JsonNumber(m.z.imag())}};
}

// A named change of the loop, to see which element moves the pole.
struct Variant {
  std::string name;
  std::function<void(LoopLinearization*)> apply;
};

std::vector<Variant> MechanismVariants(int joint, bool filter, double low_pass) {
  auto both = [](LoopLinearization* l, const std::function<void(ArmLinearization*)>& f) {
    f(&l->leader);
    f(&l->follower);
  };
  const std::string J = "J" + std::to_string(joint + 1);
  return {
      {"as implemented", [](LoopLinearization*) {}},
      filter ? Variant{"estimate low-pass off", [](LoopLinearization* l) { SetLowPass(l, 0.0); }}
             : Variant{"estimate low-pass on", [low_pass](LoopLinearization* l) { SetLowPass(l, low_pass); }},
      {"ideal link (messages of this cycle)", [](LoopLinearization* l) { l->link_delay = -1; }},
      {"estimate from this cycle's torque", [](LoopLinearization* l) { l->estimate_uses_current_torque = true; }},
      {"alpha = 0 (no acceleration in the model)", [both](LoopLinearization* l) { both(l, [](ArmLinearization* a) { a->alpha = 0; }); }},
      {"alpha = 1", [both](LoopLinearization* l) { both(l, [](ArmLinearization* a) { a->alpha = 1; }); }},
      {"velocity low-pass off (raw difference)", [both](LoopLinearization* l) { both(l, [](ArmLinearization* a) { a->velocity_cutoff = 0; }); }},
      {"model = plant (M, D, G exact)", [both](LoopLinearization* l) {
         both(l, [](ArmLinearization* a) { a->M_hat = a->M, a->D_hat = a->D, a->G_hat = a->G; });
       }},
      {"4 x " + J + " viscous (plant)", [both, joint](LoopLinearization* l) { both(l, [joint](ArmLinearization* a) { a->D(joint, joint) *= 4; }); }},
      {"kd = 0 on " + J, [both, joint](LoopLinearization* l) { both(l, [joint](ArmLinearization* a) { a->kd(joint) = 0; }); }},
      {"leader " + J + " inertia = follower's", [joint](LoopLinearization* l) { l->leader.M(joint, joint) = l->follower.M(joint, joint); }},
  };
}

// The plant viscous damping to add at `joint` on both arms for the loop to be stable at its Cf
// [N m s/rad], by bisection up to `hi`; NaN if even hi is not enough, 0 if already stable.
double DampingToStabilize(LoopLinearization loop, int joint, double hi = 50.0) {
  auto stable = [&](double add) {
    LoopLinearization l = loop;
    l.leader.D(joint, joint) += add;
    l.follower.D(joint, joint) += add;
    return DominantMode(l).magnitude < 1.0;
  };
  if (stable(0)) return 0;
  if (!stable(hi)) return std::numeric_limits<double>::quiet_NaN();
  double a = 0, b = hi;
  while (b - a > 1e-3) {
    const double mid = 0.5 * (a + b);
    (stable(mid) ? b : a) = mid;
  }
  return b;
}

}  // namespace

std::string RunStabilityStudy(const StabilityOptions& o, const std::string& out,
                              const std::function<void(double, const std::string&)>& progress) {
  const auto start_time = std::chrono::steady_clock::now();
  fs::create_directories(out);
  auto say = [&](double f, const std::string& l) {
    if (progress) progress(f, l);
  };
  const ExperimentConfig experiments[2] = {LoadExperiment(ModelPath(o.free_scenario)),
                                           LoadExperiment(ModelPath(o.contact_scenario))};
  const char* kind_names[2] = {"free motion", "hard contact"};
  nlohmann::json json;
  std::vector<CaseResult> cases;
  // Each table is built in memory and written whole (atomically) once it is complete.
  std::ostringstream poles_csv, traces_csv;
  traces_csv << "experiment,controller,estimate_low_pass,joint,t,q_l_minus_q_f\n";
  poles_csv << "experiment,controller,estimate_low_pass,cf,re,im,magnitude,frequency_hz\n";
  std::string contact_note;
  LoopLinearization free_loop[2];  // per controller index (first two), for the mechanism study

  const int total_cases = 2 * static_cast<int>(o.controllers.size()) * 2;
  int done = 0;
  for (int x = 0; x < 2; ++x) {
    for (size_t ci = 0; ci < o.controllers.size(); ++ci) {
      const std::string& controller = o.controllers[ci];
      const LoopLinearization base = LinearizeExperiment(experiments[x], controller, x == 1 ? &contact_note : nullptr);
      if (x == 0 && ci < 2) free_loop[ci] = base;
      for (const bool filter : {true, false}) {
        say(static_cast<double>(done++) / total_cases, std::string(kind_names[x]) + " " + controller + (filter ? " filter on" : " filter off"));
        LoopLinearization loop = base;
        SetLowPass(&loop, filter ? o.estimate_low_pass : 0.0);
        CaseResult c;
        c.experiment = kind_names[x];
        c.controller = controller;
        c.filter = filter;
        c.cf = loop.force_gain;
        c.full = DominantMode(loop);
        c.mode_joint = ModeJoint(loop, c.full);
        c.boundary = ForceGainBoundary(loop);
        for (int j = 0; j < loop.leader.dof(); ++j) {
          const LoopLinearization one = JointLoop(loop, j);
          c.joints.push_back(DominantMode(one));
          c.joint_boundary.push_back(ForceGainBoundary(one));
        }
        // Every pole of the 4-joint model on a Cf grid: the root locus.
        for (int k = 0; k <= 50; ++k) {
          LoopLinearization l = loop;
          l.force_gain = k / 50.0;
          for (const Mode& m : Modes(ClosedLoopMatrix(l), l.period))
            poles_csv << c.experiment << ',' << controller << ',' << (filter ? o.estimate_low_pass : 0.0) << ','
                      << l.force_gain << ',' << m.z.real() << ',' << m.z.imag() << ',' << m.magnitude << ','
                      << m.frequency << '\n';
        }
        if (o.simulate) {
          const ExperimentConfig e = WithSettings(experiments[x], c.cf, filter ? o.estimate_low_pass : 0.0);
          const TrialSignals s = RunSignals(e, controller);
          c.simulated = true;
          c.faulted = s.faulted;
          c.fault = s.fault;
          const std::vector<double>& err = s.error[c.mode_joint];
          for (size_t k = 0; k < err.size(); ++k)
            traces_csv << c.experiment << ',' << controller << ',' << (filter ? o.estimate_low_pass : 0.0) << ",J"
                       << c.mode_joint + 1 << ',' << s.t[k] << ',' << err[k] << '\n';
          if (s.t.size() > 64) {
            // From the experiment's analysis start: the first cycles are the link's start-up
            // transient, not the loop's own mode.
            std::size_t from = 0;
            while (from < s.t.size() && s.t[from] < e.analysis_start) ++from;
            c.fit = FitGrowingOscillation(std::vector<double>(s.t.begin() + from, s.t.end()),
                                          std::vector<double>(err.begin() + from, err.end()));
            // The last second before the end (the fault, if any): the runaway's own spectrum.
            const std::size_t keep = std::min<std::size_t>(err.size(), 500);
            const std::vector<double> tail(err.end() - static_cast<long>(keep), err.end());
            c.psd_peak = WelchPsd(tail, 1.0 / loop.period, 256).PeakFrequency(2.0);
          }
          if (o.sim_boundary_steps > 0) {
            double a = 0, b = 1;
            ExperimentConfig eb = e;
            eb.duration = o.sim_boundary_duration;
            auto stable = [&](double cf) {
              return Score(eb, RunTrial(WithSettings(eb, cf, filter ? o.estimate_low_pass : 0.0), controller, 0, 0)).stable();
            };
            if (stable(1.0)) {
              c.sim_boundary = std::numeric_limits<double>::quiet_NaN();
            } else if (!stable(0.0)) {
              c.sim_boundary = 0;
            } else {
              for (int k = 0; k < o.sim_boundary_steps; ++k) {
                const double mid = 0.5 * (a + b);
                (stable(mid) ? a : b) = mid;
              }
              c.sim_boundary = 0.5 * (a + b);
            }
          }
        }
        cases.push_back(c);
      }
    }
  }
  WriteFileAtomically((fs::path(out) / "poles_vs_cf.csv").string(), poles_csv.str());
  WriteFileAtomically((fs::path(out) / "sim_traces.csv").string(), traces_csv.str());

  // Mechanism: each element removed in turn, free motion, both estimate settings.
  std::vector<nlohmann::json> mechanism;
  std::ostringstream mech_csv;
  mech_csv << "controller,estimate_low_pass,variant,cf_boundary,magnitude,frequency_hz,growth_rate\n";
  std::vector<std::pair<std::string, double>> damping;  // case -> added damping needed
  for (size_t ci = 0; ci < std::min<size_t>(2, o.controllers.size()); ++ci) {
    for (const bool filter : {true, false}) {
      LoopLinearization loop = free_loop[ci];
      SetLowPass(&loop, filter ? o.estimate_low_pass : 0.0);
      const int joint = ModeJoint(loop, DominantMode(loop));
      for (const Variant& v : MechanismVariants(joint, filter, o.estimate_low_pass)) {
        LoopLinearization l = loop;
        v.apply(&l);
        const Mode m = DominantMode(l);
        const double b = ForceGainBoundary(l);
        mech_csv << o.controllers[ci] << ',' << (filter ? o.estimate_low_pass : 0.0) << ",\"" << v.name << "\"," << b
                 << ',' << m.magnitude << ',' << m.frequency << ',' << m.growth_rate << '\n';
        mechanism.push_back({{"controller", o.controllers[ci]},
                             {"estimate_low_pass", filter ? o.estimate_low_pass : 0.0},
                             {"variant", v.name},
                             {"cf_boundary", JsonNumber(b)},
                             {"mode", ModeJson(m)}});
      }
      const double add = DampingToStabilize(loop, joint);
      damping.emplace_back(o.controllers[ci] + (filter ? ", estimate low-pass on" : ", estimate low-pass off") +
                               ": J" + std::to_string(joint + 1),
                           add);
    }
  }
  WriteFileAtomically((fs::path(out) / "mechanism.csv").string(), mech_csv.str());
  say(0.8, "spectra");

  // Tracking-error spectra of every controller in free motion, at the scenario's settings.
  std::vector<nlohmann::json> spectra;
  std::ostringstream psd_csv;
  psd_csv << "controller,joint,frequency_hz,psd_rad2_per_hz\n";
  const ExperimentConfig& fe = experiments[0];
  const LoopLinearization any = LinearizeExperiment(fe, fe.controllers.empty() ? "2c-GC" : fe.controllers[0]);
  std::vector<double> relative_mode(any.leader.dof());
  for (int j = 0; j < any.leader.dof(); ++j)
    relative_mode[j] = RelativeModeFrequency(any.leader.kp(j), any.leader.M(j, j), any.follower.M(j, j)) / (2 * kPi);
  if (o.spectra) {
    for (const std::string& controller : fe.controllers) {
      say(0.8 + 0.2 * (&controller - fe.controllers.data()) / fe.controllers.size(), "spectrum " + controller);
      const LoopLinearization loop = LinearizeExperiment(fe, controller);
      const Mode mode = DominantMode(loop);
      const TrialSignals s = RunSignals(fe, controller);
      nlohmann::json entry = {{"controller", controller}, {"model_mode", ModeJson(mode)},
                              {"faulted", s.faulted}, {"fault", s.fault}};
      for (const int j : {1, 3}) {
        if (s.t.size() < 64) continue;
        const Psd p = WelchPsd(s.error[j], 1.0 / loop.period, 1024);
        for (size_t k = 0; k < p.frequency.size(); ++k)
          psd_csv << controller << ",J" << j + 1 << ',' << p.frequency[k] << ',' << p.density[k] << '\n';
        entry["peak_hz_J" + std::to_string(j + 1)] = JsonNumber(p.PeakFrequency(2.0));
      }
      spectra.push_back(entry);
    }
  }
  WriteFileAtomically((fs::path(out) / "spectra.csv").string(), psd_csv.str());

  // JSON and report.
  nlohmann::json jcases = nlohmann::json::array();
  for (const CaseResult& c : cases) {
    nlohmann::json jc = {{"experiment", c.experiment},
                         {"controller", c.controller},
                         {"estimate_low_pass", c.filter ? o.estimate_low_pass : 0.0},
                         {"cf", c.cf},
                         {"mode", ModeJson(c.full)},
                         {"mode_joint", c.mode_joint + 1},
                         {"cf_boundary", JsonNumber(c.boundary)}};
    nlohmann::json jj = nlohmann::json::array();
    for (size_t j = 0; j < c.joints.size(); ++j)
      jj.push_back({{"joint", j + 1}, {"mode", ModeJson(c.joints[j])}, {"cf_boundary", JsonNumber(c.joint_boundary[j])}});
    jc["decoupled"] = jj;
    if (c.simulated)
      jc["sim"] = {{"faulted", c.faulted},
                   {"fault", c.fault},
                   {"growth_rate", JsonNumber(c.fit.windows ? c.fit.growth_rate : std::nan(""))},
                   {"frequency_hz", JsonNumber(c.fit.windows ? c.fit.frequency : std::nan(""))},
                   {"fit_span_s", {JsonNumber(c.fit.t_begin), JsonNumber(c.fit.t_end)}},
                   {"psd_peak_hz", JsonNumber(c.psd_peak)},
                   {"cf_boundary", JsonNumber(c.sim_boundary)}};
    jcases.push_back(jc);
  }
  json["cases"] = jcases;
  json["mechanism"] = mechanism;
  nlohmann::json jd = nlohmann::json::array();
  for (const auto& [name, add] : damping) jd.push_back({{"case", name}, {"added_viscous", JsonNumber(add)}});
  json["damping_to_stabilize"] = jd;
  json["relative_mode_hz"] = JsonArray(relative_mode);
  json["inertia_diag"] = {{"leader", JsonArray(Eigen::VectorXd(any.leader.M.diagonal()))},
                          {"follower", JsonArray(Eigen::VectorXd(any.follower.M.diagonal()))},
                          {"leader_model", JsonArray(Eigen::VectorXd(any.leader.M_hat.diagonal()))},
                          {"follower_model", JsonArray(Eigen::VectorXd(any.follower.M_hat.diagonal()))}};
  json["viscous_diag"] = {{"leader", JsonArray(Eigen::VectorXd(any.leader.D.diagonal()))},
                          {"follower", JsonArray(Eigen::VectorXd(any.follower.D.diagonal()))}};
  json["spectra"] = spectra;
  json["contact"] = contact_note;
  json["scenarios"] = {o.free_scenario, o.contact_scenario};
  WriteFileAtomically((fs::path(out) / "stability.json").string(), json.dump(1) + "\n");

  std::ostringstream r;
  r << "# Stability of the bilateral loop: linear model and simulation\n\n"
    << "Scenarios: `" << o.free_scenario << "` (free motion), `" << o.contact_scenario << "` (hard contact), "
    << "linearized at each one's start pose. The model: per arm the simulated plant (MuJoCo's mass matrix with "
       "armature, the plant file's viscous friction, the gravity slope; dry friction dropped), the identified model "
       "the controller uses, the velocity filter, the acceleration estimator and alpha, the estimate's low-pass, "
       "the torque the estimate uses from the cycle before, the messages one cycle old (lockstep), and in hard "
       "contact MuJoCo's contact constraint between the follower and the scale ("
    << contact_note << ").\n\n"
    << "Dominant mode: the oscillatory pole of largest |z| (z = exp((sigma + i 2 pi f) T), T = 2 ms); growth "
       "sigma > 0 runs away. Cf boundary: the smallest Cf at which it leaves the unit circle. \"4x4\" is the coupled "
       "4-joint model, Jn the decoupled model of joint n alone (diagonals). Sim: one trial at the scenario's Cf "
       "(first magnitude, first trial); for a run that faulted, the growth is the steepest 0.5 s "
       "exponential run of the envelope of q_l - q_f at the mode's joint between the analysis start and the fault, the frequency from the "
       "zero crossings of that run; the PSD peak (above 2 Hz) is Welch's over the last second before the fault or "
       "the end.\n\n";
  r << "| experiment | controller | estimate low-pass | Cf | model 4x4: f [Hz] | sigma [1/s] | joint | Cf boundary 4x4 | "
       "J1 | J2 | J3 | J4 | sim: fault | sim f [Hz] | sim sigma [1/s] | sim PSD peak [Hz] |"
    << (o.sim_boundary_steps > 0 ? " sim Cf boundary |" : "") << "\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|" << (o.sim_boundary_steps > 0 ? "---|" : "") << "\n";
  for (const CaseResult& c : cases) {
    r << "| " << c.experiment << " | " << c.controller << " | " << (c.filter ? Num(o.estimate_low_pass) + " rad/s" : "off")
      << " | " << Num(c.cf) << " | " << Hz(c.full.frequency) << " | " << Num(c.full.growth_rate, 3) << " | J"
      << c.mode_joint + 1 << " | " << Cf(c.boundary);
    for (size_t j = 0; j < c.joint_boundary.size(); ++j) r << " | " << Cf(c.joint_boundary[j]);
    if (c.simulated) {
      const bool fitted = c.faulted && c.fit.windows > 0;
      r << " | " << (c.faulted ? "yes" : "no") << " | " << (fitted ? Hz(c.fit.frequency) : "-") << " | "
        << (fitted ? Num(c.fit.growth_rate, 3) : "-") << " | " << (c.faulted ? Hz(c.psd_peak) : "-");
    } else {
      r << " | - | - | - | -";
    }
    if (o.sim_boundary_steps > 0) r << " | " << Cf(c.sim_boundary);
    r << " |\n";
  }
  r << "\nColumns J1..J4: Cf boundary of the decoupled joint models (\"> 1\": stable up to Cf = 1).\n";
  if (o.sim_boundary_steps > 0)
    r << "Sim Cf boundary: bisection (" << o.sim_boundary_steps << " steps, " << Num(o.sim_boundary_duration)
      << " s trials) on `stable` (no fault, |q_l - q_f| < 0.5 rad).\n";
  r << "\n## Mechanism: the model with one element changed\n\nFree motion, at the scenario's Cf; Cf boundary of the "
       "4x4 model and its dominant mode at the scenario's Cf.\n\n"
    << "| controller | estimate low-pass | change | Cf boundary | f [Hz] | sigma [1/s] |\n|---|---|---|---|---|---|\n";
  for (const auto& mj : mechanism)
    r << "| " << mj["controller"].get<std::string>() << " | "
      << (mj["estimate_low_pass"].get<double>() > 0 ? Num(mj["estimate_low_pass"].get<double>()) + " rad/s" : "off") << " | "
      << mj["variant"].get<std::string>() << " | " << Cf(JsonDouble(mj, "cf_boundary")) << " | "
      << Hz(JsonDouble(mj["mode"], "frequency_hz")) << " | " << Num(JsonDouble(mj["mode"], "growth_rate"), 3) << " |\n";
  r << "\nViscous damping to add to the plant at the mode's joint (both arms) for a stable loop at the scenario's "
       "Cf:\n\n";
  for (const auto& [name, add] : damping)
    r << "- " << name << ": " << (std::isnan(add) ? "more than 50" : Num(add, 3)) << " N m s/rad\n";
  r << "\n## Tracking-error spectra (free motion)\n\nWelch PSD of q_f - q_l (1024-sample Hann segments, half "
       "overlap), first magnitude, first trial, up to a fault if any. Relative leader-follower mode "
       "w^2 = kp (1/M_l + 1/M_f) at the start pose: ";
  for (size_t j = 0; j < relative_mode.size(); ++j) r << (j ? ", " : "") << "J" << j + 1 << " " << Num(relative_mode[j], 3) << " Hz";
  r << ". Plant diag(M) at that pose [kg m^2]: leader " << Nums(any.leader.M.diagonal(), 3) << ", follower "
    << Nums(any.follower.M.diagonal(), 3) << "; viscous [N m s/rad]: leader " << Nums(any.leader.D.diagonal(), 3)
    << ", follower " << Nums(any.follower.D.diagonal(), 3);
  r << ".\n\n| controller | model's dominant mode [Hz] | sigma [1/s] | PSD peak J2 [Hz] | PSD peak J4 [Hz] | fault |\n"
       "|---|---|---|---|---|---|\n";
  for (const auto& s : spectra)
    r << "| " << s["controller"].get<std::string>() << " | " << Hz(JsonDouble(s["model_mode"], "frequency_hz")) << " | "
      << Num(JsonDouble(s["model_mode"], "growth_rate"), 3) << " | "
      << (s.contains("peak_hz_J2") ? Hz(JsonDouble(s, "peak_hz_J2")) : "-") << " | "
      << (s.contains("peak_hz_J4") ? Hz(JsonDouble(s, "peak_hz_J4")) : "-") << " | "
      << (s["faulted"].get<bool>() ? s["fault"].get<std::string>().substr(0, 60) : "no") << " |\n";
  const std::string note = RunPlotScript("plot_stability.py", {out});
  r << "\nFigures: `stability_poles.png` (dominant growth rate against Cf), `stability_locus.png` (poles as Cf goes "
       "0 to 1), `stability_spectra.png` (the PSDs with the relative mode and the model's dominant mode marked).";
  if (!note.empty()) r << " (" << note << ")";
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  r << "\n\nMade by `s4c stability` in " << Num(wall, 3) << " s.\n";
  WriteFileAtomically((fs::path(out) / "report.md").string(), r.str());
  say(1.0, "done");
  return r.str();
}

}  // namespace s4c::scenarios

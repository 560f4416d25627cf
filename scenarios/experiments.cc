#include "scenarios/experiments.h"

#include "scenarios/config.h"
#include "scenarios/scenario_fields.h"
#include "scenarios/yaml_fields.h"
#include "sim/offscreen_renderer.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>

namespace s4c::scenarios {

using namespace yaml;

namespace {

constexpr double kGravity = 9.81;
constexpr double kScaleResolution = 1e-4 * kGravity;  // 0.1 g in newtons
constexpr double kPayloadLimit = 4.0;                 // kg, the 4-DOF WAM's

}  // namespace

void ExperimentConfig::Validate() const {
  const std::string f = file.empty() ? "experiment" : file;
  if (!(duration > 0)) throw ConfigError(f + ": duration: expected > 0 s");
  if (trials < 1) throw ConfigError(f + ": trials: expected >= 1");
  if (start.size() != 4) throw ConfigError(f + ": start: expected 4 joint positions");
  ValidateControllerSettings(f);
  if (kind == ExperimentKind::kFreeMotion) {
    if (amplitudes.empty()) throw ConfigError(f + ": free_motion.amplitudes: expected at least one row");
    if (frequencies.size() != 4) throw ConfigError(f + ": free_motion.frequencies: expected 4 values");
  } else {
    if (weights.empty()) throw ConfigError(f + ": hard_contact.weights: expected at least one mass");
    for (double w : weights)
      if (!(w > 0) || w > kPayloadLimit)
        throw ConfigError(f + ": hard_contact.weights: " + std::to_string(w) + " kg is outside (0, " +
                          std::to_string(kPayloadLimit) + "] kg, the 4-DOF WAM's payload");
  }
  if (!(analysis_start >= 0) || analysis_start >= duration) throw ConfigError(f + ": analysis_start: expected 0 <= t < duration");
  if (!(steady_start > 0) || steady_start >= 1) throw ConfigError(f + ": steady_start: expected a fraction in (0, 1)");
  if (kind == ExperimentKind::kHardContact && (!(load_time >= 0) || load_time >= steady_start * duration))
    throw ConfigError(f + ": hard_contact.load_time: expected 0 <= t < steady_start x duration = " +
                      std::to_string(steady_start * duration) + " s");
}

void ExperimentConfig::ValidateControllerSettings(const std::string& f) const {
  if (controllers.empty()) throw ConfigError(f + ": controllers: expected at least one");
  for (const auto& c : controllers) {
    try {
      ParseArchitecture(c);
    } catch (const ConfigError& e) {
      throw ConfigError(f + ": controllers: " + e.what());
    }
  }
  if (!(force_gain >= 0) || force_gain > 1) throw ConfigError(f + ": force_gain: expected 0..1");
  try {
    gains.Validate(4);
  } catch (const ConfigError& e) {
    throw ConfigError(f + ": gains: " + e.what());
  }
  if (!(acceleration_scale >= 0) || acceleration_scale > 1) throw ConfigError(f + ": acceleration_scale: expected 0..1");
  if (!(estimate_low_pass > 0)) throw ConfigError(f + ": estimate_low_pass: expected > 0 rad/s");
  link.Validate();
}


void ReadControllerFields(const YAML::Node& root, const std::function<const std::string&(const char*)>& from,
                          ExperimentConfig* out) {
  ExperimentConfig& c = *out;
  if (const YAML::Node n = root["controllers"]) c.controllers = n.as<std::vector<std::string>>();
  if (root["force_gain"]) c.force_gain = Double(root["force_gain"], from("force_gain"), "force_gain");
  if (const YAML::Node g = root["gains"]) {
    // Any of kp, ki, kd, integrator_limit, output_limit; 4 values each, J1-J4, >= 0.
    const std::string& file = from("gains");
    const std::pair<const char*, JointVector PidGains::*> fields[] = {
        {"kp", &PidGains::kp}, {"ki", &PidGains::ki}, {"kd", &PidGains::kd},
        {"integrator_limit", &PidGains::integrator_limit}, {"output_limit", &PidGains::output_limit}};
    for (const auto& kv : g) {
      const std::string key = kv.first.as<std::string>();
      bool known = false;
      for (const auto& [name, field] : fields) {
        if (key != name) continue;
        known = true;
        const JointVector v = Vector(kv.second, file, "gains." + key, 4);
        for (int j = 0; j < 4; ++j)
          if (v(j) < 0)
            throw ConfigError(Where(file, kv.second, "gains." + key) + ": J" + std::to_string(j + 1) +
                              ": expected >= 0, found " + std::to_string(v(j)));
        c.gains.*field = v;
      }
      if (!known)
        throw ConfigError(Where(file, kv.first, "gains." + key) +
                          ": unknown gain; expected kp, ki, kd, integrator_limit or output_limit");
    }
  }
  if (root["acceleration_scale"]) c.acceleration_scale = Double(root["acceleration_scale"], from("acceleration_scale"), "acceleration_scale");
  if (const YAML::Node n = root["feedforward_at"]) {
    const std::string v = n.as<std::string>();
    if (v == "other") c.feedforward_at = FeedForwardAt::kOtherArm;
    else if (v == "own") c.feedforward_at = FeedForwardAt::kOwnArm;
    else throw ConfigError(Where(from("feedforward_at"), n, "feedforward_at") + ": expected other or own, found '" + v + "'");
  }
  if (const YAML::Node n = root["estimator"]) {
    const std::string v = n.as<std::string>();
    if (v == "inverse_dynamics") c.estimator = EstimatorKind::kInverseDynamics;
    else if (v == "momentum_observer") c.estimator = EstimatorKind::kMomentumObserver;
    else throw ConfigError(Where(from("estimator"), n, "estimator") + ": expected inverse_dynamics or momentum_observer, found '" + v + "'");
  }
  if (root["estimate_low_pass"]) c.estimate_low_pass = Double(root["estimate_low_pass"], from("estimate_low_pass"), "estimate_low_pass");
  if (root["seed"]) c.seed = static_cast<unsigned>(Double(root["seed"], from("seed"), "seed"));
}

BilateralConfig MakeBilateralConfig(const ExperimentConfig& config, const std::string& controller) {
  BilateralConfig bc;
  bc.architecture = ParseArchitecture(controller);
  for (ArmSideConfig* s : {&bc.leader, &bc.follower}) {
    s->force_gain = config.force_gain;
    s->gains = config.gains;
    s->feedforward_at = config.feedforward_at;
    s->estimator.kind = config.estimator;
    s->estimator.acceleration_scale = config.acceleration_scale;
    s->estimator.output_low_pass = config.estimate_low_pass;
  }
  bc.link = config.link;
  bc.parameters_dir = config.parameters_dir;
  return bc;
}

ExperimentConfig LoadExperiment(const std::string& path) {
  YAML::Node root = yaml::LoadFile(path, "scenario file");
  // `base: other.yaml` (relative to this file) supplies every top-level field this file does not
  // set, so a variant states only what differs. Each field's errors name the file it came from.
  std::map<std::string, std::string> origin;
  if (const YAML::Node b = root["base"]) {
    const std::string base_path = (std::filesystem::path(path).parent_path() / String(b, path, "base")).string();
    const YAML::Node base = yaml::LoadFile(base_path, "scenario file");
    if (base["base"]) throw ConfigError(Where(base_path, base["base"], "base") + ": a base file cannot have a base itself");
    for (const auto& kv : base) {
      const std::string key = kv.first.as<std::string>();
      if (!root[key]) {
        root[key] = kv.second;
        origin[key] = base_path;
      }
    }
  }
  auto from = [&](const char* key) -> const std::string& {
    const auto it = origin.find(key);
    return it == origin.end() ? path : it->second;
  };
  auto need = [&](const YAML::Node& map, const char* key, const std::string& ctx) { return Required(map, key, path, ctx); };
  ExperimentConfig c;
  c.file = path;
  c.name = need(root, "name", "").as<std::string>();
  const std::string kind = need(root, "kind", "").as<std::string>();
  if (kind == "free_motion")
    c.kind = ExperimentKind::kFreeMotion;
  else if (kind == "hard_contact")
    c.kind = ExperimentKind::kHardContact;
  else
    throw ConfigError(Where(from("kind"), root["kind"], "kind") + ": expected free_motion or hard_contact, found '" + kind + "'");
  if (root["scene"]) c.scene = root["scene"].as<std::string>();
  if (root["camera"]) c.camera = String(root["camera"], from("camera"), "camera");
  c.duration = Double(need(root, "duration", ""), from("duration"), "duration");
  c.start = Vector(need(root, "start", ""), from("start"), "start", 4);
  if (root["trials"]) c.trials = static_cast<int>(Double(root["trials"], from("trials"), "trials"));
  ReadControllerFields(root, from, &c);
  if (root["analysis_start"]) c.analysis_start = Double(root["analysis_start"], from("analysis_start"), "analysis_start");
  if (c.kind == ExperimentKind::kFreeMotion) {
    const YAML::Node fm = need(root, "free_motion", "");
    const YAML::Node rows = need(fm, "amplitudes", "free_motion.");
    for (size_t i = 0; i < rows.size(); ++i)
      c.amplitudes.push_back(Vector(rows[i], from("free_motion"), "free_motion.amplitudes[" + std::to_string(i) + "]", 4));
    c.frequencies = Vector(need(fm, "frequencies", "free_motion."), from("free_motion"), "free_motion.frequencies", 4);
  } else {
    const YAML::Node hc = need(root, "hard_contact", "");
    const YAML::Node w = need(hc, "weights", "hard_contact.");
    for (size_t i = 0; i < w.size(); ++i) c.weights.push_back(Double(w[i], from("hard_contact"), "hard_contact.weights[" + std::to_string(i) + "]"));
    if (hc["weight_link"]) c.weight_link = hc["weight_link"].as<std::string>();
    if (const YAML::Node o = hc["weight_offset"]) {
      const JointVector v = Vector(o, from("hard_contact"), "hard_contact.weight_offset", 3);
      c.weight_offset = v.head<3>();
    }
    if (hc["steady_start"]) c.steady_start = Double(hc["steady_start"], from("hard_contact"), "hard_contact.steady_start");
    if (hc["load_time"]) c.load_time = Double(hc["load_time"], from("hard_contact"), "hard_contact.load_time");
  }
  c.Validate();
  return c;
}

TrialLog RunTrial(const ExperimentConfig& config, const std::string& controller, int magnitude, int trial,
                  const std::string& end_png) {
  sim::SceneConfig scene = LoadScene(ModelPath(config.scene));
  scene.seed = config.seed * 1000u + static_cast<unsigned>(magnitude) * 10u + static_cast<unsigned>(trial);
  for (auto& arm : scene.arms) arm.q_initial = config.start;
  const bool contact = config.kind == ExperimentKind::kHardContact;
  double weight = 0;
  if (contact) {
    weight = config.weights[magnitude];
    sim::Payload p;
    p.name = "weight";
    p.link = config.weight_link;
    p.pos = config.weight_offset;
    p.mass = weight;
    scene.arms[0].payloads.push_back(p);
  }
  sim::World world(scene);
  Bilateral system(world, MakeBilateralConfig(config, controller));
  sim::SimArm& leader = world.arm("leader");
  sim::SimArm& follower = world.arm("follower");
  const RobotModel& lm = leader.model();
  DynamicsWorkspace ws(lm);
  const int weight_link = contact ? lm.LinkIndex(config.weight_link) : -1;
  const int scale = contact ? world.SensorAddress("kitchen_scale") : -1;
  const int weight_body = contact ? world.PayloadId("leader", "weight") : -1;

  const size_t cycles = static_cast<size_t>(std::lround(config.duration / world.control_period()));
  TrialLog log;
  for (auto* v : {&log.q_l, &log.q_f, &log.dq_l, &log.dq_f, &log.tau_h_hat, &log.tau_e_hat, &log.tau_h_true, &log.tau_e_true}) v->reserve(cycles);
  log.t.reserve(cycles);
  log.scale_newton.reserve(cycles);
  // Operator torque phases differ per trial.
  JointVector phase(4);
  for (int j = 0; j < 4; ++j) phase(j) = 0.7 * trial + 1.3 * j;
  JointVector human = JointVector::Zero(4);
  Jacobian J;
  for (size_t c = 0; c < cycles; ++c) {
    const double t = world.time();
    // The weight is hung on the tool over load_time, so the leader's truth has a range.
    const double loaded = config.load_time > 0 ? std::min(1.0, t / config.load_time) : 1.0;
    if (contact) world.SetPayloadFraction(weight_body, loaded);
    if (!contact) {
      for (int j = 0; j < 4; ++j)
        human(j) = config.amplitudes[magnitude](j) * std::sin(2 * M_PI * config.frequencies(j) * t + phase(j));
      leader.SetExternalJointTorque(human);
    }
    if (system.Cycle() == Status::kFault) {
      if (log.fault_cycle < 0) {
        log.fault_cycle = static_cast<long>(c);
        log.fault_description = DescribeFault(system, t);
      }
      ++log.faults;
    }
    log.t.push_back(t);
    log.q_l.push_back(leader.TrueQ());
    log.q_f.push_back(follower.TrueQ());
    log.dq_l.push_back(leader.TrueDq());
    log.dq_f.push_back(follower.TrueDq());
    log.tau_h_hat.push_back(-system.leader().tau_ext());
    log.tau_e_hat.push_back(system.follower().tau_ext());
    if (contact) {
      // The weights' gravity through the leader's Jacobian is the operator's torque.
      ForwardKinematics(lm, ws, leader.TrueQ());
      PointJacobian(lm, ws, weight_link, config.weight_offset, &J);
      log.tau_h_true.push_back(J.topRows<3>().transpose() * Eigen::Vector3d(0, 0, -loaded * weight * kGravity));
      log.scale_newton.push_back(kScaleResolution * std::nearbyint(world.data()->sensordata[scale] / kScaleResolution));
    } else {
      log.tau_h_true.push_back(human);
      log.scale_newton.push_back(0.0);
    }
    // The follower pushes on its surroundings with minus the contact torque it receives.
    log.tau_e_true.push_back(-follower.TrueContactTorque());
  }
  if (!end_png.empty()) {
    sim::OffscreenRenderer renderer(world.model(), 640, 480);
    sim::WritePng(end_png, renderer.Render(world.data(), config.camera));
  }
  return log;
}

JointVector Nrmse(const std::vector<JointVector>& x, const std::vector<JointVector>& ref, size_t from) {
  const int n = ref.empty() ? 0 : static_cast<int>(ref[0].size());
  JointVector out(n);
  for (int j = 0; j < n; ++j) {
    double se = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
    size_t count = 0;
    for (size_t k = from; k < ref.size(); ++k, ++count) {
      se += (x[k](j) - ref[k](j)) * (x[k](j) - ref[k](j));
      lo = std::min(lo, ref[k](j));
      hi = std::max(hi, ref[k](j));
    }
    out(j) = hi - lo > 1e-9 && count ? 100.0 * std::sqrt(se / count) / (hi - lo) : std::nan("");
  }
  return out;
}

TrialMetrics Score(const ExperimentConfig& config, const TrialLog& log) {
  TrialMetrics m;
  const size_t n = log.t.size();
  const size_t from = std::min(n, static_cast<size_t>(std::lround(config.analysis_start / 0.002)));
  m.faults = log.faults;
  if (log.fault_cycle >= 0) {
    // The last records before the fault: how the arms moved apart.
    std::ostringstream d;
    d << log.fault_description << "; last records (t, q_l - q_f per joint):";
    for (long k = std::max(0L, log.fault_cycle - 4); k <= log.fault_cycle; ++k) {
      d << " [" << log.t[k];
      for (int j = 0; j < 4; ++j) d << " " << log.q_l[k](j) - log.q_f[k](j);
      d << "]";
    }
    m.fault_description = d.str();
  }
  m.estimation_nrmse_leader = Nrmse(log.tau_h_hat, log.tau_h_true, from);
  m.estimation_nrmse_follower = Nrmse(log.tau_e_hat, log.tau_e_true, from);
  auto rms = [&](auto&& value, size_t begin, int j) {
    double s = 0;
    for (size_t k = begin; k < n; ++k) s += value(k, j) * value(k, j);
    return std::sqrt(s / std::max<size_t>(1, n - begin));
  };
  const int dof = 4;
  double energy = 0;
  for (size_t k = 0; k < n; ++k) {
    energy += 0.002 * (log.tau_h_true[k].dot(log.dq_l[k]) - log.tau_e_true[k].dot(log.dq_f[k]));
    m.min_energy = std::min(m.min_energy, energy);
    const double e = (log.q_l[k] - log.q_f[k]).cwiseAbs().maxCoeff();
    m.max_position_error = std::isfinite(e) ? std::max(m.max_position_error, e) : 1e9;
  }
  if (config.kind == ExperimentKind::kFreeMotion) {
    m.tracking_nrmse = Nrmse(log.q_f, log.q_l, from);
    m.leader_impedance.resize(dof);
    for (int j = 0; j < dof; ++j) {
      const double torque = rms([&](size_t k, int i) { return log.tau_h_hat[k](i); }, from, j);
      const double motion = rms([&](size_t k, int i) { return log.q_l[k](i) - log.q_l[0](i); }, from, j);
      m.leader_impedance(j) = motion > 0 ? torque / motion : std::nan("");
    }
  } else {
    m.force_tracking_nrmse = Nrmse(log.tau_e_hat, log.tau_h_hat, from);
    const size_t steady = static_cast<size_t>(config.steady_start * n);
    m.z11.resize(dof);
    for (int j = 0; j < dof; ++j) {
      const double torque = rms([&](size_t k, int i) { return log.tau_h_hat[k](i); }, steady, j);
      const double error = rms([&](size_t k, int i) { return log.q_l[k](i) - log.q_f[k](i); }, steady, j);
      m.z11(j) = error > 0 ? torque / error : std::nan("");
    }
    double s = 0;
    for (size_t k = steady; k < n; ++k) s += log.scale_newton[k];
    m.scale_mean_newton = s / std::max<size_t>(1, n - steady);
  }
  return m;
}

void TrialLog::WriteCsv(const std::string& path) const {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "w"), &std::fclose);
  if (!f) throw Error(path + ": cannot write the trial log");
  std::fprintf(f.get(), "t");
  for (const char* g : {"q_l", "q_f", "tau_h_hat", "tau_e_hat", "tau_h_true", "tau_e_true"})
    for (int j = 1; j <= 4; ++j) std::fprintf(f.get(), ",%s%d", g, j);
  std::fprintf(f.get(), ",scale_N\n");
  for (size_t k = 0; k < t.size(); ++k) {
    std::fprintf(f.get(), "%.3f", t[k]);
    for (const auto* v : {&q_l, &q_f, &tau_h_hat, &tau_e_hat, &tau_h_true, &tau_e_true})
      for (int j = 0; j < 4; ++j) std::fprintf(f.get(), ",%.6g", (*v)[k](j));
    std::fprintf(f.get(), ",%.5g\n", scale_newton[k]);
  }
}

namespace {

// Regularized incomplete beta I_x(a, b) by its continued fraction (Lentz).
double BetaContinuedFraction(double a, double b, double x) {
  const double tiny = 1e-300;
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::fabs(d) < tiny) d = tiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 300; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((a + m2 - 1) * (a + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1));
    d = 1.0 + aa * d;
    if (std::fabs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) < 1e-14) break;
  }
  return h;
}

double IncompleteBeta(double a, double b, double x) {
  if (x <= 0) return 0.0;
  if (x >= 1) return 1.0;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1) / (a + b + 2)) return front * BetaContinuedFraction(a, b, x) / a;
  return 1.0 - front * BetaContinuedFraction(b, a, 1 - x) / b;
}

}  // namespace

double WelchP(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() < 2 || b.size() < 2) return 1.0;
  auto stats = [](const std::vector<double>& v, double* mean, double* var) {
    double s = 0;
    for (double x : v) s += x;
    *mean = s / v.size();
    double s2 = 0;
    for (double x : v) s2 += (x - *mean) * (x - *mean);
    *var = s2 / (v.size() - 1);
  };
  double ma, va, mb, vb;
  stats(a, &ma, &va);
  stats(b, &mb, &vb);
  const double sa = va / a.size(), sb = vb / b.size();
  if (sa + sb <= 0) return ma == mb ? 1.0 : 0.0;
  const double t = (ma - mb) / std::sqrt(sa + sb);
  const double nu = (sa + sb) * (sa + sb) / (sa * sa / (a.size() - 1) + sb * sb / (b.size() - 1));
  return IncompleteBeta(nu / 2, 0.5, nu / (nu + t * t));
}

}  // namespace s4c::scenarios

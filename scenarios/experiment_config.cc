// Scenario files of the transparency experiments: loading and validation.

#include <s4c/scenarios/experiments.h>

#include <s4c/controller/teleop/registry.h>

#include <s4c/scenarios/config.h>
#include <s4c/scenarios/scenario_fields.h>
#include <s4c/controller/io/yaml_fields.h>
#include <s4c/sim/offscreen_renderer.h>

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
  for (const auto& c : controllers)
    if (!IsRegisteredController(c)) {
      std::string names;
      for (const auto& n : ControllerNames()) names += (names.empty() ? "" : ", ") + n;
      throw ConfigError(f + ": controllers: unknown controller '" + c + "' (expected one of " + names + ")");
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
  bc.controller = controller;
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

}  // namespace s4c::scenarios

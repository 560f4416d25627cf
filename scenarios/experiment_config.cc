// Scenario files of the transparency experiments: loading and validation.

#include <s4c/scenarios/experiments.h>

#include <s4c/controller/teleop/registry.h>

#include <s4c/scenarios/config.h>
#include <s4c/scenarios/scenario_fields.h>
#include <s4c/controller/io/archive.h>
#include <s4c/controller/limits.h>
#include <s4c/controller/model/robot_model.h>
#include <s4c/scenarios/data_paths.h>
#include <s4c/sim/offscreen_renderer.h>
#include <s4c/sim/world.h>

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

namespace {

constexpr double kGravity = 9.81;
constexpr double kScaleResolution = 1e-4 * kGravity;  // 0.1 g in newtons
constexpr double kPayloadLimit = 4.0;                 // kg, the 4-DOF WAM's

}  // namespace

void ExperimentConfig::Validate() const {
  if (!(duration > 0 && duration <= limits::kMaxSimulatedSeconds))
    throw FieldError(&duration, "duration",
                     "expected > 0 and <= " + FormatNumber(limits::kMaxSimulatedSeconds) + " s (24 h), found " +
                         FormatNumber(duration));
  if (trials < 1 || trials > limits::kMaxTrials)
    throw FieldError(&trials, "trials",
                     "expected 1 to " + std::to_string(limits::kMaxTrials) + ", found " + std::to_string(trials));
  ValidateControllerSettings();
  if (kind == ExperimentKind::kFreeMotion) {
    if (amplitudes.empty()) throw FieldError(&amplitudes, "free_motion.amplitudes", "expected at least one row");
    for (size_t i = 0; i < amplitudes.size(); ++i)
      if (amplitudes[i].size() != 4)
        throw FieldError(&amplitudes, "free_motion.amplitudes",
                         "expected 4 values (J1..J4), found " + std::to_string(amplitudes[i].size()), static_cast<int>(i));
    if (frequencies.size() != 4)
      throw FieldError(&frequencies, "free_motion.frequencies",
                       "expected 4 values, found " + std::to_string(frequencies.size()));
    // A negative frequency is the same sine with its phase flipped, and 0 Hz a constant torque:
    // either is a typo, not the sweep of the operator the file means.
    for (int j = 0; j < frequencies.size(); ++j)
      if (!(frequencies(j) > 0) || !std::isfinite(frequencies(j)))
        throw FieldError(&frequencies, "free_motion.frequencies", "expected > 0 Hz, found " + FormatNumber(frequencies(j)), j);
  } else {
    if (weights.empty()) throw FieldError(&weights, "hard_contact.weights", "expected at least one mass");
    for (size_t i = 0; i < weights.size(); ++i)
      if (!(weights[i] > 0) || WeightKg(static_cast<int>(i)) > kPayloadLimit)
        throw FieldError(&weights, "hard_contact.weights",
                         FormatNumber(WeightKg(static_cast<int>(i))) + " kg is outside (0, " + FormatNumber(kPayloadLimit) +
                             "] kg, the 4-DOF WAM's payload",
                         static_cast<int>(i));
  }
  if (!std::isfinite(phase_per_trial))
    throw FieldError(&phase_per_trial, "free_motion.phase_per_trial", "expected a finite phase [rad]");
  if (!std::isfinite(phase_per_joint))
    throw FieldError(&phase_per_joint, "free_motion.phase_per_joint", "expected a finite phase [rad]");
  if (!(analysis_start >= 0) || analysis_start >= duration)
    throw FieldError(&analysis_start, "analysis_start",
                     "expected 0 <= t < duration (" + FormatNumber(duration) + " s), found " + FormatNumber(analysis_start));
  if (!(steady_start > 0) || steady_start >= 1)
    throw FieldError(&steady_start, "hard_contact.steady_start",
                     "expected a fraction in (0, 1), found " + FormatNumber(steady_start));
  if (kind == ExperimentKind::kHardContact && (!(load_time >= 0) || load_time >= steady_start * duration))
    throw FieldError(&load_time, "hard_contact.load_time",
                     "expected 0 <= t < steady_start x duration = " + FormatNumber(steady_start * duration) +
                         " s, found " + FormatNumber(load_time));
}

void ExperimentConfig::ValidateControllerSettings() const {
  if (start.size() != 4)
    throw FieldError(&start, "start", "expected 4 joint positions, found " + std::to_string(start.size()));
  if (controllers.empty()) throw FieldError(&controllers, "controllers", "expected at least one");
  for (size_t i = 0; i < controllers.size(); ++i)
    if (!IsRegisteredController(controllers[i])) {
      std::string names;
      for (const auto& n : ControllerNames()) names += (names.empty() ? "" : ", ") + n;
      throw FieldError(&controllers, "controllers",
                       "unknown controller '" + controllers[i] + "' (expected one of " + names + ")",
                       static_cast<int>(i));
    }
  // Each controller's trials write to a folder of its name: a name listed twice would run twice
  // and the second run overwrite the first.
  for (size_t i = 0; i < controllers.size(); ++i)
    for (size_t k = 0; k < i; ++k)
      if (controllers[i] == controllers[k])
        throw FieldError(&controllers, "controllers",
                         "'" + controllers[i] + "' is listed twice (also controllers[" + std::to_string(k) +
                             "]); expected each controller once",
                         static_cast<int>(i));
  bilateral.leader.Validate(static_cast<int>(start.size()));
  bilateral.follower.Validate(static_cast<int>(start.size()));
  bilateral.link.Validate();
}

BilateralConfig MakeBilateralConfig(const ExperimentConfig& config, const std::string& controller) {
  BilateralConfig bc = config.bilateral;
  bc.controller = controller;
  return bc;
}

ExperimentConfig LoadExperiment(const std::string& path) {
  // `base: other.yaml` (relative to this file) supplies what this file does not state, key by
  // key down to single keys of a block (archive.h), so a variant states only what differs.
  yaml::Document doc = yaml::Document::Open(path, "scenario file", /*allow_base=*/true);
  ExperimentConfig c;
  doc.Read(&c);
  c.file = path;
  doc.Validate([&] { c.Validate(); });
  std::vector<SceneName> links;
  if (c.kind == ExperimentKind::kHardContact) links.push_back({c.weight_link, &c.weight_link, "hard_contact.weight_link"});
  // Not `camera`: checking it compiles the scene (0.1 s a file, where loading takes 0.02 s, and
  // reproduce and the tests load many); the renderer refuses it, naming the cameras, at the end
  // of the first trial (evaluation.cc).
  doc.Validate([&] { ValidateAgainstScene(c, c.scene, links, {}); });
  return c;
}

void ValidateAgainstScene(const ExperimentConfig& settings, const std::string& scene_file,
                          const std::vector<SceneName>& links, const std::vector<SceneName>& cameras) {
  const sim::SceneConfig scene = LoadScene(ModelPath(scene_file));
  for (const sim::ArmSetup& arm : scene.arms) {
    const RobotModel model = RobotModel::FromUrdfFile(arm.urdf_path, arm.chain);
    for (int i = 0; i < settings.start.size() && i < model.dof(); ++i) {
      const JointInfo& j = model.joints()[static_cast<size_t>(i)];
      const double q = settings.start(i);
      if (q < j.lower || q > j.upper)
        throw FieldError(&settings.start, "start",
                         "expected " + j.name + " of the " + arm.name + " within its limits [" + FormatNumber(j.lower) +
                             ", " + FormatNumber(j.upper) + "] rad (" + arm.urdf_path + "), found " + FormatNumber(q),
                         i);
    }
    if (arm.name != "leader") continue;
    for (const SceneName& n : links)
      if (model.FindLink(n.name) < 0) {
        std::string names;
        for (const auto& l : model.links()) names += (names.empty() ? "" : ", ") + l.name;
        throw FieldError(n.field, n.key,
                         "the leader (" + arm.urdf_path + ") has no link '" + n.name + "'; its links: " + names,
                         n.element);
      }
  }
  if (cameras.empty()) return;
  const sim::World world(scene);
  const mjModel* m = world.model();
  for (const SceneName& n : cameras)
    if (mj_name2id(m, mjOBJ_CAMERA, n.name.c_str()) < 0) {
      std::string names;
      for (int i = 0; i < m->ncam; ++i) {
        const char* name = mj_id2name(m, mjOBJ_CAMERA, i);
        if (name != nullptr && name[0] != '\0') names += (names.empty() ? "" : ", ") + std::string(name);
      }
      throw FieldError(n.field, n.key,
                       "the scene " + scene_file + " has no camera '" + n.name + "'; its cameras: " +
                           (names.empty() ? "none" : names),
                       n.element);
    }
}

}  // namespace s4c::scenarios

// Scenario files of the transparency experiments: loading and validation.

#include <s4c/scenarios/experiments.h>

#include <s4c/controller/teleop/registry.h>

#include <s4c/scenarios/config.h>
#include <s4c/scenarios/scenario_fields.h>
#include <s4c/controller/io/archive.h>
#include <s4c/controller/limits.h>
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
  return c;
}

}  // namespace s4c::scenarios

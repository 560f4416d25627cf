#pragma once
// What scoring and the reports read from an experiment's configuration: one accessor per
// setting, so that moving a setting inside the configuration changes one line here, and no
// report types a gain.

#include <s4c/scenarios/experiments.h>
#include <s4c/scenarios/format.h>

#include <nlohmann/json.hpp>

namespace s4c::scenarios {

/// The force gain Cf of both arm sides (eq. 26), dimensionless.
inline double ForceGain(const ExperimentConfig& e) { return e.force_gain; }
inline void SetForceGain(ExperimentConfig* e, double cf) { e->force_gain = cf; }

/// The position loop Cp (PID, Table II) of both arm sides.
inline const PidGains& PositionGains(const ExperimentConfig& e) { return e.gains; }

/// The acceleration scale alpha fed to the arms' models (the paper: 0.25).
inline double AccelerationScale(const ExperimentConfig& e) { return e.acceleration_scale; }
inline void SetAccelerationScale(ExperimentConfig* e, double alpha) { e->acceleration_scale = alpha; }

/// K of 2c-GC-FF and 2c-GC-LFB (the paper: 0.75); not a scenario setting yet, so the arm side's default.
inline double AssistGain(const ExperimentConfig&) { return ArmSideConfig{}.assist_gain; }

/// The settings a claim can name, as metrics.json records them: kind, controllers, Cf, alpha,
/// K, Cp (kp, ki, kd per joint), trial length and count.
inline nlohmann::json SettingsJson(const ExperimentConfig& e) {
  const PidGains& cp = PositionGains(e);
  return {{"kind", e.kind == ExperimentKind::kFreeMotion ? "free_motion" : "hard_contact"},
          {"controllers", e.controllers},
          {"force_gain", ForceGain(e)},
          {"acceleration_scale", AccelerationScale(e)},
          {"assist_gain", AssistGain(e)},
          {"position_gains", {{"kp", JsonArray(cp.kp)}, {"ki", JsonArray(cp.ki)}, {"kd", JsonArray(cp.kd)}}},
          {"duration", e.duration},
          {"trials", e.trials},
          {"magnitudes", e.magnitudes()},
          {"analysis_start", e.analysis_start},
          {"steady_start", e.steady_start},
          {"load_time", e.load_time},
          {"camera", e.camera}};
}

}  // namespace s4c::scenarios

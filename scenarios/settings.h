#pragma once
// What scoring and the reports read from an experiment's configuration: one accessor per
// setting, so that moving a setting inside the configuration changes one line here, and no
// report types a gain.

#include <s4c/scenarios/experiments.h>
#include <s4c/scenarios/format.h>

#include <nlohmann/json.hpp>

namespace s4c::scenarios {

/// The force gain Cf (eq. 26), dimensionless: the leader's (the scenario's `controller:` block
/// sets both sides; a `leader:`/`follower:` override shows in SettingsJson). Set: both sides.
inline double ForceGain(const ExperimentConfig& e) { return e.bilateral.leader.force_gain; }
inline void SetForceGain(ExperimentConfig* e, double cf) {
  e->bilateral.leader.force_gain = e->bilateral.follower.force_gain = cf;
}

/// The position loop Cp (PID, Table II): the leader's.
inline const PidGains& PositionGains(const ExperimentConfig& e) { return e.bilateral.leader.gains; }

/// The acceleration scale alpha fed to the arms' models (the paper: 0.25): the leader's.
inline double AccelerationScale(const ExperimentConfig& e) { return e.bilateral.leader.estimator.acceleration_scale; }
inline void SetAccelerationScale(ExperimentConfig* e, double alpha) {
  e->bilateral.leader.estimator.acceleration_scale = e->bilateral.follower.estimator.acceleration_scale = alpha;
}

/// K of 2c-GC-FF and 2c-GC-LFB (the paper: 0.75), the leader's (only the leader applies it).
inline double AssistGain(const ExperimentConfig& e) { return e.bilateral.leader.assist_gain; }

/// The settings a claim can name, as metrics.json records them: kind, controllers, Cf, alpha,
/// K, Cp (kp, ki, kd per joint), trial length and count.
inline nlohmann::json SettingsJson(const ExperimentConfig& e) {
  const PidGains& cp = PositionGains(e);
  return {{"kind", e.kind == ExperimentKind::kFreeMotion ? "free_motion" : "hard_contact"},
          {"controllers", e.controllers},
          {"force_gain", ForceGain(e)},
          {"force_gain_follower", e.bilateral.follower.force_gain},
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

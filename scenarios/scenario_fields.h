#pragma once
// Scenario-file pieces shared by the experiment files (free motion, hard contact) and the door
// study: the controller settings and the bilateral configuration made from them.

#include <s4c/scenarios/experiments.h>

#include <yaml-cpp/yaml.h>

#include <functional>
#include <string>

namespace s4c::scenarios {

/// Reads the controller fields (controllers, force_gain, gains, acceleration_scale,
/// feedforward_at, estimator, estimate_low_pass, seed) present in `root` into `c`; `from(key)`
/// names the file a top-level key came from. Throws ConfigError naming file, line and field.
void ReadControllerFields(const YAML::Node& root, const std::function<const std::string&(const char*)>& from,
                          ExperimentConfig* c);

/// Both sides of `controller` (an architecture name) with the experiment's settings.
BilateralConfig MakeBilateralConfig(const ExperimentConfig& config, const std::string& controller);

}  // namespace s4c::scenarios

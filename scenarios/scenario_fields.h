#pragma once
// Scenario-file pieces shared by the experiment files (free motion, hard contact) and the door
// study.

#include <s4c/scenarios/experiments.h>

#include <string>

namespace s4c::scenarios {

/// The experiment's bilateral configuration with the architecture `controller` (a name of
/// NamesOf(Architecture)). Throws ConfigError on an unknown name.
BilateralConfig MakeBilateralConfig(const ExperimentConfig& config, const std::string& controller);

}  // namespace s4c::scenarios

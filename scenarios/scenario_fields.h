#pragma once
// Scenario-file pieces shared by the experiment files (free motion, hard contact) and the door
// study.

#include <s4c/scenarios/experiments.h>

#include <string>
#include <vector>

namespace s4c::scenarios {

/// The experiment's bilateral configuration with the architecture `controller` (a name of
/// NamesOf(Architecture)). Throws ConfigError on an unknown name.
BilateralConfig MakeBilateralConfig(const ExperimentConfig& config, const std::string& controller);

/// A name a scenario file gives to something of its scene: a leader link or a scene camera.
struct SceneName {
  std::string name;
  const void* field;  ///< the field holding it (for its line): the string, or the list holding it
  std::string key;    ///< its key path, e.g. "operator.hand_link"
  int element = -1;   ///< its index in the list field, or -1
};

/// Checks a scenario file against the scene it runs in (`scene`, relative to models/): the start
/// pose `settings.start` within every arm's joint limits, each of `links` a link of the leader's
/// model, each of `cameras` a camera of the compiled scene (compiled only when there are any).
/// These are otherwise found only when a trial starts, minutes into an evaluation or a sweep.
/// Throws FieldError listing what the scene has; ConfigError if the scene itself does not load.
void ValidateAgainstScene(const ExperimentConfig& settings, const std::string& scene,
                          const std::vector<SceneName>& links, const std::vector<SceneName>& cameras);

}  // namespace s4c::scenarios

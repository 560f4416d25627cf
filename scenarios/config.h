#pragma once
// Loading of the YAML files in models/: arm files (URDF + chain + home pose), plant files and
// scene files. Configure time only; every error names the file, the line, the field, and the
// expected versus found value.

#include <s4c/controller/io/arm_file.h>
#include <s4c/scenarios/data_paths.h>
#include <s4c/controller/serialize.h>
#include <s4c/sim/world.h>

#include <optional>
#include <string>
#include <vector>

namespace s4c::scenarios {

/// One entry of a scene file's `arms`.
struct SceneArmEntry {
  std::string name;     ///< "leader", "follower": the MJCF name prefix and the plant file's block
  std::string arm;      ///< the arm file, relative to the scene file
  std::string include;  ///< the name by which the scene MJCF includes this arm's MJCF
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name, kRequired);
    a->Visit("arm", &arm, kRequired);
    a->Visit("include", &include, kRequired);
  }
};

/// A scene file as written; LoadScene turns it into a sim::SceneConfig.
struct SceneFile {
  std::string mjcf;        ///< the scene MJCF, relative to the scene file
  std::string plant;       ///< the plant file, relative to the scene file
  sim::SceneConfig scene;  ///< control period, timestep and seed (with their defaults)
  std::vector<SceneArmEntry> arms;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("mjcf", &mjcf, kRequired);
    a->Visit("plant", &plant, kRequired);
    a->Visit("control_period", &scene.control_period);  // [s]
    a->Visit("timestep", &scene.timestep);              // [s], physics substep; divides the period
    a->Visit("seed", &scene.seed);                      // of every random source of the plant
    a->Visit("solver", &scene.solver);                  // MuJoCo's constraint solver over the MJCF's
    a->Visit("filter_contacts", &scene.filter_contacts);  // drop geom pairs that cannot touch (default true)
    a->Visit("arms", &arms, kRequired);
  }
};

/// Reads a scene file (models/scenes/teleop.yaml) with its arms and plant; every arm starts
/// at its home pose. Throws ConfigError / ModelError.
sim::SceneConfig LoadScene(const std::string& path);

/// Runs the plot script ScriptPath(script) with `args` (each quoted) under Debian's
/// /usr/bin/python3, where python3-matplotlib lives (another python3 may come first on PATH).
/// Returns "" when the script ran, else a one-line note: matplotlib or the script missing, or
/// the command that failed.
std::string RunPlotScript(const std::string& script, const std::vector<std::string>& args);

/// Splits "a,b,c" or "a b c" into its items.
std::vector<std::string> SplitList(const std::string& text);

/// Parses "a,b,c" or "a b c" into a vector. Throws ConfigError naming `what`.
JointVector ParseVector(const std::string& text, const std::string& what);

/// Parses "a,b,c" or "a b c" into at most `max_count` finite numbers (a list of values, not one
/// per joint). Throws ConfigError naming `what`: "expected a number, found 'x'", "expected at
/// most N values, found M".
std::vector<double> ParseNumbers(const std::string& text, const std::string& what, int max_count);

}  // namespace s4c::scenarios

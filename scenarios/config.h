#pragma once
// Loading of the YAML files in models/: arm files (URDF + chain + home pose), plant files and
// scene files. Configure time only; every error names the file, the line, the field, and the
// expected versus found value.

#include <s4c/controller/io/arm_file.h>
#include <s4c/scenarios/data_paths.h>
#include <s4c/sim/world.h>

#include <optional>
#include <string>
#include <vector>

namespace s4c::scenarios {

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

}  // namespace s4c::scenarios

#pragma once
// Where s4c's programs find their data: models/ (URDFs, arm, scene and plant files, MJCF
// scenes, identified parameters), scenarios/ (scenario files) and scripts/ (plot scripts). An
// installed s4c keeps them in <prefix>/share/s4c/; the build tree has the same layout
// (build/bin/, build/share/s4c/ linking to the source folders), so a program finds its data
// relative to its own location, from any working directory, in or outside the checkout.
// Configure time only (reads the environment and the file system).

#include <string>

namespace s4c::scenarios {

/// The data root, the first of: $S4C_DATA; the folder given to SetDataDir; <directory of this
/// program>/../share/s4c, if it exists; the install data folder this build was configured with
/// (<prefix>/share/s4c).
std::string DataDir();

/// For a program built out of tree against the installed package, whose executable is not in
/// <prefix>/bin: the package's data folder (s4cConfig.cmake's s4c_DATA_DIR). $S4C_DATA still wins.
void SetDataDir(const std::string& dir);

/// The models/ folder: $S4C_MODELS if set, else DataDir()/models.
std::string ModelsDir();

/// The file a user or a configuration file names, the first that exists of: `path` as given
/// (absolute, or relative to the working directory); under ModelsDir() (`wam/leader.yaml`);
/// under DataDir() (`scenarios/free_motion.yaml`, `models/wam/leader.yaml`). Throws ConfigError
/// naming `path` as given and every place it was looked for.
std::string ModelPath(const std::string& path);

/// DataDir()/scripts/<name>, e.g. a plot script (may not exist; the caller says so).
std::string ScriptPath(const std::string& name);

/// One sentence for --help: the order in which ModelPath looks, with this program's folders.
std::string DataLookupNote();

}  // namespace s4c::scenarios

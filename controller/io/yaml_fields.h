#pragma once
// Opening YAML files with errors that name the file (and the line of a syntax error), and
// resolving paths written in them. The fields themselves are read by the archive
// (controller/io/archive.h). Configure time only.

#include <s4c/controller/common.h>

#include <yaml-cpp/yaml.h>

#include <string>

namespace s4c::yaml {

/// Refuses a file larger than limits::kMaxInputFileBytes: ConfigError "<path>: the <what> is N
/// bytes; expected at most M". For any input file read whole (YAML, URDF).
void CheckInputSize(const std::string& path, const std::string& what);
/// Parses `path`; throws ConfigError "<path>: cannot read the <what>", "<path>:<line>: not valid
/// YAML: ...", "<path>:<line>: <key path>: duplicate key (first on line N); expected each key
/// once" (at any depth), or CheckInputSize's.
YAML::Node LoadFile(const std::string& path, const std::string& what);
/// LoadFile, and a mapping at the top: throws ConfigError "<path>: file not found" or
/// "<path>: expected a mapping at the top level".
YAML::Node LoadMap(const std::string& path, const std::string& what = "file");
/// `relative` resolved against the folder of `base_file` (absolute paths as they are).
std::string Resolve(const std::string& base_file, const std::string& relative);

}  // namespace s4c::yaml

#pragma once
// Opening YAML files with errors that name the file (and the line of a syntax error), and
// resolving paths written in them. The fields themselves are read by the archive
// (controller/io/archive.h). Configure time only.

#include <s4c/controller/common.h>

#include <yaml-cpp/yaml.h>

#include <string>

namespace s4c::yaml {

/// Parses `path`; throws ConfigError "<path>: cannot read the <what>" or "<path>:<line>: not valid
/// YAML: ...".
YAML::Node LoadFile(const std::string& path, const std::string& what);
/// LoadFile, and a mapping at the top: throws ConfigError "<path>: file not found" or
/// "<path>: expected a mapping at the top level".
YAML::Node LoadMap(const std::string& path, const std::string& what = "file");
/// `relative` resolved against the folder of `base_file` (absolute paths as they are).
std::string Resolve(const std::string& base_file, const std::string& relative);

}  // namespace s4c::yaml

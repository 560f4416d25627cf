#pragma once
// Readers for YAML fields that name the file, the line and the field in every error. Shared by
// the loaders in scenarios/ (arm, plant, scene and scenario files). Configure time only.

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
/// "file:line: field".
std::string Where(const std::string& file, const YAML::Node& node, const std::string& field);
/// map[key]; throws ConfigError "...: <context><key>: missing".
YAML::Node Required(const YAML::Node& map, const std::string& key, const std::string& file,
                    const std::string& context = "");
std::string String(const YAML::Node& n, const std::string& file, const std::string& field);
/// A finite number.
double Double(const YAML::Node& n, const std::string& file, const std::string& field);
/// A list of finite numbers, of `expected_size` entries unless it is negative.
JointVector Vector(const YAML::Node& n, const std::string& file, const std::string& field, int expected_size);

}  // namespace s4c::yaml

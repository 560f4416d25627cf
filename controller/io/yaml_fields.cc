#include <s4c/controller/io/yaml_fields.h>

#include <filesystem>

namespace s4c::yaml {

YAML::Node LoadFile(const std::string& path, const std::string& what) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot read the " + what);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
}

YAML::Node LoadMap(const std::string& path, const std::string& what) {
  if (!std::filesystem::exists(path)) throw ConfigError(path + ": file not found");
  YAML::Node root = LoadFile(path, what);
  if (!root.IsMap()) throw ConfigError(path + ": expected a mapping at the top level");
  return root;
}

std::string Resolve(const std::string& base_file, const std::string& relative) {
  const std::filesystem::path p(relative);
  if (p.is_absolute()) return p.string();
  return (std::filesystem::path(base_file).parent_path() / p).lexically_normal().string();
}

}  // namespace s4c::yaml

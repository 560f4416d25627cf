#include <s4c/controller/io/yaml_fields.h>

#include <cmath>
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

std::string Where(const std::string& file, const YAML::Node& node, const std::string& field) {
  std::string s = file;
  if (node.Mark().line >= 0) s += ":" + std::to_string(node.Mark().line + 1);
  return s + ": " + field;
}

YAML::Node Required(const YAML::Node& map, const std::string& key, const std::string& file,
                    const std::string& context) {
  const YAML::Node n = map[key];
  if (!n) throw ConfigError(Where(file, map, context + key) + ": missing");
  return n;
}

std::string String(const YAML::Node& n, const std::string& file, const std::string& field) {
  if (!n.IsScalar()) throw ConfigError(Where(file, n, field) + ": expected a string");
  return n.as<std::string>();
}

double Double(const YAML::Node& n, const std::string& file, const std::string& field) {
  if (!n.IsScalar()) throw ConfigError(Where(file, n, field) + ": expected a number");
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) throw ConfigError(Where(file, n, field) + ": expected a finite number");
    return v;
  } catch (const YAML::Exception&) {
    throw ConfigError(Where(file, n, field) + ": expected a number, found '" + n.as<std::string>() + "'");
  }
}

JointVector Vector(const YAML::Node& n, const std::string& file, const std::string& field,
                   int expected_size) {
  if (!n.IsSequence()) throw ConfigError(Where(file, n, field) + ": expected a list of numbers");
  if (expected_size >= 0 && static_cast<int>(n.size()) != expected_size)
    throw ConfigError(Where(file, n, field) + ": expected " + std::to_string(expected_size) +
                      " values, found " + std::to_string(n.size()));
  if (n.size() > static_cast<size_t>(kMaxDof))
    throw ConfigError(Where(file, n, field) + ": more than kMaxDof values");
  JointVector v(static_cast<int>(n.size()));
  for (size_t i = 0; i < n.size(); ++i)
    v(static_cast<int>(i)) = Double(n[i], file, field + "[" + std::to_string(i) + "]");
  return v;
}

}  // namespace s4c::yaml

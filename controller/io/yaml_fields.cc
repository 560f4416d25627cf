#include <s4c/controller/io/yaml_fields.h>

#include <s4c/controller/io/input_size.h>

#include <filesystem>
#include <map>
#include <system_error>

namespace s4c::yaml {
namespace {

int LineOf(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

// yaml-cpp 0.7 keeps both entries of a key written twice in one mapping, and a lookup finds
// only one of them: the other value is silently dropped. Every file is walked once, at every
// depth, so that no loader (archive, plant blocks, claims, name: number maps) can miss one.
void RefuseDuplicateKeys(const YAML::Node& n, const std::string& file, const std::string& path) {
  if (n.IsSequence()) {
    for (size_t i = 0; i < n.size(); ++i) RefuseDuplicateKeys(n[i], file, path + "[" + std::to_string(i) + "]");
  } else if (n.IsMap()) {
    std::map<std::string, int> seen;
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : "?";
      const std::string at = path.empty() ? key : path + "." + key;
      const int line = LineOf(it->first);
      const auto [first, fresh] = seen.emplace(key, line);
      if (!fresh)
        throw ConfigError(file + ":" + std::to_string(line) + ": " + at + ": duplicate key (first on line " +
                          std::to_string(first->second) + "); expected each key once");
      RefuseDuplicateKeys(it->second, file, at);
    }
  }
}

}  // namespace

void CheckInputSize(const std::string& path, const std::string& what) {
  if (std::string problem = InputSizeProblem(path, what); !problem.empty()) throw ConfigError(problem);
}

YAML::Node LoadFile(const std::string& path, const std::string& what) {
  CheckInputSize(path, what);
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot read the " + what);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  RefuseDuplicateKeys(root, path, "");
  return root;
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

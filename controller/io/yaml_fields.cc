#include <s4c/controller/io/yaml_fields.h>

#include <s4c/controller/io/input_size.h>
#include <s4c/controller/limits.h>

#include <yaml-cpp/depthguard.h>

#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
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

// yaml-cpp recurses once per level of a flow list or mapping and refuses one 100,000 deep only
// as "bad file" (its recursion guard); the depth is checked here first, against a stated limit.
// Quoted scalars and comments are skipped; a bracket inside a block scalar counts, which can
// only refuse a file with 200 of them open at once.
void CheckNesting(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return;  // YAML::LoadFile says what is wrong
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  int depth = 0, line = 1;
  char quote = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') ++line;
    if (quote) {
      if (c == '\\' && quote == '"') ++i;  // an escaped character, possibly a quote
      else if (c == quote) quote = 0;
      continue;
    }
    if (c == '"' || c == '\'') {
      if (c == '"' || i == 0 || std::isspace(static_cast<unsigned char>(text[i - 1])) ||
          std::strchr("[{,:", text[i - 1]))  // an apostrophe inside a plain word is not a quote
        quote = c;
    } else if (c == '#' && (i == 0 || std::isspace(static_cast<unsigned char>(text[i - 1])))) {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
    } else if (c == '[' || c == '{') {
      if (++depth > limits::kMaxYamlNesting)
        throw ConfigError(path + ":" + std::to_string(line) + ": lists or mappings nested " + std::to_string(depth) +
                          " deep; expected a nesting depth of at most " + std::to_string(limits::kMaxYamlNesting) +
                          " (docs/configuration.md)");
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

}  // namespace

void CheckInputSize(const std::string& path, const std::string& what) {
  if (std::string problem = InputSizeProblem(path, what); !problem.empty()) throw ConfigError(problem);
}

YAML::Node LoadFile(const std::string& path, const std::string& what) {
  CheckInputSize(path, what);
  CheckNesting(path);
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot read the " + what);
  } catch (const YAML::DeepRecursion& e) {  // block nesting (`- - - ...`), which CheckNesting does not count
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: nested deeper than " +
                      std::to_string(e.depth()) + " levels, yaml-cpp's limit");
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

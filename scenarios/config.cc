#include <s4c/scenarios/config.h>

#include <s4c/controller/io/archive.h>
#include <s4c/controller/io/yaml_fields.h>

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace s4c::scenarios {
namespace fs = std::filesystem;

std::string RunPlotScript(const std::string& script, const std::vector<std::string>& args) {
  const std::string py = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  static const bool matplotlib = std::system((py + " -c 'import matplotlib' > /dev/null 2>&1").c_str()) == 0;
  if (!matplotlib) return py + " with matplotlib not found: plots skipped";
  const std::string path = ScriptPath(script);
  if (!fs::exists(path)) return "plot script " + path + " not found: plots skipped";
  std::string cmd = py + " '" + path + "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  return std::system((cmd + " > /dev/null 2>&1").c_str()) == 0 ? "" : "plot script failed: " + cmd;
}

std::vector<std::string> SplitList(const std::string& text) {
  std::string s = text;
  for (char& c : s)
    if (c == ',') c = ' ';
  std::istringstream in(s);
  std::vector<std::string> items;
  for (std::string item; in >> item;) items.push_back(item);
  return items;
}

std::vector<double> ParseNumbers(const std::string& text, const std::string& what, int max_count) {
  std::vector<double> values;
  for (const std::string& token : SplitList(text)) {
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0' || !std::isfinite(v))
      throw ConfigError(what + ": expected a finite number, found '" + token + "'");
    values.push_back(v);
  }
  if (values.size() > static_cast<size_t>(max_count))
    throw ConfigError(what + ": expected at most " + std::to_string(max_count) + " values, found " +
                      std::to_string(values.size()));
  return values;
}

JointVector ParseVector(const std::string& text, const std::string& what) {
  const std::vector<double> values = ParseNumbers(text, what, kMaxDof);
  JointVector v(static_cast<int>(values.size()));
  for (size_t i = 0; i < values.size(); ++i) v(static_cast<int>(i)) = values[i];
  return v;
}

sim::SceneConfig LoadScene(const std::string& path) {
  yaml::Document doc = yaml::Document::Open(path);
  SceneFile file;
  doc.Read(&file);
  doc.Validate([&] {
    if (file.arms.empty()) throw FieldError(&file.arms, "arms", "expected a non-empty list of arms");
  });
  sim::SceneConfig& scene = file.scene;
  scene.mjcf_path = yaml::Resolve(path, file.mjcf);
  const std::string plant_path = yaml::Resolve(path, file.plant);
  for (const SceneArmEntry& a : file.arms) {
    sim::ArmSetup setup;
    setup.name = a.name;
    const ArmFile arm = LoadArmFile(yaml::Resolve(path, a.arm));
    setup.urdf_path = arm.urdf_path;
    setup.chain = arm.chain;
    setup.include_file = a.include;
    setup.arm_file = arm.path;
    const RobotModel model = RobotModel::FromUrdfFile(arm.urdf_path, arm.chain);
    if (arm.home.size() != model.dof())
      throw ConfigError(arm.path + ": home: expected " + std::to_string(model.dof()) +
                        " values (one per controlled joint), found " + std::to_string(arm.home.size()));
    setup.q_initial = arm.home;
    setup.plant = LoadPlant(plant_path, setup.name, model.dof());
    scene.arms.push_back(std::move(setup));
  }
  doc.Validate([&] { scene.Validate(); });
  return scene;
}

}  // namespace s4c::scenarios

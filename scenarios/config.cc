#include <s4c/scenarios/config.h>

#include <s4c/controller/io/yaml_fields.h>

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace s4c::scenarios {
namespace fs = std::filesystem;
using namespace yaml;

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

JointVector ParseVector(const std::string& text, const std::string& what) {
  std::string s = text;
  for (char& c : s)
    if (c == ',') c = ' ';
  std::istringstream in(s);
  std::vector<double> values;
  std::string token;
  while (in >> token) {
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0' || !std::isfinite(v))
      throw ConfigError(what + ": expected a number, found '" + token + "'");
    values.push_back(v);
  }
  if (values.size() > static_cast<size_t>(kMaxDof))
    throw ConfigError(what + ": more than " + std::to_string(kMaxDof) + " values");
  JointVector v(static_cast<int>(values.size()));
  for (size_t i = 0; i < values.size(); ++i) v(static_cast<int>(i)) = values[i];
  return v;
}

sim::SceneConfig LoadScene(const std::string& path) {
  const YAML::Node root = yaml::LoadMap(path);
  sim::SceneConfig scene;
  scene.mjcf_path = yaml::Resolve(path, String(Required(root, "mjcf", path), path, "mjcf"));
  const std::string plant_path = yaml::Resolve(path, String(Required(root, "plant", path), path, "plant"));
  if (const YAML::Node n = root["control_period"]) scene.control_period = Double(n, path, "control_period");
  if (const YAML::Node n = root["timestep"]) scene.timestep = Double(n, path, "timestep");
  if (const YAML::Node n = root["seed"]) {
    const double s = Double(n, path, "seed");
    if (s < 0 || s != std::floor(s)) throw ConfigError(Where(path, n, "seed") + ": expected a whole number >= 0");
    scene.seed = static_cast<std::uint64_t>(s);
  }
  const YAML::Node arms = Required(root, "arms", path);
  if (!arms.IsSequence() || arms.size() == 0)
    throw ConfigError(Where(path, arms, "arms") + ": expected a non-empty list of arms");
  for (size_t i = 0; i < arms.size(); ++i) {
    const YAML::Node a = arms[i];
    const std::string ctx = "arms[" + std::to_string(i) + "].";
    sim::ArmSetup setup;
    setup.name = String(Required(a, "name", path, ctx), path, ctx + "name");
    const ArmFile file = LoadArmFile(yaml::Resolve(path, String(Required(a, "arm", path, ctx), path, ctx + "arm")));
    setup.urdf_path = file.urdf_path;
    setup.chain = file.chain;
    setup.include_file = String(Required(a, "include", path, ctx), path, ctx + "include");
    setup.arm_file = file.path;
    const RobotModel model = RobotModel::FromUrdfFile(file.urdf_path, file.chain);
    if (file.home.size() != model.dof())
      throw ConfigError(file.path + ": home: expected " + std::to_string(model.dof()) +
                        " values (one per controlled joint), found " + std::to_string(file.home.size()));
    setup.q_initial = file.home;
    setup.plant = LoadPlant(plant_path, setup.name, model.dof());
    scene.arms.push_back(std::move(setup));
  }
  try {
    scene.Validate();
  } catch (const ConfigError& e) {
    throw ConfigError(path + ": " + e.what());
  }
  return scene;
}

}  // namespace s4c::scenarios

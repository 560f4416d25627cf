#include "scenarios/config.h"

#include "scenarios/yaml_fields.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#ifndef S4C_MODELS_DIR
#define S4C_MODELS_DIR "models"
#endif

namespace s4c::scenarios {
namespace fs = std::filesystem;
using namespace yaml;
namespace {

YAML::Node LoadYaml(const std::string& path) {
  if (!fs::exists(path)) throw ConfigError(path + ": file not found");
  try {
    YAML::Node root = YAML::LoadFile(path);
    if (!root.IsMap()) throw ConfigError(path + ": expected a mapping at the top level");
    return root;
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
}

std::string Resolve(const std::string& base_file, const std::string& relative) {
  const fs::path p(relative);
  if (p.is_absolute()) return p.string();
  return (fs::path(base_file).parent_path() / p).lexically_normal().string();
}

}  // namespace

std::string RunPlotScript(const std::string& script, const std::vector<std::string>& args) {
  const std::string py = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  static const bool matplotlib = std::system((py + " -c 'import matplotlib' > /dev/null 2>&1").c_str()) == 0;
  if (!matplotlib) return py + " with matplotlib not found: plots skipped";
  std::string cmd = py + " '" + (fs::path(ModelsDir()).parent_path() / "scripts" / script).string() + "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  return std::system((cmd + " > /dev/null 2>&1").c_str()) == 0 ? "" : "plot script failed: " + cmd;
}

std::string ModelsDir() {
  if (const char* env = std::getenv("S4C_MODELS")) return env;
  return S4C_MODELS_DIR;
}

std::string ModelPath(const std::string& relative) {
  const fs::path p(relative);
  if (p.is_absolute() || fs::exists(p)) return p.string();
  const fs::path in_models = fs::path(ModelsDir()) / p;
  const fs::path in_checkout = fs::path(ModelsDir()).parent_path() / p;  // e.g. scenarios/*.yaml
  return (fs::exists(in_models) || !fs::exists(in_checkout) ? in_models : in_checkout).string();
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

ArmFile LoadArmFile(const std::string& path) {
  const YAML::Node root = LoadYaml(path);
  ArmFile arm;
  arm.path = path;
  arm.urdf_path = Resolve(path, String(Required(root, "urdf", path), path, "urdf"));
  arm.chain.base_link = String(Required(root, "base_link", path), path, "base_link");
  arm.chain.tip_link = String(Required(root, "tip_link", path), path, "tip_link");
  if (const YAML::Node c = root["controlled_joints"]) {
    if (!c.IsSequence()) throw ConfigError(Where(path, c, "controlled_joints") + ": expected a list of joint names");
    for (size_t i = 0; i < c.size(); ++i)
      arm.chain.controlled_joints.push_back(String(c[i], path, "controlled_joints"));
  }
  if (const YAML::Node l = root["locked_joints"]) {
    if (!l.IsMap()) throw ConfigError(Where(path, l, "locked_joints") + ": expected a mapping joint: position");
    for (const auto& kv : l)
      arm.chain.locked_joints[kv.first.as<std::string>()] =
          Double(kv.second, path, "locked_joints." + kv.first.as<std::string>());
  }
  try {
    arm.chain.Validate();
  } catch (const ConfigError& e) {
    throw ConfigError(path + ": " + e.what());
  }
  arm.home = Vector(Required(root, "home", path), path, "home", -1);
  if (const YAML::Node e = root["excitation"]) {
    const int n = static_cast<int>(arm.home.size());
    ExcitationLimits l;
    l.lower = Vector(Required(e, "lower", path, "excitation."), path, "excitation.lower", n);
    l.upper = Vector(Required(e, "upper", path, "excitation."), path, "excitation.upper", n);
    l.velocity = Vector(Required(e, "velocity", path, "excitation."), path, "excitation.velocity", n);
    l.acceleration = Vector(Required(e, "acceleration", path, "excitation."), path, "excitation.acceleration", n);
    try {
      l.Validate(n);
    } catch (const ConfigError& err) {
      throw ConfigError(Where(path, e, "excitation") + ": " + err.what());
    }
    arm.excitation = l;
  }
  return arm;
}

sim::ArmPlant LoadPlant(const std::string& path, const std::string& arm, int dof) {
  const YAML::Node root = LoadYaml(path);
  const YAML::Node p = Required(root, arm, path);
  if (!p.IsMap()) throw ConfigError(Where(path, p, arm) + ": expected a mapping of plant fields");
  sim::ArmPlant plant = sim::ArmPlant::Ideal(dof);
  const std::string ctx = arm + ".";
  struct Field {
    const char* name;
    JointVector* v;
  };
  for (const Field& f : {Field{"armature", &plant.armature}, Field{"viscous", &plant.viscous},
                         Field{"coulomb", &plant.coulomb}, Field{"stiction", &plant.stiction},
                         Field{"offset", &plant.offset},
                         Field{"encoder_resolution", &plant.encoder_resolution},
                         Field{"torque_resolution", &plant.torque_resolution},
                         Field{"torque_limit", &plant.torque_limit},
                         Field{"torque_noise", &plant.torque_noise},
                         Field{"hold_damping", &plant.hold_damping}}) {
    if (const YAML::Node n = p[f.name]) *f.v = Vector(n, path, ctx + f.name, dof);
  }
  if (!p["stiction"]) plant.stiction = plant.coulomb;
  if (const YAML::Node n = p["stribeck_velocity"]) plant.stribeck_velocity = Double(n, path, ctx + "stribeck_velocity");
  if (const YAML::Node n = p["velocity_cutoff"]) plant.velocity_cutoff = Double(n, path, ctx + "velocity_cutoff");
  for (const auto& kv : p) {
    static const char* known[] = {"armature", "viscous", "coulomb", "stiction", "offset",
                                  "encoder_resolution", "torque_resolution", "torque_limit",
                                  "torque_noise", "hold_damping", "stribeck_velocity",
                                  "velocity_cutoff"};
    const std::string key = kv.first.as<std::string>();
    bool ok = false;
    for (const char* k : known) ok = ok || key == k;
    if (!ok) throw ConfigError(Where(path, kv.first, ctx + key) + ": unknown plant field");
  }
  plant.Validate(dof, path + ": " + arm);
  return plant;
}

sim::SceneConfig LoadScene(const std::string& path) {
  const YAML::Node root = LoadYaml(path);
  sim::SceneConfig scene;
  scene.mjcf_path = Resolve(path, String(Required(root, "mjcf", path), path, "mjcf"));
  const std::string plant_path = Resolve(path, String(Required(root, "plant", path), path, "plant"));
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
    const ArmFile file = LoadArmFile(Resolve(path, String(Required(a, "arm", path, ctx), path, ctx + "arm")));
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

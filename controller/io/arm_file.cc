#include <s4c/controller/io/arm_file.h>

#include <s4c/controller/io/yaml_fields.h>

#include <yaml-cpp/yaml.h>

namespace s4c {
using namespace yaml;

ArmFile LoadArmFile(const std::string& path) {
  const YAML::Node root = LoadMap(path);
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

ArmPlant LoadPlant(const std::string& path, const std::string& arm, int dof) {
  const YAML::Node root = LoadMap(path);
  const YAML::Node p = Required(root, arm, path);
  if (!p.IsMap()) throw ConfigError(Where(path, p, arm) + ": expected a mapping of plant fields");
  ArmPlant plant = ArmPlant::Ideal(dof);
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

}  // namespace s4c

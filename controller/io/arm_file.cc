#include <s4c/controller/io/arm_file.h>

#include <s4c/controller/io/archive.h>
#include <s4c/controller/io/yaml_fields.h>

#include <yaml-cpp/yaml.h>

namespace s4c {

ArmFile LoadArmFile(const std::string& path) {
  yaml::Document doc = yaml::Document::Open(path);
  ArmFile arm;
  doc.Read(&arm);
  arm.path = path;
  arm.urdf_path = yaml::Resolve(path, arm.urdf_path);
  doc.Validate([&] {
    arm.chain.Validate();
    if (arm.excitation) arm.excitation->Validate(static_cast<int>(arm.home.size()));
  });
  return arm;
}

ArmPlant LoadPlant(const std::string& path, const std::string& arm, int dof) {
  const YAML::Node root = yaml::LoadMap(path);
  YAML::Node block;
  for (auto it = root.begin(); it != root.end(); ++it)
    if (it->first.Scalar() == arm) block = it->second;
  if (!block) throw ConfigError(yaml::Where{path, yaml::detail::Line(root), arm}.Text() + ": missing");
  if (!block.IsMap())
    throw ConfigError(yaml::Where{path, yaml::detail::Line(block), arm}.Text() + ": expected a mapping of plant fields");
  yaml::Document doc(block, path, arm);
  ArmPlant plant = ArmPlant::Ideal(dof);
  doc.Read(&plant);
  if (!static_cast<const YAML::Node&>(block)["stiction"]) plant.stiction = plant.coulomb;  // no hump unless stated
  doc.Validate([&] { plant.Validate(dof, "plant " + arm); });
  return plant;
}

}  // namespace s4c

#include <s4c/controller/io/arm_file.h>

#include <s4c/controller/io/archive.h>
#include <s4c/controller/io/yaml_fields.h>
#include <s4c/controller/model/chain_names.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <memory>
#include <vector>

namespace s4c {

ArmFile LoadArmFile(const std::string& path) {
  yaml::Document doc = yaml::Document::Open(path);
  ArmFile arm;
  doc.Read(&arm);
  arm.path = path;
  arm.urdf_path = yaml::Resolve(path, arm.urdf_path);
  // The chain's names and the home pose are checked against the URDF here, not only when a
  // model is built from it, so that a misspelled joint or a home past a limit is reported at the
  // arm file's line that holds it. The URDF's own errors name the URDF.
  const std::shared_ptr<urdf::ModelInterface> urdf = ParseUrdfFile(arm.urdf_path);
  doc.Validate([&] {
    arm.chain.Validate();
    CheckChainNames(*urdf, arm.chain, arm.urdf_path);
  });
  const RobotModel model = RobotModel::FromUrdf(*urdf, arm.chain, arm.urdf_path);
  doc.Validate([&] {
    const int dof = model.dof();
    if (arm.home.size() != dof) {
      std::string names;
      for (const JointInfo& j : model.joints()) names += (names.empty() ? "" : ", ") + j.name;
      throw FieldError(&arm.home, "home", "expected " + std::to_string(dof) + " values (one per controlled joint: " +
                                              names + "), found " + std::to_string(arm.home.size()));
    }
    for (int i = 0; i < dof; ++i) {
      const JointInfo& j = model.joints()[static_cast<std::size_t>(i)];
      if (!j.continuous && (arm.home(i) < j.lower || arm.home(i) > j.upper))
        throw FieldError(&arm.home, "home",
                         "expected a position within " + j.name + "'s limits [" + FormatNumber(j.lower) + ", " +
                             FormatNumber(j.upper) + "]" + (j.type == JointType::kPrismatic ? " m" : " rad") +
                             ", found " + FormatNumber(arm.home(i)),
                         i);
    }
    if (arm.excitation) arm.excitation->Validate(dof);
  });
  return arm;
}

ArmPlant LoadPlant(const std::string& path, const std::string& arm, int dof) {
  const YAML::Node root = yaml::LoadMap(path);
  // A plant file holds one block per arm of a teleoperation world, which always names its two
  // arms leader and follower (scenarios/bilateral.h). Any other top-level key is a typo that
  // would otherwise leave that arm with the ideal plant, or a block nothing reads.
  const std::vector<std::string> arms{"leader", "follower"};
  YAML::Node block;
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (std::find(arms.begin(), arms.end(), key) == arms.end()) {
      const std::string guess = yaml::NearMiss(key, arms);
      throw ConfigError(yaml::Where{path, yaml::detail::Line(it->first), key}.Text() +
                        ": unknown key; allowed: leader, follower" + (guess.empty() ? "" : "; did you mean " + guess + "?"));
    }
    if (key == arm) block = it->second;
  }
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

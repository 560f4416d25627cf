#include <s4c/controller/io/parameter_file.h>

#include <s4c/controller/io/yaml_fields.h>

#include <yaml-cpp/yaml.h>

namespace s4c {

DynamicParameters ParameterFile::Parameters(const Regressor& regressor, Estimate estimate) const {
  if (estimate == Estimate::kFeasible) {
    if (feasible_pi.size() == 0) throw ConfigError(path + ": feasible: no feasible estimate in this file");
    return regressor.FromStandard(feasible_pi);
  }
  Eigen::VectorXd pi = Eigen::VectorXd::Zero(regressor.cols());
  for (size_t j = 0; j < independent.size(); ++j) pi(independent[j]) = pi_b(static_cast<Eigen::Index>(j));
  return regressor.FromStandard(pi);
}

ParameterFile LoadParameterFile(const std::string& path, const RobotModel& model) {
  const YAML::Node root = yaml::LoadFile(path, "parameter file");
  auto need = [&](const char* key) { return yaml::Required(root, key, path); };
  ParameterFile p;
  p.path = path;
  try {
    p.robot = need("robot").as<std::string>();
    p.arm = need("arm").as<std::string>();
    p.fingerprint = need("kinematic_fingerprint").as<std::string>();
    p.options = ParseRegressorOptions(need("terms").as<std::string>());
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": " + e.msg);
  }
  if (p.robot != model.name())
    throw ConfigError(path + ": robot: the file is for '" + p.robot + "', the model is '" + model.name() + "' (" +
                      model.source() + ")");
  if (p.fingerprint != model.KinematicFingerprint())
    throw ConfigError(path + ": kinematic_fingerprint: " + p.fingerprint + " does not match the model's " +
                      model.KinematicFingerprint() + " (" + model.source() +
                      "): its joints or frames differ; identify again");
  Regressor regressor(model, p.options);
  p.standard_names = regressor.names();
  const YAML::Node base = need("base_parameters");
  if (!base.IsSequence()) throw ConfigError(path + ": base_parameters: expected a list");
  p.pi_b.resize(base.size());
  p.std_dev.resize(base.size());
  for (size_t j = 0; j < base.size(); ++j) {
    const std::string where = path + ": base_parameters[" + std::to_string(j) + "]";
    if (!base[j]["name"] || !base[j]["value"]) throw ConfigError(where + ": needs name and value");
    const std::string name = base[j]["name"].as<std::string>();
    p.base_names.push_back(name);
    const std::string lead = name.substr(0, name.find(' '));
    int index = -1;
    for (size_t k = 0; k < p.standard_names.size(); ++k)
      if (p.standard_names[k] == lead) index = static_cast<int>(k);
    if (index < 0) throw ConfigError(where + ": name: '" + lead + "' is not a parameter of this model");
    p.independent.push_back(index);
    p.pi_b(static_cast<Eigen::Index>(j)) = base[j]["value"].as<double>();
    p.std_dev(static_cast<Eigen::Index>(j)) = base[j]["std"] ? base[j]["std"].as<double>() : 0.0;
  }
  // The file's base definitions must be this model's.
  const BaseParameters expected = ComputeBaseParameters(regressor);
  if (expected.count() != static_cast<int>(base.size()))
    throw ConfigError(path + ": base_parameters: " + std::to_string(base.size()) + " entries, the model has " +
                      std::to_string(expected.count()) + " with terms " + p.options.ToString());
  if (const YAML::Node f = root["feasible"]) {
    const auto v = f.as<std::vector<double>>();
    if (static_cast<int>(v.size()) != regressor.cols())
      throw ConfigError(path + ": feasible: " + std::to_string(v.size()) + " values, expected " +
                        std::to_string(regressor.cols()));
    p.feasible_pi = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  }
  for (const auto& j : model.joints()) p.joints.push_back(j.name);
  return p;
}

}  // namespace s4c

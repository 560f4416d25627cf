#include <s4c/controller/io/parameter_file.h>

#include <s4c/controller/io/archive.h>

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
  yaml::Document doc = yaml::Document::Open(path, "parameter file");
  ParameterFile p;
  doc.Read(&p);
  p.path = path;
  doc.Validate([&] {
    try {
      p.options = ParseRegressorOptions(p.terms);
    } catch (const ConfigError& e) {
      throw FieldError(&p.terms, "terms", e.what());
    }
  });
  if (p.robot != model.name())
    throw ConfigError(path + ": robot: the file is for '" + p.robot + "', the model is '" + model.name() + "' (" +
                      model.source() + ")");
  if (p.fingerprint != model.KinematicFingerprint())
    throw ConfigError(path + ": kinematic_fingerprint: " + p.fingerprint + " does not match the model's " +
                      model.KinematicFingerprint() + " (" + model.source() +
                      "): its joints or frames differ; identify again");
  Regressor regressor(model, p.options);
  p.standard_names = regressor.names();
  const auto n = static_cast<Eigen::Index>(p.entries.size());
  p.pi_b.resize(n);
  p.std_dev.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const BaseParameterEntry& e = p.entries[static_cast<size_t>(j)];
    p.base_names.push_back(e.name);
    const std::string lead = e.name.substr(0, e.name.find(' '));
    int index = -1;
    for (size_t k = 0; k < p.standard_names.size(); ++k)
      if (p.standard_names[k] == lead) index = static_cast<int>(k);
    if (index < 0)
      doc.Validate([&] { throw FieldError(&e.name, "name", "'" + lead + "' is not a parameter of this model"); });
    p.independent.push_back(index);
    p.pi_b(j) = e.value;
    p.std_dev(j) = e.std;
  }
  // The file's base definitions must be this model's.
  const BaseParameters expected = ComputeBaseParameters(regressor);
  doc.Validate([&] {
    if (expected.count() != static_cast<int>(n))
      throw FieldError(&p.entries, "base_parameters",
                       std::to_string(n) + " entries, the model has " + std::to_string(expected.count()) +
                           " with terms " + p.options.ToString());
    if (p.feasible_pi.size() != 0 && p.feasible_pi.size() != regressor.cols())
      throw FieldError(&p.feasible_pi, "feasible",
                       std::to_string(p.feasible_pi.size()) + " values, expected " + std::to_string(regressor.cols()));
  });
  for (const auto& j : model.joints()) p.joints.push_back(j.name);
  return p;
}

}  // namespace s4c

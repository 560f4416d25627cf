#include "scenarios/parameter_file.h"

#include "scenarios/yaml_fields.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>

namespace s4c::scenarios {
namespace fs = std::filesystem;

DynamicParameters ParameterFile::Parameters(const Regressor& regressor, Estimate estimate) const {
  if (estimate == Estimate::kFeasible) {
    if (feasible_pi.size() == 0) throw ConfigError(path + ": feasible: no feasible estimate in this file");
    return regressor.FromStandard(feasible_pi);
  }
  Eigen::VectorXd pi = Eigen::VectorXd::Zero(regressor.cols());
  for (size_t j = 0; j < independent.size(); ++j) pi(independent[j]) = pi_b(static_cast<Eigen::Index>(j));
  return regressor.FromStandard(pi);
}

namespace {

std::vector<double> ToStd(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
std::vector<double> ToStd(const JointVector& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

}  // namespace

void WriteParameterFile(const std::string& path, const IdentificationResult& r) {
  // Relative to the file, so that a checkout can move.
  const fs::path dir = fs::absolute(fs::path(path)).parent_path();
  YAML::Emitter out;
  out.SetDoublePrecision(12);
  out << YAML::Comment("Identified inverse-dynamics parameters, written by `s4c identify`. Do not edit by hand.");
  out << YAML::BeginMap;
  out << YAML::Key << "robot" << YAML::Value << r.robot;
  out << YAML::Key << "arm" << YAML::Value << r.arm;
  out << YAML::Key << "urdf" << YAML::Value << fs::relative(fs::absolute(r.urdf), dir).string();
  out << YAML::Key << "kinematic_fingerprint" << YAML::Value << r.fingerprint;
  out << YAML::Key << "terms" << YAML::Value << r.regressor_options.ToString();
  out << YAML::Key << "parameter_frame" << YAML::Value
      << "body k: z = joint k axis, origin on the axis (RobotModel body frame); inertia about that origin";
  out << YAML::Key << "data" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "scene" << YAML::Value << r.config.scene;
  out << YAML::Key << "plant" << YAML::Value << (r.config.ideal_plant ? "ideal (rigid body + viscous)" : "full");
  out << YAML::Key << "excitation_seconds" << YAML::Value << r.config.duration;
  out << YAML::Key << "harmonics" << YAML::Value << r.config.excitation.harmonics;
  out << YAML::Key << "w_f" << YAML::Value << r.config.excitation.w_f;
  out << YAML::Key << "condition_number" << YAML::Value << r.excitation.condition_number;
  out << YAML::Key << "samples_after_trim" << YAML::Value << r.excitation_samples;
  out << YAML::Key << "source" << YAML::Value << r.config.processing.source;
  out << YAML::Key << "filter" << YAML::Value
      << ("butterworth order " + std::to_string(r.config.processing.filter_order) + ", " +
          std::to_string(r.config.processing.cutoff_hz) + " Hz, zero phase");
  out << YAML::Key << "trim_seconds" << YAML::Value << YAML::Flow
      << std::vector<double>{r.config.processing.trim_start, r.config.processing.trim_end};
  out << YAML::Key << "seed" << YAML::Value << r.config.seed;
  out << YAML::EndMap;
  out << YAML::Key << "base_parameters" << YAML::Value << YAML::BeginSeq;
  for (int j = 0; j < r.base.count(); ++j) {
    out << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "name" << YAML::Value << r.base.names[j];
    out << YAML::Key << "value" << YAML::Value << r.ols.pi_b(j);
    out << YAML::Key << "std" << YAML::Value << r.ols.std_dev(j);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  if (r.has_feasible) {
    out << YAML::Key << "feasible" << YAML::Value << YAML::Flow << ToStd(r.feasible.pi);
  }
  out << YAML::Key << "validation_nrmse_percent" << YAML::Value << YAML::BeginSeq;
  for (const auto& v : r.validation) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "ols" << YAML::Value << YAML::Flow << ToStd(v.nrmse_ols)
        << YAML::Key << "feasible" << YAML::Value << YAML::Flow << ToStd(v.nrmse_feasible) << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::EndMap;
  fs::create_directories(dir);
  std::ofstream f(path);
  if (!f) throw Error(path + ": cannot write the parameter file");
  f << out.c_str() << "\n";
  if (!f) throw Error(path + ": write error");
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

}  // namespace s4c::scenarios

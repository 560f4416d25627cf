#include <s4c/scenarios/parameter_file.h>

#include <s4c/controller/io/atomic_file.h>
#include <s4c/controller/io/yaml_fields.h>

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>

namespace s4c::scenarios {
namespace fs = std::filesystem;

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
  WriteFileAtomically(path, std::string(out.c_str()) + "\n");
}

}  // namespace s4c::scenarios

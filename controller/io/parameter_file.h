#pragma once
// The identified-parameter file (models/ident/<arm>.yaml): base-parameter definitions, values
// and standard deviations, the physically feasible full parameters, where the data came from and
// the validation figures. Controllers load it into DynamicParameters; loading checks that it
// belongs to the model (robot name, joints, kinematic fingerprint). Needs no simulator.

#include <s4c/controller/ident/base_parameters.h>

#include <string>
#include <vector>

namespace s4c {

/// Which estimate a controller should use.
enum class Estimate { kOls, kFeasible };

struct ParameterFile {
  std::string path;
  std::string robot, arm, fingerprint;
  std::vector<std::string> joints;
  RegressorOptions options;
  std::vector<std::string> standard_names;  ///< of the regressor's parameters
  std::vector<std::string> base_names;      ///< definitions as combinations of standard ones
  std::vector<int> independent;             ///< standard index of each base parameter's leading column
  Eigen::VectorXd pi_b, std_dev;            ///< OLS
  Eigen::VectorXd feasible_pi;              ///< full standard parameters (empty if none)

  /// The parameters as the dynamics functions take them. kOls: the equivalent standard vector
  /// of pi_b (same torques as the OLS fit); kFeasible: the feasible full parameters.
  DynamicParameters Parameters(const Regressor& regressor, Estimate estimate) const;
};

/// Reads a parameter file for `model`. Throws ConfigError naming the file and the field if a
/// field is missing, or if the file belongs to another robot (name, joints or kinematic
/// fingerprint differ).
ParameterFile LoadParameterFile(const std::string& path, const RobotModel& model);

}  // namespace s4c

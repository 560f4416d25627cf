#pragma once
// The identified-parameter file (models/ident/<arm>.yaml): base-parameter definitions, values
// and standard deviations, the physically feasible full parameters, where the data came from and
// the validation figures. Controllers load it into DynamicParameters; loading checks that it
// belongs to the model (robot name, joints, kinematic fingerprint). Needs no simulator.

#include <s4c/controller/ident/base_parameters.h>
#include <s4c/controller/serialize.h>

#include <string>
#include <vector>

namespace s4c {

/// Which estimate a controller should use.
enum class Estimate { kOls, kFeasible };

/// One entry of a parameter file's base_parameters.
struct BaseParameterEntry {
  std::string name;  ///< definition, e.g. "l3x + 0.045 m4"; its first term is the leading column
  double value = 0;  ///< OLS estimate
  double std = 0;    ///< its standard deviation
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name, kRequired);
    a->Visit("value", &value, kRequired);
    a->Visit("std", &std);
  }
};

struct ParameterFile {
  std::string path;
  std::string robot, arm, fingerprint;
  std::vector<std::string> joints;
  std::string terms;                        ///< the regressor's terms as written, e.g. "viscous,coulomb"
  RegressorOptions options;                 ///< parsed from `terms`
  std::vector<BaseParameterEntry> entries;  ///< base_parameters as written
  std::vector<std::string> standard_names;  ///< of the regressor's parameters
  std::vector<std::string> base_names;      ///< definitions as combinations of standard ones
  std::vector<int> independent;             ///< standard index of each base parameter's leading column
  Eigen::VectorXd pi_b, std_dev;            ///< OLS
  Eigen::VectorXd feasible_pi;              ///< full standard parameters (empty if none)
  /// The OLS values that are not physical ("Fv4 = -0.18 on line 36, expected >= 0"; base
  /// parameters that are one standard parameter alone), "" if none: Parameters(kOls) refuses.
  std::string ols_nonphysical;

  /// The file's top-level keys. What `s4c identify` writes for people (the URDF it used, the
  /// parameter frame, the data's provenance, the validation figures) is allowed and not read.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("robot", &robot, kRequired);                      // the URDF's robot name
    a->Visit("arm", &arm, kRequired);
    a->Skip("urdf");
    a->Visit("kinematic_fingerprint", &fingerprint, kRequired);  // RobotModel::KinematicFingerprint
    a->Visit("terms", &terms, kRequired);                      // viscous[,coulomb][,offset][,armature]
    a->Skip("parameter_frame");
    a->Skip("data");
    a->Visit("base_parameters", &entries, kRequired);
    a->Visit("feasible", &feasible_pi);                        // full standard parameters
    a->Skip("validation_nrmse_percent");
  }

  /// The parameters as the dynamics functions take them. kOls: the equivalent standard vector
  /// of pi_b (same torques as the OLS fit), refused (ConfigError) if ols_nonphysical is set;
  /// kFeasible: the feasible full parameters.
  DynamicParameters Parameters(const Regressor& regressor, Estimate estimate) const;
};

/// Reads a parameter file for `model`. Throws ConfigError "<file>:<line>: <field>: expected ...,
/// found ..." if a field is missing, of the wrong type or not finite; if the file belongs to
/// another robot (robot name or kinematic fingerprint differ) or another regressor (base
/// definitions differ); if a standard deviation is negative; or if the feasible estimate is not
/// physical: a mass <= 0, a pseudo-inertia that is not positive semidefinite (tolerance 1e-9 of
/// its largest eigenvalue), a friction coefficient or rotor inertia < 0.
ParameterFile LoadParameterFile(const std::string& path, const RobotModel& model);

}  // namespace s4c

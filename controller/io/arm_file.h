#pragma once
// The arm file (models/wam/*.yaml: URDF, chain, home pose, excitation limits) and the plant
// file (models/scenes/*_plant.yaml: what the simulated drives add to the rigid body). Configure
// time only; every error names the file, the line, the field, and the expected versus found value.

#include <s4c/controller/ident/fourier_trajectory.h>
#include <s4c/controller/model/robot_model.h>
#include <s4c/controller/plant.h>
#include <s4c/controller/serialize.h>

#include <optional>
#include <string>

namespace s4c {

/// An arm file (models/wam/leader.yaml): which URDF, which chain, where home is.
struct ArmFile {
  std::string path;       ///< the arm file itself
  std::string urdf_path;  ///< resolved relative to the arm file
  ChainSpec chain;
  JointVector home;       ///< [rad], one per controlled joint
  /// Where identification trajectories may go (optional section `excitation`).
  std::optional<ExcitationLimits> excitation;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("urdf", &urdf_path, kRequired);              // relative to the arm file
    a->Visit("base_link", &chain.base_link, kRequired);   // the model's fixed frame
    a->Visit("tip_link", &chain.tip_link, kRequired);     // end of the serial chain
    a->Visit("controlled_joints", &chain.controlled_joints);  // base to tip; default: all movable
    a->Visit("locked_joints", &chain.locked_joints);      // name: position [rad or m]
    a->Visit("home", &home, kRequired);                   // [rad]
    a->Visit("excitation", &excitation);                  // identification bounds
  }
};

/// Reads an arm file. Throws ConfigError.
ArmFile LoadArmFile(const std::string& path);
/// Reads the plant of `arm` from a plant file; `dof` is the arm's number of controlled joints.
ArmPlant LoadPlant(const std::string& path, const std::string& arm, int dof);
}  // namespace s4c

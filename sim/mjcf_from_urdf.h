#pragma once
// Generates the MJCF of one arm from its URDF, so the MuJoCo scene never carries a second
// hand-typed copy of the rigid-body numbers: one MJCF body per URDF link with the URDF's
// inertial (written with full precision), hinge/slide joints for the controlled joints only
// (every other joint welded at its locked position, as the real arm holds its locked wrist),
// and the plant's armature and dry friction on those joints.
//
// The result is an MJCF fragment `<mujoco><body .../></mujoco>` meant for an
// `<include file="..."/>` inside a mount body of the scene. Names are prefixed (`leader/`).
// Geoms: URDF visuals become group-1 geoms that do not collide; URDF collisions become group-3
// geoms (hidden by default) with contype 2, conaffinity 1, so an arm collides with the
// environment (contype 1, conaffinity 2) but not with itself or the other arm.

#include "controller/model/robot_model.h"
#include "sim/plant.h"

#include <string>
#include <vector>

namespace urdf {
class ModelInterface;
}

namespace s4c::sim {

struct ArmMjcf {
  std::string xml;                    ///< the fragment
  std::vector<std::string> warnings;  ///< e.g. mesh geometry that was skipped
};

/// Builds the fragment for `urdf`, whose controlled and locked joints are those of `model`
/// (built from the same URDF), with names prefixed by `prefix` (e.g. "leader/").
/// Throws ModelError if the plant does not match the model.
ArmMjcf ArmMjcfFromUrdf(const urdf::ModelInterface& urdf, const RobotModel& model,
                        const ArmPlant& plant, const std::string& prefix);

}  // namespace s4c::sim

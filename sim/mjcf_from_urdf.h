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

#include <s4c/controller/model/robot_model.h>
#include <s4c/controller/plant.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace urdf {
class ModelInterface;
}

namespace s4c::sim {

/// A rigid mass mounted on a link (the calibrated weights of the hard-contact experiment):
/// a solid box of `mass` centred at `pos` in the link's frame. Part of the plant only.
struct Payload {
  std::string name;
  std::string link;
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();  ///< [m], link frame
  double mass = 0.0;                              ///< [kg]
  Eigen::Vector3d half_size{0.03, 0.03, 0.03};    ///< [m]
};

struct ArmMjcf {
  std::string xml;                    ///< the fragment
  std::vector<std::string> warnings;  ///< e.g. mesh geometry that was skipped
};

/// Builds the fragment for `urdf`, whose controlled and locked joints are those of `model`
/// (built from the same URDF), with names prefixed by `prefix` (e.g. "leader/").
/// Throws ModelError if the plant does not match the model.
ArmMjcf ArmMjcfFromUrdf(const urdf::ModelInterface& urdf, const RobotModel& model,
                        const ArmPlant& plant, const std::string& prefix,
                        const std::vector<Payload>& payloads = {});

/// A complete MJCF model holding one arm's fragment: compiler and option settings as the scenes
/// use them (radians, explicit inertias, Euler at 0.5 ms), a floor, a light, and the arm fixed at
/// the world origin. MuJoCo loads it as it is (`s4c model mjcf` prints it).
std::string StandaloneMjcf(const ArmMjcf& arm, const std::string& model_name);

}  // namespace s4c::sim

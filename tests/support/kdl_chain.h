#pragma once
// Test support: an independent URDF -> KDL::Chain conversion (urdfdom + orocos-kdl only, no s4c
// code), used to cross-check s4c's own URDF loader and rigid-body dynamics against KDL's solvers
// (ChainIdSolver_RNE, ChainDynParam, ChainFkSolverPos_recursive, ...).
//
// Conventions, as kdl_parser's:
//  * One KDL::Segment per URDF joint on the path base_link -> tip_link, named after the joint's
//    child link; the segment's KDL::Joint carries the URDF joint's name.
//  * Segment tip frame = the joint's origin (parent link frame -> joint frame at q = 0).
//    revolute/continuous -> KDL::Joint::RotAxis and prismatic -> KDL::Joint::TransAxis, with the
//    joint's origin point and axis expressed in the parent link frame, so that the segment pose
//    at q is origin * Rot(axis, q) (resp. origin * Trans(axis * q)); fixed -> KDL::Joint::None.
//  * Segment inertia = the child link's <inertial>: mass, COM at the inertial origin, and the
//    URDF inertia (about the COM, in the inertial frame) rotated into the link frame. A link
//    without <inertial> gets zero inertia. The base link's own inertia is not in the chain.
//  * Joint limits, damping, friction and <mimic> are ignored.
//
// Limitation: a KDL::Chain is a single path. Links on other branches of the URDF tree (hanging
// off a chain link but not between base and tip) are absent, so KDL's dynamics solvers do not
// include their mass; compare against a model with the same branches removed (or none).

#include <kdl/chain.hpp>
#include <urdf_model/model.h>

#include <map>
#include <string>

namespace s4c::testing {

/// Builds the KDL chain from `base_link` (the chain's base frame) to `tip_link` (the last
/// segment's tip frame) of `model`. Lengths in metres, masses in kg, inertias in kg m^2, angles
/// in radians. Each entry of `locked` (URDF joint name -> position, rad or m) turns that
/// revolute/continuous/prismatic joint into a fixed segment whose frame includes the rotation
/// (translation) by that position along the joint axis; names of model joints not on the chain
/// are ignored. Throws std::runtime_error if a link or a locked joint name is not in the model,
/// if base_link is not an ancestor of (or equal to) tip_link, if the path holds a floating or
/// planar joint, or if a locked joint is not revolute/continuous/prismatic. Not real-time safe.
KDL::Chain KdlChainFromUrdf(const urdf::ModelInterface& model, const std::string& base_link,
                            const std::string& tip_link,
                            const std::map<std::string, double>& locked = {});

}  // namespace s4c::testing

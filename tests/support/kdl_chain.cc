#include "tests/support/kdl_chain.h"

#include <kdl/frames.hpp>
#include <kdl/joint.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/rotationalinertia.hpp>
#include <kdl/segment.hpp>

#include <stdexcept>
#include <vector>

namespace s4c::testing {
namespace {

KDL::Vector ToKdl(const urdf::Vector3& v) { return KDL::Vector(v.x, v.y, v.z); }

KDL::Frame ToKdl(const urdf::Pose& p) {
  return KDL::Frame(
      KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
      ToKdl(p.position));
}

// The link's inertia in the link frame, with the reference point at the link frame origin (what
// KDL::Segment expects: inertia expressed in the segment's tip frame).
KDL::RigidBodyInertia ToKdl(const urdf::Inertial* inertial) {
  if (inertial == nullptr) return KDL::RigidBodyInertia::Zero();
  const KDL::Frame origin = ToKdl(inertial->origin);
  // URDF: inertia tensor about the COM, in the inertial frame. KDL's RotationalInertia takes
  // (Ixx, Iyy, Izz, Ixy, Ixz, Iyz) as tensor entries (same sign convention as URDF).
  const KDL::RotationalInertia in_inertial_frame(inertial->ixx, inertial->iyy, inertial->izz,
                                                 inertial->ixy, inertial->ixz, inertial->iyz);
  // Rotate into the link frame, still about the COM: R * I * R^T. A massless RigidBodyInertia
  // with zero COM offset is just its rotational inertia, and Rotation * RigidBodyInertia
  // re-expresses it in the rotated frame.
  const KDL::RotationalInertia in_link_frame =
      (origin.M * KDL::RigidBodyInertia(0.0, KDL::Vector::Zero(), in_inertial_frame))
          .getRotationalInertia();
  // This constructor takes the inertia about the COM and shifts it to the reference point
  // (the link frame origin) with the parallel-axis theorem.
  return KDL::RigidBodyInertia(inertial->mass, origin.p, in_link_frame);
}

KDL::Segment SegmentFor(const urdf::Joint& joint, const urdf::Link& child,
                        const std::map<std::string, double>& locked) {
  const KDL::Frame origin = ToKdl(joint.parent_to_joint_origin_transform);
  const KDL::Vector axis = ToKdl(joint.axis);
  const KDL::RigidBodyInertia inertia = ToKdl(child.inertial.get());
  const auto lock = locked.find(joint.name);

  switch (joint.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      if (lock != locked.end()) {
        return KDL::Segment(child.name, KDL::Joint(joint.name, KDL::Joint::None),
                            origin * KDL::Frame(KDL::Rotation::Rot(axis, lock->second)), inertia);
      }
      return KDL::Segment(child.name,
                          KDL::Joint(joint.name, origin.p, origin.M * axis, KDL::Joint::RotAxis),
                          origin, inertia);
    case urdf::Joint::PRISMATIC:
      if (lock != locked.end()) {
        const KDL::Vector unit = axis / axis.Norm();
        return KDL::Segment(child.name, KDL::Joint(joint.name, KDL::Joint::None),
                            origin * KDL::Frame(unit * lock->second), inertia);
      }
      return KDL::Segment(
          child.name, KDL::Joint(joint.name, origin.p, origin.M * axis, KDL::Joint::TransAxis),
          origin, inertia);
    case urdf::Joint::FIXED:
      if (lock != locked.end()) {
        throw std::runtime_error("KdlChainFromUrdf: locked joint '" + joint.name +
                                 "' is fixed; only revolute, continuous or prismatic joints can "
                                 "be locked");
      }
      return KDL::Segment(child.name, KDL::Joint(joint.name, KDL::Joint::None), origin, inertia);
    default:
      throw std::runtime_error("KdlChainFromUrdf: joint '" + joint.name + "' (into link '" +
                               child.name +
                               "') is floating, planar or of unknown type; KDL chains here "
                               "support revolute, continuous, prismatic and fixed joints");
  }
}

}  // namespace

KDL::Chain KdlChainFromUrdf(const urdf::ModelInterface& model, const std::string& base_link,
                            const std::string& tip_link,
                            const std::map<std::string, double>& locked) {
  if (!model.getLink(base_link)) {
    throw std::runtime_error("KdlChainFromUrdf: base link '" + base_link +
                             "' is not in model '" + model.getName() + "'");
  }
  if (!model.getLink(tip_link)) {
    throw std::runtime_error("KdlChainFromUrdf: tip link '" + tip_link + "' is not in model '" +
                             model.getName() + "'");
  }
  for (const auto& entry : locked) {
    if (!model.getJoint(entry.first)) {
      throw std::runtime_error("KdlChainFromUrdf: locked joint '" + entry.first +
                               "' is not in model '" + model.getName() + "'");
    }
  }

  // Walk from the tip up to the base through parent joints, collecting segments tip-first.
  std::vector<KDL::Segment> segments;
  std::string link_name = tip_link;
  while (link_name != base_link) {
    const urdf::LinkConstSharedPtr link = model.getLink(link_name);
    if (!link || !link->parent_joint) {
      throw std::runtime_error("KdlChainFromUrdf: link '" + base_link +
                               "' is not an ancestor of link '" + tip_link + "' in model '" +
                               model.getName() + "' (reached the root '" + link_name + "')");
    }
    segments.push_back(SegmentFor(*link->parent_joint, *link, locked));
    link_name = link->parent_joint->parent_link_name;
  }

  KDL::Chain chain;
  for (auto it = segments.rbegin(); it != segments.rend(); ++it) chain.addSegment(*it);
  return chain;
}

}  // namespace s4c::testing

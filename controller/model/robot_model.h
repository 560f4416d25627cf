#pragma once
// RobotModel: the immutable rigid-body model of one arm, loaded from URDF with urdfdom.
//
// A model is a serial chain from a base link to a tip link. Some joints on that path are
// controlled (they become the model's degrees of freedom, in base-to-tip order); every other
// joint in the subtree below the base (fixed joints, locked joints on the path, joints on side
// branches) is frozen at a given position and its links are merged into the rigid body of the
// nearest controlled joint above them. So a 7-DOF WAM with J5-J7 locked is a 4-body model
// whose last body carries the whole wrist.
//
// Everything is expressed in the base-link frame ("W" in names below). Units SI.
// Building a model allocates and may throw ModelError; the real-time functions in
// controller/model/dynamics.h use it read-only.

#include <s4c/controller/common.h>

#include <Eigen/Geometry>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace urdf {
class ModelInterface;
}

namespace s4c {

/// Which part of a URDF tree becomes the model, and which joints move.
struct ChainSpec {
  std::string base_link;  ///< the model's fixed frame W
  std::string tip_link;   ///< end of the serial chain
  /// Controlled joints in base-to-tip order; empty means every movable joint on the path that
  /// locked_joints does not list.
  std::vector<std::string> controlled_joints;
  /// Positions [rad or m] of joints that do not move. A movable joint in the subtree that is
  /// neither controlled nor listed here is frozen at 0.
  std::map<std::string, double> locked_joints;
  /// Gravity in the base-link frame [m/s^2].
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};

  /// Throws ConfigError on an empty link name, a joint both controlled and locked, or a
  /// non-finite value.
  void Validate() const;
};

enum class JointType { kRevolute, kPrismatic };

/// A controlled joint, as read from the URDF.
struct JointInfo {
  std::string name;
  JointType type = JointType::kRevolute;
  bool continuous = false;
  double lower = 0.0, upper = 0.0;   ///< position limits [rad or m]; +-inf when continuous
  double velocity_limit = 0.0;       ///< [rad/s or m/s]; 0 when the URDF gives none
  double effort_limit = 0.0;         ///< [N m or N]; 0 when the URDF gives none
  double viscous_friction = 0.0;     ///< nominal viscous friction [N m s/rad], URDF <dynamics damping>
  std::string parent_link, child_link;
};

/// A joint frozen at a position and merged into a rigid body.
struct LockedJointInfo {
  std::string name;
  std::string type;     ///< "revolute", "continuous", "prismatic" or "fixed"
  double position = 0;  ///< where it is frozen [rad or m]
  bool on_path = false; ///< on the base-tip path (false: on a side branch)
};

/// A URDF link included in the model, and where it sits on its body.
struct LinkInfo {
  std::string name;
  int body = -1;                                    ///< moving body index, -1 = fixed to the base
  Eigen::Isometry3d X_BL = Eigen::Isometry3d::Identity();  ///< pose of the link frame in the body frame
  double mass = 0.0;                                ///< the link's own mass [kg] (0: no <inertial>)
};

/// Inertia of a rigid body about its own frame origin, in its own frame: mass m [kg], first
/// moment h = m c [kg m], rotational inertia about the origin I_O [kg m^2].
struct BodyInertia {
  double mass = 0.0;
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I_O = Eigen::Matrix3d::Zero();

  /// Centre of mass in the body frame [m]; zero for a massless body.
  Eigen::Vector3d com() const;
  /// Adds `other`, given in a frame whose pose in this body's frame is X_BO.
  void Add(const BodyInertia& other, const Eigen::Isometry3d& X_BO);
};

/// One moving body: its joint placement in the parent body and its merged inertia. Body frames
/// are chosen so that every joint moves along or about the body's own z axis.
struct Body {
  JointType type = JointType::kRevolute;
  Eigen::Matrix3d R_PJ = Eigen::Matrix3d::Identity();  ///< joint frame orientation in the parent body
  Eigen::Vector3d p_PJ = Eigen::Vector3d::Zero();      ///< joint frame origin in the parent body [m]
  BodyInertia inertia;                                 ///< merged links, in this body's frame
};

class RobotModel {
 public:
  /// Loads `path` and builds the chain of `spec`. Throws ModelError naming the file, the
  /// element and what was expected (malformed XML, missing link or joint, non-positive mass,
  /// inertia not positive definite or violating the triangle inequality, NaN, no path).
  static RobotModel FromUrdfFile(const std::string& path, const ChainSpec& spec);
  /// As FromUrdfFile, from XML text; `source` names it in error messages.
  static RobotModel FromUrdfString(const std::string& xml, const ChainSpec& spec,
                                   const std::string& source = "<urdf string>");
  /// As FromUrdfFile, from an already parsed urdfdom model.
  static RobotModel FromUrdf(const urdf::ModelInterface& urdf, const ChainSpec& spec,
                             const std::string& source);

  int dof() const noexcept { return static_cast<int>(bodies_.size()); }
  const std::string& name() const noexcept { return name_; }
  const std::string& source() const noexcept { return source_; }
  const ChainSpec& spec() const noexcept { return spec_; }
  const Eigen::Vector3d& gravity() const noexcept { return spec_.gravity; }

  const std::vector<Body>& bodies() const noexcept { return bodies_; }
  const std::vector<JointInfo>& joints() const noexcept { return joints_; }
  const std::vector<LockedJointInfo>& locked_joints() const noexcept { return locked_; }
  const std::vector<LinkInfo>& links() const noexcept { return links_; }

  /// Index into links() of the link called `name`, or -1.
  int FindLink(const std::string& name) const noexcept;
  /// Index into links() of `name`; throws ModelError listing the model's links if absent.
  int LinkIndex(const std::string& name) const;
  /// Index into joints() of the controlled joint `name`, or -1.
  int FindJoint(const std::string& name) const noexcept;
  /// Index of the tip link in links().
  int tip_link() const noexcept { return tip_link_; }

  /// A hash (16 hex digits) of what the dynamics parameters are expressed in: the joint names
  /// and types and every body frame's placement (to 1e-9). Identified parameters store it, so
  /// they are never loaded into a model whose frames differ.
  std::string KinematicFingerprint() const;
  /// Mass of all moving bodies [kg].
  double moving_mass() const noexcept;
  /// Nominal viscous friction coefficients, one per controlled joint [N m s/rad].
  JointVector viscous_friction() const;
  /// Lower and upper position limits of the controlled joints.
  JointVector lower_limits() const;
  JointVector upper_limits() const;
  /// Effort limits of the controlled joints [N m].
  JointVector effort_limits() const;

 private:
  std::string name_, source_;
  ChainSpec spec_;
  std::vector<Body> bodies_;
  std::vector<JointInfo> joints_;
  std::vector<LockedJointInfo> locked_;
  std::vector<LinkInfo> links_;
  int tip_link_ = -1;
};

/// Parses a URDF file with urdfdom. Throws ModelError naming the file, with urdfdom's reason,
/// if it cannot be read or parsed.
std::shared_ptr<urdf::ModelInterface> ParseUrdfFile(const std::string& path);
/// As ParseUrdfFile, from XML text; `source` names it in error messages.
std::shared_ptr<urdf::ModelInterface> ParseUrdfString(const std::string& xml,
                                                      const std::string& source);

/// Checks a link inertial (mass, COM, inertia about the COM in the link frame) and throws
/// ModelError naming `where` if the mass is not positive, a value is not finite, the inertia is
/// not symmetric positive definite, or its principal moments break the triangle inequality.
void ValidateInertial(double mass, const Eigen::Vector3d& com, const Eigen::Matrix3d& I_C,
                      const std::string& where);

}  // namespace s4c

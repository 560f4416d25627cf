#include <s4c/sim/mjcf_from_urdf.h>

#include <urdf_model/model.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

namespace s4c::sim {
namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

std::string Vec(const Eigen::Vector3d& v) { return Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z()); }

std::string Quat(const Eigen::Quaterniond& q) {
  return Num(q.w()) + " " + Num(q.x()) + " " + Num(q.y()) + " " + Num(q.z());
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

std::string PoseAttrs(const Eigen::Isometry3d& X) {
  return "pos=\"" + Vec(X.translation()) + "\" quat=\"" + Quat(Eigen::Quaterniond(X.linear())) +
         "\"";
}

class Writer {
 public:
  Writer(const urdf::ModelInterface& urdf, const RobotModel& model, const ArmPlant& plant,
         const std::string& prefix, const std::vector<Payload>& payloads)
      : urdf_(urdf), model_(model), plant_(plant), prefix_(prefix), payloads_(payloads) {
    for (const auto& l : model.locked_joints()) locked_[l.name] = l.position;
    for (const auto& [name, q] : model.spec().locked_joints) locked_.emplace(name, q);
  }

  ArmMjcf Run() {
    out_ << "<mujoco>\n";
    Link(*urdf_.getRoot(), Eigen::Isometry3d::Identity(), 1, JointElem{}, {});
    out_ << "</mujoco>\n";
    return {out_.str(), warnings_};
  }

 private:
  void Indent(int depth) {
    for (int i = 0; i < depth; ++i) out_ << "  ";
  }

  static bool SameShape(const urdf::Geometry& a, const urdf::Geometry& b) {
    if (a.type != b.type) return false;
    switch (a.type) {
      case urdf::Geometry::SPHERE:
        return static_cast<const urdf::Sphere&>(a).radius == static_cast<const urdf::Sphere&>(b).radius;
      case urdf::Geometry::BOX: {
        const auto& x = static_cast<const urdf::Box&>(a).dim;
        const auto& y = static_cast<const urdf::Box&>(b).dim;
        return x.x == y.x && x.y == y.y && x.z == y.z;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& x = static_cast<const urdf::Cylinder&>(a);
        const auto& y = static_cast<const urdf::Cylinder&>(b);
        return x.radius == y.radius && x.length == y.length;
      }
      default:
        return false;
    }
  }

  static bool SamePose(const urdf::Pose& a, const urdf::Pose& b) {
    return ToIsometry(a).isApprox(ToIsometry(b), 1e-12);
  }

  // A visual and a collision with the same shape and pose become one geom that is both seen
  // and collides; halving the geoms matters for MuJoCo's collision phase.
  void Geoms(const urdf::Link& link, int depth) {
    std::vector<bool> used(link.collision_array.size(), false);
    int index = 0;
    for (const auto& v : link.visual_array) {
      Eigen::Vector4d rgba(0.7, 0.7, 0.7, 1.0);
      if (v->material)
        rgba << v->material->color.r, v->material->color.g, v->material->color.b,
            v->material->color.a;
      const std::string color = "rgba=\"" + Num(rgba(0)) + " " + Num(rgba(1)) + " " +
                                Num(rgba(2)) + " " + Num(rgba(3)) + "\"";
      bool collides = false;
      for (size_t c = 0; c < used.size() && !collides; ++c) {
        const auto& col = link.collision_array[c];
        if (!used[c] && SameShape(*col->geometry, *v->geometry) && SamePose(col->origin, v->origin))
          used[c] = collides = true;
      }
      Geom(link, *v->geometry, ToIsometry(v->origin), depth, "geom", index++,
           std::string("group=\"1\" ") +
               (collides ? "contype=\"2\" conaffinity=\"1\" " : "contype=\"0\" conaffinity=\"0\" ") +
               color);
    }
    for (size_t c = 0; c < used.size(); ++c)
      if (!used[c])
        Geom(link, *link.collision_array[c]->geometry, ToIsometry(link.collision_array[c]->origin),
             depth, "collision", index++,
             "group=\"3\" contype=\"2\" conaffinity=\"1\" rgba=\"0.5 0.5 0.5 0.3\"");
  }

  void Geom(const urdf::Link& link, const urdf::Geometry& g, const Eigen::Isometry3d& X, int depth,
            const char* kind, int index, const std::string& attrs) {
    std::string shape;
    switch (g.type) {
      case urdf::Geometry::SPHERE:
        shape = "type=\"sphere\" size=\"" + Num(static_cast<const urdf::Sphere&>(g).radius) + "\"";
        break;
      case urdf::Geometry::BOX: {
        const auto& d = static_cast<const urdf::Box&>(g).dim;
        shape = "type=\"box\" size=\"" + Num(d.x / 2) + " " + Num(d.y / 2) + " " + Num(d.z / 2) + "\"";
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(g);
        shape = "type=\"cylinder\" size=\"" + Num(c.radius) + " " + Num(c.length / 2) + "\"";
        break;
      }
      default:
        warnings_.push_back("link '" + link.name + "': " + kind + " mesh skipped (meshes are not supported)");
        return;
    }
    Indent(depth);
    out_ << "<geom name=\"" << prefix_ << link.name << "/" << kind << index << "\" " << shape << " "
         << PoseAttrs(X) << " " << attrs << "/>\n";
  }

  // A link with no inertial and no geometry (a pure frame).
  static bool Bare(const urdf::Link& l) {
    return !l.inertial && l.visual_array.empty() && l.collision_array.empty();
  }

  struct JointElem {
    const urdf::Joint* joint = nullptr;  // controlled joint, or null
    Eigen::Vector3d pos = Eigen::Vector3d::Zero(), axis = Eigen::Vector3d::UnitZ();  // in the body frame
  };
  struct Site {
    std::string name;
    Eigen::Isometry3d X;  // in the body frame
  };

  // Every link's frame becomes a site; payloads mounted on the link hang from the same place.
  void Site(const std::string& name, const Eigen::Isometry3d& X, int depth) {
    Indent(depth);
    out_ << "<site name=\"" << prefix_ << name << "\" " << PoseAttrs(X) << " size=\"0.01\" group=\"4\"/>\n";
    for (const Payload& p : payloads_) {
      if (p.link != name) continue;
      ++payloads_placed_;
      Eigen::Isometry3d Xp = X;
      Xp.translate(p.pos);
      const Eigen::Vector3d s = 2 * p.half_size;
      const Eigen::Vector3d I(p.mass / 12 * (s.y() * s.y() + s.z() * s.z()), p.mass / 12 * (s.x() * s.x() + s.z() * s.z()),
                              p.mass / 12 * (s.x() * s.x() + s.y() * s.y()));
      Indent(depth);
      out_ << "<body name=\"" << prefix_ << p.name << "\" " << PoseAttrs(Xp) << ">\n";
      Indent(depth + 1);
      out_ << "<inertial pos=\"0 0 0\" mass=\"" << Num(p.mass) << "\" diaginertia=\"" << Vec(I) << "\"/>\n";
      Indent(depth + 1);
      out_ << "<geom name=\"" << prefix_ << p.name << "\" type=\"box\" size=\"" << Vec(p.half_size)
           << "\" group=\"1\" contype=\"0\" conaffinity=\"0\" rgba=\"0.55 0.55 0.6 1\"/>\n";
      Indent(depth);
      out_ << "</body>\n";
    }
  }

  void Link(const urdf::Link& link, const Eigen::Isometry3d& X_PL, int depth,
            const JointElem& joint, const std::vector<struct Site>& sites) {
    Indent(depth);
    out_ << "<body name=\"" << prefix_ << link.name << "\" " << PoseAttrs(X_PL) << ">\n";
    if (joint.joint) {
      const urdf::Joint& j = *joint.joint;
      const auto& info = model_.joints()[model_.FindJoint(j.name)];
      const int k = model_.FindJoint(j.name);
      Indent(depth + 1);
      out_ << "<joint name=\"" << prefix_ << j.name << "\" type=\""
           << (info.type == JointType::kPrismatic ? "slide" : "hinge") << "\" pos=\"" << Vec(joint.pos)
           << "\" axis=\"" << Vec(joint.axis) << "\"";
      if (info.continuous)
        out_ << " limited=\"false\"";
      else
        out_ << " limited=\"true\" range=\"" << Num(info.lower) << " " << Num(info.upper) << "\"";
      out_ << " armature=\"" << Num(plant_.armature(k)) << "\" frictionloss=\""
           << Num(plant_.stiction(k)) << "\" damping=\"0\"/>\n";
    }
    if (link.inertial) {
      const urdf::Inertial& in = *link.inertial;
      const Eigen::Isometry3d X_LC = ToIsometry(in.origin);
      Eigen::Matrix3d I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      const Eigen::Matrix3d I_L = X_LC.linear() * I * X_LC.linear().transpose();
      Indent(depth + 1);
      out_ << "<inertial pos=\"" << Vec(X_LC.translation()) << "\" mass=\"" << Num(in.mass)
           << "\" fullinertia=\"" << Num(I_L(0, 0)) << " " << Num(I_L(1, 1)) << " " << Num(I_L(2, 2))
           << " " << Num(I_L(0, 1)) << " " << Num(I_L(0, 2)) << " " << Num(I_L(1, 2)) << "\"/>\n";
    }
    Geoms(link, depth + 1);
    Site(link.name, Eigen::Isometry3d::Identity(), depth + 1);
    for (const auto& s : sites) Site(s.name, s.X, depth + 1);
    for (const auto& child_joint : link.child_joints) {
      const urdf::Joint& J = *child_joint;
      Eigen::Isometry3d X = ToIsometry(J.parent_to_joint_origin_transform);
      JointElem elem;
      const Eigen::Vector3d axis = Eigen::Vector3d(J.axis.x, J.axis.y, J.axis.z);
      if (model_.FindJoint(J.name) >= 0) {
        elem.joint = &J;
        elem.axis = axis.normalized();
      } else {
        auto it = locked_.find(J.name);
        const double q = it == locked_.end() ? 0.0 : it->second;
        if (J.type == urdf::Joint::REVOLUTE || J.type == urdf::Joint::CONTINUOUS)
          X.rotate(Eigen::AngleAxisd(q, axis.normalized()));
        else if (J.type == urdf::Joint::PRISMATIC)
          X.translate(q * axis.normalized());
      }
      urdf::LinkConstSharedPtr child = urdf_.getLink(J.child_link_name);
      // A bare leaf on a fixed joint (a tool frame) is a site, not a body.
      if (!elem.joint && J.type == urdf::Joint::FIXED && Bare(*child) && child->child_joints.empty()) {
        Site(child->name, X, depth + 1);
        continue;
      }
      // A bare frame followed by a single fixed joint (the DH offset after each joint of the
      // WAM URDFs) folds into the link after it: same kinematics, half the MuJoCo bodies.
      std::vector<struct Site> folded;
      while (Bare(*child) && child->child_joints.size() == 1 &&
             child->child_joints[0]->type == urdf::Joint::FIXED) {
        const Eigen::Isometry3d X_F = ToIsometry(child->child_joints[0]->parent_to_joint_origin_transform);
        const Eigen::Isometry3d X_inv = X_F.inverse();
        for (auto& s : folded) s.X = X_inv * s.X;
        folded.push_back({child->name, X_inv});
        elem.pos = X_inv * elem.pos;
        elem.axis = X_inv.linear() * elem.axis;
        X = X * X_F;
        child = urdf_.getLink(child->child_joints[0]->child_link_name);
      }
      Link(*child, X, depth + 1, elem, folded);
    }
    Indent(depth);
    out_ << "</body>\n";
  }

  const urdf::ModelInterface& urdf_;
  const RobotModel& model_;
  const ArmPlant& plant_;
  std::string prefix_;
  const std::vector<Payload>& payloads_;

 public:
  int payloads_placed_ = 0;

 private:
  std::map<std::string, double> locked_;
  std::ostringstream out_;
  std::vector<std::string> warnings_;
};

}  // namespace

ArmMjcf ArmMjcfFromUrdf(const urdf::ModelInterface& urdf, const RobotModel& model,
                        const ArmPlant& plant, const std::string& prefix, const std::vector<Payload>& payloads) {
  plant.Validate(model.dof(), model.source() + " plant");
  if (!urdf.getRoot()) throw ModelError(model.source() + ": URDF has no root link");
  for (const Payload& p : payloads) {
    if (!(p.mass > 0) || !std::isfinite(p.mass))
      throw ConfigError("payload '" + p.name + "': mass: expected > 0 kg, found " + std::to_string(p.mass));
    if (!p.pos.allFinite() || !(p.half_size.minCoeff() > 0))
      throw ConfigError("payload '" + p.name + "': expected a finite position and positive size");
  }
  Writer w(urdf, model, plant, prefix, payloads);
  ArmMjcf out = w.Run();
  if (w.payloads_placed_ != static_cast<int>(payloads.size()))
    throw ConfigError(model.source() + ": a payload names a link that is not in the URDF");
  return out;
}

std::string StandaloneMjcf(const ArmMjcf& arm, const std::string& model_name) {
  const std::string open = "<mujoco>", close = "</mujoco>";
  const auto begin = arm.xml.find(open), end = arm.xml.rfind(close);
  if (begin == std::string::npos || end == std::string::npos || end < begin)
    throw ModelError("mjcf: the generated fragment has no <mujoco> element");
  const std::string body = arm.xml.substr(begin + open.size(), end - begin - open.size());
  return "<mujoco model=\"" + model_name + "\">\n"
         "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
         "  <option timestep=\"0.0005\" integrator=\"Euler\" gravity=\"0 0 -9.81\"/>\n"
         "  <worldbody>\n"
         "    <light name=\"key\" pos=\"0 -2 3.5\" dir=\"0 0.5 -1\"/>\n"
         "    <geom name=\"floor\" type=\"plane\" size=\"3 3 0.1\" contype=\"1\" conaffinity=\"2\"/>\n" +
         body + "  </worldbody>\n</mujoco>\n";
}

}  // namespace s4c::sim

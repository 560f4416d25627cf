// Building a RobotModel from URDF (urdfdom). Kept apart from the model itself, so that the
// real-time library needs Eigen only; this translation unit is the s4c::urdf library.

#include <s4c/controller/model/robot_model.h>
#include <s4c/controller/model/chain_names.h>

#include <s4c/controller/io/input_size.h>
#include <s4c/controller/limits.h>
#include <s4c/controller/model/skew.h>

#include <console_bridge/console.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>

namespace s4c {
namespace {

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

bool Finite(const urdf::Pose& p) {
  return std::isfinite(p.position.x) && std::isfinite(p.position.y) &&
         std::isfinite(p.position.z) && std::isfinite(p.rotation.x) &&
         std::isfinite(p.rotation.y) && std::isfinite(p.rotation.z) && std::isfinite(p.rotation.w);
}

std::string Num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

const char* TypeName(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FIXED:
      return "fixed";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    default:
      return "unknown";
  }
}

bool Movable(int type) {
  return type == urdf::Joint::REVOLUTE || type == urdf::Joint::CONTINUOUS ||
         type == urdf::Joint::PRISMATIC;
}

// Pose of the child frame of `joint` in the parent link frame when the joint sits at `q`.
Eigen::Isometry3d JointTransform(const urdf::Joint& joint, double q) {
  Eigen::Isometry3d X = ToIsometry(joint.parent_to_joint_origin_transform);
  const Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
  if (joint.type == urdf::Joint::REVOLUTE || joint.type == urdf::Joint::CONTINUOUS) {
    X.rotate(Eigen::AngleAxisd(q, axis.normalized()));
  } else if (joint.type == urdf::Joint::PRISMATIC) {
    X.translate(q * axis.normalized());
  }
  return X;
}

// A rotation taking e_z onto `axis` (unit).
Eigen::Matrix3d AlignZ(const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
}

// urdfdom reports the reason for a parse failure through console_bridge; keep it for our error.
class CaptureLog : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (!text_.empty()) text_ += "; ";
      text_ += text;
    }
  }
  /// Errors urdfdom reported, "; "-separated.
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

std::mutex& LogMutex() {
  static std::mutex m;
  return m;
}

// What TinyXML would accept silently or spend super-linear time on, refused before urdfdom
// sees the text: a control byte (binary data: XML 1.0 allows only tab, CR and LF below 0x20),
// anything but comments after the root element closes (TinyXML stops reading there), and
// elements nested deeper than limits::kMaxUrdfNesting. A light scan: comments, processing
// instructions, CDATA and quoted attribute values are skipped, nothing else is interpreted.
void CheckXmlShape(const std::string& xml, const std::string& source) {
  int line = 1, depth = 0;
  std::string root;
  bool closed = false;
  const auto where = [&] { return source + ":" + std::to_string(line) + ": "; };
  // Moves i past the first `end` at or after it, counting lines; false if there is none.
  const auto skip_to = [&](std::size_t* i, const char* end) {
    const std::size_t at = xml.find(end, *i);
    const std::size_t stop = at == std::string::npos ? xml.size() : at + std::strlen(end);
    line += static_cast<int>(std::count(xml.begin() + static_cast<long>(*i), xml.begin() + static_cast<long>(stop), '\n'));
    *i = stop;
    return at != std::string::npos;
  };
  for (std::size_t i = 0; i < xml.size();) {
    const unsigned char c = static_cast<unsigned char>(xml[i]);
    if (c < 0x20 && c != '\t' && c != '\r' && c != '\n') {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", c);
      throw ModelError(where() + "byte " + hex + " is not allowed in XML (expected text; is this a binary file?)");
    }
    if (xml.compare(i, 4, "<!--") == 0) {
      skip_to(&i, "-->");
      continue;
    }
    if (closed && !std::isspace(c))
      throw ModelError(where() + "content after the closing </" + root + ">; expected nothing but comments");
    if (c == '\n') ++line;
    if (c != '<') {
      ++i;
      continue;
    }
    if (xml.compare(i, 2, "<?") == 0) {
      skip_to(&i, "?>");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      skip_to(&i, "]]>");
    } else if (xml.compare(i, 2, "<!") == 0) {
      skip_to(&i, ">");
    } else if (xml.compare(i, 2, "</") == 0) {
      skip_to(&i, ">");
      if (--depth == 0) closed = true;
    } else {
      const int at_line = line;
      std::size_t j = i + 1;
      const std::size_t name_end = xml.find_first_of(" \t\r\n/>", j);
      const std::string name = xml.substr(j, name_end == std::string::npos ? std::string::npos : name_end - j);
      char quote = 0;
      for (; j < xml.size() && (quote || xml[j] != '>'); ++j) {
        if (xml[j] == '\n') ++line;
        if (quote) {
          if (xml[j] == quote) quote = 0;
        } else if (xml[j] == '"' || xml[j] == '\'') {
          quote = xml[j];
        }
      }
      const bool empty = j < xml.size() && xml[j - 1] == '/';
      i = j + 1;
      if (depth == 0) root = name;
      if (empty) {
        if (depth == 0) closed = true;
      } else if (++depth > limits::kMaxUrdfNesting) {
        line = at_line;
        throw ModelError(where() + "<" + name + "> is nested " + std::to_string(depth) +
                         " elements deep; expected a depth of at most " + std::to_string(limits::kMaxUrdfNesting) +
                         " (docs/configuration.md)");
      }
    }
  }
}

}  // namespace

std::shared_ptr<urdf::ModelInterface> ParseUrdfString(const std::string& xml,
                                                      const std::string& source) {
  CheckXmlShape(xml, source);
  urdf::ModelInterfaceSharedPtr urdf;
  std::string why;
  {
    std::lock_guard<std::mutex> lock(LogMutex());
    CaptureLog capture;
    console_bridge::useOutputHandler(&capture);
    urdf = urdf::parseURDF(xml);
    console_bridge::restorePreviousOutputHandler();
    why = capture.text();
  }
  if (!urdf)
    throw ModelError(source + ": not a valid URDF" + (why.empty() ? "" : " (" + why + ")"));
  // urdfdom logs some errors (a bad number in <inertial>, <visual> or <collision>) and still
  // returns a model with that element dropped or zeroed; refuse those too.
  if (!why.empty()) throw ModelError(source + ": invalid URDF element (" + why + ")");
  return urdf;
}

std::shared_ptr<urdf::ModelInterface> ParseUrdfFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ModelError(path + ": cannot open the URDF file");
  // Read whole, then parsed into a DOM many times its size.
  if (std::string problem = InputSizeProblem(path, "URDF file"); !problem.empty()) throw ModelError(problem);
  std::ostringstream text;
  text << in.rdbuf();
  return ParseUrdfString(text.str(), path);
}

void CheckChainNames(const urdf::ModelInterface& urdf, const ChainSpec& spec, const std::string& source) {
  const auto list = [](const auto& named) {
    std::string names;
    for (const auto& [n, unused] : named) names += (names.empty() ? "" : ", ") + n;
    return names;
  };
  const urdf::LinkConstSharedPtr base = urdf.getLink(spec.base_link);
  if (!base)
    throw FieldError(&spec.base_link, "base_link",
                     "'" + spec.base_link + "' not in " + source + " (links: " + list(urdf.links_) + ")");
  const urdf::LinkConstSharedPtr tip = urdf.getLink(spec.tip_link);
  if (!tip)
    throw FieldError(&spec.tip_link, "tip_link",
                     "'" + spec.tip_link + "' not in " + source + " (links: " + list(urdf.links_) + ")");
  std::vector<std::string> path;
  for (urdf::LinkConstSharedPtr l = tip; l != base; l = l->getParent()) {
    if (!l->getParent() || !l->parent_joint)
      throw FieldError(&spec.tip_link, "tip_link",
                       "'" + spec.tip_link + "' is not below base link '" + spec.base_link + "' in " + source +
                           "; expected a link reached from the base through joints");
    path.push_back(l->parent_joint->name);
  }
  std::reverse(path.begin(), path.end());
  for (std::size_t i = 0; i < spec.controlled_joints.size(); ++i) {
    const std::string& name = spec.controlled_joints[i];
    const int element = static_cast<int>(i);
    if (!urdf.getJoint(name))
      throw FieldError(&spec.controlled_joints, "controlled_joints",
                       "'" + name + "' not in " + source + " (joints: " + list(urdf.joints_) + ")", element);
    if (std::find(path.begin(), path.end(), name) == path.end())
      throw FieldError(&spec.controlled_joints, "controlled_joints",
                       "'" + name + "' is not on the path from '" + spec.base_link + "' to '" + spec.tip_link +
                           "' in " + source,
                       element);
    if (std::find(spec.controlled_joints.begin(), spec.controlled_joints.begin() + element, name) !=
        spec.controlled_joints.begin() + element)
      throw FieldError(&spec.controlled_joints, "controlled_joints",
                       "'" + name + "' is listed twice; expected each joint once", element);
  }
  for (const auto& [name, q] : spec.locked_joints) {
    const urdf::JointConstSharedPtr j = urdf.getJoint(name);
    if (!j)
      throw FieldError(&spec.locked_joints, "locked_joints",
                       "'" + name + "' not in " + source + " (joints: " + list(urdf.joints_) + ")");
    if (Movable(j->type) && j->type != urdf::Joint::CONTINUOUS && j->limits &&
        (q < j->limits->lower || q > j->limits->upper))
      throw FieldError(&spec.locked_joints, "locked_joints",
                       name + ": expected a position within its limits [" + Num(j->limits->lower) + ", " +
                           Num(j->limits->upper) + "] in " + source + ", found " + Num(q));
  }
}

RobotModel RobotModel::FromUrdfFile(const std::string& path, const ChainSpec& spec) {
  return FromUrdf(*ParseUrdfFile(path), spec, path);
}

RobotModel RobotModel::FromUrdfString(const std::string& xml, const ChainSpec& spec,
                                      const std::string& source) {
  return FromUrdf(*ParseUrdfString(xml, source), spec, source);
}

RobotModel RobotModel::FromUrdf(const urdf::ModelInterface& urdf, const ChainSpec& spec,
                                const std::string& source) {
  try {
    spec.Validate();
  } catch (const ConfigError& e) {
    throw ModelError(source + ": " + e.what());
  }
  auto link_of = [&](const std::string& name, const char* role) {
    urdf::LinkConstSharedPtr l = urdf.getLink(name);
    if (!l) {
      std::string names;
      for (const auto& [n, unused] : urdf.links_) names += (names.empty() ? "" : ", ") + n;
      throw ModelError(source + ": " + role + " link '" + name + "' not found (links: " + names +
                       ")");
    }
    return l;
  };
  const urdf::LinkConstSharedPtr base = link_of(spec.base_link, "base");
  const urdf::LinkConstSharedPtr tip = link_of(spec.tip_link, "tip");

  // The path: joints from base down to tip.
  std::vector<urdf::JointConstSharedPtr> path;
  for (urdf::LinkConstSharedPtr l = tip; l != base;) {
    urdf::LinkConstSharedPtr parent = l->getParent();
    if (!parent || !l->parent_joint)
      throw ModelError(source + ": no path of joints from base link '" + spec.base_link +
                       "' down to tip link '" + spec.tip_link + "' (the tip is not below the base)");
    path.push_back(l->parent_joint);
    l = parent;
  }
  std::reverse(path.begin(), path.end());

  // Controlled joints, in path order.
  std::vector<std::string> controlled = spec.controlled_joints;
  if (controlled.empty()) {
    for (const auto& j : path)  // a joint the spec locks stays locked
      if (Movable(j->type) && !spec.locked_joints.count(j->name)) controlled.push_back(j->name);
  }
  std::map<std::string, int> body_of_joint;
  {
    size_t next = 0;
    for (const auto& name : controlled) {
      urdf::JointConstSharedPtr j = urdf.getJoint(name);
      if (!j) throw ModelError(source + ": controlled joint '" + name + "' not found");
      if (!Movable(j->type))
        throw ModelError(source + ": controlled joint '" + name +
                         "': expected revolute, continuous or prismatic, found " +
                         TypeName(j->type));
      auto it = std::find(path.begin(), path.end(), j);
      if (it == path.end())
        throw ModelError(source + ": controlled joint '" + name + "' is not on the path from '" +
                         spec.base_link + "' to '" + spec.tip_link + "'");
      const size_t at = static_cast<size_t>(it - path.begin());
      if (body_of_joint.size() && at < next)
        throw ModelError(source + ": controlled joints must be listed from base to tip; '" +
                         name + "' comes before an earlier entry");
      next = at;
      if (body_of_joint.count(name))
        throw ModelError(source + ": controlled joint '" + name + "' is listed twice");
      body_of_joint[name] = static_cast<int>(body_of_joint.size());
    }
    if (static_cast<int>(controlled.size()) > kMaxDof)
      throw ModelError(source + ": " + std::to_string(controlled.size()) +
                       " controlled joints, at most kMaxDof = " + std::to_string(kMaxDof));
  }
  for (const auto& [name, value] : spec.locked_joints) {
    if (!urdf.getJoint(name)) throw ModelError(source + ": locked joint '" + name + "' not found");
  }

  RobotModel model;
  model.name_ = urdf.getName();
  model.source_ = source;
  model.spec_ = spec;
  model.bodies_.resize(controlled.size());
  model.joints_.resize(controlled.size());
  // Orientation of each body frame relative to its URDF child-link frame (aligns the axis with z).
  std::vector<Eigen::Matrix3d> R_LB(controlled.size(), Eigen::Matrix3d::Identity());

  // Depth-first walk of the subtree below the base: each link carries its body and pose on it.
  struct Item {
    urdf::LinkConstSharedPtr link;
    int body;
    Eigen::Isometry3d X_BL;
  };
  std::vector<Item> stack{{base, -1, Eigen::Isometry3d::Identity()}};
  while (!stack.empty()) {
    Item item = stack.back();
    stack.pop_back();
    const urdf::Link& link = *item.link;
    const std::string where = source + ": link '" + link.name + "'";
    LinkInfo info{link.name, item.body, item.X_BL, 0.0};
    if (link.inertial) {
      const urdf::Inertial& in = *link.inertial;
      if (!Finite(in.origin))
        throw ModelError(where + " <inertial><origin>: expected finite values, found a NaN");
      const Eigen::Isometry3d X_LC = ToIsometry(in.origin);
      Eigen::Matrix3d I_C;
      I_C << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      ValidateInertial(in.mass, X_LC.translation(), I_C, where + " <inertial>");
      info.mass = in.mass;
      if (item.body >= 0) {
        BodyInertia bi;
        bi.mass = in.mass;
        bi.I_O = I_C;  // about the COM, COM at the origin of the inertial frame
        model.bodies_[item.body].inertia.Add(bi, item.X_BL * X_LC);
      }
    }
    if (item.link == tip) model.tip_link_ = static_cast<int>(model.links_.size());
    model.links_.push_back(info);

    for (const auto& joint : link.child_joints) {
      const std::string jwhere = source + ": joint '" + joint->name + "'";
      if (!Finite(joint->parent_to_joint_origin_transform))
        throw ModelError(jwhere + " <origin>: expected finite values, found a NaN");
      const Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
      if (Movable(joint->type) && (!axis.allFinite() || axis.norm() < 1e-9))
        throw ModelError(jwhere + " <axis>: expected a finite non-zero vector");
      if (joint->type == urdf::Joint::FLOATING || joint->type == urdf::Joint::PLANAR)
        throw ModelError(jwhere + ": " + TypeName(joint->type) +
                         " joints are not supported in a serial chain");
      urdf::LinkConstSharedPtr child = urdf.getLink(joint->child_link_name);
      const bool on_path = std::find(path.begin(), path.end(), joint) != path.end();
      auto controlled_it = body_of_joint.find(joint->name);
      if (controlled_it != body_of_joint.end()) {
        const int k = controlled_it->second;
        if (k != item.body + 1)
          throw ModelError(jwhere + ": controlled joints must form a serial chain");
        Body& b = model.bodies_[k];
        JointInfo& j = model.joints_[k];
        const Eigen::Isometry3d X_PJ = item.X_BL * ToIsometry(joint->parent_to_joint_origin_transform);
        R_LB[k] = AlignZ(axis.normalized());
        b.type = joint->type == urdf::Joint::PRISMATIC ? JointType::kPrismatic : JointType::kRevolute;
        b.R_PJ = X_PJ.linear() * R_LB[k];
        b.p_PJ = X_PJ.translation();
        j.name = joint->name;
        j.type = b.type;
        j.continuous = joint->type == urdf::Joint::CONTINUOUS;
        j.parent_link = joint->parent_link_name;
        j.child_link = joint->child_link_name;
        j.lower = -std::numeric_limits<double>::infinity();
        j.upper = std::numeric_limits<double>::infinity();
        // A controlled joint's limits become its supervisor's guards and its simulated drive's
        // saturation (SupervisorConfig::FromModel, DriveTorqueLimits): a missing, zero or
        // infinite one would leave the arm unguarded, so none has a default.
        if (!joint->limits)
          throw ModelError(jwhere + ": a controlled " + std::string(TypeName(joint->type)) +
                           " joint needs a <limit> element with effort and velocity");
        const auto& lim = *joint->limits;
        const char* unit = b.type == JointType::kPrismatic ? " m" : " rad";
        auto positive = [&](double v, const char* attribute, const char* what) {
          if (!std::isfinite(v) || !(v > 0))
            throw ModelError(jwhere + " <limit " + attribute + ">: expected a finite " + what + " > 0, found " +
                             Num(v));
        };
        positive(lim.effort, "effort", b.type == JointType::kPrismatic ? "force [N]" : "torque [N m]");
        positive(lim.velocity, "velocity", b.type == JointType::kPrismatic ? "speed [m/s]" : "speed [rad/s]");
        j.effort_limit = lim.effort;
        j.velocity_limit = lim.velocity;
        if (!j.continuous) {
          if (!std::isfinite(lim.lower) || !std::isfinite(lim.upper) || !(lim.lower < lim.upper))
            throw ModelError(jwhere + " <limit lower upper>: expected finite lower < upper" + unit + ", found " +
                             Num(lim.lower) + ", " + Num(lim.upper));
          j.lower = lim.lower;
          j.upper = lim.upper;
        }
        if (joint->dynamics) {
          if (!std::isfinite(joint->dynamics->damping) || joint->dynamics->damping < 0)
            throw ModelError(jwhere + " <dynamics damping>: expected a finite value >= 0");
          j.viscous_friction = joint->dynamics->damping;
        }
        Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();
        X_BC.linear() = R_LB[k].transpose();  // child link frame in the new body frame
        stack.push_back({child, k, X_BC});
      } else {
        double q = 0.0;
        auto lock = spec.locked_joints.find(joint->name);
        if (lock != spec.locked_joints.end()) {
          if (!Movable(joint->type))
            throw ModelError(jwhere + ": locked at " + Num(lock->second) + " but it is " +
                             TypeName(joint->type));
          q = lock->second;
          if (joint->type != urdf::Joint::CONTINUOUS && joint->limits &&
              (q < joint->limits->lower || q > joint->limits->upper))
            throw ModelError(jwhere + ": locked at " + Num(q) + ", outside its limits [" +
                             Num(joint->limits->lower) + ", " + Num(joint->limits->upper) + "]");
        }
        if (Movable(joint->type) || lock != spec.locked_joints.end())
          model.locked_.push_back({joint->name, TypeName(joint->type), q, on_path});
        else
          model.locked_.push_back({joint->name, "fixed", 0.0, on_path});
        stack.push_back({child, item.body, item.X_BL * JointTransform(*joint, q)});
      }
    }
  }
  // Links of each body are now in the body frame; record where each link sits.
  return model;
}

}  // namespace s4c

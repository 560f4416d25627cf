#include "tests/support/random_urdf.h"

#include <Eigen/Geometry>

#include <cstdio>
#include <sstream>

namespace s4c::testing {
namespace {

std::string N(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

}  // namespace

RandomUrdf MakeRandomSerialUrdf(std::mt19937& rng, int movable, bool allow_prismatic) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), mass(0.2, 5.0), side(0.02, 0.4);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto vec = [&](double scale) -> Eigen::Vector3d { return Eigen::Vector3d(u(rng), u(rng), u(rng)) * scale; };
  auto origin = [&](std::ostringstream& out) {
    const Eigen::Vector3d xyz = vec(0.3), rpy = vec(3.14159);
    out << "    <origin xyz=\"" << N(xyz.x()) << " " << N(xyz.y()) << " " << N(xyz.z())
        << "\" rpy=\"" << N(rpy.x()) << " " << N(rpy.y()) << " " << N(rpy.z()) << "\"/>\n";
  };
  auto link = [&](std::ostringstream& out, const std::string& name, bool inertial) {
    out << "  <link name=\"" << name << "\">\n";
    if (inertial) {
      const double m = mass(rng), a = side(rng), b = side(rng), c = side(rng);
      const Eigen::Vector3d d(m / 12 * (b * b + c * c), m / 12 * (a * a + c * c), m / 12 * (a * a + b * b));
      const Eigen::Matrix3d R = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
      const Eigen::Matrix3d I = R * d.asDiagonal() * R.transpose();
      const Eigen::Vector3d com = vec(0.2), rpy = vec(3.14159);
      out << "    <inertial><origin xyz=\"" << N(com.x()) << " " << N(com.y()) << " " << N(com.z())
          << "\" rpy=\"" << N(rpy.x()) << " " << N(rpy.y()) << " " << N(rpy.z()) << "\"/>"
          << "<mass value=\"" << N(m) << "\"/><inertia ixx=\"" << N(I(0, 0)) << "\" ixy=\"" << N(I(0, 1))
          << "\" ixz=\"" << N(I(0, 2)) << "\" iyy=\"" << N(I(1, 1)) << "\" iyz=\"" << N(I(1, 2))
          << "\" izz=\"" << N(I(2, 2)) << "\"/></inertial>\n";
    }
    out << "  </link>\n";
  };
  // Eigen's UnitRandom uses std::rand: seed it from our generator so runs repeat.
  std::srand(static_cast<unsigned>(rng()));

  RandomUrdf r;
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n<robot name=\"random_serial\">\n";
  link(out, "base", false);
  std::string parent = "base";
  for (int i = 0; i < movable; ++i) {
    const std::string jname = "j" + std::to_string(i + 1);
    const bool prismatic = allow_prismatic && unit(rng) < 0.2;
    // MuJoCo needs mass on every body that moves on its own, so a massless link is always
    // followed by a fixed link that carries mass (the pattern of the WAM URDFs' DH frames).
    const bool with_fixed = unit(rng) < 0.5;
    const bool massless = with_fixed && unit(rng) < 0.5;
    const std::string child = "l" + std::to_string(i + 1);
    out << "  <joint name=\"" << jname << "\" type=\"" << (prismatic ? "prismatic" : "revolute") << "\">\n"
        << "    <parent link=\"" << parent << "\"/>\n    <child link=\"" << child << "\"/>\n";
    origin(out);
    const Eigen::Vector3d axis = vec(1.0).normalized();
    out << "    <axis xyz=\"" << N(axis.x()) << " " << N(axis.y()) << " " << N(axis.z()) << "\"/>\n"
        << "    <limit lower=\"-3\" upper=\"3\" effort=\"100\" velocity=\"5\"/>\n  </joint>\n";
    link(out, child, !massless);
    r.movable_joints.push_back(jname);
    parent = child;
    if (with_fixed) {
      const std::string fixed_child = child + "_fixed";
      out << "  <joint name=\"" << jname << "_fixed\" type=\"fixed\">\n    <parent link=\"" << parent
          << "\"/>\n    <child link=\"" << fixed_child << "\"/>\n";
      origin(out);
      out << "  </joint>\n";
      link(out, fixed_child, true);
      parent = fixed_child;
    }
  }
  out << "  <joint name=\"tip_joint\" type=\"fixed\">\n    <parent link=\"" << parent
      << "\"/>\n    <child link=\"tip\"/>\n";
  origin(out);
  out << "  </joint>\n";
  link(out, "tip", true);
  out << "</robot>\n";
  r.xml = out.str();
  return r;
}

}  // namespace s4c::testing

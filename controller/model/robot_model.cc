#include <s4c/controller/model/robot_model.h>

#include <s4c/controller/model/skew.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <sstream>
#include <string>

namespace s4c {
namespace {

std::string Num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

}  // namespace

void ChainSpec::Validate() const {
  if (base_link.empty()) throw ConfigError("chain: base_link is empty");
  if (tip_link.empty()) throw ConfigError("chain: tip_link is empty");
  for (const auto& j : controlled_joints) {
    if (locked_joints.count(j))
      throw ConfigError("chain: joint '" + j + "' is both controlled and locked");
  }
  for (const auto& [name, value] : locked_joints) {
    if (!std::isfinite(value))
      throw ConfigError("chain: locked joint '" + name + "': expected a finite position, found " +
                        Num(value));
  }
  if (!gravity.allFinite()) throw ConfigError("chain: gravity is not finite");
}

Eigen::Vector3d BodyInertia::com() const {
  return mass > 0.0 ? Eigen::Vector3d(h / mass) : Eigen::Vector3d::Zero();
}

void BodyInertia::Add(const BodyInertia& o, const Eigen::Isometry3d& X_BO) {
  const Eigen::Matrix3d& R = X_BO.linear();
  const Eigen::Vector3d& p = X_BO.translation();
  const Eigen::Vector3d Rh = R * o.h;
  // Parallel-axis theorem for an inertia about a frame origin that is not the COM:
  // I_B = R I_O R^T - m S(p)^2 - S(p) S(R h) - S(R h) S(p).
  const Eigen::Matrix3d Sp = Skew(p), SRh = Skew(Rh);
  I_O += R * o.I_O * R.transpose() - o.mass * Sp * Sp - Sp * SRh - SRh * Sp;
  h += Rh + o.mass * p;
  mass += o.mass;
}

void ValidateInertial(double mass, const Eigen::Vector3d& com, const Eigen::Matrix3d& I_C,
                      const std::string& where) {
  if (!std::isfinite(mass) || !com.allFinite() || !I_C.allFinite())
    throw ModelError(where + ": expected finite mass, origin and inertia, found a NaN or infinity");
  if (!(mass > 0.0))
    throw ModelError(where + ": expected mass > 0, found " + Num(mass));
  if ((I_C - I_C.transpose()).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + I_C.cwiseAbs().maxCoeff()))
    throw ModelError(where + ": inertia is not symmetric");
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I_C);
  const Eigen::Vector3d l = eig.eigenvalues();  // ascending
  if (!(l(0) > 0.0))
    throw ModelError(where + ": expected a positive definite inertia, found principal moments " +
                     Num(l(0)) + ", " + Num(l(1)) + ", " + Num(l(2)) + " kg m^2");
  // Triangle inequality on principal moments: the largest is at most the sum of the others.
  const double slack = 1e-9 * l(2);
  if (l(2) > l(0) + l(1) + slack)
    throw ModelError(where + ": inertia violates the triangle inequality: principal moments " +
                     Num(l(0)) + " + " + Num(l(1)) + " < " + Num(l(2)) + " kg m^2");
}


int RobotModel::FindLink(const std::string& name) const noexcept {
  for (size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == name) return static_cast<int>(i);
  return -1;
}

int RobotModel::LinkIndex(const std::string& name) const {
  const int i = FindLink(name);
  if (i >= 0) return i;
  std::string names;
  for (const auto& l : links_) names += (names.empty() ? "" : ", ") + l.name;
  throw ModelError(source_ + ": link '" + name + "' is not in the model (links: " + names + ")");
}

int RobotModel::FindJoint(const std::string& name) const noexcept {
  for (size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i].name == name) return static_cast<int>(i);
  return -1;
}

std::string RobotModel::KinematicFingerprint() const {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  auto mix = [&h](const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  };
  auto mix_number = [&mix](double v) {
    const long long r = std::llround(v * 1e9);
    mix(&r, sizeof(r));
  };
  for (int k = 0; k < dof(); ++k) {
    mix(joints_[k].name.data(), joints_[k].name.size());
    const int type = static_cast<int>(bodies_[k].type);
    mix(&type, sizeof(type));
    for (int i = 0; i < 9; ++i) mix_number(bodies_[k].R_PJ.data()[i]);
    for (int i = 0; i < 3; ++i) mix_number(bodies_[k].p_PJ(i));
  }
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

double RobotModel::moving_mass() const noexcept {
  double m = 0.0;
  for (const auto& b : bodies_) m += b.inertia.mass;
  return m;
}

JointVector RobotModel::viscous_friction() const {
  JointVector v(dof());
  for (int i = 0; i < dof(); ++i) v(i) = joints_[i].viscous_friction;
  return v;
}

JointVector RobotModel::lower_limits() const {
  JointVector v(dof());
  for (int i = 0; i < dof(); ++i) v(i) = joints_[i].lower;
  return v;
}

JointVector RobotModel::upper_limits() const {
  JointVector v(dof());
  for (int i = 0; i < dof(); ++i) v(i) = joints_[i].upper;
  return v;
}

JointVector RobotModel::effort_limits() const {
  JointVector v(dof());
  for (int i = 0; i < dof(); ++i) v(i) = joints_[i].effort_limit;
  return v;
}

}  // namespace s4c

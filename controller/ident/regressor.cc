#include <s4c/controller/ident/regressor.h>

#include <s4c/controller/model/skew.h>

#include <cmath>
#include <sstream>

namespace s4c {
namespace {

// L(v) with L(v) [Ixx Ixy Ixz Iyy Iyz Izz]^T = I v for the symmetric tensor I.
Eigen::Matrix<double, 3, 6> InertiaMap(const Eigen::Vector3d& v) {
  Eigen::Matrix<double, 3, 6> L;
  L << v.x(), v.y(), v.z(), 0, 0, 0,  //
      0, v.x(), 0, v.y(), v.z(), 0,   //
      0, 0, v.x(), 0, v.y(), v.z();
  return L;
}

}  // namespace

std::string RegressorOptions::ToString() const {
  std::string s = "viscous";
  if (coulomb) s += ",coulomb";
  if (offset) s += ",offset";
  if (armature) s += ",armature";
  return s;
}

RegressorOptions ParseRegressorOptions(const std::string& text) {
  RegressorOptions o;
  std::string s = text;
  for (char& c : s)
    if (c == ',') c = ' ';
  std::istringstream in(s);
  for (std::string term; in >> term;) {
    if (term == "viscous") continue;
    if (term == "coulomb") o.coulomb = true;
    else if (term == "offset") o.offset = true;
    else if (term == "armature") o.armature = true;
    else
      throw ConfigError("friction/drive terms: unknown term '" + term +
                        "' (expected viscous, coulomb, offset, armature)");
  }
  return o;
}

Regressor::Regressor(const RobotModel& model, RegressorOptions options)
    : model_(model), options_(options), ws_(model) {
  static const char* inertial[] = {"xx", "xy", "xz", "yy", "yz", "zz"};
  for (int k = 1; k <= model.dof(); ++k) {
    const std::string j = std::to_string(k);
    for (const char* e : inertial) names_.push_back("L" + j + e);
    for (const char* e : {"x", "y", "z"}) names_.push_back("l" + j + e);
    names_.push_back("m" + j);
    names_.push_back("Fv" + j);
    if (options.coulomb) names_.push_back("Fc" + j);
    if (options.offset) names_.push_back("off" + j);
    if (options.armature) names_.push_back("Ia" + j);
  }
}

Status Regressor::Compute(const JointVector& q, const JointVector& dq, const JointVector& ddq,
                          RegressorMatrix* Y, int row) noexcept {
  const int n = model_.dof();
  if (q.size() != n || dq.size() != n || ddq.size() != n || Y->cols() != cols() || row < 0 ||
      row + n > Y->rows())
    return Status::kBadSize;
  // Kinematics (w, dw, a of every body, in its frame) from the RNEA forward pass; the forces it
  // computes with the URDF inertias are not used.
  JointVector unused;
  const Status s = Rnea(model_, ws_, q, dq, ddq, model_.gravity(), &unused);
  if (s != Status::kOk) return s;
  const int p = options_.per_joint();
  const auto& bodies = model_.bodies();
  Y->middleRows(row, n).setZero();
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d &w = ws_.w[j], &dw = ws_.dw[j], &a = ws_.a[j];
    // Wrench of body j about its origin, linear in pi_j = [I (6), h (3), m]:
    //   n = (L(dw) + S(w) L(w)) I - S(a) h,   f = (S(dw) + S(w)^2) h + a m.
    Eigen::Matrix<double, 6, 10> A = Eigen::Matrix<double, 6, 10>::Zero();
    const Eigen::Matrix3d Sw = Skew(w);
    A.block<3, 6>(0, 0) = InertiaMap(dw) + Sw * InertiaMap(w);
    A.block<3, 3>(0, 6) = -Skew(a);
    A.block<3, 3>(3, 6) = Skew(dw) + Sw * Sw;
    A.block<3, 1>(3, 9) = a;
    // Carry it towards the base; joint i takes the axis component.
    for (int i = j; i >= 0; --i) {
      const int r = bodies[i].type == JointType::kRevolute ? 2 : 5;
      Y->block(row + i, j * p, 1, 10) = A.row(r);
      if (i > 0) {
        const Eigen::Matrix3d& R = ws_.R_PB[i];
        const Eigen::Matrix<double, 3, 10> f = R * A.bottomRows<3>();
        A.topRows<3>() = R * A.topRows<3>() + Skew(ws_.p_PB[i]) * f;
        A.bottomRows<3>() = f;
      }
    }
    // Drive terms act on joint j alone.
    int c = j * p + 10;
    (*Y)(row + j, c++) = dq(j);
    if (options_.coulomb) (*Y)(row + j, c++) = (dq(j) > 0) - (dq(j) < 0);
    if (options_.offset) (*Y)(row + j, c++) = 1.0;
    if (options_.armature) (*Y)(row + j, c++) = ddq(j);
  }
  return Y->middleRows(row, n).allFinite() ? Status::kOk : Status::kNotFinite;
}

Eigen::VectorXd Regressor::ToStandard(const DynamicParameters& params) const {
  const int p = options_.per_joint();
  Eigen::VectorXd pi = Eigen::VectorXd::Zero(cols());
  for (int k = 0; k < dof(); ++k) {
    const BodyInertia& b = params.body[k];
    const Eigen::Matrix3d& I = b.I_O;
    pi.segment<10>(k * p) << I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2), b.h.x(), b.h.y(),
        b.h.z(), b.mass;
    int c = k * p + 10;
    pi(c++) = params.viscous(k);
    if (options_.coulomb) pi(c++) = params.coulomb(k);
    if (options_.offset) pi(c++) = params.offset(k);
    if (options_.armature) pi(c++) = params.armature(k);
  }
  return pi;
}

DynamicParameters Regressor::FromStandard(const Eigen::VectorXd& pi) const {
  const int p = options_.per_joint();
  DynamicParameters params;
  const int n = dof();
  params.viscous.setZero(n);
  params.coulomb.setZero(n);
  params.offset.setZero(n);
  params.armature.setZero(n);
  for (int k = 0; k < n; ++k) {
    const auto v = pi.segment<10>(k * p);
    BodyInertia& b = params.body[k];
    b.I_O << v(0), v(1), v(2), v(1), v(3), v(4), v(2), v(4), v(5);
    b.h << v(6), v(7), v(8);
    b.mass = v(9);
    int c = k * p + 10;
    params.viscous(k) = pi(c++);
    if (options_.coulomb) params.coulomb(k) = pi(c++);
    if (options_.offset) params.offset(k) = pi(c++);
    if (options_.armature) params.armature(k) = pi(c++);
  }
  return params;
}

}  // namespace s4c

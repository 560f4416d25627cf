#pragma once
// A body's pseudo-inertia, the 4x4 matrix whose positive semidefiniteness is exactly physical
// consistency of its ten inertial parameters (some non-negative mass distribution has them:
// Wensing, Kim & Slotine 2017). Used where estimates are made feasible and where files are read.

#include <Eigen/Core>

namespace s4c {

/// [[tr(L)/2 1 - L, l], [l^T, m]] of one body's parameters in the regressor's order
/// (Lxx Lxy Lxz Lyy Lyz Lzz, lx ly lz, m): L the inertia about the joint frame, l = m c.
inline Eigen::Matrix4d PseudoInertia(const Eigen::Ref<const Eigen::VectorXd>& body) {
  Eigen::Matrix3d L;
  L << body(0), body(1), body(2), body(1), body(3), body(4), body(2), body(4), body(5);
  Eigen::Matrix4d J;
  J.topLeftCorner<3, 3>() = 0.5 * L.trace() * Eigen::Matrix3d::Identity() - L;
  J.block<3, 1>(0, 3) = body.segment<3>(6);
  J.block<1, 3>(3, 0) = body.segment<3>(6).transpose();
  J(3, 3) = body(9);
  return J;
}

}  // namespace s4c

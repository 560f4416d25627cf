#pragma once

#include <Eigen/Core>

namespace s4c {

/// The cross-product matrix: Skew(v) w = v x w. Real-time safe.
inline Eigen::Matrix3d Skew(const Eigen::Vector3d& v) noexcept {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

}  // namespace s4c

/// @file rotation.hpp Elementary rotations and the hat map of so(3).
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "precondition.hpp"

namespace divecore {

/// R_x(angle): rotation by `angle` (radians, finite) about the x axis, counterclockwise seen from +x.
inline Eigen::Matrix3d rotation_x(double angle) {
  detail::require_finite("rotation_x", "angle", angle);
  const double c = std::cos(angle), s = std::sin(angle);
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, c, -s, 0, s, c;
  return r;
}

/// hat(v) w = v x w.
inline Eigen::Matrix3d hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d k;
  k << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return k;
}

/// Rotation by `angle` (radians, finite) about the unit vector `axis` (Rodrigues).
inline Eigen::Matrix3d rotation_about(const Eigen::Vector3d& axis, double angle) {
  detail::require_finite("rotation_about", "angle", angle);
  const Eigen::Matrix3d k = hat(axis);
  return Eigen::Matrix3d::Identity() + std::sin(angle) * k + (1 - std::cos(angle)) * k * k;
}

}  // namespace divecore

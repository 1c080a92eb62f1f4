/// @file orientation.hpp The orientation quaternion q(t) (app:eoo) and the somersault angle read off it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "constants.hpp"
#include "precondition.hpp"

namespace divecore {

/// dq/dt = (1/2) [[0, -Omega^t], [Omega, -hat(Omega)]] q (eq:eoo), q = (q0, q1, q2, q3), i.e.
/// dq/dt = q * (0, Omega) / 2 with Hamilton's product: R(q) maps the body frame to space and
/// R^t dR/dt = hat(Omega) with Omega the body angular velocity (eq:qderive).
inline Eigen::Vector4d quaternion_rate(const Eigen::Vector4d& q, const Eigen::Vector3d& omega) {
  return 0.5 * Eigen::Vector4d(-q[1] * omega[0] - q[2] * omega[1] - q[3] * omega[2],
                               q[0] * omega[0] + q[2] * omega[2] - q[3] * omega[1],
                               q[0] * omega[1] + q[3] * omega[0] - q[1] * omega[2],
                               q[0] * omega[2] + q[1] * omega[1] - q[2] * omega[0]);
}

namespace detail {

/// Throws std::invalid_argument unless q is a finite unit quaternion (| |q| - 1 | <= 1e-6).
inline void require_unit_quaternion(const char* fn, const Eigen::Vector4d& q, const char* arg = "q") {
  require_finite_vector(fn, arg, q);
  DIVECORE_REQUIRE(std::abs(q.norm() - 1) <= 1e-6, fn,
                   std::string(arg) + " = " + format_vector(q) + " is not a unit quaternion (|q| = " + format_value(q.norm()) + ")");
}

}  // namespace detail

/// R(q) = 2 (q q^t + q0 hat(q)) + (q0^2 - q . q) 1 for q = (q0, q1, q2, q3) (app:eoo), normalised.
/// Precondition: q a unit quaternion (to 1e-6).
inline Eigen::Matrix3d rotation_of(const Eigen::Vector4d& q) {
  detail::require_unit_quaternion("rotation_of", q);
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

inline Eigen::Vector4d quaternion_of(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
}

/// q1 * q2 (Hamilton), components (w, x, y, z).
inline Eigen::Vector4d quaternion_product(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
  const Eigen::Quaterniond p = Eigen::Quaterniond(a[0], a[1], a[2], a[3]) * Eigen::Quaterniond(b[0], b[1], b[2], b[3]);
  return Eigen::Vector4d(p.w(), p.x(), p.y(), p.z());
}

/// The gauge G(L) = R_z(pi/2) R_y(theta) R_z(-lambda), with lambda, theta the longitude and
/// latitude of L about the body z axis: G(L) L = |L| e_y. An orientation R with R L = |L| e_y
/// is R = R_y(phi) G(L) for one angle phi, the somersault about the spatial axis l. Along a motion,
/// d phi / dt = Omega . L / l - (F(L) . dL/dt) / l^2: Cabrera's formula (eq:cab) in the gauge of the
/// paper's area (docs/conventions.md). Precondition: L not on the body z axis.
inline Eigen::Matrix3d somersault_gauge(const Eigen::Vector3d& L) {
  detail::require_finite_vector("somersault_gauge", "L", L);
  const double rho = std::hypot(L.x(), L.y());
  DIVECORE_REQUIRE(rho > 0, "somersault_gauge",
                   "L = " + detail::format_vector(L) + " lies on the body z axis, where the gauge is singular");
  const double lambda = std::atan2(L.y(), L.x()), theta = std::atan2(L.z(), rho);
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(half_pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return rz * Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()).toRotationMatrix() *
         Eigen::AngleAxisd(-lambda, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

/// The orientation with zero somersault for body momentum L: R = G(L), so that l = R L = |L| e_y.
inline Eigen::Vector4d aligned_orientation(const Eigen::Vector3d& L) { return quaternion_of(somersault_gauge(L)); }

/// phi in (-pi, pi] with R(q) = R_y(phi) G(L). Precondition: R(q) L is along +e_y.
inline double somersault_angle(const Eigen::Vector4d& q, const Eigen::Vector3d& L) {
  detail::require_unit_quaternion("somersault_angle", q);
  const Eigen::Matrix3d m = rotation_of(q) * somersault_gauge(L).transpose();
  return std::atan2(m(0, 2), m(0, 0));
}

}  // namespace divecore

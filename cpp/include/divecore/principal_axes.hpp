/// @file principal_axes.hpp The principal frame F_P of a tensor of inertia: J = R_p^-1 I R_p (eq:J, eq:p).
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <string>

#include "precondition.hpp"
#include "rotation.hpp"

namespace divecore {

namespace detail {

/// Throws std::invalid_argument unless `inertia` is finite and symmetric (to 1e-12 of its norm).
inline void require_symmetric(const char* fn, const std::string& arg, const Eigen::Matrix3d& inertia) {
  DIVECORE_REQUIRE(inertia.allFinite(), fn, arg + " has a non-finite entry " + format_vector(inertia.reshaped()));
  DIVECORE_REQUIRE((inertia - inertia.transpose()).norm() <= 1e-12 * inertia.norm(), fn,
                   arg + " is not symmetric: " + format_vector(inertia.reshaped()));
}

/// Throws std::domain_error unless principal moments (any order) are those of a rigid body:
/// positive, and each at most the sum of the other two (the triangle inequality, to 1e-12).
inline void require_physical_moments(const char* fn, const std::string& arg, const Eigen::Vector3d& moments) {
  if (!(moments.minCoeff() > 0)) {
    throw std::domain_error(std::string(fn) + ": " + arg + " is not positive definite (principal moments " +
                            format_vector(moments) + ")");
  }
  if (!(2 * moments.maxCoeff() <= moments.sum() * (1 + 1e-12))) {
    throw std::domain_error(std::string(fn) + ": " + arg + " has principal moments " + format_vector(moments) +
                            " that violate the triangle inequality J_i <= J_j + J_k");
  }
}

}  // namespace detail

/// J = diag(J_x, J_y, J_z) = R_p^t I R_p with J_x >= J_y >= J_z and det R_p = +1 (eq:J).
struct PrincipalAxes {
  Eigen::Matrix3d rotation;  ///< R_p: its columns are the principal axes in F_C
  Eigen::Vector3d moments;   ///< (J_x, J_y, J_z), descending
  double angle = 0;          ///< p of eq:p when R_p = R_x(p) (block-diagonal I, eq:I3); 0 otherwise
  bool about_x = false;      ///< true when R_p = R_x(angle)
};

/// Principal axes of a tensor of inertia: symmetric positive definite, satisfying the triangle
/// inequality (else std::invalid_argument / std::domain_error naming `arg`). For the block-diagonal form eq:I3 with I_xx
/// the largest moment, R_p = R_x(p) with p = atan2(2 I_yz, I_yy - I_zz) / 2 (eq:p; equal to the
/// paper's arctan form when I_yy > I_zz). Otherwise the eigenvectors, ordered by descending
/// moment, with each column's sign chosen so that R_p is as close to the identity as possible.
inline PrincipalAxes principal_axes(const Eigen::Matrix3d& inertia, const char* fn = "principal_axes",
                                    const char* arg = "inertia") {
  detail::require_symmetric(fn, arg, inertia);
  PrincipalAxes out;
  if (inertia(0, 1) == 0 && inertia(0, 2) == 0 && inertia(1, 0) == 0 && inertia(2, 0) == 0) {
    const double p = 0.5 * std::atan2(2 * inertia(1, 2), inertia(1, 1) - inertia(2, 2));  // eq:p
    const double c = std::cos(p), s = std::sin(p);
    const double jy = c * c * inertia(1, 1) + 2 * c * s * inertia(1, 2) + s * s * inertia(2, 2);
    const double jz = s * s * inertia(1, 1) - 2 * c * s * inertia(1, 2) + c * c * inertia(2, 2);
    if (inertia(0, 0) >= jy) {
      out.rotation = rotation_x(p);
      out.moments = Eigen::Vector3d(inertia(0, 0), jy, jz);
      out.angle = p;
      out.about_x = true;
      detail::require_physical_moments(fn, arg, out.moments);
      return out;
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia);
  for (int k = 0; k < 3; ++k) {
    out.moments[k] = eig.eigenvalues()[2 - k];
    out.rotation.col(k) = eig.eigenvectors().col(2 - k);
    if (out.rotation(k, k) < 0) out.rotation.col(k) *= -1;
  }
  if (out.rotation.determinant() < 0) {
    int weakest = 0;
    for (int k = 1; k < 3; ++k) {
      if (std::abs(out.rotation(k, k)) < std::abs(out.rotation(weakest, weakest))) weakest = k;
    }
    out.rotation.col(weakest) *= -1;
  }
  detail::require_physical_moments(fn, arg, out.moments);
  return out;
}

}  // namespace divecore

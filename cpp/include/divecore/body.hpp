/// @file body.hpp The athlete as a tree of rigid segments: C_i, the tensor of inertia I and the momentum shift A.
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "precondition.hpp"
#include "rotation.hpp"
#include "segment.hpp"

namespace divecore {

/// Largest number of shape coordinates and of segments: shapes and poses live on the stack.
inline constexpr int kMaxShape = 8;
inline constexpr int kMaxSegments = 16;

/// The shape: one angle (radians) per joint coordinate, e.g. (alpha_l, alpha_r).
using Shape = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxShape, 1>;

/// Shape-dependent placement of every segment in the overall body frame F_C.
struct Pose {
  int segments = 0;
  std::array<Eigen::Matrix3d, kMaxSegments> rotation;  ///< R_i (R_b = 1)
  std::array<Eigen::Vector3d, kMaxSegments> centre;    ///< C_i, with sum_i m_i C_i = 0
};

/// A coupled-rigid-body model (sec:model). Segments form a tree rooted at the reference segment
/// (index 0, the trunk), listed parents before children. The body frame F_C is the trunk's frame
/// with its origin at the overall centre of mass.
///
/// Invariant: masses are positive, every inertia is symmetric positive definite and satisfies the
/// triangle inequality, every shape coordinate drives at least one joint.
class Body {
 public:
  Body(std::vector<Segment> segments, std::vector<std::string> coordinates)
      : segments_(std::move(segments)), coordinates_(std::move(coordinates)) {
    validate();
    for (const auto& s : segments_) mass_ += s.mass;
  }

  /// The paper's three-segment model of Frohlich's athlete (app:modelparameters): trunk with head
  /// and legs, left arm, right arm; shape (alpha_l, alpha_r), R_l = R_x(alpha_l), R_r = R_x(-alpha_r).
  static Body frohlich() {
    Segment trunk{"trunk", 66.319, Eigen::Vector3d(14.204, 13.867, 0.612).asDiagonal(), -1,
                  Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 1, -1};
    const Eigen::Matrix3d arm_inertia = Eigen::Vector3d(0.176, 0.176, 0.005).asDiagonal();
    const Eigen::Vector3d shoulder_on_arm(0, 0, 0.3647);
    Segment left{"left_arm", 4.660, arm_inertia, 0, Eigen::Vector3d(0, 0.2, 0.5196),
                 shoulder_on_arm, Eigen::Vector3d::UnitX(), 1, 0};
    Segment right{"right_arm", 4.660, arm_inertia, 0, Eigen::Vector3d(0, -0.2, 0.5196),
                  shoulder_on_arm, Eigen::Vector3d::UnitX(), -1, 1};
    return Body({trunk, left, right}, {"alpha_l", "alpha_r"});
  }

  const std::vector<Segment>& segments() const { return segments_; }
  const std::vector<std::string>& coordinates() const { return coordinates_; }
  int shape_dimension() const { return static_cast<int>(coordinates_.size()); }
  double mass() const { return mass_; }  ///< M

  /// R_i and C_i for a shape: the joint condition eq:jointcond solved with sum m_i C_i = 0 (eq:Cb).
  Pose pose(const Shape& shape) const {
    check_shape("Body::pose", shape, "shape");
    Pose p;
    p.segments = static_cast<int>(segments_.size());
    std::array<Eigen::Vector3d, kMaxSegments> x;  // centre of mass relative to the trunk's
    Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
    for (int i = 0; i < p.segments; ++i) {
      const Segment& s = segments_[i];
      if (s.parent < 0) {
        p.rotation[i].setIdentity();
        x[i].setZero();
      } else {
        const Eigen::Matrix3d& rp = p.rotation[s.parent];
        p.rotation[i] = rp * rotation_about(s.axis, s.direction * shape[s.coordinate]);
        x[i] = x[s.parent] + rp * s.joint_on_parent - p.rotation[i] * s.joint_on_self;
      }
      first_moment += s.mass * x[i];
    }
    const Eigen::Vector3d shift = first_moment / mass_;
    for (int i = 0; i < p.segments; ++i) p.centre[i] = x[i] - shift;
    return p;
  }

  /// The tensor of inertia I = sum_i R_i I~_i R_i^t + m_i (|C_i|^2 1 - C_i C_i^t)  (eq:I).
  Eigen::Matrix3d inertia(const Shape& shape) const { return inertia(pose(shape)); }

  /// The momentum shift A = sum_i m_i C_i x dC_i/dt + R_i I~_i Omega_i  (eq:A), for the shape
  /// velocity `rate` (rad/s). A is linear in the rate.
  Eigen::Vector3d momentum_shift(const Shape& shape, const Shape& rate) const {
    check_shape("Body::momentum_shift", rate, "rate");
    return momentum_shift(pose(shape), rate);
  }

  /// I and A together, from one pose (what the equations of motion eq:eom need).
  std::pair<Eigen::Matrix3d, Eigen::Vector3d> inertia_and_momentum_shift(const Shape& shape, const Shape& rate) const {
    check_shape("Body::inertia_and_momentum_shift", rate, "rate");
    const Pose p = pose(shape);
    return {inertia(p), momentum_shift(p, rate)};
  }

  /// eq:I for a pose computed before.
  Eigen::Matrix3d inertia(const Pose& p) const {
    Eigen::Matrix3d total = Eigen::Matrix3d::Zero();
    for (int i = 0; i < p.segments; ++i) {
      const Eigen::Vector3d& c = p.centre[i];
      total += p.rotation[i] * segments_[i].inertia * p.rotation[i].transpose() +
               segments_[i].mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
    }
    return total;
  }

  /// eq:A for a pose computed before.
  Eigen::Vector3d momentum_shift(const Pose& p, const Shape& rate) const {
    std::array<Eigen::Vector3d, kMaxSegments> omega;  // angular velocity relative to the trunk, in F_C
    std::array<Eigen::Vector3d, kMaxSegments> xdot;   // d/dt of the centre relative to the trunk's
    Eigen::Vector3d momentum = Eigen::Vector3d::Zero();
    for (int i = 0; i < p.segments; ++i) {
      const Segment& s = segments_[i];
      if (s.parent < 0) {
        omega[i].setZero();
        xdot[i].setZero();
      } else {
        const Eigen::Matrix3d& rp = p.rotation[s.parent];
        omega[i] = omega[s.parent] + rp * s.axis * (s.direction * rate[s.coordinate]);
        xdot[i] = xdot[s.parent] + omega[s.parent].cross(rp * s.joint_on_parent) -
                  omega[i].cross(p.rotation[i] * s.joint_on_self);
      }
      momentum += s.mass * xdot[i];
    }
    const Eigen::Vector3d drift = momentum / mass_;
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    for (int i = 0; i < p.segments; ++i) {
      const Segment& s = segments_[i];
      const Eigen::Matrix3d& r = p.rotation[i];
      a += s.mass * p.centre[i].cross(xdot[i] - drift) + r * (s.inertia * (r.transpose() * omega[i]));
    }
    return a;
  }

 private:
  void check_shape(const char* fn, const Shape& shape, const char* arg) const {
    DIVECORE_REQUIRE(shape.size() == shape_dimension(), fn,
                    std::string(arg) + " has " + std::to_string(shape.size()) + " coordinates, the body has " +
                        std::to_string(shape_dimension()));
    for (int k = 0; k < shape.size(); ++k) detail::require_finite(fn, arg, shape[k]);
  }

  void validate() {
    const char* fn = "Body";
    const int n = static_cast<int>(segments_.size());
    DIVECORE_REQUIRE(n >= 1 && n <= kMaxSegments, fn,
                    "a body has 1 to " + std::to_string(kMaxSegments) + " segments, got " + std::to_string(n));
    DIVECORE_REQUIRE(static_cast<int>(coordinates_.size()) <= kMaxShape, fn,
                    "a body has at most " + std::to_string(kMaxShape) + " shape coordinates");
    std::vector<int> used(coordinates_.size(), 0);
    for (int i = 0; i < n; ++i) {
      Segment& s = segments_[i];
      const std::string who = "segment '" + s.name + "'";
      DIVECORE_REQUIRE(std::isfinite(s.mass) && s.mass > 0, fn, who + ": mass must be positive and finite");
      DIVECORE_REQUIRE(s.inertia.allFinite(), fn, who + ": inertia must be finite");
      DIVECORE_REQUIRE((s.inertia - s.inertia.transpose()).norm() <= 1e-12 * s.inertia.norm(), fn,
                      who + ": inertia must be symmetric");
      const Eigen::Vector3d moments = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(s.inertia).eigenvalues();
      DIVECORE_REQUIRE(moments.minCoeff() > 0, fn, who + ": inertia must be positive definite");
      const double slack = 1e-12 * moments.sum();
      DIVECORE_REQUIRE(moments[2] <= moments[0] + moments[1] + slack, fn,
                      who + ": principal moments violate the triangle inequality");
      if (i == 0) {
        DIVECORE_REQUIRE(s.parent == -1, fn, "segment 0 is the reference segment and has parent -1");
        continue;
      }
      DIVECORE_REQUIRE(s.parent >= 0 && s.parent < i, fn, who + ": the parent must be listed before the segment");
      DIVECORE_REQUIRE(s.coordinate >= 0 && s.coordinate < static_cast<int>(coordinates_.size()), fn,
                      who + ": joint coordinate index out of range");
      DIVECORE_REQUIRE(s.joint_on_parent.allFinite() && s.joint_on_self.allFinite(), fn,
                      who + ": joint vectors must be finite");
      DIVECORE_REQUIRE(s.axis.allFinite() && s.axis.norm() > 0, fn, who + ": joint axis must be a non-zero vector");
      DIVECORE_REQUIRE(s.direction == 1 || s.direction == -1, fn, who + ": direction must be +1 or -1");
      s.axis.normalize();
      ++used[s.coordinate];
    }
    for (std::size_t k = 0; k < used.size(); ++k) {
      DIVECORE_REQUIRE(used[k] > 0, fn, "shape coordinate '" + coordinates_[k] + "' drives no joint");
    }
  }

  std::vector<Segment> segments_;
  std::vector<std::string> coordinates_;
  double mass_ = 0;
};

}  // namespace divecore

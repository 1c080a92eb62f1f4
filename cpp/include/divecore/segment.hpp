/// @file segment.hpp One rigid segment of the athlete and the joint that hangs it on its parent.
#pragma once

#include <Eigen/Core>
#include <string>

namespace divecore {

/// A rigid segment B_i (sec:model). Its frame F_i has its origin at the segment's centre of mass.
///
/// The joint to the parent turns B_i by R_i = R_parent * Rot(axis, direction * shape[coordinate])
/// relative to the parent; the reference segment (parent = -1, the trunk B_b) has R_b = 1 and no
/// joint. Joint vectors are constant in their own segment's frame: joint_on_parent is
/// J~_parent^i (from the parent's centre of mass to the joint, in F_parent), joint_on_self is
/// J~_i^parent (from this centre of mass to the joint, in F_i). Units: kg, m, kg m^2.
struct Segment {
  std::string name;
  double mass = 0;                                      ///< m_i > 0
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();    ///< I~_i about the centre of mass, in F_i
  int parent = -1;                                      ///< index of the parent segment, -1 for the reference
  Eigen::Vector3d joint_on_parent = Eigen::Vector3d::Zero();  ///< J~_parent^i
  Eigen::Vector3d joint_on_self = Eigen::Vector3d::Zero();    ///< J~_i^parent
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();      ///< joint axis in F_parent (unit)
  double direction = 1;                                 ///< +1 or -1: sense of the joint angle
  int coordinate = -1;                                  ///< the shape coordinate driving the joint
};

}  // namespace divecore

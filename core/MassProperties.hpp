#pragma once
/// \file
/// \brief Exact volume, centroid and inertia tensor of polyhedra and spheres (per unit density),
/// principal moments and axes, and the change to the principal frame.

#include <Eigen/Dense>

#include "core/ConvexPolyhedron.hpp"

namespace oredem {

/// \brief Mass properties per unit density (multiply volume and inertia by the density).
struct MassProperties {
  double volume = 0;                              ///< m3
  Vec3 centroid;                                  ///< m
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< about the centroid, input axes, m5
};

/// \brief Principal moments (ascending) and axes (columns of a proper rotation, det = +1).
struct PrincipalAxes {
  Vec3 moments;
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
};

/// \brief Exact mass properties of a closed polyhedron (divergence theorem over the fan
/// triangulation of each face; tetrahedra against an interior reference point).
MassProperties mass_properties(const ConvexPolyhedron& poly);

/// \brief Mass properties of a sphere of radius r centred at the origin.
MassProperties sphere_mass_properties(double radius);

/// \brief Principal moments and a right-handed frame of principal axes of an inertia tensor.
PrincipalAxes principal_axes(const Eigen::Matrix3d& inertia);

// to_principal_frame (declared in core/ConvexPolyhedron.hpp, beside PrincipalFrameChange, so that
// device-compiled code can call it without Eigen's headers) is defined in MassProperties.cpp.

/// \brief Quaternion of a proper rotation matrix.
Quat quat_from_matrix(const Eigen::Matrix3d& rotation);

}  // namespace oredem

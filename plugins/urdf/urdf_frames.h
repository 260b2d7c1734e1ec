// Rotations between URDF's conventions and Sinew's (no Simbody here).
#pragma once

#include <array>

#include "spec/model_spec.h"

namespace sinew::urdf {

using Mat3 = std::array<std::array<double, 3>, 3>;

/// The rotation matrix of a unit quaternion (x, y, z, w), as urdfdom stores a
/// pose's rotation (urdf::Rotation; its rpy is fixed-axis X-Y-Z, R = Rz Ry Rx).
Mat3 rotationFromQuaternion(double x, double y, double z, double w);

/// Body-fixed X-Y-Z Euler angles (FrameSpec::orientation, R = Rx(a) Ry(b) Rz(c))
/// of a rotation matrix: their product gives R back to rounding everywhere,
/// including at and near b = +-90 deg.
Vec3d bodyFixedXYZ(const Mat3& R);

/// R I R^T for a symmetric inertia {Ixx, Iyy, Izz, Ixy, Ixz, Iyz}.
std::array<double, 6> rotateInertia(const Mat3& R, const std::array<double, 6>& inertia);

/// Three unit vectors (a, b, a x b), right-handed and orthonormal, the first
/// along `axis` (need not be unit length, must be non-zero).
std::array<Vec3d, 3> frameAlong(const Vec3d& axis);

}  // namespace sinew::urdf

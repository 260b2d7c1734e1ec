// Rotations of plain-data frames (FrameSpec), without Simbody: for importers and
// plan editing that turn or compose frames before a model is built.
#pragma once

#include <array>

#include "spec/model_spec.h"

namespace sinew {

using Mat3 = std::array<std::array<double, 3>, 3>;

Mat3 multiply(const Mat3& a, const Mat3& b);
Mat3 transpose(const Mat3& a);
/// a v
Vec3d times(const Mat3& a, const Vec3d& v);
/// Rotation by `angle` (rad) about `axis` (Rodrigues; `axis` need not be unit length).
Mat3 axisRotation(const Vec3d& axis, double angle);
/// The model's frame orientation: body-fixed X-Y-Z, R = Rx(o0) Ry(o1) Rz(o2) (model_spec.h).
Mat3 frameRotation(const Vec3d& orientation);
/// Inverse of frameRotation: the body-fixed X-Y-Z angles of `r`; at gimbal lock the whole of a + c goes into the first angle.
Vec3d frameOrientation(const Mat3& r);

}  // namespace sinew

// Shortest paths over a cylinder and a sphere (OpenSim's WrapCylinder and
// WrapSphere), in the surface's own frame W: a cylinder's axis is z through the
// origin; a sphere is centred at the origin.
//
// The wrapped path P -> T1 -> (arc on the surface) -> T2 -> S is the shortest one
// that goes round the surface the chosen way: a helix on the cylinder (a
// straight line once the cylinder is unrolled), a great-circle arc on the
// sphere. Being shortest, its length is stationary in T1 and T2, so its
// derivative is that of |P - T1| + |T2 - S| with T1, T2 held on the surface: the
// moment arms stay exact with the tangent points treated as points of W's body
// (wraps in a row add their tangent points' own motion: path_points.h).
#pragma once

#include "model/simbody.h"

namespace sinew {

/// OpenSim's quadrant: the half-space of W the path must wrap over
/// (axis 0, 1, 2 for x, y, z; sign +1 or -1), or none (axis -1: either side).
struct WrapQuadrant {
    int axis = -1;
    int sign = 0;
};
/// "all", "+x", "-x", "+y", "-y", "+z", "-z".
WrapQuadrant parseQuadrant(const std::string& quadrant);

struct WrapResult {
    bool wrapped = false;
    SimTK::Vec3 t1, t2;  ///< tangent points in W (m)
    double arc = 0.0;    ///< length of the path on the surface between them (m)
};

/// Wraps segment P-S (in W) over the cylinder of `radius` and `length` (along z,
/// centred). No wrap when P or S is inside the radius; without a quadrant, when
/// the straight segment clears the cylinder; with one, when it clears it on the
/// quadrant's side. The way round is the shorter one that passes over the
/// quadrant's side. The contact must reach within the cylinder's length.
WrapResult wrapCylinder(const SimTK::Vec3& p, const SimTK::Vec3& s, double radius, double length, WrapQuadrant q);

/// Wraps segment P-S (in W) over the sphere of `radius`, in the plane through P,
/// S and the centre, with the same rules as the cylinder.
WrapResult wrapSphere(const SimTK::Vec3& p, const SimTK::Vec3& s, double radius, WrapQuadrant q);

}  // namespace sinew

// Wrapping over a cylinder and a sphere as OpenSim 4.6 does it (WrapCylinder,
// WrapSphere), in the surface's own frame W: a cylinder's axis is z through the
// origin; a sphere is centred at the origin.
//
// The sphere's path P -> T1 -> (great-circle arc) -> T2 -> S is the shortest one
// round the chosen side. The cylinder's is OpenSim's, which is not the shortest
// helix: the tangent points are on the right tangent lines across the axis, but
// their heights along it come from the plane through P, S and an apex on the
// surface (WrapCylinder::wrapLine), then, only when the muscle has more than one
// wrap, are slid until P-T1 and T2-S meet the spiral within 0.1 degrees
// (_make_spiral_path, _adjust_tangent_point). The moment arms are OpenSim's
// (MomentArmSolver: unit tension along the path, the tangent points as points
// of the surface's body), which equal -dL/dq only where that path is shortest.
#pragma once

#include <cmath>

#include "model/simbody.h"

namespace sinew {

/// OpenSim's quadrant: the half-space of W the path must wrap over
/// (axis 0, 1, 2 for x, y, z; sign +1 or -1), or none (axis -1: either side).
struct WrapQuadrant {
    int axis = -1;
    int sign = 0;
};
constexpr double kTwoPi = 2.0 * M_PI;

/// An angle (rad) brought into [0, 2 pi): the sweep of an arc between two angles.
inline double wrapAngle(double a) {
    a = std::fmod(a, kTwoPi);
    return a < 0 ? a + kTwoPi : a;
}

/// "all", "+x", "-x", "+y", "-y", "+z", "-z".
WrapQuadrant parseQuadrant(const std::string& quadrant);

/// What a wrap did to a stretch (OpenSim's WrapObject::WrapAction): a
/// mandatory wrap (the straight stretch cuts the surface) is taken on the first
/// stretch that has one; otherwise the wrap bends the stretch it lengthens least.
enum class WrapStatus { NoWrap, InsideRadius, Wrapped, Mandatory };

struct WrapResult {
    bool wrapped = false;
    SimTK::Vec3 t1, t2;  ///< tangent points in W (m)
    double arc = 0.0;    ///< length of the path on the surface between them (m)
    WrapStatus status = WrapStatus::NoWrap;
};

/// Wraps segment P-S (in W) over the cylinder of `radius` and `length` (along z,
/// centred), by OpenSim's WrapCylinder::wrapLine. No wrap when P or S is inside
/// the radius; without a quadrant, unless the straight segment cuts the
/// infinite cylinder; with one, when P or S is on the quadrant's side and the
/// segment neither cuts the cylinder nor passes it on the other side. Both
/// tangent points beyond the cylinder's length: no wrap. `adjustTangents`
/// (OpenSim does it for a muscle with more than one wrap) slides them towards
/// tangency with the spiral.
WrapResult wrapCylinder(const SimTK::Vec3& p, const SimTK::Vec3& s, double radius, double length, WrapQuadrant q,
                        bool adjustTangents = false);

/// Wraps segment P-S (in W) over the sphere of `radius`, in the plane through P,
/// S and the centre, with the same rules as the cylinder.
WrapResult wrapSphere(const SimTK::Vec3& p, const SimTK::Vec3& s, double radius, WrapQuadrant q);

}  // namespace sinew

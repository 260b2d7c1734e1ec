// The shortest path over an ellipsoid (OpenSim's WrapEllipsoid), in the
// surface's frame W: the ellipsoid x^2/a^2 + y^2/b^2 + z^2/c^2 = 1, centred at
// W's origin with its axes along W's.
//
// OpenSim's rules decide WHEN it wraps (WrapEllipsoid::wrapLine): not when P or
// S is inside, nor when P and S lie in almost the same direction from the
// centre, nor when the straight segment P-S does not pass through the
// ellipsoid (a quadrant does not change that, unlike cylinders). The path
// itself is not OpenSim's planar curve: it is the shortest one going round the
// chosen way, P -> T1 -> geodesic -> T2 -> S, with the straight parts tangent
// to the geodesic (surface_geodesic.h), so its length is stationary in T1, T2
// and the moment arms are exact with the tangent points treated as points of
// W's body, as for cylinders and spheres (wrap_geometry.h).
#pragma once

#include "path/wrap_geometry.h"

namespace sinew {

/// Wraps segment P-S (in W) over the ellipsoid of semi-axes `radii` (m, all
/// > 0). The way round is OpenSim's side: that of c1, the surface point
/// nearest the middle of the chord ("midpoint" method), moved onto the
/// quadrant's side by flipping its coordinate if it is not there. On c1's side
/// the geodesic is started from the planar curve in the plane through P, S and
/// c1, and kept only if no longer than it; round the far side (c1 flipped) it
/// is followed from the sphere of the smallest radius as the radii grow. If no
/// geodesic is found, the planar curve is the result (finite, but not
/// stationary: moment arms then inexact).
WrapResult wrapEllipsoid(const SimTK::Vec3& p, const SimTK::Vec3& s, const SimTK::Vec3& radii, WrapQuadrant q);

/// The planar curve wrapEllipsoid starts from (in the plane through P, S and
/// c1, round c1's side, like OpenSim's "midpoint" method), under the same
/// rules. For comparisons; not stationary.
WrapResult wrapEllipsoidPlanar(const SimTK::Vec3& p, const SimTK::Vec3& s, const SimTK::Vec3& radii,
                               WrapQuadrant q);

}  // namespace sinew

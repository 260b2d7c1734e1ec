// A path threaded through a ring (OpenSim's WrapTorus), in the surface's frame
// W: the torus of tube radius r round the circle of radius R > r in W's x-y
// plane, centred at W's origin (OpenSim's inner_radius r, outer_radius R).
//
// OpenSim (WrapTorus::wrapLine) finds the point C of the ring's centre circle
// nearest the line P-S (on the quadrant's side of W, or no wrap) and wraps the
// path over a cylinder of radius r through C along the circle, constrained to
// its side facing the ring's axis: the path goes through the hole, over the
// tube's inner side. Sinew takes the same decision with the same cylinder
// (whether it wraps, and which way round the tube), then replaces the
// cylinder's path by the shortest one over the torus itself, P -> T1 ->
// geodesic on the tube -> T2 -> S with tangent straight parts
// (surface_geodesic.h): stationary in T1, T2, so moment arms are exact with
// the tangent points treated as points of W's body. If that geodesic cannot be
// found, the cylinder's path is kept (finite, not stationary).
#pragma once

#include "path/wrap_geometry.h"

namespace sinew {

/// Wraps segment P-S (in W) through the torus of tube radius `tubeRadius` (r)
/// and centre-circle radius `ringRadius` (R > r), both in m. `q` restricts the
/// nearest centre-circle point C to its side (C has z = 0, which OpenSim counts
/// as positive: "+z" is "all" and "-z" never wraps).
WrapResult wrapTorus(const SimTK::Vec3& p, const SimTK::Vec3& s, double tubeRadius, double ringRadius,
                     WrapQuadrant q);

/// OpenSim's construction alone: the wrap over the local cylinder, its tangent
/// points in W. No wrap under the same rules. For comparisons.
WrapResult wrapTorusCylinder(const SimTK::Vec3& p, const SimTK::Vec3& s, double tubeRadius, double ringRadius,
                             WrapQuadrant q);

}  // namespace sinew

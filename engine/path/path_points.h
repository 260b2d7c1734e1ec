// The active points of a musculotendon path at a pose, and the directions
// along which the path's tension acts on them. Shared by the geometry
// workspace (lengths, moment arms) and the force element (body forces), so
// that the force applied is exactly T times the moment arms computed.
#pragma once

#include <vector>

#include "model/model_impl.h"

namespace sinew {

/// A driven segment's frame S in its host H: s_H = A p_S + b, ds_H/dq = dA p_S + db.
struct DrivenPose {
    SimTK::Mat33 A, dA;
    SimTK::Vec3 b, db;
};
DrivenPose calcDrivenPose(const DrivenFrame& frame, double q);

/// One active path point at a pose.
struct ActivePoint {
    int body;               ///< Simbody body carrying it
    SimTK::Vec3 station;    ///< location in that body (m)
    SimTK::Vec3 p_G;        ///< location in ground
    SimTK::Vec3 ds_G;       ///< derivative of its own location along `coordinate`, in ground
    int coordinate;         ///< coordinate its location depends on (moving or driven point), or -1
    int pathIndex = -1;     ///< index of the path point it is; a tangent point takes its predecessor's
    int wrap = -1;          ///< the wrap that made it a tangent point, or -1
    /// >= 0: the path goes from here to the next point over a wrap surface, this
    /// long (m), instead of straight; that stretch moves rigidly with the surface.
    double arcToNext = -1.0;
    /// An extra derivative term, not a point of the path: it only adds
    /// `direction` . dp/dq (p moving as described above) to dL/dq, and the
    /// tension pulls it with -T `direction`. Extra terms follow the path's points.
    bool extra = false;
    SimTK::Vec3 direction{0};
};

/// Body poses and coordinate values a path is evaluated at.
struct PoseView {
    const double* q;                 ///< independent coordinates
    const SimTK::Mat33* R_GB;        ///< per body
    const SimTK::Vec3* p_GB;         ///< per body
    const DrivenPose* driven;        ///< per driven frame
};

/// Fills `out` with the active points of `path` (conditional points outside
/// their range left out; moving points clamped to their coordinate's range),
/// then applies the path's wraps in order: each wrap bends the one stretch
/// between consecutive points in its range that it lengthens least (OpenSim's
/// GeometryPath::applyWrapObjects), inserting its two tangent points.
///
/// A wrap's tangent points are a function of the stretch's ends P and S in the
/// surface's frame; the path is shortest in them for those ends, so they enter
/// the derivative as points of the surface's body. When a later wrap replaces
/// a tangent point's straight neighbour (two wraps in a row) the length is no
/// longer stationary in it: with u the unit vectors from the tangent point T to
/// its neighbour as wrapped and as it finally is, dL/dT = u_wrapped - u_final
/// (along the surface). Its motion relative to the surface, dT = J_P dP + J_S dS
/// (J from central differences of the wrap's geometry alone), is then appended
/// as extra terms: J_P^T h at P moving with P, and minus that at P moving with
/// the surface's body (likewise for S; a P that is itself a tangent point passes
/// it on to its own wrap). Paths without chained wraps get no extra terms.
void collectActivePoints(const MusculotendonPath& path, const PoseView& pose, std::vector<ActivePoint>& out);

/// Length of the path through `points`, and for each point g_i = e_{i-1} - e_i,
/// the sum of the unit vectors of its two segments (dL/dp_i; zero-length
/// segments contribute 0). The tension T pulls point i with force -T g_i. A
/// stretch over a wrap surface counts its arc length and has no direction: it
/// moves rigidly with its surface, and the path is shortest, so its tangent
/// points contribute only through their straight neighbours.
double pathLength(const std::vector<ActivePoint>& points);
double pathLengthAndDirections(const std::vector<ActivePoint>& points, std::vector<SimTK::Vec3>& g);

}  // namespace sinew

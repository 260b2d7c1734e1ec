// The active points of a musculotendon path at a pose, and the directions
// along which the path's tension acts on them. Shared by the geometry
// workspace (lengths, moment arms) and the force element (body forces), so
// that the force applied is exactly T times the moment arms computed.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "model/model_impl.h"
#include "path/musculotendon_path.h"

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
    SimTK::Vec3 p_G;        ///< location in ground (where the tension pulls it)
    /// Where the path's straight stretches meet it (m, ground): p_G, except for
    /// a tangent point that a later round of wrapping moved after OpenSim had
    /// first read its location in ground, which OpenSim then keeps (applyWraps).
    SimTK::Vec3 seen_G;
    SimTK::Vec3 ds_G;       ///< derivative of its own location along `coordinate`, in ground
    int coordinate;         ///< coordinate its location depends on (moving or driven point), or -1
    int pathIndex = -1;     ///< index of the path point it is; a tangent point takes its predecessor's
    int wrap = -1;          ///< the wrap that made it a tangent point, or -1
    /// >= 0: the path goes from here to the next point over a wrap surface, this
    /// long (m), instead of straight; that stretch moves rigidly with the surface.
    double arcToNext = -1.0;
};

/// Body poses and coordinate values a path is evaluated at.
struct PoseView {
    const double* q;                 ///< independent coordinates
    const SimTK::Mat33* R_GB;        ///< per body
    const SimTK::Vec3* p_GB;         ///< per body
    const DrivenPose* driven;        ///< per driven frame
};

/// Scratch of the wrapping (the order wraps are applied in, their status, and
/// OpenSim's first-read tangent point locations), owned by the caller (a
/// GeometryWorkspace, or a cache entry of the State for the force elements) so
/// that evaluations allocate nothing once warm and share nothing between threads.
struct WrapScratch {
    std::vector<int> order;
    std::vector<WrapStatus> status;
    std::vector<std::array<std::optional<SimTK::Vec3>, 2>> seen;
};

/// What one path evaluation needs besides the poses: its active points, their
/// directions (pathLengthAndDirections) and the wrapping scratch.
struct PathScratch {
    std::vector<ActivePoint> points;
    std::vector<SimTK::Vec3> directions;
    WrapScratch wraps;
};

/// Fills `out` with the active points of `path` (conditional points outside
/// their range left out; moving points clamped to their coordinate's range),
/// then applies the path's wraps as OpenSim's GeometryPath::applyWrapObjects
/// does: each wrap bends the first stretch between consecutive points of its
/// range that the straight path cuts (a mandatory wrap), else the one it
/// lengthens least, inserting its two tangent points; with several wraps, up
/// to 8 rounds of taking each out and applying it again to what the others
/// left, until the length changes by less than 0.5 mm.
///
/// The tangent points are points of the surface's body, as OpenSim's
/// MomentArmSolver takes them: the moment arms are those of unit tension along
/// the straight stretches (wrap_geometry.h).
///
/// With several wraps, OpenSim's lengths and directions use each tangent
/// point's location in ground as it was when first read (Point caches it for
/// the pose; PathWrapPoint::setLocation does not invalidate it), while the
/// wrapping itself and the point of application use its current location:
/// ActivePoint::seen_G and p_G.
void collectActivePoints(const MusculotendonPath& path, const PoseView& pose, std::vector<ActivePoint>& out,
                         WrapScratch& scratch);

/// Length of the path through `points` (straight stretches between their
/// seen_G), and for each point g_i = e_{i-1} - e_i, the sum of the unit vectors
/// of its two segments (zero-length segments, and segments between two points
/// fixed on one body, contribute 0, as in OpenSim's GeometryPath::produceForces).
/// The tension T pulls point i with force -T g_i. A stretch over a wrap surface
/// counts its arc length and has no direction: OpenSim's unit tension pulls the
/// tangent points only along their straight neighbours.
double pathLength(const std::vector<ActivePoint>& points);
double pathLengthAndDirections(const std::vector<ActivePoint>& points, std::vector<SimTK::Vec3>& g);

}  // namespace sinew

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
};

/// Body poses and coordinate values a path is evaluated at.
struct PoseView {
    const double* q;                 ///< independent coordinates
    const SimTK::Mat33* R_GB;        ///< per body
    const SimTK::Vec3* p_GB;         ///< per body
    const DrivenPose* driven;        ///< per driven frame
};

/// Fills `out` with the active points of `path` (conditional points outside
/// their range left out; moving points clamped to their coordinate's range).
void collectActivePoints(const MusculotendonPath& path, const PoseView& pose, std::vector<ActivePoint>& out);

/// Length of the path through `points`, and for each point g_i = e_{i-1} - e_i,
/// the sum of the unit vectors of its two segments (dL/dp_i; zero-length
/// segments contribute 0). The tension T pulls point i with force -T g_i.
double pathLengthAndDirections(const std::vector<ActivePoint>& points, std::vector<SimTK::Vec3>& g);

}  // namespace sinew

// A brute-force shortest path over a smooth convex-enough surface, written
// independently of the engine's geodesic shooting, for checking it: the path
// P -> x_1 ... x_M -> S with every x_i on the surface is a polyline whose total
// length is minimised over all x_i (the first and last are free, so tangency is
// not assumed), by Gauss-Seidel sweeps of exact local Newton steps in each
// vertex's tangent plane, on meshes refined from 8 to `finest` surface points.
// The polyline's chords cut the surface, so its length converges like 1/M^2;
// the two finest meshes are Richardson-extrapolated.
#pragma once

#include <functional>
#include <vector>

#include "model/simbody.h"

namespace sinew::test {

struct SearchSurface {
    /// A vector along the outward normal at a surface point x, and its
    /// derivative along v (both for the constrained Newton step).
    std::function<SimTK::Vec3(const SimTK::Vec3&)> w;
    std::function<SimTK::Vec3(const SimTK::Vec3&, const SimTK::Vec3&)> dw;
    /// A point of the surface near x (any smooth retraction).
    std::function<SimTK::Vec3(const SimTK::Vec3&)> retract;
};

struct SearchResult {
    double length = 0;            ///< extrapolated total length P -> S (m)
    double finestLength = 0;      ///< on the finest mesh
    std::vector<SimTK::Vec3> points;  ///< the finest mesh's surface points
};

/// `seed`: at least two surface points from near T1 to near T2, in order, on the
/// way round to be searched.
SearchResult searchShortestPath(const SearchSurface& surface, const SimTK::Vec3& p, const SimTK::Vec3& s,
                                const std::vector<SimTK::Vec3>& seed, int finest = 128);

}  // namespace sinew::test

// A musculotendon path compiled for evaluation: each point bound to the
// Simbody body that carries it, with what makes it conditional or moving.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "math/scalar_function.h"
#include "model/model.h"
#include "model/simbody.h"
#include "path/wrap_geometry.h"

namespace sinew {

/// One path point, ready to evaluate.
struct CompiledPathPoint {
    enum class Kind { Fixed, Moving, Driven };
    Kind kind = Kind::Fixed;
    SimTK::MobilizedBodyIndex body;      ///< the Simbody body that carries it
    SimTK::Vec3 station{0};              ///< Fixed: location in body; Driven: location in the driven segment
    int drivenFrame = -1;                ///< Driven: index of the DrivenFrame
    int locationCoordinate = -1;         ///< Moving/Driven: coordinate the location depends on
    std::array<std::shared_ptr<const ScalarFunction>, 3> moving;  ///< Moving: x, y, z (m)
    double clampMin = 0, clampMax = 0;   ///< Moving: the coordinate's range
    // Conditional ("wrapping point", Delp 1990): active while
    // activeMin <= q[activeCoordinate] <= activeMax (range widened by 1e-5, OpenSim).
    int activeCoordinate = -1;
    double activeMin = 0, activeMax = 0;
    // A point that names a dependent (coupled) coordinate d = g(c) follows d's
    // value (OpenSim reads the coordinate itself, whatever drives it): the
    // coordinate above is then the independent c and this is g, null otherwise.
    // Moving: the location is x(clamp(g(c))), its derivative along c x'(g) g'(c).
    std::shared_ptr<const ScalarFunction> activeCoupling;
    std::shared_ptr<const ScalarFunction> locationCoupling;

    /// The value of the coordinate the point's activity follows at independent value q.
    double activeValue(double q) const { return activeCoupling ? activeCoupling->value(q) : q; }
};

/// A wrap surface a path may bend over (OpenSim's PathWrap of a WrapCylinder,
/// WrapSphere, WrapEllipsoid or WrapTorus).
struct CompiledWrap {
    enum class Kind { Cylinder, Sphere, Ellipsoid, Torus };
    Kind kind = Kind::Cylinder;
    SimTK::MobilizedBodyIndex body;      ///< the body carrying the surface
    SimTK::Transform X_BW;               ///< the surface frame W in the body
    double radius = 0, length = 0;       ///< m (length: cylinder only)
    SimTK::Vec3 dimensions{0};           ///< m, ellipsoid: semi-axes
    double innerRadius = 0, outerRadius = 0;  ///< m, torus: tube and centre-circle radii
    WrapQuadrant quadrant;
    int rangeBegin = 0, rangeEnd = 0;    ///< 0-based indices of the path points it may act between, inclusive
    /// Cylinder: slide the tangent points to tangency with the spiral, as
    /// OpenSim does when the muscle has more than one wrap.
    bool adjustTangents = false;
};

struct MusculotendonPath {
    std::string muscle;
    std::vector<CompiledPathPoint> points;
    std::vector<CompiledWrap> wraps;     ///< applied in order
    int numPathWraps = 0;                ///< the muscle's wraps, inactive surfaces included (OpenSim counts them)
};

/// Binds every muscle's path points to bodies and computes which coordinates
/// each muscle spans, into model.paths, model.spanned and model.muscleByName.
void compileMusculotendonPaths(Model::Impl& model);

}  // namespace sinew

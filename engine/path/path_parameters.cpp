#include "path/path_parameters.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "model/model_impl.h"
#include "path/musculotendon_path.h"
#include "spec/model_error.h"

namespace sinew {

namespace {

// The point's spec, after checking both indices (ModelError naming what is wrong).
PathPointSpec& pathPoint(Model::Impl& m, int muscle, int point, std::string& element) {
    if (muscle < 0 || muscle >= static_cast<int>(m.spec.muscles.size()))
        throw ModelError(SourceLocation{m.spec.sourceFile, 0}, "",
                         "muscle index " + std::to_string(muscle) + " is not in 0.." +
                             std::to_string(static_cast<int>(m.spec.muscles.size()) - 1));
    MuscleSpec& ms = m.spec.muscles[muscle];
    if (point < 0 || point >= static_cast<int>(ms.path.size()))
        throw ModelError(ms.where, "muscle '" + ms.name + "'",
                         "path point index " + std::to_string(point) + " is not in 0.." +
                             std::to_string(static_cast<int>(ms.path.size()) - 1));
    PathPointSpec& p = ms.path[point];
    element = "muscle '" + ms.name + "' point '" + p.name + "'";
    return p;
}

}  // namespace

void recompilePathPoint(Model& model, int muscle, int point) {
    Model::Impl& m = model.updImpl();
    const PathPointSpec& ps = m.spec.muscles.at(muscle).path.at(point);
    CompiledPathPoint& cp = m.paths.at(muscle).points.at(point);
    // As compileMusculotendonPaths (musculotendon_path.cpp) compiles it; the
    // functions are made first, so that a refused one changes nothing.
    if (ps.kind == PathPointKind::Moving) {
        std::array<std::shared_ptr<const ScalarFunction>, 3> moving;
        try {
            for (int k = 0; k < 3; ++k) moving[k] = makeFunction(ps.moving[k]);
        } catch (const std::invalid_argument& e) {
            throw ModelError(ps.where, "muscle '" + m.spec.muscles[muscle].name + "' point '" + ps.name + "'", e.what());
        }
        cp.moving = std::move(moving);
    } else {
        cp.station = toVec3(ps.location);
    }
    ++m.parameterVersion;
}

void setPathPointLocation(Model& model, int muscle, int point, const Vec3d& location) {
    std::string element;
    PathPointSpec& p = pathPoint(model.updImpl(), muscle, point, element);
    if (p.kind == PathPointKind::Moving)
        throw ModelError(p.where, element,
                         "is a moving point: its location is a function of coordinate '" + p.coordinate +
                             "' (change its knots with setMovingPathPointKnots)");
    for (double v : location)
        if (!std::isfinite(v)) {
            char text[120];
            std::snprintf(text, sizeof text, "location must be finite, got [%g, %g, %g]", location[0], location[1],
                          location[2]);
            throw ModelError(p.where, element, text);
        }
    p.location = location;
    recompilePathPoint(model, muscle, point);
}

void setMovingPathPointKnots(Model& model, int muscle, int point, int axis, const FunctionKnots& knots) {
    std::string element;
    PathPointSpec& p = pathPoint(model.updImpl(), muscle, point, element);
    if (p.kind != PathPointKind::Moving)
        throw ModelError(p.where, element, "is not a moving point (setPathPointLocation moves it)");
    if (axis < 0 || axis > 2) throw ModelError(p.where, element, "axis " + std::to_string(axis) + " is not in 0..2 (x, y, z)");
    const char* axes[3] = {"moving x", "moving y", "moving z"};
    FunctionSpec changed = withKnots(p.moving[axis], knots, p.where, element, axes[axis]);
    std::swap(p.moving[axis], changed);
    try {
        recompilePathPoint(model, muscle, point);
    } catch (...) {
        std::swap(p.moving[axis], changed);
        throw;
    }
}

}  // namespace sinew

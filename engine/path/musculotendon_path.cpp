#include "path/musculotendon_path.h"

#include "model/joint_kinematics.h"
#include "model/model_impl.h"
#include "spec/model_error.h"

namespace sinew {

namespace {
// OpenSim's ConditionalPathPoint::isActive widens the range by this much.
constexpr double kConditionalTolerance = 1e-5;

// The coordinate a conditional or moving point names, as the independent
// coordinate it is a function of: itself, or for a dependent (coupled) one d =
// g(c), c with g. OpenSim allows either (WristModel's EDM-P5 follows the coupled
// auxprfem-auxprrud_coord); a coupling of a coupled coordinate is followed to its end.
struct PointCoordinate {
    int index = -1;
    std::shared_ptr<const ScalarFunction> coupling;  ///< g, null for an independent coordinate
    double rangeMin = 0, rangeMax = 0;               ///< the named coordinate's own range
};

PointCoordinate pointCoordinate(const Model::Impl& m, const std::string& name, const SourceLocation& where,
                                const std::string& element) {
    PointCoordinate out;
    for (const JointSpec& j : m.spec.joints)
        for (const CoordinateSpec& c : j.coordinates)
            if (c.name == name) out.rangeMin = c.rangeMin, out.rangeMax = c.rangeMax;
    std::string current = name;
    std::vector<std::shared_ptr<const ScalarFunction>> chain;  // innermost last
    for (size_t depth = 0; depth <= m.spec.couplings.size(); ++depth) {
        if (const auto it = m.coordinateByName.find(current); it != m.coordinateByName.end()) {
            out.index = it->second;
            // g = g_1(g_2(...(g_n(c)))) with g_1 the named coordinate's own coupling.
            if (chain.empty()) {
                out.rangeMin = m.coordinates[out.index].rangeMin, out.rangeMax = m.coordinates[out.index].rangeMax;
                return out;
            }
            std::shared_ptr<const ScalarFunction> g = chain.back();
            for (size_t k = chain.size() - 1; k-- > 0;) g = compose(chain[k], g);
            out.coupling = g;
            return out;
        }
        const CouplingSpec* coupling = nullptr;
        for (const CouplingSpec& c : m.spec.couplings)
            if (c.dependent == current) coupling = &c;
        if (!coupling) break;
        // The shared function, so that an in-place refit of the coupling reaches the point too.
        const auto shared = m.couplingFunctions.find(coupling->name);
        chain.push_back(shared != m.couplingFunctions.end()
                            ? std::shared_ptr<const ScalarFunction>(shared->second)
                            : std::shared_ptr<const ScalarFunction>(makeFunction(coupling->function)));
        current = coupling->independent;
    }
    throw ModelError(where, element,
                     "coordinate '" + name + "' is neither an independent coordinate nor coupled to one");
}

// The muscle's wraps over its active surfaces.
void compileWraps(const Model::Impl& m, const MuscleSpec& ms, MusculotendonPath& path) {
    const int last = static_cast<int>(ms.path.size()) - 1;
    for (const PathWrapSpec& pw : ms.wraps) {
        const WrapSurfaceSpec* s = m.spec.findWrapSurface(pw.surface);
        if (!s || !s->active) continue;
        const SegmentPlacement place =
            s->segment == "ground" ? SegmentPlacement{SimTK::GroundIndex, -1} : m.segments.at(s->segment);
        if (place.drivenFrame >= 0)
            throw ModelError(s->where, "wrap surface '" + s->name + "'",
                             "a wrap surface on a driven segment ('" + s->segment + "') is not supported");
        CompiledWrap w;
        switch (s->kind) {
            case WrapSurfaceKind::Cylinder: w.kind = CompiledWrap::Kind::Cylinder; break;
            case WrapSurfaceKind::Sphere: w.kind = CompiledWrap::Kind::Sphere; break;
            case WrapSurfaceKind::Ellipsoid: w.kind = CompiledWrap::Kind::Ellipsoid; break;
            case WrapSurfaceKind::Torus: w.kind = CompiledWrap::Kind::Torus; break;
        }
        w.body = place.body;
        w.X_BW = toTransform(s->frame);
        w.radius = s->radius;
        w.length = s->length;
        w.dimensions = toVec3(s->dimensions);
        w.innerRadius = s->innerRadius;
        w.outerRadius = s->outerRadius;
        w.quadrant = parseQuadrant(s->quadrant);
        w.rangeBegin = pw.rangeBegin < 1 ? 0 : pw.rangeBegin - 1;
        w.rangeEnd = pw.rangeEnd < 1 ? last : pw.rangeEnd - 1;
        w.adjustTangents = ms.wraps.size() > 1;
        path.wraps.push_back(w);
    }
    path.numPathWraps = static_cast<int>(ms.wraps.size());
}

}  // namespace

void compileMusculotendonPaths(Model::Impl& m) {
    const int nc = static_cast<int>(m.coordinates.size());
    for (const MuscleSpec& ms : m.spec.muscles) {
        MusculotendonPath path;
        path.muscle = ms.name;
        for (const PathPointSpec& ps : ms.path) {
            const std::string element = "muscle '" + ms.name + "' point '" + ps.name + "'";
            // A point may also sit on ground (a fixed pulley, an external anchor).
            const SegmentPlacement place =
                ps.segment == "ground" ? SegmentPlacement{SimTK::GroundIndex, -1} : m.segments.at(ps.segment);
            CompiledPathPoint p;
            p.body = place.body;
            p.station = toVec3(ps.location);
            if (place.drivenFrame >= 0) {
                p.kind = CompiledPathPoint::Kind::Driven;
                p.drivenFrame = place.drivenFrame;
                p.locationCoordinate = m.drivenFrames[place.drivenFrame].coordinate;
            }
            if (ps.kind == PathPointKind::Conditional) {
                const PointCoordinate pc = pointCoordinate(m, ps.coordinate, ps.where, element);
                p.activeCoordinate = pc.index;
                p.activeCoupling = pc.coupling;
                p.activeMin = ps.rangeMin - kConditionalTolerance;
                p.activeMax = ps.rangeMax + kConditionalTolerance;
            } else if (ps.kind == PathPointKind::Moving) {
                if (place.drivenFrame >= 0)
                    throw ModelError(ps.where, element,
                                     "a moving point on a driven segment ('" + ps.segment + "') is not supported");
                p.kind = CompiledPathPoint::Kind::Moving;
                const PointCoordinate pc = pointCoordinate(m, ps.coordinate, ps.where, element);
                p.locationCoordinate = pc.index;
                p.locationCoupling = pc.coupling;
                p.clampMin = pc.rangeMin;
                p.clampMax = pc.rangeMax;
                for (int k = 0; k < 3; ++k) p.moving[k] = makeFunction(ps.moving[k]);
            }
            path.points.push_back(std::move(p));
        }
        compileWraps(m, ms, path);

        // A muscle spans coordinate c when c moves some of its points relative to
        // others: otherwise the whole path moves rigidly and dL/dc is exactly 0.
        // Each mobility of c is looked at alone: its own mobilizer and each
        // follower of c (a follower below c's mobilizer moves points relative
        // to others that c's mobilizer moves too).
        // With several wraps, OpenSim's tension pulls some tangent points along
        // the directions to where they were first seen (path_points.h): those
        // forces are not in equilibrium on a rigidly moved path, so OpenSim's
        // moment arms about such a coordinate are not zero (Rajagopal's
        // gastrocnemii about the hip and pelvis, up to 0.6 mm); they are kept.
        const bool rigidMotionCounts = path.numPathWraps > 1;
        auto splitsPath = [&](const std::vector<IndexSet>& movedBy, int index) {
            bool moved = false, still = false;
            for (const auto& p : path.points) (movedBy[p.body].contains(index) ? moved : still) = true;
            // A wrap surface's body carries tangent points.
            for (const auto& w : path.wraps) (movedBy[w.body].contains(index) ? moved : still) = true;
            return moved && (still || rigidMotionCounts);
        };
        std::vector<int> spanned;
        for (int c = 0; c < nc; ++c) {
            bool spans = splitsPath(m.dependsOn, c);
            for (size_t f = 0; f < m.followers.size(); ++f)
                spans = spans || (m.followers[f].coordinate == c && splitsPath(m.followersMoving, static_cast<int>(f)));
            for (const auto& p : path.points) spans = spans || p.locationCoordinate == c;
            if (spans) spanned.push_back(c);
        }
        m.muscleByName[ms.name] = static_cast<int>(m.paths.size());
        m.paths.push_back(std::move(path));
        m.spanned.push_back(std::move(spanned));
    }
}

}  // namespace sinew

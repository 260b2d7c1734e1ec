#include "path/path_points.h"

#include <algorithm>

#include "path/wrap_ellipsoid.h"
#include "path/wrap_torus.h"

namespace sinew {

DrivenPose calcDrivenPose(const DrivenFrame& df, double q) {
    SimTK::Transform X_FM;
    SimTK::Mat33 dR;
    SimTK::Vec3 dt;
    df.motion.transformAndDerivative(q, X_FM, dR, dt);
    // s_H = R_HF (R_FM (R_MS p + p_MS) + t) + p_HF, with X_MS = X_SM^-1.
    const SimTK::Transform X_MS = ~df.X_SM;
    const SimTK::Mat33 R_HF = df.X_HF.R().asMat33();
    const SimTK::Mat33 R_MS = X_MS.R().asMat33();
    DrivenPose dp;
    dp.A = R_HF * X_FM.R().asMat33() * R_MS;
    dp.b = R_HF * (X_FM.R() * X_MS.p() + X_FM.p()) + df.X_HF.p();
    dp.dA = R_HF * dR * R_MS;
    dp.db = R_HF * (dR * X_MS.p() + dt);
    return dp;
}

namespace {

WrapResult wrapInW(const CompiledWrap& w, const SimTK::Vec3& a, const SimTK::Vec3& b) {
    switch (w.kind) {
        case CompiledWrap::Kind::Cylinder: return wrapCylinder(a, b, w.radius, w.length, w.quadrant);
        case CompiledWrap::Kind::Sphere: return wrapSphere(a, b, w.radius, w.quadrant);
        case CompiledWrap::Kind::Ellipsoid: return wrapEllipsoid(a, b, w.dimensions, w.quadrant);
        case CompiledWrap::Kind::Torus: return wrapTorus(a, b, w.innerRadius, w.outerRadius, w.quadrant);
    }
    return WrapResult();
}

// The wrap's tangent points for the stretch a-b, if it bends it.
bool wrapStretch(const CompiledWrap& w, const SimTK::Vec3& a_G, const SimTK::Vec3& b_G, const SimTK::Mat33& R_GB,
                 const SimTK::Vec3& p_GB, WrapResult& r) {
    // Points in the surface frame W: x_W = X_BW^-1 (R_GB^T (x_G - p_GB)).
    const SimTK::Mat33 R_GW = R_GB * w.X_BW.R().asMat33();
    const SimTK::Vec3 o_G = p_GB + R_GB * w.X_BW.p();
    const SimTK::Vec3 a = ~R_GW * (a_G - o_G), b = ~R_GW * (b_G - o_G);
    r = wrapInW(w, a, b);
    return r.wrapped;
}

// A wrap as applied: its stretch's ends as they were then.
struct AppliedWrap {
    int wrap;
    ActivePoint a, b;
    SimTK::Vec3 h1, h2;  // dL/dT1, dL/dT2 not yet accounted for (ground)
};
thread_local std::vector<AppliedWrap> applied;

SimTK::Vec3 unitOrZero(const SimTK::Vec3& d) {
    const double n = d.norm();
    return n > 0 ? d / n : SimTK::Vec3(0);
}

// The extra terms for tangent points whose straight neighbour a later wrap
// replaced (path_points.h).
void addChainTerms(const MusculotendonPath& path, const PoseView& v, std::vector<ActivePoint>& pts) {
    bool any = false;
    for (AppliedWrap& aw : applied) {
        size_t i1 = 0;
        while (pts[i1].wrap != aw.wrap) ++i1;
        const ActivePoint &t1 = pts[i1], &t2 = pts[i1 + 1];
        const ActivePoint &prev = pts[i1 - 1], &next = pts[i1 + 2];
        aw.h1 = aw.h2 = SimTK::Vec3(0);
        // dL/dT = -u_final (straight) + u_wrapped (the arc, the path being shortest for a, b).
        if (prev.p_G != aw.a.p_G) aw.h1 = unitOrZero(aw.a.p_G - t1.p_G) - unitOrZero(prev.p_G - t1.p_G), any = true;
        if (next.p_G != aw.b.p_G) aw.h2 = unitOrZero(aw.b.p_G - t2.p_G) - unitOrZero(next.p_G - t2.p_G), any = true;
    }
    if (!any) return;
    constexpr double kStep = 1e-6;  // m; central differences of the geometry, ~1e-10 accurate
    for (size_t j = applied.size(); j-- > 0;) {
        const AppliedWrap& aw = applied[j];
        if (aw.h1 == SimTK::Vec3(0) && aw.h2 == SimTK::Vec3(0)) continue;
        const CompiledWrap& w = path.wraps[aw.wrap];
        const SimTK::Mat33& R = v.R_GB[w.body];
        const SimTK::Mat33 R_GW = R * w.X_BW.R().asMat33();
        const SimTK::Vec3 o = v.p_GB[w.body] + R * w.X_BW.p();
        const SimTK::Vec3 h1 = ~R_GW * aw.h1, h2 = ~R_GW * aw.h2;
        SimTK::Vec3 ends[2] = {~R_GW * (aw.a.p_G - o), ~R_GW * (aw.b.p_G - o)};
        for (int e = 0; e < 2; ++e) {
            // (J_e^T h)_d = h1 . dT1/dx_d + h2 . dT2/dx_d, x the end e in W.
            SimTK::Vec3 aW(0);
            for (int d = 0; d < 3; ++d) {
                SimTK::Vec3 lo[2] = {ends[0], ends[1]}, hi[2] = {ends[0], ends[1]};
                lo[e][d] -= kStep;
                hi[e][d] += kStep;
                const WrapResult rl = wrapInW(w, lo[0], lo[1]), rh = wrapInW(w, hi[0], hi[1]);
                if (!rl.wrapped || !rh.wrapped) continue;  // at the edge of wrapping
                aW[d] = (SimTK::dot(h1, rh.t1 - rl.t1) + SimTK::dot(h2, rh.t2 - rl.t2)) / (2 * kStep);
            }
            const SimTK::Vec3 a = R_GW * aW;
            const ActivePoint& end = e == 0 ? aw.a : aw.b;
            // dT relative to the surface: the end's own motion minus the surface body's at it.
            ActivePoint moving = end, withSurface = end;
            moving.extra = withSurface.extra = true;
            moving.wrap = withSurface.wrap = -1;
            moving.arcToNext = withSurface.arcToNext = -1.0;
            moving.direction = a;
            withSurface.body = w.body;
            withSurface.ds_G = SimTK::Vec3(0);
            withSurface.coordinate = -1;
            withSurface.direction = -a;
            pts.push_back(moving);
            pts.push_back(withSurface);
            // An end that is itself a tangent point also moves on its own surface.
            if (end.wrap >= 0)
                for (size_t k = 0; k < j; ++k)
                    if (applied[k].wrap == end.wrap) (end.arcToNext >= 0 ? applied[k].h1 : applied[k].h2) += a;
        }
    }
}

void applyWraps(const MusculotendonPath& path, const PoseView& v, std::vector<ActivePoint>& pts) {
    const bool chainable = path.wraps.size() > 1;
    if (chainable) applied.clear();
    for (size_t k = 0; k < path.wraps.size(); ++k) {
        const CompiledWrap& w = path.wraps[k];
        const SimTK::Mat33& R = v.R_GB[w.body];
        const SimTK::Vec3& p = v.p_GB[w.body];
        size_t best = pts.size();
        double bestIncrease = 0;
        WrapResult bestResult;
        for (size_t i = 0; i + 1 < pts.size(); ++i) {
            const ActivePoint &a = pts[i], &b = pts[i + 1];
            // Only straight stretches between points in the wrap's range.
            if (a.arcToNext >= 0 || a.pathIndex < w.rangeBegin || b.pathIndex > w.rangeEnd) continue;
            if (a.wrap >= 0 && a.wrap == b.wrap) continue;
            WrapResult r;
            if (!wrapStretch(w, a.p_G, b.p_G, R, p, r)) continue;
            const SimTK::Mat33 R_GW = R * w.X_BW.R().asMat33();
            const SimTK::Vec3 o = p + R * w.X_BW.p();
            const double wrapped = (o + R_GW * r.t1 - a.p_G).norm() + r.arc + (b.p_G - (o + R_GW * r.t2)).norm();
            const double increase = wrapped - (b.p_G - a.p_G).norm();
            if (best == pts.size() || increase < bestIncrease) best = i, bestIncrease = increase, bestResult = r;
        }
        if (best == pts.size()) continue;
        // The tangent points ride on the surface's body.
        ActivePoint t1, t2;
        for (ActivePoint* t : {&t1, &t2}) {
            t->body = w.body;
            t->ds_G = SimTK::Vec3(0);
            t->coordinate = -1;
            t->pathIndex = pts[best].pathIndex;
            t->wrap = static_cast<int>(k);
        }
        t1.station = w.X_BW * bestResult.t1;
        t2.station = w.X_BW * bestResult.t2;
        t1.p_G = p + R * t1.station;
        t2.p_G = p + R * t2.station;
        t1.arcToNext = bestResult.arc;
        if (chainable) applied.push_back({static_cast<int>(k), pts[best], pts[best + 1], {}, {}});
        pts.insert(pts.begin() + best + 1, {t1, t2});
    }
    if (chainable && applied.size() > 1) addChainTerms(path, v, pts);
}

}  // namespace

void collectActivePoints(const MusculotendonPath& path, const PoseView& v, std::vector<ActivePoint>& out) {
    out.clear();
    int index = -1;
    for (const CompiledPathPoint& cp : path.points) {
        ++index;
        if (cp.activeCoordinate >= 0) {
            const double q = v.q[cp.activeCoordinate];
            if (q < cp.activeMin || q > cp.activeMax) continue;
        }
        SimTK::Vec3 s = cp.station, ds(0);
        if (cp.kind == CompiledPathPoint::Kind::Moving) {
            // OpenSim's MovingPathPoint clamps the coordinate to its range first.
            const double q = v.q[cp.locationCoordinate];
            const double qc = std::min(std::max(q, cp.clampMin), cp.clampMax);
            const bool inside = q >= cp.clampMin && q <= cp.clampMax;
            for (int k = 0; k < 3; ++k) {
                s[k] = cp.moving[k]->value(qc);
                ds[k] = inside ? cp.moving[k]->derivative(qc, 1) : 0.0;
            }
        } else if (cp.kind == CompiledPathPoint::Kind::Driven) {
            const DrivenPose& dp = v.driven[cp.drivenFrame];
            s = dp.A * cp.station + dp.b;
            ds = dp.dA * cp.station + dp.db;
        }
        const int b = cp.body;
        ActivePoint p;
        p.body = b;
        p.station = s;
        p.p_G = v.p_GB[b] + v.R_GB[b] * s;
        p.ds_G = cp.kind == CompiledPathPoint::Kind::Fixed ? SimTK::Vec3(0) : v.R_GB[b] * ds;
        p.coordinate = cp.locationCoordinate;
        p.pathIndex = index;
        out.push_back(p);
    }
    if (!path.wraps.empty()) applyWraps(path, v, out);
}

namespace {
// The path's own points, without the extra terms after them.
size_t numPathPoints(const std::vector<ActivePoint>& pts) {
    size_t n = pts.size();
    while (n > 0 && pts[n - 1].extra) --n;
    return n;
}
}  // namespace

double pathLength(const std::vector<ActivePoint>& pts) {
    double L = 0.0;
    const size_t n = numPathPoints(pts);
    for (size_t i = 1; i < n; ++i)
        L += pts[i - 1].arcToNext >= 0 ? pts[i - 1].arcToNext : (pts[i].p_G - pts[i - 1].p_G).norm();
    return L;
}

double pathLengthAndDirections(const std::vector<ActivePoint>& pts, std::vector<SimTK::Vec3>& g) {
    const size_t n = numPathPoints(pts);
    g.resize(pts.size());
    for (size_t i = n; i < pts.size(); ++i) g[i] = pts[i].direction;
    double L = 0.0;
    SimTK::Vec3 ePrev(0);
    for (size_t i = 0; i < n; ++i) {
        SimTK::Vec3 e(0);
        if (i + 1 < n && pts[i].arcToNext >= 0) {
            L += pts[i].arcToNext;
        } else if (i + 1 < n) {
            const SimTK::Vec3 d = pts[i + 1].p_G - pts[i].p_G;
            const double len = d.norm();
            L += len;
            if (len > 0) e = d / len;
        }
        g[i] = ePrev - e;
        ePrev = e;
    }
    return L;
}

}  // namespace sinew

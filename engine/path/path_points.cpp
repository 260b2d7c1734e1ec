#include "path/path_points.h"

#include <algorithm>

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

// The wrap's tangent points for the stretch a-b, if it bends it.
bool wrapStretch(const CompiledWrap& w, const SimTK::Vec3& a_G, const SimTK::Vec3& b_G, const SimTK::Mat33& R_GB,
                 const SimTK::Vec3& p_GB, WrapResult& r) {
    // Points in the surface frame W: x_W = X_BW^-1 (R_GB^T (x_G - p_GB)).
    const SimTK::Mat33 R_GW = R_GB * w.X_BW.R().asMat33();
    const SimTK::Vec3 o_G = p_GB + R_GB * w.X_BW.p();
    const SimTK::Vec3 a = ~R_GW * (a_G - o_G), b = ~R_GW * (b_G - o_G);
    r = w.kind == CompiledWrap::Kind::Cylinder ? wrapCylinder(a, b, w.radius, w.length, w.quadrant)
                                               : wrapSphere(a, b, w.radius, w.quadrant);
    return r.wrapped;
}

void applyWraps(const MusculotendonPath& path, const PoseView& v, std::vector<ActivePoint>& pts) {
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
        pts.insert(pts.begin() + best + 1, {t1, t2});
    }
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

double pathLength(const std::vector<ActivePoint>& pts) {
    double L = 0.0;
    for (size_t i = 1; i < pts.size(); ++i)
        L += pts[i - 1].arcToNext >= 0 ? pts[i - 1].arcToNext : (pts[i].p_G - pts[i - 1].p_G).norm();
    return L;
}

double pathLengthAndDirections(const std::vector<ActivePoint>& pts, std::vector<SimTK::Vec3>& g) {
    const size_t n = pts.size();
    g.resize(n);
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

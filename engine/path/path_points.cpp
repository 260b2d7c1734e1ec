#include "path/path_points.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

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
        case CompiledWrap::Kind::Cylinder:
            return wrapCylinder(a, b, w.radius, w.length, w.quadrant, w.adjustTangents);
        case CompiledWrap::Kind::Sphere: return wrapSphere(a, b, w.radius, w.quadrant);
        case CompiledWrap::Kind::Ellipsoid: return wrapEllipsoid(a, b, w.dimensions, w.quadrant);
        case CompiledWrap::Kind::Torus: return wrapTorus(a, b, w.innerRadius, w.outerRadius, w.quadrant);
    }
    return WrapResult();
}

// The wrap's tangent points for the stretch a-b (in ground), in W.
WrapResult wrapStretch(const CompiledWrap& w, const SimTK::Vec3& a_G, const SimTK::Vec3& b_G, const SimTK::Mat33& R_GB,
                       const SimTK::Vec3& p_GB) {
    // Points in the surface frame W: x_W = X_BW^-1 (R_GB^T (x_G - p_GB)).
    const SimTK::Mat33 R_GW = R_GB * w.X_BW.R().asMat33();
    const SimTK::Vec3 o_G = p_GB + R_GB * w.X_BW.p();
    return wrapInW(w, ~R_GW * (a_G - o_G), ~R_GW * (b_G - o_G));
}

// Takes wrap k's tangent points out of the path.
void removeTangentPoints(std::vector<ActivePoint>& pts, int k) {
    for (size_t i = 0; i < pts.size(); ++i)
        if (pts[i].wrap == k) {
            pts.erase(pts.begin() + i, pts.begin() + i + 2);
            return;
        }
}

// OpenSim's cached location in ground of each wrap's two tangent points,
// once read (path_points.h).
using SeenLocations = decltype(WrapScratch::seen);

// OpenSim reads a point's location in ground: a tangent point's is kept from then on.
void see(const ActivePoint& pt, SeenLocations& seen) {
    if (pt.wrap < 0) return;
    std::optional<SimTK::Vec3>& s = seen[pt.wrap][pt.arcToNext >= 0 ? 0 : 1];
    if (!s) s = pt.seen_G;
}

// Wrap k over the first stretch between its range's active points that the
// straight path cuts, else over the one it lengthens least. Returns the status
// of the last stretch looked at (OpenSim keeps that one), or nullopt when the
// range has no active point (OpenSim then stops wrapping the path).
std::optional<WrapStatus> applyWrap(const CompiledWrap& w, int k, const PoseView& v, std::vector<ActivePoint>& pts,
                                    SeenLocations& seen) {
    // The range's first and last active path points, as positions in the path.
    size_t start = pts.size(), end = pts.size();
    for (size_t i = 0; i < pts.size(); ++i) {
        if (pts[i].wrap >= 0 || pts[i].pathIndex < w.rangeBegin || pts[i].pathIndex > w.rangeEnd) continue;
        if (start == pts.size()) start = i;
        end = i;
    }
    if (start == pts.size()) return std::nullopt;
    const SimTK::Mat33& R = v.R_GB[w.body];
    const SimTK::Vec3& p = v.p_GB[w.body];
    const SimTK::Mat33 R_GW = R * w.X_BW.R().asMat33();
    const SimTK::Vec3 o = p + R * w.X_BW.p();
    WrapStatus status = WrapStatus::NoWrap;
    size_t best = pts.size();
    double bestIncrease = SimTK::Infinity;
    WrapResult bestResult;
    for (size_t i = start; i < end; ++i) {
        const ActivePoint &a = pts[i], &b = pts[i + 1];
        // Not the arc between another wrap's own tangent points.
        if (a.wrap >= 0 && a.wrap == b.wrap) continue;
        WrapResult r = wrapStretch(w, a.p_G, b.p_G, R, p);
        // A surface that reports only `wrapped` is an ordinary (not mandatory) wrap.
        if (r.wrapped && r.status == WrapStatus::NoWrap) r.status = WrapStatus::Wrapped;
        status = r.status;
        if (r.status == WrapStatus::Mandatory) {
            best = i, bestResult = r;
            break;
        }
        if (r.status != WrapStatus::Wrapped) continue;
        // GeometryPath::calcPathLengthChange, from the ends' locations in ground as read.
        see(a, seen);
        see(b, seen);
        const double wrapped = (o + R_GW * r.t1 - a.seen_G).norm() + r.arc + (b.seen_G - (o + R_GW * r.t2)).norm();
        const double increase = wrapped - (b.seen_G - a.seen_G).norm();
        if (increase < bestIncrease) best = i, bestIncrease = increase, bestResult = r;
    }
    if (best == pts.size()) return status;
    // The tangent points ride on the surface's body.
    ActivePoint t1, t2;
    for (ActivePoint* t : {&t1, &t2}) {
        t->body = w.body;
        t->ds_G = SimTK::Vec3(0);
        t->coordinate = -1;
        t->pathIndex = pts[best].pathIndex;
        t->wrap = k;
    }
    t1.station = w.X_BW * bestResult.t1;
    t2.station = w.X_BW * bestResult.t2;
    t1.p_G = p + R * t1.station;
    t2.p_G = p + R * t2.station;
    t1.seen_G = seen[k][0] ? *seen[k][0] : t1.p_G;
    t2.seen_G = seen[k][1] ? *seen[k][1] : t2.p_G;
    t1.arcToNext = bestResult.arc;
    pts.insert(pts.begin() + best + 1, {t1, t2});
    return status;
}

// OpenSim's GeometryPath::applyWrapObjects: with several wraps, each in turn
// is taken out and applied again to the path the others left, up to 8 rounds,
// until the length changes by less than 0.5 mm in a round.
void applyWraps(const MusculotendonPath& path, const PoseView& v, std::vector<ActivePoint>& pts, WrapScratch& scratch) {
    const int n = static_cast<int>(path.wraps.size());
    const int rounds = path.numPathWraps < 2 ? 1 : 8;
    std::vector<int>& order = scratch.order;
    std::vector<WrapStatus>& status = scratch.status;
    SeenLocations& seen = scratch.seen;
    order.resize(n);
    for (int i = 0; i < n; ++i) order[i] = i;
    status.assign(n, WrapStatus::NoWrap);
    seen.assign(n, {});
    double lastLength = SimTK::Infinity;
    for (int round = 0; round < rounds; ++round) {
        for (int i = 0; i < n; ++i) {
            const int k = order[i];
            removeTangentPoints(pts, k);
            const std::optional<WrapStatus> s = applyWrap(path.wraps[k], k, v, pts, seen);
            if (!s) return;
            status[i] = *s;
        }
        // GeometryPath::calcLengthAfterPathComputation reads every point.
        for (const ActivePoint& pt : pts) see(pt, seen);
        const double length = pathLength(pts);
        if (std::fabs(length - lastLength) < 0.0005) break;
        lastLength = length;
        // The second wrap found an end inside its surface after the first did
        // not wrap: OpenSim swaps the first two and drops the first wrap's points.
        if (round == 0 && n > 1 && status[0] == WrapStatus::NoWrap && status[1] == WrapStatus::InsideRadius) {
            std::swap(order[0], order[1]);
            removeTangentPoints(pts, 0);
        }
    }
}

}  // namespace

void collectActivePoints(const MusculotendonPath& path, const PoseView& v, std::vector<ActivePoint>& out,
                         WrapScratch& scratch) {
    out.clear();
    int index = -1;
    for (const CompiledPathPoint& cp : path.points) {
        ++index;
        if (cp.activeCoordinate >= 0) {
            const double q = cp.activeValue(v.q[cp.activeCoordinate]);
            if (q < cp.activeMin || q > cp.activeMax) continue;
        }
        SimTK::Vec3 s = cp.station, ds(0);
        if (cp.kind == CompiledPathPoint::Kind::Moving) {
            // OpenSim's MovingPathPoint clamps the coordinate to its range first.
            // On a dependent coordinate d = g(c): x(clamp(g(c))), dx/dc = x'(d) g'(c).
            const double qi = v.q[cp.locationCoordinate];
            const double q = cp.locationCoupling ? cp.locationCoupling->value(qi) : qi;
            const double chain = cp.locationCoupling ? cp.locationCoupling->derivative(qi, 1) : 1.0;
            const double qc = std::min(std::max(q, cp.clampMin), cp.clampMax);
            const bool inside = q >= cp.clampMin && q <= cp.clampMax;
            for (int k = 0; k < 3; ++k) {
                s[k] = cp.moving[k]->value(qc);
                ds[k] = inside ? cp.moving[k]->derivative(qc, 1) * chain : 0.0;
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
        p.seen_G = p.p_G;
        p.ds_G = cp.kind == CompiledPathPoint::Kind::Fixed ? SimTK::Vec3(0) : v.R_GB[b] * ds;
        p.coordinate = cp.locationCoordinate;
        p.pathIndex = index;
        out.push_back(p);
    }
    if (!path.wraps.empty()) applyWraps(path, v, out, scratch);
}

double pathLength(const std::vector<ActivePoint>& pts) {
    double L = 0.0;
    const size_t n = pts.size();
    for (size_t i = 1; i < n; ++i)
        L += pts[i - 1].arcToNext >= 0 ? pts[i - 1].arcToNext : (pts[i].seen_G - pts[i - 1].seen_G).norm();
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
            const SimTK::Vec3 d = pts[i + 1].seen_G - pts[i].seen_G;
            const double len = d.norm();
            L += len;
            const bool rigid = pts[i].body == pts[i + 1].body && pts[i].coordinate < 0 && pts[i + 1].coordinate < 0;
            if (len > 0 && !rigid) e = d / len;
        }
        g[i] = ePrev - e;
        ePrev = e;
    }
    return L;
}

}  // namespace sinew

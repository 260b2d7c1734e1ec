#include "path/wrap_ellipsoid.h"

#include <cmath>

#include "path/surface_geodesic.h"

namespace sinew {
namespace {

using SimTK::Vec2;
using SimTK::Vec3;


Vec3 scaled(const Vec3& x, const Vec3& a) { return {x[0] / a[0], x[1] / a[1], x[2] / a[2]}; }
Vec3 unscaled(const Vec3& y, const Vec3& a) { return {y[0] * a[0], y[1] * a[1], y[2] * a[2]}; }

// F = sum x_i^2 / a_i^2 - 1: w = grad F / 2, dw = H v / 2 (surface_geodesic.h).
struct EllipsoidSurface {
    Vec3 inv2;  // 1 / a_i^2
    Vec3 w(const Vec3& x) const { return {x[0] * inv2[0], x[1] * inv2[1], x[2] * inv2[2]}; }
    Vec3 dw(const Vec3&, const Vec3& v) const { return {v[0] * inv2[0], v[1] * inv2[1], v[2] * inv2[2]}; }
};

// The point of segment a-b nearest the origin.
Vec3 nearestToOrigin(const Vec3& a, const Vec3& b) {
    const Vec3 d = b - a;
    const double dd = SimTK::dot(d, d);
    const double t = dd > 0 ? std::min(1.0, std::max(0.0, -SimTK::dot(a, d) / dd)) : 0.0;
    return a + t * d;
}

// OpenSim's c1 (WrapEllipsoid::wrapLine, "midpoint" method): the surface point
// nearest m, the middle of the chord (inside, in W). Nearest point
// x_i = a_i^2 m_i / (a_i^2 + t) with sum (a_i m_i / (a_i^2 + t))^2 = 1 (Eberly),
// t in (-min a_i^2, 0] for m inside: bisection, robust and deterministic.
Vec3 nearestSurfacePoint(const Vec3& m, const Vec3& a) {
    const double lo0 = -std::min({a[0] * a[0], a[1] * a[1], a[2] * a[2]});
    const auto f = [&](double t) {
        double sum = 0;
        for (int i = 0; i < 3; ++i) sum += SimTK::square(a[i] * m[i] / (a[i] * a[i] + t));
        return sum - 1;
    };
    double lo = lo0, hi = 0;
    for (int k = 0; k < 200 && hi - lo > 1e-18 * -lo0; ++k) {
        const double mid = 0.5 * (lo + hi);
        (mid > lo0 && f(mid) > 0 ? lo : hi) = mid;
    }
    Vec3 x;
    for (int i = 0; i < 3; ++i) x[i] = a[i] * a[i] * m[i] / (a[i] * a[i] + hi);
    // On the shortest axis with a zero coordinate the nearest points form a
    // family; any one will do: the radial one through the middle, scaled.
    const Vec3 y = scaled(x, a);
    if (!(std::fabs(y.norm() - 1) < 1e-6)) {
        const Vec3 ym = scaled(m, a);
        return ym.norm() > 0 ? unscaled(ym / ym.norm(), a) : Vec3(a[0], 0, 0);
    }
    return x;
}

// The planar curve: the plane through P, S and c1 (a plane in scaled
// coordinates too) cuts the unit sphere in a circle (centre o, radius rc, basis
// e1, e2); the path's tangent points there lie on P's and S's silhouettes, and
// the arc between them goes round c1's side.
struct Planar {
    Vec3 a, p, s, ph, sh;
    Vec3 o, e1, e2;
    double rc = 0;
    double theta1 = 0, sweep = 0;
    int direction = 1;
    bool flipped = false;  // round the quadrant's side, away from c1's
    Vec3 t1, t2;
    double arc = 0, total = 0;
};

Vec3 onCircle(const Planar& c, double angle) {
    return c.o + c.rc * (std::cos(angle) * c.e1 + std::sin(angle) * c.e2);
}

// Length in W of the arc from theta1 over `sweep` (direction d): Simpson's rule
// on its smooth, non-vanishing speed.
double planarArc(const Planar& c) {
    constexpr int kIntervals = 64;
    const double h = c.sweep / kIntervals;
    double sum = 0;
    for (int i = 0; i <= kIntervals; ++i) {
        const double phi = c.theta1 + c.direction * i * h;
        const double speed = c.rc * unscaled(-std::sin(phi) * c.e1 + std::cos(phi) * c.e2, c.a).norm();
        sum += (i == 0 || i == kIntervals ? 1 : (i % 2 ? 4 : 2)) * speed;
    }
    return sum * h / 3;
}

// OpenSim's conditions for wrapping (WrapEllipsoid::wrapLine), its side (c1,
// flipped onto the quadrant's side), and the planar curve. False: no wrap.
bool setUp(const Vec3& p, const Vec3& s, const Vec3& a, WrapQuadrant q, Planar& c) {
    c.a = a, c.p = p, c.s = s;
    c.ph = scaled(p, a), c.sh = scaled(s, a);
    if (c.ph.norm() <= 1 || c.sh.norm() <= 1) return false;
    // OpenSim: no wrap when P and S are within 1e-4 of the same direction from the centre.
    if (!(std::fabs(SimTK::dot(p / p.norm(), s / s.norm()) - 1.0) >= 1e-4)) return false;
    // OpenSim: the segment must pass through the ellipsoid.
    if (nearestToOrigin(c.ph, c.sh).norm() >= 1) return false;
    // The chord's middle (between the line's two crossings of the surface) and c1.
    const Vec3 d = c.sh - c.ph;
    const double tm = -SimTK::dot(c.ph, d) / SimTK::dot(d, d);
    Vec3 c1 = nearestSurfacePoint(unscaled(c.ph + tm * d, a), a);
    const bool flipped = q.axis >= 0 && q.sign * c1[q.axis] < 0;
    c.flipped = flipped;
    Vec3 n;
    if (!flipped) {
        // The plane through P^, S^ and c1^; c1^ on the chord's line (tangent to
        // it) leaves the plane through the centre.
        n = d % (scaled(c1, a) - c.ph);
        if (!(n.norm() > 1e-12 * d.norm())) n = c.ph % c.sh;
    } else {
        // OpenSim flips c1 onto the quadrant's side; the geodesic round that far
        // side is then near the sphere's path, in the plane through the centre
        // (a plane through the flipped c1 can hold none), as for Sinew's sphere.
        n = c.ph % c.sh;
        if (!(n.norm() > 1e-12 * c.ph.norm() * c.sh.norm())) {
            Vec3 axis(0);
            axis[q.axis] = 1;
            n = c.ph % axis;
        }
    }
    if (!(n.norm() > 0)) return false;
    n = n / n.norm();
    const double offset = SimTK::dot(n, c.ph);
    if (!(std::fabs(offset) < 1)) return false;
    c.o = offset * n;
    c.rc = std::sqrt(1 - offset * offset);
    c.e1 = (c.ph - c.o) / (c.ph - c.o).norm();
    c.e2 = n % c.e1;
    const auto inPlane = [&](const Vec3& x) {
        return Vec2(SimTK::dot(x - c.o, c.e1), SimTK::dot(x - c.o, c.e2)) / c.rc;
    };
    const Vec2 p2 = inPlane(c.ph), s2 = inPlane(c.sh), c2 = inPlane(scaled(c1, a));
    const double angleC = std::atan2(c2[1], c2[0]);
    // Of the two ways round, the one whose arc holds c1; when flipped, the one
    // whose middle is on the quadrant's side (the shorter if both are).
    double bestMiss = 0, bestTotal = 0;
    bool found = false;
    for (int dir : {+1, -1}) {
        Planar w = c;
        w.direction = dir;
        w.theta1 = std::atan2(p2[1], p2[0]) + dir * std::acos(std::min(1.0, 1.0 / p2.norm()));
        const double th2 = std::atan2(s2[1], s2[0]) - dir * std::acos(std::min(1.0, 1.0 / s2.norm()));
        w.sweep = wrapAngle(dir * (th2 - w.theta1));
        double miss = 0;
        if (!flipped) {
            const double along = wrapAngle(dir * (angleC - w.theta1));
            miss = along <= w.sweep ? 0.0 : std::min(along - w.sweep, kTwoPi - along);
        } else if (q.sign * onCircle(w, w.theta1 + dir * 0.5 * w.sweep)[q.axis] < 0) {
            continue;
        }
        w.t1 = unscaled(onCircle(w, w.theta1), a);
        w.t2 = unscaled(onCircle(w, th2), a);
        w.arc = planarArc(w);
        w.total = (w.t1 - p).norm() + w.arc + (s - w.t2).norm();
        if (!found || miss < bestMiss || (miss == bestMiss && w.total < bestTotal)) {
            bestMiss = miss, bestTotal = w.total, found = true;
            c = w;
        }
    }
    return found;
}

// No wrap; OpenSim's status says whether an end is inside the surface (its
// insideRadius, which the path's wrap rounds look at).
WrapResult notWrapped(const Vec3& p, const Vec3& s, const Vec3& a) {
    WrapResult out;
    if (scaled(p, a).norm() <= 1 || scaled(s, a).norm() <= 1) out.status = WrapStatus::InsideRadius;
    return out;
}

WrapResult planarResult(const Planar& c) {
    WrapResult out;
    out.wrapped = true;
    // The ellipsoid wraps only a stretch that cuts it: OpenSim's mandatory wrap.
    out.status = WrapStatus::Mandatory;
    out.t1 = c.t1;
    out.t2 = c.t2;
    out.arc = c.arc;
    return out;
}

// The sphere's path (centre W's origin, radius r) round the way whose middle is
// on the quadrant's side, the shorter if both are (Sinew's sphere rule), or the
// one whose middle is nearer that side if neither is; whether or not the
// segment touches this sphere. T1 and the arc's length.
bool sphereWayRound(const Vec3& p, const Vec3& s, double r, WrapQuadrant q, Vec3& t1, double& arc) {
    const Vec3 e1 = p / p.norm();
    Vec3 n = p % s;
    if (!(n.norm() > 1e-12 * p.norm() * s.norm())) {
        Vec3 axis(0);
        axis[q.axis] = 1;
        n = e1 % axis;
        if (!(n.norm() > 1e-12)) return false;
    }
    const Vec3 e2 = (n / n.norm()) % e1;
    const Vec2 s2(SimTK::dot(s, e1), SimTK::dot(s, e2));
    const double rp = p.norm(), rs = s2.norm();
    double bestSide = 0, bestArc = 0;
    bool found = false;
    for (int d : {+1, -1}) {
        const double th1 = d * std::acos(r / rp), th2 = std::atan2(s2[1], s2[0]) - d * std::acos(r / rs);
        const double sweep = wrapAngle(d * (th2 - th1)), middle = th1 + d * 0.5 * sweep;
        // The straight parts are the same both ways: the arcs decide.
        const double side = std::min(0.0, q.sign * (std::cos(middle) * e1 + std::sin(middle) * e2)[q.axis]);
        if (found && (side < bestSide || (side == bestSide && r * sweep >= bestArc))) continue;
        found = true, bestSide = side, bestArc = r * sweep;
        t1 = r * (std::cos(th1) * e1 + std::sin(th1) * e2);
        arc = r * sweep;
    }
    return found;
}

// The geodesic wrap over the ellipsoid of radii a, Newton started from T1 near
// `t1Guess` (projected onto P's silhouette) and the length `lengthGuess`.
geodesic::Solution solveFrom(const Vec3& a, const Vec3& p, const Vec3& s, const Vec3& t1Guess, double lengthGuess,
                             bool coarseOnly = false) {
    const EllipsoidSurface surface{Vec3(1 / (a[0] * a[0]), 1 / (a[1] * a[1]), 1 / (a[2] * a[2]))};
    const double scale = (a[0] + a[1] + a[2]) / 3;
    // T1 on P's silhouette: in scaled coordinates the circle of centre e / |P^|,
    // radius rho, e = P^ / |P^|, in the plane of f and g; theta = 0 nearest the guess.
    const Vec3 ph = scaled(p, a);
    const double rp = ph.norm();
    const double rho = std::sqrt(std::max(0.0, 1.0 - 1.0 / (rp * rp)));
    const Vec3 e = ph / rp;
    Vec3 f = scaled(t1Guess, a) - e / rp;
    f = f - SimTK::dot(f, e) * e;
    if (!(f.norm() > 1e-12)) return geodesic::Solution();
    f = f / f.norm();
    const Vec3 g = e % f;
    const auto start = [&](double theta, Vec3& t1, Vec3& v1) {
        t1 = unscaled(e / rp + rho * (std::cos(theta) * f + std::sin(theta) * g), a);
        const Vec3 d = t1 - p;
        v1 = d / d.norm();
    };
    // The sharpest curvature, at the tip of the longest axis, is a_max / a_min^2
    // and a geodesic rounding it is about a_min^2 / a_max long: the steps grow
    // with (a_max / a_min)^2 beyond arm26's shapes (1.75), up to 16 times.
    const double ratio = std::max({a[0], a[1], a[2]}) / std::min({a[0], a[1], a[2]});
    const int steps = 2 * static_cast<int>(std::ceil(0.5 * geodesic::kSteps *
                                                     std::min(16.0, std::max(1.0, SimTK::square(ratio / 1.75)))));
    return geodesic::solve(surface, start, s, 0.0, lengthGuess, scale, steps, coarseOnly);
}

}  // namespace

WrapResult wrapEllipsoidPlanar(const Vec3& p, const Vec3& s, const Vec3& a, WrapQuadrant q) {
    Planar c;
    if (!setUp(p, s, a, q, c)) return notWrapped(p, s, a);
    return planarResult(c);
}

WrapResult wrapEllipsoid(const Vec3& p, const Vec3& s, const Vec3& a, WrapQuadrant q) {
    Planar c;
    if (!setUp(p, s, a, q, c)) return notWrapped(p, s, a);
    const double scale = (a[0] + a[1] + a[2]) / 3;
    geodesic::Solution sol;
    if (!c.flipped) {
        sol = solveFrom(a, p, s, c.t1, c.arc);
        // Round c1's side (less than half round) the shortest path is no longer
        // than the planar curve: a longer geodesic is another one (winding, or
        // round another side).
        const double total = (sol.t1 - p).norm() + sol.length + (s - sol.t2).norm();
        if (!sol.converged || (c.sweep < M_PI && !(total <= c.total + 1e-9 * scale))) return planarResult(c);
    } else {
        // Round the far side the path is, as on a sphere, a stationary one that
        // is not shortest (the sphere's long great-circle arc; it may be longer
        // than the planar curve), and Newton started from a planar curve tends to
        // slide off it to the near side. So it is followed from the sphere of the
        // smallest radius (inside the ellipsoid, so P and S stay outside) as the
        // radii grow to the ellipsoid's. Near the boundary where c1 flips the
        // sphere's way is the near one and this gives the same path as above.
        const double r0 = std::min({a[0], a[1], a[2]});
        Vec3 t1;
        double length = 0;
        if (!sphereWayRound(p, s, r0, q, t1, length)) return planarResult(c);
        // Radii r0 + t (a - r0), t from 0 to 1, the step halved where Newton fails.
        double done = 0, step = 0.125;
        while (done < 1) {
            const double next = std::min(1.0, done + step);
            // The intermediate ellipsoids only give the next one its starting
            // point: their geodesics need not be precise (two precise shots, most
            // of a solve, saved at each of the four or more steps).
            const geodesic::Solution trial = solveFrom(Vec3(r0) + next * (a - Vec3(r0)), p, s, t1, length, next < 1);
            if (!trial.converged) {
                step *= 0.5;
                if (step < 1.0 / 1024) return planarResult(c);
                continue;
            }
            sol = trial;
            t1 = sol.t1, length = sol.length;
            done = next;
            step = std::min(0.25, 2 * step);
        }
        // The branch followed is the sphere's way round (its middle on the
        // quadrant's side); the geodesic's own middle may then lie a little
        // beyond the quadrant's plane, where no stationary path is wholly on
        // its side.
    }
    WrapResult out;
    out.wrapped = true;
    out.status = WrapStatus::Mandatory;
    out.t1 = sol.t1;
    out.t2 = sol.t2;
    out.arc = sol.length;
    return out;
}

}  // namespace sinew

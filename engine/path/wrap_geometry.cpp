#include "path/wrap_geometry.h"

#include <cmath>
#include <string>

namespace sinew {
namespace {

using SimTK::Vec2;
using SimTK::Vec3;


// A way round a circle of radius r (centre 0) from P to S, both outside it:
// direction +1 counter-clockwise, -1 clockwise. The straight part from P meets
// the circle tangentially at angle phi_P + d acos(r/|P|), and leaves it towards S
// at phi_S - d acos(r/|S|).
struct CircleWrap {
    double theta1, theta2, sweep;  // tangent angles and the arc's angle (>= 0)
    double d1, d2;                  // straight lengths P-T1 and T2-S
    double total(double r) const { return d1 + r * sweep + d2; }
    Vec2 t1(double r) const { return {r * std::cos(theta1), r * std::sin(theta1)}; }
    Vec2 t2(double r) const { return {r * std::cos(theta2), r * std::sin(theta2)}; }
    // The point halfway along the arc, for the quadrant test.
    Vec2 middle(double r, int direction) const {
        const double a = theta1 + direction * 0.5 * sweep;
        return {r * std::cos(a), r * std::sin(a)};
    }
};

CircleWrap circleWrap(const Vec2& p, const Vec2& s, double r, int direction) {
    const double rp = p.norm(), rs = s.norm();
    CircleWrap w;
    w.theta1 = std::atan2(p[1], p[0]) + direction * std::acos(r / rp);
    w.theta2 = std::atan2(s[1], s[0]) - direction * std::acos(r / rs);
    w.sweep = wrapAngle(direction * (w.theta2 - w.theta1));
    w.d1 = std::sqrt(std::max(0.0, rp * rp - r * r));
    w.d2 = std::sqrt(std::max(0.0, rs * rs - r * r));
    return w;
}

// The point of segment a-b nearest the origin (2-D).
Vec2 nearestToOrigin(const Vec2& a, const Vec2& b) {
    const Vec2 d = b - a;
    const double dd = SimTK::dot(d, d);
    const double t = dd > 0 ? std::min(1.0, std::max(0.0, -SimTK::dot(a, d) / dd)) : 0.0;
    return a + t * d;
}

// In a plane: P and S outside the circle; whether and which way the path wraps.
// `side(x)` > 0 for a point on the quadrant's side (always 1 without a quadrant).
template <class Side>
bool chooseWay(const Vec2& p, const Vec2& s, double r, bool constrained, const Side& side, CircleWrap& out,
               int& direction) {
    const Vec2 nearest = nearestToOrigin(p, s);
    const bool touches = nearest.norm() < r;
    if (!touches && (!constrained || side(nearest) >= 0)) return false;
    bool found = false;
    for (int d : {+1, -1}) {
        const CircleWrap w = circleWrap(p, s, r, d);
        if (constrained && side(w.middle(r, d)) < 0) continue;
        if (!found || w.total(r) < out.total(r)) out = w, direction = d, found = true;
    }
    return found;
}

}  // namespace

WrapQuadrant parseQuadrant(const std::string& q) {
    WrapQuadrant out;
    if (q.size() == 2 && (q[0] == '+' || q[0] == '-') && q[1] >= 'x' && q[1] <= 'z') {
        out.axis = q[1] - 'x';
        out.sign = q[0] == '+' ? 1 : -1;
    }
    return out;
}

namespace {

// WrapCylinder.cpp and WrapMath.cpp's constants.
constexpr double kTangencyThreshold = 0.1 * M_PI / 180.0;  // rad: "tangency to within" this
constexpr int kMaxTangentIterations = 100;
constexpr double kSpiralStep = 0.002;    // m: one wrap point per this much spiral
constexpr double kLineEpsilon = 1e-5;    // IntersectLineSegPlane's parallel and range tolerance
constexpr double kRoundoff = 2e-13;      // SimmMacros' ROUNDOFF_ERROR
const Vec3 kAxis(0, 0, 1);

// OpenSim's DSIGN: zero counts as positive.
int signOf(double x) { return x >= 0.0 ? 1 : -1; }

Vec3 unitOrZero(const Vec3& v) {
    const double n = v.norm();
    return n >= SimTK::Eps ? v / n : Vec3(0);
}

// The closest points of the lines a0-a1 and b0-b1 (WrapMath::IntersectLines):
// on the first, with its parameter along a0 -> a1, and on the second. False
// when they are parallel.
bool closestPointsOfLines(const Vec3& a0, const Vec3& a1, const Vec3& b0, const Vec3& b1, Vec3& onA, double& sA,
                          Vec3& onB) {
    Vec3 ua = a1 - a0, ub = b1 - b0;
    const double la = ua.norm();
    ua = unitOrZero(ua);
    ub = unitOrZero(ub);
    const Vec3 n = ua % ub;
    const double denom = n.normSqr();
    if (std::fabs(denom) <= kRoundoff) {
        sA = SimTK::NaN;
        return false;
    }
    const Vec3 d = b0 - a0;
    // Cramer's rule: the determinants of rows (d, u, n) are triple products.
    onB = b0 + (SimTK::dot(d, ua % n) / denom) * ub;
    const double s = SimTK::dot(d, ub % n) / denom;
    onA = a0 + s * ua;
    sA = s / la;
    return true;
}

// Where the line through `x` along the axis (x -+ 10 m) meets the plane n.y + d = 0
// (WrapMath::IntersectLineSegPlane).
bool slideAlongAxisOntoPlane(const Vec3& x, const Vec3& n, double d, Vec3& hit) {
    const Vec3 a = x - 10.0 * kAxis, span = 20.0 * kAxis;
    const double along = SimTK::dot(span, n);
    if (std::fabs(along) < kLineEpsilon) return false;
    const double t = (-d - SimTK::dot(n, a)) / along;
    if (t < -kLineEpsilon || t > 1.0 + kLineEpsilon) return false;
    hit = a + t * span;
    return true;
}

// The two points where lines from x (outside the circle, at x's height) touch
// the cylinder: a on the side of axis x (x - axis), b on the other.
double tangentCandidates(const Vec3& x, double r, Vec3& a, Vec3& b) {
    const Vec3 onAxis(0, 0, x[2]);
    const double distance = (x - onAxis).norm();
    const Vec3 out = unitOrZero(x - onAxis);
    const double along = r * (r / distance);
    const Vec3 foot = onAxis + along * out;
    const double across = std::sqrt(r * r - along * along);
    const Vec3 side = kAxis % out;
    a = foot + across * side;
    b = foot - across * side;
    return distance;
}

// WrapCylinder::_adjust_tangent_point: when the line from `end` to the tangent
// point T and the spiral's first step from T (to `w`) climb the axis at angles
// more than the threshold apart, T moves along the axis, 1.5 times the way to
// where the line end-w passes T's axial line.
bool adjustTangentPoint(const Vec3& end, Vec3& t, const Vec3& w) {
    const double alpha = std::acos(SimTK::dot(unitOrZero(t - end), kAxis));
    const double omega = std::acos(SimTK::dot(unitOrZero(w - t), kAxis));
    if (std::fabs(alpha - omega) <= kTangencyThreshold) return false;
    const Vec3 endOnLine = t + SimTK::dot(end - t, kAxis) * kAxis;
    const Vec3 wOnLine = t + SimTK::dot(w - t, kAxis) * kAxis;
    Vec3 onChord, onLine;
    double s;
    if (closestPointsOfLines(end, w, endOnLine, wOnLine, onChord, s, onLine)) t += 1.5 * (onLine - t);
    return true;
}

}  // namespace

// OpenSim's WrapCylinder::wrapLine and _make_spiral_path, step for step (see the header).
WrapResult wrapCylinder(const Vec3& p, const Vec3& s, double r, double length, WrapQuadrant q, bool adjustTangents) {
    WrapResult out;
    const double rr = r * r;
    if (p[0] * p[0] + p[1] * p[1] < rr || s[0] * s[0] + s[1] * s[1] < rr) {
        out.status = WrapStatus::InsideRadius;
        return out;
    }
    // Whether the straight segment cuts the cylinder: its closest approach to
    // the (infinite) axis, strictly between P and S, nearer than r.
    Vec3 nearOnSegment(SimTK::NaN), nearOnAxis(SimTK::NaN);
    double tNear = SimTK::NaN;
    closestPointsOfLines(p, s, Vec3(0, 0, -0.5 * length), Vec3(0, 0, 0.5 * length), nearOnSegment, tNear, nearOnAxis);
    const bool cuts = (nearOnSegment - nearOnAxis).normSqr() < rr && tNear > 0.0 && tNear < 1.0;
    const bool constrained = q.axis >= 0;
    WrapStatus status = WrapStatus::Wrapped;
    if (!constrained) {
        if (!cuts) return out;
        status = WrapStatus::Mandatory;
    }
    const Vec3 pAxis(0, 0, p[2]), sAxis(0, 0, s[2]);
    Vec3 p1a, p1b, s2a, s2b;
    const double pDistance = tangentCandidates(p, r, p1a, p1b);
    const double sDistance = tangentCandidates(s, r, s2a, s2b);

    Vec3 t1, t2;
    bool farSide = false, longWrap = false;
    if (constrained) {
        const int ax = q.axis, sign = q.sign;
        const int sideP = signOf(p[ax]), sideS = signOf(s[ax]);
        if (sideP == sign || sideS == sign) {
            // An end on the quadrant's side: wrap if the segment cuts the
            // cylinder, or passes it on the other side with the ends on either
            // side; else not. (Both ends on the other side: always wrap.)
            if (cuts)
                status = WrapStatus::Mandatory;
            else if (sideP == sideS || signOf(nearOnSegment[ax]) == sign)
                return out;
        }
        const auto angle = [](const Vec3& u, const Vec3& v) { return std::acos(SimTK::dot(u, v) / (u.norm() * v.norm())); };
        const double alpha = angle(p1a - pAxis, s2b - sAxis), beta = angle(p1b - pAxis, s2a - sAxis);
        // Two ways round: A (p1a, s2b) and B (p1b, s2a). The candidates on the
        // quadrant's side choose; the far side of the apex when the chosen way's
        // angle is the larger one.
        const auto on = [&](const Vec3& x) { return signOf(x[ax]) == sign; };
        bool wayA;
        bool noneOnSide = false;
        if (on(p1a) && on(p1b))
            wayA = !on(s2a);
        else if (on(p1a) || on(p1b))
            wayA = on(p1a);
        else if (on(s2a) || on(s2b))
            wayA = !on(s2a);
        else
            wayA = alpha > beta, noneOnSide = true;
        t1 = wayA ? p1a : p1b;
        t2 = wayA ? s2b : s2a;
        farSide = noneOnSide || (wayA ? alpha > beta : !(alpha > beta));
        // More than half round: the tangent points' radii and the path's pulls disagree.
        longWrap = SimTK::dot((t1 - pAxis) + (t2 - sAxis), (t1 - p) + (t2 - s)) < 0.0;
    } else {
        // The pair of candidates whose radii are closest in direction.
        const Vec3 ua = unitOrZero(p1a - pAxis), ub = unitOrZero(p1b - pAxis);
        const Vec3 va = unitOrZero(s2a - sAxis), vb = unitOrZero(s2b - sAxis);
        const double aa = SimTK::dot(ua, va), ab = SimTK::dot(ua, vb), ba = SimTK::dot(ub, va),
                     bb = SimTK::dot(ub, vb);
        if (aa > ab && aa > ba && aa > bb)
            t1 = p1a, t2 = s2a;
        else if (ab > ba && ab > bb)
            t1 = p1a, t2 = s2b;
        else if (ba > bb)
            t1 = p1b, t2 = s2a;
        else
            t1 = p1b, t2 = s2b;
    }

    // The apex: on the surface at the height of the segment's point that
    // divides it as the ends' distances from the axis do, on the near side of
    // the axis (the far side for a far-side wrap).
    const Vec3 middle = p + (pDistance / (pDistance + sDistance)) * (s - p);
    const Vec3 middleAxis(0, 0, middle[2]);
    const Vec3 throughEnds = unitOrZero(unitOrZero(unitOrZero(p - middleAxis) % unitOrZero(s - middleAxis)));
    const Vec3 apex1 = middleAxis + r * unitOrZero(kAxis % throughEnds);
    const Vec3 apex2 = middleAxis + r * unitOrZero(throughEnds % kAxis);
    const bool firstNearer = (middle - apex1).normSqr() < (middle - apex2).normSqr();
    const Vec3 apex = firstNearer != farSide ? apex1 : apex2;
    // The tangent points' heights: slid along the axis onto the plane through
    // P, S and the apex, each only if that brings it nearer the other end's height.
    const Vec3 n = unitOrZero(unitOrZero(p - apex) % unitOrZero(s - apex));
    const double d = -SimTK::dot(p, n);
    // WrapMath::GetClosestPointOnLineToPoint onto the line through P's axis
    // point along S's (the axis, unless S is at height 0).
    const auto onAxis = [&](const Vec3& x) { return sAxis.norm() >= SimTK::Eps ? Vec3(0, 0, x[2]) : pAxis; };
    Vec3 hit;
    if (slideAlongAxisOntoPlane(t1, n, d, hit) && (onAxis(hit) - sAxis).normSqr() < (pAxis - sAxis).normSqr()) t1 = hit;
    if (slideAlongAxisOntoPlane(t2, n, d, hit) && (onAxis(hit) - pAxis).normSqr() < (sAxis - pAxis).normSqr()) t2 = hit;
    // The finite length: both tangent points beyond the same or either end.
    const double half = 0.5 * length;
    if ((t1[2] < -half || t1[2] > half) && (t2[2] < -half || t2[2] > half)) return out;

    // The spiral from T1 to T2: the signed turn between their radii (the
    // complement to a full turn for a long wrap) and the axial rise.
    const double sense = longWrap ? -1.0 : 1.0;
    double theta = 0, rise = 0, arc = 0;
    const auto spiral = [&] {
        rise = t2[2] - t1[2];
        const Vec3 u(t1[0], t1[1], 0), v(t2[0], t2[1], 0);
        theta = std::atan2(SimTK::dot(u % v, kAxis), SimTK::dot(u, v));
        if (longWrap) theta = 2.0 * M_PI - theta;
        arc = std::sqrt(r * theta * r * theta + rise * rise);
    };
    const auto spiralPoint = [&](double f) {
        const double a = sense * f * theta, c = std::cos(a), sn = std::sin(a);
        return Vec3(c * t1[0] - sn * t1[1], sn * t1[0] + c * t1[1], t1[2] + f * rise);
    };
    for (int iterations = 0;; ++iterations) {
        spiral();
        const int steps = std::max(1, static_cast<int>(arc / kSpiralStep));
        if (!adjustTangents || iterations >= kMaxTangentIterations || steps < 2) break;
        // The spiral's second point from each end, T1 moved first (as OpenSim does).
        const Vec3 w1 = spiralPoint(1.0 / steps);
        const bool moved1 = adjustTangentPoint(p, t1, w1);
        const Vec3 w2 = spiralPoint(1.0 - 1.0 / steps);
        const bool moved2 = adjustTangentPoint(s, t2, w2);
        if (!moved1 && !moved2) break;
    }
    out.wrapped = true;
    out.status = status;
    out.t1 = t1;
    out.t2 = t2;
    out.arc = arc;
    return out;
}

WrapResult wrapSphere(const Vec3& p, const Vec3& s, double r, WrapQuadrant q) {
    WrapResult out;
    if (p.norm() <= r || s.norm() <= r) {
        out.status = WrapStatus::InsideRadius;
        return out;
    }
    // The plane through P, S and the centre, with basis e1 along P.
    const Vec3 e1 = p / p.norm();
    Vec3 n = p % s;
    if (n.norm() < 1e-12 * p.norm() * s.norm()) {
        // P, centre and S in a line: any plane holds them; take the quadrant's axis
        // (or the first one not along P) to fix it.
        Vec3 axis(0);
        axis[q.axis >= 0 ? q.axis : (std::fabs(e1[0]) < 0.9 ? 0 : 1)] = 1;
        n = e1 % axis;
        if (n.norm() < 1e-12) n = e1 % Vec3(0, 0, 1);
    }
    const Vec3 e2 = (n / n.norm()) % e1;
    const auto inPlane = [&](const Vec3& x) { return Vec2(SimTK::dot(x, e1), SimTK::dot(x, e2)); };
    const auto back = [&](const Vec2& x) { return x[0] * e1 + x[1] * e2; };
    const bool constrained = q.axis >= 0;
    const auto side = [&](const Vec2& x) { return q.sign * back(x)[q.axis]; };
    CircleWrap w;
    int direction = 1;
    if (!chooseWay(inPlane(p), inPlane(s), r, constrained, side, w, direction)) return out;
    out.wrapped = true;
    // OpenSim's WrapSphere calls a wrap mandatory only with a quadrant, when the
    // straight stretch cuts the sphere.
    out.status = constrained && nearestToOrigin(inPlane(p), inPlane(s)).norm() < r ? WrapStatus::Mandatory
                                                                                  : WrapStatus::Wrapped;
    out.t1 = back(w.t1(r));
    out.t2 = back(w.t2(r));
    out.arc = r * w.sweep;
    return out;
}

}  // namespace sinew

#include "path/wrap_geometry.h"

#include <cmath>
#include <string>

namespace sinew {
namespace {

using SimTK::Vec2;
using SimTK::Vec3;

constexpr double kTwoPi = 2.0 * M_PI;

double wrapAngle(double a) {
    a = std::fmod(a, kTwoPi);
    return a < 0 ? a + kTwoPi : a;
}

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

WrapResult wrapCylinder(const Vec3& p, const Vec3& s, double r, double length, WrapQuadrant q) {
    WrapResult out;
    const Vec2 p2(p[0], p[1]), s2(s[0], s[1]);
    // OpenSim gives no wrap for a point inside the cylinder.
    if (p2.norm() <= r || s2.norm() <= r) return out;
    // A quadrant along the axis does not constrain the way round.
    const bool constrained = q.axis == 0 || q.axis == 1;
    const auto side = [&](const Vec2& x) { return q.sign * x[q.axis]; };
    CircleWrap w;
    int direction = 1;
    if (!chooseWay(p2, s2, r, constrained, side, w, direction)) return out;
    // Unrolled, the path is one straight line: z grows in proportion to the planar length.
    const double planar = w.total(r), dz = s[2] - p[2];
    const double z1 = p[2] + dz * w.d1 / planar, z2 = p[2] + dz * (w.d1 + r * w.sweep) / planar;
    // The contact must touch the cylinder's extent.
    if ((z1 > 0.5 * length && z2 > 0.5 * length) || (z1 < -0.5 * length && z2 < -0.5 * length)) return out;
    const Vec2 t1 = w.t1(r), t2 = w.t2(r);
    out.wrapped = true;
    out.t1 = Vec3(t1[0], t1[1], z1);
    out.t2 = Vec3(t2[0], t2[1], z2);
    out.arc = r * w.sweep * std::sqrt(1.0 + (dz / planar) * (dz / planar));
    return out;
}

WrapResult wrapSphere(const Vec3& p, const Vec3& s, double r, WrapQuadrant q) {
    WrapResult out;
    if (p.norm() <= r || s.norm() <= r) return out;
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
    out.t1 = back(w.t1(r));
    out.t2 = back(w.t2(r));
    out.arc = r * w.sweep;
    return out;
}

}  // namespace sinew

#include "path/wrap_torus.h"

#include <cmath>

#include "path/surface_geodesic.h"

namespace sinew {
namespace {

using SimTK::Vec3;

// F = (rho - R)^2 + z^2 - r^2, rho = |(x, y)|: grad F / 2 = x - R rho^ (the
// offset from the centre circle), and its derivative along v is
// v - (R / rho) (t . v) t, t the unit tangent of the circle through x.
struct TorusSurface {
    double ring;  // R
    Vec3 w(const Vec3& x) const {
        const double rho = std::sqrt(x[0] * x[0] + x[1] * x[1]);
        return {x[0] - ring * x[0] / rho, x[1] - ring * x[1] / rho, x[2]};
    }
    Vec3 dw(const Vec3& x, const Vec3& v) const {
        const double rho = std::sqrt(x[0] * x[0] + x[1] * x[1]);
        const Vec3 t(-x[1] / rho, x[0] / rho, 0);
        return v - (ring / rho) * SimTK::dot(t, v) * t;
    }
};

// The local cylinder at the centre-circle point C = R (cos a, sin a, 0), in
// OpenSim's axes: x towards the ring's axis, y = -z of W, z = x cross y along the circle.
struct LocalCylinder {
    Vec3 c, x, y, z;
    explicit LocalCylinder(double ring, double angle) {
        const Vec3 radial(std::cos(angle), std::sin(angle), 0);
        c = ring * radial;
        x = -radial;
        y = Vec3(0, 0, -1);
        z = x % y;
    }
    Vec3 toCylinder(const Vec3& p) const {
        const Vec3 d = p - c;
        return {SimTK::dot(d, x), SimTK::dot(d, y), SimTK::dot(d, z)};
    }
    Vec3 toTorus(const Vec3& p) const { return c + p[0] * x + p[1] * y + p[2] * z; }
};

// Squared distance of a point to the centre circle.
double circleDistance2(const Vec3& x, double ring) {
    const double rho = std::sqrt(x[0] * x[0] + x[1] * x[1]);
    return (rho - ring) * (rho - ring) + x[2] * x[2];
}

// OpenSim's DSIGN: 0 counts as positive.
int signOf(double v) { return v >= 0 ? 1 : -1; }

// The angle of the centre-circle point nearest the segment P-S, among segment
// points whose nearest circle point lies on the quadrant's side; false if none.
// OpenSim minimises along the line from each end by Levenberg-Marquardt;
// here the segment is sampled and the best sample refined by golden section.
bool nearestCircleAngle(const Vec3& p, const Vec3& s, double ring, WrapQuadrant q, double& angle) {
    const auto onSide = [&](const Vec3& x) {
        if (q.axis < 0) return true;
        return signOf(q.axis == 2 ? 0.0 : x[q.axis]) == q.sign;
    };
    constexpr int kSamples = 64;
    int best = -1;
    double bestD = 0;
    for (int i = 0; i <= kSamples; ++i) {
        const Vec3 x = p + (double(i) / kSamples) * (s - p);
        if (!onSide(x)) continue;
        const double d = circleDistance2(x, ring);
        if (best < 0 || d < bestD) best = i, bestD = d;
    }
    if (best < 0) return false;
    double lo = std::max(0.0, (best - 1.0) / kSamples), hi = std::min(1.0, (best + 1.0) / kSamples);
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    const auto f = [&](double u) { return circleDistance2(p + u * (s - p), ring); };
    double u1 = hi - g * (hi - lo), u2 = lo + g * (hi - lo), f1 = f(u1), f2 = f(u2);
    for (int k = 0; k < 60; ++k) {
        if (f1 < f2) hi = u2, u2 = u1, f2 = f1, u1 = hi - g * (hi - lo), f1 = f(u1);
        else lo = u1, u1 = u2, f1 = f2, u2 = lo + g * (hi - lo), f2 = f(u2);
    }
    Vec3 x = p + (0.5 * (lo + hi)) * (s - p);
    // The refined point may have crossed to the other side: keep the sample then.
    if (!onSide(x)) x = p + (double(best) / kSamples) * (s - p);
    if (x[0] == 0 && x[1] == 0) return false;  // on the ring's axis: every circle point is nearest
    angle = std::atan2(x[1], x[0]);
    return true;
}

// OpenSim's decision and path over the local cylinder ("+x": the side facing
// the ring's axis), in W.
bool cylinderWrap(const Vec3& p, const Vec3& s, double tube, double ring, WrapQuadrant q, WrapResult& out) {
    double angle = 0;
    if (!nearestCircleAngle(p, s, ring, q, angle)) return false;
    const LocalCylinder cyl(ring, angle);
    constexpr double kCylinderLength = 10000.0;  // OpenSim's CYL_LENGTH
    out = wrapCylinder(cyl.toCylinder(p), cyl.toCylinder(s), tube, kCylinderLength, parseQuadrant("+x"));
    if (!out.wrapped) return false;
    out.t1 = cyl.toTorus(out.t1);
    out.t2 = cyl.toTorus(out.t2);
    return true;
}

double angleDistance(double a, double b) {
    const double d = std::fmod(std::fabs(a - b), 2 * M_PI);
    return std::min(d, 2 * M_PI - d);
}

}  // namespace

WrapResult wrapTorusCylinder(const Vec3& p, const Vec3& s, double tube, double ring, WrapQuadrant q) {
    WrapResult out;
    if (!cylinderWrap(p, s, tube, ring, q, out)) return WrapResult();
    return out;
}

WrapResult wrapTorus(const Vec3& p, const Vec3& s, double tube, double ring, WrapQuadrant q) {
    WrapResult cylinder;
    if (!cylinderWrap(p, s, tube, ring, q, cylinder)) return WrapResult();
    // P's silhouette by the meridian angle theta of T1: in the meridian plane the
    // tube's normal n = cos(phi) rho^ + sin(phi) z^ must satisfy n . (C - P) + r = 0,
    // i.e. A cos(phi) + B sin(phi) = -r with A = R - P . rho^, B = -P_z; of its
    // two solutions, the branch nearer the cylinder's tangent point.
    const auto phiOf = [&](double theta, int branch, double& phi) {
        const Vec3 radial(std::cos(theta), std::sin(theta), 0);
        const double A = ring - SimTK::dot(p, radial), B = -p[2];
        const double H = std::sqrt(A * A + B * B);
        if (!(H > tube)) return false;
        phi = std::atan2(B, A) + branch * std::acos(-tube / H);
        return true;
    };
    const Vec3& c1 = cylinder.t1;
    const double theta0 = std::atan2(c1[1], c1[0]);
    const double phi0 = std::atan2(c1[2], std::sqrt(c1[0] * c1[0] + c1[1] * c1[1]) - ring);
    double phiPlus = 0, phiMinus = 0;
    if (!phiOf(theta0, 1, phiPlus) || !phiOf(theta0, -1, phiMinus)) return cylinder;
    const int branch = angleDistance(phiPlus, phi0) <= angleDistance(phiMinus, phi0) ? 1 : -1;
    const auto start = [&](double theta, Vec3& t1, Vec3& v1) {
        double phi = 0;
        if (!phiOf(theta, branch, phi)) {
            t1 = v1 = Vec3(NAN);
            return;
        }
        const Vec3 radial(std::cos(theta), std::sin(theta), 0);
        t1 = ring * radial + tube * (std::cos(phi) * radial + std::sin(phi) * Vec3(0, 0, 1));
        const Vec3 d = t1 - p;
        v1 = d / d.norm();
    };
    const geodesic::Solution g = geodesic::solve(TorusSurface{ring}, start, s, theta0, cylinder.arc, tube);
    if (!g.converged) return cylinder;
    WrapResult out;
    out.wrapped = true;
    out.status = cylinder.status;  // the decision is the cylinder's (above)
    out.t1 = g.t1;
    out.t2 = g.t2;
    out.arc = g.length;
    return out;
}

}  // namespace sinew

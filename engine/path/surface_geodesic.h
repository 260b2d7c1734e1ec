// Geodesics on a smooth implicit surface F(x) = 0 by shooting, for the wraps
// that have no closed-form shortest path (ellipsoid, torus).
//
// A wrapped path P -> T1 -> (geodesic) -> T2 -> S is shortest (or at least
// stationary) when T1 lies on P's silhouette (the line P-T1 touches the
// surface), the geodesic leaves T1 along P -> T1, and it arrives at T2 heading
// straight for S (S on T2's tangent line along the geodesic). The caller
// parametrises P's silhouette by one angle theta; the geodesic is shot from
// T1(theta) for a length l, and Newton's method solves the two end conditions
//   g(theta, l) = ((S - X).n, (S - X).(n x V)) = 0
// (X, V the end point and direction, n the unit normal at X) for theta and l.
//
// The geodesic equation on F = 0 (arc length s): x'' = -(x'^T H x' / |grad F|^2) grad F,
// H the Hessian of F. A surface supplies w(x) = c grad F (any constant c > 0)
// and dw(x, v) = c H v, the derivative of w along v; then
// x'' = -(v . dw(x, v) / |w|^2) w, free of c. It is integrated by the
// classical Runge-Kutta method with fixed numbers of steps, so that the
// computed length is a smooth function of P and S. Why so accurately: the
// moment arms take the path as stationary, which for the integrated curve
// holds only to its discretisation error (the conserved V . dX/dtheta of a
// geodesic drifts); with 128 plain steps that left 1e-7 m in arm26's moment
// arms, with 256 and 128 steps Richardson-extrapolated 3e-9 m.
#pragma once

#include <cmath>

#include "model/simbody.h"

namespace sinew::geodesic {

/// Runge-Kutta steps per precise geodesic (with half as many for Richardson's
/// extrapolation), and per coarse one while Newton is far from the solution.
constexpr int kSteps = 256;
constexpr int kCoarseSteps = 32;

struct Shot {
    SimTK::Vec3 x, v;  ///< end point and unit direction
    SimTK::Vec3 mid;   ///< the point halfway along
};

// Always inlined: called four times per Runge-Kutta step, an out-of-line call
// (GCC's choice) cost about as much as the arithmetic (callgrind on arm26).
template <class Surface>
[[gnu::always_inline]] inline SimTK::Vec3 acceleration(const Surface& surface, const SimTK::Vec3& x, const SimTK::Vec3& v) {
    const SimTK::Vec3 w = surface.w(x);
    return -(SimTK::dot(v, surface.dw(x, v)) / w.normSqr()) * w;
}

/// The geodesic from x leaving along unit tangent v, `length` long (m), in
/// `steps` classical Runge-Kutta steps.
template <class Surface>
Shot shootSteps(const Surface& surface, SimTK::Vec3 x, SimTK::Vec3 v, double length, int steps) {
    const double h = length / steps;
    Shot out;
    for (int i = 0; i < steps; ++i) {
        if (i == steps / 2) out.mid = x;
        const SimTK::Vec3 a1 = acceleration(surface, x, v);
        const SimTK::Vec3 x2 = x + 0.5 * h * v, v2 = v + 0.5 * h * a1;
        const SimTK::Vec3 a2 = acceleration(surface, x2, v2);
        const SimTK::Vec3 x3 = x + 0.5 * h * v2, v3 = v + 0.5 * h * a2;
        const SimTK::Vec3 a3 = acceleration(surface, x3, v3);
        const SimTK::Vec3 x4 = x + h * v3, v4 = v + h * a3;
        const SimTK::Vec3 a4 = acceleration(surface, x4, v4);
        x += (h / 6) * (v + 2 * v2 + 2 * v3 + v4);
        v += (h / 6) * (a1 + 2 * a2 + 2 * a3 + a4);
    }
    out.x = x;
    out.v = v;
    return out;
}

/// The geodesic by `steps` and steps / 2 steps, Richardson-extrapolated (the
/// h^4 error term cancels).
template <class Surface>
Shot shoot(const Surface& surface, const SimTK::Vec3& x, const SimTK::Vec3& v, double length, int steps = kSteps) {
    const Shot fine = shootSteps(surface, x, v, length, steps);
    const Shot coarse = shootSteps(surface, x, v, length, steps / 2);
    Shot out;
    out.x = fine.x + (fine.x - coarse.x) / 15;
    out.v = fine.v + (fine.v - coarse.v) / 15;
    out.mid = fine.mid;
    return out;
}

/// The end conditions g and their derivative along the length.
template <class Surface>
void endConditions(const Surface& surface, const Shot& e, const SimTK::Vec3& s, SimTK::Vec2& g, SimTK::Vec2& dgdl) {
    const SimTK::Vec3 w = surface.w(e.x);
    const double wn = w.norm();
    const SimTK::Vec3 n = w / wn;
    const SimTK::Vec3 b = n % e.v;
    const SimTK::Vec3 d = s - e.x;
    g = SimTK::Vec2(SimTK::dot(d, n), SimTK::dot(d, b));
    // Along the length: dX = V, dV = the geodesic's acceleration, dn = (I - n n^T) dw / |w|.
    const SimTK::Vec3 dwv = surface.dw(e.x, e.v);
    const SimTK::Vec3 dn = (dwv - SimTK::dot(n, dwv) * n) / wn;
    const SimTK::Vec3 db = dn % e.v + n % acceleration(surface, e.x, e.v);
    dgdl = SimTK::Vec2(-SimTK::dot(e.v, n) + SimTK::dot(d, dn), -SimTK::dot(e.v, b) + SimTK::dot(d, db));
}

struct Solution {
    bool converged = false;
    double theta = 0, length = 0;
    SimTK::Vec3 t1, t2, mid;
};

/// Solves the end conditions for theta and the length, from (theta0, length0).
/// `start(theta, t1, v1)` gives T1 on P's silhouette and the unit direction
/// from P through it. `scale` is the surface's size (m), for the tolerances.
/// Converged only with a positive length, S ahead of T2, and g below 1e-10 scale.
/// `steps`: Runge-Kutta steps of a precise shot (more for sharply curved surfaces).
/// `coarseOnly`: solved on coarse shots alone (within their discretisation error,
/// ~1e-5 rad), for a starting point of another solve.
template <class Surface, class Start>
Solution solve(const Surface& surface, const Start& start, const SimTK::Vec3& s, double theta0, double length0,
               double scale, int steps = kSteps, bool coarseOnly = false) {
    Solution out;
    double theta = theta0, length = length0;
    SimTK::Vec3 t1, v1;
    // Newton runs on coarse shots first (kCoarseSteps), then finishes on precise
    // ones; dg/dtheta always comes from coarse shots (a forward difference),
    // close enough to keep the convergence fast.
    // The first precise shot is Richardson-extrapolated (shoot); the later ones,
    // within Newton's last steps of it (about the coarse shots' discretisation
    // error, 1e-6 rad), reuse its correction (fine - coarse) / 15 instead of
    // shooting the half-step geodesic again: the correction is the smooth h^4
    // error term, so it moves by its own size times that step, below 1e-15 m.
    bool precise = false, haveCorrection = false;
    SimTK::Vec3 correctionX, correctionV;
    auto evaluate = [&](bool fine, double th, double l, Shot& e, SimTK::Vec2& g, SimTK::Vec2& dgdl) {
        start(th, t1, v1);
        if (!fine) {
            e = shootSteps(surface, t1, v1, l, kCoarseSteps * steps / kSteps);
        } else if (!haveCorrection) {
            e = shootSteps(surface, t1, v1, l, steps);
            const Shot half = shootSteps(surface, t1, v1, l, steps / 2);
            correctionX = (e.x - half.x) / 15;
            correctionV = (e.v - half.v) / 15;
            e.x += correctionX;
            e.v += correctionV;
            haveCorrection = true;
        } else {
            e = shootSteps(surface, t1, v1, l, steps);
            e.x += correctionX;
            e.v += correctionV;
        }
        endConditions(surface, e, s, g, dgdl);
    };
    Shot e;
    SimTK::Vec2 g, dgdl;
    evaluate(precise, theta, length, e, g, dgdl);
    constexpr double kTheta = 1e-7;  // rad; forward difference for dg/dtheta
    constexpr double kMaxThetaStep = 0.2, kMaxLengthStep = 0.3;  // rad; fraction of the length
    for (int iteration = 0; iteration < 60; ++iteration) {
        if (!std::isfinite(g[0]) || !std::isfinite(g[1])) return out;
        Shot ed;
        SimTK::Vec2 g0 = g, gd, unused;
        if (precise) evaluate(false, theta, length, ed, g0, unused);
        evaluate(false, theta + kTheta, length, ed, gd, unused);
        const SimTK::Vec2 dgdt = (gd - g0) / kTheta;
        const double det = dgdt[0] * dgdl[1] - dgdt[1] * dgdl[0];
        if (!(std::fabs(det) > 1e-300)) return out;
        double stepTheta = -(g[0] * dgdl[1] - g[1] * dgdl[0]) / det;
        double stepLength = -(dgdt[0] * g[1] - dgdt[1] * g[0]) / det;
        // A trust region keeps Newton on the way round it started on (elsewhere
        // lie other geodesics, winding or going round another side).
        const double reach = std::max(std::fabs(stepTheta) / kMaxThetaStep,
                                      std::fabs(stepLength) / (kMaxLengthStep * std::max(length, 0.1 * scale)));
        if (reach > 1) stepTheta /= reach, stepLength /= reach;
        // On precise shots, a Newton step already below the stopping size is not
        // taken: it would cost a precise shot (a third of arm26's solve) only to
        // move theta and the length by less than 1e-10, and the wrapped length,
        // stationary there, by far less (1e-12 m on 1000 random arm26 poses).
        if (precise && std::fabs(stepTheta) < 1e-10 && std::fabs(stepLength) < 1e-10 * scale &&
            g.norm() < 1e-10 * scale)
            break;
        // Backtrack until |g| does not grow and the length stays positive.
        double lambda = 1.0;
        bool accepted = false;
        Shot en;
        SimTK::Vec2 gn, dgdln;
        for (int k = 0; k < 30; ++k) {
            const double ln = length + lambda * stepLength;
            if (ln > 0) {
                evaluate(precise, theta + lambda * stepTheta, ln, en, gn, dgdln);
                accepted = std::isfinite(gn[0]) && std::isfinite(gn[1]) &&
                           (gn.norm() <= g.norm() || g.norm() < 1e-14 * scale);
                if (accepted) break;
            }
            lambda *= 0.5;
        }
        if (!accepted && !precise) return out;
        if (accepted) {
            theta += lambda * stepTheta;
            length += lambda * stepLength;
            e = en, g = gn, dgdl = dgdln;
        }
        // The next step would be about 1e-5 of this one (the coarse dg/dtheta's
        // relative error): after a step below 1e-10 the solution is at roundoff.
        const bool small = std::fabs(lambda * stepTheta) < 1e-10 && std::fabs(lambda * stepLength) < 1e-10 * scale;
        if (precise && (small || !accepted)) break;
        if (!precise && std::fabs(lambda * stepTheta) < 1e-8 && std::fabs(lambda * stepLength) < 1e-8 * scale) {
            precise = true;
            if (coarseOnly) break;  // the coarse shots' solution, converged
            evaluate(precise, theta, length, e, g, dgdl);
        }
    }
    start(theta, t1, v1);
    out.converged = precise && length > 0 && g.norm() < 1e-10 * scale && SimTK::dot(s - e.x, e.v) > 0;
    out.theta = theta;
    out.length = length;
    out.t1 = t1;
    out.t2 = e.x;
    out.mid = e.mid;
    return out;
}

}  // namespace sinew::geodesic

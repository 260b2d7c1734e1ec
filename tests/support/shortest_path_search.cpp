#include "support/shortest_path_search.h"

#include <cmath>

namespace sinew::test {
namespace {

using SimTK::Vec3;

// Refines `pts` by one local minimisation of |a - x| + |x - b| over the surface
// at vertex i (a, b its neighbours): Newton in the tangent plane on the
// Lagrangian's Hessian, then back onto the surface. Returns the move.
double relaxVertex(const SearchSurface& surface, const Vec3& a, Vec3& x, const Vec3& b) {
    const Vec3 x0 = x;
    for (int it = 0; it < 3; ++it) {
        const Vec3 da = a - x, db = b - x;
        const double la = da.norm(), lb = db.norm();
        if (la == 0 || lb == 0) return 0;
        const Vec3 ua = da / la, ub = db / lb;
        const Vec3 grad = -(ua + ub);
        const Vec3 w = surface.w(x);
        const double wn = w.norm();
        const Vec3 n = w / wn;
        Vec3 e = n % Vec3(1, 0, 0);
        if (e.norm() < 0.5) e = n % Vec3(0, 1, 0);
        e = e / e.norm();
        const Vec3 f = n % e;
        const double mu = SimTK::dot(grad, n) / wn;
        const auto hess = [&](const Vec3& u, const Vec3& v) {
            return (SimTK::dot(u, v) - SimTK::dot(u, ua) * SimTK::dot(v, ua)) / la +
                   (SimTK::dot(u, v) - SimTK::dot(u, ub) * SimTK::dot(v, ub)) / lb -
                   mu * SimTK::dot(u, surface.dw(x, v));
        };
        const double hee = hess(e, e), hef = 0.5 * (hess(e, f) + hess(f, e)), hff = hess(f, f);
        const double ge = SimTK::dot(grad, e), gf = SimTK::dot(grad, f);
        const double det = hee * hff - hef * hef;
        // Newton where the Lagrangian's Hessian is positive definite, else a
        // gradient step; never more than half the shorter neighbour's distance.
        double se = -ge * 0.02 * std::min(la, lb), sf = -gf * 0.02 * std::min(la, lb);
        if (det > 0 && hee > 0) se = -(hff * ge - hef * gf) / det, sf = -(hee * gf - hef * ge) / det;
        const double step = std::hypot(se, sf), limit = 0.5 * std::min(la, lb);
        if (step > limit) se *= limit / step, sf *= limit / step;
        x = surface.retract(x + se * e + sf * f);
    }
    return (x - x0).norm();
}

double polylineLength(const Vec3& p, const std::vector<Vec3>& pts, const Vec3& s) {
    double L = (pts.front() - p).norm() + (s - pts.back()).norm();
    for (size_t i = 1; i < pts.size(); ++i) L += (pts[i] - pts[i - 1]).norm();
    return L;
}

}  // namespace

SearchResult searchShortestPath(const SearchSurface& surface, const Vec3& p, const Vec3& s,
                                const std::vector<Vec3>& seed, int finest) {
    std::vector<Vec3> pts = seed;
    for (Vec3& x : pts) x = surface.retract(x);
    // Up to 8 points by subdivision, then doubling.
    double previous = 0, current = 0;
    while (true) {
        const int m = static_cast<int>(pts.size());
        for (int sweep = 0; sweep < 20 * m + 200; ++sweep) {
            double moved = 0;
            for (int i = 0; i < m; ++i) {
                const Vec3& a = i == 0 ? p : pts[i - 1];
                const Vec3& b = i + 1 == m ? s : pts[i + 1];
                moved = std::max(moved, relaxVertex(surface, a, pts[i], b));
            }
            if (moved < 1e-15) break;
        }
        previous = current;
        current = polylineLength(p, pts, s);
        if (m >= finest) break;
        std::vector<Vec3> finer;
        for (int i = 0; i < m; ++i) {
            finer.push_back(pts[i]);
            if (i + 1 < m) finer.push_back(surface.retract(0.5 * (pts[i] + pts[i + 1])));
        }
        pts = finer;
    }
    SearchResult out;
    out.finestLength = current;
    // Chord error ~ 1/M^2 with M nearly doubling: Richardson.
    out.length = (4 * current - previous) / 3;
    out.points = pts;
    return out;
}

}  // namespace sinew::test

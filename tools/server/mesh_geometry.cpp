#include <cmath>
#include <limits>

#include "mesh.h"

namespace sinew::server {

namespace {
using V = std::array<double, 3>;
V sub(const V& a, const V& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V add(const V& a, const V& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
V mul(const V& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double dot(const V& a, const V& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V cross(const V& a, const V& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }

// Ericson 2005, section 5.1.5: the Voronoi region of p decides which feature
// (vertex, edge or face) of triangle abc is closest.
V closestOnTriangle(const V& p, const V& a, const V& b, const V& c) {
    const V ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
    const double d1 = dot(ab, ap), d2 = dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return a;
    const V bp = sub(p, b);
    const double d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return add(a, mul(ab, d1 / (d1 - d3)));
    const V cp = sub(p, c);
    const double d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return add(a, mul(ac, d2 / (d2 - d6)));
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
        return add(b, mul(sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6))));
    const double denom = 1.0 / (va + vb + vc);
    return add(a, add(mul(ab, vb * denom), mul(ac, vc * denom)));
}
}  // namespace

void computeVertexNormals(Mesh& mesh) {
    mesh.normals.assign(mesh.positions.size(), V{0, 0, 0});
    for (const auto& t : mesh.triangles) {
        // The cross product's length is twice the area: the sum is area-weighted.
        const V n = cross(sub(mesh.positions[t[1]], mesh.positions[t[0]]), sub(mesh.positions[t[2]], mesh.positions[t[0]]));
        for (unsigned i : t) mesh.normals[i] = add(mesh.normals[i], n);
    }
    for (auto& n : mesh.normals) {
        const double len = std::sqrt(dot(n, n));
        if (len > 0) n = mul(n, 1.0 / len);
    }
}

NearestPoint nearestPointOnMesh(const Mesh& mesh, const std::array<double, 3>& p) {
    NearestPoint best;
    double bestSquared = std::numeric_limits<double>::infinity();
    for (const auto& t : mesh.triangles) {
        const V q = closestOnTriangle(p, mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]);
        const V d = sub(q, p);
        const double squared = dot(d, d);
        if (squared < bestSquared) {
            bestSquared = squared;
            best.point = q;
        }
    }
    if (!mesh.triangles.empty()) best.distance = std::sqrt(bestSquared);
    return best;
}

}  // namespace sinew::server

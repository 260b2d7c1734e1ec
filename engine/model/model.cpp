#include "model/model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "model/model_impl.h"
#include "spec/model_error.h"

namespace sinew {

double toDisplayUnits(MotionType m, double si) { return m == MotionType::Rotational ? si * (180.0 / M_PI) : si; }
double fromDisplayUnits(MotionType m, double v) { return m == MotionType::Rotational ? v * (M_PI / 180.0) : v; }
const char* displayUnit(MotionType m) { return m == MotionType::Rotational ? "deg" : "m"; }

std::string inertiaProblem(const SegmentSpec& s) {
    // A body without mass has no inertia; Simbody refuses one with an
    // "internal bug" assertion (MassProperties.h) that names no segment.
    if (s.mass == 0) {
        for (double v : s.inertia)
            if (v != 0) return "a segment without mass has no inertia (its mass is 0)";
        return "";
    }
    if (!hasPrincipalMomentsOfABody(s))
        return "its principal moments must be >= 0 and each at most the sum of the other two (triangle inequality)";
    return "";
}

bool hasPhysicalInertia(const SegmentSpec& s) { return inertiaProblem(s).empty(); }

bool hasPrincipalMomentsOfABody(const SegmentSpec& s) {
    // An inertia about the mass centre is I = tr(S) 1 - S with S the second
    // moment of the mass distribution (sum of m r r^T), which is positive
    // semi-definite; so I is physical exactly when its largest principal moment
    // is at most half its trace (the triangle inequality of the principal
    // moments; the moments are then >= 0 too). Simbody tests the triangle
    // inequality and |2 Iyz| <= Ixx, ... in whatever frame it holds the inertia
    // (SimTK::Inertia_::errChk, which throws in Debian's build), and re-expresses
    // it in each mobilizer's frame: a test in the file's axes alone lets
    // through inertias that throw later (the Allegro hand's links). Tested
    // invariantly here, within a tolerance far inside Simbody's slop (sqrt(eps)
    // relative), so that an inertia accepted here passes those tests in every
    // frame.
    const auto& I = s.inertia;
    for (double v : I)
        if (!std::isfinite(v)) return false;
    const double xx = I[0], yy = I[1], zz = I[2], xy = I[3], xz = I[4], yz = I[5];
    // Largest eigenvalue of the symmetric matrix (Smith 1961, "Eigenvalues of a
    // symmetric 3x3 matrix", Commun. ACM 4(4):168).
    const double q = (xx + yy + zz) / 3;
    const double offDiagonal = xy * xy + xz * xz + yz * yz;
    const double p = std::sqrt(((xx - q) * (xx - q) + (yy - q) * (yy - q) + (zz - q) * (zz - q) + 2 * offDiagonal) / 6);
    double largest = q;
    if (p > 0) {
        const double a = (xx - q) / p, b = (yy - q) / p, c = (zz - q) / p, d = xy / p, e = xz / p, f = yz / p;
        const double r = std::max(-1.0, std::min(1.0, (a * (b * c - f * f) - d * (d * c - f * e) + e * (d * f - b * e)) / 2));
        largest = q + 2 * p * std::cos(std::acos(r) / 3);
    }
    const double trace = 3 * q;
    const double tolerance = 1e-9 * std::abs(trace) + 1e-14;  // 1e-14: Simbody's SignificantReal, for zero inertias
    return largest <= trace / 2 + tolerance;
}

namespace {
// Eigen-decomposition of a symmetric 3x3 matrix by cyclic Jacobi rotations
// (Golub & Van Loan, Matrix Computations, 4th ed., 8.5.2): A = V diag(w) V^T,
// the columns of V the eigenvectors. Converges quadratically; 50 sweeps is far
// more than a 3x3 needs at double precision.
void symmetricEigen(double A[3][3], double w[3], double V[3][3]) {
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) V[i][j] = i == j ? 1 : 0;
    for (int sweep = 0; sweep < 50; ++sweep) {
        const double off = A[0][1] * A[0][1] + A[0][2] * A[0][2] + A[1][2] * A[1][2];
        if (off == 0) break;
        for (int p = 0; p < 2; ++p)
            for (int q = p + 1; q < 3; ++q) {
                if (A[p][q] == 0) continue;
                const double theta = (A[q][q] - A[p][p]) / (2 * A[p][q]);
                const double t = (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1));
                const double c = 1 / std::sqrt(t * t + 1), s = t * c;
                for (int k = 0; k < 3; ++k) {  // A <- A J
                    const double akp = A[k][p], akq = A[k][q];
                    A[k][p] = c * akp - s * akq;
                    A[k][q] = s * akp + c * akq;
                }
                for (int k = 0; k < 3; ++k) {  // A <- J^T A
                    const double apk = A[p][k], aqk = A[q][k];
                    A[p][k] = c * apk - s * aqk;
                    A[q][k] = s * apk + c * aqk;
                }
                for (int k = 0; k < 3; ++k) {  // V <- V J
                    const double vkp = V[k][p], vkq = V[k][q];
                    V[k][p] = c * vkp - s * vkq;
                    V[k][q] = s * vkp + c * vkq;
                }
            }
    }
    for (int i = 0; i < 3; ++i) w[i] = A[i][i];
}

void toMatrix(const std::array<double, 6>& I, double A[3][3]) {
    A[0][0] = I[0], A[1][1] = I[1], A[2][2] = I[2];
    A[0][1] = A[1][0] = I[3];
    A[0][2] = A[2][0] = I[4];
    A[1][2] = A[2][1] = I[5];
}
}  // namespace

std::array<double, 3> principalMoments(const std::array<double, 6>& inertia) {
    double A[3][3], V[3][3];
    std::array<double, 3> w;
    toMatrix(inertia, A);
    symmetricEigen(A, w.data(), V);
    std::sort(w.begin(), w.end());
    return w;
}

bool raiseToTriangleInequality(const std::array<double, 6>& inertia, std::array<double, 6>& out) {
    for (double v : inertia)
        if (!std::isfinite(v)) return false;
    double A[3][3], V[3][3], w[3];
    toMatrix(inertia, A);
    symmetricEigen(A, w, V);
    int order[3] = {0, 1, 2};
    std::sort(order, order + 3, [&](int a, int b) { return w[a] < w[b]; });
    const double trace = w[0] + w[1] + w[2];
    // The same rounding allowance as hasPrincipalMomentsOfABody.
    if (w[order[0]] < -(1e-9 * std::abs(trace) + 1e-14)) return false;
    const double excess = w[order[2]] - w[order[0]] - w[order[1]];
    double m[3] = {w[0], w[1], w[2]};
    m[order[0]] = std::max(m[order[0]], 0.0);
    if (excess > 0) m[order[0]] += excess / 2, m[order[1]] += excess / 2;
    // I = V diag(m) V^T.
    auto at = [&](int i, int j) { return V[i][0] * m[0] * V[j][0] + V[i][1] * m[1] * V[j][1] + V[i][2] * m[2] * V[j][2]; };
    out = {at(0, 0), at(1, 1), at(2, 2), at(0, 1), at(0, 2), at(1, 2)};
    return true;
}

namespace {
std::string quoted(const char* kind, const std::string& name) { return std::string(kind) + " '" + name + "'"; }
}  // namespace

// Model's queries of the skeleton; its construction and its muscle queries are
// the assembly's (engine/assembly/model.cpp).

const ModelSpec& Model::spec() const { return impl_->spec; }
uint64_t Model::parameterVersion() const { return impl_->parameterVersion; }
const std::vector<ModelCoordinate>& Model::coordinates() const { return impl_->coordinates; }

int Model::findCoordinate(const std::string& name) const {
    auto it = impl_->coordinateByName.find(name);
    return it == impl_->coordinateByName.end() ? -1 : it->second;
}

int Model::coordinateIndex(const std::string& name) const {
    const int c = findCoordinate(name);
    if (c >= 0) return c;
    std::string known;
    for (const auto& mc : impl_->coordinates) known += (known.empty() ? "" : ", ") + mc.name;
    const bool dependent = impl_->spec.findCoordinate(name) != nullptr;
    throw ModelError(SourceLocation{impl_->spec.sourceFile, 0}, quoted("coordinate", name),
                     dependent ? "is a dependent (coupled) coordinate; give its independent coordinate instead"
                               : "no such independent coordinate (known: " + known + ")");
}

std::vector<double> Model::defaultPose() const { return impl_->defaultPose(); }

void Model::checkPose(const std::vector<double>& q) const {
    const auto& cs = impl_->coordinates;
    if (q.size() != cs.size())
        throw ModelError(SourceLocation{}, "", "a pose needs " + std::to_string(cs.size()) + " coordinate values, got " +
                                                   std::to_string(q.size()));
    for (size_t i = 0; i < cs.size(); ++i) {
        const auto& c = cs[i];
        const double v = toDisplayUnits(c.motion, q[i]);
        if (!std::isfinite(q[i]))
            throw ModelError(SourceLocation{}, quoted("coordinate", c.name), "value is not finite");
        // A tolerance of 1e-9 (rad or m) absorbs the rounding of degree grids.
        if (c.clamped && (q[i] < c.rangeMin - 1e-9 || q[i] > c.rangeMax + 1e-9)) {
            char buf[200];
            std::snprintf(buf, sizeof buf, "unreachable pose: %.6g %s is outside the range [%.6g, %.6g] %s", v,
                          displayUnit(c.motion), toDisplayUnits(c.motion, c.rangeMin),
                          toDisplayUnits(c.motion, c.rangeMax), displayUnit(c.motion));
            throw ModelError(SourceLocation{}, quoted("coordinate", c.name), buf);
        }
    }
}

std::string Model::mobilizerKind(const std::string& joint) const {
    auto it = impl_->mobilizerKind.find(joint);
    return it == impl_->mobilizerKind.end() ? "" : it->second;
}

}  // namespace sinew

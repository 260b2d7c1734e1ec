#include "math/natural_spline.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "math/band_solver.h"

namespace sinew {
namespace {

// k (k-1) ... (k-j+1) = k! / (k-j)!: the factor of d^j/dt^j t^k; 0 when j > k.
double falling(int k, int j) {
    double r = 1.0;
    for (int i = 0; i < j; ++i) r *= k - i;
    return r;
}

double factorial(int k) { return falling(k, k); }

// Inverse of a small dense matrix (row-major), by Gauss-Jordan with partial pivoting.
std::vector<double> inverse(std::vector<double> a, int n) {
    std::vector<double> inv(static_cast<size_t>(n * n), 0.0);
    for (int i = 0; i < n; ++i) inv[i * n + i] = 1.0;
    for (int col = 0; col < n; ++col) {
        int pivot = col;
        for (int r = col + 1; r < n; ++r)
            if (std::fabs(a[r * n + col]) > std::fabs(a[pivot * n + col])) pivot = r;
        if (a[pivot * n + col] == 0.0) throw std::invalid_argument("natural spline: singular Hermite matrix");
        for (int k = 0; k < n; ++k) {
            std::swap(a[col * n + k], a[pivot * n + k]);
            std::swap(inv[col * n + k], inv[pivot * n + k]);
        }
        const double d = a[col * n + col];
        for (int k = 0; k < n; ++k) {
            a[col * n + k] /= d;
            inv[col * n + k] /= d;
        }
        for (int r = 0; r < n; ++r) {
            if (r == col || a[r * n + col] == 0.0) continue;
            const double f = a[r * n + col];
            for (int k = 0; k < n; ++k) {
                a[r * n + k] -= f * a[col * n + k];
                inv[r * n + k] -= f * inv[col * n + k];
            }
        }
    }
    return inv;
}

}  // namespace

// The spline is piecewise a polynomial of degree 2m-1 that is C^(2m-2) at the
// knots, interpolates them, and has zero derivatives m .. 2m-2 at both ends
// (the natural end conditions: it minimizes the integral of the squared m-th
// derivative, Schoenberg 1964; Woltring 1986, GCVSPL's zero-smoothing limit).
// Each piece is written in Hermite form on its interval, t = (x - x_i) / h_i in
// [0, 1], from the first m derivatives at its two knots. The unknowns are the
// derivatives 1 .. m-1 at every knot, scaled by H^j (H the mean knot spacing,
// so that they are of one size); the equations are the continuity of the
// derivatives m .. 2m-2 at the inner knots and the end conditions: a banded
// system of n (m-1) unknowns, solved in O(n). (OpenSim/Common/gcvspl.c builds
// the same spline from a B-spline basis with a smoothing parameter of 1e-15
// relative; here it is the exact interpolant.)
NaturalSpline::NaturalSpline(int degree, std::vector<double> x, std::vector<double> y)
    : m_((degree + 1) / 2), x_(std::move(x)) {
    const int n = static_cast<int>(x_.size()), m = m_, order = 2 * m;
    if (m < 1 || n < 2 || static_cast<int>(y.size()) != n || n < m)
        throw std::invalid_argument("natural spline: need an odd degree, as many values as knots and at least m knots");
    for (int i = 1; i < n; ++i)
        if (!(x_[i] > x_[i - 1])) throw std::invalid_argument("natural spline: knots must increase");
    h_.resize(n - 1);
    for (int i = 0; i + 1 < n; ++i) h_[i] = x_[i + 1] - x_[i];
    coef_.assign(static_cast<size_t>((n - 1) * order), 0.0);
    ends_.assign(static_cast<size_t>(2 * m), 0.0);
    if (m == 1) {  // the broken line through the knots, constant outside
        for (int i = 0; i + 1 < n; ++i) {
            coef_[2 * i] = y[i];
            coef_[2 * i + 1] = y[i + 1] - y[i];
        }
        ends_[0] = y[0];
        ends_[1] = y[n - 1];
        return;
    }
    const double H = (x_[n - 1] - x_[0]) / (n - 1);
    // Upper Hermite coefficients b_m .. b_{2m-1} of a piece from the scaled
    // knot derivatives dL_l = g^(l)(0), dR_l = g^(l)(1) (l < m):
    // b_up = PL dL + PR dR, with g(t) = sum_k b_k t^k and b_k = dL_k / k! (k < m).
    std::vector<double> A(static_cast<size_t>(m * m));
    for (int j = 0; j < m; ++j)
        for (int k = 0; k < m; ++k) A[j * m + k] = falling(m + k, j);
    const std::vector<double> PR = inverse(A, m);
    std::vector<double> PL(static_cast<size_t>(m * m), 0.0);
    for (int k = 0; k < m; ++k)
        for (int l = 0; l < m; ++l) {
            double s = 0.0;
            for (int j = 0; j <= l; ++j) s += PR[k * m + j] * falling(l, j);
            PL[k * m + l] = -s / factorial(l);
        }

    const int unknowns = n * (m - 1), band = 2 * m - 3;
    BandSolver system(unknowns, band, band);
    std::vector<double> rhs(static_cast<size_t>(unknowns), 0.0);
    const auto unknown = [&](int knot, int l) { return knot * (m - 1) + (l - 1); };
    // Adds weight * sum_k w_k b_up,k of piece i to row `row`: the knot
    // derivatives of knots i and i+1, the values (known) to the right side.
    const auto addPiece = [&](int row, int i, const std::vector<double>& w, double weight) {
        const double rho = h_[i] / H;
        for (int side = 0; side < 2; ++side) {
            const std::vector<double>& P = side == 0 ? PL : PR;
            const int knot = i + side;
            double rhoL = 1.0;
            for (int l = 0; l < m; ++l, rhoL *= rho) {
                double c = 0.0;
                for (int k = 0; k < m; ++k) c += w[k] * P[k * m + l];
                c *= weight * rhoL;
                if (l == 0) rhs[row] -= c * y[knot];
                else system.add(row, unknown(knot, l), c);
            }
        }
    };
    std::vector<double> atStart(m), atEnd(m);
    // g^(r)(0) = r! b_r and g^(r)(1) = sum_k b_k k!/(k-r)!, for r >= m.
    const auto weightsAt = [&](int r, bool end) {
        std::vector<double> w(m, 0.0);
        for (int k = 0; k < m; ++k) w[k] = end ? falling(m + k, r) : (m + k == r ? factorial(r) : 0.0);
        return w;
    };
    for (int r = m; r <= 2 * m - 2; ++r) {
        const std::vector<double> w0 = weightsAt(r, false), w1 = weightsAt(r, true);
        // s^(r)(x_0) = 0 and s^(r)(x_{n-1}) = 0.
        addPiece(unknown(0, r - m + 1), 0, w0, 1.0);
        addPiece(unknown(n - 1, r - m + 1), n - 2, w1, 1.0);
        // Inner knots: s^(r) H^r from the left piece equals that from the right.
        for (int i = 1; i + 1 < n; ++i) {
            double left = 1.0, right = 1.0;
            for (int p = 0; p < r; ++p) {
                left *= H / h_[i - 1];
                right *= H / h_[i];
            }
            addPiece(unknown(i, r - m + 1), i - 1, w1, left);
            addPiece(unknown(i, r - m + 1), i, w0, -right);
        }
    }
    if (!system.solve(rhs)) throw std::invalid_argument("natural spline: singular system");

    // The pieces' coefficients, and the derivatives at the ends for the
    // polynomial continuation outside.
    const auto scaled = [&](int knot, int l) { return l == 0 ? y[knot] : rhs[unknown(knot, l)]; };
    std::vector<double> dL(m), dR(m);
    for (int i = 0; i + 1 < n; ++i) {
        const double rho = h_[i] / H;
        double* b = &coef_[static_cast<size_t>(i * order)];
        double rhoL = 1.0;
        for (int l = 0; l < m; ++l, rhoL *= rho) {
            dL[l] = scaled(i, l) * rhoL;
            dR[l] = scaled(i + 1, l) * rhoL;
            b[l] = dL[l] / factorial(l);
        }
        for (int k = 0; k < m; ++k) {
            double s = 0.0;
            for (int l = 0; l < m; ++l) s += PL[k * m + l] * dL[l] + PR[k * m + l] * dR[l];
            b[m + k] = s;
        }
    }
    double Hl = 1.0;
    for (int l = 0; l < m; ++l, Hl *= H) {
        ends_[l] = scaled(0, l) / Hl;
        ends_[m + l] = scaled(n - 1, l) / Hl;
    }
}

double NaturalSpline::derivative(double x, int order) const {
    const int m = m_, n = static_cast<int>(x_.size());
    if (order < 0) throw std::invalid_argument("natural spline: negative derivative order");
    if (x < x_[0] || x > x_[n - 1]) {
        // Outside the knots: the polynomial of degree m-1 with the end's derivatives.
        const bool left = x < x_[0];
        const double d = x - (left ? x_[0] : x_[n - 1]);
        const double* D = &ends_[left ? 0 : m];
        double v = 0.0, p = 1.0;
        for (int j = order; j < m; ++j, p *= d / (j - order)) v += D[j] * p;
        return v;
    }
    const int i = std::min(static_cast<int>(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin()) - 1, n - 2);
    const int degree = 2 * m - 1;
    if (order > degree) return 0.0;
    const double h = h_[i], t = (x - x_[i]) / h;
    const double* b = &coef_[static_cast<size_t>(i * 2 * m)];
    double v = 0.0;
    if (order == 0) {
        for (int k = degree; k >= 0; --k) v = v * t + b[k];
        return v;
    }
    double hn = 1.0;
    for (int k = 0; k < order; ++k) hn *= h;
    for (int k = degree; k >= order; --k) v = v * t + b[k] * falling(k, order);
    return v / hn;
}

}  // namespace sinew

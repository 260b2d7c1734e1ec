#include "math/natural_spline.h"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace sinew {
namespace {

// d^order/dx^order of x^p (p >= 0 whole), 0 when order > p.
double powerDerivative(double x, int p, int order) {
    if (order > p) return 0.0;
    double k = 1.0;
    for (int i = 0; i < order; ++i) k *= p - i;
    return k * std::pow(x, p - order);
}

// d^order/dx^order of |x|^p, p odd: |x|^p = sign(x) x^p, and sign(x) is constant on
// each side, so every derivative is sign(x) times that of x^p (continuous up to order p-1).
double kernelDerivative(double x, int p, int order) {
    return (x < 0 ? -1.0 : 1.0) * powerDerivative(x, p, order);
}

// Gaussian elimination with partial pivoting; A is n x n row-major.
std::vector<double> solve(std::vector<double> A, std::vector<double> b) {
    const size_t n = b.size();
    for (size_t col = 0; col < n; ++col) {
        size_t pivot = col;
        for (size_t r = col + 1; r < n; ++r)
            if (std::fabs(A[r * n + col]) > std::fabs(A[pivot * n + col])) pivot = r;
        if (A[pivot * n + col] == 0.0) throw std::invalid_argument("natural spline: singular system");
        if (pivot != col) {
            for (size_t k = 0; k < n; ++k) std::swap(A[col * n + k], A[pivot * n + k]);
            std::swap(b[col], b[pivot]);
        }
        for (size_t r = col + 1; r < n; ++r) {
            const double f = A[r * n + col] / A[col * n + col];
            if (f == 0.0) continue;
            for (size_t k = col; k < n; ++k) A[r * n + k] -= f * A[col * n + k];
            b[r] -= f * b[col];
        }
    }
    std::vector<double> x(n);
    for (size_t i = n; i-- > 0;) {
        double s = b[i];
        for (size_t k = i + 1; k < n; ++k) s -= A[i * n + k] * x[k];
        x[i] = s / A[i * n + i];
    }
    return x;
}

}  // namespace

NaturalSpline::NaturalSpline(int degree, std::vector<double> x, std::vector<double> y)
    : m_((degree + 1) / 2), x_(std::move(x)) {
    const size_t n = x_.size(), m = static_cast<size_t>(m_), size = n + m;
    const int p = 2 * m_ - 1;
    // Unknowns [c_0 .. c_{n-1}, a_0 .. a_{m-1}]: interpolation rows, then the
    // m side conditions that make f a polynomial of degree m-1 outside the knots.
    std::vector<double> A(size * size, 0.0), b(size, 0.0);
    for (size_t i = 0; i < n; ++i) {
        for (size_t j = 0; j < n; ++j) A[i * size + j] = std::pow(std::fabs(x_[i] - x_[j]), p);
        for (size_t k = 0; k < m; ++k) A[i * size + n + k] = std::pow(x_[i], static_cast<double>(k));
        b[i] = y[i];
    }
    for (size_t k = 0; k < m; ++k)
        for (size_t j = 0; j < n; ++j) A[(n + k) * size + j] = std::pow(x_[j], static_cast<double>(k));
    const std::vector<double> s = solve(std::move(A), std::move(b));
    c_.assign(s.begin(), s.begin() + n);
    a_.assign(s.begin() + n, s.end());
}

double NaturalSpline::derivative(double x, int order) const {
    const int p = 2 * m_ - 1;
    double v = 0.0;
    for (size_t k = 0; k < a_.size(); ++k) v += a_[k] * powerDerivative(x, static_cast<int>(k), order);
    for (size_t i = 0; i < x_.size(); ++i) v += c_[i] * kernelDerivative(x - x_[i], p, order);
    return v;
}

}  // namespace sinew

#include "math/simm_spline.h"

namespace sinew {

SimmSpline::SimmSpline(std::vector<double> xs, std::vector<double> ys) : x_(std::move(xs)), y_(std::move(ys)) {
    const int n = static_cast<int>(x_.size());
    last_ = n - 1;
    if (n >= 1) {
        inner0_ = x_.front() + 1e-7;  // OpenSim's TINY_NUMBER, see piece()
        inner1_ = x_.back() - 1e-7;
    }
    b_.assign(n, 0.0);
    c_.assign(n, 0.0);
    d_.assign(n, 0.0);
    if (n < 2) return;
    const int nm1 = n - 1;
    auto& x = x_;
    auto& y = y_;
    auto& b = b_;
    auto& c = c_;
    auto& d = d_;

    if (n == 2) {  // a straight line
        const double t = (y[1] - y[0]) / (x[1] - x[0]);
        b[0] = b[1] = t;
        return;
    }

    // Set up the tridiagonal system: b = diagonal, d = off-diagonal, c = right-hand side.
    d[0] = x[1] - x[0];
    c[1] = (y[1] - y[0]) / d[0];
    for (int i = 1; i < nm1; ++i) {
        d[i] = x[i + 1] - x[i];
        b[i] = 2.0 * (d[i - 1] + d[i]);
        c[i + 1] = (y[i + 1] - y[i]) / d[i];
        c[i] = c[i + 1] - c[i];
    }

    // End conditions: third derivatives at x[0] and x[n-1] from divided differences
    // (FMM). With three points these terms are zero.
    b[0] = -d[0];
    b[nm1] = -d[n - 2];
    c[0] = 0.0;
    c[nm1] = 0.0;
    if (n > 3) {
        const double d1 = c[2] / (x[3] - x[1]) - c[1] / (x[2] - x[0]);
        const double d2 = c[n - 2] / (x[n - 1] - x[n - 3]) - c[n - 3] / (x[n - 2] - x[n - 4]);
        c[0] = d1 * d[0] * d[0] / (x[3] - x[0]);
        c[nm1] = -d2 * d[n - 2] * d[n - 2] / (x[n - 1] - x[n - 4]);
    }

    // Forward elimination, then back substitution.
    for (int i = 1; i < n; ++i) {
        const double t = d[i - 1] / b[i - 1];
        b[i] -= t * d[i - 1];
        c[i] -= t * c[i - 1];
    }
    c[nm1] /= b[nm1];
    for (int j = 0; j < nm1; ++j) {
        const int i = nm1 - 1 - j;
        c[i] = (c[i] - d[i] * c[i + 1]) / b[i];
    }

    // Polynomial coefficients.
    b[nm1] = (y[nm1] - y[n - 2]) / d[n - 2] + d[n - 2] * (c[n - 2] + 2.0 * c[nm1]);
    for (int i = 0; i < nm1; ++i) {
        b[i] = (y[i + 1] - y[i]) / d[i] - d[i] * (c[i + 1] + 2.0 * c[i]);
        d[i] = (c[i + 1] - c[i]) / d[i];
        c[i] = 3.0 * c[i];
    }
    c[nm1] = 3.0 * c[nm1];
    d[nm1] = d[n - 2];
}

int SimmSpline::piece(double xv) const {
    const int n = static_cast<int>(x_.size());
    if (xv < x_[0]) return -1;
    if (xv > x_[n - 1]) return n;
    // OpenSim snaps to the end knots within 1e-7 (SimmSpline.cpp, TINY_NUMBER).
    constexpr double tiny = 1e-7;
    if (xv < x_[0] + tiny) return 0;
    if (xv > x_[n - 1] - tiny) return n - 1;
    int i = 0, j = n;
    for (;;) {
        const int k = (i + j) / 2;
        if (xv < x_[k]) j = k;
        else if (xv > x_[k + 1]) i = k;
        else return k;
    }
}

double SimmSpline::value(double xv) const {
    const int n = static_cast<int>(x_.size());
    const int k = piece(xv);
    if (k < 0) return y_[0] - (x_[0] - xv) * b_[0];
    if (k >= n) return y_[n - 1] + (xv - x_[n - 1]) * b_[n - 1];
    const double dx = xv - x_[k];
    return y_[k] + dx * (b_[k] + dx * (c_[k] + dx * d_[k]));
}

double SimmSpline::valueAndHint(double xv, int& hint) const {
    const int k = piece(xv);
    if (k < 0 || k + 1 >= static_cast<int>(x_.size())) return value(xv);
    hint = k;
    const double dx = xv - x_[k];
    return y_[k] + dx * (b_[k] + dx * (c_[k] + dx * d_[k]));
}

double SimmSpline::firstDerivative(double xv) const {
    const int n = static_cast<int>(x_.size());
    const int k = piece(xv);
    if (k < 0) return b_[0];
    if (k >= n) return b_[n - 1];
    const double dx = xv - x_[k];
    return b_[k] + dx * (2.0 * c_[k] + 3.0 * dx * d_[k]);
}

double SimmSpline::secondDerivative(double xv) const {
    const int n = static_cast<int>(x_.size());
    const int k = piece(xv);
    if (k < 0 || k >= n) return 0.0;
    const double dx = xv - x_[k];
    return 2.0 * c_[k] + 6.0 * dx * d_[k];
}

double SimmSpline::thirdDerivative(double xv) const {
    const int n = static_cast<int>(x_.size());
    const int k = piece(xv);
    if (k < 0 || k >= n) return 0.0;
    return 6.0 * d_[k];
}

}  // namespace sinew

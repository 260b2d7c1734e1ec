#include "math/band_solver.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sinew {

BandSolver::BandSolver(int n, int kl, int ku)
    : n_(n), kl_(kl), ku_(ku), width_(2 * kl + ku + 1), a_(static_cast<size_t>(n) * (2 * kl + ku + 1), 0.0) {
    if (n < 0 || kl < 0 || ku < 0) throw std::invalid_argument("BandSolver: negative size");
}

void BandSolver::add(int i, int j, double v) {
    if (i < 0 || j < 0 || i >= n_ || j >= n_ || j < i - kl_ || j > i + ku_)
        throw std::invalid_argument("BandSolver: element outside the band");
    at(i, j) += v;
}

bool BandSolver::solve(std::vector<double>& b) {
    if (static_cast<int>(b.size()) != n_) throw std::invalid_argument("BandSolver: right side of the wrong size");
    // Row k keeps columns k .. k + ku + kl once the rows above are eliminated;
    // the rows that can hold a pivot for column k are k .. k + kl.
    for (int k = 0; k < n_; ++k) {
        const int last = std::min(n_ - 1, k + kl_), right = std::min(n_ - 1, k + ku_ + kl_);
        int pivot = k;
        for (int r = k + 1; r <= last; ++r)
            if (std::fabs(at(r, k)) > std::fabs(at(pivot, k))) pivot = r;
        if (at(pivot, k) == 0.0 || !std::isfinite(at(pivot, k))) return false;
        if (pivot != k) {
            for (int j = k; j <= right; ++j) std::swap(at(k, j), at(pivot, j));
            std::swap(b[k], b[pivot]);
        }
        const double d = at(k, k);
        for (int r = k + 1; r <= last; ++r) {
            const double f = at(r, k) / d;
            if (f == 0.0) continue;
            at(r, k) = 0.0;
            for (int j = k + 1; j <= right; ++j) at(r, j) -= f * at(k, j);
            b[r] -= f * b[k];
        }
    }
    for (int i = n_ - 1; i >= 0; --i) {
        const int right = std::min(n_ - 1, i + ku_ + kl_);
        double s = b[i];
        for (int j = i + 1; j <= right; ++j) s -= at(i, j) * b[j];
        b[i] = s / at(i, i);
    }
    return true;
}

}  // namespace sinew

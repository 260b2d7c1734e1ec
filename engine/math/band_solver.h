// A banded linear system A x = b, solved by Gaussian elimination with partial
// pivoting in O(n (kl + ku) kl) (as LAPACK's dgbsv does it: the row exchanges
// widen the upper band by kl). For the spline systems of natural_spline.cpp.
#pragma once

#include <cstddef>
#include <vector>

namespace sinew {

class BandSolver {
public:
    /// n unknowns; A[i][j] may be non-zero only for i - kl <= j <= i + ku.
    BandSolver(int n, int kl, int ku);
    /// A[i][j] += v. @pre |i - j| within the band.
    void add(int i, int j, double v);
    /// Factors A and overwrites b with x; false (b unchanged in meaning) if A is singular.
    bool solve(std::vector<double>& b);

private:
    double& at(int i, int j) { return a_[static_cast<std::size_t>(i) * width_ + (j - i + kl_)]; }
    int n_, kl_, ku_, width_;
    std::vector<double> a_;  // row i holds columns i - kl .. i + ku + kl
};

}  // namespace sinew

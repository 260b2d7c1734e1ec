// OpenSim's SimmSpline, ported exactly.
//
// This is the cubic spline of Forsythe, Malcolm & Moler, "Computer Methods for
// Mathematical Computations" (1977), routine SPLINE: interpolating, with end
// conditions that match the third derivative at each end to that of the cubic
// through the first (last) four points. It is *not* a natural spline. SIMM and
// OpenSim evaluate every knee, patella and muscle-curve table with it (and load
// "NaturalCubicSpline" as it), so reproducing published model numbers to 1e-7 m
// needs this exact algorithm. With 2 knots it is a straight line; with 3 the end
// terms drop out. Outside [x0, xn] it extrapolates linearly with the end slope.
#pragma once

#include <vector>

namespace sinew {

class SimmSpline {
public:
    /// @pre x.size() == y.size() >= 2, x strictly increasing (checked by validation).
    SimmSpline(std::vector<double> x, std::vector<double> y);

    double value(double x) const;
    /// The same value, first trying piece `hint` (updated to the piece used):
    /// for callers that evaluate many nearby x, such as an equilibrium solver.
    /// Start with hint = -1. Inside the knots and away from OpenSim's end
    /// snapping, piece `hint` is the one piece() would choose whenever
    /// x[hint] <= x < x[hint + 1] (at an exact knot both neighbours give the
    /// knot's value).
    double value(double x, int& hint) const {
        const int k = nearPiece(x, hint);
        if (k < 0) return valueAndHint(x, hint);
        hint = k;
        const double dx = x - x_[k];
        return y_[k] + dx * (b_[k] + dx * (c_[k] + dx * d_[k]));
    }
    /// The same, also giving the first derivative in `slope`: what a Newton
    /// step needs, from the same piece at little extra cost.
    double value(double x, int& hint, double& slope) const {
        const int k = nearPiece(x, hint);
        if (k < 0) {
            slope = firstDerivative(x);
            return valueAndHint(x, hint);
        }
        hint = k;
        const double dx = x - x_[k];
        slope = b_[k] + dx * (2.0 * c_[k] + 3.0 * dx * d_[k]);
        return y_[k] + dx * (b_[k] + dx * (c_[k] + dx * d_[k]));
    }
    double firstDerivative(double x) const;
    double secondDerivative(double x) const;
    double thirdDerivative(double x) const;

    const std::vector<double>& x() const { return x_; }
    const std::vector<double>& y() const { return y_; }
    /// Polynomial coefficients of piece k: y_k + b_k dx + c_k dx^2 + d_k dx^3.
    const std::vector<double>& b() const { return b_; }
    const std::vector<double>& c() const { return c_; }
    const std::vector<double>& d() const { return d_; }

private:
    /// The piece that holds x, as OpenSim picks it (-1 left of the knots, n right of them).
    int piece(double x) const;

    double valueAndHint(double x, int& hint) const;

    /// Piece `hint` or a neighbour if x lies in it, away from the end snapping;
    /// -1 otherwise. A solver's next x is usually in the same piece or the next
    /// one over (its steps are shorter than the knot spacing), so this saves
    /// most of the bisections of piece().
    int nearPiece(double x, int hint) const {
        if (hint < 0 || !(x >= inner0_ && x <= inner1_)) return -1;
        if (x < x_[hint]) return hint > 0 && x >= x_[hint - 1] ? hint - 1 : -1;
        if (x >= x_[hint + 1]) return hint + 2 <= last_ && x < x_[hint + 2] ? hint + 1 : -1;
        return hint;
    }

    std::vector<double> x_, y_, b_, c_, d_;
    int last_ = 0;                    ///< index of the last knot
    double inner0_ = 0, inner1_ = 0;  ///< x0 + 1e-7 and xn - 1e-7: where no end snapping applies
};

}  // namespace sinew

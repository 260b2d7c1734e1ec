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

    std::vector<double> x_, y_, b_, c_, d_;
};

}  // namespace sinew

// The interpolating natural spline of odd degree 2m-1 through given knots: what
// OpenSim's GCVSpline computes with its default error variance of 0 (Woltring's
// GCVSPL, 1986, in its interpolating limit). Among all functions through the
// knots it minimizes the integral of the squared m-th derivative; outside the
// knots it continues as a polynomial of degree m-1 (degree 3: a straight line).
//
// Each piece between two knots is held in Hermite form from the first m-1
// derivatives at its knots, found from one banded linear system (O(n) in the
// number of knots: the 1501 samples of a force-plate record as cheaply as the
// 10 knots of a joint function). Also the coordinate and load splines of
// inverse dynamics (engine/inverse/inverse_dynamics.h).
#pragma once

#include <vector>

namespace sinew {

class NaturalSpline {
public:
    /// @pre degree odd in [1, 7], x strictly increasing, x.size() == y.size() > (degree + 1) / 2.
    /// Throws std::invalid_argument when they do not hold or the system is singular.
    NaturalSpline(int degree, std::vector<double> x, std::vector<double> y);
    double value(double x) const { return derivative(x, 0); }
    /// d^order f / dx^order (order >= 0).
    double derivative(double x, int order) const;

private:
    int m_;                    // half order: degree = 2m - 1
    std::vector<double> x_;    // knots
    std::vector<double> h_;    // knot spacings
    std::vector<double> coef_; // per piece, 2m coefficients of t^k, t = (x - x_i) / h_i
    std::vector<double> ends_; // derivatives 0 .. m-1 at the first knot, then at the last
};

}  // namespace sinew

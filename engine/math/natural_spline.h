// The interpolating natural spline of odd degree 2m-1 through given knots: what
// OpenSim's GCVSpline computes with its default error variance of 0 (Woltring's
// GCVSPL, 1986, in its interpolating limit). Among all functions through the
// knots it minimizes the integral of the squared m-th derivative; outside the
// knots it continues as a polynomial of degree m-1 (degree 3: a straight line).
//
// Written in the form f(x) = sum_j a_j x^j (j < m) + sum_i c_i |x - x_i|^(2m-1)
// with sum_i c_i x_i^k = 0 for k < m, found from one dense linear system.
#pragma once

#include <vector>

namespace sinew {

class NaturalSpline {
public:
    /// @pre degree odd in [1, 7], x strictly increasing, x.size() == y.size() > (degree + 1) / 2.
    /// Throws std::invalid_argument for a singular system.
    NaturalSpline(int degree, std::vector<double> x, std::vector<double> y);
    double value(double x) const { return derivative(x, 0); }
    /// d^order f / dx^order (order >= 0).
    double derivative(double x, int order) const;

private:
    int m_;                           // half order: degree = 2m - 1
    std::vector<double> x_, a_, c_;   // knots, polynomial and kernel coefficients
};

}  // namespace sinew

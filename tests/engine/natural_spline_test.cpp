// The interpolating natural spline (engine/math/natural_spline; OpenSim's GCVSpline
// at zero error variance): through its knots; degree 3 is the natural cubic spline
// (second derivative 0 at the ends, straight outside); degree 5 reproduces any
// polynomial of degree < 3 exactly and has zero 3rd and 4th derivatives at the ends;
// derivatives agree with differences.
#include <gtest/gtest.h>

#include <cmath>

#include "math/natural_spline.h"

namespace sinew::test {
namespace {

const std::vector<double> kX = {-2.0, -1.3, -0.4, 0.1, 0.9, 1.7, 2.5};
std::vector<double> sampled(double (*f)(double)) {
    std::vector<double> y;
    for (double x : kX) y.push_back(f(x));
    return y;
}

TEST(natural_spline, InterpolatesItsKnots) {
    for (int degree : {1, 3, 5, 7}) {
        const NaturalSpline s(degree, kX, sampled([](double x) { return std::sin(x) + 0.1 * x * x; }));
        for (size_t i = 0; i < kX.size(); ++i)
            EXPECT_NEAR(s.value(kX[i]), std::sin(kX[i]) + 0.1 * kX[i] * kX[i], 1e-12) << degree;
    }
}

TEST(natural_spline, CubicIsNaturalAtTheEndsAndStraightOutside) {
    const NaturalSpline s(3, kX, sampled([](double x) { return std::cos(2 * x); }));
    EXPECT_NEAR(s.derivative(kX.front(), 2), 0.0, 1e-10);
    EXPECT_NEAR(s.derivative(kX.back(), 2), 0.0, 1e-10);
    const double slope = s.derivative(kX.back(), 1);
    EXPECT_NEAR(s.value(kX.back() + 1.0), s.value(kX.back()) + slope, 1e-10);
}

TEST(natural_spline, QuinticKeepsQuadraticsAndIsNaturalAtTheEnds) {
    const NaturalSpline q(5, kX, sampled([](double x) { return 1.0 - 2.0 * x + 0.5 * x * x; }));
    for (double x = -3.0; x <= 3.0; x += 0.25) EXPECT_NEAR(q.value(x), 1.0 - 2.0 * x + 0.5 * x * x, 1e-10) << x;
    const NaturalSpline s(5, kX, sampled([](double x) { return std::exp(0.5 * x); }));
    for (int order : {3, 4}) {
        EXPECT_NEAR(s.derivative(kX.front(), order), 0.0, 1e-8) << order;
        EXPECT_NEAR(s.derivative(kX.back(), order), 0.0, 1e-8) << order;
    }
}

TEST(natural_spline, DerivativesMatchDifferences) {
    const NaturalSpline s(5, kX, sampled([](double x) { return std::sin(x); }));
    const double h = 1e-5;
    for (double x : {-1.7, -0.2, 0.55, 2.2}) {
        for (int order = 1; order <= 3; ++order) {
            const double fd = (s.derivative(x + h, order - 1) - s.derivative(x - h, order - 1)) / (2 * h);
            EXPECT_NEAR(s.derivative(x, order), fd, 1e-6 * std::max(1.0, std::fabs(fd))) << x << " " << order;
        }
    }
}

}  // namespace
}  // namespace sinew::test

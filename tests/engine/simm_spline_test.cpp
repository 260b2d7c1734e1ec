// SimmSpline (Forsythe, Malcolm & Moler 1977) against an independent
// implementation: the same spline written as a dense linear system for the
// knot second derivatives M_i (C2 continuity at interior knots; at each end the
// third derivative equals 6 x the third divided difference of the four end
// points, FMM's end condition), solved with Eigen and evaluated with the
// textbook M-form. Plus closed-form cases: 2 knots = line, 3 knots = the
// interpolating parabola, cubic data reproduced exactly, linear extrapolation.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

#include "math/simm_spline.h"

namespace {

using sinew::SimmSpline;

struct DenseSpline {
    std::vector<double> x, y;
    Eigen::VectorXd M;

    DenseSpline(std::vector<double> xs, std::vector<double> ys) : x(std::move(xs)), y(std::move(ys)) {
        const int n = static_cast<int>(x.size());
        Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
        Eigen::VectorXd r = Eigen::VectorXd::Zero(n);
        auto h = [&](int i) { return x[i + 1] - x[i]; };
        auto slope = [&](int i) { return (y[i + 1] - y[i]) / h(i); };
        for (int i = 1; i < n - 1; ++i) {
            A(i, i - 1) = h(i - 1);
            A(i, i) = 2 * (h(i - 1) + h(i));
            A(i, i + 1) = h(i);
            r(i) = 6 * (slope(i) - slope(i - 1));
        }
        auto dd3 = [&](int k) {  // third divided difference f[x_k .. x_k+3]
            double f[4];
            for (int i = 0; i < 4; ++i) f[i] = y[k + i];
            for (int level = 1; level < 4; ++level)
                for (int i = 3; i >= level; --i) f[i] = (f[i] - f[i - 1]) / (x[k + i] - x[k + i - level]);
            return f[3];
        };
        // s''' on the first piece is (M1 - M0)/h0; on the last (M_{n-1} - M_{n-2})/h_{n-2}.
        const double t0 = n > 3 ? 6 * dd3(0) : 0.0;
        const double t1 = n > 3 ? 6 * dd3(n - 4) : 0.0;
        A(0, 0) = -1 / h(0);
        A(0, 1) = 1 / h(0);
        r(0) = t0;
        A(n - 1, n - 2) = -1 / h(n - 2);
        A(n - 1, n - 1) = 1 / h(n - 2);
        r(n - 1) = t1;
        M = A.fullPivLu().solve(r);
    }

    int piece(double v) const {
        int i = 0;
        while (i + 2 < static_cast<int>(x.size()) && v > x[i + 1]) ++i;
        return i;
    }
    double value(double v) const {
        const int i = piece(v);
        const double hi = x[i + 1] - x[i], a = x[i + 1] - v, b = v - x[i];
        return M(i) * a * a * a / (6 * hi) + M(i + 1) * b * b * b / (6 * hi) + (y[i] / hi - M(i) * hi / 6) * a +
               (y[i + 1] / hi - M(i + 1) * hi / 6) * b;
    }
    double slope(double v) const {
        const int i = piece(v);
        const double hi = x[i + 1] - x[i], a = x[i + 1] - v, b = v - x[i];
        return -M(i) * a * a / (2 * hi) + M(i + 1) * b * b / (2 * hi) - (y[i] / hi - M(i) * hi / 6) +
               (y[i + 1] / hi - M(i + 1) * hi / 6);
    }
};

// The knee's tibial x translation in BothLegs (Delp 1990): knee angle (rad) -> m.
const std::vector<double> kKneeX = {-2.0944, -1.74533, -1.39626, -1.0472, -0.698132, -0.349066, -0.174533, 0.0};
const std::vector<double> kKneeY = {-0.0032, 0.00179, 0.00411, 0.0041, 0.00212, -0.001, -0.0031, -0.00525};

TEST(SimmSpline, ExactAtKnots) {
    SimmSpline s(kKneeX, kKneeY);
    for (size_t i = 0; i < kKneeX.size(); ++i) EXPECT_NEAR(s.value(kKneeX[i]), kKneeY[i], 1e-15) << "knot " << i;
}

TEST(SimmSpline, MatchesIndependentDenseSolutionBetweenKnots) {
    std::mt19937 rng(7);
    std::vector<std::pair<std::vector<double>, std::vector<double>>> cases = {{kKneeX, kKneeY}};
    for (int n : {4, 5, 9, 17}) {  // random data, random spacing
        std::uniform_real_distribution<double> step(0.05, 1.0), val(-1.0, 1.0);
        std::vector<double> x{-0.3}, y{val(rng)};
        for (int i = 1; i < n; ++i) {
            x.push_back(x.back() + step(rng));
            y.push_back(val(rng));
        }
        cases.push_back({x, y});
    }
    for (const auto& [x, y] : cases) {
        SimmSpline s(x, y);
        DenseSpline ref(x, y);
        double worst = 0, worstSlope = 0;
        for (int k = 0; k <= 1000; ++k) {
            const double v = x.front() + (x.back() - x.front()) * k / 1000.0;
            worst = std::max(worst, std::abs(s.value(v) - ref.value(v)));
            worstSlope = std::max(worstSlope, std::abs(s.firstDerivative(v) - ref.slope(v)));
        }
        EXPECT_LT(worst, 1e-12) << x.size() << " knots";
        EXPECT_LT(worstSlope, 1e-10) << x.size() << " knots";
    }
}

TEST(SimmSpline, TwoKnotsIsAStraightLine) {
    SimmSpline s({1.0, 3.0}, {2.0, 6.0});
    for (double v : {-5.0, 1.0, 1.7, 3.0, 10.0}) {
        EXPECT_NEAR(s.value(v), 2.0 * v, 1e-14);
        EXPECT_NEAR(s.firstDerivative(v), 2.0, 1e-14);
        EXPECT_EQ(s.secondDerivative(v), 0.0);
    }
}

TEST(SimmSpline, ThreeKnotsIsTheInterpolatingParabola) {
    // With three points FMM's end terms vanish: the third derivative is zero on
    // both pieces, so the spline is the one parabola through the points.
    const std::vector<double> x{0.0, 1.0, 3.0}, y{1.0, 2.0, 10.0};
    // p(v) = 1 + a v + b v^2 through (1, 2) and (3, 10): a + b = 1, a + 3b = 3.
    const double b = (10.0 - 1.0 - 3.0 * (2.0 - 1.0)) / (9.0 - 3.0), a = 1.0 - b;
    SimmSpline s(x, y);
    for (double v = 0.0; v <= 3.0; v += 0.125) {
        EXPECT_NEAR(s.value(v), 1.0 + a * v + b * v * v, 1e-13) << v;
        EXPECT_NEAR(s.secondDerivative(v), 2.0 * b, 1e-12) << v;
    }
}

TEST(SimmSpline, ReproducesCubicDataExactly) {
    // FMM's end condition uses the cubic through the end points, so cubic data
    // are reproduced exactly, derivatives included.
    auto f = [](double v) { return 0.5 - 1.2 * v + 0.7 * v * v - 0.3 * v * v * v; };
    auto df = [](double v) { return -1.2 + 1.4 * v - 0.9 * v * v; };
    const std::vector<double> x{-1.0, -0.4, 0.1, 0.9, 1.3, 2.0};
    std::vector<double> y;
    for (double v : x) y.push_back(f(v));
    SimmSpline s(x, y);
    for (double v = -1.0; v <= 2.0; v += 0.01) {
        EXPECT_NEAR(s.value(v), f(v), 1e-12) << v;
        EXPECT_NEAR(s.firstDerivative(v), df(v), 1e-11) << v;
        EXPECT_NEAR(s.thirdDerivative(v), -1.8, 1e-9) << v;
    }
}

TEST(SimmSpline, ExtrapolatesLinearlyWithTheEndSlopes) {
    SimmSpline s(kKneeX, kKneeY);
    DenseSpline ref(kKneeX, kKneeY);
    const double x0 = kKneeX.front(), xn = kKneeX.back();
    const double slope0 = ref.slope(x0), slopeN = ref.slope(xn);
    for (double t : {1e-6, 0.1, 0.5, 3.0}) {
        EXPECT_NEAR(s.value(x0 - t), kKneeY.front() - slope0 * t, 1e-12);
        EXPECT_NEAR(s.value(xn + t), kKneeY.back() + slopeN * t, 1e-12);
        EXPECT_NEAR(s.firstDerivative(x0 - t), slope0, 1e-10);
        EXPECT_EQ(s.secondDerivative(xn + t), 0.0);
    }
}

TEST(SimmSpline, HintedValueAndSlopeEqualTheUnhintedOnes) {
    // A walk with short and long strides, both ways, through and past the knots:
    // the hint (same piece, a neighbour or a miss) must never change the answer.
    SimmSpline s(kKneeX, kKneeY);
    const double x0 = kKneeX.front(), xn = kKneeX.back(), span = xn - x0;
    int hint = -1, hintWithSlope = -1;
    unsigned seed = 12345;
    double x = x0;
    for (int i = 0; i < 5000; ++i) {
        seed = seed * 1103515245u + 12345u;
        const double r = static_cast<double>((seed >> 8) & 0xffff) / 65535.0 - 0.5;  // [-0.5, 0.5]
        x += (i % 7 == 0 ? 0.8 : 0.05) * span * r;
        x = std::min(std::max(x, x0 - 0.1 * span), xn + 0.1 * span);
        double slope = 0.0;
        ASSERT_EQ(s.value(x, hint), s.value(x)) << x;
        ASSERT_EQ(s.value(x, hintWithSlope, slope), s.value(x)) << x;
        ASSERT_NEAR(slope, s.firstDerivative(x), 1e-12 * (1 + std::fabs(slope))) << x;
    }
}

}  // namespace

#include "quintic_bezier_curve.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sinew::millard2012 {
namespace {

double bezier(double u, const QuinticBezierCurve::Points& p) {
    // Bernstein form of the quintic.
    const double v = 1.0 - u;
    const double u2 = u * u, v2 = v * v;
    return v2 * v2 * v * p[0] + 5 * u * v2 * v2 * p[1] + 10 * u2 * v2 * v * p[2] + 10 * u2 * u * v2 * p[3] +
           5 * u2 * u2 * v * p[4] + u2 * u2 * u * p[5];
}

double bezierDerivative(double u, const QuinticBezierCurve::Points& p) {
    const double v = 1.0 - u;
    const double u2 = u * u, v2 = v * v;
    return 5 * (v2 * v2 * (p[1] - p[0]) + 4 * u * v2 * v * (p[2] - p[1]) + 6 * u2 * v2 * (p[3] - p[2]) +
                4 * u2 * u * v * (p[4] - p[3]) + u2 * u2 * (p[5] - p[4]));
}

// The parameter u in [0, 1] where the segment's x(u) = x: Newton from the
// linear guess, kept inside a bisection bracket (x(u) increases on every
// segment of these curves).
double parameterAt(double x, const QuinticBezierCurve::Points& px) {
    double lo = 0.0, hi = 1.0;
    double u = std::clamp((x - px[0]) / (px[5] - px[0]), 0.0, 1.0);
    for (int i = 0; i < 100; ++i) {
        const double f = bezier(u, px) - x;
        if (std::fabs(f) <= 1e2 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::fabs(x))) return u;
        if (f < 0) lo = u;
        else hi = u;
        const double d = bezierDerivative(u, px);
        double next = d != 0 ? u - f / d : 0.5 * (lo + hi);
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        if (next == u) return u;
        u = next;
    }
    return u;
}

double scaleCurviness(double c) { return 0.1 + 0.8 * c; }

}  // namespace

QuinticBezierCurve::QuinticBezierCurve(std::vector<Points> x, std::vector<Points> y, double x0, double x1, double y0,
                                       double y1, double dydx0, double dydx1)
    : x_(std::move(x)), y_(std::move(y)), x0_(x0), x1_(x1), y0_(y0), y1_(y1), dydx0_(dydx0), dydx1_(dydx1) {}

double QuinticBezierCurve::value(double x) const {
    if (x < x0_) return y0_ + dydx0_ * (x - x0_);
    if (x > x1_) return y1_ + dydx1_ * (x - x1_);
    size_t i = 0;
    while (i + 1 < x_.size() && x >= x_[i][5]) ++i;
    return bezier(parameterAt(x, x_[i]), y_[i]);
}

void cornerControlPoints(double x0, double y0, double dydx0, double x1, double y1, double dydx1, double c,
                         QuinticBezierCurve::Points& px, QuinticBezierCurve::Points& py) {
    // Where the two end tangents meet; the inner control points lie on them,
    // a fraction c of the way to that corner (Millard 2013, appendix).
    const double rootEps = std::sqrt(std::numeric_limits<double>::epsilon());
    const double xC = std::fabs(dydx0 - dydx1) > rootEps ? (y1 - y0 - x1 * dydx1 + x0 * dydx0) / (dydx0 - dydx1)
                                                          : 0.5 * (x1 + x0);
    const double yC = (xC - x1) * dydx1 + y1;
    const double x0Mid = x0 + c * (xC - x0), y0Mid = y0 + c * (yC - y0);
    const double x1Mid = x1 + c * (xC - x1), y1Mid = y1 + c * (yC - y1);
    px = {x0, x0Mid, x0Mid, x1Mid, x1Mid, x1};
    py = {y0, y0Mid, y0Mid, y1Mid, y1Mid, y1};
}

QuinticBezierCurve activeForceLengthCurve(double x0, double x1, double x2, double x3, double ylow, double dydx,
                                          double curviness) {
    // OpenSim's createFiberActiveForceLengthCurve: five corners through the
    // ascending limb, the shallow plateau, the peak and the descending limb.
    const double c = scaleCurviness(curviness);
    const double xDelta = 0.05 * x2;
    const double xs = x2 - xDelta;
    const double y0 = 0, dydx0 = 0;
    const double y1 = 1 - dydx * (xs - x1);
    const double dydx01 = 1.25 * (y1 - y0) / (x1 - x0);
    const double x01 = x0 + 0.5 * (x1 - x0), y01 = y0 + 0.5 * (y1 - y0);
    const double x1s = x1 + 0.5 * (xs - x1), y1s = y1 + 0.5 * (1 - y1), dydx1s = dydx;
    const double y2 = 1, dydx2 = 0;
    const double y3 = 0, dydx3 = 0;
    const double x23 = (x2 + xDelta) + 0.5 * (x3 - (x2 + xDelta)), y23 = y2 + 0.5 * (y3 - y2);
    const double dydx23 = (y3 - y2) / ((x3 - xDelta) - (x2 + xDelta));
    std::vector<QuinticBezierCurve::Points> px(5), py(5);
    cornerControlPoints(x0, ylow, dydx0, x01, y01, dydx01, c, px[0], py[0]);
    cornerControlPoints(x01, y01, dydx01, x1s, y1s, dydx1s, c, px[1], py[1]);
    cornerControlPoints(x1s, y1s, dydx1s, x2, y2, dydx2, c, px[2], py[2]);
    cornerControlPoints(x2, y2, dydx2, x23, y23, dydx23, c, px[3], py[3]);
    cornerControlPoints(x23, y23, dydx23, x3, ylow, dydx3, c, px[4], py[4]);
    return QuinticBezierCurve(px, py, x0, x3, ylow, ylow, 0, 0);
}

QuinticBezierCurve fiberForceLengthCurve(double eZero, double eIso, double kLow, double kIso, double curviness) {
    const double c = scaleCurviness(curviness);
    const double xZero = 1 + eZero, yZero = 0, xIso = 1 + eIso, yIso = 1;
    const double deltaX = std::min(0.1 * (1.0 / kIso), 0.1 * (xIso - xZero));
    const double xLow = xZero + deltaX, xFoot = xZero + 0.5 * (xLow - xZero), yFoot = 0;
    const double yLow = yFoot + kLow * (xLow - xFoot);
    std::vector<QuinticBezierCurve::Points> px(2), py(2);
    cornerControlPoints(xZero, yZero, 0, xLow, yLow, kLow, c, px[0], py[0]);
    cornerControlPoints(xLow, yLow, kLow, xIso, yIso, kIso, c, px[1], py[1]);
    return QuinticBezierCurve(px, py, xZero, xIso, yZero, yIso, 0.0, kIso);
}

QuinticBezierCurve tendonForceLengthCurve(double eIso, double kIso, double fToe, double curviness) {
    const double c = scaleCurviness(curviness);
    const double x0 = 1.0, y0 = 0, dydx0 = 0;
    const double xIso = 1.0 + eIso, yIso = 1, dydxIso = kIso;
    const double yToe = fToe, xToe = (yToe - 1) / kIso + xIso;
    // The toe's line meets the x axis right of the origin, which limits the
    // toe's second derivative.
    const double xFoot = 1.0 + (xToe - 1.0) / 10.0, yFoot = 0;
    const double yToeMid = yToe * 0.5, xToeMid = (yToeMid - yIso) / kIso + xIso;
    const double dydxToeMid = (yToeMid - yFoot) / (xToeMid - xFoot);
    const double xToeCtrl = xFoot + 0.5 * (xToeMid - xFoot), yToeCtrl = yFoot + dydxToeMid * (xToeCtrl - xFoot);
    std::vector<QuinticBezierCurve::Points> px(2), py(2);
    cornerControlPoints(x0, y0, dydx0, xToeCtrl, yToeCtrl, dydxToeMid, c, px[0], py[0]);
    cornerControlPoints(xToeCtrl, yToeCtrl, dydxToeMid, xToe, yToe, dydxIso, c, px[1], py[1]);
    return QuinticBezierCurve(px, py, x0, xToe, y0, yToe, dydx0, dydxIso);
}

}  // namespace sinew::millard2012

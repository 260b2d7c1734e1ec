#include "quintic_bezier_curve.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sinew::millard2012 {
namespace {

// Bernstein control points to power-form coefficients of the same quintic.
std::array<double, 6> powerForm(const QuinticBezierCurve::Points& p) {
    return {p[0],
            5 * (p[1] - p[0]),
            10 * (p[2] - 2 * p[1] + p[0]),
            10 * (p[3] - 3 * p[2] + 3 * p[1] - p[0]),
            5 * (p[4] - 4 * p[3] + 6 * p[2] - 4 * p[1] + p[0]),
            p[5] - 5 * p[4] + 10 * p[3] - 10 * p[2] + 5 * p[1] - p[0]};
}

double poly(const std::array<double, 6>& c, double u) {
    return c[0] + u * (c[1] + u * (c[2] + u * (c[3] + u * (c[4] + u * c[5]))));
}

double polyDerivative(const std::array<double, 6>& c, double u) {
    return c[1] + u * (2 * c[2] + u * (3 * c[3] + u * (4 * c[4] + u * 5 * c[5])));
}

double polySecondDerivative(const std::array<double, 6>& c, double u) {
    return 2 * c[2] + u * (6 * c[3] + u * (12 * c[4] + u * 20 * c[5]));
}

// The u in [0, 1] where x(u) = x, to rounding: Newton kept inside a bisection
// bracket (x(u) increases on every segment of these curves). For the tables.
double solveParameter(const std::array<double, 6>& c, double x, double lo, double hi) {
    double u = 0.5 * (lo + hi);
    for (int i = 0; i < 200; ++i) {
        const double f = poly(c, u) - x;
        if (f == 0) return u;
        if (f < 0) lo = u;
        else hi = u;
        const double d = polyDerivative(c, u);
        double next = d > 0 ? u - f / d : 0.5 * (lo + hi);
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        if (next == u || hi - lo <= 4 * std::numeric_limits<double>::epsilon()) return next;
        u = next;
    }
    return u;
}

double scaleCurviness(double c) { return 0.1 + 0.8 * c; }

}  // namespace

QuinticBezierCurve::QuinticBezierCurve(std::vector<Points> x, std::vector<Points> y, double x0, double x1, double y0,
                                       double y1, double dydx0, double dydx1)
    : x0_(x0), x1_(x1), y0_(y0), y1_(y1), dydx0_(dydx0), dydx1_(dydx1) {
    if (x.size() != y.size() || x.empty()) throw std::invalid_argument("QuinticBezierCurve: x and y segments differ");
    segments_.resize(x.size());
    for (size_t i = 0; i < x.size(); ++i) {
        Segment& s = segments_[i];
        s.xBegin = x[i][0];
        s.xEnd = x[i][5];
        if (!(s.xEnd > s.xBegin)) throw std::invalid_argument("QuinticBezierCurve: a segment does not increase in x");
        s.cx = powerForm(x[i]);
        s.cy = powerForm(y[i]);
        s.samplesPerX = kSamples / (s.xEnd - s.xBegin);
        for (int k = 0; k <= kSamples; ++k) {
            const double xk = s.xBegin + (s.xEnd - s.xBegin) * k / kSamples;
            s.u[k] = k == 0 ? 0.0 : k == kSamples ? 1.0 : solveParameter(s.cx, xk, s.u[k - 1], 1.0);
            const double d = polyDerivative(s.cx, s.u[k]);
            s.dudx[k] = d > 0 ? 1.0 / d : 0.0;  // a flat end: the bracket still holds
        }
    }
}

double QuinticBezierCurve::parameterAt(const Segment& s, double x, double& dxdu) {
    // Cubic Hermite interpolation of the sampled u(x), inside the bracket of
    // its two samples (error ~1e-7), then one Chebyshev step (Newton's with
    // the second-order term, cubic convergence): u1 = u0 - f/d - f^2 x''/(2 d^3),
    // exact to rounding from there. A poor start (near a flat end) falls back
    // to Newton steps kept in the bracket.
    const double sx = (x - s.xBegin) * s.samplesPerX;
    const int k = std::clamp(static_cast<int>(sx), 0, kSamples - 1);
    const double t = sx - k, h = 1.0 / s.samplesPerX;
    double lo = s.u[k], hi = s.u[k + 1];
    const double t2 = t * t, t3 = t2 * t;
    double u = (2 * t3 - 3 * t2 + 1) * lo + (t3 - 2 * t2 + t) * h * s.dudx[k] + (3 * t2 - 2 * t3) * hi +
               (t3 - t2) * h * s.dudx[k + 1];
    u = std::clamp(u, lo, hi);
    {
        const double f = poly(s.cx, u) - x, d = polyDerivative(s.cx, u);
        if (d > 0) {
            const double inverse = 1.0 / d, step = f * inverse;
            if (std::fabs(step) <= 1e-5) {
                const double dd = polySecondDerivative(s.cx, u);
                const double du = -step - 0.5 * step * step * dd * inverse;
                const double next = u + du;
                if (next >= lo && next <= hi) {
                    dxdu = d + dd * du;  // x'(next) to O(du^2)
                    return next;
                }
            }
        }
    }
    for (int i = 0; i < 60; ++i) {
        const double f = poly(s.cx, u) - x;
        if (f == 0) break;
        if (f < 0) lo = u;
        else hi = u;
        const double d = polyDerivative(s.cx, u);
        const double step = d > 0 ? f / d : 0.0;
        double next = u - step;
        if (!(d > 0 && next > lo && next < hi)) {
            next = 0.5 * (lo + hi);
        } else if (std::fabs(step) <= 1e-8) {
            u = next;
            break;
        }
        if (hi - lo <= 4 * std::numeric_limits<double>::epsilon()) {
            u = next;
            break;
        }
        u = next;
    }
    dxdu = polyDerivative(s.cx, u);
    return u;
}

const QuinticBezierCurve::Segment& QuinticBezierCurve::segmentAt(double x) const {
    size_t i = 0;
    while (i + 1 < segments_.size() && x >= segments_[i].xEnd) ++i;
    return segments_[i];
}

double QuinticBezierCurve::value(double x) const {
    if (x <= x0_) return y0_ + dydx0_ * (x - x0_);
    if (x >= x1_) return y1_ + dydx1_ * (x - x1_);
    const Segment& s = segmentAt(x);
    double dxdu = 0.0;
    return poly(s.cy, parameterAt(s, x, dxdu));
}

double QuinticBezierCurve::value(double x, double& slope) const {
    if (x <= x0_) {
        slope = dydx0_;
        return y0_ + dydx0_ * (x - x0_);
    }
    if (x >= x1_) {
        slope = dydx1_;
        return y1_ + dydx1_ * (x - x1_);
    }
    const Segment& s = segmentAt(x);
    double dx = 0.0;
    const double u = parameterAt(s, x, dx);
    // A flat x(u) only at a segment's end, where the curve's slope is the end's.
    slope = dx > 0 ? polyDerivative(s.cy, u) / dx : (u < 0.5 ? dydx0_ : dydx1_);
    return poly(s.cy, u);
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

namespace {

// The four corners of createFiberForceVelocityCurve (and of its inverse, which
// exchanges x and y): (-1, 0) to (-0.9, yNearC) to (0, 1) to (0.9, yNearE) to
// (1, fmax), each "near" point on the mean of its two slopes' lines.
void forceVelocityCorners(const ForceVelocityShape& f, std::vector<QuinticBezierCurve::Points>& px,
                          std::vector<QuinticBezierCurve::Points>& py) {
    const double cC = scaleCurviness(f.concentricCurviness), cE = scaleCurviness(f.eccentricCurviness);
    const double xC = -1, yC = 0, xNearC = -0.9;
    const double yNearC = yC + 0.5 * f.concentricSlopeNearVmax * (xNearC - xC) + 0.5 * f.concentricSlopeAtVmax * (xNearC - xC);
    const double xIso = 0, yIso = 1;
    const double xE = 1, yE = f.maxEccentricForce, xNearE = 0.9;
    const double yNearE = yE + 0.5 * f.eccentricSlopeNearVmax * (xNearE - xE) + 0.5 * f.eccentricSlopeAtVmax * (xNearE - xE);
    px.resize(4);
    py.resize(4);
    cornerControlPoints(xC, yC, f.concentricSlopeAtVmax, xNearC, yNearC, f.concentricSlopeNearVmax, cC, px[0], py[0]);
    cornerControlPoints(xNearC, yNearC, f.concentricSlopeNearVmax, xIso, yIso, f.isometricSlope, cC, px[1], py[1]);
    cornerControlPoints(xIso, yIso, f.isometricSlope, xNearE, yNearE, f.eccentricSlopeNearVmax, cE, px[2], py[2]);
    cornerControlPoints(xNearE, yNearE, f.eccentricSlopeNearVmax, xE, yE, f.eccentricSlopeAtVmax, cE, px[3], py[3]);
}

}  // namespace

QuinticBezierCurve forceVelocityCurve(const ForceVelocityShape& f) {
    std::vector<QuinticBezierCurve::Points> px, py;
    forceVelocityCorners(f, px, py);
    return QuinticBezierCurve(px, py, -1, 1, 0, f.maxEccentricForce, f.concentricSlopeAtVmax, f.eccentricSlopeAtVmax);
}

QuinticBezierCurve forceVelocityInverseCurve(const ForceVelocityShape& f) {
    std::vector<QuinticBezierCurve::Points> px, py;
    forceVelocityCorners(f, px, py);
    return QuinticBezierCurve(py, px, 0, f.maxEccentricForce, -1, 1, 1 / f.concentricSlopeAtVmax,
                              1 / f.eccentricSlopeAtVmax);
}

}  // namespace sinew::millard2012

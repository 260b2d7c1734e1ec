// Millard's smooth segmented curves: C2-continuous chains of quintic Bezier
// corners with straight lines outside, as OpenSim builds them
// (SmoothSegmentedFunctionFactory, SegmentedQuinticBezierToolkit; Millard et al.
// 2013, J Biomech Eng 135(2):021005).
#pragma once

#include <array>
#include <vector>

namespace sinew::millard2012 {

class QuinticBezierCurve {
public:
    using Points = std::array<double, 6>;
    /// Bezier segments (control points x, y), joined end to end; outside
    /// [x0, x1] the lines y0 + dydx0 (x - x0) and y1 + dydx1 (x - x1).
    QuinticBezierCurve(std::vector<Points> x, std::vector<Points> y, double x0, double x1, double y0, double y1,
                       double dydx0, double dydx1);
    double value(double x) const;

private:
    std::vector<Points> x_, y_;
    double x0_, x1_, y0_, y1_, dydx0_, dydx1_;
};

/// The six control points of a corner from (x0, y0) with slope dydx0 to (x1, y1)
/// with slope dydx1, `curviness` in [0, 1] already scaled (0.1 + 0.8 c).
void cornerControlPoints(double x0, double y0, double dydx0, double x1, double y1, double dydx1, double curviness,
                         QuinticBezierCurve::Points& x, QuinticBezierCurve::Points& y);

/// Active force-length: lengths x0 < x1 < x2 (= 1) < x3, shoulder value ylow,
/// shallow ascending slope dydx, curviness (OpenSim uses 1).
QuinticBezierCurve activeForceLengthCurve(double x0, double x1, double x2, double x3, double ylow, double dydx,
                                          double curviness);
/// Passive (fiber) force-length: strains eZero (no force) and eIso (F0), stiffnesses kLow, kIso.
QuinticBezierCurve fiberForceLengthCurve(double eZero, double eIso, double kLow, double kIso, double curviness);
/// Tendon force-length in normalized tendon length: strain eIso at F0, stiffness kIso
/// there, normalized force fToe where the toe ends.
QuinticBezierCurve tendonForceLengthCurve(double eIso, double kIso, double fToe, double curviness);

}  // namespace sinew::millard2012

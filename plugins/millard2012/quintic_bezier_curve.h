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
    /// x(u) must increase on every segment (true of every curve built below).
    QuinticBezierCurve(std::vector<Points> x, std::vector<Points> y, double x0, double x1, double y0, double y1,
                       double dydx0, double dydx1);
    double value(double x) const;
    /// The value, and dy/dx in `slope` (closed form: y'(u) / x'(u)).
    double value(double x, double& slope) const;
    double minX() const { return x0_; }
    double maxX() const { return x1_; }

private:
    // One segment in power form, c[0] + c[1] u + ... + c[5] u^5 (Horner, for
    // speed), with u(x) sampled at kSamples + 1 uniform x and its slope there:
    // a cubic Hermite start that one Chebyshev step finishes.
    static constexpr int kSamples = 32;
    struct Segment {
        double xBegin, xEnd, samplesPerX;
        std::array<double, 6> cx, cy;
        std::array<double, kSamples + 1> u, dudx;
    };
    // u in [0, 1] where the segment's x(u) = x, for x inside the segment, and x'(u).
    static double parameterAt(const Segment& s, double x, double& dxdu);
    const Segment& segmentAt(double x) const;
    std::vector<Segment> segments_;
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

/// The force-velocity shape (OpenSim's ForceVelocityCurve properties).
struct ForceVelocityShape {
    double concentricSlopeAtVmax = 0.0;       ///< dfv/dv at v = -1
    double concentricSlopeNearVmax = 0.25;    ///< at v = -0.9
    double isometricSlope = 5.0;              ///< at v = 0
    double eccentricSlopeAtVmax = 0.0;        ///< at v = 1
    double eccentricSlopeNearVmax = 0.15;     ///< at v = 0.9
    double maxEccentricForce = 1.4;           ///< fv(1)
    double concentricCurviness = 0.6;
    double eccentricCurviness = 0.9;
};
/// fv(v), v = fiber velocity / (vmax l0), lengthening > 0: four corners through
/// (-1, 0), (-0.9, .), (0, 1), (0.9, .), (1, fmax) (createFiberForceVelocityCurve).
QuinticBezierCurve forceVelocityCurve(const ForceVelocityShape& s);
/// v(fv): the same corners with x and y exchanged, end slopes 1 / slope
/// (createFiberForceVelocityInverseCurve); the end slopes must be > 0.
QuinticBezierCurve forceVelocityInverseCurve(const ForceVelocityShape& s);

}  // namespace sinew::millard2012

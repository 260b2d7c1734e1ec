#include "zajac_muscle.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

#include "spec/model_error.h"
#include "spec/validate.h"

namespace sinew::zajac {

const char* const kActiveForceLength = "active_force_length";
const char* const kPassiveForceLength = "passive_force_length";
const char* const kTendonForceLength = "tendon_force_length";
const char* const kForceVelocity = "force_velocity";

namespace {

// The default curves: the BothLegs curve set, shared by 46 muscles of BothLegs.osim
// (Delp et al. 1990 parameters, Schutte 1993 curves), copied from
// shared/reference/delp1990/curves.json -> bothlegs_model_curves.curve_sets[0]
// (opensim-org/opensim-core @ 0435b081dc383498e217f92ca63bb97616145c14,
// Applications/Analyze/tests/resources/BothLegs.osim). SimmSplines; x is lM/l0
// for the fiber curves and tendon strain for the tendon curve; y is force/F0.
const std::vector<double> kActiveX = {-5.0,   0.0,     0.401,   0.402,   0.4035,  0.52725, 0.62875, 0.71875, 0.86125,
                                      1.045,  1.2175,  1.43875, 1.61875, 1.62,    1.621,   2.2,     5.0};
const std::vector<double> kActiveY = {0.0,      0.0,  0.0,      0.0, 0.0, 0.226667, 0.636667, 0.856667, 0.95,
                                      0.993333, 0.77, 0.246667, 0.0, 0.0, 0.0,      0.0,      0.0};
const std::vector<double> kPassiveX = {-5.0, 0.998, 0.999, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.601, 1.602, 5.0};
const std::vector<double> kPassiveY = {0.0, 0.0, 0.0, 0.0, 0.035, 0.12, 0.26, 0.55, 1.17, 2.0, 2.0, 2.0, 2.0};
const std::vector<double> kTendonX = {-10.0,  -0.002, -0.001, 0.0,    0.00131, 0.00281, 0.00431, 0.00581, 0.00731,
                                      0.00881, 0.0103, 0.0118, 0.0123, 9.2,     9.201,   9.202,   20.0};
const std::vector<double> kTendonY = {0.0,   0.0,   0.0,   0.0,   0.0108, 0.0257, 0.0435, 0.0652, 0.0915,
                                      0.123, 0.161, 0.208, 0.227, 345.0,  345.0,  345.0,  345.0};

// Force-velocity: the curve compiled into OpenSim's Delp1990Muscle_Deprecated
// (shared/reference/delp1990/curves.json -> class_defaults; same commit). x is the
// fiber velocity in units of vmax l0 (the class's vf * time_scale / l0 with
// time_scale 0.1 s and vmax 10 l0/s), shortening negative; y is force / (a fl F0).
const std::vector<double> kVelocityX = {-1.001, -1.0,  -0.95, -0.9, -0.85, -0.8, -0.75, -0.7, -0.65, -0.6, -0.55,
                                        -0.5,   -0.45, -0.4,  -0.35, -0.3, -0.25, -0.2, -0.15, -0.1, -0.05, 0.0,
                                        0.05,   0.1,   0.15,  0.2,   0.25, 0.3,   0.35, 0.4,   0.45, 0.5,   0.55,
                                        0.6,    0.65,  0.7,   0.75,  0.8,  0.85,  0.9,  0.95,  1.0};
const std::vector<double> kVelocityY = {
    0.0,      0.0,      0.010417, 0.021739, 0.034091, 0.047619, 0.0625,   0.078947, 0.097222, 0.117647, 0.140625,
    0.166667, 0.196429, 0.230769, 0.270833, 0.318182, 0.375,    0.444444, 0.53125,  0.642857, 0.791667, 1.0,
    1.482014, 1.601571, 1.655791, 1.686739, 1.706751, 1.720753, 1.731099, 1.739055, 1.745365, 1.75049,  1.754736,
    1.758312, 1.761364, 1.763999, 1.766298, 1.768321, 1.770115, 1.771717, 1.773155, 1.774455};

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

const SourceLocation& either(const SourceLocation& a, const SourceLocation& b) { return a.file.empty() ? b : a; }


// A root of g in the bracket [a, b], g(a) and g(b) of opposite signs: Newton steps
// from the secant point, each kept inside the shrinking bracket and replaced by
// bisection when it would leave it or fails to halve the previous step (a
// safeguarded Newton, as rtsafe in Press et al., Numerical Recipes, 3rd ed., 9.4).
// Within one scan step the curves are cubic splines, so g is smooth there and
// Newton converges quadratically. `gs(u, slope)` returns g and sets dg/du. Stops
// at |g| <= 1e-10 N (1e4 times inside the 1e-6 N the equilibrium must meet) or
// a step below `tol`; returns the point with the smallest |g| seen.
template <class GS>
double safeNewton(const GS& gs, double a, double b, double ga, double gb, double tol) {
    double best = std::fabs(ga) < std::fabs(gb) ? a : b, gBest = std::min(std::fabs(ga), std::fabs(gb));
    double u = b - gb * (b - a) / (gb - ga);
    if (!(u > std::min(a, b) && u < std::max(a, b))) u = 0.5 * (a + b);
    double lastStep = std::fabs(b - a);
    for (int iteration = 0; iteration < 100; ++iteration) {
        double slope = 0.0;
        const double gu = gs(u, slope);
        if (std::fabs(gu) < gBest) best = u, gBest = std::fabs(gu);
        if (std::fabs(gu) <= 1e-10) return u;
        if ((gu > 0) == (ga > 0)) a = u, ga = gu;
        else b = u, gb = gu;
        double next = u - gu / slope;
        if (!(next > std::min(a, b) && next < std::max(a, b)) || std::fabs(next - u) > 0.5 * lastStep)
            next = 0.5 * (a + b);
        lastStep = std::fabs(next - u);
        if (lastStep <= tol || std::fabs(b - a) <= tol) return best;
        u = next;
    }
    return best;
}

}  // namespace

FunctionSpec defaultCurve(const std::string& name) {
    if (name == kActiveForceLength) return FunctionSpec::spline(kActiveX, kActiveY);
    if (name == kPassiveForceLength) return FunctionSpec::spline(kPassiveX, kPassiveY);
    if (name == kTendonForceLength) return FunctionSpec::spline(kTendonX, kTendonY);
    if (name == kForceVelocity) return FunctionSpec::spline(kVelocityX, kVelocityY);
    throw std::invalid_argument("zajac: no curve named '" + name + "'");
}

namespace {
std::atomic<size_t> nextMuscleId{0};
}

ZajacMuscle::ZajacMuscle(const MuscleSpec& muscle, bool rigidTendon)
    : name_(muscle.name), rigid_(rigidTendon || muscle.rigidTendon) {
    id_ = nextMuscleId++;
    const std::string element = "muscle '" + muscle.name + "'";
    DiagnosticList problems;
    auto where = [&](const std::string& key) -> const SourceLocation& {
        const auto it = muscle.parameterWhere.find(key);
        return it == muscle.parameterWhere.end() ? muscle.where : either(it->second, muscle.where);
    };
    auto positive = [&](const char* key, double& out) {
        const auto it = muscle.parameters.find(key);
        if (it == muscle.parameters.end()) {
            problems.add(muscle.where, element, std::string("missing parameter ") + key + " (the zajac model needs it)");
        } else if (!std::isfinite(it->second) || !(it->second > 0)) {
            problems.add(where(key), element, std::string(key) + " must be > 0, got " + num(it->second));
        } else {
            out = it->second;
        }
    };
    positive("max_isometric_force", p_.maxIsometricForce);
    positive("optimal_fiber_length", p_.optimalFiberLength);
    positive("tendon_slack_length", p_.tendonSlackLength);
    const double alpha0 = muscle.parameter("pennation_angle", 0.0);
    // cos(alpha0) carries fiber force onto the tendon; at 90 degrees none is transmitted.
    if (!std::isfinite(alpha0) || alpha0 < 0 || alpha0 >= M_PI / 2)
        problems.add(where("pennation_angle"), element,
                     "pennation_angle must be in [0, 90) degrees, got " + num(alpha0 * (180.0 / M_PI)) + " degrees");
    else
        p_.pennationAngle = alpha0;

    FunctionSpec active = defaultCurve(kActiveForceLength), passive = defaultCurve(kPassiveForceLength),
                 tendon = defaultCurve(kTendonForceLength), velocity = defaultCurve(kForceVelocity);
    for (const auto& [key, curve] : muscle.curves) {
        const SourceLocation& at = either(curve.function.where, muscle.where);
        FunctionSpec* target = key == kActiveForceLength    ? &active
                               : key == kPassiveForceLength ? &passive
                               : key == kTendonForceLength  ? &tendon
                               : key == kForceVelocity      ? &velocity
                                                            : nullptr;
        if (!target) {
            problems.add(at, element,
                         "unknown curve '" + key + "' for muscle model zajac (expected one of: " + kActiveForceLength +
                             ", " + kPassiveForceLength + ", " + kTendonForceLength + ", " + kForceVelocity + ")");
            continue;
        }
        // makeFunction() assumes a valid spec; muscles built in code have not
        // been through validateModelSpec, so check what it would.
        const size_t before = problems.size();
        checkFunction(curve.function, element, "curve '" + key + "'", at, problems);
        if (problems.size() == before) *target = curve.function;
    }
    // Dynamics constants: Zajac 1989 / OpenSim defaults where the file is silent.
    auto positiveOr = [&](const char* key, double fallback) {
        const double v = muscle.parameter(key, fallback);
        if (!std::isfinite(v) || !(v > 0))
            problems.add(where(key), element, std::string(key) + " must be > 0, got " + num(v));
        return v;
    };
    activationTime_ = positiveOr("activation_time_constant", 0.01);
    deactivationTime_ = positiveOr("deactivation_time_constant", 0.04);
    const double vmax = positiveOr("max_contraction_velocity", 10.0);
    damping_ = positiveOr("fiber_damping", 0.1);
    problems.throwIfAny();

    maxVelocity_ = vmax * p_.optimalFiberLength;
    // The fiber may not pennate beyond acos(0.1) = 84.3 deg (Millard et al. 2013's
    // limit), nor shorten below 1% of l0, so cos(alpha) never reaches 0.
    minimumFiberLength_ = std::max(0.01 * p_.optimalFiberLength,
                                   p_.optimalFiberLength * std::sin(p_.pennationAngle) / std::sqrt(1.0 - 0.01));
    width_ = p_.optimalFiberLength * std::sin(p_.pennationAngle);
    inverseOptimalFiberLength_ = 1.0 / p_.optimalFiberLength;
    optimalProjection_ = p_.optimalFiberLength * std::cos(p_.pennationAngle);
    inverseTendonSlackLength_ = 1.0 / p_.tendonSlackLength;
    active_ = Curve(active);
    passive_ = Curve(passive);
    tendon_ = Curve(tendon);
    forceVelocity_ = Curve(velocity);
}

Curve::Curve(const FunctionSpec& f) {
    if (f.kind == FunctionKind::Spline) spline_ = std::make_shared<SimmSpline>(f.x, f.y);
    else function_ = makeFunction(f);
}

ZajacMuscle::Forces ZajacMuscle::forcesAt(double x, double u, double a, CurveHints& hints, double* slope) const {
    // Zajac 1989 (Fig. 2): constant muscle width, lM sin(alpha) = l0 sin(alpha0), so
    // the fiber is the hypotenuse over its projection x on the tendon line.
    Forces f;
    f.fiberLength = width_ == 0.0 ? x : std::sqrt(x * x + width_ * width_);  // x >= 0
    f.cosAlpha = f.fiberLength > 0 ? x / f.fiberLength : 1.0;
    // Curves cannot push: spline undershoot below 0 (down to -7e-4 for the default
    // active curve) counts as 0, and a tendon shorter than its slack length carries
    // nothing, as in OpenSim's Schutte1993Muscle.
    const double n = f.fiberLength * inverseOptimalFiberLength_;
    const double F0 = p_.maxIsometricForce;
    const double strain = u * inverseTendonSlackLength_;
    double fl, fp, ft = 0.0, dfl = 0.0, dfp = 0.0, dft = 0.0;
    if (slope) {
        fl = active_.value(n, hints.active, dfl);
        fp = passive_.value(n, hints.passive, dfp);
        if (!rigid_ && strain > 0) ft = tendon_.value(strain, hints.tendon, dft);
    } else {
        fl = active_.value(n, hints.active);
        fp = passive_.value(n, hints.passive);
        if (!rigid_ && strain > 0) ft = tendon_.value(strain, hints.tendon);
    }
    if (!(fl > 0)) fl = dfl = 0.0;
    if (!(fp > 0)) fp = dfp = 0.0;
    if (!(ft > 0)) ft = dft = 0.0;
    f.active = a * fl * F0;
    f.passive = fp * F0;
    const double alongTendon = (f.active + f.passive) * f.cosAlpha;
    f.tendon = rigid_ ? alongTendon : ft * F0;
    f.residual = f.tendon - alongTendon;
    if (slope) {
        // x = span - u at a fixed path: dlM/du = -cos(alpha), dn/du = -cos(alpha)/l0,
        // d cos(alpha)/du = -w^2/lM^3 (constant width).
        const double dn = -f.cosAlpha * inverseOptimalFiberLength_;
        const double lM = f.fiberLength;
        const double dcos = lM > 0 ? -width_ * width_ / (lM * lM * lM) : 0.0;
        const double dAlong = (a * dfl + dfp) * F0 * dn * f.cosAlpha + (f.active + f.passive) * dcos;
        *slope = dft * F0 * inverseTendonSlackLength_ - dAlong;
    }
    return f;
}

MuscleEquilibrium ZajacMuscle::stateAt(double x, double u, double a) const {
    CurveHints hints = kNoHints;
    return fromForces(x, u, forcesAt(x, u, a, hints));
}

MuscleEquilibrium ZajacMuscle::fromForces(double x, double u, const Forces& f) const {
    MuscleEquilibrium e;
    e.fiberLength = f.fiberLength;
    e.normalizedFiberLength = f.fiberLength / p_.optimalFiberLength;
    e.pennationAngle = std::atan2(width_, x);  // 90 degrees at x = 0, finite for every x >= 0
    e.tendonLength = p_.tendonSlackLength + u;
    e.activeFiberForce = f.active;
    e.passiveFiberForce = f.passive;
    e.tendonForce = f.tendon;
    e.residual = f.residual;
    return e;
}

CurveHints& ZajacMuscle::threadHints() const {
    // A small direct-mapped table per thread, tagged by muscle id + 1 (0: empty):
    // bounded memory however many models a process builds. Zero-initialised,
    // so it needs no per-access initialisation guard.
    struct Slot {
        size_t tag;
        CurveHints hints;
    };
    thread_local Slot table[256];
    Slot& slot = table[id_ % 256];
    if (slot.tag != id_ + 1) {
        slot.tag = id_ + 1;
        slot.hints = kNoHints;
    }
    return slot.hints;
}

double ZajacMuscle::imbalance(double u, double lMT, double a, CurveHints& hints) const {
    return forcesAt(lMT - p_.tendonSlackLength - u, u, a, hints).residual;
}

MuscleEquilibrium ZajacMuscle::slack(double lMT, double a) const {
    // The path is no longer than the slack tendon: no force. Fibers at their
    // shortest, perpendicular to the tendon (lM = l0 sin(alpha0), alpha = 90 deg;
    // lM = 0 for alpha0 = 0), the tendon taking the whole path: the limit of the
    // taut solution as lMT -> lTs, and OpenSim's Schutte1993 choice.
    MuscleEquilibrium e = stateAt(0.0, lMT - p_.tendonSlackLength, a);
    const double alongTendon = e.tendonForce - e.residual;
    e.tendonForce = 0.0;
    e.residual = -alongTendon;
    return e;
}

MuscleEquilibrium ZajacMuscle::equilibrium(double lMT, double a) const {
    if (!std::isfinite(lMT) || lMT < 0)
        throw std::invalid_argument("muscle '" + name_ + "': musculotendon length must be finite and >= 0, got " +
                                    num(lMT) + " m");
    if (!(a >= 0 && a <= 1))
        throw std::invalid_argument("muscle '" + name_ + "': activation must be in [0, 1], got " + num(a));

    const double l0 = p_.optimalFiberLength;
    const double span = lMT - p_.tendonSlackLength;  // fiber projection with the tendon at slack length
    if (!(span > 0)) return slack(lMT, a);
    if (rigid_) return stateAt(span, 0.0, a);

    // Unknown: the tendon stretch u = lT - lTs in [0, span], i.e. the fiber projection
    // x = span - u in [0, span]. The imbalance g(u) = F0 ft - F0 (a fl + fp) cos(alpha)
    // is <= 0 at u = 0 (tendon at slack, fiber force >= 0) and, for curves with no
    // force at zero fiber length, >= 0 at u = span (x = 0: alpha = 90 deg, or lM = 0),
    // so a root is bracketed. The tendon is never shorter than its slack length:
    // where the fiber force is zero at u = 0, u = 0 is the answer (see README).
    // Piece hints kept per thread and muscle across solves: a sweep solves the
    // same muscle at neighbouring lengths, so its curves' pieces repeat. A hint
    // only says which piece to try first, never changes a value.
    CurveHints& hints = threadHints();
    // The forces at the last u evaluated: the root is usually the last point the
    // root finder tried, so the answer need not be evaluated again.
    Forces last{};
    double lastU = std::nan("");
    const auto g = [&](double u) {
        last = forcesAt(span - u, u, a, hints);
        lastU = u;
        return last.residual;
    };
    const auto gs = [&](double u, double& slope) {
        last = forcesAt(span - u, u, a, hints, &slope);
        lastU = u;
        return last.residual;
    };
    const auto at = [&](double u) {
        return fromForces(span - u, u, u == lastU ? last : forcesAt(span - u, u, a, hints));
    };
    // Start where OpenSim's iteration does, lM = l0 (x = l0 cos(alpha0)), and take the
    // first sign change in the direction the imbalance points: tendon pulling harder
    // (g > 0) -> shorter tendon, fiber pulling harder -> longer tendon.
    const double u0 = std::clamp(span - optimalProjection_, 0.0, span);
    double uPrev = u0, gPrev = g(u0);
    if (gPrev == 0) return at(u0);
    const double direction = gPrev < 0 ? 1.0 : -1.0;
    const double end = direction > 0 ? span : 0.0;
    // Steps of 0.05 l0 through the physiological range (|x - x0| <= 1 l0), then doubling:
    // two roots closer than a step can be passed over together.
    double step = 0.05 * l0;
    const double tol = 1e-15 * l0;
    for (int k = 0; uPrev != end; ++k) {
        const double u = direction > 0 ? std::min(uPrev + step, end) : std::max(uPrev - step, end);
        const double gu = g(u);
        if (gu == 0) return at(u);
        if ((gu > 0) != (gPrev > 0)) {
            const double root = safeNewton(gs, uPrev, u, gPrev, gu, tol);
            return at(root);
        }
        uPrev = u;
        gPrev = gu;
        if (k >= 20) step *= 2;
    }
    // No sign change: curves whose fiber force at zero length exceeds the tendon's.
    // Return the end with the smaller imbalance; `residual` says how far off it is.
    const MuscleEquilibrium atStart = stateAt(span - u0, u0, a), atEnd = stateAt(span - end, end, a);
    return std::fabs(atEnd.residual) < std::fabs(atStart.residual) ? atEnd : atStart;
}

std::vector<OpenSimMuscleClass> ZajacFactory::openSimClasses() const {
    // The spline-curve classes of Delp 1990 and Schutte 1993, with the file's
    // curves; RigidTendonMuscle, with a rigid tendon and its fiber curves.
    const std::vector<OpenSimMuscleClass::Curve> all = {{"active_force_length_curve", kActiveForceLength},
                                                        {"passive_force_length_curve", kPassiveForceLength},
                                                        {"tendon_force_length_curve", kTendonForceLength}};
    std::vector<OpenSimMuscleClass> out;
    for (const char* type : {"Schutte1993Muscle", "Schutte1993Muscle_Deprecated", "Delp1990Muscle",
                             "Delp1990Muscle_Deprecated"})
        out.push_back({type, false, "", {}, all});
    out.push_back({"RigidTendonMuscle", true, "", {}, {all[0], all[1]}});
    return out;
}

std::string ZajacFactory::description() const {
    return "Zajac 1989 Hill-type musculotendon, constant-width pennation, isometric equilibrium "
           "(default curves: Delp 1990 / Schutte 1993 BothLegs set)";
}

std::unique_ptr<MuscleModel> ZajacFactory::create(const MuscleSpec& muscle, bool rigidTendon) const {
    return std::make_unique<ZajacMuscle>(muscle, rigidTendon);
}

}  // namespace sinew::zajac

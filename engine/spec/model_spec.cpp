#include "spec/model_spec.h"

#include <functional>
#include <set>

namespace sinew {

const char* functionKindName(FunctionKind kind) {
    switch (kind) {
        case FunctionKind::Constant: return "constant";
        case FunctionKind::Linear: return "linear";
        case FunctionKind::Spline: return "spline";
        case FunctionKind::Multiplier: return "multiplier";
        case FunctionKind::PiecewiseLinear: return "piecewise_linear";
        case FunctionKind::Polynomial: return "polynomial";
        case FunctionKind::NaturalSpline: return "natural_spline";
    }
    return "constant";
}

FunctionSpec FunctionSpec::constant(double v) {
    FunctionSpec f;
    f.kind = FunctionKind::Constant;
    f.value = v;
    return f;
}

FunctionSpec FunctionSpec::linear(double slope, double intercept) {
    FunctionSpec f;
    f.kind = FunctionKind::Linear;
    f.slope = slope;
    f.intercept = intercept;
    return f;
}

FunctionSpec FunctionSpec::spline(std::vector<double> x, std::vector<double> y) {
    FunctionSpec f;
    f.kind = FunctionKind::Spline;
    f.x = std::move(x);
    f.y = std::move(y);
    return f;
}

FunctionSpec FunctionSpec::multiplier(double scale, FunctionSpec inner) {
    FunctionSpec f;
    f.kind = FunctionKind::Multiplier;
    f.scale = scale;
    f.inner.push_back(std::move(inner));
    return f;
}

FunctionSpec FunctionSpec::piecewiseLinear(std::vector<double> x, std::vector<double> y) {
    FunctionSpec f = spline(std::move(x), std::move(y));
    f.kind = FunctionKind::PiecewiseLinear;
    return f;
}

FunctionSpec FunctionSpec::polynomial(std::vector<double> coefficients) {
    FunctionSpec f;
    f.kind = FunctionKind::Polynomial;
    f.coefficients = std::move(coefficients);
    return f;
}

FunctionSpec FunctionSpec::naturalSpline(int degree, std::vector<double> x, std::vector<double> y) {
    FunctionSpec f = spline(std::move(x), std::move(y));
    f.kind = FunctionKind::NaturalSpline;
    f.degree = degree;
    return f;
}

double MuscleSpec::parameter(const std::string& key, double fallback) const {
    auto it = parameters.find(key);
    return it == parameters.end() ? fallback : it->second;
}

const SegmentSpec* ModelSpec::findSegment(const std::string& n) const {
    for (const auto& s : segments)
        if (s.name == n) return &s;
    return nullptr;
}

const MuscleSpec* ModelSpec::findMuscle(const std::string& n) const {
    for (const auto& m : muscles)
        if (m.name == n) return &m;
    return nullptr;
}

const WrapSurfaceSpec* ModelSpec::findWrapSurface(const std::string& n) const {
    for (const auto& w : wrapSurfaces)
        if (w.name == n) return &w;
    return nullptr;
}

const MarkerSpec* ModelSpec::findMarker(const std::string& n) const {
    for (const auto& m : markers)
        if (m.name == n) return &m;
    return nullptr;
}

const CoordinateSpec* ModelSpec::findCoordinate(const std::string& n) const {
    for (const auto& j : joints)
        for (const auto& c : j.coordinates)
            if (c.name == n) return &c;
    return nullptr;
}

std::vector<const JointSpec*> masslessMovingJoints(const ModelSpec& spec) {
    std::map<std::string, double> mass;
    std::map<std::string, std::vector<std::string>> children;
    for (const auto& s : spec.segments) mass[s.name] = s.mass;
    for (const auto& j : spec.joints) children[j.parent].push_back(j.child);
    std::function<double(const std::string&)> subtree = [&](const std::string& segment) {
        double m = mass[segment];
        for (const auto& c : children[segment]) m += subtree(c);
        return m;
    };
    std::set<std::string> dependent;
    for (const auto& c : spec.couplings) dependent.insert(c.dependent);
    std::vector<const JointSpec*> out;
    for (const auto& j : spec.joints) {
        bool locked = true, coupled = true;
        for (const auto& c : j.coordinates) locked = locked && c.locked, coupled = coupled && dependent.count(c.name);
        if (j.coordinates.empty() || locked || subtree(j.child) > 0) continue;
        if (coupled && children[j.child].empty()) continue;
        out.push_back(&j);
    }
    return out;
}

const std::vector<MuscleParameterInfo>& knownMuscleParameters() {
    // Zajac 1989 generic Hill model scaling, plus the dynamics constants a later
    // muscle-model plugin reads. Names follow OpenSim where it has one.
    static const std::vector<MuscleParameterInfo> params = {
        {"max_isometric_force", ParameterDimension::Force, true, "peak isometric force F0 (N)"},
        {"optimal_fiber_length", ParameterDimension::Length, true, "optimal fiber length l0 (m)"},
        {"tendon_slack_length", ParameterDimension::Length, true, "tendon slack length lTs (m)"},
        {"pennation_angle", ParameterDimension::Angle, false, "pennation angle at optimal fiber length (rad; degrees in files)"},
        {"max_contraction_velocity", ParameterDimension::PerTime, true, "maximum contraction velocity (optimal fiber lengths per second)"},
        {"activation_time_constant", ParameterDimension::Time, true, "activation time constant (s)"},
        {"deactivation_time_constant", ParameterDimension::Time, true, "deactivation time constant (s)"},
        {"fiber_damping", ParameterDimension::Dimensionless, false,
         "fiber damping (Millard 2013): force/F0 per unit of fiber velocity / (max_contraction_velocity * l0); "
         "0: the classic (undamped) millard2012 model"},
        {"minimum_activation", ParameterDimension::Dimensionless, false, "activation floor (OpenSim's minimum_activation)"},
        {"maximum_pennation_angle", ParameterDimension::Angle, false,
         "largest pennation angle, which sets the shortest fiber (OpenSim's maximum_pennation_angle)"},
        // Thelen 2003 curve shapes (OpenSim's FmaxTendonStrain, FmaxMuscleStrain, KshapeActive, KshapePassive).
        {"fmax_tendon_strain", ParameterDimension::Dimensionless, true, "tendon strain at F0 (Thelen 2003)"},
        {"fmax_muscle_strain", ParameterDimension::Dimensionless, true, "passive fiber strain at F0 (Thelen 2003)"},
        {"kshape_active", ParameterDimension::Dimensionless, true, "active force-length Gaussian width (Thelen 2003)"},
        {"kshape_passive", ParameterDimension::Dimensionless, true, "passive force-length exponential shape (Thelen 2003)"},
        // Thelen 2003 dynamics (OpenSim's Af, Flen, fv_linear_extrap_threshold, maximum_pennation_angle,
        // minimum_activation: plugins/thelen2003/README.md).
        {"af", ParameterDimension::Dimensionless, true, "force-velocity shape Af (Thelen 2003 eq. 6)"},
        {"flen", ParameterDimension::Dimensionless, true, "eccentric force-velocity asymptote Flen, force / (a fl F0) (Thelen 2003)"},
        {"fv_linear_extrap_threshold", ParameterDimension::Dimensionless, true,
         "force-velocity multiplier / flen above which the curve is extended linearly (Thelen2003Muscle)"},
        {"maximum_pennation_angle", ParameterDimension::Angle, false,
         "largest pennation angle; sets the shortest fiber length (rad; degrees in files)"},
        {"minimum_activation", ParameterDimension::Dimensionless, true, "activation floor in forward dynamics (Thelen2003Muscle)"},
        // Millard 2012 curve properties (OpenSim's ActiveForceLengthCurve, FiberForceLengthCurve,
        // TendonForceLengthCurve), prefixed by their curve.
        {"active_min_norm_fiber_length", ParameterDimension::Dimensionless, false, "shortest active fiber length / l0 (Millard 2012)"},
        {"active_transition_norm_fiber_length", ParameterDimension::Dimensionless, true, "end of the steep ascending limb / l0 (Millard 2012)"},
        {"active_max_norm_fiber_length", ParameterDimension::Dimensionless, true, "longest active fiber length / l0 (Millard 2012)"},
        {"active_shallow_ascending_slope", ParameterDimension::Dimensionless, false, "slope of the shallow ascending limb (Millard 2012)"},
        {"active_minimum_value", ParameterDimension::Dimensionless, false, "active force-length floor (Millard 2012)"},
        {"passive_strain_at_zero_force", ParameterDimension::Dimensionless, false,
         "fiber strain where passive force starts, negative: before l0 (Millard 2012)", true},
        {"passive_strain_at_one_norm_force", ParameterDimension::Dimensionless, true, "fiber strain at passive force F0 (Millard 2012)"},
        {"passive_stiffness_at_low_force", ParameterDimension::Dimensionless, true, "passive stiffness near zero force (Millard 2012)"},
        {"passive_stiffness_at_one_norm_force", ParameterDimension::Dimensionless, true, "passive stiffness at F0 (Millard 2012)"},
        {"passive_curviness", ParameterDimension::Dimensionless, false, "passive curve curviness in [0, 1] (Millard 2012)"},
        {"tendon_strain_at_one_norm_force", ParameterDimension::Dimensionless, true, "tendon strain at F0 (Millard 2012)"},
        {"tendon_stiffness_at_one_norm_force", ParameterDimension::Dimensionless, true, "tendon stiffness at F0 (Millard 2012)"},
        {"tendon_norm_force_at_toe_end", ParameterDimension::Dimensionless, true, "tendon force / F0 where the toe ends (Millard 2012)"},
        {"tendon_curviness", ParameterDimension::Dimensionless, false, "tendon curve curviness in [0, 1] (Millard 2012)"},
        // Millard 2012 force-velocity curve (OpenSim's ForceVelocityCurve), v = velocity / (vmax l0).
        {"force_velocity_concentric_slope_at_vmax", ParameterDimension::Dimensionless, false, "dfv/dv at v = -1 (Millard 2012)"},
        {"force_velocity_concentric_slope_near_vmax", ParameterDimension::Dimensionless, true, "dfv/dv at v = -0.9 (Millard 2012)"},
        {"force_velocity_isometric_slope", ParameterDimension::Dimensionless, true, "dfv/dv at v = 0 (Millard 2012)"},
        {"force_velocity_eccentric_slope_at_vmax", ParameterDimension::Dimensionless, false, "dfv/dv at v = 1 (Millard 2012)"},
        {"force_velocity_eccentric_slope_near_vmax", ParameterDimension::Dimensionless, true, "dfv/dv at v = 0.9 (Millard 2012)"},
        {"force_velocity_max_eccentric_multiplier", ParameterDimension::Dimensionless, true, "fv at v = 1 (Millard 2012)"},
        {"force_velocity_concentric_curviness", ParameterDimension::Dimensionless, false, "fv curve bend below v = 0, in [0, 1] (Millard 2012)"},
        {"force_velocity_eccentric_curviness", ParameterDimension::Dimensionless, false, "fv curve bend above v = 0, in [0, 1] (Millard 2012)"},
    };
    return params;
}

const MuscleParameterInfo* findMuscleParameter(const std::string& n) {
    for (const auto& p : knownMuscleParameters())
        if (n == p.name) return &p;
    return nullptr;
}

}  // namespace sinew

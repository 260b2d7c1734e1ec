#include "spec/model_spec.h"

#include <functional>
#include <set>

namespace sinew {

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
        {"fiber_damping", ParameterDimension::Dimensionless, true,
         "fiber damping (Millard 2013): force/F0 per unit of fiber velocity / (max_contraction_velocity * l0)"},
    };
    return params;
}

const MuscleParameterInfo* findMuscleParameter(const std::string& n) {
    for (const auto& p : knownMuscleParameters())
        if (n == p.name) return &p;
    return nullptr;
}

}  // namespace sinew

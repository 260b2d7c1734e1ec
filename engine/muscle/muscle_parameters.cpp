#include "muscle/muscle_parameters.h"

#include <cmath>

#include "model/model_impl.h"
#include "muscle/muscle_model.h"
#include "muscle/musculotendon_force.h"
#include "path/path_parameters.h"
#include "spec/model_error.h"
#include "spec/validate.h"

namespace sinew {

namespace {

const SourceLocation& either(const SourceLocation& a, const SourceLocation& b) { return a.file.empty() ? b : a; }

MuscleSpec& muscleSpec(Model::Impl& m, int muscle) {
    if (muscle < 0 || muscle >= static_cast<int>(m.spec.muscles.size()))
        throw ModelError(SourceLocation{m.spec.sourceFile, 0}, "",
                         "muscle index " + std::to_string(muscle) + " is not in 0.." +
                             std::to_string(static_cast<int>(m.spec.muscles.size()) - 1));
    return m.spec.muscles[muscle];
}

// Model.cpp's choice of a rigid tendon for dynamics: a tendon below
// rigidTendonBelowRatio optimal fiber lengths.
bool shortTendon(const ModelOptions& o, const MuscleSpec& ms) {
    return o.dynamics && ms.parameter("tendon_slack_length", 0.0) <
                             o.rigidTendonBelowRatio * ms.parameter("optimal_fiber_length", 0.0);
}

// The muscle's force model (if built) precomputes again from its spec, whose
// new values are in place; `previous` is the spec before, restored if refused.
void refreshMuscleModel(Model::Impl& m, int muscle, const MuscleSpec& previous) {
    MuscleSpec& ms = m.spec.muscles[muscle];
    if (!m.muscleModels.empty()) {
        const std::string element = "muscle '" + ms.name + "'";
        if (shortTendon(m.options, ms) != shortTendon(m.options, previous) && !m.options.rigidTendon &&
            !ms.rigidTendon) {
            ms = previous;
            throw ModelError(ms.where, element,
                             "the change switches its tendon variant (ModelOptions::rigidTendonBelowRatio), which "
                             "changes the model's states; build a new Model from the changed spec instead");
        }
        try {
            m.muscleModels[muscle]->setParameters(ms);
        } catch (...) {
            ms = previous;
            throw;
        }
        // The default state's fiber length starts at the model's shortest, as
        // MusculotendonForce::realizeTopology allocates it.
        const MusculotendonForce* force = m.muscleForces[muscle];
        if (force && force->hasFiberState())
            force->setFiberLength(m.defaultState, m.muscleModels[muscle]->minimumFiberLength());
    }
    ++m.parameterVersion;
}

bool sameFunction(const FunctionSpec& a, const FunctionSpec& b) {
    if (a.kind != b.kind || a.value != b.value || a.slope != b.slope || a.intercept != b.intercept ||
        a.x != b.x || a.y != b.y || a.degree != b.degree || a.coefficients != b.coefficients ||
        a.scale != b.scale || a.inner.size() != b.inner.size())
        return false;
    for (size_t i = 0; i < a.inner.size(); ++i)
        if (!sameFunction(a.inner[i], b.inner[i])) return false;
    return true;
}

// The same function but for its knots' values (same kind, counts, degree).
bool sameShape(const FunctionSpec& a, const FunctionSpec& b) {
    if (a.kind != b.kind || a.x.size() != b.x.size() || a.y.size() != b.y.size() || a.degree != b.degree ||
        a.inner.size() != b.inner.size())
        return false;
    if (a.kind == FunctionKind::Multiplier) return a.scale == b.scale && sameShape(a.inner[0], b.inner[0]);
    if (a.kind == FunctionKind::Spline || a.kind == FunctionKind::PiecewiseLinear || a.kind == FunctionKind::NaturalSpline)
        return true;
    return sameFunction(a, b);
}

bool onlyValuesDiffer(const MuscleSpec& a, const MuscleSpec& b) {
    if (a.name != b.name || a.model != b.model || a.rigidTendon != b.rigidTendon ||
        a.parameters.size() != b.parameters.size() || a.curves.size() != b.curves.size() ||
        a.path.size() != b.path.size() || a.wraps.size() != b.wraps.size())
        return false;
    for (auto ia = a.parameters.begin(), ib = b.parameters.begin(); ia != a.parameters.end(); ++ia, ++ib)
        if (ia->first != ib->first) return false;
    for (auto ia = a.curves.begin(), ib = b.curves.begin(); ia != a.curves.end(); ++ia, ++ib)
        if (ia->first != ib->first || ia->second.ref != ib->second.ref ||
            !sameFunction(ia->second.function, ib->second.function))
            return false;
    for (size_t i = 0; i < a.path.size(); ++i) {
        const PathPointSpec &p = a.path[i], &q = b.path[i];
        if (p.name != q.name || p.kind != q.kind || p.segment != q.segment || p.coordinate != q.coordinate ||
            p.rangeMin != q.rangeMin || p.rangeMax != q.rangeMax)
            return false;
        for (int k = 0; k < 3; ++k)
            if (!sameShape(p.moving[k], q.moving[k])) return false;
    }
    for (size_t i = 0; i < a.wraps.size(); ++i)
        if (a.wraps[i].surface != b.wraps[i].surface || a.wraps[i].rangeBegin != b.wraps[i].rangeBegin ||
            a.wraps[i].rangeEnd != b.wraps[i].rangeEnd)
            return false;
    return true;
}

}  // namespace

const char* muscleParameterKey(MuscleParameter p) {
    switch (p) {
        case MuscleParameter::MaxIsometricForce: return "max_isometric_force";
        case MuscleParameter::OptimalFiberLength: return "optimal_fiber_length";
        case MuscleParameter::TendonSlackLength: return "tendon_slack_length";
        case MuscleParameter::PennationAngle: return "pennation_angle";
        case MuscleParameter::MaxContractionVelocity: return "max_contraction_velocity";
        case MuscleParameter::ActivationTimeConstant: return "activation_time_constant";
        case MuscleParameter::DeactivationTimeConstant: return "deactivation_time_constant";
    }
    return "";
}

void setMuscleParameter(Model& model, int muscle, MuscleParameter parameter, double value) {
    setMuscleParameter(model, muscle, muscleParameterKey(parameter), value);
}

void setMuscleParameter(Model& model, int muscle, const std::string& key, double value) {
    Model::Impl& m = model.updImpl();
    MuscleSpec& ms = muscleSpec(m, muscle);
    const auto w = ms.parameterWhere.find(key);
    const SourceLocation& where = w == ms.parameterWhere.end() ? ms.where : either(w->second, ms.where);
    DiagnosticList problems;
    checkMuscleParameter(key, value, where, "muscle '" + ms.name + "'", problems);
    problems.throwIfAny();
    const MuscleSpec previous = ms;
    ms.parameters[key] = value;
    refreshMuscleModel(m, muscle, previous);
}

bool setMuscleInPlace(Model& model, int muscle, const MuscleSpec& edited) {
    Model::Impl& m = model.updImpl();
    MuscleSpec& ms = muscleSpec(m, muscle);
    if (!onlyValuesDiffer(ms, edited)) return false;
    // The readers' checks of what may differ: parameters, locations, moving functions.
    const std::string element = "muscle '" + ms.name + "'";
    DiagnosticList problems;
    for (const auto& [key, value] : edited.parameters) {
        const auto w = edited.parameterWhere.find(key);
        checkMuscleParameter(key, value, w == edited.parameterWhere.end() ? edited.where : either(w->second, edited.where),
                             element, problems);
    }
    const char* axes[3] = {"moving x", "moving y", "moving z"};
    for (const PathPointSpec& p : edited.path) {
        const std::string pointElement = element + " point '" + p.name + "'";
        if (p.kind == PathPointKind::Moving) {
            for (int k = 0; k < 3; ++k) checkFunction(p.moving[k], pointElement, axes[k], p.where, problems);
        } else {
            for (double v : p.location)
                if (!std::isfinite(v)) {
                    problems.add(p.where, pointElement, "location must be finite");
                    break;
                }
        }
    }
    problems.throwIfAny();
    const MuscleSpec previous = ms;
    ms = edited;
    try {
        for (size_t i = 0; i < ms.path.size(); ++i) recompilePathPoint(model, muscle, static_cast<int>(i));
        refreshMuscleModel(m, muscle, previous);
    } catch (...) {
        ms = previous;
        for (size_t i = 0; i < ms.path.size(); ++i) recompilePathPoint(model, muscle, static_cast<int>(i));
        throw;
    }
    return true;
}

}  // namespace sinew

#include "model/joint_function_parameters.h"

#include "model/model_impl.h"
#include "spec/model_error.h"
#include "spec/validate.h"

namespace sinew {

namespace {

const SourceLocation& either(const SourceLocation& a, const SourceLocation& b) { return a.file.empty() ? b : a; }

const char* const kAxisNames[6] = {"rotation1", "rotation2", "rotation3", "translation1", "translation2",
                                   "translation3"};

bool hasKnots(FunctionKind k) {
    return k == FunctionKind::Spline || k == FunctionKind::PiecewiseLinear || k == FunctionKind::NaturalSpline;
}

// Refits the built function to `changed` and marks every State of the model
// stale; the function must stay non-constant, since a constant one would have
// been folded into the mobilizer (model.cpp, resolve) and a rebuild would differ.
void refitInPlace(Model::Impl& m, ScalarFunction& built, const FunctionSpec& current, const FunctionSpec& changed,
                  const SourceLocation& where, const std::string& element, const std::string& what) {
    try {
        if (!built.refit(changed))
            throw ModelError(where, element, what + ": the built function is not of the kind its spec names");
    } catch (const std::invalid_argument& e) {
        throw ModelError(where, element, what + ": " + e.what());
    }
    if (built.isConstant()) {
        built.refit(current);
        throw ModelError(where, element,
                         what + ": the new knots make it constant, which changes the joint's structure; build a new "
                                "Model from the changed spec instead");
    }
    // The default state holds positions computed with the old function.
    m.defaultState.invalidateAllCacheAtOrAbove(SimTK::Stage::Position);
    m.system.realize(m.defaultState, SimTK::Stage::Position);
    ++m.parameterVersion;
}

}  // namespace

FunctionSpec withKnots(const FunctionSpec& f, const FunctionKnots& knots, const SourceLocation& where,
                       const std::string& element, const std::string& what) {
    FunctionSpec out = f;
    FunctionSpec* target = &out;
    if (out.kind == FunctionKind::Multiplier && out.inner.size() == 1) target = &out.inner.front();
    if (!hasKnots(target->kind))
        throw ModelError(where, element, what + ": has no knots (only a spline, natural spline or piecewise linear "
                                                "function has; a change of its kind needs a new Model)");
    const size_t n = target->y.size();
    if (knots.y.size() != n || (!knots.x.empty() && knots.x.size() != n))
        throw ModelError(where, element,
                         what + ": has " + std::to_string(n) + " knots, got " +
                             (knots.x.empty() ? "" : std::to_string(knots.x.size()) + " x and ") +
                             std::to_string(knots.y.size()) + " y values (a change of the count needs a new Model)");
    if (!knots.x.empty()) target->x = knots.x;
    target->y = knots.y;
    DiagnosticList problems;
    checkFunction(out, element, what, where, problems);
    problems.throwIfAny();
    return out;
}

void setJointFunctionKnots(Model& model, const std::string& joint, int axis, const FunctionKnots& knots) {
    Model::Impl& m = model.updImpl();
    JointSpec* j = nullptr;
    for (auto& js : m.spec.joints)
        if (js.name == joint) j = &js;
    const std::string element = "joint '" + joint + "'";
    if (!j) throw ModelError(SourceLocation{m.spec.sourceFile, 0}, element, "no such joint in the model");
    if (axis < 0 || axis > 5)
        throw ModelError(j->where, element, "axis " + std::to_string(axis) + " is not in 0..5 (rotation1..translation3)");
    TransformAxisSpec& t = j->transform[axis];
    const SourceLocation& where = either(t.function.where, either(t.where, j->where));
    const std::string what = std::string(kAxisNames[axis]) + " function";
    const FunctionSpec changed = withKnots(t.function, knots, where, element, what);
    const std::shared_ptr<ScalarFunction>& built = m.jointFunctions.at(joint)[axis];
    if (!built)
        throw ModelError(where, element,
                         what + ": is a constant of the built joint (no coordinate, or a constant value), folded "
                                "into its mobilizer; build a new Model from the changed spec instead");
    refitInPlace(m, *built, t.function, changed, where, element, what);
    t.function = changed;
}

void setCouplingFunctionKnots(Model& model, const std::string& coupling, const FunctionKnots& knots) {
    Model::Impl& m = model.updImpl();
    CouplingSpec* c = nullptr;
    for (auto& cs : m.spec.couplings)
        if (cs.name == coupling) c = &cs;
    const std::string element = "coupling '" + coupling + "'";
    if (!c) throw ModelError(SourceLocation{m.spec.sourceFile, 0}, element, "no such coupling in the model");
    const SourceLocation& where = either(c->function.where, c->where);
    const FunctionSpec changed = withKnots(c->function, knots, where, element, "function");
    auto it = m.couplingFunctions.find(coupling);
    if (it == m.couplingFunctions.end())
        throw ModelError(where, element,
                         "function: is a constant of the built model; build a new Model from the changed spec instead");
    refitInPlace(m, *it->second, c->function, changed, where, element, "function");
    c->function = changed;
}

}  // namespace sinew

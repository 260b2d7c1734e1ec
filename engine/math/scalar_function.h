// Scalar functions of one variable, built from FunctionSpec.
//
// These are plain C++ (no Simbody), so the path code evaluates them without the
// virtual-plus-Array_ overhead of SimTK::Function; engine/model wraps them as
// SimTK::Function for function-based mobilizers.
#pragma once

#include <memory>

#include "spec/model_spec.h"

namespace sinew {

class ScalarFunction {
public:
    virtual ~ScalarFunction() = default;
    virtual double value(double x) const = 0;
    /// d^order f / dx^order, order >= 1.
    virtual double derivative(double x, int order) const = 0;
    /// True if the value never changes with x.
    virtual bool isConstant() const { return false; }
    /// Fits the function again, in place, to `spec`: of the kind it was built
    /// from (makeFunction) with as many knots (or coefficients). Everything that
    /// shares this object (a composed joint function, a mobilizer's adapter)
    /// then evaluates the new function, exactly as one made by makeFunction(spec).
    /// Returns false and changes nothing for another kind or size. Not while
    /// the function is being evaluated (engine/model/joint_function_parameters.h).
    /// @pre spec is valid (validateModelSpec's checkFunction).
    /// @throws std::invalid_argument as makeFunction would (a singular natural spline), changing nothing.
    virtual bool refit(const FunctionSpec& spec) { (void)spec; return false; }
};

/// @pre spec is valid (validateModelSpec).
std::unique_ptr<ScalarFunction> makeFunction(const FunctionSpec& spec);

/// f(x) = v.
std::unique_ptr<ScalarFunction> makeConstant(double v);

/// outer(inner(x)): a function of a coordinate that is itself coupled to another.
std::unique_ptr<ScalarFunction> compose(std::shared_ptr<const ScalarFunction> outer,
                                        std::shared_ptr<const ScalarFunction> inner);

/// True if the spec is Linear with slope 1 and intercept 0.
bool isIdentity(const FunctionSpec& spec);
/// True if the spec's value does not depend on its argument.
bool isConstantSpec(const FunctionSpec& spec);

}  // namespace sinew

// OpenSim functions as FunctionSpecs.
#pragma once

#include "xml_values.h"

namespace sinew::osim {

/// The function element held by `holder`: a child whose tag is a function type,
/// looking inside a <function> wrapper (the 3.x layout); nullptr if none.
const XMLElement* findFunction(const XMLElement* holder);

/// Reads Constant, LinearFunction, SimmSpline, NaturalCubicSpline (OpenSim
/// evaluates it as a SimmSpline), PiecewiseLinearFunction, MultiplierFunction,
/// PolynomialFunction. Any other type is an error naming it.
FunctionSpec readFunction(Context& ctx, const XMLElement* function, const std::string& element);

}  // namespace sinew::osim

#include "osim_functions.h"

#include <cstring>

namespace sinew::osim {
namespace {

const char* const kFunctionTypes[] = {"Constant",           "LinearFunction",          "SimmSpline",
                                      "NaturalCubicSpline", "PiecewiseLinearFunction", "MultiplierFunction",
                                      "PolynomialFunction", "GCVSpline",               "StepFunction",
                                      "PiecewiseConstantFunction", "Sine", "FunctionAdapter"};

bool isFunctionType(const char* tag) {
    for (const char* t : kFunctionTypes)
        if (std::strcmp(t, tag) == 0) return true;
    return false;
}

// Knots of a spline-like function: <x> and <y>, equally many (also checked by
// validation, but here the line is the function's own).
void knots(Context& ctx, const XMLElement* f, const std::string& element, FunctionSpec& out) {
    const std::string what = element + " " + describe(f);
    readNumbers(ctx, child(f, "x"), what, out.x);
    readNumbers(ctx, child(f, "y"), what, out.y);
    if (!child(f, "x") || !child(f, "y"))
        ctx.error(f, element, std::string(f->Name()) + " needs <x> and <y>");
    else if (out.x.size() != out.y.size())
        ctx.error(f, element, std::string(f->Name()) + " has " + std::to_string(out.x.size()) + " x values but " +
                                  std::to_string(out.y.size()) + " y values");
}

}  // namespace

const XMLElement* findFunction(const XMLElement* holder) {
    for (const XMLElement* c = holder ? holder->FirstChildElement() : nullptr; c; c = c->NextSiblingElement()) {
        if (isFunctionType(c->Name())) return c;
        if (std::strcmp(c->Name(), "function") == 0) return findFunction(c);
    }
    return nullptr;
}

FunctionSpec readFunction(Context& ctx, const XMLElement* f, const std::string& element) {
    FunctionSpec out;
    out.where = ctx.at(f);
    const std::string type = f->Name();
    if (type == "Constant") {
        out = FunctionSpec::constant(childNumber(ctx, f, "value", element, 0.0));
    } else if (type == "LinearFunction") {
        std::vector<double> c;
        readNumbers(ctx, child(f, "coefficients"), element, c);
        if (c.size() != 2)
            ctx.error(f, element, "LinearFunction needs 2 coefficients (slope, intercept), got " + std::to_string(c.size()));
        else
            out = FunctionSpec::linear(c[0], c[1]);
    } else if (type == "SimmSpline" || type == "NaturalCubicSpline") {
        // OpenSim reads NaturalCubicSpline as a SimmSpline (its XML converter
        // replaces the type), so both are evaluated by the same algorithm.
        out.kind = FunctionKind::Spline;
        knots(ctx, f, element, out);
    } else if (type == "PiecewiseLinearFunction") {
        out.kind = FunctionKind::PiecewiseLinear;
        knots(ctx, f, element, out);
    } else if (type == "GCVSpline") {
        // OpenSim fits SimTK::SplineFitter::fitFromErrorVariance(2 half_order - 1, x, y,
        // error_variance); at error variance 0 that is the interpolating natural spline.
        out.kind = FunctionKind::NaturalSpline;
        knots(ctx, f, element, out);
        out.degree = 2 * static_cast<int>(childNumber(ctx, f, "half_order", element, 3)) - 1;
        if (childNumber(ctx, f, "error_variance", element, 0.0) != 0.0)
            ctx.error(f, element,
                      "GCVSpline with a non-zero error_variance (a smoothing spline) is not supported; only the "
                      "interpolating one (error_variance 0)");
    } else if (type == "PolynomialFunction") {
        out.kind = FunctionKind::Polynomial;
        readNumbers(ctx, child(f, "coefficients"), element, out.coefficients);
    } else if (type == "MultiplierFunction") {
        const XMLElement* inner = findFunction(f);
        if (!inner) {
            ctx.error(f, element, "MultiplierFunction has no inner function");
        } else {
            out = FunctionSpec::multiplier(childNumber(ctx, f, "scale", element, 1.0), readFunction(ctx, inner, element));
        }
    } else {
        ctx.error(f, element, "function type " + type + " is not supported (supported: Constant, LinearFunction, "
                                                         "SimmSpline, NaturalCubicSpline, GCVSpline, "
                                                         "PiecewiseLinearFunction, MultiplierFunction, PolynomialFunction)");
    }
    out.where = ctx.at(f);
    return out;
}

}  // namespace sinew::osim

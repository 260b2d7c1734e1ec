// Joint-function knots changed in place on a built Model, without rebuilding
// its Simbody system: the splines of spatial-function joints, of couplings
// (and so of the driven frames and followers they move).
//
// Contract of every in-place parameter change (here, muscle_parameters.h and
// path_parameters.h). A Model is read-only while it is evaluated, and may be
// shared by threads then; a change is a non-const call between evaluations,
// never while any thread evaluates the Model. It checks the new values as the
// model readers do (validateModelSpec) and throws ModelError naming the
// element, changing nothing, if they are bad or would change the model's
// structure (counts, names, kinds; such a change needs a new Model). On
// success the built model evaluates exactly what a Model built from the
// changed spec would (tests/engine/parameter_change_test.cpp compares them),
// Model::spec() holds the new values (so writers and surgery diffs see them),
// and Model::parameterVersion() has grown: a GeometryWorkspace made before
// realizes its pose again at its next evaluation, and any other State of the
// Model must be realized again from Stage::Position (setting its q does that).
#pragma once

#include <string>
#include <vector>

#include "spec/model_spec.h"

namespace sinew {

class Model;

/// New knots of a function of the kind Spline, PiecewiseLinear or
/// NaturalSpline (or a Multiplier of one): as many as it has.
struct FunctionKnots {
    std::vector<double> x;  ///< empty: keep the function's x
    std::vector<double> y;
};

/// `function` with its knots replaced. Throws ModelError at `where` for
/// `element` (what: e.g. "rotation1 function") if it has no knots, if the
/// counts differ, or if the result fails validateModelSpec's function checks
/// (non-finite values, x not strictly increasing).
FunctionSpec withKnots(const FunctionSpec& function, const FunctionKnots& knots, const SourceLocation& where,
                       const std::string& element, const std::string& what);

/// Changes the knots of axis `axis` (0-2 rotation1..3, 3-5 translation1..3)
/// of `joint`'s spatial function. Throws ModelError for an unknown joint, an
/// axis outside 0..5, bad knots (withKnots), an axis the builder folded into
/// its mobilizer as a constant, or knots that would make it constant.
void setJointFunctionKnots(Model& model, const std::string& joint, int axis, const FunctionKnots& knots);

/// Changes the knots of coupling `coupling`'s function (dependent =
/// f(independent)). Throws ModelError as setJointFunctionKnots does.
void setCouplingFunctionKnots(Model& model, const std::string& coupling, const FunctionKnots& knots);

}  // namespace sinew

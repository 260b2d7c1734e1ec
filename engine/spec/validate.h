// The one place that knows what a valid ModelSpec is.
#pragma once

#include "spec/model_error.h"
#include "spec/model_spec.h"

namespace sinew {

/// Checks every rule of docs/model-format.md that can be checked on plain data:
/// names (non-empty, unique, references resolve), the joint tree (each segment
/// the child of exactly one joint, no cycle, everything reaches ground),
/// functions, coordinate ranges, couplings, muscle parameters and paths,
/// landmarks, markers and groups.
///
/// Every problem is collected in one pass, located by the element's `where`
/// (MuscleSpec::parameterWhere for parameters), then all are thrown together.
/// Angles in messages are shown in degrees, since that is what files hold.
/// @throws ModelError listing every problem found.
void validateModelSpec(const ModelSpec& spec);

/// The checks validateModelSpec makes of one function (finite values, knots
/// strictly increasing, sizes, ...), for code that builds functions outside a
/// model (muscle models given curves in code). Adds "what: reason" lines for
/// `element` at the function's location, or at `owner` when it has none.
void checkFunction(const FunctionSpec& f, const std::string& element, const std::string& what,
                   const SourceLocation& owner, DiagnosticList& out);

/// The checks validateModelSpec makes of one muscle parameter (a known name,
/// finite, its sign or range), for code that changes a parameter of a built
/// model (engine/muscle/muscle_parameters.h). Adds one line for `element` at `where`.
void checkMuscleParameter(const std::string& key, double value, const SourceLocation& where,
                          const std::string& element, DiagnosticList& out);

}  // namespace sinew

// The osim plugin's entry: an OpenSim model file read into a ModelSpec.
#pragma once

#include <ostream>
#include <string>

#include "spec/diagnostics.h"
#include "spec/model_spec.h"

namespace sinew::osim {

/// Reads and validates an .osim file (4.x layout with sockets, or the 2.x/3.x
/// layout with joints inside bodies). What is read but not used goes to
/// `diagnostics` (each with file, line and element, once the file is read) and
/// to ModelSpec::importWarnings (as "line N: ELEMENT: MESSAGE"); nothing is
/// written to stderr but by the policy.
/// @throws ModelError with every problem found, each naming file, line and element.
ModelSpec readModel(const std::string& path, const DiagnosticPolicy& diagnostics = {});

/// Writes `spec` as an OpenSim 4.x model (docs/osim.md, "Writing .osim"): what
/// readModel reads back as the same kinematics and paths.
/// @throws ModelError naming every element OpenSim's vocabulary cannot hold
///   (nothing is written then: call it inside writeFileAtomically).
void writeModel(const ModelSpec& spec, std::ostream& out);

}  // namespace sinew::osim

// readInverseDynamicsSetup (engine/inverse/inverse_dynamics.h): OpenSim's
// InverseDynamicsTool setup, 2.x/3.x and 4.x layouts (OpenSim/Tools/InverseDynamicsTool.cpp).
#include "inverse/inverse_dynamics.h"

#include <cmath>

#include "setup/setup_document.h"
#include "xml_values.h"

namespace sinew {

InverseDynamicsSetup readInverseDynamicsSetup(const std::string& path, const DiagnosticPolicy& diagnostics) {
    using namespace osim;
    SetupDocument d;
    openSetupDocument(path, "InverseDynamicsTool setup", "InverseDynamicsTool", d);
    const XMLElement* tool = d.top;
    InverseDynamicsSetup s;
    s.file = path;
    s.line = tool->GetLineNum();
    s.modelFile = setupPath(path, childText(tool, "model_file"));
    s.coordinatesFile = setupPath(path, childText(tool, "coordinates_file"));
    s.externalLoadsFile = setupPath(path, childText(tool, "external_loads_file"));
    s.outputGenForceFile = childText(tool, "output_gen_force_file");
    const std::string results = childText(tool, "results_directory");
    s.resultsDirectory = setupPath(path, results.empty() ? "." : results);
    Context ctx(path);
    s.lowpassCutoff = childNumber(ctx, tool, "lowpass_cutoff_frequency_for_coordinates",
                                  "lowpass_cutoff_frequency_for_coordinates", -1.0);
    if (const XMLElement* range = child(tool, "time_range")) {
        std::vector<double> t;
        // OpenSim writes infinite ends as "-Inf"/"Inf" in 4.x defaults.
        const std::vector<std::string> w = words(textOf(range));
        for (const std::string& v : w) {
            if (v == "Inf" || v == "inf" || v == "Infinity" || v == "infinity") t.push_back(INFINITY);
            else if (v == "-Inf" || v == "-inf" || v == "-Infinity" || v == "-infinity") t.push_back(-INFINITY);
            else {
                char* end = nullptr;
                const double x = std::strtod(v.c_str(), &end);
                if (end == v.c_str() || *end != '\0' || std::isnan(x)) {
                    ctx.error(range, "time_range", "'" + v + "' is not a number");
                    break;
                }
                t.push_back(x);
            }
        }
        if (t.size() == 2 && !(t[0] <= t[1])) ctx.error(range, "time_range", "the start is after the end");
        else if (t.size() != 2 && !w.empty()) ctx.error(range, "time_range", "expected two times (start end)");
        if (t.size() == 2) {
            s.startTime = t[0];
            s.endTime = t[1];
        }
    }
    s.forcesToExclude = words(childText(tool, "forces_to_exclude"));
    const std::string kinematicsCutoff = childText(tool, "external_loads_model_kinematics_file");
    ctx.throwIfErrors();
    if (!kinematicsCutoff.empty() && kinematicsCutoff != "Unassigned")
        diagnostics.warning({path, child(tool, "external_loads_model_kinematics_file")->GetLineNum()},
                            "external_loads_model_kinematics_file", "ignored (OpenSim 2.x/3.x only)");
    return s;
}

}  // namespace sinew

// readExternalLoads (engine/motion/external_loads.h): OpenSim's ExternalLoads
// XML, 2.x/3.x and 4.x layouts (the same element names; OpenSim/Simulation/Model/
// ExternalLoads.cpp, ExternalForce.cpp).
#include "motion/external_loads.h"

#include "setup/setup_document.h"
#include "xml_values.h"

namespace sinew {

ExternalLoads readExternalLoads(const std::string& xmlPath, const DiagnosticPolicy& diagnostics) {
    using namespace osim;
    SetupDocument d;
    openSetupDocument(xmlPath, "ExternalLoads file", "ExternalLoads", d);
    const XMLElement* loads = d.top;
    const XMLElement* dataElement = child(loads, "datafile");
    const std::string dataFile = setupPath(xmlPath, childText(loads, "datafile"));
    if (dataFile.empty())
        throw ModelError({xmlPath, dataElement ? dataElement->GetLineNum() : loads->GetLineNum()}, describe(loads),
                         "no <datafile>: the data file of the forces must be named");
    const std::string kinematics = childText(loads, "external_loads_model_kinematics_file");
    if (!kinematics.empty() && kinematics != "Unassigned")
        diagnostics.warning({xmlPath, child(loads, "external_loads_model_kinematics_file")->GetLineNum()},
                            "external_loads_model_kinematics_file",
                            "ignored: points are applied as the file gives them, in their point_expressed_in_body");

    std::vector<ExternalForceSpec> forces;
    const XMLElement* objects = child(loads, "objects");
    for (const XMLElement* e = objects ? objects->FirstChildElement() : nullptr; e; e = e->NextSiblingElement()) {
        const SourceLocation at{xmlPath, e->GetLineNum()};
        if (std::string(e->Name()) != "ExternalForce") {
            diagnostics.warning(at, describe(e), "not an ExternalForce: ignored");
            continue;
        }
        const std::string disabled = childText(e, "isDisabled");
        if (disabled == "true") {
            diagnostics.warning(at, describe(e), "is disabled (isDisabled): not applied");
            continue;
        }
        ExternalForceSpec f;
        f.name = nameOf(e);
        f.where = at;
        f.appliedToBody = lastComponent(childText(e, "applied_to_body"));
        if (f.appliedToBody.empty())
            throw ModelError(at, describe(e), "no <applied_to_body>");
        const auto frame = [&](const char* tag) {
            const std::string v = lastComponent(childText(e, tag));
            return v.empty() || v == "Unassigned" ? std::string("ground") : v;
        };
        f.forceExpressedIn = frame("force_expressed_in_body");
        f.pointExpressedIn = frame("point_expressed_in_body");
        const auto identifier = [&](const char* tag) {
            const std::string v = childText(e, tag);
            return v == "Unassigned" ? std::string() : v;
        };
        f.forceIdentifier = identifier("force_identifier");
        f.pointIdentifier = identifier("point_identifier");
        f.torqueIdentifier = identifier("torque_identifier");
        forces.push_back(std::move(f));
    }
    if (forces.empty())
        throw ModelError({xmlPath, loads->GetLineNum()}, describe(loads), "holds no (enabled) ExternalForce");
    MotionTable data = readMotionFile(dataFile, diagnostics);
    return ExternalLoads(xmlPath, std::move(forces), std::move(data), {xmlPath, dataElement->GetLineNum()});
}

}  // namespace sinew

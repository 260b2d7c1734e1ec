// readInverseKinematicsSetup (engine/inverse/inverse_kinematics_setup.h): OpenSim's
// InverseKinematicsTool XML (OpenSim/Tools/InverseKinematicsTool.cpp, IKTaskSet,
// IKMarkerTask, IKCoordinateTask) into a plain struct.
#include <cstring>
#include <limits>
#include <memory>

#include <tinyxml2.h>

#include "inverse/inverse_kinematics_setup.h"
#include "util/xml_text.h"
#include "xml_values.h"

namespace sinew {
namespace {

using osim::child;
using osim::childText;
using osim::Context;
using osim::describe;
using osim::nameOf;
using osim::textOf;
using tinyxml2::XMLElement;

// OpenSim's "Unassigned" and an empty text both mean no file.
std::string relativeTo(const std::string& setup, const std::string& name) {
    if (name.empty() || name == "Unassigned") return "";
    if (name[0] == '/') return name;
    const size_t slash = setup.rfind('/');
    return slash == std::string::npos ? name : setup.substr(0, slash + 1) + name;
}

struct Document {
    std::string path;
    std::unique_ptr<tinyxml2::XMLDocument> doc = std::make_unique<tinyxml2::XMLDocument>();
    std::unique_ptr<Context> ctx;
};

void load(Document& d, const std::string& path, const std::string& kind) {
    d.path = path;
    const XmlText xml = readXmlText(path, kind);
    d.doc->Parse(xml.text.c_str(), xml.text.size());
    if (d.doc->Error()) throw ModelError({path, d.doc->ErrorLineNum()}, "", std::string("malformed XML: ") + d.doc->ErrorName());
    d.ctx = std::make_unique<Context>(path);
}

// IKMarkerTask and IKCoordinateTask of an IKTaskSet's <objects>.
void readTasks(Context& ctx, const XMLElement* set, InverseKinematicsSetup& setup) {
    const XMLElement* objects = child(set, "objects");
    if (!objects) objects = set;  // tolerate tasks directly in the set
    for (const XMLElement* e = objects->FirstChildElement(); e; e = e->NextSiblingElement()) {
        const bool marker = std::strcmp(e->Name(), "IKMarkerTask") == 0;
        const bool coordinate = std::strcmp(e->Name(), "IKCoordinateTask") == 0;
        const std::string element = describe(e);
        if (!marker && !coordinate) {
            ctx.warn(e->GetLineNum(), element, "not an IKMarkerTask or IKCoordinateTask; ignored");
            continue;
        }
        if (nameOf(e).empty()) {
            ctx.error(e, element, "the task has no name");
            continue;
        }
        if (marker) setup.hasMarkerTasks = true;
        if (!osim::childFlag(ctx, e, "apply", element, true)) continue;
        const double weight = osim::childNumber(ctx, e, "weight", element, 1.0);
        if (!(weight >= 0)) ctx.error(child(e, "weight"), element, "weight must be >= 0");
        const SourceLocation where = ctx.at(e);
        if (marker) {
            setup.markerTasks.push_back({nameOf(e), weight, where});
            continue;
        }
        IKCoordinateTask task;
        task.coordinate = nameOf(e);
        task.weight = weight;
        task.where = where;
        task.value = osim::childNumber(ctx, e, "value", element, 0.0);
        const std::string type = childText(e, "value_type");
        if (type.empty() || type == "default_value") {
            task.valueType = IKCoordinateTask::ValueType::DefaultValue;
        } else if (type == "manual_value") {
            task.valueType = IKCoordinateTask::ValueType::ManualValue;
        } else if (type == "from_file") {
            task.valueType = IKCoordinateTask::ValueType::FromFile;
        } else {
            ctx.error(child(e, "value_type"), element,
                      "value_type must be default_value, manual_value or from_file, got '" + type + "'");
        }
        // 2.x files said <from_file>true</from_file> instead.
        if (child(e, "from_file") && osim::childFlag(ctx, e, "from_file", element, false))
            task.valueType = IKCoordinateTask::ValueType::FromFile;
        setup.coordinateTasks.push_back(task);
    }
}

}  // namespace

InverseKinematicsSetup readInverseKinematicsSetup(const std::string& path, const DiagnosticPolicy& diagnostics) {
    Document d;
    load(d, path, "InverseKinematicsTool setup");
    Context& ctx = *d.ctx;
    const XMLElement* root = d.doc->RootElement();
    const XMLElement* tool = nullptr;
    if (root && std::strcmp(root->Name(), "InverseKinematicsTool") == 0) tool = root;
    else if (root && std::strcmp(root->Name(), "OpenSimDocument") == 0) tool = child(root, "InverseKinematicsTool");
    if (!tool)
        throw ModelError({path, root ? root->GetLineNum() : 1}, "",
                         "not an InverseKinematicsTool setup: expected <OpenSimDocument> holding an "
                         "<InverseKinematicsTool>");
    InverseKinematicsSetup setup;
    setup.file = path;
    setup.name = nameOf(tool);
    const std::string toolName = describe(tool);

    // The trial's properties are the tool's own (3.x and 4.x); the 2.x IKTool
    // kept them in its first <IKTrialSet> trial.
    const XMLElement* trial = tool;
    if (!child(tool, "marker_file"))
        if (const XMLElement* set = child(tool, "IKTrialSet"))
            if (const XMLElement* t = child(child(set, "objects"), "IKTrial")) trial = t;

    const auto file = [&](const XMLElement* parent, const char* tag, std::string& out, SourceLocation* where) {
        const XMLElement* e = child(parent, tag);
        if (!e) return;
        out = relativeTo(path, textOf(e));
        if (where) *where = ctx.at(e);
    };
    file(tool, "model_file", setup.modelFile, &setup.modelFileWhere);
    file(trial, "marker_file", setup.markerFile, &setup.markerFileWhere);
    file(trial, "coordinate_file", setup.coordinateFile, &setup.coordinateFileWhere);
    file(trial, "output_motion_file", setup.outputMotionFile, nullptr);
    setup.accuracy = osim::childNumber(ctx, tool, "accuracy", toolName, setup.accuracy);
    // "Infinity" (constraints enforced) is OpenSim's usual value here.
    const std::string weight = childText(tool, "constraint_weight");
    if (weight == "Infinity" || weight == "inf" || weight == "Inf")
        setup.constraintWeight = std::numeric_limits<double>::infinity();
    else
        setup.constraintWeight = osim::childNumber(ctx, tool, "constraint_weight", toolName, 0.0);
    if (const XMLElement* range = child(trial, "time_range")) {
        std::vector<double> t;
        setup.timeRangeWhere = ctx.at(range);
        if (osim::readNumbers(ctx, range, toolName + ": time_range", t)) {
            if (t.size() != 2 || !(t[0] <= t[1]))
                ctx.error(range, toolName, "time_range must be two times, start <= end, got '" + textOf(range) + "'");
            else {
                setup.hasTimeRange = true;
                setup.startTime = t[0];
                setup.endTime = t[1];
            }
        }
    }

    if (const XMLElement* set = child(tool, "IKTaskSet")) {
        if (const char* other = set->Attribute("file")) {
            // <IKTaskSet file="tasks.xml"/>: the set lives in its own document.
            Document tasks;
            load(tasks, relativeTo(path, other), "IKTaskSet");
            const XMLElement* r = tasks.doc->RootElement();
            const XMLElement* s = r && std::strcmp(r->Name(), "IKTaskSet") == 0 ? r : child(r, "IKTaskSet");
            if (!s)
                throw ModelError({tasks.path, r ? r->GetLineNum() : 1}, "", "no <IKTaskSet> in the file");
            readTasks(*tasks.ctx, s, setup);
            tasks.ctx->throwIfErrors();
            for (const Diagnostic& w : tasks.ctx->warnings()) diagnostics.warning(w);
        } else {
            readTasks(ctx, set, setup);
        }
    }
    ctx.throwIfErrors();
    for (const Diagnostic& w : ctx.warnings()) diagnostics.warning(w);
    return setup;
}

}  // namespace sinew

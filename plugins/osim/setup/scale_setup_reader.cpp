// OpenSim's ScaleTool setup (OpenSim/Tools/ScaleTool.h, GenericModelMaker.h,
// ModelScaler.h, MarkerPlacer.h): the properties Sinew's scaling uses. The
// 2.x/3.x files (Version 20302, as subject01_Setup_Scale.xml) and the 4.x ones
// name and nest these alike.
#include <ostream>

#include "scaling/scale_setup.h"
#include "setup_document.h"

namespace sinew {

using namespace osim;

bool isUnassignedFile(const std::string& name) { return name.empty() || name == "Unassigned"; }

std::string resolveRelativeTo(const std::string& setupFile, const std::string& name) {
    if (name.empty() || name[0] == '/') return name;
    const size_t slash = setupFile.find_last_of('/');
    return slash == std::string::npos ? name : setupFile.substr(0, slash + 1) + name;
}

namespace {

// A file property: "" for none ("Unassigned"), else resolved from the setup's folder.
std::string fileProperty(const Context& ctx, const XMLElement* parent, const char* tag, SourceLocation* where) {
    const XMLElement* e = child(parent, tag);
    if (where && e) *where = ctx.at(e);
    const std::string name = textOf(e);
    return isUnassignedFile(name) ? "" : resolveRelativeTo(ctx.file(), name);
}

// An output name: kept as given ("" for none); Sinew writes into --out.
std::string outputName(const XMLElement* parent, const char* tag) {
    const std::string name = childText(parent, tag);
    return isUnassignedFile(name) ? "" : name;
}

bool readTimeRange(Context& ctx, const XMLElement* parent, const std::string& element, std::array<double, 2>& range,
                   SourceLocation& where) {
    const XMLElement* e = child(parent, "time_range");
    if (!e) return false;
    where = ctx.at(e);
    std::vector<double> v;
    if (!readNumbers(ctx, e, element, v)) return false;
    if (v.size() != 2) {
        ctx.error(e, element, "<time_range>: expected 2 numbers (start and end, s), got " + std::to_string(v.size()));
        return false;
    }
    if (v[0] > v[1]) {
        ctx.error(e, element, "<time_range>: the start (" + std::to_string(v[0]) + " s) is after the end (" +
                                  std::to_string(v[1]) + " s)");
        return false;
    }
    range = {v[0], v[1]};
    return true;
}

ScaleMeasurement readMeasurement(Context& ctx, const XMLElement* e) {
    ScaleMeasurement m;
    const std::string element = describe(e);
    m.name = nameOf(e);
    m.where = ctx.at(e);
    m.apply = childFlag(ctx, e, "apply", element, true);
    for (const XMLElement* p : setItems(e, "MarkerPairSet", "MarkerPair")) {
        const std::vector<std::string> names = words(childText(p, "markers"));
        if (names.size() != 2) {
            ctx.error(child(p, "markers") ? child(p, "markers") : p, element,
                      "<MarkerPair>: <markers> must name two markers, got " + std::to_string(names.size()));
            continue;
        }
        m.markerPairs.push_back({names[0], names[1], ctx.at(p)});
    }
    for (const XMLElement* b : setItems(e, "BodyScaleSet", "BodyScale")) {
        ScaleMeasurement::Body body;
        body.segment = nameOf(b);
        body.where = ctx.at(b);
        body.axes = {false, false, false};
        const XMLElement* axes = child(b, "axes");
        // OpenSim's BodyScale default: all three axes.
        const std::vector<std::string> names = axes ? words(textOf(axes)) : std::vector<std::string>{"X", "Y", "Z"};
        for (const std::string& a : names) {
            if (a == "X" || a == "x") body.axes[0] = true;
            else if (a == "Y" || a == "y") body.axes[1] = true;
            else if (a == "Z" || a == "z") body.axes[2] = true;
            else ctx.error(axes, describe(b) + " of " + element, "<axes>: expected X, Y or Z, got '" + a + "'");
        }
        if (body.segment.empty()) ctx.error(b, element, "a <BodyScale> needs the name of the body it scales");
        m.bodies.push_back(std::move(body));
    }
    return m;
}

void readScaler(Context& ctx, const XMLElement* e, ModelScalerSetup& s) {
    const std::string element = describe(e);
    s.where = ctx.at(e);
    s.apply = childFlag(ctx, e, "apply", element, true);
    if (const XMLElement* order = child(e, "scaling_order")) {
        s.scalingOrder = words(textOf(order));
        for (const std::string& w : s.scalingOrder)
            if (w != "measurements" && w != "manualScale")
                ctx.error(order, element,
                          "<scaling_order>: expected 'measurements' or 'manualScale', got '" + w + "'");
    }
    for (const XMLElement* m : setItems(e, "MeasurementSet", "Measurement")) s.measurements.push_back(readMeasurement(ctx, m));
    if (const XMLElement* set = child(e, "MeasurementSet"))
        if (set->Attribute("file"))
            ctx.error(set, element, "<MeasurementSet file=...>: measurement sets in another file are not supported; "
                                    "copy them into the setup");
    for (const XMLElement* m : setItems(e, "ScaleSet", "Scale")) {
        ManualScale scale;
        const std::string what = describe(m) + " of " + element;
        scale.where = ctx.at(m);
        scale.segment = childText(m, "segment");
        if (scale.segment.empty()) ctx.error(m, what, "a <Scale> needs a <segment>");
        if (!child(m, "scales")) ctx.error(m, what, "a <Scale> needs <scales> (three factors)");
        scale.factors = childVec3(ctx, m, "scales", what, {1, 1, 1});
        scale.apply = childFlag(ctx, m, "apply", what, true);
        s.manualScales.push_back(std::move(scale));
    }
    s.markerFile = fileProperty(ctx, e, "marker_file", &s.markerFileWhere);
    s.hasTimeRange = readTimeRange(ctx, e, element, s.timeRange, s.timeRangeWhere);
    s.preserveMassDistribution = childFlag(ctx, e, "preserve_mass_distribution", element, false);
    s.outputModelFile = outputName(e, "output_model_file");
    s.outputScaleFile = outputName(e, "output_scale_file");
}

void readPlacer(Context& ctx, const XMLElement* e, MarkerPlacerSetup& p) {
    const std::string element = describe(e);
    p.where = ctx.at(e);
    p.apply = childFlag(ctx, e, "apply", element, true);
    for (const XMLElement* t : setItems(e, "IKTaskSet", nullptr)) {
        const std::string what = describe(t);
        const std::string type = t->Name();
        // What both kinds of IKTask have: OpenSim's IKTask (name, apply, weight).
        auto common = [&](auto& task) {
            task.where = ctx.at(t);
            task.apply = childFlag(ctx, t, "apply", what, true);
            task.weight = childNumber(ctx, t, "weight", what, 1.0);
            if (task.weight < 0) ctx.error(child(t, "weight"), what, "<weight> must be >= 0");
        };
        if (type == "IKMarkerTask") {
            MarkerTask task;
            task.marker = nameOf(t);
            common(task);
            p.markerTasks.push_back(std::move(task));
        } else if (type == "IKCoordinateTask") {
            CoordinateTask task;
            task.coordinate = nameOf(t);
            common(task);
            const std::string valueType = childText(t, "value_type");
            if (valueType.empty() || valueType == "default_value") task.valueType = CoordinateTask::Value::Default;
            else if (valueType == "manual_value") task.valueType = CoordinateTask::Value::Manual;
            else if (valueType == "from_file") task.valueType = CoordinateTask::Value::FromFile;
            else
                ctx.error(child(t, "value_type"), what,
                          "<value_type>: expected default_value, manual_value or from_file, got '" + valueType + "'");
            // 2.x/3.x files say <from_file> true|false instead.
            if (childFlag(ctx, t, "from_file", what, false)) task.valueType = CoordinateTask::Value::FromFile;
            task.value = childNumber(ctx, t, "value", what, 0.0);
            p.coordinateTasks.push_back(std::move(task));
        } else {
            ctx.warn(t->GetLineNum(), what, "not an IKMarkerTask or IKCoordinateTask: left out");
        }
    }
    p.markerFile = fileProperty(ctx, e, "marker_file", &p.markerFileWhere);
    p.coordinateFile = fileProperty(ctx, e, "coordinate_file", nullptr);
    p.hasTimeRange = readTimeRange(ctx, e, element, p.timeRange, p.timeRangeWhere);
    p.maxMarkerMovement = childNumber(ctx, e, "max_marker_movement", element, -1.0);
    p.outputMotionFile = outputName(e, "output_motion_file");
    p.outputModelFile = outputName(e, "output_model_file");
    p.outputMarkerFile = outputName(e, "output_marker_file");
}

}  // namespace

ScaleSetup readScaleSetup(const std::string& path, const DiagnosticPolicy& diagnostics) {
    SetupDocument d;
    openSetupDocument(path, "ScaleTool setup", "ScaleTool", d);
    Context& ctx = *d.ctx;
    const XMLElement* tool = d.top;
    const std::string element = describe(tool);
    ScaleSetup s;
    s.file = path;
    s.name = nameOf(tool);
    s.where = ctx.at(tool);
    s.mass = childNumber(ctx, tool, "mass", element, -1.0);
    s.height = childNumber(ctx, tool, "height", element, -1.0);
    s.age = childNumber(ctx, tool, "age", element, -1.0);
    s.notes = childText(tool, "notes");
    if (const XMLElement* maker = child(tool, "GenericModelMaker")) {
        s.modelFile = fileProperty(ctx, maker, "model_file", &s.modelFileWhere);
        s.markerSetFile = fileProperty(ctx, maker, "marker_set_file", &s.markerSetFileWhere);
    }
    // Absent, OpenSim's ScaleTool skips the step (isDefaultModelScaler, isDefaultMarkerPlacer).
    if (const XMLElement* scaler = child(tool, "ModelScaler")) readScaler(ctx, scaler, s.scaler);
    else s.scaler.apply = false;
    if (const XMLElement* placer = child(tool, "MarkerPlacer")) readPlacer(ctx, placer, s.placer);
    else s.placer.apply = false;
    ctx.throwIfErrors();
    reportWarnings(ctx, diagnostics);
    return s;
}

void writeScaleSet(const std::vector<SegmentScale>& scales, std::ostream& out) {
    // OpenSim prints these with its default 6 significant digits
    // (OutputReference/subject01_scaleSet_applied.xml); Sinew writes 17, so the
    // file reads back exactly.
    out.precision(17);
    out << "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n<OpenSimDocument Version=\"40000\">\n"
           "\t<ScaleSet name=\"ScaleSet\">\n\t\t<objects>\n";
    for (const SegmentScale& s : scales)
        out << "\t\t\t<Scale>\n\t\t\t\t<scales> " << s.factors[0] << " " << s.factors[1] << " " << s.factors[2]
            << "</scales>\n\t\t\t\t<segment>" << s.segment << "</segment>\n\t\t\t\t<apply>true</apply>\n\t\t\t</Scale>\n";
    out << "\t\t</objects>\n\t\t<groups />\n\t</ScaleSet>\n</OpenSimDocument>\n";
}

}  // namespace sinew

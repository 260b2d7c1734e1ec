// Sinew's YAML scale plan (docs/scale.md) into a ScaleSetup, the same content
// as OpenSim's ScaleTool setup. File names are relative to the plan's folder.
// Names (markers, bodies, coordinates) are checked against the model and the
// trials where they are used (engine/scaling).
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include <yaml-cpp/exceptions.h>

#include "scaling/scale_setup.h"
#include "spec/model_error.h"
#include "units.h"
#include "yaml_document.h"
#include "yaml_values.h"

namespace sinew {
namespace {

using yaml::Fields;
using yaml::Node;
using yaml::Problems;
using yaml::Value;

class PlanReader {
public:
    explicit PlanReader(Problems& problems) : problems_(problems) {}

    ScaleSetup read(const Node& root) {
        ScaleSetup s;
        s.file = problems_.file();
        s.where = {problems_.file(), 1};
        if (root.IsNull() || !root.IsMap()) {
            problems_.add(s.where, "", "expected a map starting with 'sinew_scale_plan: 1', got " +
                                           yaml::describe(root));
            return s;
        }
        const std::optional<Node> version = yaml::valueOf(root, "sinew_scale_plan");
        if (!version || !version->IsScalar() || version->Text() != "1") {
            problems_.add(version ? problems_.loc(version->Mark()) : s.where, "",
                          "sinew_scale_plan: expected the format version 1" +
                              (version ? ", got " + yaml::describe(*version) : std::string(" (the key is missing)")));
            return s;
        }
        const Fields f(problems_, Value{root, root.Mark(), "", root.Mark()}, "",
                       {"sinew_scale_plan", "name", "mass", "height", "model", "marker_set", "scaling", "placement"});
        f.optional("name", s.name);
        f.optional("mass", s.mass);
        f.optional("height", s.height);
        if (const Value* v = f.find("model")) s.modelFile = file(*v, "", &s.modelFileWhere);
        if (const Value* v = f.find("marker_set")) s.markerSetFile = file(*v, "", &s.markerSetFileWhere);
        if (const Value* v = f.find("scaling")) readScaling(*v, s.scaler);
        else s.scaler.apply = false;
        if (const Value* v = f.find("placement")) readPlacement(*v, s.placer);
        else s.placer.apply = false;
        return s;
    }

private:
    std::string file(const Value& v, const std::string& element, SourceLocation* where) {
        std::string name;
        if (!parse(problems_, v, element, name)) return "";
        if (where) *where = problems_.loc(v.mark);
        return resolveRelativeTo(problems_.file(), name);
    }

    bool timeRange(const Value& v, const std::string& element, std::array<double, 2>& out, SourceLocation& where) {
        where = problems_.loc(v.mark);
        if (!parse(problems_, v, element, out)) return false;
        if (out[0] > out[1]) {
            problems_.add(v.mark, element, "time_range: the start is after the end");
            return false;
        }
        return true;
    }

    void readScaling(const Value& v, ModelScalerSetup& s) {
        const std::string element = "scaling";
        s.where = problems_.loc(v.mark);
        const Fields f(problems_, yaml::ownElement(v), element,
                       {"order", "static_trial", "time_range", "preserve_mass_distribution", "measurements", "manual"});
        if (!f.ok()) return;
        if (const Value* o = f.find("order")) {
            std::vector<std::string> order;
            if (parse(problems_, *o, element, order)) {
                s.scalingOrder.clear();
                for (const std::string& w : order) {
                    if (w == "measurements") s.scalingOrder.push_back("measurements");
                    else if (w == "manual") s.scalingOrder.push_back("manualScale");
                    else problems_.add(o->mark, element, "order: expected 'measurements' or 'manual', got '" + w + "'");
                }
            }
        }
        if (const Value* t = f.find("static_trial")) s.markerFile = file(*t, element, &s.markerFileWhere);
        if (const Value* t = f.find("time_range")) s.hasTimeRange = timeRange(*t, element, s.timeRange, s.timeRangeWhere);
        f.optional("preserve_mass_distribution", s.preserveMassDistribution);
        if (const Value* list = f.find("measurements"))
            for (const Value& item : yaml::items(problems_, *list, element)) s.measurements.push_back(measurement(item));
        if (const Value* list = f.find("manual"))
            for (const Value& item : yaml::items(problems_, *list, element)) {
                ManualScale m;
                m.where = problems_.loc(item.mark);
                const Fields g(problems_, yaml::ownElement(item), "manual scale", {"segment", "factors"});
                if (!g.ok()) continue;
                g.required("segment", m.segment);
                g.required("factors", m.factors);
                s.manualScales.push_back(std::move(m));
            }
    }

    ScaleMeasurement measurement(const Value& v) {
        ScaleMeasurement m;
        m.where = problems_.loc(v.mark);
        const std::string name = v.node.IsMap() ? yaml::peekText(v.node, "name") : "";
        const std::string element = "measurement '" + name + "'";
        const Fields f(problems_, yaml::ownElement(v), element, {"name", "marker_pairs", "bodies", "axes", "apply"});
        if (!f.ok()) return m;
        f.required("name", m.name);
        f.optional("apply", m.apply);
        std::array<bool, 3> axes{true, true, true};
        if (const Value* a = f.find("axes")) {
            std::vector<std::string> names;
            if (parse(problems_, *a, element, names)) {
                axes = {false, false, false};
                for (const std::string& n : names) {
                    if (n == "X" || n == "x") axes[0] = true;
                    else if (n == "Y" || n == "y") axes[1] = true;
                    else if (n == "Z" || n == "z") axes[2] = true;
                    else problems_.add(a->mark, element, "axes: expected X, Y or Z, got '" + n + "'");
                }
            }
        }
        if (const Value* pairs = f.require("marker_pairs"))
            for (const Value& p : yaml::items(problems_, *pairs, element)) {
                std::vector<std::string> names;
                if (!parse(problems_, p, element, names)) continue;
                if (names.size() != 2) {
                    problems_.add(p.mark, element, p.path + ": a marker pair is two marker names, got " +
                                                       std::to_string(names.size()));
                    continue;
                }
                m.markerPairs.push_back({names[0], names[1], problems_.loc(p.mark)});
            }
        if (const Value* bodies = f.require("bodies")) {
            std::vector<std::string> names;
            if (parse(problems_, *bodies, element, names))
                for (const std::string& n : names) m.bodies.push_back({n, axes, problems_.loc(bodies->mark)});
        }
        return m;
    }

    void readPlacement(const Value& v, MarkerPlacerSetup& p) {
        const std::string element = "placement";
        p.where = problems_.loc(v.mark);
        const Fields f(problems_, yaml::ownElement(v), element,
                       {"static_trial", "time_range", "max_marker_movement", "marker_weights", "coordinates"});
        if (!f.ok()) return;
        if (const Value* t = f.find("static_trial")) p.markerFile = file(*t, element, &p.markerFileWhere);
        if (const Value* t = f.find("time_range")) p.hasTimeRange = timeRange(*t, element, p.timeRange, p.timeRangeWhere);
        f.optional("max_marker_movement", p.maxMarkerMovement);
        if (const Value* w = f.find("marker_weights")) {
            const Fields weights(problems_, yaml::ownElement(*w), "marker_weights", {});
            for (const auto& [marker, value] : weights.entries()) {
                MarkerTask t;
                t.marker = marker;
                t.where = problems_.loc(value.mark);
                if (parse(problems_, value, "marker_weights", t.weight) && t.weight < 0)
                    problems_.add(value.mark, "marker_weights", marker + ": a weight must be >= 0");
                p.markerTasks.push_back(std::move(t));
            }
        }
        if (const Value* list = f.find("coordinates"))
            for (const Value& item : yaml::items(problems_, *list, element)) {
                CoordinateTask t;
                t.where = problems_.loc(item.mark);
                const Fields g(problems_, yaml::ownElement(item), "coordinate task", {"coordinate", "weight", "value"});
                if (!g.ok()) continue;
                g.required("coordinate", t.coordinate);
                g.optional("weight", t.weight);
                if (const Value* value = g.find("value")) {
                    std::string text;
                    if (parse(problems_, *value, "coordinate task", text) && text != "default") {
                        double si = 0;
                        bool percent = false;
                        // An angle with its unit ("5 deg") or a length ("1 cm", bare metres).
                        std::string problem = yaml::parseAmount(text, yaml::Quantity::Angle, si, percent);
                        if (!problem.empty()) problem = yaml::parseAmount(text, yaml::Quantity::Length, si, percent);
                        if (!problem.empty() || percent)
                            problems_.add(value->mark, "coordinate task '" + t.coordinate + "'",
                                          "value: expected 'default', an angle ('5 deg') or a length ('1 cm'), got '" +
                                              text + "'");
                        t.valueType = CoordinateTask::Value::Manual;
                        t.value = si;
                    }
                }
                p.coordinateTasks.push_back(std::move(t));
            }
    }

    Problems& problems_;
};

}  // namespace

ScaleSetup readScalePlan(const std::string& path, const DiagnosticPolicy& diagnostics) {
    struct stat st;
    if (::stat(path.c_str(), &st) != 0 || S_ISDIR(st.st_mode) || ::access(path.c_str(), R_OK) != 0)
        throw ModelError(SourceLocation{path, 0}, "", "cannot open scale plan file (no such file or not readable)");
    yaml::Found found(path);
    Problems problems(path, found);
    ScaleSetup setup;
    try {
        yaml::Document document("a scale plan");
        yaml::DocumentProblem problem;
        if (document.load(path, problem)) setup = PlanReader(problems).read(document.root());
        else problems.add(problem.mark, "", problem.message);
    } catch (const YAML::BadFile&) {
        problems.add(SourceLocation{path, 0}, "", "cannot open scale plan file");
    } catch (const YAML::Exception& e) {
        problems.add(e.mark, "", "malformed YAML: " + e.msg);
    }
    if (!found.empty()) found.raise();
    return setup;
}

}  // namespace sinew

// Reads a surgery plan (docs/surgery-plans.md) into a SurgeryPlan, every
// amount converted to SI. Only the file's own rules are checked here (keys,
// types, units, values impossible in any model); names are resolved against
// the model in engine/surgery/surgery.cpp. The YAML itself, its guards, key
// checking, typed values and units are the YAML support library's (support/),
// which the model reader uses too; the engine does not link yaml-cpp.
#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include <yaml-cpp/exceptions.h>

#include "spec/model_error.h"
#include "surgery/surgery.h"
#include "yaml_document.h"
#include "yaml_values.h"

namespace sinew {
namespace {

using yaml::Fields;
using yaml::Node;
using yaml::Problems;
using yaml::Quantity;
using yaml::Value;

const std::vector<std::string> kOperations = {"lengthen_tendon", "shorten_tendon", "set",        "scale",
                                              "transfer",        "move_point",     "add_point",  "remove_point",
                                              "osteotomy"};

std::string joinNames(const std::vector<std::string>& names, const char* separator = ", ") {
    std::string s;
    for (const auto& n : names) s += (s.empty() ? "" : separator) + n;
    return s;
}

Quantity quantityOf(ParameterDimension d) {
    switch (d) {
        case ParameterDimension::Force: return Quantity::Force;
        case ParameterDimension::Length: return Quantity::Length;
        case ParameterDimension::Angle: return Quantity::Angle;
        case ParameterDimension::Time: return Quantity::Time;
        case ParameterDimension::PerTime: return Quantity::PerTime;
        case ParameterDimension::Dimensionless: return Quantity::Number;
    }
    return Quantity::Number;
}

std::string formatSI(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

std::string muscleList(const SurgeryOperation& op) { return joinNames(op.muscles); }

/// Reads one plan file, collecting every problem with its line.
class PlanReader {
public:
    explicit PlanReader(Problems& problems) : problems_(problems) {}

    SurgeryPlan read(const Node& root);

private:
    SourceLocation loc(const YAML::Mark& m) const { return problems_.loc(m); }

    SurgeryOperation readOperation(const Value& v, int index);
    bool text(const Value& v, const std::string& element, std::string& out);
    bool amount(const Value& v, const std::string& element, Quantity q, double& out, bool& percent,
                std::string* written = nullptr);
    bool vector3(const Value& v, const std::string& element, Quantity q, Vec3d& out);
    bool names(const Value& v, const std::string& element, std::vector<std::string>& out,
               std::vector<SourceLocation>& lines);
    bool target(const Fields& fields, const std::string& element, SurgeryOperation& op, const char* what);
    void viaPoints(const Value& v, const std::string& element, SurgeryOperation& op);

    Problems& problems_;
};

// A name: non-empty text without control characters.
bool PlanReader::text(const Value& v, const std::string& element, std::string& out) {
    if (!v.node.IsScalar() || v.node.Text().empty()) {
        problems_.add(v.mark, element, v.path + ": expected a name, got " + yaml::describe(v.node));
        return false;
    }
    out = v.node.Scalar();
    // As validateModelSpec refuses in a model: a NUL would cut the name short
    // where it is passed on as a C string, and the others do not print.
    for (const char ch : out)
        if (const auto c = static_cast<unsigned char>(ch); c < 0x20 || c == 0x7F) {
            char code[8];
            std::snprintf(code, sizeof code, "0x%02X", c);
            problems_.add(v.mark, element, v.path + ": a name cannot contain a control character, got " + code);
            return false;
        }
    return true;
}

bool PlanReader::amount(const Value& v, const std::string& element, Quantity q, double& out, bool& percent,
                        std::string* written) {
    if (!v.node.IsScalar()) {
        problems_.add(v.mark, element,
                      v.path + ": expected " + yaml::quantityName(q) + " such as " + yaml::quantityExample(q) +
                          ", got " + yaml::describe(v.node));
        return false;
    }
    const std::string problem = yaml::parseAmount(v.node.Scalar(), q, out, percent);
    if (!problem.empty()) {
        problems_.add(v.mark, element, v.path + ": " + problem);
        return false;
    }
    if (written) *written = yaml::trimBlanks(v.node.Scalar());
    return true;
}

bool PlanReader::vector3(const Value& v, const std::string& element, Quantity q, Vec3d& out) {
    if (!v.node.IsSequence() || v.node.size() != 3) {
        problems_.add(v.mark, element,
                      v.path + ": expected a list of 3 values (" + yaml::quantityName(q) + " each, e.g. " +
                          yaml::quantityExample(q) + "), got " +
                          (v.node.IsSequence() ? std::to_string(v.node.size()) + " item(s)" : yaml::describe(v.node)));
        return false;
    }
    bool ok = true;
    for (size_t i = 0; i < 3; ++i) {
        bool percent = false;
        ok = amount(yaml::item(v, i), element, q, out[i], percent) && ok;
    }
    return ok;
}

bool PlanReader::names(const Value& v, const std::string& element, std::vector<std::string>& out,
                       std::vector<SourceLocation>& lines) {
    // A single name is accepted for a one-item list.
    if (v.node.IsScalar()) {
        std::string name;
        if (!text(v, element, name)) return false;
        out.push_back(name);
        lines.push_back(loc(v.mark));
        return true;
    }
    if (!v.node.IsSequence() || v.node.size() == 0) {
        problems_.add(v.mark, element, v.path + ": expected a list of names, got " + yaml::describe(v.node));
        return false;
    }
    bool ok = true;
    for (size_t i = 0; i < v.node.size(); ++i) {
        const Value item = yaml::item(v, i);
        std::string name;
        if (text(item, element, name)) {
            out.push_back(name);
            lines.push_back(loc(item.mark));
        } else {
            ok = false;
        }
    }
    return ok;
}

// A place for a point: `landmark:`, or `segment:` and `location:`.
bool PlanReader::target(const Fields& fields, const std::string& element, SurgeryOperation& op, const char* what) {
    const Value* landmark = fields.find("landmark");
    const Value* segment = fields.find("segment");
    const Value* location = fields.find("location");
    if (landmark && (segment || location)) {
        problems_.add(landmark->mark, element,
                      std::string("give either landmark or segment and location for ") + what + ", not both");
        return false;
    }
    if (landmark) return text(*landmark, element, op.landmark);
    if (!segment || !location) {
        problems_.add(op.where, element,
                      std::string("missing ") + (segment ? "location" : location ? "segment" : "landmark") + ": " +
                          what + " is a named landmark, or a segment and a location on it");
        return false;
    }
    const bool a = text(*segment, element, op.segment);
    return vector3(*location, element, Quantity::Length, op.location) && a;
}

void PlanReader::viaPoints(const Value& v, const std::string& element, SurgeryOperation& op) {
    if (!v.node.IsSequence() || v.node.size() == 0) {
        problems_.add(v.mark, element,
                      "via: expected a list of points ({name, landmark} or {name, segment, location}), got " +
                          yaml::describe(v.node));
        return;
    }
    for (size_t i = 0; i < v.node.size(); ++i) {
        const Value item = yaml::item(v, i);
        const std::string pointElement = element + ": via[" + std::to_string(i) + "]";
        const Fields f(problems_, yaml::ownElement(item), pointElement, {"name", "landmark", "segment", "location"});
        if (!f.ok()) continue;
        PathPointSpec p;
        p.where = loc(item.mark);
        std::string landmark;
        if (const Value* name = f.require("name")) text(*name, pointElement, p.name);
        const Value* lm = f.find("landmark");
        const Value* segment = f.find("segment");
        const Value* location = f.find("location");
        if (lm && (segment || location))
            problems_.add(lm->mark, pointElement, "give either landmark or segment and location, not both");
        else if (lm)
            text(*lm, pointElement, landmark);
        else if (!segment || !location)
            problems_.add(item.mark, pointElement, "a via point needs a landmark, or a segment and a location");
        else {
            text(*segment, pointElement, p.segment);
            vector3(*location, pointElement, Quantity::Length, p.location);
        }
        op.viaPoints.push_back(p);
        op.viaLandmarks.push_back(landmark);
    }
}

SurgeryOperation PlanReader::readOperation(const Value& v, int index) {
    SurgeryOperation op;
    op.index = index;
    op.where = loc(v.mark);
    std::string element = "operation " + std::to_string(index);
    if (!v.node.IsMap()) {
        problems_.add(v.mark, element, "expected a map starting with 'op:', got " + yaml::describe(v.node));
        return op;
    }
    const std::optional<Node> kind = yaml::valueOf(v.node, "op");
    if (!kind) {
        problems_.add(v.mark, element, "missing required key 'op' (one of: " + joinNames(kOperations) + ")");
        return op;
    }
    const YAML::Mark kindMark = kind->Mark().is_null() ? v.mark : kind->Mark();
    if (!kind->IsScalar() || std::find(kOperations.begin(), kOperations.end(), kind->Scalar()) == kOperations.end()) {
        const std::string near = kind->IsScalar() ? yaml::nearestName(kind->Scalar(), kOperations) : "";
        problems_.add(kindMark, element,
                      "unknown op " + yaml::describe(*kind) + " (expected one of: " + joinNames(kOperations) + ")" +
                          (near.empty() ? "" : "; did you mean '" + near + "'?"));
        return op;
    }
    op.kind = kind->Scalar();
    element += " (" + op.kind + ")";

    std::vector<std::string> allowed = {"op", "description"};
    const bool muscleOp = op.kind == "lengthen_tendon" || op.kind == "shorten_tendon" || op.kind == "set" ||
                          op.kind == "scale";
    if (muscleOp) allowed.insert(allowed.end(), {"muscles", "muscle"});
    if (op.kind == "lengthen_tendon" || op.kind == "shorten_tendon") allowed.push_back("amount");
    if (op.kind == "set") allowed.insert(allowed.end(), {"parameter", "value", "function"});
    if (op.kind == "scale") allowed.insert(allowed.end(), {"parameter", "factor"});
    if (op.kind == "transfer")
        allowed.insert(allowed.end(), {"muscle", "end", "landmark", "segment", "location", "via", "remove"});
    if (op.kind == "move_point") allowed.insert(allowed.end(), {"muscle", "point", "landmark", "segment", "location"});
    if (op.kind == "add_point")
        allowed.insert(allowed.end(), {"muscle", "point", "after", "landmark", "segment", "location"});
    if (op.kind == "remove_point") allowed.insert(allowed.end(), {"muscle", "point", "points"});
    if (op.kind == "osteotomy") allowed.insert(allowed.end(), {"joint", "frame", "axis", "angle", "rotation", "translation"});

    const Fields f(problems_, yaml::ownElement(v), element, allowed);
    for (const auto& [key, value] : f.entries()) op.keyWhere[key] = loc(value.mark);
    if (const Value* d = f.find("description")) text(*d, element, op.description);

    // The muscles: `muscle:` for the point operations, `muscles:` or `muscle:` for the others.
    const Value* muscles = f.find("muscles");
    const Value* muscle = f.find("muscle");
    if (muscles && muscle)
        problems_.add(muscle->mark, element, "give either muscle or muscles, not both");
    else if (muscles)
        names(*muscles, element, op.muscles, op.muscleWhere);
    else if (muscle) {
        std::string name;
        if (text(*muscle, element, name)) {
            op.muscles.push_back(name);
            op.muscleWhere.push_back(loc(muscle->mark));
        }
    } else if (op.kind != "osteotomy") {
        problems_.add(v.mark, element,
                      muscleOp ? "missing required key 'muscles' (or 'muscle')" : "missing required key 'muscle'");
    }
    if (!muscleOp && !op.muscles.empty() && op.muscles[0].rfind("group:", 0) == 0)
        problems_.add(op.muscleWhere[0], element, "muscle: name one muscle, not a group");
    const std::string who = muscleList(op);

    std::string written;  // an amount as the plan wrote it, for the description
    std::string summary;
    if (op.kind == "lengthen_tendon" || op.kind == "shorten_tendon") {
        if (const Value* e = f.require("amount"))
            if (amount(*e, element, Quantity::LengthOrPercent, op.amount, op.percent, &written) && !(op.amount > 0))
                problems_.add(e->mark, element,
                              "amount must be > 0, got '" + written + "'" +
                                  (op.kind == "lengthen_tendon" ? " (to shorten, use shorten_tendon)"
                                                                : " (to lengthen, use lengthen_tendon)"));
        summary = std::string(op.kind == "lengthen_tendon" ? "lengthen" : "shorten") + " the tendon of " + who +
                  " by " + written;
    } else if (op.kind == "set") {
        const Value* p = f.require("parameter");
        const Value* value = f.find("value");
        const Value* fn = f.find("function");
        if (p && text(*p, element, op.parameter)) {
            const MuscleParameterInfo* info = findMuscleParameter(op.parameter);
            if (value && fn) {
                problems_.add(fn->mark, element, "give either value (a parameter) or function (a curve), not both");
            } else if (info) {
                if (fn)
                    problems_.add(fn->mark, element,
                                  "'" + op.parameter + "' is a muscle parameter: give its value, not a function");
                else if (!value)
                    problems_.add(v.mark, element, "missing required key 'value'");
                else if (amount(*value, element, quantityOf(info->dimension), op.amount, op.percent, &written)) {
                    if (info->dimension == ParameterDimension::Angle && (op.amount < 0 || op.amount >= M_PI / 2))
                        problems_.add(value->mark, element,
                                      op.parameter + " must be in [0, 90) degrees, got '" + written + "'");
                    else if (info->mustBePositive && !(op.amount > 0))
                        problems_.add(value->mark, element, op.parameter + " must be > 0, got '" + written + "'");
                    else if (!info->mustBePositive && !info->mayBeNegative && op.amount < 0)
                        problems_.add(value->mark, element, op.parameter + " must be >= 0, got '" + written + "'");
                }
                summary = "set " + op.parameter + " of " + who + " to " + written;
            } else if (value) {
                std::vector<std::string> known;
                for (const auto& k : knownMuscleParameters()) known.push_back(k.name);
                problems_.add(p->mark, element,
                              "unknown muscle parameter '" + op.parameter + "' (known: " + joinNames(known) +
                                  "); a curve is set with 'function:'");
            } else if (!fn) {
                problems_.add(v.mark, element, "missing required key 'value' (a parameter) or 'function' (a curve)");
            } else {
                op.hasCurve = true;
                if (fn->node.IsScalar())
                    text(*fn, element, op.curveRef);  // a named curve of the model
                else  // the model format's functions; muscle curves are dimensionless
                    yaml::parse(problems_, *fn, element, op.curve, yaml::FunctionScales{});
                summary = "set curve " + op.parameter + " of " + who +
                          (op.curveRef.empty() ? " to an inline function" : " to " + op.curveRef);
            }
        }
    } else if (op.kind == "scale") {
        if (const Value* p = f.require("parameter")) text(*p, element, op.parameter);
        if (const Value* e = f.require("factor")) {
            bool percent = false;
            if (amount(*e, element, Quantity::Factor, op.amount, percent, &written) && !(op.amount > 0))
                problems_.add(e->mark, element, "scale factor must be > 0, got '" + written + "'");
        }
        summary = "scale " + op.parameter + " of " + who + " by " + written;
    } else if (op.kind == "transfer") {
        if (const Value* e = f.require("end"))
            if (text(*e, element, op.end) && op.end != "origin" && op.end != "insertion")
                problems_.add(e->mark, element, "end must be origin or insertion, got '" + op.end + "'");
        target(f, element, op, "the new attachment");
        if (const Value* e = f.find("via")) viaPoints(*e, element, op);
        if (const Value* e = f.find("remove")) names(*e, element, op.removePoints, op.removeWhere);
        std::vector<std::string> via;
        for (size_t i = 0; i < op.viaPoints.size(); ++i)
            via.push_back(op.viaLandmarks[i].empty() ? op.viaPoints[i].name : op.viaLandmarks[i]);
        summary = "transfer the " + op.end + " of " + who + " to " +
                  (op.landmark.empty() ? op.segment : op.landmark) + (via.empty() ? "" : " via " + joinNames(via)) +
                  (op.removePoints.empty() ? "" : "; remove " + joinNames(op.removePoints));
    } else if (op.kind == "move_point" || op.kind == "add_point") {
        if (const Value* e = f.require("point")) text(*e, element, op.point);
        if (op.kind == "add_point")
            if (const Value* e = f.require("after")) text(*e, element, op.after);
        target(f, element, op, op.kind == "add_point" ? "the new point" : "the point's new place");
        summary = (op.kind == "move_point" ? "move " + who + " point " + op.point + " to "
                                           : "add " + who + " point " + op.point + " after " + op.after + " at ") +
                  (op.landmark.empty() ? op.segment : op.landmark);
    } else if (op.kind == "remove_point") {
        const Value* one = f.find("point");
        const Value* many = f.find("points");
        if (one && many)
            problems_.add(many->mark, element, "give either point or points, not both");
        else if (one || many)
            names(one ? *one : *many, element, op.removePoints, op.removeWhere);
        else
            problems_.add(v.mark, element, "missing required key 'point' (or 'points')");
        if (op.removePoints.size() == 1) op.point = op.removePoints[0];
        summary = "remove " + who + " point(s) " + joinNames(op.removePoints);
    } else if (op.kind == "osteotomy") {
        if (const Value* e = f.require("joint")) text(*e, element, op.joint);
        if (const Value* e = f.require("frame"))
            if (text(*e, element, op.frame) && op.frame != "child" && op.frame != "parent")
                problems_.add(e->mark, element,
                              "frame must be child (frame_in_child) or parent (frame_in_parent), got '" + op.frame +
                                  "'");
        const Value* axis = f.find("axis");
        const Value* angle = f.find("angle");
        const Value* rotation = f.find("rotation");
        const Value* translation = f.find("translation");
        if (rotation && (axis || angle)) {
            problems_.add(rotation->mark, element, "give either axis and angle or rotation, not both");
        } else if (axis || angle) {
            if (!axis || !angle)
                problems_.add(v.mark, element, std::string("missing required key '") + (axis ? "angle" : "axis") + "'");
            if (axis && vector3(*axis, element, Quantity::Number, op.axis) &&
                !(op.axis[0] * op.axis[0] + op.axis[1] * op.axis[1] + op.axis[2] * op.axis[2] > 0))
                problems_.add(axis->mark, element, "axis must be non-zero");
            bool percent = false;
            if (angle) amount(*angle, element, Quantity::Angle, op.angle, percent, &written);
        } else if (rotation) {
            vector3(*rotation, element, Quantity::Angle, op.rotation);
        } else if (!translation) {
            problems_.add(v.mark, element, "an osteotomy needs axis and angle, rotation, or translation");
        }
        if (translation) vector3(*translation, element, Quantity::Length, op.translation);
        summary = "osteotomy at " + op.joint + " (" + op.frame + " frame)" +
                  (angle ? ": turn " + written + " about [" + formatSI(op.axis[0]) + ", " + formatSI(op.axis[1]) +
                               ", " + formatSI(op.axis[2]) + "]"
                         : rotation ? ": rotate" : "") +
                  (translation ? ", translate" : "");
    }
    if (op.description.empty()) op.description = summary;
    return op;
}

SurgeryPlan PlanReader::read(const Node& root) {
    SurgeryPlan plan;
    plan.file = problems_.file();
    const SourceLocation top{problems_.file(), 1};
    if (root.IsNull()) {
        problems_.add(top, "", "the file is empty; a surgery plan starts with 'sinew_surgery_plan: 1'");
        return plan;
    }
    if (!root.IsMap()) {
        problems_.add(root.Mark(), "",
                      "expected a map starting with 'sinew_surgery_plan: 1', got " + yaml::describe(root));
        return plan;
    }
    // Another version's keys would each be reported as unknown; say only this.
    const std::optional<Node> version = yaml::valueOf(root, "sinew_surgery_plan");
    if (!version) {
        problems_.add(top, "", "missing required key 'sinew_surgery_plan' (the format version: 1)");
        return plan;
    }
    if (!version->IsScalar() || version->Text() != "1") {
        problems_.add(version->Mark(), "",
                      "sinew_surgery_plan: unsupported version " + yaml::describe(*version) + " (expected 1)");
        return plan;
    }
    const Fields f(problems_, Value{root, root.Mark(), "", root.Mark()}, "",
                   {"sinew_surgery_plan", "name", "description", "operations"});
    if (const Value* e = f.find("name"))
        text(*e, "", plan.name);
    else
        problems_.add(top, "", "missing required key 'name'");
    if (const Value* e = f.find("description")) {
        if (e->node.IsScalar())
            plan.description = e->node.Scalar();
        else
            problems_.add(e->mark, "", "description: expected text, got " + yaml::describe(e->node));
    }
    const Value* ops = f.find("operations");
    if (!ops) {
        problems_.add(top, "", "missing required key 'operations'");
        return plan;
    }
    if (ops->node.IsNull()) return plan;
    if (!ops->node.IsSequence()) {
        problems_.add(ops->mark, "", "operations: expected a list of operations, got " + yaml::describe(ops->node));
        return plan;
    }
    for (size_t i = 0; i < ops->node.size(); ++i)
        plan.operations.push_back(readOperation(yaml::item(*ops, i), static_cast<int>(i) + 1));
    return plan;
}

// Reads a plan through `load` (a file or text), reporting every problem at once, by line.
template <class Load>
SurgeryPlan readPlan(const std::string& name, Load load) {
    yaml::Found found(name);
    Problems problems(name, found);
    SurgeryPlan plan;
    try {
        // The document refuses what is not one YAML document of text (a second
        // document after '---', control bytes, aliases expanding without end).
        yaml::Document document("a surgery plan");
        yaml::DocumentProblem problem;
        if (load(document, problem))
            plan = PlanReader(problems).read(document.root());
        else
            problems.add(problem.mark, "", problem.message);
    } catch (const YAML::BadFile&) {
        problems.add(SourceLocation{name, 0}, "", "cannot open surgery plan file");
    } catch (const YAML::Exception& e) {  // ParserException
        problems.add(e.mark, "", "malformed YAML: " + e.msg);
    }
    if (!found.empty()) found.raise();
    return plan;
}

}  // namespace

SurgeryPlan readSurgeryPlan(const std::string& path) {
    // As readModelFile says it: a folder opens as a stream that fails on the
    // first read, which yaml-cpp reports as an internal stream error.
    struct stat st;
    if (::stat(path.c_str(), &st) != 0 || S_ISDIR(st.st_mode) || ::access(path.c_str(), R_OK) != 0)
        throw ModelError(SourceLocation{path, 0}, "", "cannot open surgery plan file (no such file or not readable)");
    return readPlan(path, [&](yaml::Document& d, yaml::DocumentProblem& p) { return d.load(path, p); });
}

// The same for a plan held in memory (a plan a browser sends); `name` stands for the file in messages.
SurgeryPlan readSurgeryPlanText(const std::string& text, const std::string& name) {
    return readPlan(name, [&](yaml::Document& d, yaml::DocumentProblem& p) { return d.loadText(text, p); });
}

}  // namespace sinew

// Applies a surgery plan to a copy of a ModelSpec (docs/surgery-plans.md).
//
// Every operation edits plain data: muscle parameters and curves, path points,
// joint frames. Segments, paths and landmarks are expressed in segment frames,
// so an osteotomy that moves a joint frame carries everything distal with it.
#include <array>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include "muscle/muscle_model.h"
#include "plugin/registry.h"
#include "spec/frame_math.h"
#include "spec/model_error.h"
#include "spec/validate.h"
#include "surgery/surgery.h"

namespace sinew {

const SourceLocation& SurgeryOperation::at(const std::string& key) const {
    const auto it = keyWhere.find(key);
    return it == keyWhere.end() ? where : it->second;
}
namespace {

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

std::string metres(double v) { return num(v) + " m"; }

std::string joinNames(const std::vector<std::string>& names) {
    std::string s;
    for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
    return s;
}

class Surgeon {
public:
    Surgeon(ModelSpec& spec, DiagnosticList& problems) : spec_(spec), problems_(problems) {}

    void apply(const SurgeryOperation& op);
    /// Muscles whose curves or parameters were set or scaled, for the muscle-model check.
    const std::set<std::string>& changedByModel() const { return changedByModel_; }

private:
    void fail(const SourceLocation& where, const std::string& message) { problems_.add(where, element_, message); }

    std::vector<MuscleSpec*> muscles(const SurgeryOperation& op);
    MuscleSpec* muscle(const SurgeryOperation& op);
    // Index of `name` in the muscle's path, or -1 (reported at `where`).
    int point(const MuscleSpec& m, const std::string& name, const SourceLocation& where);
    bool place(const std::string& landmark, std::string& segment, Vec3d& location, const SourceLocation& where);
    bool isSegment(const std::string& name) const { return name == "ground" || spec_.findSegment(name); }

    void changeTendon(const SurgeryOperation& op);
    void set(const SurgeryOperation& op);
    void scale(const SurgeryOperation& op);
    void transfer(const SurgeryOperation& op);
    void movePoint(const SurgeryOperation& op);
    void addPoint(const SurgeryOperation& op);
    void removePoints(const SurgeryOperation& op);
    void osteotomy(const SurgeryOperation& op);

    ModelSpec& spec_;
    DiagnosticList& problems_;
    std::string element_;
    std::set<std::string> changedByModel_;
};

void Surgeon::apply(const SurgeryOperation& op) {
    element_ = "operation " + std::to_string(op.index) + " (" + op.kind + ")";
    if (op.kind == "lengthen_tendon" || op.kind == "shorten_tendon") changeTendon(op);
    else if (op.kind == "set") set(op);
    else if (op.kind == "scale") scale(op);
    else if (op.kind == "transfer") transfer(op);
    else if (op.kind == "move_point") movePoint(op);
    else if (op.kind == "add_point") addPoint(op);
    else if (op.kind == "remove_point") removePoints(op);
    else if (op.kind == "osteotomy") osteotomy(op);
    else fail(op.where, "unknown op '" + op.kind + "'");
}

// Names and group:NAME, each muscle once, in the order first named.
std::vector<MuscleSpec*> Surgeon::muscles(const SurgeryOperation& op) {
    std::vector<MuscleSpec*> out;
    std::set<std::string> seen;
    auto take = [&](const std::string& name, const SourceLocation& where) {
        for (auto& m : spec_.muscles)
            if (m.name == name) {
                if (seen.insert(name).second) out.push_back(&m);
                return;
            }
        fail(where, "unknown muscle '" + name + "'");
    };
    if (op.muscles.empty()) fail(op.where, "no muscle given");
    for (size_t i = 0; i < op.muscles.size(); ++i) {
        const std::string& name = op.muscles[i];
        const SourceLocation& where = i < op.muscleWhere.size() ? op.muscleWhere[i] : op.where;
        if (name.rfind("group:", 0) != 0) {
            take(name, where);
            continue;
        }
        const std::string group = name.substr(6);
        const MuscleGroupSpec* found = nullptr;
        for (const auto& g : spec_.groups)
            if (g.name == group) found = &g;
        if (!found) {
            std::vector<std::string> groups;
            for (const auto& g : spec_.groups) groups.push_back(g.name);
            fail(where, "unknown muscle group '" + group + "'" +
                            (groups.empty() ? " (the model has no groups)" : " (groups: " + joinNames(groups) + ")"));
            continue;
        }
        for (const auto& member : found->muscles) take(member, where);
    }
    return out;
}

MuscleSpec* Surgeon::muscle(const SurgeryOperation& op) {
    if (op.muscles.size() != 1) {
        fail(op.where, "name exactly one muscle");
        return nullptr;
    }
    const std::vector<MuscleSpec*> found = muscles(op);
    return found.size() == 1 ? found[0] : nullptr;
}

int Surgeon::point(const MuscleSpec& m, const std::string& name, const SourceLocation& where) {
    std::vector<std::string> names;
    for (size_t i = 0; i < m.path.size(); ++i) {
        if (m.path[i].name == name) return static_cast<int>(i);
        names.push_back(m.path[i].name);
    }
    fail(where, "muscle '" + m.name + "' has no path point '" + name + "' (its points: " + joinNames(names) + ")");
    return -1;
}

// A landmark's segment and location, or a checked segment.
bool Surgeon::place(const std::string& landmark, std::string& segment, Vec3d& location, const SourceLocation& where) {
    if (!landmark.empty()) {
        std::vector<std::string> names;
        for (const auto& l : spec_.landmarks) {
            if (l.name == landmark) {
                segment = l.segment;
                location = l.location;
                return true;
            }
            names.push_back(l.name);
        }
        fail(where, "unknown landmark '" + landmark + "'" +
                        (names.empty() ? " (the model has no landmarks)" : " (landmarks: " + joinNames(names) + ")"));
        return false;
    }
    if (!isSegment(segment)) {
        fail(where, "unknown segment '" + segment + "'");
        return false;
    }
    for (double v : location)
        if (!std::isfinite(v)) {
            fail(where, "location must be finite");
            return false;
        }
    return true;
}

void Surgeon::changeTendon(const SurgeryOperation& op) {
    const bool lengthen = op.kind == "lengthen_tendon";
    const SourceLocation& where = op.at("amount");
    for (MuscleSpec* m : muscles(op)) {
        const auto it = m->parameters.find("tendon_slack_length");
        if (it == m->parameters.end()) {
            fail(where, "muscle '" + m->name + "' has no tendon_slack_length");
            continue;
        }
        const double before = it->second;
        const double change = op.percent ? before * op.amount : op.amount;
        const double after = lengthen ? before + change : before - change;
        if (!(after > 0)) {
            fail(where, "tendon_slack_length of '" + m->name + "' would be " + metres(after) + " after " +
                            (lengthen ? "lengthening" : "shortening") + " by " + metres(change) + " (it is " +
                            metres(before) + "); it must stay > 0");
            continue;
        }
        it->second = after;
        m->parameterWhere["tendon_slack_length"] = where;
    }
}

std::string parameterProblem(const MuscleParameterInfo& info, double value) {
    if (!std::isfinite(value)) return "must be finite";
    if (info.dimension == ParameterDimension::Angle) {
        if (value < 0 || value >= M_PI / 2) return "must be in [0, 90) degrees";
    } else if (info.mustBePositive && !(value > 0)) {
        return "must be > 0";
    } else if (!info.mustBePositive && !info.mayBeNegative && value < 0) {
        return "must be >= 0";
    }
    return "";
}

std::string inFileUnits(const MuscleParameterInfo& info, double value) {
    return info.dimension == ParameterDimension::Angle ? num(value * 180.0 / M_PI) + " degrees" : num(value);
}

void Surgeon::set(const SurgeryOperation& op) {
    const std::vector<MuscleSpec*> targets = muscles(op);
    if (const MuscleParameterInfo* info = findMuscleParameter(op.parameter); info && !op.hasCurve) {
        const std::string problem = parameterProblem(*info, op.amount);
        if (!problem.empty()) {
            fail(op.at("value"), op.parameter + " " + problem + ", got " + inFileUnits(*info, op.amount));
            return;
        }
        for (MuscleSpec* m : targets) {
            m->parameters[op.parameter] = op.amount;
            m->parameterWhere[op.parameter] = op.at("value");
            changedByModel_.insert(m->name);
        }
        return;
    }
    if (!op.hasCurve) {
        fail(op.at("parameter"), "unknown muscle parameter '" + op.parameter + "'");
        return;
    }
    MuscleCurveSpec curve;
    if (!op.curveRef.empty()) {
        const NamedCurveSpec* named = nullptr;
        std::vector<std::string> names;
        for (const auto& c : spec_.curves) {
            if (c.name == op.curveRef) named = &c;
            names.push_back(c.name);
        }
        if (!named) {
            fail(op.at("function"), "unknown model curve '" + op.curveRef + "'" +
                                        (names.empty() ? " (the model has no named curves)"
                                                       : " (the model's curves: " + joinNames(names) + ")"));
            return;
        }
        curve.ref = named->name;
        curve.function = named->function;
    } else {
        curve.function = op.curve;
    }
    curve.function.where = op.at("function");
    for (MuscleSpec* m : targets) {
        m->curves[op.parameter] = curve;
        changedByModel_.insert(m->name);
    }
}

void Surgeon::scale(const SurgeryOperation& op) {
    const SourceLocation& where = op.at("factor");
    if (!(op.amount > 0) || !std::isfinite(op.amount)) {
        fail(where, "scale factor must be > 0, got " + num(op.amount));
        return;
    }
    const MuscleParameterInfo* info = findMuscleParameter(op.parameter);
    for (MuscleSpec* m : muscles(op)) {
        if (info) {
            const auto it = m->parameters.find(op.parameter);
            if (it == m->parameters.end()) {
                fail(op.at("parameter"), "muscle '" + m->name + "' has no " + op.parameter + " to scale");
                continue;
            }
            const double after = it->second * op.amount;
            const std::string problem = parameterProblem(*info, after);
            if (!problem.empty()) {
                fail(where, op.parameter + " of '" + m->name + "' would be " + inFileUnits(*info, after) +
                                " after scaling by " + num(op.amount) + "; it " + problem);
                continue;
            }
            it->second = after;
            m->parameterWhere[op.parameter] = where;
        } else {
            const auto it = m->curves.find(op.parameter);
            if (it == m->curves.end()) {
                std::vector<std::string> parameters, curves;
                for (const auto& [key, value] : m->parameters) parameters.push_back(key);
                for (const auto& [key, value] : m->curves) curves.push_back(key);
                fail(op.at("parameter"), "muscle '" + m->name + "' has no parameter or curve '" + op.parameter +
                                             "' (parameters: " + joinNames(parameters) +
                                             "; curves: " + (curves.empty() ? "none" : joinNames(curves)) + ")");
                continue;
            }
            // Scaling a curve scales the force it gives: y, not x.
            FunctionSpec scaled = FunctionSpec::multiplier(op.amount, it->second.function);
            scaled.where = where;
            it->second.ref.clear();
            it->second.function = scaled;
        }
        changedByModel_.insert(m->name);
    }
}

void Surgeon::transfer(const SurgeryOperation& op) {
    MuscleSpec* m = muscle(op);
    if (!m) return;
    std::vector<PathPointSpec>& path = m->path;
    if (path.size() < 2) {
        fail(op.where, "muscle '" + m->name + "' has no path to transfer");
        return;
    }
    const bool origin = op.end == "origin";
    const std::string endName = origin ? path.front().name : path.back().name;

    // The points the transfer takes out of the path (e.g. via points of the old route).
    std::set<std::string> removed;
    bool ok = true;
    for (size_t i = 0; i < op.removePoints.size(); ++i) {
        const SourceLocation& where = i < op.removeWhere.size() ? op.removeWhere[i] : op.at("remove");
        const std::string& name = op.removePoints[i];
        if (point(*m, name, where) < 0) {
            ok = false;
        } else if (name == endName) {
            fail(where, "'" + name + "' is the " + op.end + " of '" + m->name +
                            "', which the transfer moves; it cannot also be removed");
            ok = false;
        } else {
            removed.insert(name);
        }
    }

    const SourceLocation& targetWhere = op.at(op.landmark.empty() ? "segment" : "landmark");
    std::string segment = op.segment;
    Vec3d location = op.location;
    ok = place(op.landmark, segment, location, targetWhere) && ok;

    // New via points, in path order, next to the moved end.
    std::vector<PathPointSpec> via;
    std::set<std::string> names;
    for (const auto& p : path)
        if (!removed.count(p.name)) names.insert(p.name);
    for (size_t i = 0; i < op.viaPoints.size(); ++i) {
        PathPointSpec p = op.viaPoints[i];
        const std::string landmark = i < op.viaLandmarks.size() ? op.viaLandmarks[i] : "";
        if (!place(landmark, p.segment, p.location, p.where)) {
            ok = false;
            continue;
        }
        if (!names.insert(p.name).second) {
            fail(p.where, "muscle '" + m->name + "' already has a path point named '" + p.name + "'");
            ok = false;
            continue;
        }
        p.kind = PathPointKind::Fixed;
        via.push_back(p);
    }
    if (!ok) return;

    std::vector<PathPointSpec> result;
    for (const auto& p : path)
        if (!removed.count(p.name)) result.push_back(p);
    PathPointSpec& end = origin ? result.front() : result.back();
    // The detached end is reattached as a plain fixed point: whatever made it
    // conditional or moving belonged to the old attachment.
    end.kind = PathPointKind::Fixed;
    end.coordinate.clear();
    end.rangeMin = end.rangeMax = 0.0;
    end.moving = {};
    end.segment = segment;
    end.location = location;
    end.where = targetWhere;
    result.insert(origin ? result.begin() + 1 : result.end() - 1, via.begin(), via.end());
    if (result.size() < 2) {
        fail(op.at("remove"), "the transfer would leave '" + m->name + "' with fewer than 2 path points");
        return;
    }
    path = std::move(result);
}

void Surgeon::movePoint(const SurgeryOperation& op) {
    MuscleSpec* m = muscle(op);
    if (!m) return;
    const int i = point(*m, op.point, op.at("point"));
    const SourceLocation& where = op.at(op.landmark.empty() ? "segment" : "landmark");
    std::string segment = op.segment;
    Vec3d location = op.location;
    if (!place(op.landmark, segment, location, where) || i < 0) return;
    PathPointSpec& p = m->path[i];
    if (p.kind == PathPointKind::Moving) {
        fail(op.at("point"), "'" + p.name + "' is a moving point (its location is a function of '" + p.coordinate +
                                 "'); remove it and add a fixed point instead");
        return;
    }
    // A conditional point keeps its condition: it is the same wrapping point, moved.
    p.segment = segment;
    p.location = location;
    p.where = where;
}

void Surgeon::addPoint(const SurgeryOperation& op) {
    MuscleSpec* m = muscle(op);
    if (!m) return;
    const int after = point(*m, op.after, op.at("after"));
    bool ok = after >= 0;
    for (const auto& p : m->path)
        if (p.name == op.point) {
            fail(op.at("point"), "muscle '" + m->name + "' already has a path point named '" + op.point + "'");
            ok = false;
        }
    PathPointSpec p;
    p.name = op.point;
    p.segment = op.segment;
    p.location = op.location;
    p.where = op.at(op.landmark.empty() ? "segment" : "landmark");
    if (!place(op.landmark, p.segment, p.location, p.where) || !ok) return;
    m->path.insert(m->path.begin() + after + 1, p);
}

void Surgeon::removePoints(const SurgeryOperation& op) {
    MuscleSpec* m = muscle(op);
    if (!m) return;
    std::set<std::string> removed;
    bool ok = true;
    for (size_t i = 0; i < op.removePoints.size(); ++i) {
        const SourceLocation& where = i < op.removeWhere.size() ? op.removeWhere[i] : op.where;
        if (point(*m, op.removePoints[i], where) < 0) ok = false;
        else removed.insert(op.removePoints[i]);
    }
    if (!ok) return;
    if (m->path.size() - removed.size() < 2) {
        fail(op.removeWhere.empty() ? op.where : op.removeWhere[0],
             "removing " + std::to_string(removed.size()) + " point(s) would leave '" + m->name + "' with " +
                 std::to_string(m->path.size() - removed.size()) + "; a path needs at least 2");
        return;
    }
    std::vector<PathPointSpec> kept;
    for (const auto& p : m->path)
        if (!removed.count(p.name)) kept.push_back(p);
    m->path = std::move(kept);
}

// The distal side of the joint turns about the joint centre by R (then moves by t),
// both in the axes of the segment whose frame changes:
// - frame "parent" (the cut is in the parent, next to the joint; the parent's
//   points stay): X_PF' = X_turn X_PF, so R_PF' = R R_PF and p_PF' = p_PF + t;
// - frame "child" (the cut is in the child, next to the joint; the child's points
//   turn with it): the child's pose becomes X_PB X_turn, with X_turn the turn
//   about c = p_BM; since X_PB = X_PF X_FM X_BM^-1, X_BM' = X_turn^-1 X_BM, so
//   R_BM' = R^T R_BM and p_BM' = p_BM - R^T t.
void Surgeon::osteotomy(const SurgeryOperation& op) {
    JointSpec* joint = nullptr;
    std::vector<std::string> names;
    for (auto& j : spec_.joints) {
        if (j.name == op.joint) joint = &j;
        names.push_back(j.name);
    }
    if (!joint) {
        fail(op.at("joint"), "unknown joint '" + op.joint + "' (joints: " + joinNames(names) + ")");
        return;
    }
    const bool child = op.frame != "parent";
    const bool turns = op.angle != 0 || op.rotation[0] != 0 || op.rotation[1] != 0 || op.rotation[2] != 0;
    const double axisNorm2 = op.axis[0] * op.axis[0] + op.axis[1] * op.axis[1] + op.axis[2] * op.axis[2];
    if (op.angle != 0 && !(axisNorm2 > 0)) {
        fail(op.at("axis"), "axis must be non-zero");
        return;
    }
    const Mat3 R = op.angle != 0 ? axisRotation(op.axis, op.angle) : frameRotation(op.rotation);
    FrameSpec& frame = child ? joint->frameInChild : joint->frameInParent;
    const Vec3d t = child ? times(transpose(R), op.translation) : op.translation;
    for (int k = 0; k < 3; ++k) frame.translation[k] += child ? -t[k] : t[k];
    if (turns) {
        const Mat3 before = frameRotation(frame.orientation);
        frame.orientation = frameOrientation(child ? multiply(transpose(R), before) : multiply(R, before));
    }
}

}  // namespace

ModelSpec applySurgeryPlan(const ModelSpec& model, const SurgeryPlan& plan) {
    ModelSpec result = model;
    DiagnosticList problems;
    Surgeon surgeon(result, problems);
    for (const auto& op : plan.operations) surgeon.apply(op);
    problems.throwIfAny();

    validateModelSpec(result);

    // The muscle-model plugin knows which curves and parameter values it accepts;
    // ask it now, so that a bad curve name fails here, with the plan's line.
    for (const auto& name : surgeon.changedByModel()) {
        const MuscleSpec* m = result.findMuscle(name);
        const PluginEntry* plugin = PluginRegistry::instance().find(PluginKind::MuscleModel, m->model);
        if (!plugin || !plugin->muscleModel) continue;
        plugin->muscleModel->create(*m, m->rigidTendon);
    }
    return result;
}

}  // namespace sinew

// Surgery simulation: a plan of operations applied in order to a ModelSpec,
// yielding a new ModelSpec (the original is never changed). Delp et al. 1990,
// the purpose of the model: see before operating what a tendon lengthening,
// transfer or rerouting does to the force and moment the muscles can produce.
//
// Plans are YAML files documented in docs/surgery-plans.md, read by
// plugins/yaml/surgery_plan_reader.cpp.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "spec/model_spec.h"

namespace sinew {

/// One operation of a plan, as read (all amounts already in SI).
struct SurgeryOperation {
    std::string kind;             ///< "lengthen_tendon", "transfer", "osteotomy", ...
    int index = 0;                ///< 1-based position in the plan
    SourceLocation where;
    std::string description;      ///< human-readable, for summaries ("lengthen soleus_r tendon by 10 mm")
    // The operation's data; which fields are used depends on `kind` (see surgery.cpp).
    std::vector<std::string> muscles;     ///< names or group:NAME, resolved when applied
    std::string parameter;                ///< set/scale: a muscle parameter or a curve name
    double amount = 0.0;                  ///< lengthen/shorten (m, or a fraction with `percent`), set value, scale factor
    bool percent = false;
    FunctionSpec curve;                   ///< set: a curve
    bool hasCurve = false;
    std::string curveRef;                 ///< set: the curve is this named model curve (`curve` is then resolved when applied)
    std::string end;                      ///< transfer: "origin" or "insertion"
    std::string landmark, segment;        ///< transfer/move/add target: a named landmark, or a point on a segment
    Vec3d location{0, 0, 0};              ///< m, segment frame
    std::vector<PathPointSpec> viaPoints; ///< transfer: new fixed via points (rerouting), in path order
    std::vector<std::string> viaLandmarks;///< transfer: per via point, a landmark giving its segment and location, or ""
    std::vector<std::string> removePoints;///< transfer/remove_point: path point names
    std::string point;                    ///< move_point/remove_point: the point; add_point: the new point's name
    std::string after;                    ///< add_point: insert after this point
    std::string joint;                    ///< osteotomy: the joint one of whose frames changes
    std::string frame = "child";          ///< osteotomy: "child" (frame_in_child) or "parent" (frame_in_parent)
    Vec3d rotation{0, 0, 0};              ///< osteotomy: body-fixed X-Y-Z angles (rad), axes of the frame's segment ...
    Vec3d axis{0, 0, 0};                  ///< osteotomy: ... or an axis (frame's segment axes, non-zero) ...
    double angle = 0.0;                   ///< ... and an angle (rad), right-hand rule
    Vec3d translation{0, 0, 0};           ///< osteotomy: m, frame's segment axes
    /// Line of each key's value ("amount", "landmark", ...), for messages about it.
    std::map<std::string, SourceLocation> keyWhere;
    std::vector<SourceLocation> muscleWhere;  ///< line of each entry of `muscles`
    std::vector<SourceLocation> removeWhere;  ///< line of each entry of `removePoints`

    /// keyWhere[key] if known, else `where`.
    const SourceLocation& at(const std::string& key) const;
};

struct SurgeryPlan {
    std::string name;
    std::string description;
    std::string file;
    std::vector<SurgeryOperation> operations;
};

// Reading a plan file is not the engine's: these two are defined with the YAML
// support library in plugins/yaml/surgery_plan_reader.cpp (CMake target
// sinew_surgery_plan_reader, which their callers link), so that the engine
// does not link yaml-cpp.

/// Reads a plan. Throws ModelError naming file:line, the operation's index and
/// the reason for malformed input (unknown operation or key, malformed amount
/// such as "1 cmm", an angle without its unit, missing fields); every problem
/// of the file is reported at once. Names are checked against the model when applied.
SurgeryPlan readSurgeryPlan(const std::string& path);

/// Reads a plan from YAML text; `name` stands for the file in messages
/// ("plan.yaml:3: ..."). Throws ModelError as readSurgeryPlan does.
SurgeryPlan readSurgeryPlanText(const std::string& text, const std::string& name);

/// Applies the plan's operations in order to a copy of `model`. Throws
/// ModelError naming the plan file:line, the operation's index and the reason:
/// an unknown muscle, point, landmark, segment or joint, or an impossible value
/// (a tendon slack length <= 0 after shortening, a scale factor <= 0, ...).
/// The result passes validateModelSpec; a muscle whose curves were changed is
/// also checked by its muscle-model plugin when that plugin is loaded.
ModelSpec applySurgeryPlan(const ModelSpec& model, const SurgeryPlan& plan);

}  // namespace sinew

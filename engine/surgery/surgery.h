// Surgery simulation: a plan of operations applied in order to a ModelSpec,
// yielding a new ModelSpec (the original is never changed). Delp et al. 1990,
// the purpose of the model: see before operating what a tendon lengthening,
// transfer or rerouting does to the force and moment the muscles can produce.
//
// Plans are YAML files documented in docs/surgery-plans.md.
#pragma once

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
    std::string end;                      ///< transfer: "origin" or "insertion"
    std::string landmark, segment;        ///< transfer/move/add target: a named landmark, or a point on a segment
    Vec3d location{0, 0, 0};              ///< m, segment frame
    std::vector<PathPointSpec> viaPoints; ///< transfer: new via points (rerouting), in path order
    std::vector<std::string> removePoints;///< transfer/remove_point: path point names
    std::string point;                    ///< move_point/remove_point: the point; add_point: the new point's name
    std::string after;                    ///< add_point: insert after this point
    std::string joint;                    ///< osteotomy: the joint whose frame in its parent changes
    Vec3d rotation{0, 0, 0};              ///< osteotomy: body-fixed X-Y-Z angles (rad) about the joint frame
    Vec3d axis{0, 0, 0};                  ///< osteotomy: or an axis (parent frame) ...
    double angle = 0.0;                   ///< ... and an angle (rad)
    Vec3d translation{0, 0, 0};           ///< osteotomy: m, parent frame
};

struct SurgeryPlan {
    std::string name;
    std::string description;
    std::string file;
    std::vector<SurgeryOperation> operations;
};

/// Reads a plan. Throws ModelError naming file:line, the operation's index and
/// the reason for malformed input (unknown operation, malformed amount such as
/// "1 cmm", missing fields). Names are checked against the model when applied.
SurgeryPlan readSurgeryPlan(const std::string& path);

/// Applies the plan's operations in order to a copy of `model`. Throws
/// ModelError naming the plan file:line, the operation's index and the reason:
/// an unknown muscle, point, landmark, segment or joint, or an impossible value
/// (a tendon slack length <= 0 after shortening, a scale factor <= 0, ...).
/// The result passes validateModelSpec.
ModelSpec applySurgeryPlan(const ModelSpec& model, const SurgeryPlan& plan);

}  // namespace sinew

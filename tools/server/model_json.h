// The model as the front end sees it (docs/web-api.md, GET /api/model), and
// the edits it sends back. Display units at this edge: rotational coordinate
// values and angles in degrees, lengths in metres; SI inside.
#pragma once

#include <string>
#include <vector>

#include "http_error.h"
#include "model/model.h"
#include "session_store.h"

namespace sinew::server {

class MeshCache;

struct ModelListing {
    std::vector<std::string> surgeries;  ///< plan files a client may apply by name
    std::vector<std::string> motions;    ///< motion files a client may load by name
    std::vector<std::string> markerFiles;  ///< .trc files a client may load by name
};

/// The whole model of a session: segments, joints, coordinates, muscles, groups.
Json modelJson(const Session& session, MeshCache& meshes, const ModelListing& listing);
Json muscleJson(const ModelSpec& spec, const MuscleSpec& muscle, double activation);
Json jointJson(const ModelSpec& spec, const JointSpec& joint);

/// A function in display units: x scaled by `xScale` (180/pi for a rotational
/// coordinate), y by `yScale`.
Json functionJson(const FunctionSpec& f, double xScale, double yScale);
/// True for the kinds whose knots a client may drag (spline, piecewise linear, natural spline).
bool hasKnots(FunctionKind kind);
const char* kindName(FunctionKind kind);

/// Degrees per unit of the coordinate named (any joint's), 1 for translations
/// and for "" ; 400 for an unknown name.
double displayScale(const ModelSpec& spec, const std::string& coordinate, const std::string& what);

/// Applies PATCH /api/muscles/NAME's fields to `muscle` (in a copy of the
/// spec); 400 naming the field on a wrong type or unknown name. Range and
/// sign checks are left to validateModelSpec, which the rebuild runs.
void applyMusclePatch(const ModelSpec& spec, MuscleSpec& muscle, const Json& patch);
/// A muscle path from its JSON (the GET /api/model shape). Moving points may
/// leave out "moving": they keep the functions of `previous`'s point of the same name.
std::vector<PathPointSpec> pathFromJson(const ModelSpec& spec, const MuscleSpec& previous, const Json& path,
                                        const std::string& what);

}  // namespace sinew::server

// Poses as requests give them: {"knee_angle_r": -60, ...} in display units.
#pragma once

#include <vector>

#include "http_error.h"
#include "model/model.h"
#include "session_store.h"

namespace sinew::server {

/// The model's default pose with the named coordinates set (display units);
/// 400 for unknown, dependent or locked coordinates, non-numbers and
/// unreachable poses. `pose` may be null (the default pose).
std::vector<double> poseFromJson(const Model& model, const Json* pose, const std::string& what);

/// The POST /api/pose answer at pose q (SI) of the session's current model.
/// @pre the session is locked.
Json poseJson(const Session& session, const std::vector<double>& q);

}  // namespace sinew::server

// Events where conditional path points switch, for forward dynamics
// (ModelOptions::dynamics): the paths' part of what dynamics adds beyond the
// skeleton's (model/dynamics_elements.h).
#pragma once

#include "model/model_impl.h"

namespace sinew {

/// Adds an event handler at each end of the range of every distinct
/// (coordinate, range) of the conditional path points; call once the paths are
/// compiled, before closeTopology.
void addPathPointEvents(Model::Impl& m);

}  // namespace sinew

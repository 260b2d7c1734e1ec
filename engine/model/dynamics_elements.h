// What forward dynamics adds to the skeleton: gravity, passive joint
// structures, and locked and prescribed coordinates. Built with
// ModelOptions::dynamics. (The events where conditional path points switch
// belong to the paths: engine/assembly/path_point_events.h.)
#pragma once

#include <vector>

#include "model/skeleton.h"

namespace sinew {

/// Adds the elements to the system; call before closeTopology. A locked
/// coordinate is held at its default value (unless it is prescribed). Throws
/// ModelError for a prescribed coordinate that is unknown or dependent, and for
/// a moving joint whose whole subtree is massless (its dynamics is undefined).
void addDynamicsElements(Skeleton& m, const ModelOptions& options);

/// The generalized force (N m or N) that the prescription applies at each
/// prescribed coordinate, in Skeleton::prescribed order: the inverse
/// dynamics of the prescribed coordinates. `state` realized to Acceleration.
std::vector<double> prescribedForces(const Skeleton& m, const SimTK::State& state);

/// Passive joint moment (limit springs and damping, N m) at each independent
/// coordinate; `state` realized to Velocity.
std::vector<double> passiveJointMoments(const Skeleton& m, const SimTK::State& state);

/// The passive joint moment's slopes at each independent coordinate c:
/// stiffness[c] = -dM/dq (N m/rad, >= 0: the limit springs) and damping[c] =
/// -dM/du (N m s/rad), for linearly implicit integrators. Both sized to the
/// number of coordinates.
void passiveJointSlopes(const Skeleton& m, const SimTK::State& state, std::vector<double>& stiffness,
                        std::vector<double>& damping);

}  // namespace sinew

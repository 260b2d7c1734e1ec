// Isometric equilibrium of a Hill-type musculotendon: fiber with constant-width
// pennation in series with an elastic (or rigid) tendon, for curves given as
// plain functions. Used by the thelen2003 muscle-model plugin.
#pragma once

#include <functional>
#include <string>

#include "muscle/muscle_model.h"

namespace sinew::hill {

/// A muscle's scaling and its three normalized curves (force / F0).
struct HillMuscle {
    std::string name;                          ///< for messages
    double maxIsometricForce = 0;              ///< F0 (N)
    double optimalFiberLength = 0;             ///< l0 (m)
    double tendonSlackLength = 0;              ///< lTs (m)
    double pennationAngle = 0;                 ///< alpha0 at l0 (rad), in [0, pi/2)
    bool rigidTendon = false;                  ///< lT = lTs
    std::function<double(double)> activeForceLength;   ///< fl(lM / l0)
    std::function<double(double)> passiveForceLength;  ///< fp(lM / l0)
    std::function<double(double)> tendonForceStrain;   ///< ft(strain), 0 for strain <= 0
};

/// FT = F0 ft((lT - lTs)/lTs) = F0 (a fl + fp) cos(alpha), lM sin(alpha) = l0 sin(alpha0),
/// lMT = lT + lM cos(alpha). Root choice and slack tendon as the zajac model
/// (plugins/zajac/README.md): the first sign change of the imbalance met going from
/// lM = l0 in the direction it points, refined by bisection to 1e-14 l0; a path no
/// longer than lTs gives no force, the fiber at its width.
/// @throws std::invalid_argument for a non-finite or negative lMT, or a outside [0, 1].
MuscleEquilibrium solveEquilibrium(const HillMuscle& muscle, double lMT, double a);

}  // namespace sinew::hill

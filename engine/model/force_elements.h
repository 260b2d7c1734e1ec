// Contact and passive force elements of a dynamics model (ModelSpec::
// contactGeometry and forceElements, spec/force_element_spec.h), each on the
// Simbody element OpenSim builds for it:
//   HuntCrossleyForce          -> SimTK::HuntCrossleyForce over one contact set
//                                 of a GeneralContactSubsystem (OpenSim's
//                                 HuntCrossleyForce::extendAddToSystem)
//   SmoothSphereHalfSpaceForce -> SimTK::SmoothSphereHalfSpaceForce
//   BushingForce               -> SimTK::Force::LinearBushing
//   PointToPointSpring         -> SimTK::Force::TwoPointLinearSpring
//   CoordinateLimitForce       -> a Force::Custom with OpenSim's formula
//                                 (CoordinateLimitForce::calcLimitForce)
// and OpenSim's PointOnLineConstraint -> SimTK::Constraint::PointOnLine.
#pragma once

#include <string>
#include <vector>

#include "model/skeleton.h"

namespace sinew {

/// Adds every contact and force element of `m.spec` to the system; call before
/// closeTopology (addDynamicsElements does). Throws ModelError naming the
/// element for what the system cannot hold: geometry or an attachment on a
/// driven frame (a segment without a body of its own), a coordinate limit on
/// a coupled coordinate.
void addForceElements(Skeleton& m);

/// The moment (N m) or force (N) OpenSim's CoordinateLimitForce applies at
/// coordinate value q (rad or m) and speed u: with its smooth steps
/// K_up(q) = step(0 -> K_upper over [q_upper, q_upper + transition]) and
/// K_low(q) = step(K_lower -> 0 over [q_lower - transition, q_lower]),
/// f = -K_up (q - q_upper) + K_low (q_lower - q) - damping (K_up/K_upper + K_low/K_lower) u.
/// `energy`, if given, gets the potential of the two springs.
double coordinateLimitForce(const ForceElementSpec& f, double q, double u, double* energy = nullptr);

}  // namespace sinew

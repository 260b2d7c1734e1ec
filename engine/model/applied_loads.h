// Loads applied to the bodies of a built skeleton, for inverse dynamics
// (engine/inverse/inverse_dynamics.h) and forward simulation (a force element
// added with ModelOptions::externalLoads): gravity on every body's mass center,
// and the external loads of an ExternalLoads set (motion/external_loads.h) at
// the state's time, as OpenSim's ExternalForce::computeForce applies them: the
// force (and torque) re-expressed from its frame in ground, at its point
// re-expressed from the point's frame into the applied-to body.
#pragma once

#include <memory>
#include <vector>

#include "model/skeleton.h"
#include "motion/external_loads.h"

namespace sinew {

/// External loads bound to the bodies of one skeleton.
class BoundExternalLoads {
public:
    /// @throws ModelError naming the ExternalForce (file, line): a body that is
    /// not a segment of the model (or ground, for the frames), or a segment
    /// without a body of its own (a driven frame such as a massless patella).
    BoundExternalLoads(const Skeleton& skeleton, std::shared_ptr<const ExternalLoads> loads);

    const ExternalLoads& loads() const { return *loads_; }
    /// Adds every force at s.getTime() to `bodyForces` (one SpatialVec per
    /// mobilized body, in ground). `s` realized to Position.
    void addBodyForces(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces) const;

private:
    struct Bound {
        SimTK::MobilizedBodyIndex applied, forceFrame, pointFrame;
    };
    const Skeleton& skeleton_;
    std::shared_ptr<const ExternalLoads> loads_;
    std::vector<Bound> bound_;
};

/// Adds the weight m g of every body at its mass center (g: spec.gravity).
/// `s` realized to Position.
void addGravityBodyForces(const Skeleton& skeleton, const SimTK::State& s,
                          SimTK::Vector_<SimTK::SpatialVec>& bodyForces);

/// Adds a force element applying `loads` over time to the system (before
/// closeTopology). Throws as BoundExternalLoads.
void addExternalLoadsForce(Skeleton& skeleton, std::shared_ptr<const ExternalLoads> loads);

}  // namespace sinew

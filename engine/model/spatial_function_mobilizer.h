// A one-coordinate joint given by six spatial functions (OpenSim's CustomJoint
// with one coordinate: the Yamaguchi-Zajac planar knee, whose tibial
// translations are splines of the knee angle), as a Simbody custom mobilizer.
//
// It computes the same X_FM(q), H and HDot as MobilizedBody::FunctionBased,
// but without SimTK::Function's Vector arguments and derivative arrays: on the
// Delp 1990 leg that was a third of the cost of realizing positions.
// u = dq/dt (N = identity).
#pragma once

#include "model/joint_kinematics.h"

namespace sinew {

class SpatialFunctionMobilizer final : public SimTK::MobilizedBody::Custom::Implementation {
public:
    SpatialFunctionMobilizer(SimTK::SimbodyMatterSubsystem& matter, JointKinematics motion);

    /// Tells the mobilizer where its q and u live, so H can read them from the
    /// state without copying (call after realizeTopology).
    void bindStateIndices(SimTK::QIndex q, SimTK::UIndex u);

    Implementation* clone() const override { return new SpatialFunctionMobilizer(*this); }
    SimTK::Transform calcMobilizerTransformFromQ(const SimTK::State&, int nq, const SimTK::Real* q) const override;
    SimTK::SpatialVec multiplyByHMatrix(const SimTK::State& s, int nu, const SimTK::Real* u) const override;
    void multiplyByHTranspose(const SimTK::State& s, const SimTK::SpatialVec& F, int nu, SimTK::Real* f) const override;
    SimTK::SpatialVec multiplyByHDotMatrix(const SimTK::State& s, int nu, const SimTK::Real* u) const override;
    void multiplyByHDotTranspose(const SimTK::State& s, const SimTK::SpatialVec& F, int nu,
                                 SimTK::Real* f) const override;

private:
    double q(const SimTK::State& s) const;
    double qdot(const SimTK::State& s) const;

    JointKinematics motion_;
    SimTK::QIndex qIndex_;
    SimTK::UIndex uIndex_;
};

}  // namespace sinew

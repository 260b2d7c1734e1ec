#include "model/spatial_function_mobilizer.h"

namespace sinew {

SpatialFunctionMobilizer::SpatialFunctionMobilizer(SimTK::SimbodyMatterSubsystem& matter, JointKinematics motion)
    : Implementation(matter, 1, 1, 0), motion_(std::move(motion)) {}

void SpatialFunctionMobilizer::bindStateIndices(SimTK::QIndex q, SimTK::UIndex u) {
    qIndex_ = q;
    uIndex_ = u;
}

double SpatialFunctionMobilizer::q(const SimTK::State& s) const {
    return qIndex_.isValid() ? s.getQ()[qIndex_] : getQ(s)[0];
}

double SpatialFunctionMobilizer::qdot(const SimTK::State& s) const {
    return uIndex_.isValid() ? s.getU()[uIndex_] : getU(s)[0];  // u = qdot
}

SimTK::Transform SpatialFunctionMobilizer::calcMobilizerTransformFromQ(const SimTK::State&, int,
                                                                       const SimTK::Real* qv) const {
    return motion_.transform(qv[0]);
}

SimTK::SpatialVec SpatialFunctionMobilizer::multiplyByHMatrix(const SimTK::State& s, int,
                                                              const SimTK::Real* u) const {
    SimTK::Vec3 w, v;
    motion_.velocityColumn(q(s), w, v, nullptr, nullptr);
    return SimTK::SpatialVec(w * u[0], v * u[0]);
}

void SpatialFunctionMobilizer::multiplyByHTranspose(const SimTK::State& s, const SimTK::SpatialVec& F, int,
                                                    SimTK::Real* f) const {
    SimTK::Vec3 w, v;
    motion_.velocityColumn(q(s), w, v, nullptr, nullptr);
    f[0] = SimTK::dot(w, F[0]) + SimTK::dot(v, F[1]);
}

// HDot = dH/dq * qdot: H is expressed in F, so its time derivative in F is this.
SimTK::SpatialVec SpatialFunctionMobilizer::multiplyByHDotMatrix(const SimTK::State& s, int,
                                                                 const SimTK::Real* u) const {
    SimTK::Vec3 w, v, dw, dv;
    motion_.velocityColumn(q(s), w, v, &dw, &dv);
    const double k = qdot(s) * u[0];
    return SimTK::SpatialVec(dw * k, dv * k);
}

void SpatialFunctionMobilizer::multiplyByHDotTranspose(const SimTK::State& s, const SimTK::SpatialVec& F, int,
                                                       SimTK::Real* f) const {
    SimTK::Vec3 w, v, dw, dv;
    motion_.velocityColumn(q(s), w, v, &dw, &dv);
    f[0] = qdot(s) * (SimTK::dot(dw, F[0]) + SimTK::dot(dv, F[1]));
}

}  // namespace sinew

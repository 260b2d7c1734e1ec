#include "muscle/musculotendon_force.h"

#include <algorithm>

#include "math/scalar_function.h"
#include "muscle/muscle_model.h"
#include "path/path_points.h"

namespace sinew {

namespace {
// Scratch reused per thread, since Simbody may evaluate forces on several states at once.
thread_local std::vector<ActivePoint> points;
thread_local std::vector<SimTK::Vec3> directions;

// Static use: the poses of a state, found once per pose for all the muscles'
// elements (a lazy Position-stage cache entry of the force subsystem).
const PathPoses& cachedPathPoses(const Model::Impl& m, const SimTK::State& s) {
    const SimTK::Subsystem& sub = m.forces;
    if (sub.isCacheValueRealized(s, m.pathPoses))
        return SimTK::Value<PathPoses>::downcast(sub.getCacheEntry(s, m.pathPoses));
    PathPoses& pp = SimTK::Value<PathPoses>::updDowncast(sub.updCacheEntry(s, m.pathPoses));
    pp.update(m, s, false);
    sub.markCacheValueRealized(s, m.pathPoses);
    return pp;
}
}  // namespace

void PathPoses::update(const Model::Impl& m, const SimTK::State& s, bool velocities) {
    q.resize(m.coordinates.size());
    for (size_t c = 0; c < q.size(); ++c) q[c] = s.getQ()[m.qIndex[c]];
    const int nb = m.matter.getNumBodies();
    R.resize(nb);
    p.resize(nb);
    V.resize(velocities ? nb : 0);
    for (int b = 0; b < nb; ++b) {
        const SimTK::MobilizedBody& mobod = m.matter.getMobilizedBody(SimTK::MobilizedBodyIndex(b));
        const SimTK::Transform& X = mobod.getBodyTransform(s);
        R[b] = X.R().asMat33();
        p[b] = X.p();
        if (velocities) V[b] = mobod.getBodyVelocity(s);
    }
    driven.resize(m.drivenFrames.size());
    for (size_t f = 0; f < driven.size(); ++f) driven[f] = calcDrivenPose(m.drivenFrames[f], q[m.drivenFrames[f].coordinate]);
}

MusculotendonForce::MusculotendonForce(const Model::Impl& model, int muscle, const MuscleModel& muscleModel,
                                       const SimTK::GeneralForceSubsystem& forces, bool dynamics,
                                       std::shared_ptr<const ScalarFunction> excitation)
    : model_(model), muscle_(muscle), muscleModel_(muscleModel), forces_(forces), dynamics_(dynamics),
      rigidTendon_(muscleModel.rigidTendon()), excitation_(std::move(excitation)) {}

void MusculotendonForce::realizeTopology(SimTK::State& state) const {
    if (!dynamics_) {
        if (!model_.pathPoses.isValid())
            model_.pathPoses =
                forces_.allocateLazyCacheEntry(state, SimTK::Stage::Position, new SimTK::Value<PathPoses>());
        activation_ = forces_.allocateDiscreteVariable(state, SimTK::Stage::Dynamics, new SimTK::Value<double>(1.0));
        return;
    }
    activationZ_ = forces_.allocateZ(state, SimTK::Vector(1, 0.0));
    if (!rigidTendon_) fiberZ_ = forces_.allocateZ(state, SimTK::Vector(1, muscleModel_.minimumFiberLength()));
}

void MusculotendonForce::setActivation(SimTK::State& state, double a) const {
    if (dynamics_) forces_.updZ(state)[activationZ_] = a;
    else SimTK::Value<double>::updDowncast(forces_.updDiscreteVariable(state, activation_)) = a;
}

double MusculotendonForce::getActivation(const SimTK::State& state) const {
    if (dynamics_) return forces_.getZ(state)[activationZ_];
    return SimTK::Value<double>::downcast(forces_.getDiscreteVariable(state, activation_));
}

void MusculotendonForce::setFiberLength(SimTK::State& state, double lM) const {
    forces_.updZ(state)[fiberZ_] = lM;
}

double MusculotendonForce::getFiberLength(const SimTK::State& state) const { return forces_.getZ(state)[fiberZ_]; }

double MusculotendonForce::getExcitation(const SimTK::State& state) const {
    return excitation_ ? std::clamp(excitation_->value(state.getTime()), 0.0, 1.0) : 0.0;
}

double MusculotendonForce::pathAt(const SimTK::State& state, const PathPoses& pp, double* speed) const {
    // One look-up of each thread-local (each costs a __tls_get_addr call in a shared library).
    std::vector<ActivePoint>& pts = points;
    std::vector<SimTK::Vec3>& dirs = directions;
    collectActivePoints(model_.paths[muscle_], PoseView{pp.q.data(), pp.R.data(), pp.p.data(), pp.driven.data()},
                        pts);
    const double L = pathLengthAndDirections(pts, dirs);
    if (speed) {
        // dL/dt = sum_i g_i . v_i: each point's velocity is its body's at the
        // station plus its own motion along its coordinate (u = dq/dt).
        double v = 0.0;
        for (size_t i = 0; i < pts.size(); ++i) {
            const ActivePoint& pt = pts[i];
            SimTK::Vec3 vi = pp.V[pt.body][1] + pp.V[pt.body][0] % (pt.p_G - pp.p[pt.body]);
            if (pt.coordinate >= 0) vi += pt.ds_G * state.getU()[model_.uIndex[pt.coordinate]];
            v += SimTK::dot(dirs[i], vi);
        }
        *speed = v;
    }
    return L;
}

double MusculotendonForce::calcLength(const SimTK::State& state) const {
    thread_local PathPoses pp;
    pp.update(model_, state, false);
    return pathAt(state, pp, nullptr);
}

MuscleDynamics MusculotendonForce::calcDynamics(const SimTK::State& state, const PathPoses& pp) const {
    // Activation is a state the integrator moves; the muscle sees it within [0, 1].
    const double a = std::clamp(getActivation(state), 0.0, 1.0);
    if (rigidTendon_) {
        double vMT = 0.0;
        const double L = pathAt(state, pp, &vMT);
        return muscleModel_.rigidTendonDynamics(L, vMT, a);
    }
    return muscleModel_.fiberDynamics(pathAt(state, pp, nullptr), getFiberLength(state), a);
}

MuscleDynamics MusculotendonForce::calcDynamics(const SimTK::State& state) const {
    thread_local PathPoses pp;
    pp.update(model_, state, rigidTendon_);
    return calcDynamics(state, pp);
}

double MusculotendonForce::calcTendonForce(const SimTK::State& state) const {
    if (dynamics_) return calcDynamics(state).tendonForce;
    return muscleModel_.equilibrium(pathAt(state, cachedPathPoses(model_, state), nullptr), getActivation(state))
        .tendonForce;
}

void MusculotendonForce::applyTension(double T, const PathPoses& pp, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                                      SimTK::Vector& mobilityForces) const {
    if (T == 0.0) return;
    const std::vector<ActivePoint>& pts = points;
    const std::vector<SimTK::Vec3>& dirs = directions;
    // Simbody's force vectors are contiguous; their element access is out of line.
    SimTK::SpatialVec* F = &bodyForces[0];
    for (size_t i = 0; i < pts.size(); ++i) {
        const ActivePoint& pt = pts[i];
        const SimTK::Vec3 f = -T * dirs[i];
        // A force at a point of body B is, at B's origin, the force and its moment
        // (what MobilizedBody::applyForceToBodyPoint adds, without its lookups).
        F[pt.body] += SimTK::SpatialVec((pt.p_G - pp.p[pt.body]) % f, f);
        // The point also moves on its body with its coordinate: that work is a
        // generalized force on the coordinate itself (u = dq/dt).
        if (pt.coordinate >= 0) mobilityForces[model_.uIndex[pt.coordinate]] += SimTK::dot(f, pt.ds_G);
    }
}

void MusculotendonForce::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                                   SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const {
    if (dynamics_) return;  // evaluated by the MusculotendonForceSet
    const PathPoses& pp = cachedPathPoses(model_, state);
    const double T = muscleModel_.equilibrium(pathAt(state, pp, nullptr), getActivation(state)).tendonForce;
    applyTension(T, pp, bodyForces, mobilityForces);
}

MuscleDynamics MusculotendonForce::applyDynamics(const SimTK::State& state, const PathPoses& pp,
                                                 SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                                                 SimTK::Vector& mobilityForces) const {
    const MuscleDynamics d = calcDynamics(state, pp);  // leaves the path in the scratch
    applyTension(d.tendonForce, pp, bodyForces, mobilityForces);
    return d;
}

void MusculotendonForce::setStateDerivatives(const SimTK::State& state, double fiberVelocity,
                                             SimTK::Vector& zdot) const {
    zdot[activationZ_] = muscleModel_.activationRate(getExcitation(state), getActivation(state));
    if (!rigidTendon_) zdot[fiberZ_] = fiberVelocity;
}

const MuscleDynamics& MusculotendonForce::getDynamics(const SimTK::State& state) const {
    return SimTK::Value<std::vector<MuscleDynamics>>::downcast(forces_.getCacheEntry(state, dynamicsCache_))
        .get()[muscle_];
}

double MusculotendonForce::calcActivationRateSlope(const SimTK::State& state) const {
    // da/dt is linear in a on either side of a = u; a central difference of
    // the model's own rate gives -1/tau without knowing its time constants.
    const double u = getExcitation(state), a = getActivation(state), h = 1e-6;
    return (muscleModel_.activationRate(u, a + h) - muscleModel_.activationRate(u, a - h)) / (2 * h);
}

MusculotendonForceSet::MusculotendonForceSet(const Model::Impl& model, const SimTK::GeneralForceSubsystem& forces,
                                             std::vector<std::unique_ptr<MusculotendonForce>> muscles)
    : model_(model), forces_(forces), muscles_(std::move(muscles)) {
    for (const auto& m : muscles_) needVelocities_ = needVelocities_ || m->rigidTendon();
}

void MusculotendonForceSet::realizeTopology(SimTK::State& state) const {
    for (const auto& m : muscles_) m->realizeTopology(state);
    dynamics_ = forces_.allocateCacheEntry(
        state, SimTK::Stage::Dynamics,
        new SimTK::Value<std::vector<MuscleDynamics>>(std::vector<MuscleDynamics>(muscles_.size())));
    for (const auto& m : muscles_) m->dynamicsCache_ = dynamics_;
}

void MusculotendonForceSet::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                                      SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const {
    thread_local PathPoses pp;
    pp.update(model_, state, needVelocities_);
    std::vector<MuscleDynamics>& d =
        SimTK::Value<std::vector<MuscleDynamics>>::updDowncast(forces_.updCacheEntry(state, dynamics_));
    for (size_t i = 0; i < muscles_.size(); ++i) d[i] = muscles_[i]->applyDynamics(state, pp, bodyForces, mobilityForces);
}

void MusculotendonForceSet::realizeAcceleration(const SimTK::State& state) const {
    const std::vector<MuscleDynamics>& d =
        SimTK::Value<std::vector<MuscleDynamics>>::downcast(forces_.getCacheEntry(state, dynamics_));
    SimTK::Vector& zdot = forces_.updZDot(state);
    for (size_t i = 0; i < muscles_.size(); ++i) muscles_[i]->setStateDerivatives(state, d[i].fiberVelocity, zdot);
}

}  // namespace sinew

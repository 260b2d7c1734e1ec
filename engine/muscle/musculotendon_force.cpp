#include "muscle/musculotendon_force.h"

#include <algorithm>
#include <stdexcept>

#include "math/scalar_function.h"
#include "muscle/muscle_model.h"
#include "path/path_points.h"

namespace sinew {

using Excitations = std::vector<std::shared_ptr<const ScalarFunction>>;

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
        // One set of poses and one scratch per State for all the muscles
        // (Simbody evaluates the elements of one State one after another).
        if (muscle_ == 0) {
            posesCache_ = forces_.allocateLazyCacheEntry(state, SimTK::Stage::Position, new SimTK::Value<PathPoses>());
            scratchCache_ =
                forces_.allocateLazyCacheEntry(state, SimTK::Stage::Topology, new SimTK::Value<MuscleScratch>());
        }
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

namespace {
double excitationAt(const std::shared_ptr<const ScalarFunction>& u, double t) {
    return u ? std::clamp(u->value(t), 0.0, 1.0) : 0.0;
}
}  // namespace

const std::shared_ptr<const ScalarFunction>& MusculotendonForce::findExcitation(const SimTK::State& state) const {
    if (!dynamics_) return excitation_;
    return SimTK::Value<Excitations>::downcast(forces_.getDiscreteVariable(state, excitations_)).get()[muscle_];
}

void MusculotendonForce::setExcitation(SimTK::State& state, std::shared_ptr<const ScalarFunction> excitation) const {
    if (!dynamics_) throw std::logic_error("a muscle's excitation is an input of forward dynamics only");
    SimTK::Value<Excitations>::updDowncast(forces_.updDiscreteVariable(state, excitations_)).upd()[muscle_] =
        std::move(excitation);
}

double MusculotendonForce::getExcitation(const SimTK::State& state) const {
    return excitationAt(findExcitation(state), state.getTime());
}

MuscleScratch& MusculotendonForce::scratch(const SimTK::State& state) const {
    const SimTK::CacheEntryIndex index = dynamics_ ? scratchCache_ : model_.muscleForces[0]->scratchCache_;
    return SimTK::Value<MuscleScratch>::updDowncast(forces_.updCacheEntry(state, index)).upd();
}

const PathPoses& MusculotendonForce::cachedPathPoses(const SimTK::State& s) const {
    const SimTK::CacheEntryIndex index = model_.muscleForces[0]->posesCache_;
    if (forces_.isCacheValueRealized(s, index))
        return SimTK::Value<PathPoses>::downcast(forces_.getCacheEntry(s, index));
    PathPoses& pp = SimTK::Value<PathPoses>::updDowncast(forces_.updCacheEntry(s, index));
    pp.update(model_, s, false);
    forces_.markCacheValueRealized(s, index);
    return pp;
}

double MusculotendonForce::pathAt(const SimTK::State& state, const PathPoses& pp, PathScratch& path,
                                  double* speed) const {
    std::vector<ActivePoint>& pts = path.points;
    std::vector<SimTK::Vec3>& dirs = path.directions;
    collectActivePoints(model_.paths[muscle_], PoseView{pp.q.data(), pp.R.data(), pp.p.data(), pp.driven.data()},
                        pts, path.wraps);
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
    MuscleScratch& w = scratch(state);
    w.poses.update(model_, state, false);
    return pathAt(state, w.poses, w.path, nullptr);
}

MuscleDynamics MusculotendonForce::calcDynamics(const SimTK::State& state, const PathPoses& pp,
                                                PathScratch& path) const {
    // Activation is a state the integrator moves; the muscle sees it within [0, 1].
    const double a = std::clamp(getActivation(state), 0.0, 1.0);
    if (rigidTendon_) {
        double vMT = 0.0;
        const double L = pathAt(state, pp, path, &vMT);
        return muscleModel_.rigidTendonDynamics(L, vMT, a);
    }
    return muscleModel_.fiberDynamics(pathAt(state, pp, path, nullptr), getFiberLength(state), a);
}

MuscleDynamics MusculotendonForce::calcDynamics(const SimTK::State& state) const {
    MuscleScratch& w = scratch(state);
    w.poses.update(model_, state, rigidTendon_);
    return calcDynamics(state, w.poses, w.path);
}

double MusculotendonForce::calcTendonForce(const SimTK::State& state) const {
    if (dynamics_) return calcDynamics(state).tendonForce;
    return muscleModel_
        .equilibrium(pathAt(state, cachedPathPoses(state), scratch(state).path, nullptr), getActivation(state))
        .tendonForce;
}

void MusculotendonForce::applyTension(double T, const PathPoses& pp, const PathScratch& path,
                                      SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                                      SimTK::Vector& mobilityForces) const {
    if (T == 0.0) return;
    const std::vector<ActivePoint>& pts = path.points;
    const std::vector<SimTK::Vec3>& dirs = path.directions;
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
    const PathPoses& pp = cachedPathPoses(state);
    PathScratch& path = scratch(state).path;
    const double T = muscleModel_.equilibrium(pathAt(state, pp, path, nullptr), getActivation(state)).tendonForce;
    applyTension(T, pp, path, bodyForces, mobilityForces);
}

MuscleDynamics MusculotendonForce::applyDynamics(const SimTK::State& state, const PathPoses& pp, PathScratch& path,
                                                 SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                                                 SimTK::Vector& mobilityForces) const {
    const MuscleDynamics d = calcDynamics(state, pp, path);  // leaves the path in `path`
    applyTension(d.tendonForce, pp, path, bodyForces, mobilityForces);
    return d;
}

void MusculotendonForce::setStateDerivatives(const SimTK::State& state, double excitation, double fiberVelocity,
                                             SimTK::Vector& zdot) const {
    zdot[activationZ_] = muscleModel_.activationRate(excitation, getActivation(state));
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
    scratch_ = forces_.allocateLazyCacheEntry(state, SimTK::Stage::Topology, new SimTK::Value<MuscleScratch>());
    // The excitations the Model was built with are the State's defaults; a
    // run sets its own (setExcitation). They change zdot only, but a discrete
    // variable invalidates at least Stage::Dynamics in Simbody's contract.
    Excitations defaults;
    for (const auto& m : muscles_) defaults.push_back(m->excitation_);
    excitations_ =
        forces_.allocateDiscreteVariable(state, SimTK::Stage::Dynamics, new SimTK::Value<Excitations>(defaults));
    for (const auto& m : muscles_) {
        m->dynamicsCache_ = dynamics_;
        m->scratchCache_ = scratch_;
        m->excitations_ = excitations_;
    }
}

void MusculotendonForceSet::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                                      SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const {
    MuscleScratch& w = SimTK::Value<MuscleScratch>::updDowncast(forces_.updCacheEntry(state, scratch_)).upd();
    w.poses.update(model_, state, needVelocities_);
    std::vector<MuscleDynamics>& d =
        SimTK::Value<std::vector<MuscleDynamics>>::updDowncast(forces_.updCacheEntry(state, dynamics_));
    for (size_t i = 0; i < muscles_.size(); ++i)
        d[i] = muscles_[i]->applyDynamics(state, w.poses, w.path, bodyForces, mobilityForces);
}

void MusculotendonForceSet::realizeAcceleration(const SimTK::State& state) const {
    const std::vector<MuscleDynamics>& d =
        SimTK::Value<std::vector<MuscleDynamics>>::downcast(forces_.getCacheEntry(state, dynamics_));
    const Excitations& u = SimTK::Value<Excitations>::downcast(forces_.getDiscreteVariable(state, excitations_)).get();
    SimTK::Vector& zdot = forces_.updZDot(state);
    const double t = state.getTime();
    for (size_t i = 0; i < muscles_.size(); ++i)
        muscles_[i]->setStateDerivatives(state, excitationAt(u[i], t), d[i].fiberVelocity, zdot);
}

}  // namespace sinew

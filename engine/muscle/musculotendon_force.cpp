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

// What every muscle's path needs from a state's pose, found once per pose.
struct PathPoses {
    std::vector<double> q;
    std::vector<SimTK::Mat33> R;
    std::vector<SimTK::Vec3> p;
    std::vector<DrivenPose> driven;
};

const PathPoses& pathPosesAt(const Model::Impl& m, const SimTK::State& s) {
    const SimTK::Subsystem& sub = m.forces;
    if (sub.isCacheValueRealized(s, m.pathPoses))
        return SimTK::Value<PathPoses>::downcast(sub.getCacheEntry(s, m.pathPoses));
    PathPoses& pp = SimTK::Value<PathPoses>::updDowncast(sub.updCacheEntry(s, m.pathPoses));
    pp.q.resize(m.coordinates.size());
    for (size_t c = 0; c < pp.q.size(); ++c) pp.q[c] = s.getQ()[m.qIndex[c]];
    const int nb = m.matter.getNumBodies();
    pp.R.resize(nb);
    pp.p.resize(nb);
    for (int b = 0; b < nb; ++b) {
        const SimTK::Transform& X = m.matter.getMobilizedBody(SimTK::MobilizedBodyIndex(b)).getBodyTransform(s);
        pp.R[b] = X.R().asMat33();
        pp.p[b] = X.p();
    }
    pp.driven.resize(m.drivenFrames.size());
    for (size_t f = 0; f < pp.driven.size(); ++f)
        pp.driven[f] = calcDrivenPose(m.drivenFrames[f], pp.q[m.drivenFrames[f].coordinate]);
    sub.markCacheValueRealized(s, m.pathPoses);
    return pp;
}

// Each body's spatial velocity in ground, found once per state.
const std::vector<SimTK::SpatialVec>& bodyVelocitiesAt(const Model::Impl& m, const SimTK::State& s) {
    const SimTK::Subsystem& sub = m.forces;
    using Velocities = std::vector<SimTK::SpatialVec>;
    if (sub.isCacheValueRealized(s, m.bodyVelocities))
        return SimTK::Value<Velocities>::downcast(sub.getCacheEntry(s, m.bodyVelocities));
    Velocities& v = SimTK::Value<Velocities>::updDowncast(sub.updCacheEntry(s, m.bodyVelocities));
    v.resize(m.matter.getNumBodies());
    for (size_t b = 0; b < v.size(); ++b)
        v[b] = m.matter.getMobilizedBody(SimTK::MobilizedBodyIndex(static_cast<int>(b))).getBodyVelocity(s);
    sub.markCacheValueRealized(s, m.bodyVelocities);
    return v;
}

// The path's active points at a state, and its length.
double activePointsAt(const Model::Impl& m, int muscle, const SimTK::State& s) {
    const PathPoses& pp = pathPosesAt(m, s);
    collectActivePoints(m.paths[muscle], PoseView{pp.q.data(), pp.R.data(), pp.p.data(), pp.driven.data()}, points);
    return pathLengthAndDirections(points, directions);
}
}  // namespace

MusculotendonForce::MusculotendonForce(const Model::Impl& model, int muscle, const MuscleModel& muscleModel,
                                       const SimTK::GeneralForceSubsystem& forces, bool dynamics,
                                       std::shared_ptr<const ScalarFunction> excitation)
    : model_(model), muscle_(muscle), muscleModel_(muscleModel), forces_(forces), dynamics_(dynamics),
      rigidTendon_(muscleModel.rigidTendon()), excitation_(std::move(excitation)) {}

void MusculotendonForce::realizeTopology(SimTK::State& state) const {
    if (!model_.pathPoses.isValid()) {
        model_.pathPoses = forces_.allocateLazyCacheEntry(state, SimTK::Stage::Position, new SimTK::Value<PathPoses>());
        model_.bodyVelocities = forces_.allocateLazyCacheEntry(state, SimTK::Stage::Velocity,
                                                               new SimTK::Value<std::vector<SimTK::SpatialVec>>());
    }
    if (!dynamics_) {
        activation_ = forces_.allocateDiscreteVariable(state, SimTK::Stage::Dynamics, new SimTK::Value<double>(1.0));
        return;
    }
    activationZ_ = forces_.allocateZ(state, SimTK::Vector(1, 0.0));
    if (!rigidTendon_) {
        fiberZ_ = forces_.allocateZ(state, SimTK::Vector(1, muscleModel_.minimumFiberLength()));
        fiberVelocity_ = forces_.allocateCacheEntry(state, SimTK::Stage::Dynamics, new SimTK::Value<double>(0.0));
    }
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

double MusculotendonForce::pathAt(const SimTK::State& state, double* speed) const {
    const double L = activePointsAt(model_, muscle_, state);
    if (speed) {
        // dL/dt = sum_i g_i . v_i: each point's velocity is its body's at the
        // station plus its own motion along its coordinate (u = dq/dt).
        const std::vector<SimTK::SpatialVec>& V = bodyVelocitiesAt(model_, state);
        const PathPoses& pp = pathPosesAt(model_, state);
        double v = 0.0;
        for (size_t i = 0; i < points.size(); ++i) {
            const ActivePoint& pt = points[i];
            SimTK::Vec3 vi = V[pt.body][1] + V[pt.body][0] % (pt.p_G - pp.p[pt.body]);
            if (pt.coordinate >= 0) vi += pt.ds_G * state.getU()[model_.uIndex[pt.coordinate]];
            v += SimTK::dot(directions[i], vi);
        }
        *speed = v;
    }
    return L;
}

double MusculotendonForce::calcLength(const SimTK::State& state) const { return pathAt(state, nullptr); }

MuscleDynamics MusculotendonForce::calcDynamics(const SimTK::State& state) const {
    // Activation is a state the integrator moves; the muscle sees it within [0, 1].
    const double a = std::clamp(getActivation(state), 0.0, 1.0);
    if (rigidTendon_) {
        double vMT = 0.0;
        const double L = pathAt(state, &vMT);
        return muscleModel_.rigidTendonDynamics(L, vMT, a);
    }
    return muscleModel_.fiberDynamics(pathAt(state, nullptr), getFiberLength(state), a);
}

double MusculotendonForce::calcTendonForce(const SimTK::State& state) const {
    if (dynamics_) return calcDynamics(state).tendonForce;
    return muscleModel_.equilibrium(pathAt(state, nullptr), getActivation(state)).tendonForce;
}

void MusculotendonForce::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                                   SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const {
    double T = 0.0;
    if (dynamics_) {
        const MuscleDynamics d = calcDynamics(state);  // leaves the path in `points`
        T = d.tendonForce;
        if (!rigidTendon_)
            SimTK::Value<double>::updDowncast(forces_.updCacheEntry(state, fiberVelocity_)) = d.fiberVelocity;
    } else {
        T = muscleModel_.equilibrium(pathAt(state, nullptr), getActivation(state)).tendonForce;
    }
    if (T == 0.0) return;
    const PathPoses& pp = pathPosesAt(model_, state);
    for (size_t i = 0; i < points.size(); ++i) {
        const ActivePoint& pt = points[i];
        const SimTK::Vec3 f = -T * directions[i];
        // A force at a point of body B is, at B's origin, the force and its moment
        // (what MobilizedBody::applyForceToBodyPoint adds, without its lookups).
        bodyForces[pt.body] += SimTK::SpatialVec((pt.p_G - pp.p[pt.body]) % f, f);
        // The point also moves on its body with its coordinate: that work is a
        // generalized force on the coordinate itself (u = dq/dt).
        if (pt.coordinate >= 0) mobilityForces[model_.uIndex[pt.coordinate]] += SimTK::dot(f, pt.ds_G);
    }
}

void MusculotendonForce::realizeAcceleration(const SimTK::State& state) const {
    if (!dynamics_) return;
    SimTK::Vector& zdot = forces_.updZDot(state);
    zdot[activationZ_] = muscleModel_.activationRate(getExcitation(state), getActivation(state));
    if (!rigidTendon_) zdot[fiberZ_] = SimTK::Value<double>::downcast(forces_.getCacheEntry(state, fiberVelocity_));
}

}  // namespace sinew

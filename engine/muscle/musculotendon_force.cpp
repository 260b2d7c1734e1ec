#include "muscle/musculotendon_force.h"

#include "muscle/muscle_model.h"
#include "path/path_points.h"

namespace sinew {

namespace {
// The path's active points at a state; scratch reused per thread, since
// Simbody may evaluate forces on several states at once.
double activePointsAt(const Model::Impl& m, int muscle, const SimTK::State& s, std::vector<ActivePoint>& points,
                      std::vector<SimTK::Vec3>& g) {
    thread_local std::vector<double> q;
    thread_local std::vector<SimTK::Mat33> R;
    thread_local std::vector<SimTK::Vec3> p;
    thread_local std::vector<DrivenPose> driven;
    q.resize(m.coordinates.size());
    for (size_t c = 0; c < q.size(); ++c) q[c] = s.getQ()[m.qIndex[c]];
    const int nb = m.matter.getNumBodies();
    R.resize(nb);
    p.resize(nb);
    for (int b = 0; b < nb; ++b) {
        const SimTK::Transform& X = m.matter.getMobilizedBody(SimTK::MobilizedBodyIndex(b)).getBodyTransform(s);
        R[b] = X.R().asMat33();
        p[b] = X.p();
    }
    driven.resize(m.drivenFrames.size());
    for (size_t f = 0; f < driven.size(); ++f)
        driven[f] = calcDrivenPose(m.drivenFrames[f], q[m.drivenFrames[f].coordinate]);
    collectActivePoints(m.paths[muscle], PoseView{q.data(), R.data(), p.data(), driven.data()}, points);
    return pathLengthAndDirections(points, g);
}
}  // namespace

MusculotendonForce::MusculotendonForce(const Model::Impl& model, int muscle, const MuscleModel& muscleModel,
                                       const SimTK::GeneralForceSubsystem& forces)
    : model_(model), muscle_(muscle), muscleModel_(muscleModel), forces_(forces) {}

void MusculotendonForce::realizeTopology(SimTK::State& state) const {
    activation_ = forces_.allocateDiscreteVariable(state, SimTK::Stage::Dynamics, new SimTK::Value<double>(1.0));
}

void MusculotendonForce::setActivation(SimTK::State& state, double a) const {
    SimTK::Value<double>::updDowncast(forces_.updDiscreteVariable(state, activation_)) = a;
}

double MusculotendonForce::getActivation(const SimTK::State& state) const {
    return SimTK::Value<double>::downcast(forces_.getDiscreteVariable(state, activation_));
}

double MusculotendonForce::calcTendonForce(const SimTK::State& state) const {
    thread_local std::vector<ActivePoint> points;
    thread_local std::vector<SimTK::Vec3> g;
    const double L = activePointsAt(model_, muscle_, state, points, g);
    return muscleModel_.equilibrium(L, getActivation(state)).tendonForce;
}

void MusculotendonForce::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                                   SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const {
    thread_local std::vector<ActivePoint> points;
    thread_local std::vector<SimTK::Vec3> g;
    const double L = activePointsAt(model_, muscle_, state, points, g);
    const double T = muscleModel_.equilibrium(L, getActivation(state)).tendonForce;
    if (T == 0.0) return;
    for (size_t i = 0; i < points.size(); ++i) {
        const ActivePoint& pt = points[i];
        const SimTK::Vec3 f = -T * g[i];
        model_.matter.getMobilizedBody(SimTK::MobilizedBodyIndex(pt.body))
            .applyForceToBodyPoint(state, pt.station, f, bodyForces);
        // The point also moves on its body with its coordinate: that work is a
        // generalized force on the coordinate itself (u = dq/dt).
        if (pt.coordinate >= 0) mobilityForces[model_.uIndex[pt.coordinate]] += SimTK::dot(f, pt.ds_G);
    }
}

}  // namespace sinew

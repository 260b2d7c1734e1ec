#include "model/dynamics_elements.h"

#include "model/applied_loads.h"
#include "model/force_elements.h"

#include <cmath>

#include "model/function_adapter.h"
#include "spec/model_error.h"

namespace sinew {

namespace {

// One coordinate's passive moment: exponential springs beyond the range ends
// (ModelSpec::dynamics; zero moment and stiffness K/theta at the end itself,
// so the moment is continuous) and viscous damping.
struct JointMoment {
    double moment = 0.0, energy = 0.0;
    double stiffness = 0.0, damping = 0.0;  // -dM/dq, -dM/du
};

JointMoment jointMoment(const DynamicsSpec& d, const ModelCoordinate& c, double q, double u) {
    JointMoment j;
    if (c.motion != MotionType::Rotational) return j;
    j.moment = -d.jointDamping * u;
    j.damping = d.jointDamping;
    if (!c.clamped || c.locked) return j;
    const double K = d.jointLimitStiffness, theta = d.jointLimitTransition;
    // M = -K (exp(e/theta) - 1) for e = q - q_max > 0; its potential is
    // K theta (exp(e/theta) - 1) - K e. Mirror image below q_min.
    const double above = q - c.rangeMax, below = c.rangeMin - q;
    if (above > 0) {
        const double x = std::expm1(above / theta);
        j.moment -= K * x;
        j.energy = K * (theta * x - above);
        j.stiffness = K * (x + 1) / theta;
    } else if (below > 0) {
        const double x = std::expm1(below / theta);
        j.moment += K * x;
        j.energy = K * (theta * x - below);
        j.stiffness = K * (x + 1) / theta;
    }
    return j;
}

class PassiveJointForce final : public SimTK::Force::Custom::Implementation {
public:
    explicit PassiveJointForce(const Skeleton& m) : m_(m) {}
    void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                   SimTK::Vector& mobilityForces) const override {
        for (size_t c = 0; c < m_.coordinates.size(); ++c)
            mobilityForces[m_.uIndex[c]] +=
                jointMoment(m_.spec.dynamics, m_.coordinates[c], s.getQ()[m_.qIndex[c]], s.getU()[m_.uIndex[c]]).moment;
    }
    SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override {
        double e = 0.0;
        for (size_t c = 0; c < m_.coordinates.size(); ++c)
            e += jointMoment(m_.spec.dynamics, m_.coordinates[c], s.getQ()[m_.qIndex[c]], 0.0).energy;
        return e;
    }

private:
    const Skeleton& m_;
};

// All of one mobilizer's coordinates follow functions of time.
class PrescribedMobilizer final : public SimTK::Motion::Custom::Implementation {
public:
    explicit PrescribedMobilizer(std::vector<std::shared_ptr<const ScalarFunction>> q) : q_(std::move(q)) {}
    SimTK::Motion::Level getLevel(const SimTK::State&) const override { return SimTK::Motion::Position; }
    void calcPrescribedPosition(const SimTK::State& s, int nq, SimTK::Real* q) const override {
        for (int i = 0; i < nq; ++i) q[i] = q_[i]->value(s.getTime());
    }
    void calcPrescribedPositionDot(const SimTK::State& s, int nq, SimTK::Real* qdot) const override {
        for (int i = 0; i < nq; ++i) qdot[i] = q_[i]->derivative(s.getTime(), 1);
    }
    void calcPrescribedPositionDotDot(const SimTK::State& s, int nq, SimTK::Real* qdotdot) const override {
        for (int i = 0; i < nq; ++i) qdotdot[i] = q_[i]->derivative(s.getTime(), 2);
    }

private:
    std::vector<std::shared_ptr<const ScalarFunction>> q_;
};

// Forward dynamics of a moving joint whose whole subtree is massless is
// undefined: Simbody's accelerations come out NaN without an exception.
void refuseMasslessMovingSubtrees(const ModelSpec& spec) {
    DiagnosticList problems;
    for (const JointSpec* j : masslessMovingJoints(spec))
        problems.add(j->where, "joint '" + j->name + "'",
                     "moves segment '" + j->child + "', which has no mass and carries nothing with mass: forward "
                     "dynamics would be undefined (NaN accelerations). Give it mass, or lock or weld the joint");
    problems.throwIfAny();
}

}  // namespace

void addDynamicsElements(Skeleton& m, const ModelOptions& options) {
    const ModelSpec& spec = m.spec;
    refuseMasslessMovingSubtrees(spec);
    SimTK::Force::Gravity(m.forces, m.matter, SimTK::Vec3(spec.gravity[0], spec.gravity[1], spec.gravity[2]));
    SimTK::Force::Custom(m.forces, new PassiveJointForce(m));
    if (options.externalLoads) addExternalLoadsForce(m, options.externalLoads);
    addForceElements(m);  // contact, bushings, springs, coordinate limits (model/force_elements.h)

    // Prescribed coordinates, and locked ones (held at their default value
    // unless prescribed): a Motion where a mobilizer is driven whole (exact:
    // its q leave the integrated state), a PrescribedMotion constraint on each
    // coordinate otherwise. Only the prescribed ones are reported.
    std::map<int, std::shared_ptr<const ScalarFunction>> driven;
    for (const auto& [name, f] : options.prescribed) {
        auto it = m.coordinateByName.find(name);
        if (it == m.coordinateByName.end())
            throw ModelError(SourceLocation{spec.sourceFile, 0}, "coordinate '" + name + "'",
                             spec.findCoordinate(name) ? "is a dependent (coupled) coordinate and cannot be prescribed"
                                                       : "cannot be prescribed: the model has no such independent "
                                                         "coordinate");
        driven[it->second] = f;
    }
    for (size_t c = 0; c < m.coordinates.size(); ++c)
        if (m.coordinates[c].locked && !driven.count(static_cast<int>(c)))
            driven[static_cast<int>(c)] = makeConstant(m.coordinates[c].defaultValue);
    const auto reported = [&](int c) { return options.prescribed.count(m.coordinates[c].name) > 0; };
    std::map<SimTK::MobilizedBodyIndex, std::vector<int>> byBody;
    for (const auto& [c, f] : driven) byBody[m.coordinateBody[c]].push_back(c);
    for (auto& [body, coords] : byBody) {
        SimTK::MobilizedBody& mobod = m.matter.updMobilizedBody(body);
        int own = 0;
        for (const auto& c : m.coordinateBody) own += c == body;
        bool follower = false;
        for (const auto& fm : m.followers) follower = follower || fm.body == body;
        if (static_cast<int>(coords.size()) == own && !follower) {
            std::vector<std::shared_ptr<const ScalarFunction>> q(own);
            for (int c : coords) q[m.coordinateMobility[c]] = driven.at(c);
            SimTK::Motion::Custom(mobod, new PrescribedMobilizer(std::move(q)));
            for (int c : coords)
                if (reported(c)) m.prescribed.push_back({c, SimTK::ConstraintIndex()});
        } else {
            for (int c : coords) {
                SimTK::Constraint::PrescribedMotion pm(m.matter, new FunctionAdapter(driven.at(c), 1), body,
                                                       SimTK::MobilizerQIndex(m.coordinateMobility[c]));
                if (reported(c)) m.prescribed.push_back({c, pm.getConstraintIndex()});
            }
        }
    }
}

std::vector<double> prescribedForces(const Skeleton& m, const SimTK::State& s) {
    SimTK::Vector motion;
    m.matter.findMotionForces(s, motion);
    std::vector<double> out;
    for (const auto& p : m.prescribed) {
        if (!p.constraint.isValid()) {
            // Simbody's motion multipliers enter as M u' = f_applied - tau (like
            // constraint multipliers): the force the Motion applies is -tau.
            out.push_back(-motion[m.uIndex[p.coordinate]]);
            continue;
        }
        // The constraint's force on its one mobility, as a force applied to the system.
        const SimTK::Constraint& c = m.matter.getConstraint(p.constraint);
        const SimTK::Vector f = c.getConstrainedMobilityForcesAsVector(s);
        out.push_back(f.size() ? -f[0] : 0.0);
    }
    return out;
}

std::vector<double> passiveJointMoments(const Skeleton& m, const SimTK::State& s) {
    std::vector<double> out;
    for (size_t c = 0; c < m.coordinates.size(); ++c)
        out.push_back(
            jointMoment(m.spec.dynamics, m.coordinates[c], s.getQ()[m.qIndex[c]], s.getU()[m.uIndex[c]]).moment);
    return out;
}

void passiveJointSlopes(const Skeleton& m, const SimTK::State& s, std::vector<double>& stiffness,
                        std::vector<double>& damping) {
    const size_t n = m.coordinates.size();
    stiffness.resize(n);
    damping.resize(n);
    for (size_t c = 0; c < n; ++c) {
        const JointMoment j =
            jointMoment(m.spec.dynamics, m.coordinates[c], s.getQ()[m.qIndex[c]], s.getU()[m.uIndex[c]]);
        stiffness[c] = j.stiffness;
        damping[c] = j.damping;
    }
}

}  // namespace sinew

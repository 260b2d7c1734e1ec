#include "actuator/actuator_forces.h"

#include <algorithm>
#include <cmath>

#include "spec/model_error.h"

namespace sinew {

namespace {

std::string element(const ActuatorSpec& a) {
    return std::string(actuatorKindName(a.kind)) + " actuator '" + a.name + "'";
}

SimTK::Vec3 unit(const Vec3d& v) { return SimTK::UnitVec3(SimTK::Vec3(v[0], v[1], v[2])).asVec3(); }

}  // namespace

ActuatorForceSet::ActuatorForceSet(const Skeleton& m, const SimTK::GeneralForceSubsystem& forces)
    : m_(m), forces_(forces) {
    const auto body = [&](const ActuatorSpec& a, const std::string& segment) {
        if (segment != "ground") {
            const auto it = m.segments.find(segment);
            if (it == m.segments.end())
                throw ModelError(a.where, element(a), "segment '" + segment + "' is not in the model");
            // A driven frame (the patella) moves on its host as a function of
            // a coordinate: a force on it would need that motion's Jacobian.
            if (it->second.drivenFrame >= 0)
                throw ModelError(a.where, element(a),
                                 "segment '" + segment +
                                     "' has no body of its own (it follows a coupled coordinate); put the actuator "
                                     "on a segment with its own joint");
        }
        return m.placement(segment);
    };
    for (size_t i = 0; i < m.spec.actuators.size(); ++i) {
        const ActuatorSpec& a = m.spec.actuators[i];
        Bound b;
        b.spec = i;
        switch (a.kind) {
            case ActuatorKind::Coordinate: {
                const auto it = m.coordinateByName.find(a.coordinate);
                if (it == m.coordinateByName.end())
                    throw ModelError(a.where, element(a),
                                     "coordinate '" + a.coordinate +
                                         "' is a dependent (coupled) coordinate; Sinew actuates independent ones only");
                b.coordinate = it->second;
                break;
            }
            case ActuatorKind::Point:
                b.bodyA = body(a, a.body);
                b.unit = unit(a.direction);
                break;
            case ActuatorKind::Torque:
                b.bodyA = body(a, a.bodyA);
                if (!a.bodyB.empty()) b.bodyB = body(a, a.bodyB);
                b.unit = unit(a.axis);
                break;
        }
        actuators_.push_back(b);
    }
}

void ActuatorForceSet::realizeTopology(SimTK::State& state) const {
    controls_ = forces_.allocateDiscreteVariable(state, SimTK::Stage::Dynamics,
                                                 new SimTK::Value<Controls>(Controls(actuators_.size())));
}

void ActuatorForceSet::setControls(SimTK::State& state, Controls controls) const {
    if (controls.size() != actuators_.size())
        throw std::invalid_argument("setControls: " + std::to_string(controls.size()) + " controls for " +
                                    std::to_string(actuators_.size()) + " actuators");
    SimTK::Value<Controls>::updDowncast(forces_.updDiscreteVariable(state, controls_)).upd() = std::move(controls);
}

const std::shared_ptr<const ScalarFunction>& ActuatorForceSet::findControl(const SimTK::State& state, int i) const {
    return SimTK::Value<Controls>::downcast(forces_.getDiscreteVariable(state, controls_)).get().at(i);
}

double ActuatorForceSet::getControl(const SimTK::State& state, int i) const {
    const auto& f = findControl(state, i);
    const double u = f ? f->value(state.getTime()) : 0.0;
    const ActuatorSpec& a = spec(i);
    // std::clamp would hide a NaN control; it stays NaN for the divergence report.
    return std::isnan(u) ? u : std::min(std::max(u, a.minControl), a.maxControl);
}

void ActuatorForceSet::calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const {
    for (int i = 0; i < size(); ++i) {
        const Bound& b = actuators_[i];
        const ActuatorSpec& a = m_.spec.actuators[b.spec];
        const double F = getActuation(s, i);
        switch (a.kind) {
            case ActuatorKind::Coordinate:
                mobilityForces[m_.uIndex[b.coordinate]] += F;
                break;
            case ActuatorKind::Point: {
                // OpenSim's PointActuator::computeForce: the direction in the
                // body unless force_is_global; a global point is found in the
                // body at the state's pose.
                const SimTK::MobilizedBody& body = m_.matter.getMobilizedBody(b.bodyA);
                SimTK::Vec3 force = F * b.unit;
                if (!a.forceIsGlobal) force = body.getBodyRotation(s) * force;
                const SimTK::Vec3 p(a.point[0], a.point[1], a.point[2]);
                const SimTK::Vec3 station = a.pointIsGlobal ? body.findStationAtGroundPoint(s, p) : p;
                body.applyForceToBodyPoint(s, station, force, bodyForces);
                break;
            }
            case ActuatorKind::Torque: {
                // OpenSim's TorqueActuator::computeForce: +T on bodyA, -T on bodyB.
                const SimTK::MobilizedBody& bodyA = m_.matter.getMobilizedBody(b.bodyA);
                SimTK::Vec3 torque = F * b.unit;
                if (!a.torqueIsGlobal) torque = bodyA.getBodyRotation(s) * torque;
                bodyA.applyBodyTorque(s, torque, bodyForces);
                if (b.bodyB.isValid()) m_.matter.getMobilizedBody(b.bodyB).applyBodyTorque(s, -torque, bodyForces);
                break;
            }
        }
    }
}

const ActuatorForceSet* addActuatorForces(Skeleton& m) {
    if (m.spec.actuators.empty()) return nullptr;
    auto* set = new ActuatorForceSet(m, m.forces);
    SimTK::Force::Custom(m.forces, set);
    return set;
}

}  // namespace sinew

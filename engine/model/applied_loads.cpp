#include "model/applied_loads.h"

#include "spec/model_error.h"

namespace sinew {

namespace {

SimTK::Vec3 vec(const std::array<double, 3>& a) { return SimTK::Vec3(a[0], a[1], a[2]); }

// A force element that asks the bound loads for its body forces at the state's time.
class ExternalLoadsForce : public SimTK::Force::Custom::Implementation {
public:
    explicit ExternalLoadsForce(std::shared_ptr<const BoundExternalLoads> loads) : loads_(std::move(loads)) {}
    void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
        loads_->addBodyForces(s, bodyForces);
    }
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

private:
    std::shared_ptr<const BoundExternalLoads> loads_;
};

}  // namespace

BoundExternalLoads::BoundExternalLoads(const Skeleton& skeleton, std::shared_ptr<const ExternalLoads> loads)
    : skeleton_(skeleton), loads_(std::move(loads)) {
    for (const ExternalForceSpec& f : loads_->forces()) {
        const std::string element = "ExternalForce '" + f.name + "'";
        const auto body = [&](const std::string& name, const char* role, bool groundAllowed) {
            if (groundAllowed && name == "ground") return SimTK::MobilizedBodyIndex(SimTK::GroundIndex);
            const auto it = skeleton.segments.find(name);
            if (it == skeleton.segments.end())
                throw ModelError(f.where, element,
                                 std::string(role) + " '" + name + "' is not a body of the model '" +
                                     skeleton.spec.name + "'");
            if (it->second.drivenFrame >= 0)
                throw ModelError(f.where, element,
                                 std::string(role) + " '" + name +
                                     "' has no body of its own in Sinew (its pose follows a coupling): "
                                     "apply the load to the segment that carries it");
            return it->second.body;
        };
        Bound b;
        b.applied = body(f.appliedToBody, "applied_to_body", false);
        b.forceFrame = body(f.forceExpressedIn, "force_expressed_in_body", true);
        b.pointFrame = body(f.pointExpressedIn, "point_expressed_in_body", true);
        bound_.push_back(b);
    }
}

void BoundExternalLoads::addBodyForces(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces) const {
    const SimTK::SimbodyMatterSubsystem& matter = skeleton_.matter;
    const double t = s.getTime();
    for (size_t i = 0; i < bound_.size(); ++i) {
        const Bound& b = bound_[i];
        const ExternalForceSample f = loads_->evaluate(i, t);
        const SimTK::MobilizedBody& applied = matter.getMobilizedBody(b.applied);
        const SimTK::MobilizedBody& forceFrame = matter.getMobilizedBody(b.forceFrame);
        if (f.appliesForce) {
            const SimTK::Vec3 F_G = forceFrame.expressVectorInGroundFrame(s, vec(f.force));
            SimTK::Vec3 p_A(0);  // no point: the body's origin
            if (f.specifiesPoint) {
                const SimTK::MobilizedBody& pointFrame = matter.getMobilizedBody(b.pointFrame);
                p_A = pointFrame.findStationLocationInAnotherBody(s, vec(f.point), applied);
            }
            applied.applyForceToBodyPoint(s, p_A, F_G, bodyForces);
        }
        if (f.appliesTorque)
            applied.applyBodyTorque(s, forceFrame.expressVectorInGroundFrame(s, vec(f.torque)), bodyForces);
    }
}

void addGravityBodyForces(const Skeleton& skeleton, const SimTK::State& s,
                          SimTK::Vector_<SimTK::SpatialVec>& bodyForces) {
    const SimTK::Vec3 g(skeleton.spec.gravity[0], skeleton.spec.gravity[1], skeleton.spec.gravity[2]);
    const SimTK::SimbodyMatterSubsystem& matter = skeleton.matter;
    for (SimTK::MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
        const SimTK::MobilizedBody& body = matter.getMobilizedBody(b);
        const SimTK::MassProperties& mp = body.getBodyMassProperties(s);
        if (mp.getMass() == 0) continue;
        body.applyForceToBodyPoint(s, mp.getMassCenter(), mp.getMass() * g, bodyForces);
    }
}

void addExternalLoadsForce(Skeleton& skeleton, std::shared_ptr<const ExternalLoads> loads) {
    auto bound = std::make_shared<const BoundExternalLoads>(skeleton, std::move(loads));
    SimTK::Force::Custom(skeleton.forces, new ExternalLoadsForce(std::move(bound)));
}

}  // namespace sinew

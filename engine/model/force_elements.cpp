#include "model/force_elements.h"

#include <cmath>

#include "spec/model_error.h"

namespace sinew {

namespace {

// SimTK::Function::Step's quintic 10 s^3 - 15 s^4 + 6 s^5 from y0 at x0 to y1 at
// x1 (SimTK stepAny), which OpenSim's CoordinateLimitForce builds its
// stiffness ramps from.
double smoothStep(double y0, double y1, double x0, double x1, double x) {
    double s = (x - x0) / (x1 - x0);
    s = s < 0 ? 0 : (s > 1 ? 1 : s);
    return y0 + (y1 - y0) * s * s * s * (10 + s * (-15 + 6 * s));
}

// Potential of the ramp spring at penetration d >= 0 past the limit: the
// integral of K step(x / w) x from 0 to d, K d^2 t^3 (2 - 5/2 t + 6/7 t^2) at
// t = d / w < 1 and K (d^2 / 2 - w^2 / 7) beyond (OpenSim's computePotentialEnergy).
double rampEnergy(double K, double w, double d) {
    if (d <= 0) return 0.0;
    if (d >= w) return K * (0.5 * d * d - w * w / 7.0);
    const double t = d / w;
    return K * d * d * t * t * t * (2.0 - 2.5 * t + (6.0 / 7.0) * t * t);
}

class Builder {
public:
    explicit Builder(Skeleton& m) : m_(m) {}

    void run() {
        for (const ForceElementSpec& f : m_.spec.forceElements) {
            const std::string element = "force element '" + f.name + "'";
            switch (f.kind) {
                case ForceElementKind::HuntCrossley: huntCrossley(f, element); break;
                case ForceElementKind::SmoothSphereHalfSpace: smoothSphere(f, element); break;
                case ForceElementKind::Bushing: bushing(f, element); break;
                case ForceElementKind::PointToPointSpring: spring(f, element); break;
                case ForceElementKind::CoordinateLimit: coordinateLimit(f, element); break;
            }
        }
        for (const PointOnLineConstraintSpec& c : m_.spec.pointOnLineConstraints) pointOnLine(c);
        problems_.throwIfAny();
    }

private:
    // The body a segment's frame is fixed to and the frame in it; false (with
    // a problem) for a driven frame, whose place on its host moves.
    bool body(const std::string& segment, const FrameSpec& frame, const std::string& element,
              const SourceLocation& where, SimTK::MobilizedBodyIndex& b, SimTK::Transform& X) {
        if (segment != "ground" && m_.segments.at(segment).drivenFrame >= 0) {
            problems_.add(where, element,
                          "is attached to segment '" + segment +
                              "', which has no body of its own (its place follows a coupling): give it mass or attach "
                              "the element to its host segment");
            return false;
        }
        b = m_.placement(segment);
        X = toTransform(frame);
        return true;
    }

    // One contact set per force, as OpenSim's HuntCrossleyForce::extendAddToSystem,
    // in the system's one GeneralContactSubsystem. SimTK::HuntCrossleyForce keeps a
    // reference to the subsystem handle it is given, so it gets the system's own.
    void huntCrossley(const ForceElementSpec& f, const std::string& element) {
        if (!m_.system.hasContactSubsystem()) SimTK::GeneralContactSubsystem adopted(m_.system);
        SimTK::GeneralContactSubsystem& contacts = m_.system.updContactSubsystem();
        const SimTK::ContactSetIndex set = contacts.createContactSet();
        SimTK::HuntCrossleyForce force(m_.forces, contacts, set);
        force.setTransitionVelocity(f.transitionVelocity);
        for (const ContactParametersSpec& p : f.contactParameters)
            for (const std::string& name : p.geometry) {
                const ContactGeometrySpec& g = *m_.spec.findContactGeometry(name);
                SimTK::MobilizedBodyIndex b;
                SimTK::Transform X;
                if (!body(g.segment, g.frame, element + " geometry '" + name + "'", g.where, b, X)) continue;
                const SimTK::MobilizedBody& mobod = m_.matter.getMobilizedBody(b);
                if (g.kind == ContactGeometryKind::Sphere)
                    contacts.addBody(set, mobod, SimTK::ContactGeometry::Sphere(g.radius), X);
                else
                    contacts.addBody(set, mobod, SimTK::ContactGeometry::HalfSpace(), X);
                force.setBodyParameters(SimTK::ContactSurfaceIndex(contacts.getNumBodies(set) - 1), p.stiffness,
                                        p.dissipation, p.staticFriction, p.dynamicFriction, p.viscousFriction);
            }
    }

    void smoothSphere(const ForceElementSpec& f, const std::string& element) {
        const ContactGeometrySpec& sphere = *m_.spec.findContactGeometry(f.sphere);
        const ContactGeometrySpec& plane = *m_.spec.findContactGeometry(f.halfSpace);
        SimTK::MobilizedBodyIndex bs, bp;
        SimTK::Transform Xs, Xp;
        if (!body(sphere.segment, sphere.frame, element + " sphere '" + f.sphere + "'", sphere.where, bs, Xs) ||
            !body(plane.segment, plane.frame, element + " half_space '" + f.halfSpace + "'", plane.where, bp, Xp))
            return;
        SimTK::SmoothSphereHalfSpaceForce force(m_.forces);
        const ContactParametersSpec& p = f.material;
        force.setStiffness(p.stiffness);
        force.setDissipation(p.dissipation);
        force.setStaticFriction(p.staticFriction);
        force.setDynamicFriction(p.dynamicFriction);
        force.setViscousFriction(p.viscousFriction);
        force.setTransitionVelocity(f.transitionVelocity);
        force.setConstantContactForce(f.constantContactForce);
        force.setHertzSmoothing(f.hertzSmoothing);
        force.setHuntCrossleySmoothing(f.huntCrossleySmoothing);
        force.setContactSphereBody(m_.matter.getMobilizedBody(bs));
        force.setContactSphereLocationInBody(Xs.p());
        force.setContactSphereRadius(sphere.radius);
        force.setContactHalfSpaceBody(m_.matter.getMobilizedBody(bp));
        force.setContactHalfSpaceFrame(Xp);
    }

    void bushing(const ForceElementSpec& f, const std::string& element) {
        SimTK::MobilizedBodyIndex b1, b2;
        SimTK::Transform X1, X2;
        if (!body(f.segment1, f.frame1, element + " frame1", f.where, b1, X1) ||
            !body(f.segment2, f.frame2, element + " frame2", f.where, b2, X2))
            return;
        const Vec3d &kr = f.rotationalStiffness, &kt = f.translationalStiffness;
        const Vec3d &cr = f.rotationalDamping, &ct = f.translationalDamping;
        SimTK::Force::LinearBushing(m_.forces, m_.matter.getMobilizedBody(b1), X1, m_.matter.getMobilizedBody(b2), X2,
                                    SimTK::Vec6(kr[0], kr[1], kr[2], kt[0], kt[1], kt[2]),
                                    SimTK::Vec6(cr[0], cr[1], cr[2], ct[0], ct[1], ct[2]));
    }

    void spring(const ForceElementSpec& f, const std::string& element) {
        SimTK::MobilizedBodyIndex b1, b2;
        SimTK::Transform X1, X2;
        if (!body(f.segment1, f.frame1, element + " body1", f.where, b1, X1) ||
            !body(f.segment2, f.frame2, element + " body2", f.where, b2, X2))
            return;
        SimTK::Force::TwoPointLinearSpring(m_.forces, m_.matter.getMobilizedBody(b1), X1.p(),
                                           m_.matter.getMobilizedBody(b2), X2.p(), f.stiffness, f.restLength);
    }

    void pointOnLine(const PointOnLineConstraintSpec& c) {
        const std::string element = "point-on-line constraint '" + c.name + "'";
        SimTK::MobilizedBodyIndex bl, bf;
        SimTK::Transform Xl, Xf;
        FrameSpec line, follower;
        line.translation = c.pointOnLine;
        follower.translation = c.pointOnFollower;
        if (!body(c.lineSegment, line, element, c.where, bl, Xl) ||
            !body(c.followerSegment, follower, element, c.where, bf, Xf))
            return;
        SimTK::Constraint::PointOnLine(m_.matter.updMobilizedBody(bl),
                                       SimTK::UnitVec3(toVec3(c.lineDirection)), Xl.p(),
                                       m_.matter.updMobilizedBody(bf), Xf.p());
    }

    // The coordinate's q and u are bound when the topology is closed, after
    // the elements are added (closeTopology): the force reads them from the
    // skeleton then.
    void coordinateLimit(const ForceElementSpec& f, const std::string& element) {
        const auto it = m_.coordinateByName.find(f.coordinate);
        if (it == m_.coordinateByName.end()) {
            problems_.add(f.where, element,
                          "limits coordinate '" + f.coordinate +
                              "', which follows a coupling: limit its independent coordinate instead");
            return;
        }
        limits_.push_back({f, it->second});
    }

public:
    struct Limit {
        ForceElementSpec spec;
        int coordinate;
    };
    std::vector<Limit> limits_;

private:
    Skeleton& m_;
    DiagnosticList problems_;
};

// Every coordinate limit, reading q and u through the skeleton's indices
// (bound when the topology is closed, after the elements are added).
class CoordinateLimits final : public SimTK::Force::Custom::Implementation {
public:
    CoordinateLimits(const Skeleton& m, std::vector<Builder::Limit> limits) : m_(m), limits_(std::move(limits)) {}
    void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                   SimTK::Vector& mobilityForces) const override {
        for (const auto& l : limits_)
            mobilityForces[m_.uIndex[l.coordinate]] +=
                coordinateLimitForce(l.spec, s.getQ()[m_.qIndex[l.coordinate]], s.getU()[m_.uIndex[l.coordinate]]);
    }
    SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override {
        double total = 0.0;
        for (const auto& l : limits_) {
            double e = 0.0;
            coordinateLimitForce(l.spec, s.getQ()[m_.qIndex[l.coordinate]], 0.0, &e);
            total += e;
        }
        return total;
    }

private:
    const Skeleton& m_;
    std::vector<Builder::Limit> limits_;
};

}  // namespace

double coordinateLimitForce(const ForceElementSpec& f, double q, double u, double* energy) {
    const double w = f.transition;
    const double Kup = smoothStep(0.0, f.upperStiffness, f.upperLimit, f.upperLimit + w, q);
    const double Klow = smoothStep(f.lowerStiffness, 0.0, f.lowerLimit - w, f.lowerLimit, q);
    if (energy)
        *energy = rampEnergy(f.upperStiffness, w, q - f.upperLimit) + rampEnergy(f.lowerStiffness, w, f.lowerLimit - q);
    return -Kup * (q - f.upperLimit) + Klow * (f.lowerLimit - q) -
           f.damping * (Kup / f.upperStiffness + Klow / f.lowerStiffness) * u;
}

void addForceElements(Skeleton& m) {
    if (m.spec.forceElements.empty() && m.spec.pointOnLineConstraints.empty()) return;
    Builder b(m);
    b.run();
    if (!b.limits_.empty()) SimTK::Force::Custom(m.forces, new CoordinateLimits(m, std::move(b.limits_)));
}

}  // namespace sinew

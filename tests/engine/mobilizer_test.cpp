// Every joint adapter must move its body consistently: the velocity from its
// hinge matrix H equals the finite difference of its pose, for every
// coordinate. Where Simbody's general FunctionBased mobilizer is itself right
// (no constant rotation before a varying one: see joint_adapters.cpp), the
// specialized adapters (Pin, Gimbal, SpatialFunctionMobilizer) must equal it in
// pose, velocity, acceleration from udot (HDot, the Coriolis terms of dynamics)
// and J^T F (H transpose), at random states.
#include <gtest/gtest.h>

#include <random>

#include "math/scalar_function.h"
#include "model/joint_adapters.h"

namespace sinew {
namespace {

std::shared_ptr<const ScalarFunction> fn(const FunctionSpec& s) { return makeFunction(s); }

JointPlan plan(int n) {
    JointPlan p;
    p.numCoordinates = n;
    p.X_PF = SimTK::Transform(SimTK::Rotation(0.3, SimTK::UnitVec3(1, 2, 3)), SimTK::Vec3(0.1, -0.2, 0.05));
    p.X_BM = SimTK::Transform(SimTK::Rotation(-0.2, SimTK::UnitVec3(0, 1, 1)), SimTK::Vec3(0.01, 0.02, -0.03));
    for (int k = 0; k < 6; ++k) {
        p.functions[k] = fn(FunctionSpec::constant(0));
        p.axes[k] = SimTK::UnitVec3(SimTK::CoordinateAxis(k % 3));
    }
    return p;
}

struct Compared {
    double pose = 0, velocity = 0, acceleration = 0, force = 0;  // specialized vs FunctionBased
    double velocityFd[2] = {0, 0};  // |V - dX/dt by central differences|, each of the two
};

// |V_GB(u) - (X(q + h u) - X(q - h u)) / 2h| for the outer body.
double velocityAgainstFd(const SimTK::MultibodySystem& sys, const SimTK::MobilizedBody& mb, const SimTK::Vector& q,
                         const SimTK::Vector& u) {
    const double h = 1e-6;
    SimTK::State s = sys.getDefaultState();
    s.updQ() = q;
    s.updU() = u;
    sys.realize(s, SimTK::Stage::Velocity);
    const SimTK::SpatialVec V = mb.getBodyVelocity(s);
    const SimTK::Mat33 R = mb.getBodyTransform(s).R().asMat33();
    SimTK::Transform X[2];
    for (int k = 0; k < 2; ++k) {
        s.updQ() = q + (k ? -h : h) * u;
        sys.realize(s, SimTK::Stage::Position);
        X[k] = mb.getBodyTransform(s);
    }
    const SimTK::Mat33 W = (X[0].R().asMat33() - X[1].R().asMat33()) / (2 * h) * ~R;
    const SimTK::Vec3 w(W(2, 1), W(0, 2), W(1, 0));
    const SimTK::Vec3 v = (X[0].p() - X[1].p()) / (2 * h);
    return std::max((w - V[0]).norm(), (v - V[1]).norm());
}

// Builds `p` twice (specialized and FunctionBased) under a moving parent and compares.
Compared compare(JointPlan p, const std::string& expectedKind) {
    Compared worst;
    SimTK::MultibodySystem sys[2];
    std::unique_ptr<SimTK::SimbodyMatterSubsystem> matter[2];
    const SimTK::Body::Rigid body(SimTK::MassProperties(1.0, SimTK::Vec3(0.1, 0.2, 0), SimTK::UnitInertia(1)));
    for (int i = 0; i < 2; ++i) {
        matter[i] = std::make_unique<SimTK::SimbodyMatterSubsystem>(sys[i]);
        SimTK::MobilizedBody::Pin base(matter[i]->updGround(), SimTK::Transform(), body, SimTK::Transform());
        p.specialize = (i == 0);
        const AddedMobilizer added = addMobilizer(base, body, p);
        EXPECT_EQ(added.kind, i == 0 ? expectedKind : "FunctionBased");
        sys[i].realizeTopology();
    }
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> d(-1, 1);
    for (int trial = 0; trial < 20; ++trial) {
        const int n = 1 + p.numCoordinates;
        SimTK::Vector q(n), u(n), udot(n);
        for (int k = 0; k < n; ++k) q[k] = d(rng), u[k] = d(rng), udot[k] = d(rng);
        SimTK::Vector_<SimTK::SpatialVec> F(3);
        for (int b = 0; b < 3; ++b) F[b] = SimTK::SpatialVec(SimTK::Vec3(d(rng), d(rng), d(rng)), SimTK::Vec3(d(rng), d(rng), d(rng)));
        SimTK::Transform X[2];
        SimTK::SpatialVec V[2], A[2];
        SimTK::Vector f[2];
        for (int i = 0; i < 2; ++i) {
            SimTK::State s = sys[i].getDefaultState();
            s.updQ() = q;
            s.updU() = u;
            sys[i].realize(s, SimTK::Stage::Velocity);
            const SimTK::MobilizedBody& mb = matter[i]->getMobilizedBody(SimTK::MobilizedBodyIndex(2));
            X[i] = mb.getBodyTransform(s);
            V[i] = mb.getBodyVelocity(s);
            SimTK::Vector_<SimTK::SpatialVec> Agb;
            matter[i]->calcBodyAccelerationFromUDot(s, udot, Agb);
            A[i] = Agb[2];
            matter[i]->multiplyBySystemJacobianTranspose(s, F, f[i]);
        }
        for (int i = 0; i < 2; ++i)
            worst.velocityFd[i] = std::max(worst.velocityFd[i],
                                           velocityAgainstFd(sys[i], matter[i]->getMobilizedBody(SimTK::MobilizedBodyIndex(2)), q, u));
        worst.pose = std::max({worst.pose, (X[0].p() - X[1].p()).norm(),
                               (X[0].R().asMat33() - X[1].R().asMat33()).norm()});
        worst.velocity = std::max({worst.velocity, (V[0][0] - V[1][0]).norm(), (V[0][1] - V[1][1]).norm()});
        worst.acceleration = std::max({worst.acceleration, (A[0][0] - A[1][0]).norm(), (A[0][1] - A[1][1]).norm()});
        worst.force = std::max(worst.force, (f[0] - f[1]).normInf());
    }
    return worst;
}

void expectConsistent(const Compared& c) { EXPECT_LT(c.velocityFd[0], 1e-8); }

void expectSame(const Compared& c) {
    expectConsistent(c);
    EXPECT_LT(c.velocityFd[1], 1e-8);
    EXPECT_LT(c.pose, 1e-13);
    EXPECT_LT(c.velocity, 1e-13);
    EXPECT_LT(c.acceleration, 1e-12);
    EXPECT_LT(c.force, 1e-13);
}

TEST(Mobilizer, PinOnAlignedFrameEqualsFoldedFunctionBased) {
    JointPlan p = plan(1);
    p.functions[0] = fn(FunctionSpec::constant(0.2));  // constant rotation before the pin
    p.functions[1] = fn(FunctionSpec::identity());
    p.argument[1] = 0;
    p.identity[1] = true;
    p.axes[1] = SimTK::UnitVec3(-0.104529, -0.173649, 0.979244);
    p.functions[2] = fn(FunctionSpec::constant(-0.3));  // and after it
    p.functions[4] = fn(FunctionSpec::constant(0.01));  // a constant offset
    expectSame(compare(p, "Pin"));
}

TEST(Mobilizer, SimbodyFunctionBasedIgnoresALeadingConstantRotationInH) {
    // Why the adapters fold leading constant rotations into the frame: a raw
    // Simbody 3.7 FunctionBased with rotation1 = 0.2 rad (constant) about x and
    // rotation2 = q about an oblique axis reports the unturned axis as its
    // angular velocity. If a newer Simbody fixes this, this test says so.
    SimTK::MultibodySystem sys;
    SimTK::SimbodyMatterSubsystem matter(sys);
    const SimTK::Body::Rigid body(SimTK::MassProperties(1.0, SimTK::Vec3(0), SimTK::UnitInertia(1)));
    std::vector<const SimTK::Function*> f = {new SimTK::Function::Constant(0.2, 0),
                                             new SimTK::Function::Linear(SimTK::Vector(SimTK::Vec2(1, 0))),
                                             new SimTK::Function::Constant(0, 0), new SimTK::Function::Constant(0, 0),
                                             new SimTK::Function::Constant(0, 0), new SimTK::Function::Constant(0, 0)};
    std::vector<std::vector<int>> idx = {{}, {0}, {}, {}, {}, {}};
    const SimTK::Vec3 a(-0.104529, -0.173649, 0.979244);
    std::vector<SimTK::Vec3> axes = {SimTK::Vec3(1, 0, 0), a, SimTK::Vec3(0, 0, 1),
                                     SimTK::Vec3(1, 0, 0), SimTK::Vec3(0, 1, 0), SimTK::Vec3(0, 0, 1)};
    SimTK::MobilizedBody::FunctionBased mb(matter.updGround(), SimTK::Transform(), body, SimTK::Transform(), 1, f, idx, axes);
    sys.realizeTopology();
    const double err = velocityAgainstFd(sys, mb, SimTK::Vector(1, 0.4), SimTK::Vector(1, 1.0));
    EXPECT_GT(err, 0.01) << "Simbody's FunctionBased H now agrees with its pose; the folding may be dropped";
}

TEST(Mobilizer, PinWithoutConstantRotationsEqualsFunctionBased) {
    JointPlan p = plan(1);
    p.functions[0] = fn(FunctionSpec::identity());
    p.argument[0] = 0;
    p.identity[0] = true;
    p.axes[0] = SimTK::UnitVec3(0.78718, 0.604747, -0.120949);  // the subtalar axis
    p.functions[3] = fn(FunctionSpec::constant(0.01));
    expectSame(compare(p, "Pin"));
}

TEST(Mobilizer, FunctionBasedFallbackFoldsLeadingConstantRotations) {
    // Two coordinates (no specialized adapter): a constant tilt, then two
    // varying rotations, a varying translation.
    JointPlan p = plan(2);
    p.functions[0] = fn(FunctionSpec::constant(0.4));
    p.functions[1] = fn(FunctionSpec::identity());
    p.argument[1] = 0;
    p.functions[2] = fn(FunctionSpec::linear(0.5, 0.1));
    p.argument[2] = 1;
    p.functions[3] = fn(FunctionSpec::spline({-1, 0, 1}, {0.01, 0.0, 0.03}));
    p.argument[3] = 0;
    const Compared c = compare(p, "FunctionBased");
    expectSame(c);
}

TEST(Mobilizer, FunctionBasedFallbackRefusesAConstantRotationBetweenVaryingOnes) {
    JointPlan p = plan(2);
    p.functions[0] = fn(FunctionSpec::identity());
    p.argument[0] = 0;
    p.functions[1] = fn(FunctionSpec::constant(0.4));
    p.functions[2] = fn(FunctionSpec::identity());
    p.argument[2] = 1;
    SimTK::MultibodySystem sys;
    SimTK::SimbodyMatterSubsystem matter(sys);
    const SimTK::Body::Rigid body(SimTK::MassProperties(1.0, SimTK::Vec3(0), SimTK::UnitInertia(1)));
    EXPECT_THROW(addMobilizer(matter.updGround(), body, p), std::invalid_argument);
}

TEST(Mobilizer, GimbalOnAlignedFrameEqualsFunctionBased) {
    JointPlan p = plan(3);
    const SimTK::CoordinateAxis zxy[3] = {SimTK::ZAxis, SimTK::XAxis, SimTK::YAxis};  // the hip's order
    for (int k = 0; k < 3; ++k) {
        p.functions[k] = fn(FunctionSpec::identity());
        p.argument[k] = k;
        p.identity[k] = true;
        p.axes[k] = SimTK::UnitVec3(zxy[k]);
    }
    p.functions[3] = fn(FunctionSpec::constant(0.02));
    expectSame(compare(p, "Gimbal"));
}

TEST(Mobilizer, OpenSimPelvisBushingEqualsFunctionBased) {
    // gait2354's ground_pelvis: tilt, list, rotation about z, x, y, then tx,
    // ty, tz along x, y, z: a Bushing on frames turned by [z x y], its
    // translations (tz, tx, ty). compare() sets q and u in mobilizer order, so
    // both mobilizers see the same joint coordinates only through the
    // mapping: check it, then compare with the FunctionBased one at equal joint
    // coordinates.
    JointPlan p = plan(6);
    const SimTK::CoordinateAxis zxy[3] = {SimTK::ZAxis, SimTK::XAxis, SimTK::YAxis};
    for (int k = 0; k < 6; ++k) {
        p.functions[k] = fn(FunctionSpec::identity());
        p.argument[k] = k;
        p.identity[k] = true;
        p.axes[k] = SimTK::UnitVec3(k < 3 ? zxy[k] : SimTK::CoordinateAxis(k - 3));
    }
    SimTK::MultibodySystem sys[2];
    std::unique_ptr<SimTK::SimbodyMatterSubsystem> matter[2];
    const SimTK::Body::Rigid body(SimTK::MassProperties(1.0, SimTK::Vec3(0.1, 0.2, 0), SimTK::UnitInertia(1)));
    AddedMobilizer added[2];
    for (int i = 0; i < 2; ++i) {
        matter[i] = std::make_unique<SimTK::SimbodyMatterSubsystem>(sys[i]);
        p.specialize = (i == 0);
        added[i] = addMobilizer(matter[i]->updGround(), body, p);
        sys[i].realizeTopology();
    }
    EXPECT_EQ(added[0].kind, "Bushing");
    EXPECT_EQ(added[1].kind, "FunctionBased");
    const std::array<int, 6> expected{0, 1, 2, 4, 5, 3};
    EXPECT_EQ(added[0].mobility, expected);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> d(-1, 1);
    for (int trial = 0; trial < 10; ++trial) {
        double joint[6], rate[6];
        for (int k = 0; k < 6; ++k) joint[k] = d(rng), rate[k] = d(rng);
        SimTK::Transform X[2];
        SimTK::SpatialVec V[2];
        for (int i = 0; i < 2; ++i) {
            SimTK::State s = sys[i].getDefaultState();
            for (int k = 0; k < 6; ++k) {
                s.updQ()[added[i].mobility[k]] = joint[k];
                s.updU()[added[i].mobility[k]] = rate[k];
            }
            sys[i].realize(s, SimTK::Stage::Velocity);
            X[i] = added[i].mobod.getBodyTransform(s);
            V[i] = added[i].mobod.getBodyVelocity(s);
        }
        EXPECT_LT((X[0].p() - X[1].p()).norm(), 1e-14);
        EXPECT_LT((X[0].R().asMat33() - X[1].R().asMat33()).norm(), 1e-14);
        EXPECT_LT((V[0][0] - V[1][0]).norm(), 1e-13);
        EXPECT_LT((V[0][1] - V[1][1]).norm(), 1e-13);
    }
}

TEST(Mobilizer, PlanarWithTrailingConstantRotationsEqualsFunctionBased) {
    // leg6dof9musc's pelvis: tilt about z, then a constant -0.0139 rad about y
    // and 0 about x, translations along x and y; and one turned 0.3 rad about x too.
    for (const double about_x : {0.0, 0.3}) {
        JointPlan p = plan(3);
        p.functions[0] = fn(FunctionSpec::identity());
        p.argument[0] = 0;
        p.identity[0] = true;
        p.axes[0] = SimTK::UnitVec3(SimTK::ZAxis);
        p.functions[1] = fn(FunctionSpec::constant(-0.01391361));
        p.axes[1] = SimTK::UnitVec3(SimTK::YAxis);
        p.functions[2] = fn(FunctionSpec::constant(about_x));
        p.axes[2] = SimTK::UnitVec3(SimTK::XAxis);
        for (int k = 3; k < 5; ++k) {
            p.functions[k] = fn(FunctionSpec::identity());
            p.argument[k] = k - 2;
            p.identity[k] = true;
        }
        p.axes[3] = SimTK::UnitVec3(SimTK::XAxis);
        p.axes[4] = SimTK::UnitVec3(SimTK::YAxis);
        p.axes[5] = SimTK::UnitVec3(SimTK::ZAxis);
        expectSame(compare(p, "Planar"));
    }
}

TEST(Mobilizer, SpatialFunctionKneeEqualsFunctionBased) {
    // A knee with rotation and spline translations, plus a second varying
    // rotation so that the product rule in H-dot is exercised.
    JointPlan p = plan(1);
    p.functions[0] = fn(FunctionSpec::identity());
    p.argument[0] = 0;
    p.functions[1] = fn(FunctionSpec::spline({-2, -1, 0, 1}, {0.1, -0.05, 0.0, 0.2}));
    p.argument[1] = 0;
    p.axes[1] = SimTK::UnitVec3(0.2, 1, 0.1);
    p.functions[3] = fn(FunctionSpec::spline({-2.0944, -1.0472, -0.349066, 0.0, 0.2}, {-0.0032, 0.0041, -0.001, -0.00525, -0.007}));
    p.argument[3] = 0;
    p.functions[4] = fn(FunctionSpec::spline({-2.0944, -1.22173, -0.523599, 0.0}, {-0.4226, -0.4082, -0.399, -0.396}));
    p.argument[4] = 0;
    expectSame(compare(p, "SpatialFunction"));
}

}  // namespace
}  // namespace sinew

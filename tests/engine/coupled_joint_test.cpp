// A coupled joint whose segment has mass and a child (a URDF mimic joint, a
// patella with mass): its own mobilizer, whose q follows the independent
// coordinate, kept equal in dynamics by a CoordinateCoupler constraint.
// Checks: the pose follows f(q); moment arms across it equal -dL/dq by central
// differences (the chain rule through the follower); the constrained dynamics
// moves the follower with its leader; the muscles' generalized forces, with the
// follower's added to its coordinate's (virtual work: dq_follower = dq), equal
// tendon force times moment arm.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "model/model_impl.h"
#include "muscle/muscle_model.h"
#include "muscle/musculotendon_force.h"
#include "path/geometry_workspace.h"
#include "support/moment_arm_check.h"
#include "support/plugins.h"
#include "test_models.h"

namespace sinew::test {
namespace {

TEST(CoupledJoint, FingerWithMassGetsItsOwnMobilizerThatFollowsTheShoulder) {
    Model model(mimicArmModel());
    EXPECT_EQ(model.mobilizerKind("finger"), "SpatialFunction (follows shoulder)");
    EXPECT_EQ(model.coordinates().size(), 2u);  // shoulder, wrist
    EXPECT_EQ(model.findCoordinate("finger"), -1);
    EXPECT_EQ(model.impl().matter.getNumConstraints(), 1);
}

TEST(CoupledJoint, FingerPoseIsTheCouplingOfTheShoulderAngle) {
    Model model(mimicArmModel());
    GeometryWorkspace ws(model);
    const int shoulder = model.coordinateIndex("shoulder");
    double worst = 0;
    for (double q : {-1.2, -0.3, 0.0, 0.7, 1.5}) {
        std::vector<double> pose = model.defaultPose();
        pose[shoulder] = q;
        ws.setPose(pose);
        std::array<double, 9> Ra, Rf;
        std::array<double, 3> pa, pf;
        ws.segmentPose("arm", Ra, pa);
        ws.segmentPose("finger", Rf, pf);
        // Finger in arm: F (translation (0.05, -0.3, 0.02), body-fixed XYZ
        // (0.3, -0.2, 0.1)) then Rz(d) and 0.02 d along F's x, d = -1.5 q + 0.25.
        const double d = -1.5 * q + 0.25;
        const SimTK::Rotation RF(SimTK::BodyRotationSequence, 0.3, SimTK::XAxis, -0.2, SimTK::YAxis, 0.1, SimTK::ZAxis);
        const SimTK::Transform X_AF(RF, SimTK::Vec3(0.05, -0.3, 0.02));
        const SimTK::Transform X_AFinger = X_AF * SimTK::Transform(SimTK::Rotation(d, SimTK::ZAxis), SimTK::Vec3(0.02 * d, 0, 0));
        SimTK::Mat33 R_GA, R_GF;
        for (int i = 0; i < 3; ++i)
            for (int k = 0; k < 3; ++k) R_GA(i, k) = Ra[i * 3 + k], R_GF(i, k) = Rf[i * 3 + k];
        const SimTK::Vec3 p = SimTK::Vec3(pa[0], pa[1], pa[2]) + R_GA * X_AFinger.p();
        const SimTK::Mat33 R = R_GA * X_AFinger.R().asMat33();
        for (int i = 0; i < 3; ++i) {
            worst = std::max(worst, std::abs(p[i] - pf[i]));
            for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(R(i, k) - R_GF(i, k)));
        }
    }
    EXPECT_LE(worst, 1e-14);
}

TEST(CoupledJoint, MomentArmsAcrossTheFollowerMatchFiniteDifferences) {
    Model model(mimicArmModel());
    const MomentArmCheck r = checkMomentArms(model, 200, 7);
    std::printf("mimic arm: max |r_jacobian - r_fd| = %.3g m over %ld comparisons\n", r.maxError, r.comparisons);
    EXPECT_LE(r.maxError, 1e-9) << r.worst;
    EXPECT_GT(r.nonZeroSpanned, 300);
    // Every muscle spans the shoulder: two only through the follower.
    for (int m = 0; m < model.numMuscles(); ++m) {
        const auto& spanned = model.spannedCoordinates(m);
        EXPECT_NE(std::find(spanned.begin(), spanned.end(), model.coordinateIndex("shoulder")), spanned.end())
            << model.muscleName(m);
    }
}

TEST(CoupledJoint, DynamicsMovesTheFollowerWithItsLeader) {
    // A torque on the wrist and a force pulling the tip, from rest: the
    // constraint q_finger - q_shoulder = 0 holds at the acceleration level, so
    // the follower's qdotdot equals the shoulder's (Simbody's constrained
    // forward dynamics, calcAcceleration).
    Model model(mimicArmModel());
    const Model::Impl& m = model.impl();
    SimTK::State s = m.defaultState;
    std::vector<double> pose = model.defaultPose();
    pose[model.coordinateIndex("shoulder")] = 0.4;
    pose[model.coordinateIndex("wrist")] = -0.2;
    m.setCoordinateValues(s, pose);
    m.system.realize(s, SimTK::Stage::Dynamics);
    SimTK::Vector mobilityForces(s.getNU(), 0.0), udot;
    mobilityForces[m.uIndex[model.coordinateIndex("wrist")]] = 0.5;
    SimTK::Vector_<SimTK::SpatialVec> bodyForces(m.matter.getNumBodies(), SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0))), A_GB;
    bodyForces[m.segments.at("tip").body] = SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(3.0, -9.8, 1.0));
    m.matter.calcAcceleration(s, mobilityForces, bodyForces, udot, A_GB);
    const double shoulder = udot[m.uIndex[model.coordinateIndex("shoulder")]];
    const double follower = udot[m.followers.at(0).u];
    std::printf("shoulder udot %.9g, follower udot %.9g rad/s^2\n", shoulder, follower);
    EXPECT_TRUE(std::isfinite(shoulder));
    EXPECT_GT(std::abs(shoulder), 1e-2);  // the forces do move it
    EXPECT_NEAR(follower, shoulder, 1e-9 * std::abs(shoulder));
}

TEST(CoupledJoint, GeneralizedForcesThroughTheFollowerAreMomentArmsTimesTendonForce) {
    loadBuildPlugins();  // the zajac muscle model
    Model model(mimicArmModel(), ModelOptions{true, false});
    const Model::Impl& m = model.impl();
    GeometryWorkspace ws(model);
    const size_t nc = model.coordinates().size();
    std::vector<double> arms(nc);
    double worst = 0, largest = 0;
    for (double shoulder : {-1.0, 0.2, 1.3}) {
        const std::vector<double> q{shoulder, 0.5};
        ws.setPose(q);
        SimTK::State s = m.defaultState;
        m.setCoordinateValues(s, q);
        m.system.realize(s, SimTK::Stage::Position);
        for (int k = 0; k < model.numMuscles(); ++k) {
            SimTK::Vector_<SimTK::SpatialVec> bodyForces(m.matter.getNumBodies(), SimTK::SpatialVec(SimTK::Vec3(0)));
            SimTK::Vector_<SimTK::Vec3> particles;
            SimTK::Vector mobility(s.getNU(), 0.0), generalized;
            m.muscleForces[k]->calcForce(s, bodyForces, particles, mobility);
            m.matter.multiplyBySystemJacobianTranspose(s, bodyForces, generalized);
            generalized += mobility;
            for (const auto& f : m.followers) generalized[m.uIndex[f.coordinate]] += generalized[f.u];
            const double T = m.muscleForces[k]->calcTendonForce(s);
            ws.lengthAndMomentArms(k, arms.data());
            for (size_t c = 0; c < nc; ++c) {
                worst = std::max(worst, std::abs(generalized[m.uIndex[c]] - T * arms[c]) / std::max(1.0, std::abs(T * arms[c])));
                largest = std::max(largest, std::abs(T * arms[c]));
            }
        }
    }
    std::printf("mimic arm: max relative |f - T r| = %.3g, largest moment %.3g N m\n", worst, largest);
    EXPECT_LT(worst, 1e-9);
    EXPECT_GT(largest, 1.0);
}

}  // namespace
}  // namespace sinew::test

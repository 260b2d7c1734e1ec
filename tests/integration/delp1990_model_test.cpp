// The shipped Delp 1990 right leg, built on Simbody: structure, exact moment
// arms for all 43 muscles, the patella driven by its couplers, and muscle groups
// that agree with the signs of their moment arms.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "math/simm_spline.h"
#include "model/model.h"
#include "path/geometry_workspace.h"
#include "plugin/registry.h"
#include "support/moment_arm_check.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

const Model& delp1990() {
    static std::unique_ptr<Model> model = [] {
        loadBuildPlugins();
        return std::make_unique<Model>(readModelFile(shippedModel("delp1990")));
    }();
    return *model;
}

TEST(Delp1990, StructureAndNames) {
    const Model& m = delp1990();
    EXPECT_EQ(m.spec().segments.size(), 7u);
    EXPECT_EQ(m.numMuscles(), 43);
    EXPECT_EQ(m.muscleName(0), "glut_med1_r");
    EXPECT_EQ(m.muscleName(42), "ext_hal_r");
    std::string names;
    for (const auto& c : m.coordinates()) names += c.name + " ";
    EXPECT_EQ(names, "hip_flexion_r hip_adduction_r hip_rotation_r knee_angle_r ankle_angle_r subtalar_angle_r "
                     "mtp_angle_r ");
    const auto& knee = m.coordinates()[m.coordinateIndex("knee_angle_r")];
    EXPECT_NEAR(knee.rangeMin, -2.0944, 1e-15);  // -120 deg, flexion negative
    EXPECT_EQ(knee.rangeMax, 0.0);
    EXPECT_EQ(m.mobilizerKind("ground_pelvis"), "Weld");
    EXPECT_EQ(m.mobilizerKind("hip_r"), "Gimbal");
    EXPECT_EQ(m.mobilizerKind("knee_r"), "SpatialFunction");
    EXPECT_EQ(m.mobilizerKind("tibiopatellar_r"), "driven frame");
    EXPECT_EQ(m.mobilizerKind("ankle_r"), "Pin");
    EXPECT_EQ(m.mobilizerKind("subtalar_r"), "Pin");
    EXPECT_EQ(m.mobilizerKind("mtp_r"), "Pin");
}

TEST(Delp1990, MomentArmsByJacobianMatchFiniteDifferencesForAll43Muscles) {
    const Model& m = delp1990();
    const MomentArmCheck r = checkMomentArms(m, 200, 1990);
    std::printf("delp1990: max |r_jacobian - r_fd| = %.3g m over %ld comparisons, %ld with |r| > 1 mm "
                "(%d poses, %d with a muscle skipped near a switch)\n",
                r.maxError, r.comparisons, r.nonZeroSpanned, r.posesChecked, r.posesSkipped);
    EXPECT_LE(r.maxError, 1e-7) << r.worst;
    EXPECT_GT(r.nonZeroSpanned, 10000);
}

TEST(Delp1990, PatellaFollowsItsCouplersAtTheKnots) {
    const Model& m = delp1990();
    GeometryWorkspace ws(m);
    const int knee = m.coordinateIndex("knee_angle_r");
    std::map<std::string, const CouplingSpec*> byDependent;
    for (const auto& c : m.spec().couplings) byDependent[c.dependent] = &c;
    ASSERT_EQ(byDependent.size(), 4u);
    auto splineOf = [&](const std::string& dep) {
        const FunctionSpec& f = byDependent.at(dep)->function;
        return SimmSpline(f.x, f.y);
    };
    const SimmSpline angle = splineOf("patella_angle_r"), tx = splineOf("patella_tx_r"), ty = splineOf("patella_ty_r"),
                     tz = splineOf("patella_tz_r");
    int checked = 0;
    for (const auto* spline : {&angle, &tx, &ty}) {
        for (size_t k = 0; k < spline->x().size(); ++k) {
            const double q = spline->x()[k];
            const auto& kc = m.coordinates()[knee];
            if (q < kc.rangeMin || q > kc.rangeMax) continue;
            std::vector<double> pose = m.defaultPose();
            pose[knee] = q;
            ws.setPose(pose);
            std::array<double, 9> Rt, Rp;
            std::array<double, 3> pt, pp;
            ws.segmentPose("tibia_r", Rt, pt);
            ws.segmentPose("patella_r", Rp, pp);
            // Patella in tibia: R = Rt^T Rp, p = Rt^T (pp - pt). BothLegs' tp joint:
            // rotation about z by patella_angle, translation (tx, ty, tz).
            double R[9], p[3];
            for (int i = 0; i < 3; ++i) {
                p[i] = 0;
                for (int r = 0; r < 3; ++r) p[i] += Rt[r * 3 + i] * (pp[r] - pt[r]);
                for (int j = 0; j < 3; ++j) {
                    R[i * 3 + j] = 0;
                    for (int r = 0; r < 3; ++r) R[i * 3 + j] += Rt[r * 3 + i] * Rp[r * 3 + j];
                }
            }
            const double expected = spline == &angle ? angle.y()[k] : angle.value(q);
            EXPECT_NEAR(std::atan2(R[3], R[0]), expected, 1e-12) << "knee " << q;
            EXPECT_NEAR(R[8], 1.0, 1e-12);
            EXPECT_NEAR(p[0], spline == &tx ? tx.y()[k] : tx.value(q), 1e-12) << "knee " << q;
            EXPECT_NEAR(p[1], spline == &ty ? ty.y()[k] : ty.value(q), 1e-12) << "knee " << q;
            EXPECT_NEAR(p[2], tz.value(q), 1e-12);
            ++checked;
        }
    }
    EXPECT_GE(checked, 15);
}

TEST(Delp1990, GroupsAgreeWithTheSignsOfTheirMomentArms) {
    // r = -dL/dq; with OpenSim's signs, flexion of the hip, adduction, knee
    // extension (knee flexion is negative) and dorsiflexion are positive q.
    const Model& m = delp1990();
    GeometryWorkspace ws(m);
    ws.setPose(m.defaultPose());
    const std::map<std::string, std::pair<std::string, int>> action = {
        {"hip_flexors", {"hip_flexion_r", +1}},    {"hip_extensors", {"hip_flexion_r", -1}},
        {"hip_adductors", {"hip_adduction_r", +1}}, {"hip_abductors", {"hip_adduction_r", -1}},
        {"knee_extensors", {"knee_angle_r", +1}},  {"knee_flexors", {"knee_angle_r", -1}},
        {"dorsiflexors", {"ankle_angle_r", +1}},   {"plantarflexors", {"ankle_angle_r", -1}}};
    std::vector<double> arms(m.coordinates().size());
    int checked = 0;
    for (const auto& g : m.spec().groups) {
        auto it = action.find(g.name);
        if (it == action.end()) continue;
        const int c = m.coordinateIndex(it->second.first);
        for (const auto& name : g.muscles) {
            ws.lengthAndMomentArms(m.findMuscle(name), arms.data());
            EXPECT_GT(arms[c] * it->second.second, 0.0) << g.name << ": " << name << " r = " << arms[c];
            ++checked;
        }
    }
    EXPECT_GE(checked, 35);
}

}  // namespace
}  // namespace sinew::test

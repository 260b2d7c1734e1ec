// The shipped Delp 1990 right leg, built on Simbody: structure, exact moment
// arms for all 43 muscles, the patella driven by its couplers, and muscle groups
// that agree with the signs of their moment arms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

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

// ---- the marker set (models/delp1990/README.md, "Markers") -----------------------

using Point = std::array<double, 3>;

Point inGround(GeometryWorkspace& ws, const std::string& segment, const Vec3d& p_S) {
    std::array<double, 9> R;
    Point o;
    ws.segmentPose(segment, R, o);
    return {o[0] + R[0] * p_S[0] + R[1] * p_S[1] + R[2] * p_S[2], o[1] + R[3] * p_S[0] + R[4] * p_S[1] + R[5] * p_S[2],
            o[2] + R[6] * p_S[0] + R[7] * p_S[1] + R[8] * p_S[2]};
}
Point originOf(GeometryWorkspace& ws, const std::string& segment) { return inGround(ws, segment, {0, 0, 0}); }
double distance(const Point& a, const Point& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }
Point midpoint(const Point& a, const Point& b) { return {(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2}; }

struct Markers {
    GeometryWorkspace ws;
    explicit Markers(const Model& m, const std::vector<double>& pose) : ws(m), model(m) { ws.setPose(pose); }
    Point operator[](const std::string& name) {
        const MarkerSpec* k = model.spec().findMarker(name);
        if (!k) throw std::runtime_error("delp1990 has no marker " + name);
        return inGround(ws, k->segment, k->location);
    }
    const Model& model;
};

// A lateral and a medial marker either side of a joint centre (lateral: +z, more
// than 3 cm out each), `width` apart within [minWidth, maxWidth], their midpoint
// within `offset` of the centre.
void expectAPair(const Point& lateral, const Point& medial, const Point& centre, double minWidth, double maxWidth,
                 double offset, const char* joint) {
    EXPECT_GT(lateral[2], centre[2] + 0.03) << joint;
    EXPECT_LT(medial[2], centre[2] - 0.03) << joint;
    EXPECT_GT(distance(lateral, medial), minWidth) << joint;
    EXPECT_LT(distance(lateral, medial), maxWidth) << joint;
    EXPECT_LT(distance(midpoint(lateral, medial), centre), offset) << joint;
}

TEST(Delp1990, MarkersSitOnTheBonesTheyAreNamedFor) {
    // Every marker of the set on the segment its name says (the gait2354 names),
    // and only pelvis and right-leg markers: the model is a right leg.
    const Model& m = delp1990();
    const std::vector<std::pair<std::string, std::string>> bone = {
        {"R.ASIS", "pelvis"},   {"L.ASIS", "pelvis"},     {"V.Sacral", "pelvis"},  {"R.Thigh.", "femur_r"},
        {"R.Knee.", "femur_r"}, {"R.Shank.", "tibia_r"},  {"R.Ankle.", "tibia_r"}, {"R.Heel", "calcn_r"},
        {"R.Midfoot.", "calcn_r"}, {"R.Toe.", "calcn_r"}};
    std::map<std::string, int> perSegment;
    for (const auto& k : m.spec().markers) {
        const auto it = std::find_if(bone.begin(), bone.end(), [&](const auto& b) { return k.name.rfind(b.first, 0) == 0; });
        ASSERT_NE(it, bone.end()) << k.name << " is not a pelvis or right-leg marker of the gait2354 set";
        EXPECT_EQ(k.segment, it->second) << k.name;
        EXPECT_FALSE(k.fixed) << k.name << ": gait2354 lets marker placement move every marker";
        ++perSegment[k.segment];
    }
    // Scaling and IK need at least three markers on every segment they fit
    // (the pelvis, femur, tibia and foot each have 3 or more; talus and toes none).
    for (const char* segment : {"pelvis", "femur_r", "tibia_r", "calcn_r"}) EXPECT_GE(perSegment[segment], 3) << segment;
    EXPECT_EQ(m.spec().markers.size(), 19u);
}

TEST(Delp1990, MarkersAreWhereAGaitLabPutsThemInTheDefaultPose) {
    // Axes: x anterior, y up, z lateral (right). Joint centres are the segment
    // origins: hip = femur_r, knee = tibia_r, ankle = talus_r, MTP = toes_r.
    const Model& m = delp1990();
    Markers k(m, m.defaultPose());
    const Point hip = originOf(k.ws, "femur_r"), knee = originOf(k.ws, "tibia_r"), ankle = originOf(k.ws, "talus_r"),
                mtp = originOf(k.ws, "toes_r");
    const Point pelvis = originOf(k.ws, "pelvis");

    // Pelvis: the two ASIS symmetric about the midplane (the pelvis's z = 0),
    // anterior of and above the hip centre, the hip centre between them; the
    // sacral marker posterior. Inter-ASIS breadth of an adult pelvis: 20-30 cm.
    const Point rAsis = k["R.ASIS"], lAsis = k["L.ASIS"], sacral = k["V.Sacral"];
    EXPECT_NEAR(rAsis[2] - pelvis[2], -(lAsis[2] - pelvis[2]), 1e-12);
    EXPECT_GT(distance(rAsis, lAsis), 0.20);
    EXPECT_LT(distance(rAsis, lAsis), 0.30);
    EXPECT_GT(rAsis[0], hip[0] + 0.05);
    EXPECT_GT(rAsis[1], hip[1] + 0.05);
    EXPECT_GT(rAsis[2], hip[2]);
    EXPECT_LT(lAsis[2], hip[2]);
    EXPECT_LT(sacral[0], hip[0] - 0.05);
    EXPECT_NEAR(sacral[2], pelvis[2], 1e-12);

    // Knee: the epicondyle markers either side of the knee centre, about a knee
    // width (8-12 cm) apart, along the flexion axis (z here), centred within 1.5 cm.
    const Point lat = k["R.Knee.Lat"], med = k["R.Knee.Med"];
    expectAPair(lat, med, knee, 0.08, 0.12, 0.015, "knee");
    EXPECT_LT(std::hypot(lat[0] - med[0], lat[1] - med[1]), 0.1 * distance(lat, med));  // within 6 degrees of z

    // Ankle: the malleoli either side of the ankle centre, 6-11 cm apart; their
    // midpoint within 4 cm of the centre (the markers sit on the prominences,
    // 2-3 cm above the tips the ankle axis passes through); the lateral malleolus
    // lower and more posterior than the medial.
    const Point latM = k["R.Ankle.Lat"], medM = k["R.Ankle.Med"];
    expectAPair(latM, medM, ankle, 0.06, 0.11, 0.04, "ankle");
    EXPECT_LT(latM[1], medM[1]);
    EXPECT_LT(latM[0], medM[0]);

    // Foot: the heel posterior of and below the ankle centre; the toe tip the most
    // anterior marker, ahead of the MTP joint; the toe markers either side of the
    // foot near the metatarsal heads; every foot marker below the ankle centre.
    const Point heel = k["R.Heel"], tip = k["R.Toe.Tip"], toeLat = k["R.Toe.Lat"], toeMed = k["R.Toe.Med"];
    EXPECT_LT(heel[0], ankle[0] - 0.03);
    EXPECT_LT(heel[1], ankle[1]);
    EXPECT_GT(tip[0], mtp[0] + 0.03);
    EXPECT_LT(std::abs(toeLat[0] - mtp[0]), 0.03);
    EXPECT_LT(std::abs(toeMed[0] - mtp[0]), 0.03);
    EXPECT_GT(toeLat[2], tip[2]);
    EXPECT_LT(toeMed[2], tip[2]);
    for (const auto& spec : m.spec().markers) {
        const Point p = k[spec.name];
        if (spec.segment == "calcn_r") EXPECT_LT(p[1], ankle[1]) << spec.name;
        if (spec.name != "R.Toe.Tip") EXPECT_LT(p[0], tip[0]) << spec.name;
    }
    // Foot length (heel to toe tip) of an adult: 22-30 cm.
    EXPECT_GT(distance(heel, tip), 0.22);
    EXPECT_LT(distance(heel, tip), 0.30);

    // Thigh and shank clusters between the joints they lie between, on the lateral
    // or anterior skin (never more than 1 mm medial of the bone's joint centres).
    for (const char* name : {"R.Thigh.Upper", "R.Thigh.Front", "R.Thigh.Rear"}) {
        const Point p = k[name];
        EXPECT_LT(p[1], hip[1]) << name;
        EXPECT_GT(p[1], knee[1]) << name;
        EXPECT_GT(p[2], std::min(hip[2], knee[2]) - 1e-3) << name;
    }
    for (const char* name : {"R.Shank.Upper", "R.Shank.Front", "R.Shank.Rear"}) {
        const Point p = k[name];
        EXPECT_LT(p[1], knee[1]) << name;
        EXPECT_GT(p[1], ankle[1]) << name;
        EXPECT_GT(p[2], std::min(knee[2], ankle[2]) - 1e-3) << name;
    }
}

TEST(Delp1990, MarkersMoveWithTheirSegments) {
    // At 60 degrees of knee flexion and 20 of plantarflexion the shank and foot
    // markers keep their distances to their joint centres (rigid bodies), and the
    // thigh's do not move at all.
    const Model& m = delp1990();
    Markers straight(m, m.defaultPose());
    std::vector<double> pose = m.defaultPose();
    pose[m.coordinateIndex("knee_angle_r")] = -60 * M_PI / 180;
    pose[m.coordinateIndex("ankle_angle_r")] = -20 * M_PI / 180;
    Markers bent(m, pose);
    for (const auto& spec : m.spec().markers) {
        const Point a = straight[spec.name], b = bent[spec.name];
        const Point ca = originOf(straight.ws, spec.segment), cb = originOf(bent.ws, spec.segment);
        EXPECT_NEAR(distance(a, ca), distance(b, cb), 1e-12) << spec.name;
        if (spec.segment == "pelvis" || spec.segment == "femur_r") {
            EXPECT_LT(distance(a, b), 1e-12) << spec.name;
        } else {
            EXPECT_GT(distance(a, b), 0.05) << spec.name;
        }
    }
    // With the knee flexed the heel swings behind the knee.
    EXPECT_LT(bent["R.Heel"][0], straight["R.Heel"][0] - 0.2);
}

}  // namespace
}  // namespace sinew::test

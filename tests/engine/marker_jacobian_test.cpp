// Landmark and station Jacobians d p_G / d q (GeometryWorkspace::stationJacobian,
// Workspace::landmarkJacobian), what inverse kinematics needs, against central
// differences of the positions (h = 1e-6: truncation ~h^2, rounding ~1e-16/h),
// as every derivative-like output of the engine is checked (STYLE.md, Tests):
// - delp1990's landmarks at random poses (the knee's spline translations);
// - a point on a driven frame (the coupled knee's patella, moved by its coupler
//   splines of the knee angle);
// - points below a follower (a mimic joint with mass: the finger, and the tip
//   on the wrist below it), which moves with its coordinate through the chain rule;
// - motion-capture markers by index (GeometryWorkspace::markerJacobians, the
//   inverse-kinematics loop): the same numbers as stationJacobian, on delp1990
//   (patella driven by the knee), the mimic arm and gait2354's spline knee.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "model/model.h"
#include "muscle/workspace.h"
#include "plugin/registry.h"
#include "support/plugins.h"
#include "test_models.h"

namespace sinew::test {
namespace {

constexpr double kStep = 1e-6;

std::vector<double> randomPose(const Model& model, std::mt19937& rng) {
    std::vector<double> q = model.defaultPose();
    for (size_t c = 0; c < q.size(); ++c) {
        const ModelCoordinate& mc = model.coordinates()[c];
        if (mc.locked) continue;
        // Inside the range by 2h, so that the differences stay inside it.
        q[c] = std::uniform_real_distribution<double>(mc.rangeMin + 2 * kStep, mc.rangeMax - 2 * kStep)(rng);
    }
    return q;
}

// Largest |J - J_fd| over the 3 x n entries, and the largest |J| entry.
std::pair<double, double> compareToDifferences(Workspace& ws, const std::string& segment,
                                               const std::array<double, 3>& p_S, const std::vector<double>& q) {
    const size_t nc = q.size();
    ws.setPose(q);
    std::array<double, 3> p{};
    std::vector<double> J;
    ws.stationJacobian(segment, p_S, p, J);
    EXPECT_EQ(J.size(), 3 * nc);
    double worst = 0.0, largest = 0.0;
    std::vector<double> J0;
    for (size_t c = 0; c < nc; ++c) {
        std::array<double, 3> plus{}, minus{};
        std::vector<double> qp = q, qm = q;
        qp[c] += kStep;
        qm[c] -= kStep;
        ws.setPose(qp);
        ws.stationJacobian(segment, p_S, plus, J0);
        ws.setPose(qm);
        ws.stationJacobian(segment, p_S, minus, J0);
        for (int i = 0; i < 3; ++i) {
            const double fd = (plus[i] - minus[i]) / (2 * kStep);
            worst = std::max(worst, std::fabs(J[i * nc + c] - fd));
            largest = std::max(largest, std::fabs(J[i * nc + c]));
        }
    }
    ws.setPose(q);
    return {worst, largest};
}

TEST(MarkerJacobian, Delp1990LandmarksMatchCentralDifferences) {
    const Model model(delp1990Spec());
    Workspace ws(model);
    ASSERT_FALSE(model.spec().landmarks.empty());
    std::mt19937 rng(7);
    double worst = 0.0, largest = 0.0;
    for (int trial = 0; trial < 5; ++trial) {
        const std::vector<double> q = randomPose(model, rng);
        for (const LandmarkSpec& l : model.spec().landmarks) {
            const auto [err, big] = compareToDifferences(ws, l.segment, l.location, q);
            worst = std::max(worst, err);
            largest = std::max(largest, big);
            // The landmark entry gives the station's answer.
            ws.setPose(q);
            std::array<double, 3> pl{}, ps{};
            std::vector<double> Jl, Js;
            ws.landmarkJacobian(l.name, pl, Jl);
            ws.stationJacobian(l.segment, l.location, ps, Js);
            EXPECT_EQ(pl, ps);
            EXPECT_EQ(Jl, Js);
            EXPECT_EQ(ws.landmarkPosition(l.name), pl);
        }
    }
    EXPECT_LT(worst, 1e-8) << "largest entry " << largest;
    EXPECT_GT(largest, 0.1);  // a foot landmark moves ~0.5 m per rad of hip flexion
}

TEST(MarkerJacobian, LandmarkPositionIsTheSegmentFrameTimesTheLocation) {
    const Model model(delp1990Spec());
    Workspace ws(model);
    std::mt19937 rng(3);
    ws.setPose(randomPose(model, rng));
    const LandmarkSpec& l = model.spec().landmarks.front();
    std::array<double, 9> R{};
    std::array<double, 3> o{};
    ws.geometry().segmentPose(l.segment, R, o);
    const std::array<double, 3> p = ws.landmarkPosition(l.name);
    for (int i = 0; i < 3; ++i) {
        const double expected =
            o[i] + R[i * 3 + 0] * l.location[0] + R[i * 3 + 1] * l.location[1] + R[i * 3 + 2] * l.location[2];
        EXPECT_NEAR(p[i], expected, 1e-15);
    }
}

TEST(MarkerJacobian, DrivenFramePatellaMatchesCentralDifferences) {
    loadBuildPlugins();
    const Model model(coupledKneeModel(true));
    Workspace ws(model);
    std::mt19937 rng(11);
    double worst = 0.0, largest = 0.0;
    for (int trial = 0; trial < 10; ++trial) {
        const std::vector<double> q = randomPose(model, rng);
        for (const std::string segment : {"patella", "tibia", "foot"}) {
            const auto [err, big] = compareToDifferences(ws, segment, {0.02, -0.03, 0.01}, q);
            worst = std::max(worst, err);
            largest = std::max(largest, big);
        }
    }
    EXPECT_LT(worst, 1e-8) << "largest entry " << largest;
    EXPECT_GT(largest, 0.01);
}

TEST(MarkerJacobian, FollowerChainMatchesCentralDifferences) {
    loadBuildPlugins();
    const Model model(mimicArmModel());
    Workspace ws(model);
    std::mt19937 rng(5);
    double worst = 0.0, largest = 0.0;
    for (int trial = 0; trial < 10; ++trial) {
        const std::vector<double> q = randomPose(model, rng);
        for (const std::string segment : {"finger", "tip", "arm"}) {
            const auto [err, big] = compareToDifferences(ws, segment, {0.05, 0.02, -0.01}, q);
            worst = std::max(worst, err);
            largest = std::max(largest, big);
        }
    }
    EXPECT_LT(worst, 1e-8) << "largest entry " << largest;
    EXPECT_GT(largest, 0.01);
}

// Every marker of `model` at `trials` random poses: markerJacobians against
// stationJacobian (the same to rounding: the cross product is expanded in
// another order) and central differences of markerPositions.
double markerJacobianError(const Model& model, int trials, unsigned seed) {
    Workspace ws(model);
    const size_t nc = model.coordinates().size();
    const auto& markers = model.spec().markers;
    std::vector<int> all(markers.size());
    for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
    std::mt19937 rng(seed);
    double worst = 0.0;
    for (int trial = 0; trial < trials; ++trial) {
        const std::vector<double> q = randomPose(model, rng);
        ws.setPose(q);
        std::vector<double> p, J;
        ws.markerJacobians(all, p, J);
        for (size_t k = 0; k < markers.size(); ++k) {
            std::array<double, 3> ps{};
            std::vector<double> Js;
            ws.stationJacobian(markers[k].segment, markers[k].location, ps, Js);
            for (int i = 0; i < 3; ++i) {
                EXPECT_NEAR(p[3 * k + i], ps[i], 1e-15) << markers[k].name;
                for (size_t c = 0; c < nc; ++c) EXPECT_NEAR(J[(3 * k + i) * nc + c], Js[i * nc + c], 1e-15) << markers[k].name;
            }
            // Columns outside markerCoordinates are exactly zero.
            const std::vector<int> moving = ws.geometry().markerCoordinates(static_cast<int>(k));
            for (size_t c = 0; c < nc; ++c)
                if (!std::binary_search(moving.begin(), moving.end(), static_cast<int>(c))) {
                    for (int i = 0; i < 3; ++i) EXPECT_EQ(J[(3 * k + i) * nc + c], 0.0);
                }
        }
        std::vector<double> plus, minus;
        for (size_t c = 0; c < nc; ++c) {
            std::vector<double> qp = q, qm = q;
            qp[c] += kStep;
            qm[c] -= kStep;
            ws.setPose(qp);
            ws.markerPositions(all, plus);
            ws.setPose(qm);
            ws.markerPositions(all, minus);
            for (size_t r = 0; r < 3 * markers.size(); ++r)
                worst = std::max(worst, std::fabs(J[r * nc + c] - (plus[r] - minus[r]) / (2 * kStep)));
        }
    }
    return worst;
}

TEST(MarkerJacobian, Delp1990MarkersByIndexIncludingThePatella) {
    ModelSpec spec = delp1990Spec();
    spec.markers.clear();
    for (const SegmentSpec& s : spec.segments)
        spec.markers.push_back({"m_" + s.name, s.name, {0.03, -0.05, 0.02}, false, {}});
    spec.markers.push_back({"lab", "ground", {1, 0, 0}, false, {}});
    const Model model(spec);
    ASSERT_GE(model.spec().markers.size(), 7u);
    EXPECT_LT(markerJacobianError(model, 5, 17), 1e-8);
    Workspace ws(model);
    EXPECT_GE(ws.findMarker("m_patella_r"), 0);
    EXPECT_EQ(ws.findMarker("none"), -1);
    std::vector<double> p;
    EXPECT_THROW(ws.markerPositions({static_cast<int>(spec.markers.size())}, p), std::invalid_argument);
}

TEST(MarkerJacobian, FollowerMarkersByIndex) {
    loadBuildPlugins();
    ModelSpec spec = mimicArmModel();
    for (const std::string segment : {"finger", "tip", "arm"})
        spec.markers.push_back({"m_" + segment, segment, {0.05, 0.02, -0.01}, false, {}});
    const Model model(spec);
    EXPECT_LT(markerJacobianError(model, 10, 5), 1e-8);
}

TEST(MarkerJacobian, Gait2354SplineKneeMarkers) {
    std::string dir;
    if (!referenceDir("opensim-pipelines/gait2354", dir)) GTEST_SKIP() << "no ../shared/reference/opensim-pipelines";
    loadBuildPlugins();
    const Model model(readModelFile(dir + "/subject01_simbody.osim"));
    ASSERT_GT(model.spec().markers.size(), 30u);
    EXPECT_LT(markerJacobianError(model, 5, 23), 1e-8);
}

TEST(MarkerJacobian, GroundPointsDoNotMove) {
    const Model model(delp1990Spec());
    Workspace ws(model);
    std::array<double, 3> p{};
    std::vector<double> J;
    ws.stationJacobian("ground", {1.0, 2.0, 3.0}, p, J);
    EXPECT_EQ(p, (std::array<double, 3>{1.0, 2.0, 3.0}));
    EXPECT_EQ(J, std::vector<double>(3 * model.coordinates().size(), 0.0));
}

}  // namespace
}  // namespace sinew::test

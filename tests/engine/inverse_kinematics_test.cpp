// Inverse kinematics (engine/inverse/inverse_kinematics): markers made from a
// known pose are fitted back to that pose (the objective's minimum is 0 there
// and unique with three markers per segment); clamped ranges, locked
// coordinates and coordinate tasks are honoured; frames solved on several
// threads agree with one thread; bad input is named.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "inverse/inverse_kinematics.h"
#include "model/model.h"
#include "motion/marker_file.h"
#include "muscle/workspace.h"
#include "plugin/registry.h"
#include "spec/model_error.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

// Three non-collinear markers on every segment but the patella (whose pose
// follows the knee) and ground.
ModelSpec withMarkers(ModelSpec spec) {
    spec.markers.clear();
    for (const SegmentSpec& s : spec.segments) {
        if (s.name.find("patella") != std::string::npos) continue;
        spec.markers.push_back({s.name + "_a", s.name, {0.05, 0.0, 0.0}, false, {}});
        spec.markers.push_back({s.name + "_b", s.name, {0.0, -0.08, 0.02}, false, {}});
        spec.markers.push_back({s.name + "_c", s.name, {-0.02, 0.01, 0.06}, false, {}});
    }
    return spec;
}

// A trial whose frames are the model's markers at `poses`.
MarkerTrajectories trialAt(const Model& model, const std::vector<std::vector<double>>& poses) {
    MarkerTrajectories t;
    t.file = "generated.trc";
    Workspace ws(model);
    std::vector<int> all;
    for (size_t i = 0; i < model.spec().markers.size(); ++i) {
        t.names.push_back(model.spec().markers[i].name);
        all.push_back(static_cast<int>(i));
    }
    for (size_t f = 0; f < poses.size(); ++f) {
        ws.setPose(poses[f]);
        std::vector<double> p;
        ws.markerPositions(all, p);
        for (size_t k = 0; k < all.size(); ++k) t.positions.push_back({p[3 * k], p[3 * k + 1], p[3 * k + 2]});
        t.time.push_back(0.01 * f);
        t.frameNumbers.push_back(static_cast<int>(f + 1));
        t.lines.push_back(static_cast<int>(f + 7));
    }
    return t;
}

// A smooth random walk through the ranges (as a trial would be).
std::vector<std::vector<double>> walk(const Model& model, size_t frames, unsigned seed) {
    std::mt19937 rng(seed);
    std::vector<std::vector<double>> poses;
    std::vector<double> q = model.defaultPose(), phase(q.size()), amplitude(q.size());
    for (size_t c = 0; c < q.size(); ++c) {
        phase[c] = std::uniform_real_distribution<double>(0, 6.28)(rng);
        amplitude[c] = std::uniform_real_distribution<double>(0.2, 0.45)(rng);
    }
    for (size_t f = 0; f < frames; ++f) {
        std::vector<double> p = q;
        for (size_t c = 0; c < q.size(); ++c) {
            const ModelCoordinate& mc = model.coordinates()[c];
            if (mc.locked) continue;
            const double lo = std::max(mc.rangeMin, -1.5), hi = std::min(mc.rangeMax, 1.5);
            const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
            p[c] = mid + amplitude[c] * half * std::sin(phase[c] + 0.05 * f);
            if (mc.motion == MotionType::Translational) p[c] = mc.defaultValue + 0.1 * std::sin(phase[c] + 0.05 * f);
        }
        poses.push_back(p);
    }
    return poses;
}

double largestDifference(const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b) {
    double worst = 0;
    for (size_t f = 0; f < a.size(); ++f)
        for (size_t c = 0; c < a[f].size(); ++c) worst = std::max(worst, std::fabs(a[f][c] - b[f][c]));
    return worst;
}

TEST(InverseKinematics, Delp1990KnownPosesRecovered) {
    const Model model(withMarkers(delp1990Spec()));
    const auto poses = walk(model, 40, 3);
    const MarkerTrajectories trial = trialAt(model, poses);
    const InverseKinematicsResult r = solveInverseKinematics(model, trial);
    ASSERT_EQ(r.poses.size(), poses.size());
    EXPECT_LT(largestDifference(r.poses, poses), 1e-8);
    for (size_t f = 0; f < poses.size(); ++f) EXPECT_LT(r.maxError[f], 1e-9);
    EXPECT_EQ(r.markers.size(), model.spec().markers.size());
}

TEST(InverseKinematics, Gait2354KnownPosesRecoveredOnAnyThreadCount) {
    std::string dir;
    if (!referenceDir("opensim-pipelines/gait2354", dir)) GTEST_SKIP() << "no ../shared/reference/opensim-pipelines";
    loadBuildPlugins();
    const Model model(readModelFile(dir + "/subject01_simbody.osim"));
    // No marker is on the toes: the MTP angles stay at their defaults (the
    // solver warns), as the reference setup's coordinate tasks hold them.
    auto poses = walk(model, 60, 9);
    for (auto& q : poses)
        for (const char* mtp : {"mtp_angle_r", "mtp_angle_l"}) q[model.coordinateIndex(mtp)] = 0;
    const MarkerTrajectories trial = trialAt(model, poses);
    InverseKinematicsOptions options;
    std::vector<Diagnostic> warnings;
    const InverseKinematicsResult one = solveInverseKinematics(model, trial, options, DiagnosticPolicy::collecting(warnings));
    ASSERT_EQ(warnings.size(), 2u);
    EXPECT_NE(warnings[0].str().find("coordinate 'mtp_angle_r'"), std::string::npos) << warnings[0].str();
    EXPECT_NE(warnings[0].str().find("segment 'toes_r'"), std::string::npos) << warnings[0].str();
    EXPECT_LT(largestDifference(one.poses, poses), 1e-8);
    options.threads = 2;
    const InverseKinematicsResult two = solveInverseKinematics(model, trial, options, DiagnosticPolicy::quiet());
    // The second block starts cold from the default pose, the first warm:
    // both converge to the same minimum to the solver's tolerance.
    EXPECT_LT(largestDifference(one.poses, two.poses), 1e-9);
    options.threads = 3;
    EXPECT_LT(largestDifference(one.poses, solveInverseKinematics(model, trial, options, DiagnosticPolicy::quiet()).poses),
              1e-9);
}

TEST(InverseKinematics, MissingMarkersAreSkipped) {
    const Model model(withMarkers(delp1990Spec()));
    const auto poses = walk(model, 5, 4);
    MarkerTrajectories trial = trialAt(model, poses);
    const double nan = std::nan("");
    const int m = trial.findMarker("pelvis_a");
    trial.positions[2 * trial.names.size() + m] = {nan, nan, nan};
    const InverseKinematicsResult r = solveInverseKinematics(model, trial);
    EXPECT_LT(largestDifference(r.poses, poses), 1e-8);
}

TEST(InverseKinematics, ClampedRangesLockedCoordinatesAndTasks) {
    ModelSpec spec = withMarkers(delp1990Spec());
    for (JointSpec& j : spec.joints)
        for (CoordinateSpec& c : j.coordinates)
            if (c.name == "mtp_angle_r") {
                c.locked = true;
                c.defaultValue = 0.2;
            }
    const Model model(spec);
    const int knee = model.coordinateIndex("knee_angle_r"), hip = model.coordinateIndex("hip_flexion_r"),
              mtp = model.coordinateIndex("mtp_angle_r"), ankle = model.coordinateIndex("ankle_angle_r");
    ASSERT_TRUE(model.coordinates()[knee].clamped);
    std::vector<double> q = model.defaultPose();
    q[hip] = 0.4;
    q[knee] = 0.3;  // hyperextended, beyond the range's 0
    q[mtp] = -0.3;  // the markers say -0.3, the lock says 0.2
    const MarkerTrajectories trial = trialAt(model, {q});
    InverseKinematicsOptions options;
    IKCoordinateTask task;
    task.coordinate = "ankle_angle_r";
    task.weight = 1e6;
    task.valueType = IKCoordinateTask::ValueType::ManualValue;
    task.value = 0.1;
    options.coordinateTasks.push_back(task);
    const InverseKinematicsResult r = solveInverseKinematics(model, trial, options);
    EXPECT_EQ(r.poses[0][knee], model.coordinates()[knee].rangeMax);
    EXPECT_EQ(r.poses[0][mtp], 0.2);
    EXPECT_NEAR(r.poses[0][ankle], 0.1, 1e-4);
    EXPECT_GT(r.maxError[0], 0.01);
}

TEST(InverseKinematics, BadInputIsNamed) {
    const Model model(withMarkers(delp1990Spec()));
    const MarkerTrajectories trial = trialAt(model, walk(model, 3, 1));
    InverseKinematicsOptions options;
    options.startTime = 5;
    options.endTime = 6;
    options.timeRangeWhere = {"setup.xml", 12};
    try {
        solveInverseKinematics(model, trial, options);
        ADD_FAILURE() << "no error";
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("setup.xml:12: time_range: no frames in the time range [5, 6] s"),
                  std::string::npos)
            << e.what();
    }
    options = {};
    options.coordinateTasks.push_back({"knee_flexion", 1, IKCoordinateTask::ValueType::DefaultValue, 0, {}, {"s.xml", 4}});
    EXPECT_THROW(solveInverseKinematics(model, trial, options), ModelError);

    options = {};
    options.markerWeights.push_back({"pelvis_a", 1, {"s.xml", 3}});
    options.markerWeights.push_back({"nowhere", 1, {"s.xml", 9}});
    std::vector<Diagnostic> warnings;
    solveInverseKinematics(model, trial, options, DiagnosticPolicy::collecting(warnings));
    bool named = false, undetermined = false;
    for (const Diagnostic& d : warnings) {
        named = named || d.str().find("s.xml:9: marker task 'nowhere': the model has no marker") != std::string::npos;
        // One pelvis marker leaves the whole leg free.
        undetermined = undetermined || d.str().find("segment 'femur_r'") != std::string::npos;
    }
    EXPECT_TRUE(named);
    EXPECT_TRUE(undetermined);
}

}  // namespace
}  // namespace sinew::test

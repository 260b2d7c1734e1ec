// OpenSim's ScaleTool reproduced on its own worked example (issue 15).
//
// Oracle: ../shared/reference/opensim-pipelines/gait2354/ (its README):
// gait2354_simbody.osim with subject01_Setup_Scale.xml (2.x layout), the marker
// set gait2354_Scale_MarkerSet.xml and the static trial subject01_static.trc.
// - OutputReference/subject01_scaleSet_applied.xml: OpenSim's factors (6
//   significant digits): every segment within 1e-4 relative.
// - OutputReference/subject01_scaledOnly.osim, read with Sinew's importer:
//   joint frames and translation functions, path points, masses, optimal
//   fiber and tendon slack lengths within 1e-6 (m, kg).
// - OpenSim46/subject01_static_output.mot and subject01_simbody_placed.osim
//   (OpenSim 4.6 on the same files): the static pose and the placed markers.
//   OpenSim's Assembler stops at accuracy 1e-4 (AssemblySolver's default):
//   Sinew's exact fit has a lower objective than OpenSim's pose (checked) and
//   differs from it along the flat directions the torso's three weight-1
//   markers barely hold (lumbar bending and rotation, 0.59 degrees), so the
//   markers are placed at the pose of the same Assembler goals stopped at the
//   same accuracy (assembleFrameAsOpenSim): pose within 0.5 degrees and 1 mm,
//   markers within 1 mm of OpenSim 4.6 (the figures). The placement
//   rule itself is checked exactly by placing at OpenSim's pose.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "math/scalar_function.h"
#include "model/model.h"
#include "motion/marker_file.h"
#include "motion/motion_file.h"
#include "path/geometry_workspace.h"
#include "plugin/registry.h"
#include "scaling/marker_placement.h"
#include "scaling/scaling.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Pipeline {
    std::string dir, models;
    ScaleSetup setup;
    ModelSpec generic, scaled;
    MarkerTrajectories trial;
    ScaleFactors factors;
};

bool loadPipeline(Pipeline& p) {
    if (!referenceDir("opensim-pipelines/gait2354", p.dir) || !referenceDir("osim-models", p.models)) return false;
    loadBuildPlugins();
    p.setup = readScaleSetup(p.dir + "/subject01_Setup_Scale.xml", DiagnosticPolicy::quiet());
    p.generic = readModelFile(p.models + "/gait2354_simbody.osim", ImportOptions{});
    readMarkerSetFile(p.setup.markerSetFile, p.generic);
    p.trial = readMarkerFile(p.setup.scaler.markerFile);
    p.factors = calcScaleFactors(p.generic, p.setup.scaler, &p.trial, DiagnosticPolicy::quiet());
    p.scaled = scaleModel(p.generic, p.factors.segments, p.setup.scaler.preserveMassDistribution, p.setup.mass);
    return true;
}

// segment -> factors from an OpenSim ScaleSet file (<Scale><scales>..<segment>..).
std::map<std::string, Vec3d> readScaleSetText(const std::string& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    const std::string s = text.str();
    std::map<std::string, Vec3d> out;
    for (size_t at = s.find("<scales>"); at != std::string::npos; at = s.find("<scales>", at + 1)) {
        std::istringstream values(s.substr(at + 8, s.find("</scales>", at) - at - 8));
        Vec3d f;
        values >> f[0] >> f[1] >> f[2];
        const size_t a = s.find("<segment>", at) + 9;
        out[s.substr(a, s.find("</segment>", a) - a)] = f;
    }
    return out;
}

double maxAbs(const Vec3d& a, const Vec3d& b) {
    return std::max({std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2])});
}

TEST(opensim_scale, ScaleFactorsMatchOpenSim) {
    Pipeline p;
    if (!loadPipeline(p)) GTEST_SKIP() << "no reference data at " << p.dir;
    const auto expected = readScaleSetText(p.dir + "/OutputReference/subject01_scaleSet_applied.xml");
    ASSERT_EQ(expected.size(), p.generic.segments.size() + 1);  // ground and the 12 bodies
    double worst = 0.0;
    for (const auto& [segment, f] : expected) {
        const Vec3d* got = p.factors.find(segment);
        ASSERT_NE(got, nullptr) << segment;
        for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs((*got)[k] - f[k]) / f[k]);
    }
    std::printf("scale factors: max relative difference %.3g\n", worst);
    EXPECT_LT(worst, 1e-4);
    ASSERT_EQ(p.factors.measurements.size(), 5u);
}

TEST(opensim_scale, ScaledModelMatchesOpenSim) {
    Pipeline p;
    if (!loadPipeline(p)) GTEST_SKIP() << "no reference data at " << p.dir;
    const ModelSpec ref = readModelFile(p.dir + "/OutputReference/subject01_scaledOnly.osim", ImportOptions{});
    const ModelSpec& got = p.scaled;

    double joints = 0.0, functions = 0.0;
    ASSERT_EQ(got.joints.size(), ref.joints.size());
    for (size_t j = 0; j < ref.joints.size(); ++j) {
        const JointSpec& a = got.joints[j];
        const JointSpec& b = ref.joints[j];
        ASSERT_EQ(a.name, b.name);
        joints = std::max({joints, maxAbs(a.frameInParent.translation, b.frameInParent.translation),
                           maxAbs(a.frameInChild.translation, b.frameInChild.translation)});
        // The translation functions over the coordinate's range (the knee's splines).
        for (int k = 3; k < 6; ++k) {
            const auto fa = makeFunction(a.transform[k].function);
            const auto fb = makeFunction(b.transform[k].function);
            for (double x = -2.0; x <= 0.5; x += 0.05) functions = std::max(functions, std::abs(fa->value(x) - fb->value(x)));
        }
    }

    double points = 0.0, fiber = 0.0, slack = 0.0;
    ASSERT_EQ(got.muscles.size(), ref.muscles.size());
    for (size_t m = 0; m < ref.muscles.size(); ++m) {
        const MuscleSpec& a = got.muscles[m];
        const MuscleSpec& b = ref.muscles[m];
        ASSERT_EQ(a.name, b.name);
        ASSERT_EQ(a.path.size(), b.path.size()) << a.name;
        for (size_t i = 0; i < a.path.size(); ++i) {
            if (a.path[i].kind == PathPointKind::Moving) {
                for (int c = 0; c < 3; ++c) {
                    const auto fa = makeFunction(a.path[i].moving[c]);
                    const auto fb = makeFunction(b.path[i].moving[c]);
                    for (double x = -2.0; x <= 0.5; x += 0.05)
                        points = std::max(points, std::abs(fa->value(x) - fb->value(x)));
                }
            } else {
                points = std::max(points, maxAbs(a.path[i].location, b.path[i].location));
            }
        }
        fiber = std::max(fiber, std::abs(a.parameter("optimal_fiber_length", 0) - b.parameter("optimal_fiber_length", 0)));
        slack = std::max(slack, std::abs(a.parameter("tendon_slack_length", 0) - b.parameter("tendon_slack_length", 0)));
    }

    // Inertias against OpenSim 4.6's scaled model: the stored reference was made
    // by an OpenSim that scaled them by the mass ratio only (its pelvis Ixx is
    // 0.1028 * 72.6 / 75.16); today's Body::scaleInertialProperties also scales
    // by the factor squared, as Sinew does.
    const ModelSpec ref46 = readModelFile(p.dir + "/OpenSim46/subject01_scaledOnly.osim", ImportOptions{});
    double mass = 0.0, centers = 0.0, inertia = 0.0, inertiaOld = 0.0, markers = 0.0, meshScale = 0.0;
    for (size_t s = 0; s < ref.segments.size(); ++s) {
        const SegmentSpec& a = got.segments[s];
        const SegmentSpec& b = ref.segments[s];
        ASSERT_EQ(a.name, b.name);
        ASSERT_EQ(ref46.segments[s].name, b.name);
        mass = std::max(mass, std::abs(a.mass - b.mass));
        meshScale = std::max(meshScale, maxAbs(a.meshScale, b.meshScale));
        centers = std::max(centers, maxAbs(a.massCenter, b.massCenter));
        for (int k = 0; k < 6; ++k) {
            const double i46 = ref46.segments[s].inertia[k];
            if (i46 != 0.0) inertia = std::max(inertia, std::abs(a.inertia[k] - i46) / std::abs(i46));
            else inertia = std::max(inertia, std::abs(a.inertia[k]));
            if (b.inertia[k] != 0.0) inertiaOld = std::max(inertiaOld, std::abs(a.inertia[k] - b.inertia[k]) / std::abs(b.inertia[k]));
        }
    }
    ASSERT_EQ(got.markers.size(), ref.markers.size());
    for (const MarkerSpec& m : ref.markers) {
        const MarkerSpec* a = got.findMarker(m.name);
        ASSERT_NE(a, nullptr) << m.name;
        markers = std::max(markers, maxAbs(a->location, m.location));
    }
    std::printf("scaled model vs OpenSim: joint frames %.3g m, joint translation functions %.3g m, path points %.3g m,\n"
                "  masses %.3g kg, mass centers %.3g m, inertias %.3g relative to OpenSim 4.6's (%.3g to the stored one's),\n"
                "  optimal fiber lengths %.3g m,"
                "  tendon slack lengths %.3g m, markers %.3g m, mesh scale factors %.3g\n",
                joints, functions, points, mass, centers, inertia, inertiaOld, fiber, slack, markers, meshScale);
    EXPECT_LT(joints, 1e-6);
    EXPECT_LT(functions, 1e-6);
    EXPECT_LT(points, 1e-6);
    EXPECT_LT(mass, 1e-6);
    EXPECT_LT(centers, 1e-6);
    EXPECT_LT(inertia, 1e-12);
    EXPECT_LT(fiber, 1e-6);
    EXPECT_LT(slack, 1e-6);
    EXPECT_LT(markers, 1e-6);
    EXPECT_LT(meshScale, 1e-5);  // OpenSim writes them with 6 digits
    double total = 0.0;
    for (const SegmentSpec& s : got.segments) total += s.mass;
    EXPECT_NEAR(total, 72.6, 1e-9);
}

// OpenSim 4.6's static pose, in Model::coordinates() order.
std::vector<double> openSimStaticPose(const Model& model, const std::string& dir) {
    const MotionTable ref = readMotionFile(dir + "/OpenSim46/subject01_static_output.mot");
    std::vector<double> q = model.defaultPose();
    for (size_t c = 0; c < ref.labels.size(); ++c) {
        const int i = model.findCoordinate(coordinateOfLabel(ref.labels[c]));
        if (i >= 0) q[i] = ref.inDegrees && model.coordinates()[i].motion == MotionType::Rotational
                               ? ref.rows[0][c] * kPi / 180
                               : ref.rows[0][c];
    }
    return q;
}

double markerDifference(const ModelSpec& got, const ModelSpec& ref, std::string& worst) {
    double out = 0.0;
    for (const MarkerSpec& m : ref.markers) {
        const MarkerSpec* a = got.findMarker(m.name);
        if (!a) return INFINITY;
        const double d = maxAbs(a->location, m.location);
        if (d > out) out = d, worst = m.name;
    }
    return out;
}

TEST(opensim_scale, MarkerPlacementMatchesOpenSim46) {
    Pipeline p;
    if (!loadPipeline(p)) GTEST_SKIP() << "no reference data at " << p.dir;
    MarkerPlacement placement;
    const ModelSpec placed = placeMarkers(p.scaled, p.setup.placer, p.trial, DiagnosticPolicy::quiet(), &placement);
    const ModelSpec ref = readModelFile(p.dir + "/OpenSim46/subject01_simbody_placed.osim", ImportOptions{});
    const Model model(p.scaled);
    const std::vector<double> openSim = openSimStaticPose(model, p.dir);

    double rotation = 0.0, translation = 0.0;
    std::string worstCoordinate;
    for (size_t c = 0; c < openSim.size(); ++c) {
        const double d = std::abs(placement.fit.pose[c] - openSim[c]);
        if (model.coordinates()[c].motion == MotionType::Rotational) {
            if (d * 180 / kPi > rotation) rotation = d * 180 / kPi, worstCoordinate = model.coordinates()[c].name;
        } else {
            translation = std::max(translation, d);
        }
    }
    std::string worstMarker;
    const double markers = markerDifference(placed, ref, worstMarker);

    // The objective OpenSim's Assembler minimizes, at both poses.
    struct Target {
        std::string marker;
        Vec3d position;
        double weight;
    };
    std::vector<Target> targets;
    for (const MarkerTask& t : p.setup.placer.markerTasks) {
        const int m = p.trial.findMarker(t.marker);
        Vec3d x{0, 0, 0};
        int n = 0;
        for (size_t f = 0; f < p.trial.numFrames(); ++f)
            if (p.trial.time[f] >= 1.0 && p.trial.time[f] <= 1.01) {
                for (int k = 0; k < 3; ++k) x[k] += p.trial.position(f, m)[k];
                ++n;
            }
        targets.push_back({t.marker, {x[0] / n, x[1] / n, x[2] / n}, t.weight});
    }
    auto objective = [&](const std::vector<double>& q) {
        GeometryWorkspace w(model);
        w.setPose(q);
        double sum = 0.0, weights = 0.0;
        for (const Target& t : targets) {
            const MarkerSpec* m = p.scaled.findMarker(t.marker);
            std::array<double, 9> R;
            std::array<double, 3> o;
            w.segmentPose(m->segment, R, o);
            for (int i = 0; i < 3; ++i) {
                const double g = o[i] + R[3 * i] * m->location[0] + R[3 * i + 1] * m->location[1] + R[3 * i + 2] * m->location[2];
                sum += t.weight * (g - t.position[i]) * (g - t.position[i]);
            }
            weights += t.weight;
        }
        double cost = sum / weights;
        for (const CoordinateTask& t : p.setup.placer.coordinateTasks) {
            const int c = model.findCoordinate(t.coordinate);
            cost += t.weight * std::pow(q[c] - (t.valueType == CoordinateTask::Value::Manual ? t.value : 0.0), 2);
        }
        return cost;
    };
    const double ours = objective(placement.exactFit.pose), theirs = objective(openSim);

    // The placement rule alone: markers moved at OpenSim's pose.
    ModelSpec atTheirPose = p.scaled;
    {
        GeometryWorkspace w(model);
        w.setPose(openSim);
        for (MarkerSpec& m : atTheirPose.markers) {
            const int i = placement.averaged.findMarker(m.name);
            if (m.fixed || i < 0) continue;
            std::array<double, 9> R;
            std::array<double, 3> o;
            w.segmentPose(m.segment, R, o);
            const auto& x = placement.averaged.position(0, i);
            const double d[3] = {x[0] - o[0], x[1] - o[1], x[2] - o[2]};
            for (int k = 0; k < 3; ++k) m.location[k] = R[k] * d[0] + R[3 + k] * d[1] + R[6 + k] * d[2];
        }
    }
    std::string worstAtTheirs;
    const double rule = markerDifference(atTheirPose, ref, worstAtTheirs);

    std::printf("static pose vs OpenSim 4.6: rotations %.3g deg (%s), translations %.3g m; objective %.10g (OpenSim's "
                "pose: %.10g)\nplaced markers vs OpenSim 4.6: %.3g m (%s); placed at OpenSim's pose: %.3g m (%s)\n"
                "fit: RMS %.4g m, max %.4g m (%s), %d iterations\n",
                rotation, worstCoordinate.c_str(), translation, ours, theirs, markers, worstMarker.c_str(), rule,
                worstAtTheirs.c_str(), placement.fit.rmsError, placement.fit.maxError, placement.fit.worstMarker.c_str(),
                placement.fit.iterations);
    EXPECT_LE(ours, theirs);          // the exact fit is at least as good as OpenSim's
    EXPECT_LT(rule, 1e-6);            // the placement rule is OpenSim's exactly
    // The markers are placed at the pose OpenSim's Assembler stops at (accuracy 1e-4).
    EXPECT_TRUE(placement.asOpenSim);
    EXPECT_LT(rotation, 0.5);
    EXPECT_LT(translation, 1e-3);
    EXPECT_LT(markers, 1e-3);
    EXPECT_EQ(placement.moved.size(), 39u);
}

}  // namespace
}  // namespace sinew::test

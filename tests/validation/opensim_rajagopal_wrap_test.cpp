// OpenSim's own lengths and moment arms of Rajagopal2016, whose muscles wrap
// over cylinders, reproduced from the .osim file.
//
// Oracle: ../shared/reference/opensim-outputs/rajagopal2016_random/ (its README):
// OpenSim 4.6's MuscleAnalysis (opensim-core 52094cc) of
// ../../osim-models/Rajagopal2016.osim at 200 random poses (random_poses.mot,
// degrees): the length of all 80 muscles and their moment arms about every
// coordinate (OpenSim's MomentArmSolver). 22 muscles a side wrap over 20
// cylinders a side, with quadrants (-x, -y, +y), ranges (iliacus and psoas: 2 3)
// and two wraps in a row (the gastrocnemii: shank, then condyles). Tolerance
// 1e-6 m, OpenSim's own in testGeometryPathWrapping.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <stdexcept>

#include "model/model.h"
#include "motion/motion_file.h"
#include "path/geometry_workspace.h"
#include "plugin/registry.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

struct Reference {
    std::string dir;
    MotionTable poses, lengths;
    std::map<std::string, MotionTable> momentArms;  // by coordinate
};

// The reference files, read once; false when they are absent.
const Reference* reference(std::string& dir) {
    static Reference ref;
    static bool read = false, found = false;
    if (!read) {
        read = true;
        found = referenceDir("opensim-outputs/rajagopal2016_random", ref.dir);
        if (found) {
            const std::string prefix = ref.dir + "/rajagopal2016_MuscleAnalysis_";
            ref.poses = readMotionFile(ref.dir + "/random_poses.mot");
            ref.lengths = readMotionFile(prefix + "Length.sto");
            for (const std::string& label : ref.poses.labels)
                ref.momentArms[label] = readMotionFile(prefix + "MomentArm_" + label + ".sto");
            // The patella's coordinates are not in the poses (the couplers drive them).
            for (const char* beta : {"knee_angle_r_beta", "knee_angle_l_beta"})
                ref.momentArms[beta] = readMotionFile(prefix + "MomentArm_" + beta + ".sto");
        }
    }
    dir = ref.dir;
    return found ? &ref : nullptr;
}

std::string osimPath() { return std::string(SINEW_REFERENCE_DIR) + "/osim-models/Rajagopal2016.osim"; }

struct Agreement {
    double length = 0, momentArm = 0;  // max |Sinew - OpenSim| (m)
    std::string worstLength, worstMomentArm;
    long lengths = 0, momentArms = 0;  // values compared
};

// Every length and moment arm of the reference against `model` at its poses.
Agreement compare(const Model& model, const Reference& ref) {
    Agreement a;
    const int nc = static_cast<int>(model.coordinates().size());
    std::vector<int> column(ref.poses.labels.size());
    for (size_t j = 0; j < column.size(); ++j) {
        column[j] = model.findCoordinate(ref.poses.labels[j]);
        EXPECT_GE(column[j], 0) << ref.poses.labels[j];
    }
    std::vector<int> muscle;
    for (const std::string& name : ref.lengths.labels) {
        muscle.push_back(model.findMuscle(name));
        EXPECT_GE(muscle.back(), 0) << name;
    }
    // The moment arm tables by Sinew coordinate. knee_angle_*_beta is coupled to
    // knee_angle_* by the identity (the file's LinearFunction 1 0): OpenSim's
    // coupling vector for it, (1/f', 1) with f' = 1, gives the knee's moment arm.
    std::vector<std::pair<int, const MotionTable*>> tables;
    for (const auto& [coordinate, table] : ref.momentArms) {
        const std::string independent =
            coordinate.size() > 5 && coordinate.compare(coordinate.size() - 5, 5, "_beta") == 0
                ? coordinate.substr(0, coordinate.size() - 5)
                : coordinate;
        const int c = model.findCoordinate(independent);
        EXPECT_GE(c, 0) << coordinate;
        EXPECT_EQ(table.labels, ref.lengths.labels) << coordinate;
        EXPECT_EQ(table.rows.size(), ref.poses.rows.size()) << coordinate;
        if (c >= 0) tables.push_back({c, &table});
    }
    if (::testing::Test::HasFailure()) return a;

    GeometryWorkspace ws(model);
    std::vector<double> arms(nc);
    for (size_t i = 0; i < ref.poses.rows.size(); ++i) {
        std::vector<double> pose = model.defaultPose();
        for (size_t j = 0; j < column.size(); ++j) {
            const bool rotational = model.coordinates()[column[j]].motion == MotionType::Rotational;
            pose[column[j]] = ref.poses.rows[i][j] * (rotational && ref.poses.inDegrees ? M_PI / 180.0 : 1.0);
        }
        ws.setPose(pose);
        const std::string at = " at t = " + std::to_string(ref.poses.time[i]);
        for (size_t k = 0; k < muscle.size(); ++k) {
            const double L = ws.lengthAndMomentArms(muscle[k], arms.data());
            const double e = std::fabs(L - ref.lengths.rows[i][k]);
            ++a.lengths;
            if (e > a.length) a.length = e, a.worstLength = ref.lengths.labels[k] + at;
            for (const auto& [c, table] : tables) {
                const double em = std::fabs(arms[c] - table->rows[i][k]);
                ++a.momentArms;
                if (em > a.momentArm)
                    a.momentArm = em, a.worstMomentArm = ref.lengths.labels[k] + " about " + model.coordinates()[c].name + at;
            }
        }
    }
    return a;
}

TEST(opensim_rajagopal_wrap, LengthsAndMomentArmsMatchOpenSim) {
    std::string dir;
    const Reference* ref = reference(dir);
    if (!ref) GTEST_SKIP() << "no reference data at " << dir;
    loadBuildPlugins();
    const Model model(readModelFile(osimPath()));
    ASSERT_EQ(ref->poses.rows.size(), 200u);
    ASSERT_EQ(ref->lengths.labels.size(), 80u);
    const Agreement a = compare(model, *ref);
    std::printf("Rajagopal2016, 200 random poses x 80 muscles: max |L - L_OpenSim| = %.3g m (%s) over %ld; max |r - "
                "r_OpenSim| = %.3g m (%s) over %ld\n",
                a.length, a.worstLength.c_str(), a.lengths, a.momentArm, a.worstMomentArm.c_str(), a.momentArms);
    EXPECT_EQ(a.momentArms, 80L * 200 * 39);
    EXPECT_LT(a.length, 1e-6) << a.worstLength;
    EXPECT_LT(a.momentArm, 1e-6) << a.worstMomentArm;
}

// The comparison catches a wrong rule: the same model with one quadrant
// flipped, or one wrap's range moved, disagrees with OpenSim far beyond the
// tolerance at some of the 200 poses.
TEST(opensim_rajagopal_wrap, WrongQuadrantOrRangeIsCaught) {
    std::string dir;
    const Reference* ref = reference(dir);
    if (!ref) GTEST_SKIP() << "no reference data at " << dir;
    loadBuildPlugins();
    const ModelSpec original = readModelFile(osimPath());
    struct Mutation {
        std::string what;
        std::function<void(ModelSpec&)> apply;
    };
    const auto surface = [](ModelSpec& spec, const std::string& name) -> WrapSurfaceSpec& {
        for (WrapSurfaceSpec& s : spec.wrapSurfaces)
            if (s.name == name) return s;
        throw std::runtime_error("no wrap surface " + name);
    };
    const auto wrapOf = [](ModelSpec& spec, const std::string& muscle) -> PathWrapSpec& {
        for (MuscleSpec& m : spec.muscles)
            if (m.name == muscle) return m.wraps.at(0);
        throw std::runtime_error("no muscle " + muscle);
    };
    const std::vector<Mutation> mutations = {
        {"GasMed_at_shank_r quadrant -y -> +y", [&](ModelSpec& s) { surface(s, "GasMed_at_shank_r").quadrant = "+y"; }},
        {"Gmax1_at_pelvis_r quadrant -x -> +x", [&](ModelSpec& s) { surface(s, "Gmax1_at_pelvis_r").quadrant = "+x"; }},
        {"psoas_r wrap range 2 3 -> 3 4", [&](ModelSpec& s) {
             PathWrapSpec& w = wrapOf(s, "psoas_r");
             ASSERT_EQ(w.rangeBegin, 2);
             ASSERT_EQ(w.rangeEnd, 3);
             w.rangeBegin = 3, w.rangeEnd = 4;
         }},
    };
    for (const Mutation& m : mutations) {
        SCOPED_TRACE(m.what);
        ModelSpec spec = original;
        m.apply(spec);
        const Model model(spec);
        const Agreement a = compare(model, *ref);
        std::printf("%s: max length error %.3g m (%s), max moment-arm error %.3g m (%s)\n", m.what.c_str(), a.length,
                    a.worstLength.c_str(), a.momentArm, a.worstMomentArm.c_str());
        // At least 100 times the tolerance.
        EXPECT_GT(std::max(a.length, a.momentArm), 1e-4);
    }
}

}  // namespace
}  // namespace sinew::test

// BothLegs.osim (OpenSim doc v20303: Delp et al. 1990 with Schutte 1993 curves)
// imported directly:
// - its RF and VASINT equilibrium fiber lengths over a knee sweep match OpenSim's
//   AnalyzeTool output within 1e-4 m, OpenSim's own tolerance (testAnalyzeTool.cpp,
//   "testTutorialOne"); oracle ../shared/reference/opensim-outputs/bothlegs_plotter/
//   (README section 1), opensim-org/opensim-core @ 0435b081;
// - its right leg gives the same lengths and moment arms as the hand-written
//   models/delp1990 (generated from the same source by tools/gen, names mapped),
//   within 1e-9 m: the shipped model checked against its source.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "model/model.h"
#include "motion/motion_file.h"
#include "muscle/muscle_model.h"
#include "path/geometry_workspace.h"
#include "plugin/registry.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

class osim_bothlegs : public ::testing::Test {
protected:
    void SetUp() override {
        if (!referenceDir("opensim-outputs/bothlegs_plotter", dir_))
            GTEST_SKIP() << "reference data " << dir_ << " is absent; OpenSim validation skipped";
        loadBuildPlugins();
    }

    void compareFiberLengths(const std::string& statesFile, const std::string& fiberFile) {
        const Model model(readModelFile(dir_ + "/BothLegs.osim"));
        const MotionTable states = readMotionFile(dir_ + "/" + statesFile);
        const MotionTable expected = readMotionFile(dir_ + "/" + fiberFile);
        ASSERT_EQ(states.rows.size(), 100u);
        ASSERT_EQ(expected.rows.size(), states.rows.size());
        ASSERT_FALSE(states.inDegrees);
        // The states hold every coordinate (radians); the coupled patella ones are
        // functions of the knee in Sinew, so only independent coordinates are set.
        std::vector<std::pair<size_t, int>> columns;
        for (size_t j = 0; j < states.labels.size(); ++j) {
            const int c = model.findCoordinate(states.labels[j]);
            if (c >= 0) columns.push_back({j, c});
        }
        ASSERT_EQ(columns.size(), model.coordinates().size());
        GeometryWorkspace ws(model);
        for (size_t k = 0; k < expected.labels.size(); ++k) {
            const std::string& name = expected.labels[k];
            const int m = model.findMuscle(name);
            ASSERT_GE(m, 0) << name;
            const MuscleSpec& spec = model.spec().muscles[m];
            ASSERT_EQ(spec.model, "zajac");
            ASSERT_EQ(spec.curves.size(), 3u) << "the file's own Schutte 1993 curves";
            const auto muscle = PluginRegistry::instance().muscleModel(spec.model).create(spec, false);
            double maxError = 0;
            for (size_t r = 0; r < states.rows.size(); ++r) {
                std::vector<double> q(model.coordinates().size(), 0.0);
                for (const auto& [j, c] : columns) q[c] = states.rows[r][j];
                ws.setPose(q);
                const MuscleEquilibrium e = muscle->equilibrium(ws.length(m), 1.0);
                const double error = std::fabs(e.fiberLength - expected.rows[r][k]);
                EXPECT_LE(error, 1e-4) << name << " row " << r;
                maxError = std::max(maxError, error);
            }
            std::printf("BothLegs.osim %s, %s: max |fiber length - OpenSim| = %.3g m\n", fiberFile.c_str(),
                        name.c_str(), maxError);
        }
    }

    std::string dir_;
};

TEST_F(osim_bothlegs, FiberLengthsAtHip0) {
    compareFiberLengths("plotterGeneratedStates.sto", "std_BothLegs_fiberLength.sto");
}

TEST_F(osim_bothlegs, FiberLengthsAtHip45) {
    compareFiberLengths("plotterGeneratedStatesHip45.sto", "std_BothLegsHip45__FiberLength.sto");
}

// BothLegs name -> models/delp1990 name (tools/gen/delp1990_from_reference.py).
const std::pair<const char*, const char*> kCoordinates[] = {
    {"r_hip_flexion", "hip_flexion_r"}, {"r_hip_adduction", "hip_adduction_r"}, {"r_hip_rotation", "hip_rotation_r"},
    {"r_knee_angle", "knee_angle_r"},   {"r_ankle_angle", "ankle_angle_r"},     {"r_subt_angle", "subtalar_angle_r"},
    {"r_mtp_angle", "mtp_angle_r"}};
const std::pair<const char*, const char*> kMuscles[] = {
    {"GMED1", "glut_med1_r"}, {"GMED2", "glut_med2_r"}, {"GMED3", "glut_med3_r"},   {"GMIN1", "glut_min1_r"},
    {"GMIN2", "glut_min2_r"}, {"GMIN3", "glut_min3_r"}, {"SEMIMEM", "semimem_r"},   {"SEMITEN", "semiten_r"},
    {"BIFEMLH", "bifemlh_r"}, {"BIFEMSH", "bifemsh_r"}, {"SAR", "sar_r"},           {"ADDLONG", "add_long_r"},
    {"ADDBREV", "add_brev_r"}, {"AMAG1", "add_mag1_r"}, {"AMAG2", "add_mag2_r"},    {"AMAG3", "add_mag3_r"},
    {"TFL", "tfl_r"},         {"PECT", "pect_r"},       {"GRA", "grac_r"},          {"GMAX1", "glut_max1_r"},
    {"GMAX2", "glut_max2_r"}, {"GMAX3", "glut_max3_r"}, {"ILIACUS", "iliacus_r"},   {"PSOAS", "psoas_r"},
    {"QUADFEM", "quad_fem_r"}, {"GLEM", "gem_r"},       {"PERI", "peri_r"},         {"RF", "rect_fem_r"},
    {"VASMED", "vas_med_r"},  {"VASINT", "vas_int_r"},  {"VASLAT", "vas_lat_r"},    {"MEDGAS", "med_gas_r"},
    {"LATGAS", "lat_gas_r"},  {"SOL", "soleus_r"},      {"TIBPOST", "tib_post_r"},  {"FLEXDIG", "flex_dig_r"},
    {"FLEXHAL", "flex_hal_r"}, {"TIBANT", "tib_ant_r"}, {"PERBREV", "per_brev_r"},  {"PERLONG", "per_long_r"},
    {"PERTERT", "per_tert_r"}, {"EXTDIG", "ext_dig_r"}, {"EXTHAL", "ext_hal_r"}};

TEST_F(osim_bothlegs, SameGeometryAsShippedDelp1990) {
    const Model osim(readModelFile(dir_ + "/BothLegs.osim"));
    const Model shipped(readModelFile(shippedModel("delp1990")));
    ASSERT_EQ(shipped.coordinates().size(), 7u);
    std::vector<int> osimCoordinate;  // index in osim for each shipped coordinate
    for (const auto& sc : shipped.coordinates()) {
        int found = -1;
        for (const auto& [bl, sinew] : kCoordinates)
            if (sc.name == sinew) found = osim.findCoordinate(bl);
        ASSERT_GE(found, 0) << sc.name;
        osimCoordinate.push_back(found);
    }
    GeometryWorkspace a(osim), b(shipped);
    std::mt19937 rng(11);
    std::vector<double> armsA(osim.coordinates().size()), armsB(shipped.coordinates().size());
    double maxLength = 0, maxArm = 0;
    for (int pose = 0; pose < 50; ++pose) {
        std::vector<double> qb(shipped.coordinates().size()), qa(osim.coordinates().size(), 0.0);
        for (size_t c = 0; c < qb.size(); ++c) {
            const auto& sc = shipped.coordinates()[c];
            qb[c] = std::uniform_real_distribution<double>(sc.rangeMin, sc.rangeMax)(rng);
            qa[osimCoordinate[c]] = qb[c];
        }
        a.setPose(qa);
        b.setPose(qb);
        for (const auto& [bl, sinew] : kMuscles) {
            const int ma = osim.findMuscle(bl), mb = shipped.findMuscle(sinew);
            ASSERT_GE(ma, 0) << bl;
            ASSERT_GE(mb, 0) << sinew;
            const double la = a.lengthAndMomentArms(ma, armsA.data()), lb = b.lengthAndMomentArms(mb, armsB.data());
            maxLength = std::max(maxLength, std::fabs(la - lb));
            for (size_t c = 0; c < qb.size(); ++c)
                maxArm = std::max(maxArm, std::fabs(armsA[osimCoordinate[c]] - armsB[c]));
        }
    }
    std::printf("BothLegs.osim vs models/delp1990, 43 muscles x 50 poses: max length difference %.3g m, max moment-arm "
                "difference %.3g m\n",
                maxLength, maxArm);
    EXPECT_LT(maxLength, 1e-9);
    EXPECT_LT(maxArm, 1e-9);
}

}  // namespace
}  // namespace sinew::test

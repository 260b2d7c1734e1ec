// The worked example models/urdf_leg: a URDF skeleton with muscles from an
// overlay. Its muscle lengths and moment arms equal those of the same leg
// written by hand in the native format (inline below); `sinew sweep` runs on it
// both ways (model.yaml with skeleton/include, and URDF + --muscles overlay);
// `sinew convert` writes a native file that loads back to the same lengths; a
// bad overlay is refused naming its file, line and muscle.
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "model/model.h"
#include "path/geometry_workspace.h"
#include "plugin/registry.h"
#include "spec/model_error.h"
#include "support/command.h"
#include "support/plugins.h"
#include "support/urdf_files.h"

namespace sinew::test {
namespace {

std::string legDir() { return std::string(SINEW_MODELS_DIR) + "/urdf_leg"; }

// leg.urdf by hand in the native format: the same frames (the world weld's
// rpy (90, 0, 0) is body-fixed X-Y-Z (90, 0, 0) too), pins about z.
std::string nativeLeg() {
    std::string pin = R"(
    spatial_transform:
      rotation1: {axis: [0, 0, 1], coordinate: COORD})";
    auto joint = [&](const char* name, const char* parent, const char* child, const char* at, const char* range) {
        std::string j = std::string("  - name: ") + name + "\n    parent: " + parent + "\n    child: " + child +
                        "\n    frame_in_parent: {translation: " + at + "}\n    coordinates:\n      - {name: " + name +
                        ", motion: rotational, range: " + range + "}" + pin + "\n";
        j.replace(j.find("COORD"), 5, name);
        return j;
    };
    return std::string(R"(sinew_model: 1
name: leg_by_hand
units: {angle: degrees}
segments:
  - {name: world}
  - {name: pelvis, mass: 10.75}
  - {name: femur_r, mass: 8.55}
  - {name: tibia_r, mass: 3.5}
  - {name: foot_r, mass: 1.25}
joints:
  - {name: ground_world, parent: ground, child: world}
  - {name: world_pelvis, parent: world, child: pelvis, frame_in_parent: {translation: [0, 0, 0.93], orientation: [90, 0, 0]}}
)") + joint("hip_flexion_r", "pelvis", "femur_r", "[-0.0707, -0.0661, 0.0835]", "[-30, 120]") +
           joint("knee_angle_r", "femur_r", "tibia_r", "[0, -0.396, 0]", "[-120, 10]") +
           joint("ankle_angle_r", "tibia_r", "foot_r", "[0, -0.43, 0]", "[-40, 30]") + "include: [" + legDir() +
           "/muscles.yaml]\n";
}

// The message of the ModelError that loading `path` throws ("" if it loads).
std::string loadError(const std::string& path) {
    try {
        readModelFile(path);
    } catch (const ModelError& e) {
        return e.what();
    }
    return "";
}

class UrdfLeg : public ::testing::Test {
protected:
    void SetUp() override { loadBuildPlugins(); }
};

TEST_F(UrdfLeg, MuscleLengthsOnTheUrdfEqualTheSameLegInNativeFormat) {
    Model urdf(readMuscleOverlay(legDir() + "/muscles.yaml", readModelFile(legDir() + "/leg.urdf")));
    Model native(readModelFile(writeTempFile("leg.yaml", nativeLeg())));
    Model shipped(readModelFile(legDir() + "/model.yaml"));
    ASSERT_EQ(urdf.numMuscles(), 6);
    ASSERT_EQ(native.numMuscles(), 6);
    ASSERT_EQ(shipped.numMuscles(), 6);
    GeometryWorkspace a(urdf), b(native), c(shipped);
    std::mt19937 rng(5);
    double worstLength = 0, worstArm = 0;
    std::vector<double> ra(3), rb(3), rc(3);
    for (int n = 0; n < 50; ++n) {
        std::vector<double> q;
        for (const auto& mc : urdf.coordinates())
            q.push_back(std::uniform_real_distribution<double>(mc.rangeMin, mc.rangeMax)(rng));
        a.setPose(q), b.setPose(q), c.setPose(q);
        for (int m = 0; m < 6; ++m) {
            const double La = a.lengthAndMomentArms(m, ra.data()), Lb = b.lengthAndMomentArms(m, rb.data()),
                         Lc = c.lengthAndMomentArms(m, rc.data());
            worstLength = std::max({worstLength, std::abs(La - Lb), std::abs(La - Lc)});
            for (int k = 0; k < 3; ++k) worstArm = std::max({worstArm, std::abs(ra[k] - rb[k]), std::abs(ra[k] - rc[k])});
        }
    }
    std::printf("URDF + overlay vs native leg: max |dL| = %.3g m, max |dr| = %.3g m\n", worstLength, worstArm);
    EXPECT_LE(worstLength, 1e-12);
    EXPECT_LE(worstArm, 1e-12);
}

TEST_F(UrdfLeg, SweepRunsOnTheShippedModelAndOnUrdfWithAnOverlay) {
    const std::string dir = tempDir();
    const CommandResult shipped = sinew("sweep urdf_leg --vary knee_angle_r=-120:0:10 --muscles group:knee_extensors "
                                        "--out " + dir + "/knee.csv");
    EXPECT_EQ(shipped.code, 0) << shipped.output;
    EXPECT_NE(shipped.output.find("wrote 26 rows (13 poses x 2 muscles)"), std::string::npos) << shipped.output;

    const CommandResult overlay = sinew("sweep " + legDir() + "/leg.urdf --muscles " + legDir() +
                                        "/muscles.yaml --vary ankle_angle_r=-30:20:10 --out " + dir + "/ankle.csv");
    EXPECT_EQ(overlay.code, 0) << overlay.output;
    EXPECT_NE(overlay.output.find("wrote 36 rows (6 poses x 6 muscles)"), std::string::npos) << overlay.output;
    // The overlay's muscles are the ones swept.
    const std::string csv = slurp(dir + "/ankle.csv");
    EXPECT_NE(csv.find("soleus_r"), std::string::npos);
}

TEST_F(UrdfLeg, ConvertWritesANativeModelWithTheSameLengths) {
    const std::string out = tempDir() + "/leg.yaml";
    const CommandResult r = sinew("convert " + legDir() + "/leg.urdf --muscles " + legDir() + "/muscles.yaml --out " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    Model converted(readModelFile(out));
    Model shipped(readModelFile(legDir() + "/model.yaml"));
    GeometryWorkspace a(converted), b(shipped);
    const std::vector<double> q{0.4, -1.1, 0.2};
    a.setPose(q), b.setPose(q);
    for (int m = 0; m < 6; ++m) EXPECT_EQ(a.length(m), b.length(m)) << m;
    // Floating base through the command line too.
    const CommandResult floating = sinew("convert " + legDir() + "/leg.urdf --floating-base --out " + out);
    ASSERT_EQ(floating.code, 0) << floating.output;
    EXPECT_NE(floating.output.find("9 coordinates (9 independent)"), std::string::npos) << floating.output;
}

TEST_F(UrdfLeg, ABadOverlayIsRefusedNamingItsFileLineAndMuscle) {
    const std::string bad = writeTempFile("bad_overlay.yaml", R"(sinew_model: 1
muscles:
  - name: lost
    max_isometric_force: 100
    optimal_fiber_length: 0.1
    tendon_slack_length: 0.2
    path:
      - {name: a, segment: pelvis, location: [0, 0, 0]}
      - {name: b, segment: nowhere_r, location: [0, 0, 0]}
)");
    const std::string out = tempDir() + "/x.csv";
    const CommandResult r = sinew("sweep " + legDir() + "/leg.urdf --muscles " + bad + " --vary knee_angle_r=-10:0:10 --out " + out);
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("bad_overlay.yaml:9: muscle 'lost' point 'b'"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("nowhere_r"), std::string::npos) << r.output;
    EXPECT_FALSE(exists(out));
}

TEST_F(UrdfLeg, ProblemsInASkeletonOrAnIncludeNameBothFiles) {
    const std::string dir = tempDir();
    const std::string model = dir + "/model.yaml";
    std::ofstream(model) << "sinew_model: 1\nname: x\nskeleton: nowhere.urdf\n";
    std::string m = loadError(model);
    EXPECT_NE(m.find(model + ":3: skeleton: 'nowhere.urdf' cannot be read:"), std::string::npos) << m;
    EXPECT_NE(m.find(dir + "/nowhere.urdf: cannot open model file"), std::string::npos) << m;
    std::ofstream(dir + "/overlay.yaml") << "sinew_model: 1\njoints: []\n";
    std::ofstream(model) << "sinew_model: 1\nskeleton: " << legDir() << "/leg.urdf\ninclude: [overlay.yaml]\n";
    m = loadError(model);
    EXPECT_NE(m.find(model + ":3: include: 'overlay.yaml' cannot be added:"), std::string::npos) << m;
    EXPECT_NE(m.find("overlay.yaml:2: unknown key 'joints'"), std::string::npos) << m;
}

TEST_F(UrdfLeg, ABadUrdfFailsTheCommandAndWritesNothing) {
    const std::string bad = writeTempFile("bad.urdf", R"(<robot name="bad">
  <link name="a"/>
  <joint name="j" type="hinge"><parent link="a"/><child link="b"/></joint>
</robot>
)");
    const std::string out = tempDir() + "/bad.yaml";
    const CommandResult r = sinew("convert " + bad + " --out " + out);
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("bad.urdf:3: joint 'j': unknown joint type 'hinge'"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("bad.urdf:3: joint 'j': child link 'b' does not exist"), std::string::npos) << r.output;
    EXPECT_FALSE(exists(out));
}

}  // namespace
}  // namespace sinew::test

// The URDF importer (plugins/urdf): the reference robots load, or are refused
// with the message their data calls for; masses, mimic couplings, continuous
// joints and meshes come through; every bad URDF written inline gets a message
// naming file, line and the link or joint, and no model; urdfdom's own
// console messages reach the user.
#include <gtest/gtest.h>

#include <filesystem>

#include <cmath>
#include <numeric>

#include "model/model.h"
#include "path/geometry_workspace.h"
#include "plugin/registry.h"
#include "spec/model_error.h"
#include "support/command.h"
#include "support/plugins.h"
#include "support/urdf_files.h"
#include "util/model_path.h"

namespace sinew::test {
namespace {

const char* const kTwoLinks = R"(<robot name="two">
  <link name="a"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="b"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="j" type="revolute">
    <parent link="a"/><child link="b"/>
    <origin xyz="0 0 1" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
)";

std::string edited(std::string text, const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
}

// Loads `text` and returns the error message ("" if it loaded).
std::string refusal(const std::string& text, std::vector<std::string>* warnings = nullptr) {
    ImportOptions options;
    options.warning = [&](const std::string& w) {
        if (warnings) warnings->push_back(w);
    };
    try {
        Model model(readModelFile(writeTempFile("bad.urdf", text), options));
    } catch (const ModelError& e) {
        return e.what();
    }
    return "";
}

class UrdfImporter : public ::testing::Test {
protected:
    void SetUp() override { loadBuildPlugins(); }
};

TEST_F(UrdfImporter, ReferenceRobotsLoadWithTheirMassesOrAreRefusedForTheirData) {
    std::string dir;
    if (!referenceDir("urdf", dir)) GTEST_SKIP() << "../shared/reference/urdf is absent";
    struct Expected {
        const char* file;
        size_t links;
        double mass;  // kg, from urdf/README.md
    };
    for (const Expected& e : {Expected{"human_gazebo_humanSubject01_48dof.urdf", 51, 62.2},
                              Expected{"human_gazebo_humanSubjectWithMesh.urdf", 93, 60.0},
                              Expected{"erd_bolt.urdf", 9, 1.254}, Expected{"erd_panda.urdf", 13, 17.452},
                              Expected{"erd_double_pendulum_continuous.urdf", 3, 0.701}}) {
        std::vector<std::string> warnings;
        ImportOptions options;
        options.warning = [&](const std::string& w) { warnings.push_back(w); };
        Model model(readModelFile(dir + "/" + e.file, options));
        const auto& segments = model.spec().segments;
        const double mass = std::accumulate(segments.begin(), segments.end(), 0.0,
                                            [](double m, const SegmentSpec& s) { return m + s.mass; });
        EXPECT_EQ(segments.size(), e.links) << e.file;
        EXPECT_NEAR(mass, e.mass, 5e-4) << e.file;
        // The Bolt's massless feet carry a placeholder inertia: dropped, with a warning.
        EXPECT_EQ(warnings.size(), std::string(e.file) == "erd_bolt.urdf" ? 2u : 0u) << e.file;
    }
    // Every .urdf of the folder is checked here (a new one must be added above).
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        if (entry.path().extension() != ".urdf") continue;
        const std::string name = entry.path().filename().string();
        bool listed = name == "urdfdom_pr2_desc.urdf";
        for (const char* f : {"human_gazebo_humanSubject01_48dof.urdf", "human_gazebo_humanSubjectWithMesh.urdf",
                              "erd_bolt.urdf", "erd_panda.urdf", "erd_double_pendulum_continuous.urdf"})
            listed = listed || name == f;
        EXPECT_TRUE(listed) << name << " is not checked";
    }
    // The PR2 test file's data is not physical for dynamics: two camera mounts
    // break the triangle inequality (Izz 0.01 > Ixx + Iyy = 0.002) and each
    // gripper's tip frame is a massless leaf on a prismatic joint. It loads,
    // with a warning naming each, and a build for forward dynamics is refused.
    std::vector<std::string> warnings;
    ImportOptions options;
    options.warning = [&](const std::string& w) { warnings.push_back(w); };
    const ModelSpec pr2 = readModelFile(dir + "/urdfdom_pr2_desc.urdf", options);
    EXPECT_EQ(pr2.segments.size(), 82u);
    const Model kinematic(pr2);
    EXPECT_EQ(kinematic.coordinates().size(), 44u - 10u);  // 25 revolute + 16 continuous + 3 prismatic, 10 mimics
    std::string all;
    for (const auto& w : warnings) all += w + "\n";
    for (const char* expected : {":911: link 'sensor_mount_link': inertia is not physical",
                                 ":1020: link 'double_stereo_link': inertia is not physical",
                                 ":2313: joint 'r_gripper_joint': moves link 'r_gripper_l_finger_tip_frame', which has no mass",
                                 "joint 'l_gripper_joint': moves link 'l_gripper_l_finger_tip_frame'"})
        EXPECT_NE(all.find(expected), std::string::npos) << expected << "\n" << all;
    ModelOptions dynamics;
    dynamics.dynamics = true;
    try {
        Model m(pr2, dynamics);
        ADD_FAILURE() << "the PR2 was built for dynamics";
    } catch (const ModelError& e) {
        const std::string message = e.what();
        for (const char* expected : {"segment 'sensor_mount_link': inertia is not physical"})
            EXPECT_NE(message.find(expected), std::string::npos) << expected << "\n" << message;
    }
}

TEST_F(UrdfImporter, IllPosedDynamicsIsAWarningAtImportAndRefusedForDynamics) {
    const std::string cases[][3] = {
        {"massless leaf on a moving joint", edited(kTwoLinks, R"(<link name="b"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>)", R"(<link name="b"/>)"),
         "joint 'j': moves "},
        {"inertia breaking the triangle inequality", edited(kTwoLinks, R"(<link name="b"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>)", R"(<link name="b"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.3"/>)"),
         "'b': inertia is not physical"},
    };
    for (const auto& c : cases) {
        std::vector<std::string> warnings;
        EXPECT_EQ(refusal(c[1], &warnings), "") << c[0];
        ASSERT_EQ(warnings.size(), 1u) << c[0];
        EXPECT_NE(warnings[0].find(c[2]), std::string::npos) << c[0] << ": " << warnings[0];
        EXPECT_NE(warnings[0].find("bad.urdf:"), std::string::npos) << c[0] << ": " << warnings[0];
        const std::string path = writeTempFile("bad.urdf", c[1]);
        ModelOptions dynamics;
        dynamics.dynamics = true;
        try {
            ImportOptions quiet;
            quiet.warning = [](const std::string&) {};
            Model m(readModelFile(path, quiet), dynamics);
            ADD_FAILURE() << c[0] << ": built for dynamics";
        } catch (const ModelError& e) {
            EXPECT_NE(std::string(e.what()).find(c[0][0] == 'm' ? "joint 'j': moves segment 'b'" : "segment 'b': inertia"),
                      std::string::npos)
                << c[0] << ": " << e.what();
        }
    }
}

TEST_F(UrdfImporter, HumanSubjectTotalMassIs62Point2Kilograms) {
    std::string dir;
    if (!referenceDir("urdf", dir)) GTEST_SKIP() << "../shared/reference/urdf is absent";
    const ModelSpec spec = readModelFile(dir + "/human_gazebo_humanSubject01_48dof.urdf");
    double mass = 0;
    int massless = 0;
    for (const auto& s : spec.segments) mass += s.mass, massless += s.mass == 0;
    // The README's 62.200 kg is rounded: the file's masses sum to 62.20002 kg.
    EXPECT_NEAR(mass, 62.2, 5e-5);
    EXPECT_EQ(massless, 26);  // the "fake" links between 1-dof rotations, accepted
}

TEST_F(UrdfImporter, MimicJointsFollowMultiplierTimesLeaderPlusOffset) {
    // The panda's mimic has no multiplier or offset (defaults 1 and 0); the
    // inline one has both, and mimics a mimic (the chain is composed).
    std::string dir;
    if (referenceDir("urdf", dir)) {
        const ModelSpec panda = readModelFile(dir + "/erd_panda.urdf");
        ASSERT_EQ(panda.couplings.size(), 1u);
        EXPECT_EQ(panda.couplings[0].dependent, "panda_finger_joint2");
        EXPECT_EQ(panda.couplings[0].independent, "panda_finger_joint1");
        EXPECT_EQ(panda.couplings[0].function.slope, 1.0);
        EXPECT_EQ(panda.couplings[0].function.intercept, 0.0);
    }
    std::string text = edited(kTwoLinks, "</robot>", R"(
  <link name="c"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="d"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="k" type="prismatic">
    <parent link="a"/><child link="c"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
    <mimic joint="j" multiplier="-2" offset="0.1"/>
  </joint>
  <joint name="l" type="revolute">
    <parent link="c"/><child link="d"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
    <mimic joint="k" multiplier="3" offset="-0.5"/>
  </joint>
</robot>)");
    Model model(readModelFile(writeTempFile("mimic.urdf", text)));
    GeometryWorkspace ws(model);
    for (double q : {-0.8, 0.0, 0.3}) {
        ws.setPose({q});
        std::array<double, 9> Rc, Rd;
        std::array<double, 3> pc, pd;
        ws.segmentPose("c", Rc, pc);
        ws.segmentPose("d", Rd, pd);
        const double k = -2 * q + 0.1, l = 3 * k - 0.5;
        EXPECT_NEAR(pc[0], k, 1e-15);
        // d turns about y by l: its x axis is (cos l, 0, -sin l).
        EXPECT_NEAR(Rd[0], std::cos(l), 1e-15);
        EXPECT_NEAR(Rd[6], -std::sin(l), 1e-15);
    }
}

TEST_F(UrdfImporter, ContinuousJointsAreUnboundedDespiteAZeroLimit) {
    std::string dir;
    if (!referenceDir("urdf", dir)) GTEST_SKIP() << "../shared/reference/urdf is absent";
    Model model(readModelFile(dir + "/erd_double_pendulum_continuous.urdf"));
    ASSERT_EQ(model.coordinates().size(), 2u);
    for (const auto& c : model.coordinates()) EXPECT_FALSE(c.clamped) << c.name;
    std::vector<double> pose{2.5, -7.0};
    EXPECT_NO_THROW(model.checkPose(pose));
    GeometryWorkspace ws(model);
    ws.setPose(pose);
    std::array<double, 9> R;
    std::array<double, 3> p;
    ws.segmentPose(model.spec().joints[1].child, R, p);
    double turned = 0;
    for (int i = 0; i < 9; ++i) turned = std::max(turned, std::abs(R[i] - (i % 4 == 0 ? 1.0 : 0.0)));
    EXPECT_GT(turned, 0.1);  // a zero limit did not lock it
}

TEST_F(UrdfImporter, FloatingBaseFreesTheRoot) {
    ImportOptions options;
    options.floatingBase = true;
    Model model(readModelFile(writeTempFile("two.urdf", kTwoLinks), options));
    EXPECT_EQ(model.coordinates().size(), 7u);
    EXPECT_EQ(model.mobilizerKind("ground_a"), "Bushing");
    EXPECT_EQ(model.coordinates()[0].name, "a_rx");
    Model welded(readModelFile(writeTempFile("two.urdf", kTwoLinks)));
    EXPECT_EQ(welded.mobilizerKind("ground_a"), "Weld");
}

TEST_F(UrdfImporter, UnresolvedPackageMeshesAreKeptAndReportedMissingNotAnError) {
    const std::string text = edited(kTwoLinks, "<link name=\"b\">",
                                    R"(<link name="b"><visual><geometry><mesh filename="package://nowhere/meshes/b.stl"/></geometry></visual>)");
    const ModelSpec spec = readModelFile(writeTempFile("mesh.urdf", text));
    ASSERT_EQ(spec.segments[1].meshes.size(), 1u);
    EXPECT_EQ(spec.segments[1].meshes[0], "package://nowhere/meshes/b.stl");
    EXPECT_EQ(missingMeshes(spec), std::vector<std::string>{"package://nowhere/meshes/b.stl"});
}

TEST_F(UrdfImporter, InertiaIsRotatedIntoTheLinkFrame) {
    // A rod along the inertial frame's x (Ixx small), turned 90 degrees about z
    // by the inertial rpy: in link axes it lies along y.
    const std::string text = edited(kTwoLinks, R"(<link name="b"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>)",
                                    R"(<link name="b"><inertial><origin xyz="0.1 0.2 0.3" rpy="0 0 1.5707963267948966"/><mass value="2"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.2"/>)");
    const ModelSpec spec = readModelFile(writeTempFile("rod.urdf", text));
    const SegmentSpec& b = spec.segments[1];
    EXPECT_EQ(b.mass, 2.0);
    EXPECT_EQ(b.massCenter, (Vec3d{0.1, 0.2, 0.3}));
    EXPECT_NEAR(b.inertia[0], 0.2, 1e-15);
    EXPECT_NEAR(b.inertia[1], 0.001, 1e-15);
    EXPECT_NEAR(b.inertia[2], 0.2, 1e-15);
    EXPECT_NEAR(b.inertia[3], 0.0, 1e-15);

    // A general turn with products of inertia, against R I R^T computed here with
    // URDF's fixed-axis convention R = Rz(yaw) Ry(pitch) Rx(roll): a transposed R,
    // or another angle order, gives different numbers.
    const double roll = 0.3, pitch = -0.2, yaw = 0.9;
    const double I[3][3] = {{0.05, 0.004, -0.003}, {0.004, 0.07, 0.002}, {-0.003, 0.002, 0.09}};
    const std::string general = edited(kTwoLinks, R"(<link name="b"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>)",
                                       R"(<link name="b"><inertial><origin xyz="0 0 0" rpy="0.3 -0.2 0.9"/><mass value="2"/><inertia ixx="0.05" ixy="0.004" ixz="-0.003" iyy="0.07" iyz="0.002" izz="0.09"/>)");
    const SegmentSpec g = readModelFile(writeTempFile("general.urdf", general)).segments[1];
    const double cr = std::cos(roll), sr = std::sin(roll), cp = std::cos(pitch), sp = std::sin(pitch),
                 cy = std::cos(yaw), sy = std::sin(yaw);
    const double Rx[3][3] = {{1, 0, 0}, {0, cr, -sr}, {0, sr, cr}};
    const double Ry[3][3] = {{cp, 0, sp}, {0, 1, 0}, {-sp, 0, cp}};
    const double Rz[3][3] = {{cy, -sy, 0}, {sy, cy, 0}, {0, 0, 1}};
    auto mul = [](const double A[3][3], const double B[3][3], double C[3][3]) {
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                C[i][j] = 0;
                for (int k = 0; k < 3; ++k) C[i][j] += A[i][k] * B[k][j];
            }
    };
    double Rzy[3][3], R[3][3], RI[3][3], Rt[3][3], expected[3][3];
    mul(Rz, Ry, Rzy);
    mul(Rzy, Rx, R);
    mul(R, I, RI);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) Rt[i][j] = R[j][i];
    mul(RI, Rt, expected);
    const double got[6] = {g.inertia[0], g.inertia[1], g.inertia[2], g.inertia[3], g.inertia[4], g.inertia[5]};
    const double want[6] = {expected[0][0], expected[1][1], expected[2][2], expected[0][1], expected[0][2], expected[1][2]};
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(got[k], want[k], 1e-15) << "inertia component " << k;
    EXPECT_GT(std::fabs(want[3]), 1e-3);  // the products of inertia are really there
}

TEST_F(UrdfImporter, BadUrdfsAreRefusedNamingTheLinkOrJoint) {
    const std::string cases[][3] = {
        {"missing parent link", edited(kTwoLinks, R"(<parent link="a"/>)", R"(<parent link="nowhere"/>)"),
         "bad.urdf:4: joint 'j': parent link 'nowhere' does not exist"},
        {"cycle", edited(kTwoLinks, "</robot>", R"(<joint name="back" type="fixed"><parent link="b"/><child link="a"/></joint>
</robot>)"),
         "joints form a cycle (each joint's parent link is the child of the next): "},
        {"unknown joint type", edited(kTwoLinks, R"(type="revolute")", R"(type="hinge")"),
         "bad.urdf:4: joint 'j': unknown joint type 'hinge'"},
        {"NaN in an origin", edited(kTwoLinks, R"(xyz="0 0 1")", R"(xyz="0 nan 1")"),
         "bad.urdf:6: joint 'j': origin xyz must be 3 finite numbers, got '0 nan 1'"},
        {"negative mass", edited(kTwoLinks, R"(<link name="b"><inertial><mass value="1"/>)", R"(<link name="b"><inertial><mass value="-1"/>)"),
         "bad.urdf:3: link 'b': mass must be >= 0, got -1"},
        {"zero axis on a revolute", edited(kTwoLinks, R"(<axis xyz="0 0 1"/>)", R"(<axis xyz="0 0 0"/>)"),
         "bad.urdf:6: joint 'j': a revolute joint needs a non-zero axis, got '0 0 0'"},
        {"unknown mimic leader", edited(kTwoLinks, R"(<axis xyz="0 0 1"/>)", R"(<axis xyz="0 0 1"/><mimic joint="ghost"/>)"),
         "bad.urdf:4: joint 'j': mimics joint 'ghost', which does not exist"},
    };
    for (const auto& c : cases) {
        const std::string message = refusal(c[1]);
        EXPECT_NE(message.find(c[2]), std::string::npos) << c[0] << ": got\n" << message;
    }
    // The cycle names its joints.
    const std::string cycle = refusal(cases[1][1]);
    EXPECT_NE(cycle.find("back -> j"), std::string::npos) << cycle;
}

TEST_F(UrdfImporter, UrdfdomsOwnMessagesArePassedOn) {
    // A revolute joint without <limit> is refused by urdfdom itself, which says
    // why through console_bridge; that text must reach the user.
    const std::string message =
        refusal(edited(kTwoLinks, R"(<limit lower="-1" upper="1" effort="1" velocity="1"/>)", ""));
    EXPECT_NE(message.find("urdfdom"), std::string::npos) << message;
    EXPECT_NE(message.find("limit"), std::string::npos) << message;
    EXPECT_NE(message.find("[j]"), std::string::npos) << message;
    // A problem urdfdom reports but survives (an empty <geometry>) loads, and
    // urdfdom's words reach the warning sink.
    std::vector<std::string> warnings;
    EXPECT_EQ(refusal(edited(kTwoLinks, "<link name=\"b\">", "<link name=\"b\"><visual><geometry></geometry></visual>"),
                      &warnings),
              "");
    ASSERT_FALSE(warnings.empty());
    EXPECT_NE(warnings[0].find("urdfdom: Geometry tag contains no child element"), std::string::npos) << warnings[0];
}


TEST_F(UrdfImporter, FilesThatAreNotAUrdfAreRefusedWithFileAndLineNeverACrash) {
    // Each was a crash, a silent misreading or a message that said nothing
    // (issue 13): the XML never reaches urdfdom's TinyXML unchecked.
    std::string deep = "<robot name=\"deep\">\n";
    for (int k = 0; k < 200000; ++k) deep += "<a>";
    for (int k = 0; k < 200000; ++k) deep += "</a>";
    deep += "\n</robot>\n";
    const std::string cases[][3] = {
        {"empty file", "", "bad.urdf:1: the file is empty"},
        {"white space only", "  \n\n", "bad.urdf:1: the file is empty"},
        {"declaration only", "<?xml version=\"1.0\"?>\n", "bad.urdf:1: holds no element"},
        {"comment only", "<!-- a robot -->\n", "bad.urdf:1: holds no element"},
        {"wrong top element", "<?xml version=\"1.0\"?>\n<model name=\"x\"/>\n",
         "bad.urdf:2: a URDF's top element is <robot>, got <model>"},
        {"DOCTYPE with entities", "<?xml version=\"1.0\"?>\n<!DOCTYPE robot [\n<!ENTITY m \"1\">\n]>\n" + std::string(kTwoLinks),
         "bad.urdf:2: <!DOCTYPE>: a document type declaration with an internal subset"},
        {"undeclared entity", edited(kTwoLinks, R"(<mass value="1"/>)", R"(<mass value="&m;"/>)"),
         "bad.urdf:2: entity '&m;': XML defines only"},
        {"binary file", std::string("\x7f" "ELF\x02\x01\x01\0\0\0", 10), "bad.urdf:1: the file holds the control byte 0x02"},
        {"UTF-16", std::string("\xff\xfe<\0r\0o\0", 8), "bad.urdf:1: the file is UTF-16 or UTF-32 text"},
        {"nested 200 000 deep", deep, "bad.urdf:2: elements are nested more than 100 deep"},
    };
    for (const auto& c : cases) {
        const std::string message = refusal(c[1]);
        EXPECT_NE(message.find(c[2]), std::string::npos) << c[0] << ": got\n" << message;
    }
    // A plain <!DOCTYPE> (no internal subset) is read: both XML libraries skip it.
    EXPECT_EQ(refusal("<?xml version=\"1.0\"?>\n<!DOCTYPE robot>\n" + std::string(kTwoLinks)), "");
    EXPECT_EQ(refusal("<!DOCTYPE robot SYSTEM \"robot[1].dtd\">\n" + std::string(kTwoLinks)), "");
    // Predefined entities and character references are XML's own.
    EXPECT_EQ(refusal(edited(kTwoLinks, R"(<robot name="two">)", R"(<robot name="a &amp; b &#233;">)")), "");
}

TEST_F(UrdfImporter, BytesThatAreNotUtf8AreReadAsWindows1252WithAWarning) {
    std::vector<std::string> warnings;
    // 0xE9 is 'e acute' in ISO-8859-1 and Windows-1252; a link named with it.
    const std::string text = edited(edited(kTwoLinks, R"(<link name="b">)", "<link name=\"b\xe9\">"),
                                    R"(<child link="b"/>)", "<child link=\"b\xe9\"/>");
    EXPECT_EQ(refusal(text, &warnings), "");
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("bad.urdf:3: the byte 0xE9 is not UTF-8: the file is read as Windows-1252"),
              std::string::npos)
        << warnings[0];
    ImportOptions quiet;
    quiet.warning = [](const std::string&) {};
    const ModelSpec spec = readModelFile(writeTempFile("latin.urdf", text), quiet);
    EXPECT_EQ(spec.segments.at(1).name, "b\xc3\xa9");  // UTF-8
}

TEST_F(UrdfImporter, NonFiniteNumbersAnywhereUrdfdomReadsAreRefusedWithTheirLine) {
    const std::string cases[][3] = {
        {"limit", edited(kTwoLinks, R"(lower="-1")", R"(lower="-inf")"),
         "bad.urdf:6: joint 'j': limit lower must be a finite number, got '-inf'"},
        {"velocity", edited(kTwoLinks, R"(velocity="1")", R"(velocity="nan")"),
         "bad.urdf:6: joint 'j': limit velocity must be a finite number, got 'nan'"},
        {"rpy", edited(kTwoLinks, R"(rpy="0 0 0")", R"(rpy="0 1e999 0")"),
         "bad.urdf:6: joint 'j': origin rpy must be 3 finite numbers, got '0 1e999 0'"},
        {"axis", edited(kTwoLinks, R"(<axis xyz="0 0 1"/>)", R"(<axis xyz="0 0 inf"/>)"),
         "bad.urdf:6: joint 'j': axis xyz must be 3 finite numbers, got '0 0 inf'"},
        {"mass", edited(kTwoLinks, R"(<link name="b"><inertial><mass value="1"/>)", R"(<link name="b"><inertial><mass value="NaN"/>)"),
         "bad.urdf:3: link 'b': mass value must be a finite number, got 'NaN'"},
        {"inertia", edited(kTwoLinks, R"(<link name="b"><inertial><mass value="1"/><inertia ixx="0.1")", R"(<link name="b"><inertial><mass value="1"/><inertia ixx="inf")"),
         "bad.urdf:3: link 'b': inertia ixx must be a finite number, got 'inf'"},
        {"dynamics", edited(kTwoLinks, R"(<axis xyz="0 0 1"/>)", "<axis xyz=\"0 0 1\"/>\n<dynamics damping=\"nan\"/>"),
         "bad.urdf:7: joint 'j': dynamics damping must be a finite number, got 'nan'"},
        {"visual origin", edited(kTwoLinks, R"(<link name="b">)", "<link name=\"b\">\n<visual><origin xyz=\"nan 0 0\"/><geometry><box size=\"1 1 1\"/></geometry></visual>"),
         "bad.urdf:4: link 'b': visual origin xyz must be 3 finite numbers, got 'nan 0 0'"},
        {"cylinder", edited(kTwoLinks, R"(<link name="b">)", "<link name=\"b\">\n<collision><geometry><cylinder radius=\"inf\" length=\"1\"/></geometry></collision>"),
         "bad.urdf:4: link 'b': cylinder radius must be a finite number, got 'inf'"},
    };
    for (const auto& c : cases) {
        const std::string message = refusal(c[1]);
        EXPECT_NE(message.find(c[2]), std::string::npos) << c[0] << ": got\n" << message;
    }
}

// A root link "ground" (which Sinew's ground frame would collide with).
const char* const kGroundRoot = R"(<robot name="grounded">
  <link name="ground"/>
  <link name="base"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="mount" type="revolute">
    <parent link="ground"/><child link="base"/>
    <origin xyz="0 0 1" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
)";

TEST_F(UrdfImporter, ARootLinkNamedGroundIsGroundAndAnyOtherIsRenamed) {
    // The root "ground": Sinew's ground itself, silently (it holds nothing).
    std::vector<std::string> warnings;
    EXPECT_EQ(refusal(kGroundRoot, &warnings), "");
    EXPECT_TRUE(warnings.empty()) << warnings.front();
    ImportOptions options;
    options.warning = [&](const std::string& w) { warnings.push_back(w); };
    const ModelSpec spec = readModelFile(writeTempFile("g.urdf", kGroundRoot), options);
    ASSERT_EQ(spec.segments.size(), 1u);
    EXPECT_EQ(spec.segments[0].name, "base");
    ASSERT_EQ(spec.joints.size(), 1u);
    EXPECT_EQ(spec.joints[0].name, "mount");
    EXPECT_EQ(spec.joints[0].parent, "ground");
    // With a mass, the root is still ground, and the warning says the mass is not used.
    warnings.clear();
    EXPECT_EQ(refusal(edited(kGroundRoot, R"(<link name="ground"/>)",
                             R"(<link name="ground"><inertial><mass value="5"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>)"),
                      &warnings),
              "");
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("bad.urdf:2: link 'ground': the root link is taken as Sinew's ground frame; its "
                               "<inertial> is not used"),
              std::string::npos)
        << warnings[0];
    // With a floating base, the root moves: it is a body, renamed.
    warnings.clear();
    ImportOptions floating = options;
    floating.floatingBase = true;
    const ModelSpec free = readModelFile(writeTempFile("g.urdf", kGroundRoot), floating);
    ASSERT_EQ(free.segments.size(), 2u);
    EXPECT_EQ(free.segments[0].name, "ground_link");
    EXPECT_EQ(free.joints[1].parent, "ground_link");
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("g.urdf:2: link 'ground': 'ground' is Sinew's fixed frame, and this link is the "
                               "floating base: it is read as segment 'ground_link'"),
              std::string::npos)
        << warnings[0];
    // A link "ground" below the root (example-robot-data's TwoDofs: world ->
    // ground, turned): renamed, past a link already called ground_link, and
    // every joint naming it follows.
    const std::string below = edited(kTwoLinks, "</robot>", R"(
  <link name="ground"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="ground_link"/>
  <joint name="to_ground" type="fixed"><parent link="b"/><child link="ground"/><origin xyz="0 0 1" rpy="0 0 1.57"/></joint>
  <joint name="past" type="fixed"><parent link="ground"/><child link="ground_link"/></joint>
</robot>)");
    warnings.clear();
    const ModelSpec renamed = readModelFile(writeTempFile("below.urdf", below), options);
    Model built(renamed);
    ASSERT_EQ(renamed.segments.size(), 4u);
    EXPECT_EQ(renamed.segments[2].name, "ground_link_2");
    EXPECT_EQ(renamed.segments[3].name, "ground_link");
    EXPECT_EQ(renamed.joints[2].child, "ground_link_2");
    EXPECT_EQ(renamed.joints[3].parent, "ground_link_2");
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("below.urdf:9: link 'ground': 'ground' is Sinew's fixed frame, and this link is not "
                               "the URDF's root: it is read as segment 'ground_link_2'"),
              std::string::npos)
        << warnings[0];
}

TEST_F(UrdfImporter, AMimicOnAFixedJointIsIgnoredWithAWarning) {
    // TALOS's grippers (example-robot-data): fixed joints carry <mimic>.
    const std::string text = edited(kTwoLinks, "</robot>", R"(
  <link name="c"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="k" type="fixed">
    <parent link="b"/><child link="c"/>
    <mimic joint="ghost" multiplier="2"/>
  </joint>
</robot>)");
    std::vector<std::string> warnings;
    EXPECT_EQ(refusal(text, &warnings), "");
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("bad.urdf:10: joint 'k': a fixed joint has no coordinate to couple: its <mimic "
                               "joint=\"ghost\"/> is ignored"),
              std::string::npos)
        << warnings[0];
    ImportOptions quiet;
    quiet.warning = [](const std::string&) {};
    EXPECT_TRUE(readModelFile(writeTempFile("fixed.urdf", text), quiet).couplings.empty());
}

TEST_F(UrdfImporter, AnInertiaUnphysicalOnlyInAnotherFrameIsAWarningNotSimbodysError) {
    // The Allegro hand's link_9.0 (example-robot-data): the moments and
    // products pass Simbody's tests in the file's axes, but its principal
    // moments break the triangle inequality (9.98e-5 > 1.84e-4 / 2), and
    // Simbody threw "Required condition 'Ixx+Slop>=std::abs(2*Iyz) ...'" once
    // it had re-expressed the inertia in the joint's frame (axis y).
    const std::string text = edited(edited(kTwoLinks,
        R"(<link name="b"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>)",
        R"(<link name="b"><inertial><mass value="0.065"/><inertia ixx="7.95654166667e-05" ixy="1.7199e-05" ixz="8.75875e-06" iyy="2.47088833333e-05" iyz="2.413125e-05" izz="7.95654166667e-05"/>)"),
        R"(<axis xyz="0 0 1"/>)", R"(<axis xyz="0 1 0"/>)");
    std::vector<std::string> warnings;
    EXPECT_EQ(refusal(text, &warnings), "");  // built for kinematics
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("bad.urdf:3: link 'b': inertia is not physical"), std::string::npos) << warnings[0];
    ImportOptions quiet;
    quiet.warning = [](const std::string&) {};
    ModelOptions dynamics;
    dynamics.dynamics = true;
    try {
        Model m(readModelFile(writeTempFile("allegro.urdf", text), quiet), dynamics);
        ADD_FAILURE() << "built for dynamics";
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("allegro.urdf:3: segment 'b': inertia is not physical"), std::string::npos)
            << e.what();
    }
    // A physical inertia with large products, and a zero one written as
    // rounding noise (iCub's r_hip_2: -5.4e-20), are accepted as Simbody does.
    for (const char* inertia : {R"(ixx="2" ixy="0.4" ixz="0.4" iyy="2" iyz="0.4" izz="2")",
                                R"(ixx="-5.42101e-20" ixy="0" ixz="0" iyy="-5.42101e-20" iyz="0" izz="0")"}) {
        warnings.clear();
        EXPECT_EQ(refusal(edited(kTwoLinks, R"(ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint)", std::string(inertia) + "/></inertial></link>\n  <joint"), &warnings), "") << inertia;
        EXPECT_TRUE(warnings.empty()) << inertia << ": " << warnings.front();
        Model m(readModelFile(writeTempFile("fine.urdf", edited(kTwoLinks, R"(ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint)", std::string(inertia) + "/></inertial></link>\n  <joint")), quiet), dynamics);
    }
}

}  // namespace
}  // namespace sinew::test

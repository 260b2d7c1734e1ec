// The osim importer (plugins/osim): every reference model imports and builds with
// exact moment arms; standard joints move as OpenSim's; bad files are refused
// with file, line and element.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <algorithm>
#include <filesystem>
#include <fstream>

#include "model/model.h"
#include "muscle/muscle_model.h"
#include "path/geometry_workspace.h"
#include "plugin/registry.h"
#include "spec/model_error.h"
#include "support/command.h"
#include "support/moment_arm_check.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

class osim_model : public ::testing::Test {
protected:
    void SetUp() override { loadBuildPlugins(); }

    std::string write(const std::string& text) {
        if (dir_.empty()) dir_ = tempDir();
        const std::string path = dir_ + "/model.osim";
        std::ofstream(path) << text;
        return path;
    }

    // The ModelError's text when reading `text`, "" if it reads.
    std::string errorOf(const std::string& text) { return modelErrorOf(write(text)); }

    std::string dir_;
};

int lineOf(const std::string& text, const std::string& needle) {
    const size_t at = text.find(needle);
    EXPECT_NE(at, std::string::npos) << needle;
    int line = 1;
    for (size_t i = 0; i < at; ++i) line += text[i] == '\n';
    return line;
}

// A 4.x model: a body on a joint of the given type and coordinates, with the
// parent side offset and turned, and one muscle from ground to a point on the body.
std::string model4(const std::string& jointType, const std::string& coordinates,
                   const std::string& parentOrientation = "0 0 0", const std::string& extra = "") {
    std::string coords;
    for (const std::string& c : {std::string("q0"), std::string("q1"), std::string("q2"), std::string("q3"),
                                 std::string("q4"), std::string("q5")})
        if (coordinates.find(c) != std::string::npos)
            coords += "<Coordinate name=\"" + c + "\"><default_value>0</default_value><range>-3 3</range></Coordinate>\n";
    return R"(<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
<Model name="m">
<Ground name="ground"/>
<BodySet name="bodyset"><objects>
<Body name="b"><mass>1</mass><mass_center>0 0 0</mass_center><inertia>0.1 0.1 0.1 0 0 0</inertia></Body>
</objects></BodySet>
<JointSet name="jointset"><objects>
<)" + jointType + R"( name="j">
<socket_parent_frame>ground_offset</socket_parent_frame>
<socket_child_frame>b_offset</socket_child_frame>
<coordinates>
)" + coords + R"(</coordinates>
<frames>
<PhysicalOffsetFrame name="ground_offset"><socket_parent>/ground</socket_parent><translation>0.1 0.2 0.3</translation><orientation>)" +
           parentOrientation + R"(</orientation></PhysicalOffsetFrame>
<PhysicalOffsetFrame name="b_offset"><socket_parent>/bodyset/b</socket_parent><translation>0 0 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame>
</frames>
)" + extra + R"(</)" + jointType + R"(>
</objects></JointSet>
<ForceSet name="forceset"><objects>
<Thelen2003Muscle name="m1">
<GeometryPath name="geometrypath"><PathPointSet><objects>
<PathPoint name="p1"><socket_parent_frame>/ground</socket_parent_frame><location>0 0 0</location></PathPoint>
<PathPoint name="p2"><socket_parent_frame>/bodyset/b</socket_parent_frame><location>0.3 -0.2 0.1</location></PathPoint>
</objects></PathPointSet></GeometryPath>
<max_isometric_force>100</max_isometric_force><optimal_fiber_length>0.1</optimal_fiber_length>
<tendon_slack_length>0.2</tendon_slack_length><pennation_angle_at_optimal>0</pennation_angle_at_optimal>
</Thelen2003Muscle>
</objects></ForceSet>
</Model>
</OpenSimDocument>
)";
}

// Where the muscle's second point is in ground at pose q.
std::array<double, 3> insertionAt(const Model& model, const std::vector<double>& q) {
    GeometryWorkspace ws(model);
    ws.setPose(q);
    return ws.activePointsInGround(0).back();
}

using Vec = std::array<double, 3>;
Vec rotX(double a, Vec p) { return {p[0], std::cos(a) * p[1] - std::sin(a) * p[2], std::sin(a) * p[1] + std::cos(a) * p[2]}; }
Vec rotY(double a, Vec p) { return {std::cos(a) * p[0] + std::sin(a) * p[2], p[1], -std::sin(a) * p[0] + std::cos(a) * p[2]}; }
Vec rotZ(double a, Vec p) { return {std::cos(a) * p[0] - std::sin(a) * p[1], std::sin(a) * p[0] + std::cos(a) * p[1], p[2]}; }
Vec plus(Vec a, Vec b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }

void expectNear(const Vec& a, const Vec& b) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], b[k], 1e-12) << "component " << k;
}

const Vec kOrigin{0.1, 0.2, 0.3}, kPoint{0.3, -0.2, 0.1};

TEST_F(osim_model, PinJointTurnsAboutZOfTurnedParentFrame) {
    // The parent frame is turned 90 degrees about x, so the pin's z is ground's -y.
    const Model m(readModelFile(write(model4("PinJoint", "q0", "1.5707963267948966 0 0"))));
    const double q = 0.7;
    expectNear(insertionAt(m, {q}), plus(kOrigin, rotX(M_PI / 2, rotZ(q, kPoint))));
}

TEST_F(osim_model, SliderJointMovesAlongX) {
    const Model m(readModelFile(write(model4("SliderJoint", "q0"))));
    expectNear(insertionAt(m, {0.25}), plus(kOrigin, plus({0.25, 0, 0}, kPoint)));
    EXPECT_EQ(m.coordinates()[0].motion, MotionType::Translational);
}

TEST_F(osim_model, UniversalJointIsXThenY) {
    const Model m(readModelFile(write(model4("UniversalJoint", "q0 q1"))));
    expectNear(insertionAt(m, {0.4, -0.9}), plus(kOrigin, rotX(0.4, rotY(-0.9, kPoint))));
}

TEST_F(osim_model, BallAndGimbalJointsAreBodyFixedXYZ) {
    for (const char* type : {"BallJoint", "GimbalJoint"}) {
        const Model m(readModelFile(write(model4(type, "q0 q1 q2"))));
        expectNear(insertionAt(m, {0.4, -0.9, 1.3}), plus(kOrigin, rotX(0.4, rotY(-0.9, rotZ(1.3, kPoint)))));
    }
}

TEST_F(osim_model, PlanarJointIsRotationZThenTranslationXY) {
    const Model m(readModelFile(write(model4("PlanarJoint", "q0 q1 q2"))));
    expectNear(insertionAt(m, {0.6, 0.2, -0.1}), plus(kOrigin, plus({0.2, -0.1, 0}, rotZ(0.6, kPoint))));
    EXPECT_EQ(m.coordinates()[0].motion, MotionType::Rotational);
    EXPECT_EQ(m.coordinates()[1].motion, MotionType::Translational);
}

TEST_F(osim_model, FreeJointRotatesThenTranslatesInParent) {
    const Model m(readModelFile(write(model4("FreeJoint", "q0 q1 q2 q3 q4 q5"))));
    const std::vector<double> q{0.4, -0.9, 1.3, 0.2, -0.1, 0.05};
    expectNear(insertionAt(m, q), plus(kOrigin, plus({0.2, -0.1, 0.05}, rotX(0.4, rotY(-0.9, rotZ(1.3, kPoint))))));
}

TEST_F(osim_model, WeldJointHoldsTheOffset) {
    const Model m(readModelFile(write(model4("WeldJoint", ""))));
    expectNear(insertionAt(m, {}), plus(kOrigin, kPoint));
}

TEST_F(osim_model, OffsetFramesOnOffsetFramesCompose) {
    // The joint's parent frame sits on another offset frame (a sibling, so "../"), itself turned on ground:
    // p = t1 + R1 (t2 + R2 p_b), with R = Rx Ry Rz of the orientations.
    std::string text = model4("WeldJoint", "", "0.3 -0.2 0.5");
    text.replace(text.find("<socket_parent_frame>ground_offset<"), 35, "<socket_parent_frame>second_offset<");
    text.replace(text.find("</frames>"), 0,
                 "<PhysicalOffsetFrame name=\"second_offset\"><socket_parent>../ground_offset</socket_parent>"
                 "<translation>0.05 0.1 -0.2</translation><orientation>-0.4 0.7 0.1</orientation></PhysicalOffsetFrame>\n");
    const Model m(readModelFile(write(text)));
    auto rot = [](double a, double b, double c, Vec p) { return rotX(a, rotY(b, rotZ(c, p))); };
    const Vec inSecond = plus({0.05, 0.1, -0.2}, rot(-0.4, 0.7, 0.1, kPoint));
    expectNear(insertionAt(m, {}), plus(kOrigin, rot(0.3, -0.2, 0.5, inSecond)));
}

TEST_F(osim_model, CustomJointFunctionsAreRead) {
    // rotation1 = 2 q about z (LinearFunction), translation1 = PiecewiseLinearFunction of q.
    const std::string transform = R"(<SpatialTransform>
<TransformAxis name="rotation1"><coordinates>q0</coordinates><axis>0 0 1</axis><LinearFunction name="function"><coefficients>2 0</coefficients></LinearFunction></TransformAxis>
<TransformAxis name="rotation2"><coordinates></coordinates><axis>1 0 0</axis><Constant name="function"><value>0</value></Constant></TransformAxis>
<TransformAxis name="rotation3"><coordinates></coordinates><axis>0 1 0</axis><Constant name="function"><value>0</value></Constant></TransformAxis>
<TransformAxis name="translation1"><coordinates>q0</coordinates><axis>1 0 0</axis><PiecewiseLinearFunction name="function"><x>0 1</x><y>0 0.5</y></PiecewiseLinearFunction></TransformAxis>
<TransformAxis name="translation2"><coordinates>q0</coordinates><axis>0 1 0</axis><PolynomialFunction name="function"><coefficients>1 0 0</coefficients></PolynomialFunction></TransformAxis>
<TransformAxis name="translation3"><coordinates></coordinates><axis>0 0 1</axis><Constant name="function"><value>0</value></Constant></TransformAxis>
</SpatialTransform>
)";
    const Model m(readModelFile(write(model4("CustomJoint", "q0", "0 0 0", transform))));
    const double q = 0.3;
    // Piecewise linear: slope 0.5 inside [0, 1]; polynomial q^2.
    expectNear(insertionAt(m, {q}), plus(kOrigin, plus({0.5 * q, q * q, 0}, rotZ(2 * q, kPoint))));
    EXPECT_EQ(m.spec().muscles[0].model, "thelen2003");
}

TEST_F(osim_model, MalformedXmlNamesTheLine) {
    std::string text = model4("PinJoint", "q0");
    text.replace(text.find("</Body>"), 7, "</Bod>");
    const std::string e = errorOf(text);
    EXPECT_NE(e.find("model.osim:" + std::to_string(lineOf(text, "</Bod>")) + ": malformed XML"), std::string::npos) << e;
}

// OpenSim's spellings of meters read; other length units are refused at their line.
TEST_F(osim_model, LengthUnitsInOpenSimsSpellingsOfMeters) {
    for (const char* units : {"meters", "METERS", "m", "M"}) {
        std::string text = model4("PinJoint", "q0");
        text.replace(text.find("<Ground"), 0, std::string("<length_units>") + units + "</length_units>\n");
        EXPECT_EQ(errorOf(text), "") << units;
    }
    std::string text = model4("PinJoint", "q0");
    text.replace(text.find("<Ground"), 0, "<length_units>mm</length_units>\n");
    const std::string e = errorOf(text);
    EXPECT_NE(e.find("model.osim:" + std::to_string(lineOf(text, "<length_units>")) +
                     ": Model 'm': length_units must be meters, got 'mm'"),
              std::string::npos)
        << e;
}

TEST_F(osim_model, UnknownBodyInASocket) {
    std::string text = model4("PinJoint", "q0");
    text.replace(text.find("<socket_parent>/bodyset/b<"), 26, "<socket_parent>/bodyset/c<");
    const std::string e = errorOf(text);
    EXPECT_NE(e.find("model.osim:" + std::to_string(lineOf(text, "/bodyset/c")) +
                     ": PinJoint 'j': <socket_parent>: no body or frame at '/bodyset/c'"),
              std::string::npos)
        << e;
}

TEST_F(osim_model, FunctionWithMismatchedKnots) {
    const std::string transform = R"(<SpatialTransform>
<TransformAxis name="rotation1"><coordinates>q0</coordinates><axis>0 0 1</axis><SimmSpline name="function"><x>0 1 2</x><y>0 1</y></SimmSpline></TransformAxis>
</SpatialTransform>
)";
    const std::string text = model4("CustomJoint", "q0", "0 0 0", transform);
    const std::string e = errorOf(text);
    EXPECT_NE(e.find("model.osim:" + std::to_string(lineOf(text, "<SimmSpline")) +
                     ": CustomJoint 'j' rotation1: SimmSpline has 3 x values but 2 y values"),
              std::string::npos)
        << e;
}

TEST_F(osim_model, MuscleWithNoPath) {
    std::string text = model4("PinJoint", "q0");
    const size_t a = text.find("<GeometryPath"), b = text.find("</GeometryPath>") + 15;
    text.erase(a, b - a);
    const std::string e = errorOf(text);
    EXPECT_NE(e.find("model.osim:" + std::to_string(lineOf(text, "<Thelen2003Muscle")) +
                     ": muscle 'm1': path has 0 point(s)"),
              std::string::npos)
        << e;
}

TEST_F(osim_model, UnknownJointTypeIsAnError) {
    const std::string text = model4("EllipsoidJoint", "q0 q1 q2");
    const std::string e = errorOf(text);
    EXPECT_NE(e.find(":" + std::to_string(lineOf(text, "<EllipsoidJoint")) +
                     ": EllipsoidJoint 'j': joint type EllipsoidJoint is not supported"),
              std::string::npos)
        << e;
}

TEST_F(osim_model, UnsupportedElementsAreListedOnce) {
    std::string text = model4("PinJoint", "q0");
    text.replace(text.find("</objects></ForceSet>"), 0,
                 "<PathActuator name=\"act\"><optimal_force>1</optimal_force></PathActuator>\n");
    text.replace(text.find("</Model>"), 0,
                 "<ConstraintSet name=\"c\"><objects><WeldConstraint name=\"w\"/></objects></ConstraintSet>\n");
    const ModelSpec spec = readModelFile(write(text));
    ASSERT_EQ(spec.importWarnings.size(), 1u);
    EXPECT_NE(spec.importWarnings[0].find("ConstraintSet: WeldConstraint 'w'; ForceSet: PathActuator 'act'"),
              std::string::npos)
        << spec.importWarnings[0];
}

// The muscle classes that map onto the zajac model, the coordinate flags, and
// the wrap objects: spheres, ellipsoids and tori kept, other types named in a warning.
TEST_F(osim_model, MuscleClassesCoordinateFlagsAndWrapObjectsAreRead) {
    std::string text = model4("PinJoint", "q0");
    const std::string coordinate = "<Coordinate name=\"q0\"><default_value>0</default_value><range>-3 3</range></Coordinate>";
    ASSERT_NE(text.find(coordinate), std::string::npos);
    text.replace(text.find(coordinate), coordinate.size(),
                 "<Coordinate name=\"q0\"><default_value>0.25</default_value><range>-1 2</range>"
                 "<clamped>false</clamped><locked>true</locked></Coordinate>");
    text.replace(text.find("<Body name=\"b\"><mass>1</mass>"), std::string("<Body name=\"b\"><mass>1</mass>").size(),
                 "<Body name=\"b\"><mass>1</mass><WrapObjectSet><objects>"
                 "<WrapSphere name=\"ball\"><translation>0.1 0 0</translation><xyz_body_rotation>0 0 0</xyz_body_rotation>"
                 "<radius>0.05</radius><quadrant>-Y</quadrant></WrapSphere>"
                 "<WrapEllipsoid name=\"egg\"><dimensions>0.1 0.2 0.3</dimensions></WrapEllipsoid>"
                 "<WrapTorus name=\"ring\"><inner_radius>0.01</inner_radius><outer_radius>0.05</outer_radius></WrapTorus>"
                 "<WrapDoubleCylinderObst name=\"odd\"/>"
                 "</objects></WrapObjectSet>");
    const std::string wraps = "<PathWrapSet><objects><PathWrap name=\"w1\"><wrap_object>ball</wrap_object></PathWrap>"
                              "<PathWrap name=\"w2\"><wrap_object>egg</wrap_object></PathWrap>"
                              "<PathWrap name=\"w3\"><wrap_object>ring</wrap_object></PathWrap>"
                              "<PathWrap name=\"w4\"><wrap_object>odd</wrap_object></PathWrap></objects></PathWrapSet>";
    text.replace(text.find("</GeometryPath>"), 0, wraps);
    // A second and third muscle of the two deprecated / rigid classes, same path.
    const size_t a = text.find("<Thelen2003Muscle"), b = text.find("</Thelen2003Muscle>") + 19;
    std::string muscle = text.substr(a, b - a);
    auto renamed = [&](const std::string& cls, const std::string& name) {
        std::string m = muscle;
        m.replace(1, std::string("Thelen2003Muscle").size(), cls);
        m.replace(m.find("name=\"m1\""), 9, "name=\"" + name + "\"");
        m.replace(m.rfind("Thelen2003Muscle"), std::string("Thelen2003Muscle").size(), cls);
        return m;
    };
    text.insert(b, "\n" + renamed("RigidTendonMuscle", "rigid") + "\n" + renamed("Delp1990Muscle_Deprecated", "delp"));

    const ModelSpec spec = readModelFile(write(text));
    const CoordinateSpec* q0 = spec.findCoordinate("q0");
    ASSERT_NE(q0, nullptr);
    EXPECT_FALSE(q0->clamped);
    EXPECT_TRUE(q0->locked);
    EXPECT_EQ(q0->defaultValue, 0.25);
    EXPECT_EQ(q0->rangeMin, -1.0);
    EXPECT_EQ(q0->rangeMax, 2.0);
    EXPECT_EQ(q0->motion, MotionType::Rotational);

    ASSERT_EQ(spec.muscles.size(), 3u);
    EXPECT_EQ(spec.muscles[0].model, "thelen2003");
    EXPECT_EQ(spec.muscles[1].name, "rigid");
    EXPECT_EQ(spec.muscles[1].model, "zajac");
    EXPECT_TRUE(spec.muscles[1].rigidTendon);
    EXPECT_EQ(spec.muscles[2].name, "delp");
    EXPECT_EQ(spec.muscles[2].model, "zajac");
    EXPECT_FALSE(spec.muscles[2].rigidTendon);

    // The sphere is kept with its frame, radius and quadrant (OpenSim also takes
    // "-Y"), the ellipsoid with its dimensions, the torus with its radii; each
    // muscle uses them.
    ASSERT_EQ(spec.wrapSurfaces.size(), 3u);
    EXPECT_EQ(spec.wrapSurfaces[0].name, "ball");
    EXPECT_EQ(spec.wrapSurfaces[0].kind, WrapSurfaceKind::Sphere);
    EXPECT_EQ(spec.wrapSurfaces[0].segment, "b");
    EXPECT_EQ(spec.wrapSurfaces[0].radius, 0.05);
    EXPECT_EQ(spec.wrapSurfaces[0].frame.translation[0], 0.1);
    EXPECT_EQ(spec.wrapSurfaces[0].quadrant, "-y");
    EXPECT_EQ(spec.wrapSurfaces[1].kind, WrapSurfaceKind::Ellipsoid);
    EXPECT_EQ(spec.wrapSurfaces[1].dimensions[2], 0.3);
    EXPECT_EQ(spec.wrapSurfaces[2].kind, WrapSurfaceKind::Torus);
    EXPECT_EQ(spec.wrapSurfaces[2].innerRadius, 0.01);
    EXPECT_EQ(spec.wrapSurfaces[2].outerRadius, 0.05);
    for (const auto& m : spec.muscles) {
        ASSERT_EQ(m.wraps.size(), 3u) << m.name;
        EXPECT_EQ(m.wraps[0].surface, "ball") << m.name;
        EXPECT_EQ(m.wraps[2].surface, "ring") << m.name;
    }
    // Another type is not applied: a warning names it with its muscles.
    std::string warnings;
    for (const auto& w : spec.importWarnings) warnings += w + "\n";
    for (const char* expected : {"WrapDoubleCylinderObst wrapping is not applied", "m1", "rigid", "delp"})
        EXPECT_NE(warnings.find(expected), std::string::npos) << expected << "\n" << warnings;
    for (const char* applied : {"WrapEllipsoid", "WrapTorus"})
        EXPECT_EQ(warnings.find(applied), std::string::npos) << applied << "\n" << warnings;
    // The two spline-curve muscles give no curves: said, with the defaults used.
    EXPECT_NE(warnings.find("Delp1990Muscle_Deprecated <active_force_length_curve> is not given; the muscle model's "
                            "default curve is used for: delp"),
              std::string::npos)
        << warnings;
    EXPECT_NE(warnings.find("RigidTendonMuscle <passive_force_length_curve> is not given"), std::string::npos) << warnings;
    // And it builds: a locked coordinate holds its default.
    const Model model(spec);
    EXPECT_EQ(model.defaultPose()[0], 0.25);
}

// A new OpenSim muscle class needs only a muscle-model plugin that declares it:
// the importer asks the registry which classes the loaded models reproduce.
class DeGrooteLikeFactory final : public MuscleModelFactory {
public:
    std::string description() const override { return "test model declaring a new OpenSim class"; }
    std::unique_ptr<MuscleModel> create(const MuscleSpec&, bool) const override { return nullptr; }
    std::vector<OpenSimMuscleClass> openSimClasses() const override {
        return {{"DeGrooteFregly2016Muscle",
                 false,
                 "ignore_tendon_compliance",
                 {{"", "passive_fiber_strain_at_one_norm_force", "fmax_muscle_strain"}},
                 {{"active_force_length_curve", "active_force_length"}}}};
    }
};

TEST_F(osim_model, ANewMuscleClassIsOneNewPlugin) {
    std::string text = model4("PinJoint", "q0");
    for (size_t at = text.find("Thelen2003Muscle"); at != std::string::npos; at = text.find("Thelen2003Muscle"))
        text.replace(at, std::string("Thelen2003Muscle").size(), "DeGrooteFregly2016Muscle");
    text.replace(text.find("<max_isometric_force>"), 0,
                 "<passive_fiber_strain_at_one_norm_force>0.7</passive_fiber_strain_at_one_norm_force>"
                 "<ignore_tendon_compliance>true</ignore_tendon_compliance>"
                 "<active_force_length_curve><Constant><value>0.5</value></Constant></active_force_length_curve>");
    // Before the plugin is there, the class is not imported (and said so).
    const ModelSpec before = readModelFile(write(text));
    EXPECT_TRUE(before.muscles.empty());
    ASSERT_FALSE(before.importWarnings.empty());
    EXPECT_NE(before.importWarnings[0].find("DeGrooteFregly2016Muscle 'm1'"), std::string::npos) << before.importWarnings[0];
    if (!PluginRegistry::instance().find(PluginKind::MuscleModel, "degroote_test"))
        addMuscleModel(PluginRegistry::instance(), "degroote_test", std::make_shared<DeGrooteLikeFactory>());
    const ModelSpec after = readModelFile(write(text));
    ASSERT_EQ(after.muscles.size(), 1u);
    const MuscleSpec& m = after.muscles[0];
    EXPECT_EQ(m.model, "degroote_test");
    EXPECT_TRUE(m.rigidTendon);
    EXPECT_EQ(m.parameter("fmax_muscle_strain", 0.0), 0.7);
    EXPECT_EQ(m.parameter("max_isometric_force", 0.0), 100.0);
    ASSERT_TRUE(m.curves.count("active_force_length"));
    EXPECT_EQ(m.curves.at("active_force_length").function.kind, FunctionKind::Constant);
    EXPECT_EQ(m.curves.at("active_force_length").function.value, 0.5);
}

// `sinew convert model.osim --out model.yaml`: the native file gives the same model.
double maxGeometryDifference(const Model& a, const Model& b) {
    GeometryWorkspace wa(a), wb(b);
    std::vector<double> armsA(a.coordinates().size()), armsB(b.coordinates().size());
    double worst = 0;
    for (int pose = 0; pose < 5; ++pose) {
        std::vector<double> q = a.defaultPose();
        for (size_t c = 0; c < q.size(); ++c) {
            const auto& mc = a.coordinates()[c];
            if (!mc.locked) q[c] = mc.rangeMin + (mc.rangeMax - mc.rangeMin) * (0.1 + 0.2 * pose) * (c % 2 ? 0.9 : 1.0);
        }
        wa.setPose(q);
        wb.setPose(q);
        for (int m = 0; m < a.numMuscles(); ++m) {
            worst = std::max(worst, std::fabs(wa.lengthAndMomentArms(m, armsA.data()) -
                                              wb.lengthAndMomentArms(m, armsB.data())));
            for (size_t c = 0; c < q.size(); ++c) worst = std::max(worst, std::fabs(armsA[c] - armsB[c]));
        }
    }
    return worst;
}

TEST_F(osim_model, ConvertedToYamlGivesTheSameModel) {
    const std::string transform = R"(<SpatialTransform>
<TransformAxis name="rotation1"><coordinates>q0</coordinates><axis>0 0 1</axis><PolynomialFunction name="function"><coefficients>0.1 2 0</coefficients></PolynomialFunction></TransformAxis>
<TransformAxis name="translation1"><coordinates>q0</coordinates><axis>1 0 0</axis><PiecewiseLinearFunction name="function"><x>-1 0 1</x><y>0.1 0 0.5</y></PiecewiseLinearFunction></TransformAxis>
<TransformAxis name="translation2"><coordinates>q0</coordinates><axis>0 1 0</axis><GCVSpline name="function"><half_order>3</half_order><error_variance>0</error_variance><x>-3 -2 -1 0 1 2 3</x><y>0 0.01 0.03 0.02 0 -0.01 0.01</y></GCVSpline></TransformAxis>
</SpatialTransform>
)";
    {
        // The GCVSpline is read as the interpolating natural spline of degree 5.
        const ModelSpec spec = readModelFile(write(model4("CustomJoint", "q0", "0.1 0.2 0.3", transform)));
        const FunctionSpec& f = spec.joints[0].transform[4].function;
        EXPECT_EQ(f.kind, FunctionKind::NaturalSpline);
        EXPECT_EQ(f.degree, 5);
        std::string smoothing = transform;
        smoothing.replace(smoothing.find("<error_variance>0<"), 18, "<error_variance>1e-4<");
        EXPECT_NE(errorOf(model4("CustomJoint", "q0", "0 0 0", smoothing)).find("non-zero error_variance"),
                  std::string::npos);
    }
    std::vector<std::string> files = {write(model4("CustomJoint", "q0", "0.1 0.2 0.3", transform))};
    std::string outputs;
    if (referenceDir("opensim-outputs", outputs))
        files.push_back(outputs + "/gait1018_lengths/walk_gait1018_subject01.osim");
    std::string models;
    if (referenceDir("osim-models", models)) files.push_back(models + "/arm26.osim");  // with wrap cylinders
    for (const auto& file : files) {
        SCOPED_TRACE(file);
        const ModelSpec spec = readModelFile(file);
        const std::string yaml = dir_ + "/converted.yaml";
        writeModelFile(spec, yaml);
        const Model a(spec), b(readModelFile(yaml));
        // Angles are saved in degrees: a radian value that no degree value maps to
        // exactly moves by 1 ulp (docs/model-format.md, "Round trip").
        EXPECT_LT(maxGeometryDifference(a, b), 1e-14);
    }
}

// arm26's wrap cylinders (OpenSim's WrapCylinder, with a quadrant on one) bend the
// triceps over the elbow. (OpenSim's cylinder path is not the shortest, so its
// moment arms are not -dL/dq: tests/engine/wrap_test.cpp checks them against
// their definition, tests/validation/opensim_rajagopal_wrap_test.cpp against
// OpenSim.)
TEST_F(osim_model, Arm26CylindersBendTheTriceps) {
    std::string dir;
    if (!referenceDir("osim-models", dir)) GTEST_SKIP() << "no reference data at " << dir;
    const ModelSpec spec = readModelFile(dir + "/arm26.osim");
    ASSERT_EQ(spec.wrapSurfaces.size(), 4u);  // TRI, TRIlongglen and the ellipsoids TRIlonghh, BIClonghh
    EXPECT_EQ(spec.findWrapSurface("TRIlongglen")->quadrant, "+x");
    ModelSpec straight = spec;
    for (auto& m : straight.muscles) m.wraps.clear();
    const Model wrapped(spec), unwrapped(straight);
    GeometryWorkspace a(wrapped), b(unwrapped);
    const int elbow = wrapped.coordinateIndex("r_elbow_flex");
    std::vector<double> q = wrapped.defaultPose();
    q[elbow] = 2.0;  // 115 degrees of flexion: the triceps lies over the elbow
    a.setPose(q);
    b.setPose(q);
    const int tri = wrapped.findMuscle("TRIlat");
    const double longer = a.length(tri) - b.length(tri);
    std::printf("arm26 TRIlat at 115 deg elbow flexion: wrapped %.6f m, straight %.6f m\n", a.length(tri),
                b.length(tri));
    EXPECT_GT(longer, 1e-3);
}

TEST_F(osim_model, FilesThatAreNotAModelAreRefusedWithFileAndLineNeverACrash) {
    const std::string good = model4("PinJoint", "q0");
    std::string deep = "<?xml version=\"1.0\"?>\n<OpenSimDocument Version=\"40000\">\n";
    for (int k = 0; k < 200000; ++k) deep += "<a>";
    for (int k = 0; k < 200000; ++k) deep += "</a>";
    deep += "\n</OpenSimDocument>\n";
    std::string dtd = good;
    dtd.insert(dtd.find("<OpenSimDocument"), "<!DOCTYPE OpenSimDocument [\n<!ENTITY m \"1\">\n]>\n");
    std::string entity = good;
    entity.replace(entity.find("<mass>1</mass>"), 14, "<mass>&m;</mass>");
    const std::string cases[][3] = {
        {"empty file", "", "model.osim:1: the file is empty: OpenSim model files are XML text"},
        // Was a null root element dereferenced (signal 11).
        {"declaration only", "<?xml version=\"1.0\"?>", "model.osim:1: not an OpenSim model: the file holds no element"},
        {"comment only", "<!-- nothing -->\n", "model.osim:1: not an OpenSim model: the file holds no element"},
        {"wrong top element", "<?xml version=\"1.0\"?>\n<Model name=\"m\"/>\n",
         "model.osim:2: not an OpenSim model: expected <OpenSimDocument> holding a <Model>, got <Model>"},
        {"document without a model", "<OpenSimDocument Version=\"40000\">\n<Other/>\n</OpenSimDocument>\n",
         "model.osim:1: not an OpenSim model: expected <OpenSimDocument> holding a <Model>, got <OpenSimDocument> without one"},
        {"DOCTYPE with entities", dtd, "model.osim:2: <!DOCTYPE>: a document type declaration with an internal subset"},
        {"undeclared entity", entity, "model.osim:6: entity '&m;': XML defines only"},
        {"binary file", std::string("PK\x03\x04\0\0", 6), "model.osim:1: the file holds the control byte 0x03"},
        {"UTF-16", std::string("\xfe\xff\0<\0O", 6), "model.osim:1: the file is UTF-16 or UTF-32 text"},
        {"nested 200 000 deep", deep, "model.osim:3: malformed XML: elements are nested more than 100 deep"},
    };
    for (const auto& c : cases) EXPECT_NE(errorOf(c[1]).find(c[2]), std::string::npos) << c[0] << ": got\n" << errorOf(c[1]);
    std::string plain = good;
    plain.insert(plain.find("<OpenSimDocument"), "<!DOCTYPE OpenSimDocument>\n");
    EXPECT_EQ(errorOf(plain), "");  // no internal subset: nothing is lost
}

TEST_F(osim_model, BytesThatAreNotUtf8AreReadAsWindows1252WithAWarning) {
    // OpenSim's own subject1_abdbonepin.osim has a Windows-1252 en dash (0x96)
    // in its <publications>: read, with a warning naming the line.
    std::string text = model4("PinJoint", "q0");
    text.insert(text.find("<Ground"), "<publications>Ann Biomed Eng 33:829\x96" "840</publications>\n");
    ASSERT_EQ(errorOf(text), "");
    const ModelSpec spec = readModelFile(write(text));
    ASSERT_FALSE(spec.importWarnings.empty());
    EXPECT_NE(spec.importWarnings.back().find("line 4: the byte 0x96 is not UTF-8: the file is read as Windows-1252"),
              std::string::npos)
        << spec.importWarnings.back();
}

TEST_F(osim_model, ABodyNamedGroundBesideTheGroundIsRefused) {
    std::string text = model4("PinJoint", "q0");
    text.replace(text.find("<Body name=\"b\">"), 15, "<Body name=\"ground\">");
    const std::string e = errorOf(text);
    EXPECT_NE(e.find("model.osim:6: Body 'ground': a Body named 'ground' beside the model's <Ground>"),
              std::string::npos)
        << e;
}

TEST_F(osim_model, NonFiniteNumbersAreRefusedWithTheirLine) {
    const std::string good = model4("PinJoint", "q0");
    const std::string cases[][3] = {
        {"<mass>1</mass>", "<mass>nan</mass>", "model.osim:6: Body 'b': <mass>: expected numbers, got 'nan'"},
        {"<inertia>0.1 0.1 0.1 0 0 0</inertia>", "<inertia>0.1 inf 0.1 0 0 0</inertia>",
         "model.osim:6: Body 'b': <inertia>: expected numbers, got 'inf'"},
        {"<translation>0.1 0.2 0.3</translation>", "<translation>0.1 1e999 0.3</translation>",
         "expected numbers, got '1e999'"},
        {"<range>-3 3</range>", "<range>-inf 3</range>", "expected numbers, got '-inf'"},
        {"<location>0.3 -0.2 0.1</location>", "<location>0.3 NaN 0.1</location>", "expected numbers, got 'NaN'"},
        {"<optimal_fiber_length>0.1<", "<optimal_fiber_length>inf<", "expected numbers, got 'inf'"},
    };
    for (const auto& c : cases) {
        std::string text = good;
        ASSERT_NE(text.find(c[0]), std::string::npos) << c[0];
        text.replace(text.find(c[0]), c[0].size(), c[1]);
        const std::string e = errorOf(text);
        EXPECT_NE(e.find(c[2]), std::string::npos) << c[1] << ": got\n" << e;
        EXPECT_NE(e.find("model.osim:" + std::to_string(lineOf(text, c[1]))), std::string::npos) << c[1] << ": got\n" << e;
    }
}

TEST_F(osim_model, AnUnphysicalInertiaIsAWarningAndRefusedOnlyForDynamics) {
    // A negative principal moment: no mass distribution has it, and no nearby
    // one does (an inertia that only breaks the triangle inequality is raised
    // with a warning instead: osim_accepted_test.cpp).
    std::string text = model4("PinJoint", "q0");
    text.replace(text.find("<inertia>0.1 0.1 0.1 0 0 0</inertia>"), 36, "<inertia>-0.05 0.1 0.1 0 0 0</inertia>");
    const ModelSpec spec = readModelFile(write(text));
    ASSERT_FALSE(spec.importWarnings.empty());
    EXPECT_NE(spec.importWarnings.back().find("line 6: Body 'b': inertia is not physical"), std::string::npos)
        << spec.importWarnings.back();
    const Model kinematic(spec);  // kinematic and static analyses build
    EXPECT_EQ(kinematic.coordinates().size(), 1u);
    ModelOptions dynamics;
    dynamics.dynamics = true;
    try {
        Model m(spec, dynamics);
        ADD_FAILURE() << "built for dynamics";
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("model.osim:6: segment 'b': inertia is not physical"), std::string::npos)
            << e.what();
    }
}

// Every model of ../shared/reference/osim-models (and the two OpenSim output
// models) imports and builds, and its Jacobian moment arms agree with central
// differences of its lengths. Models Sinew's builder refuses are named with the reason.
TEST_F(osim_model, ReferenceModelsBuildWithExactMomentArms) {
    std::string dir, outputs;
    if (!referenceDir("osim-models", dir) || !referenceDir("opensim-outputs", outputs))
        GTEST_SKIP() << "no reference data at " << dir;
    const std::vector<std::string> files = {
        dir + "/Rajagopal2016.osim",          dir + "/arm26.osim",
        dir + "/gait10dof18musc.osim",        dir + "/gait2354_simbody.osim",
        dir + "/gait2392_millard2012muscle.osim", dir + "/gait2392_thelen2003muscle.osim",
        dir + "/leg39.osim",                  dir + "/leg6dof9musc.osim",
        dir + "/bouncing_block.osim",
        outputs + "/bothlegs_plotter/BothLegs.osim", outputs + "/gait1018_lengths/walk_gait1018_subject01.osim"};
    // Models without muscles: imported and built, no moment arms to check.
    const std::vector<std::string> withoutMuscles = {dir + "/bouncing_block.osim"};
    // Every .osim of the folder is in the list (a new reference model must be added here).
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        if (entry.path().extension() == ".osim") {
            EXPECT_NE(std::find(files.begin(), files.end(), dir + "/" + entry.path().filename().string()), files.end())
                << entry.path() << " is not checked";
        }
    }
    int built = 0;
    for (const auto& file : files) {
        SCOPED_TRACE(file);
        const ModelSpec spec = readModelFile(file);  // every file imports
        const bool muscled =
            std::find(withoutMuscles.begin(), withoutMuscles.end(), file) == withoutMuscles.end();
        EXPECT_EQ(spec.muscles.size() > 0, muscled);
        std::unique_ptr<Model> model;
        try {
            model = std::make_unique<Model>(spec);
        } catch (const ModelError& e) {
            ADD_FAILURE() << "not built: " << e.what();
            continue;
        }
        ++built;
        if (!muscled) continue;
        // Without the cylinders, whose OpenSim path is not the shortest (its
        // moment arms are not -dL/dq; see Arm26CylindersBendTheTriceps).
        ModelSpec noCylinders = spec;
        for (MuscleSpec& m : noCylinders.muscles)
            m.wraps.erase(std::remove_if(m.wraps.begin(), m.wraps.end(),
                                         [&](const PathWrapSpec& w) {
                                             const WrapSurfaceSpec* s = spec.findWrapSurface(w.surface);
                                             return s && s->kind == WrapSurfaceKind::Cylinder;
                                         }),
                          m.wraps.end());
        const Model checked(noCylinders);
        const MomentArmCheck c = checkMomentArms(checked, 8, 7);
        std::printf("%s: %d muscles, %d coordinates, moment arms vs central differences: max error %.2g m over %ld "
                    "comparisons\n",
                    file.substr(file.find_last_of('/') + 1).c_str(), model->numMuscles(),
                    static_cast<int>(model->coordinates().size()), c.maxError, c.comparisons);
        EXPECT_LT(c.maxError, 1e-7) << c.worst;
        EXPECT_GT(c.nonZeroSpanned, 0);
    }
    EXPECT_EQ(built, static_cast<int>(files.size()));
}

}  // namespace
}  // namespace sinew::test

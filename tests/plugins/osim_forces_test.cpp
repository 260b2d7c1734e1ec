// The .osim importer's contact geometry and force elements (plugins/osim/
// osim_forces.cpp) and their native-format round trip (plugins/yaml):
// - length_units written as OpenSim's Units accepts it ("m", "meters", ...);
// - a fixture with every kind: geometry on an offset frame, a bushing on a
//   frame it owns, a CoordinateLimitForce in OpenSim's degrees, read in SI;
// - the same elements survive yaml write -> read unchanged;
// - OpenSim's bouncing_block.osim (../shared/reference) imports with every
//   force and both point-on-line constraints and simulates: its energy never
//   grows (every element is conservative or dissipative), the heel stays on
//   the plane and the block on its leg.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "model/model_impl.h"
#include "plugin/registry.h"
#include "simulation/simulation.h"
#include "spec/model_error.h"
#include "support/command.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

constexpr double kDeg = M_PI / 180.0;

class osim_forces : public ::testing::Test {
protected:
    void SetUp() override { loadBuildPlugins(); }
    std::string write(const std::string& text, const std::string& name = "model.osim") {
        if (dir_.empty()) dir_ = tempDir();
        const std::string path = dir_ + "/" + name;
        std::ofstream(path) << text;
        return path;
    }
    std::string dir_;
};

// A block on a FreeJoint (y = 1), a link pinned to it, ground contact and
// every force element kind.
std::string fixture(const std::string& lengthUnits) {
    return R"(<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
<Model name="m">
<length_units>)" + lengthUnits + R"(</length_units>
<Ground name="ground"/>
<BodySet name="bodyset"><objects>
<Body name="block"><mass>2</mass><mass_center>0 0 0</mass_center><inertia>0.1 0.1 0.1 0 0 0</inertia>
<components><PhysicalOffsetFrame name="corner"><socket_parent>..</socket_parent><translation>0.1 -0.1 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame></components>
</Body>
<Body name="link"><mass>1</mass><mass_center>0 -0.2 0</mass_center><inertia>0.01 0.01 0.01 0 0 0</inertia></Body>
</objects></BodySet>
<JointSet name="jointset"><objects>
<FreeJoint name="free">
<socket_parent_frame>/ground</socket_parent_frame><socket_child_frame>/bodyset/block</socket_child_frame>
<coordinates>
<Coordinate name="rx"><range>-2 2</range></Coordinate><Coordinate name="ry"><range>-2 2</range></Coordinate>
<Coordinate name="rz"><range>-2 2</range></Coordinate><Coordinate name="tx"><range>-5 5</range></Coordinate>
<Coordinate name="ty"><default_value>1</default_value><range>-5 5</range></Coordinate><Coordinate name="tz"><range>-5 5</range></Coordinate>
</coordinates>
</FreeJoint>
<PinJoint name="pin">
<socket_parent_frame>/bodyset/block</socket_parent_frame><socket_child_frame>/bodyset/link</socket_child_frame>
<coordinates><Coordinate name="knee"><range>-2 2</range></Coordinate></coordinates>
</PinJoint>
</objects></JointSet>
<ConstraintSet name="constraintset"><objects>
<PointOnLineConstraint name="on_axis"><isEnforced>true</isEnforced><socket_line_body>/ground</socket_line_body>
<socket_follower_body>/bodyset/block/corner</socket_follower_body><line_direction_vec>0 2 0</line_direction_vec>
<point_on_line>0.1 0 0</point_on_line><point_on_follower>0 0.1 0</point_on_follower></PointOnLineConstraint>
</objects></ConstraintSet>
<ForceSet name="forceset"><objects>
<HuntCrossleyForce name="contact">
<HuntCrossleyForce::ContactParametersSet name="contact_parameters"><objects>
<HuntCrossleyForce::ContactParameters><geometry>floor ball</geometry><stiffness>1e7</stiffness><dissipation>0.5</dissipation>
<static_friction>0.9</static_friction><dynamic_friction>0.8</dynamic_friction><viscous_friction>0.6</viscous_friction></HuntCrossleyForce::ContactParameters>
</objects></HuntCrossleyForce::ContactParametersSet>
<transition_velocity>0.1</transition_velocity>
</HuntCrossleyForce>
<SmoothSphereHalfSpaceForce name="smooth">
<socket_sphere>/contactgeometryset/ball</socket_sphere><socket_half_space>/contactgeometryset/floor</socket_half_space>
<stiffness>1e6</stiffness><dissipation>2</dissipation><hertz_smoothing>250</hertz_smoothing>
</SmoothSphereHalfSpaceForce>
<PointToPointSpring name="spring">
<socket_body1>/bodyset/block</socket_body1><socket_body2>/bodyset/link</socket_body2>
<point1>0 0 0</point1><point2>0 -0.3 0</point2><stiffness>2000</stiffness><rest_length>0.25</rest_length>
</PointToPointSpring>
<CoordinateLimitForce name="knee_limit">
<coordinate>knee</coordinate><upper_stiffness>20</upper_stiffness><upper_limit>10</upper_limit>
<lower_stiffness>30</lower_stiffness><lower_limit>-140</lower_limit><damping>1</damping><transition>5</transition>
</CoordinateLimitForce>
<BushingForce name="bushing">
<socket_frame1>/bodyset/block</socket_frame1><socket_frame2>link_offset</socket_frame2>
<frames><PhysicalOffsetFrame name="link_offset"><socket_parent>/bodyset/link</socket_parent><translation>0 0.5 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame></frames>
<rotational_stiffness>10 11 12</rotational_stiffness><translational_stiffness>1 2 3</translational_stiffness>
<rotational_damping>0.1 0.2 0.3</rotational_damping><translational_damping>4 5 6</translational_damping>
</BushingForce>
<ExpressionBasedCoordinateForce name="expr"><coordinate>knee</coordinate><expression>-10*q</expression></ExpressionBasedCoordinateForce>
</objects></ForceSet>
<ContactGeometrySet name="contactgeometryset"><objects>
<ContactHalfSpace name="floor"><socket_frame>/ground</socket_frame><location>0 0 0</location><orientation>0 0 -1.5707963267948966</orientation></ContactHalfSpace>
<ContactSphere name="ball"><socket_frame>/bodyset/block/corner</socket_frame><location>0 -0.05 0</location><orientation>0 0 0</orientation><radius>0.05</radius></ContactSphere>
</objects></ContactGeometrySet>
</Model>
</OpenSimDocument>
)";
}

TEST_F(osim_forces, LengthUnitsAsOpenSimAcceptsThem) {
    for (const char* units : {"m", "M", "meters", "METERS"})
        EXPECT_NO_THROW(readModelFile(write(fixture(units)))) << units;
    const std::string error = modelErrorOf(write(fixture("mm")));
    EXPECT_NE(error.find(":4:"), std::string::npos) << error;  // the file's line of <length_units>
    EXPECT_NE(error.find("length_units must be meters, got 'mm'"), std::string::npos) << error;
}

TEST_F(osim_forces, EveryKindIsReadInSI) {
    const ModelSpec spec = readModelFile(write(fixture("meters")));
    ASSERT_EQ(spec.contactGeometry.size(), 2u);
    const ContactGeometrySpec& ball = spec.contactGeometry[1];
    EXPECT_EQ(ball.segment, "block");
    EXPECT_EQ(ball.kind, ContactGeometryKind::Sphere);
    // The corner frame's offset composed with the sphere's location.
    EXPECT_NEAR(ball.frame.translation[0], 0.1, 1e-15);
    EXPECT_NEAR(ball.frame.translation[1], -0.15, 1e-15);
    EXPECT_DOUBLE_EQ(ball.radius, 0.05);
    EXPECT_NEAR(spec.contactGeometry[0].frame.orientation[2], -M_PI / 2, 1e-15);
    ASSERT_EQ(spec.forceElements.size(), 5u);
    const ForceElementSpec& hc = spec.forceElements[0];
    ASSERT_EQ(hc.contactParameters.size(), 1u);
    EXPECT_EQ(hc.contactParameters[0].geometry, (std::vector<std::string>{"floor", "ball"}));
    EXPECT_DOUBLE_EQ(hc.contactParameters[0].stiffness, 1e7);
    EXPECT_DOUBLE_EQ(hc.contactParameters[0].dynamicFriction, 0.8);
    EXPECT_DOUBLE_EQ(hc.transitionVelocity, 0.1);
    const ForceElementSpec& smooth = spec.forceElements[1];
    EXPECT_EQ(smooth.sphere, "ball");
    EXPECT_EQ(smooth.halfSpace, "floor");
    EXPECT_DOUBLE_EQ(smooth.hertzSmoothing, 250);
    EXPECT_DOUBLE_EQ(smooth.transitionVelocity, 0.01);  // OpenSim's default
    const ForceElementSpec& spring = spec.forceElements[2];
    EXPECT_EQ(spring.segment2, "link");
    EXPECT_DOUBLE_EQ(spring.frame2.translation[1], -0.3);
    const ForceElementSpec& limit = spec.forceElements[3];
    EXPECT_NEAR(limit.upperStiffness, 20 / kDeg, 1e-9);
    EXPECT_NEAR(limit.upperLimit, 10 * kDeg, 1e-15);
    EXPECT_NEAR(limit.lowerLimit, -140 * kDeg, 1e-15);
    EXPECT_NEAR(limit.damping, 1 / kDeg, 1e-12);
    EXPECT_NEAR(limit.transition, 5 * kDeg, 1e-15);
    const ForceElementSpec& bushing = spec.forceElements[4];
    EXPECT_EQ(bushing.segment2, "link");
    EXPECT_DOUBLE_EQ(bushing.frame2.translation[1], 0.5);
    EXPECT_EQ(bushing.rotationalStiffness, (Vec3d{10, 11, 12}));
    EXPECT_EQ(bushing.translationalDamping, (Vec3d{4, 5, 6}));
    ASSERT_EQ(spec.pointOnLineConstraints.size(), 1u);
    const PointOnLineConstraintSpec& axis = spec.pointOnLineConstraints[0];
    EXPECT_EQ(axis.followerSegment, "block");
    EXPECT_EQ(axis.pointOnFollower, (Vec3d{0.1, 0.0, 0}));  // the corner frame's offset added
    EXPECT_EQ(axis.lineDirection, (Vec3d{0, 2, 0}));
    // The element Sinew has no counterpart for is named in the warning.
    bool listed = false;
    for (const auto& w : spec.importWarnings) listed |= w.find("ExpressionBasedCoordinateForce") != std::string::npos;
    EXPECT_TRUE(listed);
}

void expectSameElements(const ModelSpec& a, const ModelSpec& b) {
    ASSERT_EQ(a.pointOnLineConstraints.size(), b.pointOnLineConstraints.size());
    for (size_t i = 0; i < a.pointOnLineConstraints.size(); ++i) {
        const auto &x = a.pointOnLineConstraints[i], &y = b.pointOnLineConstraints[i];
        EXPECT_EQ(x.name, y.name);
        EXPECT_EQ(x.lineSegment, y.lineSegment);
        EXPECT_EQ(x.followerSegment, y.followerSegment);
        EXPECT_EQ(x.lineDirection, y.lineDirection);
        EXPECT_EQ(x.pointOnLine, y.pointOnLine);
        EXPECT_EQ(x.pointOnFollower, y.pointOnFollower);
    }
    ASSERT_EQ(a.contactGeometry.size(), b.contactGeometry.size());
    for (size_t i = 0; i < a.contactGeometry.size(); ++i) {
        const auto &x = a.contactGeometry[i], &y = b.contactGeometry[i];
        EXPECT_EQ(x.name, y.name);
        EXPECT_EQ(x.segment, y.segment);
        EXPECT_EQ(x.kind, y.kind);
        EXPECT_EQ(x.radius, y.radius);
        EXPECT_EQ(x.frame.translation, y.frame.translation);
        EXPECT_EQ(x.frame.orientation, y.frame.orientation);
    }
    ASSERT_EQ(a.forceElements.size(), b.forceElements.size());
    for (size_t i = 0; i < a.forceElements.size(); ++i) {
        const auto &x = a.forceElements[i], &y = b.forceElements[i];
        EXPECT_EQ(x.name, y.name);
        EXPECT_EQ(x.kind, y.kind);
        EXPECT_EQ(x.transitionVelocity, y.transitionVelocity) << x.name;
        ASSERT_EQ(x.contactParameters.size(), y.contactParameters.size());
        for (size_t k = 0; k < x.contactParameters.size(); ++k) {
            EXPECT_EQ(x.contactParameters[k].geometry, y.contactParameters[k].geometry);
            EXPECT_EQ(x.contactParameters[k].stiffness, y.contactParameters[k].stiffness);
            EXPECT_EQ(x.contactParameters[k].viscousFriction, y.contactParameters[k].viscousFriction);
        }
        EXPECT_EQ(x.sphere, y.sphere);
        EXPECT_EQ(x.material.dissipation, y.material.dissipation);
        EXPECT_EQ(x.hertzSmoothing, y.hertzSmoothing);
        EXPECT_EQ(x.segment1, y.segment1);
        EXPECT_EQ(x.segment2, y.segment2);
        EXPECT_EQ(x.frame1.translation, y.frame1.translation);
        EXPECT_EQ(x.frame2.translation, y.frame2.translation);
        EXPECT_EQ(x.rotationalStiffness, y.rotationalStiffness) << x.name;
        EXPECT_EQ(x.rotationalDamping, y.rotationalDamping) << x.name;
        EXPECT_EQ(x.translationalStiffness, y.translationalStiffness);
        EXPECT_EQ(x.stiffness, y.stiffness);
        EXPECT_EQ(x.restLength, y.restLength);
        EXPECT_EQ(x.coordinate, y.coordinate);
        EXPECT_EQ(x.upperStiffness, y.upperStiffness) << x.name;
        EXPECT_EQ(x.lowerLimit, y.lowerLimit) << x.name;
        EXPECT_EQ(x.damping, y.damping) << x.name;
        EXPECT_EQ(x.transition, y.transition) << x.name;
    }
}

TEST_F(osim_forces, NativeFormatRoundTripKeepsEveryElement) {
    const ModelSpec spec = readModelFile(write(fixture("m")));
    const std::string yaml = dir_ + "/model.yaml";
    writeModelFile(spec, yaml);
    const ModelSpec back = readModelFile(yaml);
    expectSameElements(spec, back);
    // And a second write is the same text.
    const std::string again = dir_ + "/again.yaml";
    writeModelFile(back, again);
    std::ifstream a(yaml), b(again);
    const std::string ta((std::istreambuf_iterator<char>(a)), {}), tb((std::istreambuf_iterator<char>(b)), {});
    EXPECT_EQ(ta, tb);
}

TEST_F(osim_forces, BouncingBlockImportsAndStandsOnThePlane) {
    std::string dir;
    if (!referenceDir("osim-models", dir)) GTEST_SKIP() << "no reference data at " << dir;
    const ModelSpec spec = readModelFile(dir + "/bouncing_block.osim");
    EXPECT_EQ(spec.contactGeometry.size(), 2u);
    ASSERT_EQ(spec.forceElements.size(), 4u);  // contact, spring, knee limit, hip bushing
    EXPECT_EQ(spec.pointOnLineConstraints.size(), 2u);  // block and foot kept on the vertical axis
    for (const auto& w : spec.importWarnings) {
        EXPECT_EQ(w.find("ForceSet"), std::string::npos) << w;
        EXPECT_EQ(w.find("ConstraintSet"), std::string::npos) << w;
    }
    SimulationOptions o;
    o.duration = 3.0;
    o.accuracy = 1e-6;
    o.reportInterval = 0.01;
    const SimulationResult r = simulate(spec, o);
    ASSERT_TRUE(r.completed) << r.failure;

    ModelOptions mo;
    mo.dynamics = true;
    const Model model(spec, mo);
    const Model::Impl& m = model.impl();
    const auto& heel = *spec.findContactGeometry("heel");
    double e0 = 0, eMax = -1e300, eEnd = 0, lowest = 1e9;
    SimTK::State s = m.defaultState;
    for (size_t row = 0; row < r.states.numRows(); ++row) {
        std::vector<double> q;
        for (size_t c = 0; c < model.coordinates().size(); ++c) {
            q.push_back(r.states.number(row, r.states.findColumn(model.coordinates()[c].name)));
            s.updU()[m.uIndex[c]] = r.states.number(row, r.states.findColumn(model.coordinates()[c].name + "_u"));
        }
        m.setCoordinateValues(s, q);
        m.system.realize(s, SimTK::Stage::Dynamics);
        const double e = m.system.calcEnergy(s);
        if (row == 0) e0 = e;
        eMax = std::max(eMax, e);
        eEnd = e;
        const SimTK::Vec3 centre =
            m.matter.getMobilizedBody(m.placement(heel.segment)).findStationLocationInGround(s, toVec3(heel.frame.translation));
        if (row > 0) lowest = std::min(lowest, centre[1] - heel.radius);
    }
    // Energy never grows beyond the integration error (Hunt-Crossley's
    // potential is exact; the block's kinetic energy goes into dissipation).
    EXPECT_LT(eMax - e0, 1e-3 * std::abs(e0) + 0.1) << "initial " << e0 << " J, largest " << eMax << " J";
    // It stands on the plane: the heel sinks less than 1 cm into it, the block
    // (OpenSim's example bounces on its spring and bushing leg, lightly damped)
    // stays on its leg, well above the floor, and the motion loses energy.
    EXPECT_GT(lowest, -0.01) << "deepest heel penetration " << -lowest << " m";
    double blockLowest = 1e9;
    for (size_t row = 0; row < r.states.numRows(); ++row)
        blockLowest = std::min(blockLowest, r.states.number(row, r.states.findColumn("yTranslation")));
    EXPECT_GT(blockLowest, 0.3) << "lowest block height";
    EXPECT_LT(eEnd, e0 - 1.0) << "energy at the start " << e0 << " J, at the end " << eEnd << " J";
    RecordProperty("energy_lost_J", std::to_string(e0 - eEnd));
    RecordProperty("energy_growth_J", std::to_string(eMax - e0));
    RecordProperty("deepest_penetration_m", std::to_string(-lowest));
}

}  // namespace
}  // namespace sinew::test

namespace sinew::test {
namespace {

TEST_F(osim_forces, OsimWriterWritesThemBack) {
    const ModelSpec spec = readModelFile(write(fixture("m")));
    const std::string out = dir_ + "/written.osim";
    writeModelFile(spec, out);
    const ModelSpec back = readModelFile(out);
    ASSERT_EQ(back.contactGeometry.size(), spec.contactGeometry.size());
    ASSERT_EQ(back.forceElements.size(), spec.forceElements.size());
    ASSERT_EQ(back.pointOnLineConstraints.size(), 1u);
    EXPECT_EQ(back.pointOnLineConstraints[0].pointOnFollower, spec.pointOnLineConstraints[0].pointOnFollower);
    const auto near = [](double a, double b) { return std::abs(a - b) <= 1e-12 * (1 + std::abs(a)); };
    for (size_t i = 0; i < spec.contactGeometry.size(); ++i)
        for (int k = 0; k < 3; ++k) {
            EXPECT_TRUE(near(back.contactGeometry[i].frame.translation[k], spec.contactGeometry[i].frame.translation[k]));
            EXPECT_TRUE(near(back.contactGeometry[i].frame.orientation[k], spec.contactGeometry[i].frame.orientation[k]));
        }
    for (size_t i = 0; i < spec.forceElements.size(); ++i) {
        const auto &a = spec.forceElements[i], &b = back.forceElements[i];
        EXPECT_EQ(a.kind, b.kind);
        EXPECT_EQ(a.segment1, b.segment1);
        EXPECT_EQ(a.segment2, b.segment2);
        EXPECT_TRUE(near(a.frame2.translation[1], b.frame2.translation[1])) << a.name;
        EXPECT_TRUE(near(a.upperStiffness, b.upperStiffness)) << a.name;
        EXPECT_TRUE(near(a.lowerLimit, b.lowerLimit)) << a.name;
        EXPECT_TRUE(near(a.damping, b.damping)) << a.name;
        EXPECT_TRUE(near(a.transition, b.transition)) << a.name;
        EXPECT_TRUE(near(a.transitionVelocity, b.transitionVelocity)) << a.name;
        EXPECT_EQ(a.rotationalStiffness, b.rotationalStiffness);
        ASSERT_EQ(a.contactParameters.size(), b.contactParameters.size());
        for (size_t k = 0; k < a.contactParameters.size(); ++k)
            EXPECT_EQ(a.contactParameters[k].geometry, b.contactParameters[k].geometry);
    }
}

}  // namespace
}  // namespace sinew::test

namespace sinew::test {
namespace {

// The native format's errors name file, line and element (one problem a line is shown).
TEST_F(osim_forces, NativeFormatErrorsNameLineAndElement) {
    const std::string text = R"(sinew_model: 1
name: ball
segments:
  - {name: ball, mass: 1, mass_center: [0, 0, 0], inertia: [0.001, 0.001, 0.001, 0, 0, 0]}
joints:
  - {name: slider, parent: ground, child: ball, coordinates: []}
contact_geometry:
  - {name: floor, type: half_space, segment: ground, orientation: [0, 0, -90]}
  - {name: sphere, type: sphere, segment: shin, radius: 0.05}
  - {name: pebble, type: sphere, segment: ball, radius: -0.05}
force_elements:
  - name: contact
    type: hunt_crossley
    contact_parameters:
      - {geometry: [floor, sphere, nowhere], stiffness: 1, dissipation: 0.5}
      - {geometry: [floor, pebble], stiffness: -1, dissipation: 0.5}
  - {name: limit, type: coordinate_limit, coordinate: knee, upper_stiffness: 1, upper_limit: 0,
     lower_stiffness: 1, lower_limit: 0, damping: 0, transition: 5}
  - {name: odd, type: magnet}
)";
    const std::string error = modelErrorOf(write(text, "ball.yaml"));
    for (const char* expected :
         {"ball.yaml:9: contact geometry 'sphere': segment: unknown segment 'shin'",
          "ball.yaml:10: contact geometry 'pebble': radius must be > 0, got -0.05",
          "ball.yaml:15: force element 'contact': geometry: unknown contact geometry 'nowhere'",
          "ball.yaml:16: force element 'contact': stiffness must be >= 0, got -1",
          "ball.yaml:17: force element 'limit': unknown coordinate 'knee'",
          "ball.yaml:19: force element 'odd': type: got 'magnet'"})
        EXPECT_NE(error.find(expected), std::string::npos) << expected << "\nin:\n" << error;
}

}  // namespace
}  // namespace sinew::test

// What OpenSim itself accepts in a file, Sinew accepts too, with a warning
// naming file and line (docs/osim.md, "Accepted with a warning"): a group name
// given twice, an empty numeric property, an inertia that breaks the triangle
// inequality, a conditional or moving path point on a coupled coordinate.
// Each on a small fixture written here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "model/model.h"
#include "math/scalar_function.h"
#include "path/geometry_workspace.h"
#include "simulation/simulation.h"
#include "plugin/registry.h"
#include "spec/model_error.h"
#include "support/command.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

class osim_accepted : public ::testing::Test {
protected:
    void SetUp() override { loadBuildPlugins(); }

    std::string write(const std::string& text) {
        if (dir_.empty()) dir_ = tempDir();
        const std::string path = dir_ + "/model.osim";
        std::ofstream(path) << text;
        return path;
    }
    // Reads `text`, its warnings into warnings_.
    ModelSpec read(const std::string& text) {
        warnings_.clear();
        ImportOptions options;
        options.diagnostics = DiagnosticPolicy::collecting(warnings_);
        return readModelFile(write(text), options);
    }
    // The warning whose text holds `needle`, or "" (a failure listing them all).
    std::string warningWith(const std::string& needle) {
        for (const Diagnostic& d : warnings_)
            if (d.str().find(needle) != std::string::npos) return d.str();
        std::string all;
        for (const Diagnostic& d : warnings_) all += "\n  " + d.str();
        ADD_FAILURE() << "no warning with '" << needle << "'; got:" << all;
        return "";
    }

    std::string dir_;
    std::vector<Diagnostic> warnings_;
};

int lineOf(const std::string& text, const std::string& needle, size_t from = 0) {
    const size_t at = text.find(needle, from);
    EXPECT_NE(at, std::string::npos) << needle;
    int line = 1;
    for (size_t i = 0; i < at && i < text.size(); ++i) line += text[i] == '\n';
    return line;
}

// One body b on a pin about z (q0), a second body c on a pin about z on b whose
// coordinate qd is coupled to q0 by `coupling` (a function element), and the
// given muscles in the ForceSet.
std::string coupledModel(const std::string& coupling, const std::string& forces, const std::string& bInertia = "0.1 0.1 0.1 0 0 0",
                         const std::string& bMass = "1") {
    return R"(<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
<Model name="m">
<Ground name="ground"/>
<BodySet name="bodyset"><objects>
<Body name="b"><mass>)" + bMass + R"(</mass><mass_center>0.1 0 0</mass_center><inertia>)" + bInertia + R"(</inertia></Body>
<Body name="c"><mass>1</mass><mass_center>0.1 0 0</mass_center><inertia>0.01 0.01 0.01 0 0 0</inertia></Body>
</objects></BodySet>
<JointSet name="jointset"><objects>
<PinJoint name="j">
<socket_parent_frame>ground_offset</socket_parent_frame><socket_child_frame>b_offset</socket_child_frame>
<coordinates><Coordinate name="q0"><default_value>0.3</default_value><range>-1.5 1.5</range></Coordinate></coordinates>
<frames>
<PhysicalOffsetFrame name="ground_offset"><socket_parent>/ground</socket_parent><translation>0 0 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame>
<PhysicalOffsetFrame name="b_offset"><socket_parent>/bodyset/b</socket_parent><translation>0 0 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame>
</frames>
</PinJoint>
<PinJoint name="jc">
<socket_parent_frame>b_offset2</socket_parent_frame><socket_child_frame>c_offset</socket_child_frame>
<coordinates><Coordinate name="qd"><default_value>0</default_value><range>-0.4 0.9</range></Coordinate></coordinates>
<frames>
<PhysicalOffsetFrame name="b_offset2"><socket_parent>/bodyset/b</socket_parent><translation>0.3 0 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame>
<PhysicalOffsetFrame name="c_offset"><socket_parent>/bodyset/c</socket_parent><translation>0 0 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame>
</frames>
</PinJoint>
</objects></JointSet>
<ConstraintSet name="constraintset"><objects>
<CoordinateCouplerConstraint name="couple">
<coupled_coordinates_function>)" + coupling + R"(</coupled_coordinates_function>
<independent_coordinate_names>q0</independent_coordinate_names>
<dependent_coordinate_name>qd</dependent_coordinate_name>
</CoordinateCouplerConstraint>
</objects></ConstraintSet>
<ForceSet name="forceset"><objects>
)" + forces + R"(
</objects><groups/></ForceSet>
</Model>
</OpenSimDocument>
)";
}

std::string muscle(const std::string& cls, const std::string& name, const std::string& points, const std::string& extra = "") {
    return "<" + cls + " name=\"" + name + "\">\n<GeometryPath name=\"geometrypath\"><PathPointSet><objects>\n" + points +
           "\n</objects></PathPointSet></GeometryPath>\n"
           "<max_isometric_force>100</max_isometric_force><optimal_fiber_length>0.1</optimal_fiber_length>\n"
           "<tendon_slack_length>0.2</tendon_slack_length><pennation_angle_at_optimal>0</pennation_angle_at_optimal>\n" +
           extra + "</" + cls + ">";
}

const char* kTwoPoints =
    R"(<PathPoint name="p1"><socket_parent_frame>/ground</socket_parent_frame><location>-0.2 0.1 0</location></PathPoint>
<PathPoint name="p2"><socket_parent_frame>/bodyset/c</socket_parent_frame><location>0.2 0.05 0</location></PathPoint>)";

const char* kLinearCoupling = "<LinearFunction><coefficients>0.5 0.1</coefficients></LinearFunction>";

// --- a group name given twice ----------------------------------------------------------

// OpenSim's Set keeps both ObjectGroups, but every look-up by name
// (Set::getGroup -> ArrayPtrs::getIndex) finds the first: the first is the group.
TEST_F(osim_accepted, AGroupNameGivenTwiceKeepsTheFirstWithAWarning) {
    std::string text = coupledModel(kLinearCoupling, muscle("Thelen2003Muscle", "m1", kTwoPoints) + "\n" +
                                                         muscle("Thelen2003Muscle", "m2", kTwoPoints));
    text.replace(text.find("<groups/>"), 9,
                 "<groups>\n<ObjectGroup name=\"g\"><members> m1</members></ObjectGroup>\n"
                 "<ObjectGroup name=\"g\"><members> m1 m2</members></ObjectGroup>\n</groups>");
    const ModelSpec spec = read(text);
    ASSERT_EQ(spec.groups.size(), 1u);
    EXPECT_EQ(spec.groups[0].muscles, std::vector<std::string>{"m1"});
    const int first = lineOf(text, "<ObjectGroup name=\"g\">"), second = lineOf(text, "<ObjectGroup name=\"g\"><members> m1 m2");
    const std::string w = warningWith("duplicate name");
    EXPECT_NE(w.find("model.osim:" + std::to_string(second) + ": group 'g': duplicate name (first defined at line " +
                     std::to_string(first) + ")"),
              std::string::npos)
        << w;
    const Model model(spec);
    EXPECT_EQ(model.selectMuscles("group:g"), std::vector<int>{0});
}

// --- empty numeric properties ----------------------------------------------------------

// OpenSim's Property::readFromXMLElement keeps a property's default when the
// element holds fewer values than it needs: an empty element is as if absent.
TEST_F(osim_accepted, AnEmptyNumericPropertyIsItsDefaultWithAWarning) {
    const std::string curves =
        "<FiberForceLengthCurve name=\"f\"><strain_at_zero_force>0</strain_at_zero_force><strain_at_one_norm_force>0.7"
        "</strain_at_one_norm_force><stiffness_at_low_force></stiffness_at_low_force><stiffness_at_one_norm_force>"
        "</stiffness_at_one_norm_force><curviness></curviness></FiberForceLengthCurve>\n"
        "<TendonForceLengthCurve name=\"t\"><strain_at_one_norm_force>0.049</strain_at_one_norm_force>"
        "<stiffness_at_one_norm_force></stiffness_at_one_norm_force><norm_force_at_toe_end>  </norm_force_at_toe_end>"
        "<curviness></curviness></TendonForceLengthCurve>\n<max_contraction_velocity></max_contraction_velocity>\n";
    const std::string withEmpty = coupledModel(kLinearCoupling, muscle("Millard2012EquilibriumMuscle", "m1", kTwoPoints, curves));
    // The same file without the empty elements: what OpenSim reads the empty ones as.
    std::string without = withEmpty;
    for (const char* tag : {"stiffness_at_low_force", "stiffness_at_one_norm_force", "curviness", "max_contraction_velocity"})
        for (size_t at; (at = without.find(std::string("<") + tag + "></" + tag + ">")) != std::string::npos;)
            without.erase(at, 2 * std::string(tag).size() + 5);
    const std::string toe = "<norm_force_at_toe_end>  </norm_force_at_toe_end>";
    without.erase(without.find(toe), toe.size());
    const ModelSpec a = read(withEmpty);
    warningWith("model.osim:" + std::to_string(lineOf(withEmpty, "<curviness></curviness>")) +
                ": muscle 'm1': <curviness> is empty; its default is used, as OpenSim does");
    warningWith("<norm_force_at_toe_end> is empty");
    warningWith("<max_contraction_velocity> is empty");
    const ModelSpec b = read(without);
    ASSERT_EQ(a.muscles.size(), 1u);
    EXPECT_EQ(a.muscles[0].parameters, b.muscles[0].parameters);
    EXPECT_EQ(a.muscles[0].parameters.count("tendon_curviness"), 0u);
    EXPECT_EQ(a.muscles[0].parameters.count("max_contraction_velocity"), 0u);
    EXPECT_DOUBLE_EQ(a.muscles[0].parameters.at("tendon_strain_at_one_norm_force"), 0.049);
    // The millard2012 model builds with its fitted curves (all three shape properties absent).
    ModelOptions forces;
    forces.muscleForces = true;
    const Model model(a, forces);
    EXPECT_EQ(model.numMuscles(), 1);

    // An empty coordinate range and mass: OpenSim's defaults (-10 10; the Body's mass 0 is given here by the file).
    std::string emptyRange = coupledModel(kLinearCoupling, muscle("Thelen2003Muscle", "m1", kTwoPoints));
    emptyRange.replace(emptyRange.find("<range>-1.5 1.5</range>"), 23, "<range></range>");
    const ModelSpec c = read(emptyRange);
    warningWith("<range> is empty");
    const Model m(c);
    EXPECT_DOUBLE_EQ(m.coordinates()[m.findCoordinate("q0")].rangeMin, -10.0);
    EXPECT_DOUBLE_EQ(m.coordinates()[m.findCoordinate("q0")].rangeMax, 10.0);
}

// --- an inertia that breaks the triangle inequality ------------------------------------------

// The rotated inertia R diag(d) R^T about the mass center, as Ixx Iyy Izz Ixy Ixz Iyz.
std::array<double, 6> rotatedInertia(const std::array<double, 3>& d, double angleZ, double angleX) {
    const double cz = std::cos(angleZ), sz = std::sin(angleZ), cx = std::cos(angleX), sx = std::sin(angleX);
    // R = Rz * Rx
    const double R[3][3] = {{cz, -sz * cx, sz * sx}, {sz, cz * cx, -cz * sx}, {0, sx, cx}};
    auto I = [&](int i, int j) { return R[i][0] * d[0] * R[j][0] + R[i][1] * d[1] * R[j][1] + R[i][2] * d[2] * R[j][2]; };
    return {I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)};
}

TEST(raiseToTriangleInequality, KeepsTheLargestMomentAndItsAxisAndRaisesTheOthers) {
    // The toes of the gait2354 family: 0 0 Izz.
    std::array<double, 6> out{};
    ASSERT_TRUE(raiseToTriangleInequality({0, 0, 0.000904620, 0, 0, 0}, out));
    EXPECT_NEAR(out[0], 0.000452310, 1e-15);
    EXPECT_NEAR(out[1], 0.000452310, 1e-15);
    EXPECT_NEAR(out[2], 0.000904620, 1e-15);
    for (int k = 3; k < 6; ++k) EXPECT_NEAR(out[k], 0, 1e-18);
    // Rotated: principal moments 0.01, 0.02, 0.1 (0.1 > 0.03) become 0.045, 0.055, 0.1 about the same axes.
    const std::array<double, 6> given = rotatedInertia({0.01, 0.02, 0.1}, 0.7, -0.4);
    ASSERT_TRUE(raiseToTriangleInequality(given, out));
    const std::array<double, 6> expected = rotatedInertia({0.045, 0.055, 0.1}, 0.7, -0.4);
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(out[k], expected[k], 1e-15) << k;
    const std::array<double, 3> m = principalMoments(out);
    EXPECT_NEAR(m[0], 0.045, 1e-15);
    EXPECT_NEAR(m[2], m[0] + m[1], 1e-15);
    // Already physical: unchanged.
    const std::array<double, 6> fine = rotatedInertia({0.03, 0.04, 0.05}, 0.3, 0.2);
    ASSERT_TRUE(raiseToTriangleInequality(fine, out));
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(out[k], fine[k], 1e-16) << k;
    // A negative principal moment: no nearby physical inertia.
    EXPECT_FALSE(raiseToTriangleInequality(rotatedInertia({-0.01, 0.02, 0.03}, 0.3, 0.2), out));
}

TEST_F(osim_accepted, AnInertiaBreakingTheTriangleInequalityIsRaisedWithAWarningAndSimulates) {
    // 0 0 Izz on a pin about z: OpenSim's released builds simulate it as written, and
    // only Izz acts about a z pin, so the raised inertia gives the same motion.
    const std::string text = coupledModel(kLinearCoupling, "", "0 0 0.05 0 0 0");
    const ModelSpec spec = read(text);
    const SegmentSpec* b = nullptr;
    for (const auto& s : spec.segments)
        if (s.name == "b") b = &s;
    ASSERT_NE(b, nullptr);
    EXPECT_DOUBLE_EQ(b->inertia[2], 0.05);
    EXPECT_NEAR(b->inertia[0], 0.025, 1e-15);
    EXPECT_NEAR(b->inertia[1], 0.025, 1e-15);
    const std::string w = warningWith("triangle inequality");
    EXPECT_NE(w.find("model.osim:" + std::to_string(lineOf(text, "<Body name=\"b\">")) + ": Body 'b'"), std::string::npos)
        << w;
    ModelOptions dynamics;
    dynamics.dynamics = true;
    EXPECT_NO_THROW({ const Model built(spec, dynamics); });

    // A massless body with an inertia: OpenSim resets it to zero (Body::getInertia).
    const ModelSpec massless = read(coupledModel(kLinearCoupling, "", "0.1 0.1 0.1 0 0 0", "0"));
    warningWith("massless body with a nonzero inertia");
    for (const auto& s : massless.segments)
        if (s.name == "b")
            for (double v : s.inertia) EXPECT_EQ(v, 0.0);

    // A negative principal moment cannot be simulated: kept for kinematics, refused for dynamics, saying why.
    const std::string negative = coupledModel(kLinearCoupling, "", "-0.01 0.1 0.1 0 0 0");
    const ModelSpec bad = read(negative);
    warningWith("negative principal moment");
    EXPECT_NO_THROW({ const Model kinematic(bad); });
    try {
        Model m(bad, dynamics);
        ADD_FAILURE() << "built for dynamics";
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("segment 'b': inertia is not physical"), std::string::npos) << e.what();
    }
}

// --- conditional and moving points on a coupled coordinate -------------------------------------

// qd = 0.5 q0 + 0.1 (linear) or a SimmSpline through (-1.5, -0.5) (0, 0.2) (1.5, 0.6).
const char* kSplineCoupling = "<SimmSpline><x>-1.5 0 1.5</x><y>-0.5 0.2 0.6</y></SimmSpline>";

// A muscle from ground over a conditional point on b active while qd lies in
// [0, 0.4] and a moving point on b whose x follows qd, to c.
std::string coupledPointsMuscle() {
    return muscle("Thelen2003Muscle", "m1",
                  R"(<PathPoint name="p1"><socket_parent_frame>/ground</socket_parent_frame><location>-0.2 0.1 0</location></PathPoint>
<ConditionalPathPoint name="cond"><socket_parent_frame>/bodyset/b</socket_parent_frame><location>0.1 0.08 0</location>
<range>0 0.4</range><socket_coordinate>/jointset/jc/qd</socket_coordinate></ConditionalPathPoint>
<MovingPathPoint name="mov"><socket_parent_frame>/bodyset/b</socket_parent_frame>
<x_location><SimmSpline><x>-0.4 0.2 0.9</x><y>0.15 0.2 0.18</y></SimmSpline></x_location>
<socket_x_coordinate>/jointset/jc/qd</socket_x_coordinate>
<y_location><LinearFunction><coefficients>0.05 0.06</coefficients></LinearFunction></y_location>
<socket_y_coordinate>/jointset/jc/qd</socket_y_coordinate>
</MovingPathPoint>
<PathPoint name="p2"><socket_parent_frame>/bodyset/c</socket_parent_frame><location>0.2 0.05 0</location></PathPoint>)");
}

TEST_F(osim_accepted, PointsOnACoupledCoordinateFollowItsValueWithExactMomentArms) {
    for (const char* coupling : {kLinearCoupling, kSplineCoupling}) {
        SCOPED_TRACE(coupling);
        const ModelSpec spec = read(coupledModel(coupling, coupledPointsMuscle()));
        const Model model(spec);
        ASSERT_EQ(model.coordinates().size(), 1u);  // qd is dependent
        GeometryWorkspace ws(model);
        // The coupling evaluated independently: a linear function, or the
        // SimmSpline's value read through the dependent coordinate's own joint.
        auto qdOf = [&](double q0) {
            ws.setPose({q0});
            std::array<double, 9> R;
            std::array<double, 3> p;
            ws.segmentPose("c", R, p);
            std::array<double, 9> Rb;
            ws.segmentPose("b", Rb, p);
            // c turns about z relative to b by qd: R_bc = Rb^T R.
            const double c = Rb[0] * R[0] + Rb[3] * R[3] + Rb[6] * R[6], s = Rb[1] * R[0] + Rb[4] * R[3] + Rb[7] * R[6];
            return std::atan2(s, c);
        };
        const bool linear = coupling == kLinearCoupling;
        if (linear)
            for (double q0 : {-1.0, 0.0, 0.7}) EXPECT_NEAR(qdOf(q0), 0.5 * q0 + 0.1, 1e-12);
        // Activity: the conditional point is on the path exactly while qd lies in [0, 0.4].
        for (double q0 = -1.4; q0 <= 1.4; q0 += 0.05) {
            const double qd = qdOf(q0);
            std::vector<int> indices;
            ws.setPose({q0});
            ws.activePointsInGround(0, &indices);
            const bool active = std::find(indices.begin(), indices.end(), 1) != indices.end();
            if (std::fabs(qd) > 1e-4 && std::fabs(qd - 0.4) > 1e-4)
                EXPECT_EQ(active, qd >= 0 && qd <= 0.4) << "q0 " << q0 << " qd " << qd;
        }
        // The moving point sits at x(qd), y(qd) on b.
        ws.setPose({0.5});
        const double qd = qdOf(0.5);
        std::vector<int> indices;
        ws.setPose({0.5});
        const auto points = ws.activePointsInGround(0, &indices);
        const size_t k = std::find(indices.begin(), indices.end(), 2) - indices.begin();
        ASSERT_LT(k, points.size());
        std::array<double, 9> Rb;
        std::array<double, 3> pb;
        ws.segmentPose("b", Rb, pb);
        const double local[2] = {Rb[0] * (points[k][0] - pb[0]) + Rb[3] * (points[k][1] - pb[1]),
                                 Rb[1] * (points[k][0] - pb[0]) + Rb[4] * (points[k][1] - pb[1])};
        EXPECT_NEAR(local[1], 0.05 * qd + 0.06, 1e-12);
        EXPECT_GT(local[0], 0.15);
        EXPECT_LT(local[0], 0.21);
        // Moment arm about q0 against central differences of the length, away from the switches.
        double worst = 0;
        int compared = 0;
        for (double q0 = -1.3; q0 <= 1.3; q0 += 0.037) {
            const double h = 1e-6;
            const double qdm = qdOf(q0 - 2 * h), qdp = qdOf(q0 + 2 * h);
            auto nearSwitch = [](double a, double b, double edge) { return (a - edge) * (b - edge) <= 0; };
            // The conditional point's switches, and the moving point's clamps at qd's range.
            if (nearSwitch(qdm, qdp, 0) || nearSwitch(qdm, qdp, 0.4) || nearSwitch(qdm, qdp, -0.4) ||
                nearSwitch(qdm, qdp, 0.9))
                continue;
            ws.setPose({q0 + h});
            const double Lp = ws.length(0);
            ws.setPose({q0 - h});
            const double Lm = ws.length(0);
            ws.setPose({q0});
            std::vector<double> r(1);
            const double L = ws.lengthAndMomentArms(0, r);
            ASSERT_TRUE(std::isfinite(L));
            worst = std::max(worst, std::fabs(r[0] - (-(Lp - Lm) / (2 * h))));
            ++compared;
        }
        EXPECT_GT(compared, 50);
        EXPECT_LT(worst, 1e-8) << "largest |r - r_fd| (m)";
        std::printf("coupled points (%s): %d poses, largest |r - r_fd| %.2e m\n", linear ? "linear" : "spline", compared,
                    worst);
    }
}

// Forward dynamics with the conditional point on the coupled coordinate: the
// event at qd = 0 (q0 = -0.2) stops the integrator at the switch; the muscle
// pulls the body through it and the run completes with finite tendon forces.
TEST_F(osim_accepted, ACoupledConditionalPointSwitchesInForwardDynamics) {
    std::string forces = coupledPointsMuscle();
    for (const char* tag : {"<Thelen2003Muscle ", "</Thelen2003Muscle>"}) {
        const std::string t = tag;
        forces.replace(forces.find(t), t.size(), t[1] == '/' ? "</Schutte1993Muscle_Deprecated>" : "<Schutte1993Muscle_Deprecated ");
    }
    const ModelSpec spec = read(coupledModel(kLinearCoupling, forces));
    SimulationOptions options;
    options.duration = 0.6;
    options.initialValues["q0"] = -0.6;  // qd = -0.2: the point is off the path; the muscle pulls q0 up through -0.2
    options.reportInterval = 0.01;
    options.excitations["m1"] = std::shared_ptr<const ScalarFunction>(makeConstant(1.0));
    const SimulationResult r = simulate(spec, options);
    ASSERT_TRUE(r.completed) << r.failure;
    const int q0 = r.states.findColumn("q0"), force = r.muscles.findColumn("m1.tendon_force");
    ASSERT_GE(q0, 0);
    ASSERT_GE(force, 0);
    bool above = false, below = false;
    for (size_t i = 0; i < r.states.numRows(); ++i) {
        (r.states.number(i, q0) > -0.2 ? above : below) = true;
        EXPECT_TRUE(std::isfinite(r.muscles.number(i, force))) << "row " << i;
    }
    EXPECT_TRUE(above && below) << "the swing did not cross qd = 0 (q0 = -0.2): q0 from "
                                << r.states.number(0, q0) << " to " << r.states.number(r.states.numRows() - 1, q0);
}

}  // namespace
}  // namespace sinew::test

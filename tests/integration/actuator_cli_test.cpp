// `sinew simulate` of models driven by OpenSim's non-muscle actuators: a
// double pendulum .osim (as OpenSim's DoublePendulum and Pendulum examples: no
// muscles, two CoordinateActuators, written here as a fixture) runs with
// `--excite all=0.3`, and the work of the constant actuator moments,
// tau (dq1 + dq2), equals its change of energy, computed here from the written
// states; actuators.sto holds the controls and moments; a PrescribedController
// gives the default controls, which --excite overrides; bad input is refused
// before anything is written, naming file, line and element.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "motion/motion_file.h"
#include "support/command.h"

namespace sinew::test {
namespace {

constexpr double kDeg = M_PI / 180.0, kL = 0.5, kG = 9.80665, kMass = 1.0;

std::string body(const std::string& name) {
    return "<Body name=\"" + name + "\"><mass>1</mass><mass_center>0 0 0</mass_center>"
           "<inertia>0.001 0.001 0.001 0 0 0</inertia></Body>\n";
}

std::string pin(const std::string& name, const std::string& parent, const std::string& child,
                const std::string& coordinate, double q0) {
    return "<PinJoint name=\"" + name + "\"><socket_parent_frame>" + parent + "_offset</socket_parent_frame>"
           "<socket_child_frame>" + child + "_offset</socket_child_frame><coordinates><Coordinate name=\"" +
           coordinate + "\"><default_value>" + std::to_string(q0) +
           "</default_value><range>-3 3</range><clamped>false</clamped></Coordinate></coordinates><frames>"
           "<PhysicalOffsetFrame name=\"" + parent + "_offset\"><socket_parent>/" +
           (parent == "ground" ? "ground" : "bodyset/" + parent) +
           "</socket_parent><translation>0 0 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame>"
           "<PhysicalOffsetFrame name=\"" + child + "_offset\"><socket_parent>/bodyset/" + child +
           "</socket_parent><translation>0 0.5 0</translation><orientation>0 0 0</orientation>"
           "</PhysicalOffsetFrame></frames></PinJoint>\n";
}

std::string actuator(const std::string& name, const std::string& coordinate, const std::string& optimalForce) {
    return "<CoordinateActuator name=\"" + name + "\">\n<appliesForce>true</appliesForce>\n<min_control>-Inf</min_control>\n"
           "<max_control>Inf</max_control>\n<coordinate>" + coordinate + "</coordinate>\n<optimal_force>" +
           optimalForce + "</optimal_force>\n</CoordinateActuator>\n";
}

// OpenSim's double pendulum: point-like masses of 1 kg at the ends of two 0.5 m rods.
std::string doublePendulum(const std::string& optimalForce = "2", const std::string& controllers = "") {
    return "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n<OpenSimDocument Version=\"40000\">\n"
           "<Model name=\"double_pendulum\">\n<Ground name=\"ground\" />\n<gravity>0 -9.80665 0</gravity>\n"
           "<BodySet name=\"bodyset\"><objects>\n" + body("rod1") + body("rod2") + "</objects></BodySet>\n"
           "<JointSet name=\"jointset\"><objects>\n" + pin("pin1", "ground", "rod1", "q1", -0.7) +
           pin("pin2", "rod1", "rod2", "q2", 0.4) + "</objects></JointSet>\n"
           "<ControllerSet name=\"controllerset\"><objects>\n" + controllers + "</objects></ControllerSet>\n"
           "<ForceSet name=\"forceset\"><objects>\n" + actuator("Torq1", "q1", optimalForce) +
           actuator("Torq2", "q2", "2") + "</objects></ForceSet>\n</Model>\n</OpenSimDocument>\n";
}

std::string write(const std::string& dir, const std::string& name, const std::string& text) {
    const std::string path = dir + "/" + name;
    std::ofstream(path) << text;
    return path;
}

int columnOf(const MotionTable& t, const std::string& label) {
    for (size_t j = 0; j < t.labels.size(); ++j)
        if (t.labels[j] == label) return static_cast<int>(j);
    ADD_FAILURE() << t.file << ": no column '" << label << "'";
    return 0;
}
double value(const MotionTable& t, size_t row, const std::string& label) { return t.rows[row][columnOf(t, label)]; }

// Kinetic plus gravitational energy of the two point masses (the 0.001 kg m^2
// inertias add 1/2 I w^2 each) from a states row in degrees.
double energy(const MotionTable& s, size_t row) {
    const double q1 = value(s, row, "q1") * kDeg, q2 = value(s, row, "q2") * kDeg;
    const double u1 = value(s, row, "q1_u") * kDeg, u2 = value(s, row, "q2_u") * kDeg;
    const double x1 = kL * std::sin(q1), y1 = -kL * std::cos(q1);
    const double y2 = y1 - kL * std::cos(q1 + q2);
    const double vx1 = kL * std::cos(q1) * u1, vy1 = kL * std::sin(q1) * u1;
    const double vx2 = vx1 + kL * std::cos(q1 + q2) * (u1 + u2), vy2 = vy1 + kL * std::sin(q1 + q2) * (u1 + u2);
    (void)x1;
    const double kinetic = 0.5 * kMass * (vx1 * vx1 + vy1 * vy1 + vx2 * vx2 + vy2 * vy2) +
                           0.5 * 0.001 * (u1 * u1 + (u1 + u2) * (u1 + u2));
    return kinetic + kMass * kG * (y1 + y2);
}

TEST(ActuatorCli, DoublePendulumRunsWithExciteAllAndConservesWorkPlusEnergy) {
    const std::string dir = tempDir();
    const std::string model = write(dir, "double_pendulum.osim", doublePendulum());
    const CommandResult r = sinew("simulate " + model + " --duration 1 --accuracy 1e-9 --excite all=0.3 --out " +
                                  dir + "/run");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("actuators.sto"), std::string::npos) << r.output;
    const MotionTable s = readMotionFile(dir + "/run/states.sto");
    const MotionTable a = readMotionFile(dir + "/run/actuators.sto");
    ASSERT_EQ(s.rows.size(), 101u);
    ASSERT_EQ(a.rows.size(), 101u);
    const double tau = 2 * 0.3;
    EXPECT_DOUBLE_EQ(value(a, 50, "Torq1.control"), 0.3);
    EXPECT_DOUBLE_EQ(value(a, 50, "Torq2.actuation"), tau);
    double largest = 0;
    for (size_t row = 0; row < s.rows.size(); ++row) {
        const double work = tau * ((value(s, row, "q1") - value(s, 0, "q1")) + (value(s, row, "q2") - value(s, 0, "q2"))) * kDeg;
        largest = std::max(largest, std::abs(energy(s, row) - energy(s, 0) - work));
    }
    EXPECT_LT(largest, 1e-6) << "energy - work drift (J)";
    // The actuators move the pendulum: it is not the passive swing.
    const CommandResult passive = sinew("simulate " + model + " --duration 1 --out " + dir + "/passive");
    ASSERT_EQ(passive.code, 0) << passive.output;
    const MotionTable p = readMotionFile(dir + "/passive/states.sto");
    EXPECT_GT(std::abs(value(p, 100, "q1") - value(s, 100, "q1")), 1.0);
}

TEST(ActuatorCli, PrescribedControllerGivesTheDefaultControlAndExciteOverridesIt) {
    const std::string dir = tempDir();
    const std::string controllers =
        "<PrescribedController name=\"hold\">\n<enabled>true</enabled>\n<actuator_list>Torq2 Torq1</actuator_list>\n"
        "<FunctionSet name=\"ControlFunctions\"><objects>\n<Constant name=\"Torq2\"><value>-0.25</value></Constant>\n"
        "<LinearFunction name=\"Torq1\"><coefficients>2 0.5</coefficients></LinearFunction>\n"
        "</objects></FunctionSet>\n</PrescribedController>\n"
        "<PrescribedController name=\"off\">\n<enabled>false</enabled>\n<actuator_list>Torq1</actuator_list>\n"
        "<FunctionSet name=\"ControlFunctions\"><objects><Constant name=\"Torq1\"><value>9</value></Constant>"
        "</objects></FunctionSet>\n</PrescribedController>\n"
        "<ToyReflexController name=\"reflex\"><gain>1</gain></ToyReflexController>\n";
    const std::string model = write(dir, "controlled.osim", doublePendulum("2", controllers));
    const CommandResult r = sinew("simulate " + model + " --duration 0.5 --out " + dir + "/run");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("ToyReflexController 'reflex'"), std::string::npos) << r.output;
    const MotionTable a = readMotionFile(dir + "/run/actuators.sto");
    EXPECT_NEAR(value(a, 0, "Torq1.control"), 0.5, 1e-12);
    EXPECT_NEAR(value(a, 25, "Torq1.control"), 0.5 + 2 * 0.25, 1e-12);
    EXPECT_NEAR(value(a, 25, "Torq2.control"), -0.25, 1e-12);
    const CommandResult o = sinew("simulate " + model + " --duration 0.5 --excite Torq1=-0.1 --out " + dir + "/over");
    ASSERT_EQ(o.code, 0) << o.output;
    const MotionTable b = readMotionFile(dir + "/over/actuators.sto");
    EXPECT_NEAR(value(b, 25, "Torq1.control"), -0.1, 1e-12);
    EXPECT_NEAR(value(b, 25, "Torq2.control"), -0.25, 1e-12);
}

TEST(ActuatorCli, BadInputIsRefusedBeforeAnythingIsWritten) {
    const std::string dir = tempDir();
    const std::string model = write(dir, "double_pendulum.osim", doublePendulum());
    CommandResult r = sinew("simulate " + model + " --duration 0.1 --excite Torq3=0.3 --out " + dir + "/a");
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.output.find("'Torq3' is neither a muscle nor an actuator"), std::string::npos) << r.output;
    EXPECT_FALSE(exists(dir + "/a"));
    const std::string zero = write(dir, "zero.osim", doublePendulum("0"));
    r = sinew("simulate " + zero + " --duration 0.1 --excite all=0.3 --out " + dir + "/b");
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.output.find("zero.osim"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("coordinate actuator 'Torq1'"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("optimal_force must be finite and > 0"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("zero.osim:17:"), std::string::npos) << r.output;  // the CoordinateActuator's line
    EXPECT_FALSE(exists(dir + "/b"));
    const std::string negative = write(dir, "negative.osim", doublePendulum("-1"));
    r = sinew("simulate " + negative + " --duration 0.1 --out " + dir + "/c");
    EXPECT_NE(r.output.find("optimal_force must be finite and > 0, got -1"), std::string::npos) << r.output;
    // An excitation file's column for no muscle or actuator.
    const std::string file = write(dir, "u.sto", "u\nversion=1\nnRows=2\nnColumns=2\ninDegrees=no\nendheader\n"
                                                 "time\tTorq9\n0\t0.1\n1\t0.2\n");
    r = sinew("simulate " + model + " --duration 0.1 --excitations " + file + " --out " + dir + "/d");
    EXPECT_NE(r.output.find("neither a muscle nor an actuator"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace sinew::test

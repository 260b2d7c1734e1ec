// Forward kinematics of URDF skeletons built by Sinew against an independent
// chain computed here with Eigen: for every link, the product of the URDF
// joint origins and joint motions from the root, at 50 seeded random joint
// values (mimic joints at multiplier * q + offset), to 1e-12 m and 1e-12 rad.
// The reference robots of ../shared/reference/urdf and an inline robot with
// every joint type, odd axes, and a pitch of exactly 90 degrees. Moment arms
// of muscles across the PR2 gripper's mimic joints (followers with mass, one
// below another) against central differences.
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <map>
#include <random>

#include <Eigen/Geometry>
#include <urdf_parser/urdf_parser.h>

#include "model/model.h"
#include "path/geometry_workspace.h"
#include "plugin/registry.h"
#include "support/command.h"
#include "support/moment_arm_check.h"
#include "support/plugins.h"
#include "support/urdf_files.h"

namespace sinew::test {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

Isometry3d toIsometry(const urdf::Pose& p) {
    Isometry3d X = Isometry3d::Identity();
    X.translate(Vector3d(p.position.x, p.position.y, p.position.z));
    X.rotate(Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized());
    return X;
}

// The plane of a planar joint with normal n, as docs/urdf.md defines it: b is
// the coordinate axis least aligned with n, made orthogonal to n; c = n x b.
void planeAxes(const Vector3d& n, Vector3d& b, Vector3d& c) {
    int k = 0;
    for (int i = 1; i < 3; ++i)
        if (std::abs(n[i]) < std::abs(n[k])) k = i;
    b = Vector3d::Unit(k) - n[k] * n;
    b.normalize();
    c = n.cross(b);
}

struct Errors {
    double position = 0, rotation = 0;
};

// Sinew's pose of every link against the Eigen chain, at `poses` random poses.
Errors compareKinematics(const std::string& file, bool floatingBase, int poses) {
    ImportOptions options;
    options.floatingBase = floatingBase;
    options.warning = [](const std::string&) {};
    Model model(readModelFile(file, options));
    const urdf::ModelInterfaceSharedPtr robot = urdf::parseURDFFile(file);
    EXPECT_TRUE(robot) << file;
    if (!robot) return {};
    GeometryWorkspace ws(model);
    std::mt19937 rng(2026);
    auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    Errors worst;
    for (int n = 0; n < poses; ++n) {
        // Random values of Sinew's independent coordinates, inside clamped ranges.
        std::vector<double> q(model.coordinates().size());
        std::map<std::string, double> value;
        for (size_t c = 0; c < q.size(); ++c) {
            const ModelCoordinate& mc = model.coordinates()[c];
            q[c] = mc.clamped ? uniform(mc.rangeMin, mc.rangeMax)
                              : (mc.motion == MotionType::Rotational ? uniform(-M_PI, M_PI) : uniform(-1, 1));
            value[mc.name] = q[c];
        }
        ws.setPose(q);
        std::function<double(const urdf::Joint&)> jointValue = [&](const urdf::Joint& j) {
            if (!j.mimic) return value.at(j.name);
            return j.mimic->multiplier * jointValue(*robot->getJoint(j.mimic->joint_name)) + j.mimic->offset;
        };
        std::function<Isometry3d(const urdf::Link&)> pose = [&](const urdf::Link& link) -> Isometry3d {
            const auto joint = link.parent_joint;
            if (!joint) {
                if (!floatingBase) return Isometry3d::Identity();
                const std::string r = link.name;
                Isometry3d X = Isometry3d::Identity();
                X.translate(Vector3d(value.at(r + "_tx"), value.at(r + "_ty"), value.at(r + "_tz")));
                X.rotate(Eigen::AngleAxisd(value.at(r + "_rx"), Vector3d::UnitX()) *
                         Eigen::AngleAxisd(value.at(r + "_ry"), Vector3d::UnitY()) *
                         Eigen::AngleAxisd(value.at(r + "_rz"), Vector3d::UnitZ()));
                return X;
            }
            Isometry3d X = pose(*robot->getLink(joint->parent_link_name)) * toIsometry(joint->parent_to_joint_origin_transform);
            const Vector3d a = Vector3d(joint->axis.x, joint->axis.y, joint->axis.z);
            switch (joint->type) {
                case urdf::Joint::REVOLUTE:
                case urdf::Joint::CONTINUOUS: X.rotate(Eigen::AngleAxisd(jointValue(*joint), a.normalized())); break;
                case urdf::Joint::PRISMATIC: X.translate(jointValue(*joint) * a.normalized()); break;
                case urdf::Joint::PLANAR: {
                    Vector3d b, c;
                    const Vector3d nrm = a.normalized();
                    planeAxes(nrm, b, c);
                    X.translate(value.at(joint->name + "_x") * b + value.at(joint->name + "_y") * c);
                    X.rotate(Eigen::AngleAxisd(value.at(joint->name + "_angle"), nrm));
                    break;
                }
                case urdf::Joint::FLOATING: {
                    const std::string j = joint->name;
                    X.translate(Vector3d(value.at(j + "_tx"), value.at(j + "_ty"), value.at(j + "_tz")));
                    X.rotate(Eigen::AngleAxisd(value.at(j + "_rx"), Vector3d::UnitX()) *
                             Eigen::AngleAxisd(value.at(j + "_ry"), Vector3d::UnitY()) *
                             Eigen::AngleAxisd(value.at(j + "_rz"), Vector3d::UnitZ()));
                    break;
                }
                default: break;
            }
            return X;
        };
        for (const auto& [name, link] : robot->links_) {
            const Isometry3d expected = pose(*link);
            std::array<double, 9> R;
            std::array<double, 3> p;
            ws.segmentPose(name, R, p);
            for (int i = 0; i < 3; ++i) {
                worst.position = std::max(worst.position, std::abs(p[i] - expected.translation()[i]));
                for (int k = 0; k < 3; ++k)
                    worst.rotation = std::max(worst.rotation, std::abs(R[i * 3 + k] - expected.linear()(i, k)));
            }
        }
    }
    return worst;
}

// Every joint type, axes not along x, y, z and not unit length, a fixed-axis
// rpy with a pitch of exactly 90 degrees, a floating and a planar joint, a
// mimic with multiplier and offset.
const char* const kEveryJoint = R"(<robot name="every_joint">
  <link name="base"><inertial><mass value="2"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="arm"><inertial><origin xyz="0.1 0 0" rpy="0.3 -0.2 0.1"/><mass value="1"/><inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
  <link name="slide"><inertial><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <link name="copy"><inertial><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <link name="plate"><inertial><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <link name="drone"><inertial><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <link name="tool"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="arm"/>
    <origin xyz="0.1 0.2 0.3" rpy="0.4 1.5707963267948966 -0.7"/>
    <axis xyz="1 2 -2"/><limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <joint name="extend" type="prismatic">
    <parent link="arm"/><child link="slide"/>
    <origin xyz="0.5 0 0" rpy="0 0 0.5"/>
    <axis xyz="0 3 4"/><limit lower="-0.1" upper="0.2" effort="1" velocity="1"/>
  </joint>
  <joint name="twin" type="continuous">
    <parent link="arm"/><child link="copy"/>
    <origin xyz="0 0.1 0" rpy="-0.2 0.1 3"/>
    <axis xyz="0 0 -1"/>
    <mimic joint="shoulder" multiplier="-1.5" offset="0.25"/>
  </joint>
  <joint name="table" type="planar">
    <parent link="slide"/><child link="plate"/>
    <origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/>
    <axis xyz="1 1 1"/>
  </joint>
  <joint name="hover" type="floating">
    <parent link="base"/><child link="drone"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="tip" type="fixed">
    <parent link="plate"/><child link="tool"/>
    <origin xyz="0 0 0.05" rpy="3.0 -1.0 2.0"/>
  </joint>
</robot>
)";

class UrdfKinematics : public ::testing::Test {
protected:
    void SetUp() override { loadBuildPlugins(); }
};

TEST_F(UrdfKinematics, EveryJointTypeMatchesTheEigenChain) {
    const std::string file = writeTempFile("every_joint.urdf", kEveryJoint);
    for (bool floating : {false, true}) {
        const Errors e = compareKinematics(file, floating, 50);
        std::printf("every joint type%s: max |p - p_eigen| = %.3g m, max |R - R_eigen| = %.3g\n",
                    floating ? " (floating base)" : "", e.position, e.rotation);
        EXPECT_LE(e.position, 1e-12);
        EXPECT_LE(e.rotation, 1e-12);
    }
    Model model(readModelFile(file));
    EXPECT_EQ(model.mobilizerKind("shoulder"), "Pin");
    EXPECT_EQ(model.mobilizerKind("extend"), "Slider");
    EXPECT_EQ(model.mobilizerKind("table"), "Planar");
    EXPECT_EQ(model.mobilizerKind("hover"), "Bushing");
    EXPECT_EQ(model.mobilizerKind("tip"), "Weld");
    EXPECT_EQ(model.mobilizerKind("twin").rfind("SpatialFunction (follows shoulder)", 0), 0u) << model.mobilizerKind("twin");
}

TEST_F(UrdfKinematics, MomentArmsAboutEveryJointTypeMatchFiniteDifferences) {
    // Muscles across the Pin, Slider, Planar and Bushing mobilizers and the
    // follower: each mobilizer's hinge columns (u = dq/dt) against -dL/dq.
    const std::string file = writeTempFile("every_joint.urdf", kEveryJoint);
    const std::string overlay = writeTempFile("every_joint_muscles.yaml", R"(sinew_model: 1
muscles:
  - {name: to_tool, max_isometric_force: 100, optimal_fiber_length: 0.1, tendon_slack_length: 0.2,
     path: [{name: o, segment: base, location: [0.05, -0.02, 0.1]}, {name: i, segment: tool, location: [0.01, 0.02, -0.03]}]}
  - {name: to_drone, max_isometric_force: 100, optimal_fiber_length: 0.1, tendon_slack_length: 0.2,
     path: [{name: o, segment: arm, location: [0.05, -0.02, 0.1]}, {name: i, segment: drone, location: [0.03, 0.02, -0.01]}]}
  - {name: to_copy, max_isometric_force: 100, optimal_fiber_length: 0.1, tendon_slack_length: 0.2,
     path: [{name: o, segment: base, location: [-0.05, 0.02, 0.1]}, {name: i, segment: copy, location: [0.03, 0.02, -0.01]}]}
)");
    for (bool floating : {false, true}) {
        ImportOptions options;
        options.floatingBase = floating;
        Model model(readMuscleOverlay(overlay, readModelFile(file, options)));
        const MomentArmCheck r = checkMomentArms(model, 100, 9, 2e-6);  // short paths: see the PR2 test
        std::printf("every joint type%s: max |r_jacobian - r_fd| = %.3g m over %ld comparisons (%ld non-zero)\n",
                    floating ? " (floating base)" : "", r.maxError, r.comparisons, r.nonZeroSpanned);
        EXPECT_LE(r.maxError, 1e-9) << r.worst;
        EXPECT_GT(r.nonZeroSpanned, 500);
    }
}

TEST_F(UrdfKinematics, ReferenceRobotsMatchTheEigenChain) {
    std::string dir;
    if (!referenceDir("urdf", dir)) GTEST_SKIP() << "../shared/reference/urdf is absent";
    const std::vector<std::string> files = {dir + "/human_gazebo_humanSubject01_48dof.urdf",
                                            dir + "/human_gazebo_humanSubjectWithMesh.urdf", dir + "/erd_bolt.urdf",
                                            dir + "/erd_panda.urdf", dir + "/erd_double_pendulum_continuous.urdf",
                                            repairedPr2(dir)};
    for (const auto& file : files) {
        const Errors e = compareKinematics(file, file.find("bolt") != std::string::npos, 50);
        std::printf("%s: max |p - p_eigen| = %.3g m, max |R - R_eigen| = %.3g\n",
                    file.substr(file.find_last_of('/') + 1).c_str(), e.position, e.rotation);
        EXPECT_LE(e.position, 1e-12) << file;
        EXPECT_LE(e.rotation, 1e-12) << file;
    }
}

TEST_F(UrdfKinematics, MomentArmsAcrossMimicJointsMatchFiniteDifferences) {
    std::string dir;
    if (!referenceDir("urdf", dir)) GTEST_SKIP() << "../shared/reference/urdf is absent";
    // The right gripper: l_finger is the leader; r_finger, the parallel links
    // and both tips follow it (r_parallel with multiplier -1; r_finger_tip
    // below r_finger), and the tip frame hangs from r_finger_tip on its own
    // prismatic joint.
    auto muscle = [](const char* name, const char* from, const char* to) {
        return std::string("  - {name: ") + name +
               ", max_isometric_force: 100, optimal_fiber_length: 0.02, tendon_slack_length: 0.05, path: [" +
               "{name: o, segment: " + from + ", location: [0.01, 0.005, -0.004]}, {name: i, segment: " + to +
               ", location: [0.02, -0.003, 0.006]}]}\n";
    };
    const std::string overlay = writeTempFile(
        "gripper.yaml", "sinew_model: 1\nmuscles:\n" + muscle("palm_to_r_tip", "r_gripper_palm_link", "r_gripper_r_finger_tip_link") +
                            muscle("across_fingers", "r_gripper_l_finger_link", "r_gripper_r_finger_tip_link") +
                            muscle("parallel_to_frame", "r_gripper_r_parallel_link", "r_gripper_l_finger_tip_frame") +
                            muscle("forearm_to_l_tip", "r_forearm_link", "r_gripper_l_finger_tip_link"));
    Model model(readMuscleOverlay(overlay, readModelFile(repairedPr2(dir))));
    // h = 2e-6: the gripper muscles are a few centimetres long, so the
    // truncation error of h = 1e-5 (about 1e-9 here) would dominate.
    const MomentArmCheck r = checkMomentArms(model, 50, 3, 2e-6);
    std::printf("PR2 gripper muscles: max |r_jacobian - r_fd| = %.3g m over %ld comparisons (%ld non-zero)\n",
                r.maxError, r.comparisons, r.nonZeroSpanned);
    EXPECT_LE(r.maxError, 1e-9) << r.worst;
    EXPECT_GT(r.nonZeroSpanned, 100);
    const int leader = model.coordinateIndex("r_gripper_l_finger_joint");
    for (int m = 0; m < model.numMuscles(); ++m) {
        const auto& spanned = model.spannedCoordinates(m);
        EXPECT_NE(std::find(spanned.begin(), spanned.end(), leader), spanned.end()) << model.muscleName(m);
    }
}

}  // namespace
}  // namespace sinew::test

// The shipped Delp 1990 model against the reference numbers it was written from.
//
// An independent forward-kinematics and path-length code, written here with
// Eigen directly from the conventions of ../shared/reference/delp1990/README.md
// (OpenSim CustomJoint: X_parent_child = X_PF X_FM X_BM^-1, R_FM = R1 R2 R3
// body-fixed, patella coordinates = scale * f(knee) from the couplers,
// conditional points active in [r0 - 1e-5, r1 + 1e-5]), reads BothLegs' JSON and
// computes every muscle length at seeded random poses. Sinew loads
// models/delp1990/model.yaml (degrees, renamed, re-expressed) and builds it on
// Simbody. The two must agree to rounding; moment arms from Sinew's Jacobian
// must match central differences of the independent lengths.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>

#include "math/simm_spline.h"
#include "model/model.h"
#include "path/geometry_workspace.h"
#include "plugin/registry.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

using json = nlohmann::json;
using Eigen::Isometry3d;
using Eigen::Vector3d;

double evalFunction(const json& f, double x) {
    const std::string t = f["type"];
    if (t == "Constant") return f["value"];
    if (t == "LinearFunction") return f["coefficients"][0].get<double>() * x + f["coefficients"][1].get<double>();
    if (t == "NaturalCubicSpline" || t == "SimmSpline")
        return SimmSpline(f["x"].get<std::vector<double>>(), f["y"].get<std::vector<double>>()).value(x);
    throw std::runtime_error("unexpected function type " + t);
}

Isometry3d frame(const json& f) {
    Isometry3d X = Isometry3d::Identity();
    const auto o = f["orientation"];
    X.linear() = (Eigen::AngleAxisd(o[0], Vector3d::UnitX()) * Eigen::AngleAxisd(o[1], Vector3d::UnitY()) *
                  Eigen::AngleAxisd(o[2], Vector3d::UnitZ()))
                     .toRotationMatrix();
    X.translation() = Vector3d(f["translation"][0], f["translation"][1], f["translation"][2]);
    return X;
}

struct ReferenceLeg {
    json joints, constraints, muscles;

    // Body poses in ground for BothLegs coordinate values (patella from couplers).
    std::map<std::string, Isometry3d> bodyPoses(std::map<std::string, double> q) const {
        for (const auto& c : constraints)
            q[c["dependent_coordinate_name"]] =
                c["scale_factor"].get<double>() * evalFunction(c["function"], q.at(c["independent_coordinate_names"][0]));
        std::map<std::string, Isometry3d> X{{"ground", Isometry3d::Identity()}};
        for (size_t pass = 0; pass < joints.size(); ++pass) {
            for (const auto& j : joints) {
                const std::string parent = j["parent_body"], child = j["child_body"];
                if (!X.count(parent) || X.count(child)) continue;
                Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
                Vector3d p = Vector3d::Zero();
                for (int k = 0; k < 6; ++k) {
                    const auto& ax = j["spatial_transform"][k];
                    const double x = ax["coordinates"].empty() ? 0.0 : q.at(ax["coordinates"][0]);
                    const double v = evalFunction(ax["function"], x);
                    const Vector3d a = Vector3d(ax["axis"][0], ax["axis"][1], ax["axis"][2]).normalized();
                    if (k < 3) R = R * Eigen::AngleAxisd(v, a).toRotationMatrix();
                    else p += v * a;
                }
                Isometry3d X_FM = Isometry3d::Identity();
                X_FM.linear() = R;
                X_FM.translation() = p;
                X[child] = X.at(parent) * frame(j["parent_frame"]) * X_FM * frame(j["child_frame"]).inverse();
            }
        }
        return X;
    }

    double length(const json& muscle, const std::map<std::string, double>& q,
                  const std::map<std::string, Isometry3d>& X) const {
        std::vector<Vector3d> pts;
        for (const auto& p : muscle["path_points"]) {
            if (p["type"] == "ConditionalPathPoint") {
                const double v = q.at(p["coordinate"]);
                if (v < p["range"][0].get<double>() - 1e-5 || v > p["range"][1].get<double>() + 1e-5) continue;
            }
            pts.push_back(X.at(p["body"]) * Vector3d(p["location"][0], p["location"][1], p["location"][2]));
        }
        double L = 0;
        for (size_t i = 1; i < pts.size(); ++i) L += (pts[i] - pts[i - 1]).norm();
        return L;
    }
};

json readJson(const std::string& path) {
    std::ifstream in(path);
    return json::parse(in);
}

const std::vector<std::pair<std::string, std::string>> kMuscles = {
    {"glut_med1_r", "GMED1"}, {"glut_med2_r", "GMED2"}, {"glut_med3_r", "GMED3"}, {"glut_min1_r", "GMIN1"},
    {"glut_min2_r", "GMIN2"}, {"glut_min3_r", "GMIN3"}, {"semimem_r", "SEMIMEM"}, {"semiten_r", "SEMITEN"},
    {"bifemlh_r", "BIFEMLH"}, {"bifemsh_r", "BIFEMSH"}, {"sar_r", "SAR"}, {"add_long_r", "ADDLONG"},
    {"add_brev_r", "ADDBREV"}, {"add_mag1_r", "AMAG1"}, {"add_mag2_r", "AMAG2"}, {"add_mag3_r", "AMAG3"},
    {"tfl_r", "TFL"}, {"pect_r", "PECT"}, {"grac_r", "GRA"}, {"glut_max1_r", "GMAX1"}, {"glut_max2_r", "GMAX2"},
    {"glut_max3_r", "GMAX3"}, {"iliacus_r", "ILIACUS"}, {"psoas_r", "PSOAS"}, {"quad_fem_r", "QUADFEM"},
    {"gem_r", "GLEM"}, {"peri_r", "PERI"}, {"rect_fem_r", "RF"}, {"vas_med_r", "VASMED"}, {"vas_int_r", "VASINT"},
    {"vas_lat_r", "VASLAT"}, {"med_gas_r", "MEDGAS"}, {"lat_gas_r", "LATGAS"}, {"soleus_r", "SOL"},
    {"tib_post_r", "TIBPOST"}, {"flex_dig_r", "FLEXDIG"}, {"flex_hal_r", "FLEXHAL"}, {"tib_ant_r", "TIBANT"},
    {"per_brev_r", "PERBREV"}, {"per_long_r", "PERLONG"}, {"per_tert_r", "PERTERT"}, {"ext_dig_r", "EXTDIG"},
    {"ext_hal_r", "EXTHAL"}};

const std::map<std::string, std::string> kCoordinates = {
    {"hip_flexion_r", "r_hip_flexion"}, {"hip_adduction_r", "r_hip_adduction"}, {"hip_rotation_r", "r_hip_rotation"},
    {"knee_angle_r", "r_knee_angle"},   {"ankle_angle_r", "r_ankle_angle"},     {"subtalar_angle_r", "r_subt_angle"},
    {"mtp_angle_r", "r_mtp_angle"}};

TEST(Delp1990Reference, LengthsAndMomentArmsMatchAnIndependentImplementation) {
    std::string dir;
    if (!referenceDir("delp1990/bothlegs", dir)) GTEST_SKIP() << "../shared/reference/delp1990 is absent";
    loadBuildPlugins();
    ReferenceLeg ref;
    const json j = readJson(dir + "/joints.json");
    ref.joints = j["joints"];
    ref.constraints = j["constraints"];
    std::map<std::string, json> byName;
    const json muscles = readJson(dir + "/muscles.json");
    for (const auto& m : muscles["muscles"]) byName[m["name"]] = m;

    Model model(readModelFile(shippedModel("delp1990")));
    ASSERT_EQ(model.numMuscles(), 43);
    ASSERT_EQ(model.coordinates().size(), kCoordinates.size());
    GeometryWorkspace ws(model);
    std::mt19937 rng(1990);
    double worstLength = 0, worstArm = 0;
    std::string where;
    std::vector<double> arms(model.coordinates().size());
    for (int pose = 0; pose < 100; ++pose) {
        std::vector<double> q(model.coordinates().size());
        std::map<std::string, double> qref{{"rX", 0.0}, {"rY", 0.0}, {"rZ", 0.0}};
        for (size_t c = 0; c < q.size(); ++c) {
            const auto& mc = model.coordinates()[c];
            q[c] = std::uniform_real_distribution<double>(mc.rangeMin, mc.rangeMax)(rng);
            qref[kCoordinates.at(mc.name)] = q[c];
        }
        ws.setPose(q);
        const auto X = ref.bodyPoses(qref);
        for (const auto& [ours, theirs] : kMuscles) {
            const int m = model.findMuscle(ours);
            ASSERT_GE(m, 0) << ours;
            const double L = ws.lengthAndMomentArms(m, arms.data());
            const double Lref = ref.length(byName.at(theirs), qref, X);
            if (std::abs(L - Lref) > worstLength) {
                worstLength = std::abs(L - Lref);
                where = ours + " at pose " + std::to_string(pose);
            }
            // Moment arms against central differences of the independent length,
            // away from conditional-point switches.
            for (size_t c = 0; c < q.size(); ++c) {
                const std::string& name = kCoordinates.at(model.coordinates()[c].name);
                bool nearSwitch = false;
                for (const auto& p : byName.at(theirs)["path_points"])
                    if (p["type"] == "ConditionalPathPoint" && p["coordinate"] == name)
                        for (int e = 0; e < 2; ++e)
                            nearSwitch |= std::abs(qref[name] - p["range"][e].get<double>()) < 1e-3;
                if (nearSwitch) continue;
                const double h = 1e-5;
                auto qp = qref, qm = qref;
                qp[name] += h;
                qm[name] -= h;
                const double fd = -(ref.length(byName.at(theirs), qp, ref.bodyPoses(qp)) -
                                    ref.length(byName.at(theirs), qm, ref.bodyPoses(qm))) / (2 * h);
                worstArm = std::max(worstArm, std::abs(fd - arms[c]));
            }
        }
    }
    std::printf("delp1990 vs independent reference: max |dL| = %.3g m (%s), max |dr| = %.3g m\n", worstLength,
                where.c_str(), worstArm);
    EXPECT_LT(worstLength, 1e-12) << where;
    EXPECT_LT(worstArm, 1e-7);
}

TEST(Delp1990Reference, ParametersMatchBothLegs) {
    std::string dir;
    if (!referenceDir("delp1990/bothlegs", dir)) GTEST_SKIP() << "../shared/reference/delp1990 is absent";
    loadBuildPlugins();
    const ModelSpec spec = readModelFile(shippedModel("delp1990"));
    std::map<std::string, json> byName;
    const json muscles = readJson(dir + "/muscles.json");
    for (const auto& m : muscles["muscles"]) byName[m["name"]] = m;
    for (const auto& [ours, theirs] : kMuscles) {
        const MuscleSpec* m = spec.findMuscle(ours);
        ASSERT_NE(m, nullptr) << ours;
        const json& p = byName.at(theirs)["properties"];
        EXPECT_DOUBLE_EQ(m->parameter("max_isometric_force", -1), p["max_isometric_force"].get<double>()) << ours;
        EXPECT_DOUBLE_EQ(m->parameter("optimal_fiber_length", -1), p["optimal_fiber_length"].get<double>()) << ours;
        EXPECT_DOUBLE_EQ(m->parameter("tendon_slack_length", -1), p["tendon_slack_length"].get<double>()) << ours;
        EXPECT_NEAR(m->parameter("pennation_angle", -1), p["pennation_angle_at_optimal"].get<double>(), 1e-15) << ours;
        EXPECT_EQ(m->path.size(), byName.at(theirs)["path_points"].size()) << ours;
    }
}

}  // namespace
}  // namespace sinew::test

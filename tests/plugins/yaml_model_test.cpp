// The yaml model plugin (docs/model-format.md) and validateModelSpec: every
// bad input gives `file:line: element: reason` with the right line, and
// load -> save -> load is exact.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "plugin/registry.h"
#include "spec/model_error.h"
#include "spec/validate.h"

namespace sinew {
namespace {

constexpr double kDeg = M_PI / 180.0;  // the reader's factor, exactly

// A small leg that uses every kind of element, so that single edits of it make the bad cases.
const char* const kLeg = R"(# A made-up leg for the yaml plugin tests.
sinew_model: 1
name: tiny_leg
credits: "made up: for tests"
units: {angle: degrees, length: meters, mass: kilograms, force: newtons, time: seconds}
gravity: [0, -9.81, 0]
dynamics: {joint_limit_stiffness: 2, joint_limit_transition: 10, joint_damping: 0.05}
segments:
  - {name: thigh, mass: 5, mass_center: [0, -0.2, 0], inertia: [0.1, 0.02, 0.1, 0, 0, 0], meshes: [thigh.vtp]}
  - {name: shank, mass: 3, mass_center: [0, -0.17, 0]}
  - {name: patella, mass: 0.01}
joints:
  - name: hip
    parent: ground
    child: thigh
    frame_in_parent: {translation: [0, 0.9, 0], orientation: [0, 0, 0]}
    coordinates:
      - {name: hip_flexion, motion: rotational, default: 0, range: [-30, 120]}
    spatial_transform:
      rotation1: {axis: [0, 0, 1], coordinate: hip_flexion}
  - name: knee
    parent: thigh
    child: shank
    frame_in_parent: {translation: [0, -0.4, 0], orientation: [0, 0, 5]}
    coordinates:
      - {name: knee_angle, motion: rotational, default: -10, range: [-120, 0]}
    spatial_transform:
      rotation1: {axis: [0, 0, 1], coordinate: knee_angle}
      translation1: {axis: [1, 0, 0], coordinate: knee_angle, function: {type: linear, slope: 0.0001, intercept: 0.002}}
      translation2:
        axis: [0, 1, 0]
        coordinate: knee_angle
        function: {type: spline, x: [-120, -60, 0], y: [-0.01, -0.005, 0]}
  - name: patellofemoral
    parent: thigh
    child: patella
    coordinates:
      - {name: patella_angle, motion: rotational, range: [-90, 90], clamped: false}
      - {name: patella_ty, motion: translational, default: -0.02, range: [-0.1, 0.1], locked: true}
    spatial_transform:
      rotation1: {axis: [0, 0, 1], coordinate: patella_angle}
      translation2:
        axis: [0, 1, 0]
        coordinate: patella_ty
        function: {type: multiplier, scale: -1, function: {type: linear, slope: 1, intercept: 0}}
couplings:
  - name: patella_angle_con
    dependent: patella_angle
    independent: knee_angle
    function: {type: spline, x: [-120, 0], y: [20, -5]}
  - name: patella_ty_con
    dependent: patella_ty
    independent: knee_angle
    function: {type: linear, slope: 0.0002, intercept: -0.02}
curves:
  - name: active_fl
    function: {type: spline, x: [0.4, 1, 1.6], y: [0, 1, 0]}
muscles:
  - name: quad
    model: zajac
    max_isometric_force: 1000
    optimal_fiber_length: 0.1
    tendon_slack_length: 0.3
    pennation_angle: 5
    max_contraction_velocity: 10
    curves:
      active_force_length: active_fl
      passive_force_length: {type: spline, x: [1, 1.5], y: [0, 1]}
    path:
      - {name: p1, segment: thigh, location: [0.03, -0.1, 0]}
      - {name: p2, segment: thigh, location: [0.035, -0.39, 0], active_when: {coordinate: knee_angle, range: [-120, -80]}}
      - {name: p3, segment: patella, location: [0.01, 0.04, 0]}
  - name: ham
    rigid_tendon: true
    max_isometric_force: 800
    optimal_fiber_length: 0.11
    tendon_slack_length: 0.35
    path:
      - {name: h1, segment: thigh, location: [-0.03, -0.1, 0]}
      - name: h2
        segment: shank
        moving:
          coordinate: knee_angle
          x: {type: spline, x: [-120, 0], y: [-0.03, -0.02]}
          y: {type: constant, value: -0.05}
          z: {type: constant, value: 0}
markers:
  - {name: R.Thigh, segment: thigh, location: [0.02, -0.2, 0.06], fixed: true}
  - {name: R.Shank, segment: shank, location: [0.01, -0.15, 0.05]}
landmarks:
  - {name: knee_center, segment: shank, location: [0, 0, 0]}
groups:
  - {name: knee_extensors, muscles: [quad]}
)";

void loadPlugins() {
    static const int loaded = PluginRegistry::instance().loadFrom({SINEW_PLUGIN_DIR});
    (void)loaded;
}

/// 1-based line of the first occurrence of `needle` in `text`.
int lineOf(const std::string& text, const std::string& needle) {
    const auto at = text.find(needle);
    if (at == std::string::npos) {
        ADD_FAILURE() << "'" << needle << "' is not in the model text";
        return -1;
    }
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

/// `text` with its one occurrence of `from` replaced by `to`.
std::string edited(const std::string& text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    if (at == std::string::npos || text.find(from, at + 1) != std::string::npos) {
        ADD_FAILURE() << "'" << from << "' is not in the model text exactly once";
        return text;
    }
    return text.substr(0, at) + to + text.substr(at + from.size());
}

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

class YamlModel : public ::testing::Test {
protected:
    void SetUp() override {
        loadPlugins();
        std::string pattern = (std::filesystem::temp_directory_path() / "sinew_yaml_XXXXXX").string();
        ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
        dir_ = pattern;
    }
    void TearDown() override { std::filesystem::remove_all(dir_); }

    std::string path(const std::string& name) const { return dir_ + "/" + name; }

    std::string write(const std::string& text, const std::string& name = "model.yaml") {
        std::ofstream(path(name), std::ios::binary) << text;
        return path(name);
    }

    /// The error that reading `text` gives; fails the test if it reads.
    std::string errorOf(const std::string& text) {
        const std::string file = write(text);
        try {
            readModelFile(file);
        } catch (const ModelError& e) {
            return e.what();
        }
        ADD_FAILURE() << "the model was accepted:\n" << text;
        return "";
    }

    /// Asserts that one line of `error` is `model.yaml:<line>: ...` and contains `fragment`.
    void expectProblem(const std::string& error, int line, const std::string& fragment) {
        const std::string prefix = path("model.yaml") + ":" + std::to_string(line) + ": ";
        std::istringstream lines(error);
        for (std::string l; std::getline(lines, l);)
            if (l.compare(0, prefix.size(), prefix) == 0 && l.find(fragment) != std::string::npos) return;
        ADD_FAILURE() << "no problem at line " << line << " containing \"" << fragment << "\" in:\n" << error;
    }

    /// Asserts that reading `text` fails with exactly one problem, at the line of `at`, containing `fragment`.
    void expectOnlyProblem(const std::string& text, const std::string& at, const std::string& fragment) {
        const std::string error = errorOf(text);
        expectProblem(error, lineOf(text, at), fragment);
        EXPECT_EQ(std::count(error.begin(), error.end(), '\n'), 0) << "more than one problem:\n" << error;
    }

    std::string dir_;
};
// Lower case, so that `ctest -R yaml` selects these tests.
using yaml_model = YamlModel;

// ---- a recursive comparison of two ModelSpecs --------------------------------
// `where`, `sourceFile` and `parameterWhere` are left out: they name the file
// and lines each spec came from, which differ by design.

void same(double a, double b, const std::string& what) {
    if (std::memcmp(&a, &b, sizeof a) != 0) ADD_FAILURE() << what << ": " << a << " vs " << b;
}
void same(const std::string& a, const std::string& b, const std::string& what) {
    if (a != b) ADD_FAILURE() << what << ": '" << a << "' vs '" << b << "'";
}
void same(bool a, bool b, const std::string& what) {
    if (a != b) ADD_FAILURE() << what << ": " << a << " vs " << b;
}
void same(const FunctionSpec& a, const FunctionSpec& b, const std::string& what);
void same(const CoordinateSpec& a, const CoordinateSpec& b, const std::string& what);
void same(const SegmentSpec& a, const SegmentSpec& b, const std::string& what);
void same(const JointSpec& a, const JointSpec& b, const std::string& what);
void same(const CouplingSpec& a, const CouplingSpec& b, const std::string& what);
void same(const NamedCurveSpec& a, const NamedCurveSpec& b, const std::string& what);
void same(const PathPointSpec& a, const PathPointSpec& b, const std::string& what);
void same(const MuscleCurveSpec& a, const MuscleCurveSpec& b, const std::string& what);
void same(const MuscleSpec& a, const MuscleSpec& b, const std::string& what);
void same(const LandmarkSpec& a, const LandmarkSpec& b, const std::string& what);
void same(const MarkerSpec& a, const MarkerSpec& b, const std::string& what);
void same(const MuscleGroupSpec& a, const MuscleGroupSpec& b, const std::string& what);

template <class T>
void same(const std::vector<T>& a, const std::vector<T>& b, const std::string& what) {
    if (a.size() != b.size()) {
        ADD_FAILURE() << what << ": " << a.size() << " vs " << b.size() << " items";
        return;
    }
    for (size_t i = 0; i < a.size(); ++i) same(a[i], b[i], what + "[" + std::to_string(i) + "]");
}
template <class T, size_t N>
void same(const std::array<T, N>& a, const std::array<T, N>& b, const std::string& what) {
    for (size_t i = 0; i < N; ++i) same(a[i], b[i], what + "[" + std::to_string(i) + "]");
}
template <class V>
void same(const std::map<std::string, V>& a, const std::map<std::string, V>& b, const std::string& what) {
    if (a.size() != b.size()) ADD_FAILURE() << what << ": " << a.size() << " vs " << b.size() << " entries";
    for (const auto& [key, value] : a) {
        const auto it = b.find(key);
        if (it == b.end())
            ADD_FAILURE() << what << ": '" << key << "' missing";
        else
            same(value, it->second, what + "." + key);
    }
}

void same(const FunctionSpec& a, const FunctionSpec& b, const std::string& w) {
    same(static_cast<int>(a.kind) == static_cast<int>(b.kind), true, w + ".kind");
    same(a.value, b.value, w + ".value");
    same(a.slope, b.slope, w + ".slope");
    same(a.intercept, b.intercept, w + ".intercept");
    same(a.x, b.x, w + ".x");
    same(a.y, b.y, w + ".y");
    same(a.scale, b.scale, w + ".scale");
    same(a.inner, b.inner, w + ".inner");
}
void same(const CoordinateSpec& a, const CoordinateSpec& b, const std::string& w) {
    same(a.name, b.name, w + ".name");
    same(a.motion == b.motion, true, w + ".motion");
    same(a.defaultValue, b.defaultValue, w + ".defaultValue");
    same(a.rangeMin, b.rangeMin, w + ".rangeMin");
    same(a.rangeMax, b.rangeMax, w + ".rangeMax");
    same(a.clamped, b.clamped, w + ".clamped");
    same(a.locked, b.locked, w + ".locked");
}
void same(const SegmentSpec& a, const SegmentSpec& b, const std::string& w) {
    same(a.name, b.name, w + ".name");
    same(a.mass, b.mass, w + ".mass");
    same(a.massCenter, b.massCenter, w + ".massCenter");
    same(a.inertia, b.inertia, w + ".inertia");
    same(a.meshes, b.meshes, w + ".meshes");
}
void same(const JointSpec& a, const JointSpec& b, const std::string& w) {
    same(a.name, b.name, w + ".name");
    same(a.parent, b.parent, w + ".parent");
    same(a.child, b.child, w + ".child");
    same(a.frameInParent.translation, b.frameInParent.translation, w + ".frameInParent.translation");
    same(a.frameInParent.orientation, b.frameInParent.orientation, w + ".frameInParent.orientation");
    same(a.frameInChild.translation, b.frameInChild.translation, w + ".frameInChild.translation");
    same(a.frameInChild.orientation, b.frameInChild.orientation, w + ".frameInChild.orientation");
    same(a.coordinates, b.coordinates, w + ".coordinates");
    for (size_t k = 0; k < 6; ++k) {
        const std::string t = w + ".transform[" + std::to_string(k) + "]";
        same(a.transform[k].axis, b.transform[k].axis, t + ".axis");
        same(a.transform[k].coordinate, b.transform[k].coordinate, t + ".coordinate");
        same(a.transform[k].function, b.transform[k].function, t + ".function");
    }
}
void same(const CouplingSpec& a, const CouplingSpec& b, const std::string& w) {
    same(a.name, b.name, w + ".name");
    same(a.dependent, b.dependent, w + ".dependent");
    same(a.independent, b.independent, w + ".independent");
    same(a.function, b.function, w + ".function");
}
void same(const NamedCurveSpec& a, const NamedCurveSpec& b, const std::string& w) {
    same(a.name, b.name, w + ".name");
    same(a.function, b.function, w + ".function");
}
void same(const PathPointSpec& a, const PathPointSpec& b, const std::string& w) {
    same(a.name, b.name, w + ".name");
    same(a.kind == b.kind, true, w + ".kind");
    same(a.segment, b.segment, w + ".segment");
    same(a.location, b.location, w + ".location");
    same(a.coordinate, b.coordinate, w + ".coordinate");
    same(a.rangeMin, b.rangeMin, w + ".rangeMin");
    same(a.rangeMax, b.rangeMax, w + ".rangeMax");
    same(a.moving, b.moving, w + ".moving");
}
void same(const MuscleCurveSpec& a, const MuscleCurveSpec& b, const std::string& w) {
    same(a.ref, b.ref, w + ".ref");
    same(a.function, b.function, w + ".function");
}
void same(const MuscleSpec& a, const MuscleSpec& b, const std::string& w) {
    same(a.name, b.name, w + ".name");
    same(a.model, b.model, w + ".model");
    same(a.rigidTendon, b.rigidTendon, w + ".rigidTendon");
    same(a.parameters, b.parameters, w + ".parameters");
    same(a.curves, b.curves, w + ".curves");
    same(a.path, b.path, w + ".path");
}
void same(const LandmarkSpec& a, const LandmarkSpec& b, const std::string& w) {
    same(a.name, b.name, w + ".name");
    same(a.segment, b.segment, w + ".segment");
    same(a.location, b.location, w + ".location");
}
void same(const MarkerSpec& a, const MarkerSpec& b, const std::string& w) {
    same(a.name, b.name, w + ".name");
    same(a.segment, b.segment, w + ".segment");
    same(a.location, b.location, w + ".location");
    same(a.fixed, b.fixed, w + ".fixed");
}
void same(const MuscleGroupSpec& a, const MuscleGroupSpec& b, const std::string& w) {
    same(a.name, b.name, w + ".name");
    same(a.muscles, b.muscles, w + ".muscles");
}
void same(const ModelSpec& a, const ModelSpec& b) {
    same(a.name, b.name, "name");
    same(a.credits, b.credits, "credits");
    same(a.gravity, b.gravity, "gravity");
    same(a.dynamics.jointLimitStiffness, b.dynamics.jointLimitStiffness, "dynamics.joint_limit_stiffness");
    same(a.dynamics.jointLimitTransition, b.dynamics.jointLimitTransition, "dynamics.joint_limit_transition");
    same(a.dynamics.jointDamping, b.dynamics.jointDamping, "dynamics.joint_damping");
    same(a.segments, b.segments, "segments");
    same(a.joints, b.joints, "joints");
    same(a.couplings, b.couplings, "couplings");
    same(a.curves, b.curves, "curves");
    same(a.muscles, b.muscles, "muscles");
    same(a.landmarks, b.landmarks, "landmarks");
    same(a.markers, b.markers, "markers");
    same(a.groups, b.groups, "groups");
}

// ---- reading a good model ------------------------------------------------------

TEST_F(yaml_model, ReadsSIValuesWithDegreesConverted) {
    const std::string file = write(kLeg);
    const ModelSpec spec = readModelFile(file);
    EXPECT_EQ(spec.sourceFile, file);
    EXPECT_EQ(spec.name, "tiny_leg");
    EXPECT_EQ(spec.credits, "made up: for tests");
    EXPECT_EQ(spec.gravity[1], -9.81);
    EXPECT_EQ(spec.dynamics.jointLimitStiffness, 2.0);
    EXPECT_NEAR(spec.dynamics.jointLimitTransition, 10.0 * M_PI / 180.0, 1e-15);
    EXPECT_NEAR(spec.dynamics.jointDamping, 0.05 * 180.0 / M_PI, 1e-13);  // N m s per degree -> per radian
    ASSERT_EQ(spec.segments.size(), 3u);
    EXPECT_EQ(spec.segments[0].inertia[1], 0.02);
    EXPECT_EQ(spec.segments[0].meshes, std::vector<std::string>{"thigh.vtp"});
    EXPECT_EQ(spec.segments[2].massCenter[1], 0.0);

    const JointSpec& knee = spec.joints.at(1);
    const CoordinateSpec& q = knee.coordinates.at(0);
    EXPECT_EQ(q.rangeMin, -120 * kDeg);
    EXPECT_NEAR(q.rangeMin, -2.0943951023931953, 1e-15);
    EXPECT_EQ(q.rangeMax, 0.0);
    EXPECT_EQ(q.defaultValue, -10 * kDeg);
    EXPECT_EQ(knee.frameInParent.orientation[2], 5 * kDeg);
    EXPECT_EQ(knee.frameInParent.translation[1], -0.4);

    // rotation1 with a coordinate and no function is the identity.
    EXPECT_EQ(knee.transform[0].coordinate, "knee_angle");
    EXPECT_EQ(knee.transform[0].function.kind, FunctionKind::Linear);
    EXPECT_EQ(knee.transform[0].function.slope, 1.0);
    // Omitted rotations complete the given z axis with x then y; omitted translations are x, y, z.
    EXPECT_EQ(knee.transform[1].axis, (Vec3d{1, 0, 0}));
    EXPECT_EQ(knee.transform[2].axis, (Vec3d{0, 1, 0}));
    EXPECT_EQ(knee.transform[5].axis, (Vec3d{0, 0, 1}));
    EXPECT_EQ(knee.transform[2].function.kind, FunctionKind::Constant);
    EXPECT_EQ(knee.transform[2].function.value, 0.0);
    // A translation in meters per degree becomes meters per radian; its abscissae are radians.
    EXPECT_EQ(knee.transform[3].function.slope, 0.0001 / kDeg);
    EXPECT_EQ(knee.transform[3].function.intercept, 0.002);
    EXPECT_EQ(knee.transform[4].function.x, (std::vector<double>{-120 * kDeg, -60 * kDeg, 0}));
    EXPECT_EQ(knee.transform[4].function.y, (std::vector<double>{-0.01, -0.005, 0}));

    const JointSpec& patella = spec.joints.at(2);
    EXPECT_FALSE(patella.coordinates[0].clamped);
    EXPECT_TRUE(patella.coordinates[1].locked);
    EXPECT_EQ(patella.coordinates[1].rangeMin, -0.1);  // translational: meters, not converted
    EXPECT_EQ(patella.transform[4].function.kind, FunctionKind::Multiplier);
    ASSERT_EQ(patella.transform[4].function.inner.size(), 1u);
    EXPECT_EQ(patella.transform[4].function.inner[0].slope, 1.0);

    // Couplings: the angle one has x and y in radians, the translation one a slope per radian.
    ASSERT_EQ(spec.couplings.size(), 2u);
    EXPECT_EQ(spec.couplings[0].function.y, (std::vector<double>{20 * kDeg, -5 * kDeg}));
    EXPECT_EQ(spec.couplings[1].function.slope, 0.0002 / kDeg);
    EXPECT_EQ(spec.couplings[1].function.intercept, -0.02);

    const MuscleSpec& quad = spec.muscles.at(0);
    EXPECT_EQ(quad.parameters.at("pennation_angle"), 5 * kDeg);
    EXPECT_EQ(quad.parameters.at("max_isometric_force"), 1000.0);
    EXPECT_EQ(quad.parameterWhere.at("tendon_slack_length").line, lineOf(kLeg, "tendon_slack_length: 0.3"));
    EXPECT_FALSE(quad.rigidTendon);  // rigid_tendon defaults to false
    EXPECT_TRUE(spec.muscles.at(1).rigidTendon);
    EXPECT_EQ(quad.curves.at("active_force_length").ref, "active_fl");
    EXPECT_EQ(quad.curves.at("active_force_length").function.x, (std::vector<double>{0.4, 1, 1.6}));
    EXPECT_TRUE(quad.curves.at("passive_force_length").ref.empty());
    EXPECT_EQ(quad.path.at(1).kind, PathPointKind::Conditional);
    EXPECT_EQ(quad.path[1].rangeMin, -120 * kDeg);
    EXPECT_EQ(quad.path[1].rangeMax, -80 * kDeg);
    const PathPointSpec& moving = spec.muscles.at(1).path.at(1);
    EXPECT_EQ(moving.kind, PathPointKind::Moving);
    EXPECT_EQ(moving.moving[0].x, (std::vector<double>{-120 * kDeg, 0}));
    EXPECT_EQ(moving.moving[0].y, (std::vector<double>{-0.03, -0.02}));
    EXPECT_EQ(moving.moving[1].value, -0.05);

    EXPECT_EQ(spec.joints[0].where.line, lineOf(kLeg, "- name: hip"));
    EXPECT_EQ(spec.joints[0].where.file, file);
    EXPECT_EQ(q.where.line, lineOf(kLeg, "{name: knee_angle"));
    EXPECT_EQ(spec.landmarks.at(0).where.line, lineOf(kLeg, "{name: knee_center"));
    EXPECT_EQ(spec.groups.at(0).muscles, std::vector<std::string>{"quad"});
}

TEST_F(yaml_model, ReadsRadiansWhenTheFileSaysSo) {
    std::string text = edited(kLeg, "units: {angle: degrees,", "units: {angle: radians,");
    text = edited(text, "range: [-120, 0]}", "range: [-2, 0]}");
    text = edited(text, "default: -10,", "default: -0.5,");
    text = edited(text, "pennation_angle: 5", "pennation_angle: 0.1");
    text = edited(text, "{type: spline, x: [-120, -60, 0]", "{type: spline, x: [-2, -1, 0]");
    text = edited(text, "active_when: {coordinate: knee_angle, range: [-120, -80]}",
                  "active_when: {coordinate: knee_angle, range: [-2, -1.4]}");
    text = edited(text, "function: {type: spline, x: [-120, 0], y: [20, -5]}",
                  "function: {type: spline, x: [-2, 0], y: [0.3, -0.1]}");
    text = edited(text, "x: {type: spline, x: [-120, 0],", "x: {type: spline, x: [-2, 0],");
    const ModelSpec spec = readModelFile(write(text));
    EXPECT_EQ(spec.joints[1].coordinates[0].rangeMin, -2.0);
    EXPECT_EQ(spec.joints[1].coordinates[0].defaultValue, -0.5);
    EXPECT_EQ(spec.muscles[0].parameters.at("pennation_angle"), 0.1);
    EXPECT_EQ(spec.joints[1].transform[3].function.slope, 0.0001);
}

TEST_F(yaml_model, ReadsMarkers) {
    const ModelSpec spec = readModelFile(write(kLeg));
    ASSERT_EQ(spec.markers.size(), 2u);
    const MarkerSpec& thigh = spec.markers[0];
    EXPECT_EQ(thigh.name, "R.Thigh");
    EXPECT_EQ(thigh.segment, "thigh");
    EXPECT_EQ(thigh.location, (Vec3d{0.02, -0.2, 0.06}));  // lengths: meters, unconverted
    EXPECT_TRUE(thigh.fixed);
    EXPECT_FALSE(spec.markers[1].fixed);  // fixed defaults to false (OpenSim's default)
    EXPECT_EQ(spec.findMarker("R.Shank"), &spec.markers[1]);
    EXPECT_EQ(thigh.where.line, lineOf(kLeg, "{name: R.Thigh"));
    // Markers are their own name space: a marker may take a landmark's name.
    const std::string shared = edited(kLeg, "{name: R.Shank,", "{name: knee_center,");
    EXPECT_EQ(readModelFile(write(shared)).markers[1].name, "knee_center");
    // And they may sit on ground (a lab's reference marker).
    const std::string onGround = edited(kLeg, "{name: R.Shank, segment: shank", "{name: R.Shank, segment: ground");
    EXPECT_EQ(readModelFile(write(onGround)).markers[1].segment, "ground");
}


TEST_F(yaml_model, UnknownSegment) {
    const std::string text = edited(kLeg, "{name: p3, segment: patella", "{name: p3, segment: patela");
    expectOnlyProblem(text, "{name: p3", "muscle 'quad' point 'p3': unknown segment 'patela'");
}

TEST_F(yaml_model, UnknownCoordinateInAFunction) {
    const std::string text = edited(kLeg, "        coordinate: knee_angle\n        function: {type: spline",
                                    "        coordinate: knee_angel\n        function: {type: spline");
    // A transform axis has one location: its key's line.
    expectOnlyProblem(text, "translation2:", "joint 'knee': translation2: unknown coordinate 'knee_angel'");
}

TEST_F(yaml_model, UnknownIndependentCoordinateOfACoupling) {
    const std::string text = edited(kLeg, "    independent: knee_angle\n    function: {type: linear",
                                    "    independent: ankle_angle\n    function: {type: linear");
    expectOnlyProblem(text, "- name: patella_ty_con",
                      "coupling 'patella_ty_con': unknown independent coordinate 'ankle_angle'");
}

TEST_F(yaml_model, SplineAbscissaeNotIncreasing) {
    const std::string text = edited(kLeg, "x: [-120, -60, 0], y: [-0.01", "x: [-120, 0, -60], y: [-0.01");
    expectOnlyProblem(text, "x: [-120, 0, -60]",
                      "joint 'knee': translation2 function: spline x must be strictly increasing, but x[2] <= x[1]");
}

TEST_F(yaml_model, SplineWithOneKnotOrUnequalLengths) {
    const std::string text = edited(kLeg, "{type: spline, x: [-120, 0], y: [20, -5]}", "{type: spline, x: [0], y: [1]}");
    expectOnlyProblem(text, "{type: spline, x: [0], y: [1]}",
                      "coupling 'patella_angle_con': function: spline needs at least 2 knots, got 1");
    const std::string uneven = edited(kLeg, "x: [0.4, 1, 1.6], y: [0, 1, 0]", "x: [0.4, 1, 1.6], y: [0, 1]");
    expectOnlyProblem(uneven, "x: [0.4, 1, 1.6]", "curve 'active_fl': function: spline has 3 x values but 2 y values");
}

TEST_F(yaml_model, FewerThanTwoPathPoints) {
    const std::string text =
        edited(kLeg, "      - {name: h1, segment: thigh, location: [-0.03, -0.1, 0]}\n      - name: h2\n", "      - name: h2\n");
    expectOnlyProblem(text, "- name: ham", "muscle 'ham': path has 1 point(s); a muscle path needs at least 2");
}

TEST_F(yaml_model, NegativeParameter) {
    const std::string text = edited(kLeg, "tendon_slack_length: 0.3\n", "tendon_slack_length: -0.2\n");
    expectOnlyProblem(text, "tendon_slack_length: -0.2", "muscle 'quad': tendon_slack_length must be > 0, got -0.2");
}

TEST_F(yaml_model, NaNParameter) {
    const std::string text = edited(kLeg, "optimal_fiber_length: 0.11", "optimal_fiber_length: .nan");
    expectOnlyProblem(text, "optimal_fiber_length: .nan", "muscle 'ham': optimal_fiber_length: must be a finite number, got .nan");
}

TEST_F(yaml_model, PennationAngleOfNinetyDegrees) {
    const std::string text = edited(kLeg, "pennation_angle: 5", "pennation_angle: 90");
    expectOnlyProblem(text, "pennation_angle: 90", "muscle 'quad': pennation_angle must be in [0, 90) degrees, got 90 degrees");
}

TEST_F(yaml_model, DuplicateNames) {
    std::string text = edited(kLeg, "  - {name: patella, mass: 0.01}\n",
                              "  - {name: patella, mass: 0.01}\n  - {name: shank, mass: 1}\n");
    text = edited(text, "{name: patella_ty, motion", "{name: knee_angle, motion");
    text = edited(text, "coordinate: patella_ty\n", "coordinate: knee_angle\n");
    text = edited(text, "dependent: patella_ty\n", "dependent: patella_angle\n");
    const std::string error = errorOf(text);
    expectProblem(error, lineOf(text, "{name: shank, mass: 1}"),
                  "segment 'shank': duplicate name (first defined at line " + std::to_string(lineOf(text, "{name: shank")) + ")");
    expectProblem(error, lineOf(text, "{name: knee_angle, motion: translational"),
                  "coordinate 'knee_angle': duplicate name (first defined at line " +
                      std::to_string(lineOf(text, "{name: knee_angle")) + ")");
    expectProblem(error, lineOf(text, "- name: patella_ty_con"),
                  "coupling 'patella_ty_con': coordinate 'patella_angle' is already the dependent of coupling "
                  "'patella_angle_con'");
}

TEST_F(yaml_model, MarkerProblemsNameTheMarkerAndLine) {
    const std::string unknown = edited(kLeg, "{name: R.Shank, segment: shank", "{name: R.Shank, segment: shin");
    expectOnlyProblem(unknown, "{name: R.Shank", "marker 'R.Shank': unknown segment 'shin'");
    const std::string duplicate = edited(kLeg, "{name: R.Shank,", "{name: R.Thigh,");
    expectOnlyProblem(duplicate, "segment: shank, location: [0.01",
                      "marker 'R.Thigh': duplicate name (first defined at line " +
                          std::to_string(lineOf(duplicate, "{name: R.Thigh")) + ")");
    const std::string nan = edited(kLeg, "location: [0.01, -0.15, 0.05]", "location: [0.01, .nan, 0.05]");
    expectOnlyProblem(nan, "location: [0.01, .nan", "marker 'R.Shank': location[1]: must be a finite number, got .nan");
    const std::string huge = edited(kLeg, "location: [0.01, -0.15, 0.05]", "location: [0.01, -0.15, 1e999]");
    expectOnlyProblem(huge, "1e999", "marker 'R.Shank': location[2]: number out of the range of a double, got '1e999'");
    const std::string noLocation = edited(kLeg, "{name: R.Shank, segment: shank, location: [0.01, -0.15, 0.05]}",
                                          "{name: R.Shank, segment: shank}");
    expectOnlyProblem(noLocation, "{name: R.Shank", "marker 'R.Shank': missing required key 'location'");
    const std::string typo = edited(kLeg, "fixed: true}", "fixed: true, weight: 2}");
    expectOnlyProblem(typo, "weight: 2", "marker 'R.Thigh': unknown key 'weight' (expected one of: name, segment, location, fixed)");
    const std::string notFlag = edited(kLeg, "fixed: true}", "fixed: yes}");
    expectOnlyProblem(notFlag, "fixed: yes", "marker 'R.Thigh': fixed: expected true or false, got 'yes'");
    const std::string unnamed = edited(kLeg, "{name: R.Shank, segment", "{segment");
    expectOnlyProblem(unnamed, "{segment: shank, location: [0.01", "marker #2: missing required key 'name'");
}

TEST_F(yaml_model, AnOverlayAddsMarkersToTheModel) {
    // A skeleton from elsewhere (a URDF) gets its marker set from an overlay, as its muscles.
    const ModelSpec base = readModelFile(write(kLeg));
    const std::string overlay = write(
        "sinew_model: 1\nmarkers:\n  - {name: R.Knee, segment: shank, location: [0.0, 0.01, 0.05], fixed: true}\n"
        "  - {name: R.Shin, segment: shin, location: [0, 0, 0]}\n",
        "overlay.yaml");
    try {
        readMuscleOverlay(overlay, base);
        ADD_FAILURE() << "an unknown segment in an overlay was accepted";
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find(overlay + ":4: marker 'R.Shin': unknown segment 'shin'"), std::string::npos)
            << e.what();
    }
    write("sinew_model: 1\nmarkers:\n  - {name: R.Knee, segment: shank, location: [0.0, 0.01, 0.05], fixed: true}\n",
          "overlay.yaml");
    const ModelSpec spec = readMuscleOverlay(overlay, base);
    ASSERT_EQ(spec.markers.size(), 3u);
    EXPECT_EQ(spec.markers[2].name, "R.Knee");
    EXPECT_TRUE(spec.markers[2].fixed);
    EXPECT_EQ(spec.markers[2].where.file, overlay);
}

TEST_F(yaml_model, DuplicatePathPointNamesWithinAMuscle) {
    const std::string text = edited(kLeg, "{name: p3, segment", "{name: p1, segment");
    expectOnlyProblem(text, "{name: p1, segment: patella", "muscle 'quad' point 'p1': duplicate name");
}

TEST_F(yaml_model, CycleInTheJointTree) {
    const std::string text = edited(kLeg, "    parent: ground\n", "    parent: shank\n");
    expectOnlyProblem(text, "- name: hip", "joint 'hip': joints form a cycle that never reaches ground");
    EXPECT_NE(errorOf(text).find(": hip -> knee -> hip"), std::string::npos) << errorOf(text);
}

TEST_F(yaml_model, SegmentWithoutAJointAndChildOfTwo) {
    std::string text = edited(kLeg, "  - {name: patella, mass: 0.01}\n",
                              "  - {name: patella, mass: 0.01}\n  - {name: foot, mass: 1}\n");
    text = edited(text, "    child: patella\n", "    child: shank\n");
    const std::string error = errorOf(text);
    expectProblem(error, lineOf(text, "{name: patella"), "segment 'patella': is not the child of any joint");
    expectProblem(error, lineOf(text, "{name: foot"), "segment 'foot': is not the child of any joint");
    expectProblem(error, lineOf(text, "- name: patellofemoral"),
                  "joint 'patellofemoral': segment 'shank' is already the child of joint 'knee'");
}

TEST_F(yaml_model, UnknownFunctionKind) {
    const std::string text = edited(kLeg, "y: {type: constant, value: -0.05}", "y: {type: cubic, value: -0.05}");
    expectOnlyProblem(text, "{type: cubic",
                      "muscle 'ham' point 'h2': moving.y.type: unknown function type 'cubic' (known: constant, linear, "
                      "spline, multiplier, piecewise_linear, polynomial, natural_spline)");
}

TEST_F(yaml_model, RangeMinAboveMax) {
    const std::string text = edited(kLeg, "range: [-120, 0]}", "range: [0, -120]}");
    expectOnlyProblem(text, "range: [0, -120]", "coordinate 'knee_angle': range min must be <= max, got [0, -120] degrees");
    const std::string conditional = edited(kLeg, "range: [-120, -80]", "range: [-80, -120]");
    expectOnlyProblem(conditional, "range: [-80, -120]",
                      "muscle 'quad' point 'p2': active_when range min must be <= max, got [-80, -120] degrees");
}

TEST_F(yaml_model, DefaultOutsideAClampedRange) {
    const std::string text = edited(kLeg, "default: -10, range: [-120, 0]", "default: 10, range: [-120, 0]");
    expectOnlyProblem(text, "default: 10,",
                      "coordinate 'knee_angle': default 10 degrees is outside its clamped range [-120, 0] degrees");
}

TEST_F(yaml_model, MalformedYaml) {
    const std::string text = edited(kLeg, "name: tiny_leg\n", "name: tiny_leg: oops\n");
    const std::string error = errorOf(text);
    EXPECT_EQ(error, path("model.yaml") + ":" + std::to_string(lineOf(text, "tiny_leg: oops")) +
                         ": malformed YAML: illegal map value");
    const std::string unclosed = edited(kLeg, "location: [0, 0, 0]}", "location: [0, 0, 0}");
    expectProblem(errorOf(unclosed), lineOf(unclosed, "location: [0, 0, 0}"), "malformed YAML: ");
}

TEST_F(yaml_model, MissingFile) {
    const std::string missing = path("no_such_model.yaml");
    try {
        readModelFile(missing);
        FAIL() << "a missing file was read";
    } catch (const ModelError& e) {
        // No line: the problem is the file itself.
        EXPECT_EQ(std::string(e.what()), missing + ": cannot open model file (no such file or not readable)");
    }
    try {
        PluginRegistry::instance().importerFor(missing).read(missing);
        FAIL() << "a missing file was read";
    } catch (const ModelError& e) {
        EXPECT_EQ(std::string(e.what()), missing + ": cannot open model file");
    }
}

TEST_F(yaml_model, UnknownMuscleInAGroup) {
    const std::string text = edited(kLeg, "muscles: [quad]", "muscles: [quad, vasti]");
    expectOnlyProblem(text, "muscles: [quad, vasti]", "group 'knee_extensors': unknown muscle 'vasti'");
}

TEST_F(yaml_model, UnknownKey) {
    const std::string text = edited(kLeg, "{name: shank, mass: 3,", "{name: shank, masss: 3,");
    expectOnlyProblem(text, "masss: 3", "segment 'shank': unknown key 'masss' (expected one of: name, mass, mass_center");
    const std::string top = edited(kLeg, "gravity:", "gravty:");
    expectOnlyProblem(top, "gravty:", "unknown key 'gravty' (expected one of: sinew_model, name,");
    const std::string nested = edited(kLeg, "{type: linear, slope: 0.0002,", "{type: linear, slop: 0.0002,");
    const std::string error = errorOf(nested);
    const int line = lineOf(nested, "slop: 0.0002");
    expectProblem(error, line, "coupling 'patella_ty_con': function: unknown key 'slop' (expected one of: type, slope, intercept)");
    expectProblem(error, line, "coupling 'patella_ty_con': function: missing required key 'slope'");
}

TEST_F(yaml_model, BadDynamicsValuesNameTheKeyAndLine) {
    const std::string text = edited(kLeg, "joint_limit_transition: 10", "joint_limit_transition: -10");
    expectOnlyProblem(text, "dynamics:", "dynamics: joint_limit_transition must be > 0");
    const std::string unknown = edited(kLeg, "joint_damping: 0.05", "joint_dampng: 0.05");
    expectOnlyProblem(unknown, "dynamics:", "dynamics: unknown key 'joint_dampng'");
}

TEST_F(yaml_model, DuplicateKey) {
    const std::string text = edited(kLeg, "    max_contraction_velocity: 10\n",
                                    "    max_contraction_velocity: 10\n    model: thelen\n");
    expectOnlyProblem(text, "model: thelen", "muscle 'quad': duplicate key 'model'");
}

TEST_F(yaml_model, WrongTypesAreErrorsNotCrashes) {
    const std::pair<const char*, const char*> cases[] = {
        {"{name: shank, mass: 3,", "{name: shank, mass: heavy,"},
        {"{name: shank, mass: 3,", "{name: shank, mass: \"3\","},
        {"{name: shank, mass: 3,", "{name: shank, mass: [3],"},
        {"mass_center: [0, -0.17, 0]}", "mass_center: [0, -0.17]}"},
        {"clamped: false}", "clamped: no}"},
        {"    rigid_tendon: true\n", "    rigid_tendon: 1\n"},
        {"    parent: ground\n", "    parent: [ground]\n"},
        {"meshes: [thigh.vtp]", "meshes: thigh.vtp"},
        {"function: {type: spline, x: [0.4, 1, 1.6], y: [0, 1, 0]}", "function: 3"},
        {"tendon_slack_length: 0.35", "tendon_slack_length: {value: 0.35}"},
        {"segments:\n", "segments: 7\nfoo:\n"},
    };
    const char* expected[] = {"mass: expected a number, got 'heavy'",
                              "mass: expected a number, got quoted text '3'",
                              "mass: expected a number, got a list",
                              "mass_center: expected a list of 3 numbers, got 2 items",
                              "clamped: expected true or false, got 'no'",
                              "rigid_tendon: expected true or false, got '1'",
                              "parent: expected text, got a list",
                              "meshes: expected a list of names, got 'thigh.vtp'",
                              "function: expected a map, got '3'",
                              "tendon_slack_length: expected a number, got a map",
                              "segments: expected a list, got '7'"};
    for (size_t i = 0; i < std::size(cases); ++i) {
        const std::string text = edited(kLeg, cases[i].first, cases[i].second);
        const std::string error = errorOf(text);
        expectProblem(error, lineOf(text, cases[i].second), expected[i]);
    }
}

TEST_F(yaml_model, FormatVersionAndUnits) {
    const std::string noVersion = edited(kLeg, "sinew_model: 1\n", "");
    expectOnlyProblem(noVersion, "# A made-up", "missing required key 'sinew_model'");
    const std::string future = edited(kLeg, "sinew_model: 1\n", "sinew_model: 2\nnew_key: 1\n");
    expectOnlyProblem(future, "sinew_model: 2", "sinew_model: unsupported format version 2 (this Sinew reads 1)");
    const std::string grads = edited(kLeg, "angle: degrees", "angle: grads");
    expectOnlyProblem(grads, "angle: grads", "units: angle: expected degrees or radians, got 'grads'");
    const std::string mm = edited(kLeg, "length: meters", "length: millimeters");
    expectOnlyProblem(mm, "length: millimeters", "units: length: only meters is supported, got 'millimeters'");
    EXPECT_EQ(errorOf(""), path("model.yaml") + ":1: the file is empty; a model starts with 'sinew_model: 1'");
    expectOnlyProblem("- just\n- a list\n", "- just", "expected a map, got a list");
}

TEST_F(yaml_model, MovingPointWithALocationAndMissingKeys) {
    const std::string text = edited(kLeg, "        segment: shank\n", "        segment: shank\n        location: [0, 0, 0]\n");
    expectOnlyProblem(text, "        location: [0, 0, 0]", "muscle 'ham' point 'h2': location: a moving point has none");
    const std::string noSegment = edited(kLeg, "{name: h1, segment: thigh, location", "{name: h1, location");
    expectOnlyProblem(noSegment, "{name: h1, location", "muscle 'ham' point 'h1': missing required key 'segment'");
}

TEST_F(yaml_model, ReportsIndependentProblemsTogetherInLineOrder) {
    std::string text = edited(kLeg, "{name: shank, mass: 3,", "{name: shank, masss: 3,");
    text = edited(text, "tendon_slack_length: 0.35", "tendon_slack_length: -0.35");
    text = edited(text, "muscles: [quad]", "muscles: [quad, vasti]");
    const std::string error = errorOf(text);
    expectProblem(error, lineOf(text, "masss: 3"), "segment 'shank': unknown key 'masss'");
    expectProblem(error, lineOf(text, "tendon_slack_length: -0.35"), "muscle 'ham': tendon_slack_length must be > 0, got -0.35");
    expectProblem(error, lineOf(text, "vasti"), "group 'knee_extensors': unknown muscle 'vasti'");
    EXPECT_EQ(std::count(error.begin(), error.end(), '\n'), 2) << error;
    EXPECT_LT(error.find("masss"), error.find("tendon_slack_length")) << "not in line order:\n" << error;
}

// ---- validateModelSpec on specs built in code ---------------------------------------

ModelSpec codeModel() {
    ModelSpec s;
    s.segments.resize(2);
    s.segments[0].name = "a";
    s.segments[1].name = "b";
    s.joints.resize(2);
    s.joints[0].name = "ja";
    s.joints[0].parent = "ground";
    s.joints[0].child = "a";
    s.joints[1].name = "jb";
    s.joints[1].parent = "a";
    s.joints[1].child = "b";
    s.joints[1].coordinates.resize(2);
    s.joints[1].coordinates[0].name = "qb";
    s.joints[1].coordinates[1].name = "qc";
    s.joints[1].transform[0].coordinate = "qb";
    s.joints[1].transform[0].function = FunctionSpec::identity();
    s.muscles.resize(1);
    s.muscles[0].name = "m";
    s.muscles[0].parameters = {{"max_isometric_force", 1}, {"optimal_fiber_length", 0.1}, {"tendon_slack_length", 0.2}};
    s.muscles[0].path.resize(2);
    s.muscles[0].path[0] = {"p1", PathPointKind::Fixed, "a", {0, 0, 0}, "", 0, 0, {}, {}};
    s.muscles[0].path[1] = {"p2", PathPointKind::Fixed, "ground", {0, 0, 0}, "", 0, 0, {}, {}};
    return s;
}

std::string validationError(const ModelSpec& s) {
    try {
        validateModelSpec(s);
    } catch (const ModelError& e) {
        return e.what();
    }
    return "";
}

TEST(yaml_validation, AcceptsAGoodModelBuiltInCode) { EXPECT_NO_THROW(validateModelSpec(codeModel())); }

TEST(yaml_validation, ReportsWhatOnlyCodeCanGetWrong) {
    ModelSpec s = codeModel();
    s.segments.push_back({});
    s.segments.back().name = "ground";
    s.segments.back().where = {"code", 7};
    s.segments[1].mass = -1;
    s.muscles[0].parameters.erase("tendon_slack_length");
    s.muscles[0].parameters["stiffness"] = 3;
    s.muscles[0].model.clear();
    s.muscles[0].curves["active_force_length"].ref = "nowhere";
    s.joints[1].transform[1].function = FunctionSpec::multiplier(2, FunctionSpec::identity());
    s.joints[1].transform[1].function.inner.clear();
    s.joints[1].transform[2].axis = {0, 0, 0};
    s.couplings.resize(2);
    s.couplings[0] = {"c1", "qc", "qb", FunctionSpec::identity(), {}};
    s.couplings[1] = {"c2", "qb", "qc", FunctionSpec::identity(), {}};
    const std::string e = validationError(s);
    for (const char* fragment :
         {"code:7: segment 'ground': 'ground' is the reserved name of the fixed frame",
          "segment 'b': mass must be >= 0, got -1", "muscle 'm': missing required parameter 'tendon_slack_length'",
          "muscle 'm': unknown parameter 'stiffness' (known: max_isometric_force,", "muscle 'm': model is empty",
          "muscle 'm': curve 'active_force_length': unknown model curve 'nowhere'",
          "joint 'jb': rotation2 function: multiplier needs exactly one inner function, got 0",
          "joint 'jb': rotation3: axis must be finite and non-zero, got [0, 0, 0]",
          "coupling 'c1': independent coordinate 'qb' is itself the dependent of coupling 'c2'"})
        EXPECT_NE(e.find(fragment), std::string::npos) << "missing \"" << fragment << "\" in:\n" << e;
}

TEST(yaml_validation, ChecksReferencesOfJointsAndCouplings) {
    ModelSpec s = codeModel();
    s.joints[0].parent = "nowhere";
    s.joints[1].child = "ground";
    s.joints[1].transform[3].coordinate = "qz";
    s.couplings.push_back({"self", "qb", "qb", FunctionSpec::identity(), {}});
    s.landmarks.push_back({"l", "c", {0, 0, 0}, {}});
    s.groups.push_back({"g", {"m", "m"}, {}});
    const std::string e = validationError(s);
    for (const char* fragment :
         {"joint 'ja': unknown parent segment 'nowhere'", "joint 'jb': child cannot be ground",
          "segment 'b': is not the child of any joint", "joint 'jb': translation1: unknown coordinate 'qz'",
          "coupling 'self': dependent and independent are the same coordinate 'qb'",
          "landmark 'l': unknown segment 'c'", "group 'g': lists muscle 'm' twice"})
        EXPECT_NE(e.find(fragment), std::string::npos) << "missing \"" << fragment << "\" in:\n" << e;
}

TEST(yaml_validation, ChecksMarkers) {
    ModelSpec s = codeModel();
    s.markers.push_back({"m1", "a", {0, 0, 0}, false, {"code", 3}});
    s.markers.push_back({"m1", "b", {0, 0, 0}, true, {"code", 4}});
    s.markers.push_back({"m2", "nowhere", {0, 0, 0}, false, {"code", 5}});
    s.markers.push_back({"m3", "b", {0, std::nan(""), INFINITY}, false, {"code", 6}});
    s.markers.push_back({"", "ground", {0, 0, 0}, false, {"code", 7}});
    const std::string e = validationError(s);
    for (const char* fragment :
         {"code:4: marker 'm1': duplicate name (first defined at line 3)", "code:5: marker 'm2': unknown segment 'nowhere'",
          "code:6: marker 'm3': location must be finite, got [0, nan, inf]", "code:7: marker #5: name is empty"})
        EXPECT_NE(e.find(fragment), std::string::npos) << "missing \"" << fragment << "\" in:\n" << e;
    EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 3) << e;
    s.markers.resize(1);
    s.markers.push_back({"m2", "ground", {0, 0, 0}, true, {}});
    EXPECT_NO_THROW(validateModelSpec(s));
}

// ---- writing ---------------------------------------------------------------------

TEST_F(yaml_model, RoundTripIsExact) {
    const ModelSpec original = readModelFile(write(kLeg));
    const std::string first = path("first.yaml"), second = path("second.yaml");
    writeModelFile(original, first);
    const ModelSpec reread = readModelFile(first);
    same(original, reread);
    writeModelFile(reread, second);
    EXPECT_EQ(slurp(first), slurp(second));

    const std::string text = slurp(first);
    EXPECT_EQ(text.rfind("# Sinew model, format version 1", 0), 0u) << text;
    EXPECT_NE(text.find("units: {angle: degrees, length: meters"), std::string::npos) << text;
    EXPECT_NE(text.find("range: [-120, 0]"), std::string::npos) << text;
    EXPECT_NE(text.find("mass_center: [0, -0.2, 0]"), std::string::npos) << text;
    EXPECT_NE(text.find("pennation_angle: 5\n"), std::string::npos) << text;
    EXPECT_NE(text.find("rigid_tendon: true\n"), std::string::npos) << text;
    EXPECT_NE(text.find("rigid_tendon: false\n"), std::string::npos) << text;
    EXPECT_NE(text.find("translation3: {axis: [0, 0, 1], function: {type: constant, value: 0}}"), std::string::npos)
        << text;
    EXPECT_NE(text.find("  - {name: R.Thigh, segment: thigh, location: [0.02, -0.2, 0.06], fixed: true}\n"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("  - {name: R.Shank, segment: shank, location: [0.01, -0.15, 0.05], fixed: false}\n"),
              std::string::npos)
        << text;
}

TEST_F(yaml_model, ModelsWithoutMarkersAreWrittenWithoutTheKey) {
    const std::string none = edited(kLeg, "markers:\n", "");
    const std::string text = edited(none, "  - {name: R.Thigh, segment: thigh, location: [0.02, -0.2, 0.06], fixed: true}\n"
                                          "  - {name: R.Shank, segment: shank, location: [0.01, -0.15, 0.05]}\n", "");
    const ModelSpec spec = readModelFile(write(text));
    EXPECT_TRUE(spec.markers.empty());
    writeModelFile(spec, path("out.yaml"));
    EXPECT_EQ(slurp(path("out.yaml")).find("markers"), std::string::npos);
}

TEST_F(yaml_model, RoundTripKeepsAwkwardValues) {
    std::string text = edited(kLeg, "credits: \"made up: for tests\"", "credits: \"line one\\nsays \\\"hi\\\"\\t\\\\ \"");
    text = edited(text, "{name: patella, mass: 0.01}", "{name: \"true\", mass: 0.1}");
    text = edited(text, "child: patella", "child: \"true\"");
    text = edited(text, "{name: p3, segment: patella", "{name: p3, segment: \"true\"");
    text = edited(text, "default: -10,", "default: -57.29577951308232,");  // one radian, nearly
    text = edited(text, "pennation_angle: 5", "pennation_angle: 0.1234567890123456789");
    text = edited(text, "{name: knee_center, segment: shank, location: [0, 0, 0]}",
                  "{name: \"12\", segment: shank, location: [1e-300, -0.0, 123456789012345678]}");
    const ModelSpec original = readModelFile(write(text));
    EXPECT_EQ(original.credits, "line one\nsays \"hi\"\t\\ ");
    const std::string first = path("first.yaml"), second = path("second.yaml");
    writeModelFile(original, first);
    const ModelSpec reread = readModelFile(first);
    same(original, reread);
    writeModelFile(reread, second);
    EXPECT_EQ(slurp(first), slurp(second));
    EXPECT_TRUE(std::signbit(reread.landmarks[0].location[1]));
}

// Radian values set in code need not be d * pi/180 for any double d; the
// writer then gives the nearest that is, and stays with it.
TEST_F(yaml_model, RoundTripOfRadiansSetInCodeIsWithinAnUlpAndStable) {
    ModelSpec spec = codeModel();
    FunctionSpec& f = spec.joints[1].transform[1].function;
    spec.joints[1].transform[1].coordinate = "qb";
    f.kind = FunctionKind::Spline;
    for (int i = 0; i < 64; ++i) {
        f.x.push_back(-2.0944 + 0.0654321 * i);
        f.y.push_back(0.001 * i * i);
    }
    const std::string first = path("first.yaml"), second = path("second.yaml");
    writeModelFile(spec, first);
    const ModelSpec reread = readModelFile(first);
    const std::vector<double>& x = reread.joints[1].transform[1].function.x;
    ASSERT_EQ(x.size(), f.x.size());
    for (size_t i = 0; i < x.size(); ++i) {
        EXPECT_LE(std::fabs(x[i] - f.x[i]), std::fabs(std::nextafter(f.x[i], 0.0) - f.x[i])) << i;
        // rotation2's values are angles too, so y must also survive within an ulp.
        const double y = reread.joints[1].transform[1].function.y[i];
        EXPECT_LE(std::fabs(y - f.y[i]), std::fabs(std::nextafter(f.y[i], 1.0) - f.y[i])) << i;
    }
    writeModelFile(reread, second);
    EXPECT_EQ(slurp(first), slurp(second));
    same(reread, readModelFile(second));
}

TEST_F(yaml_model, RoundTripOfTheDelp1990Model) {
    const std::string delp = std::string(SINEW_MODELS_DIR) + "/delp1990/model.yaml";
    if (!std::filesystem::exists(delp)) GTEST_SKIP() << delp << " does not exist yet";
    const ModelSpec original = readModelFile(delp);
    const std::string first = path("first.yaml"), second = path("second.yaml");
    writeModelFile(original, first);
    const ModelSpec reread = readModelFile(first);
    same(original, reread);
    writeModelFile(reread, second);
    EXPECT_EQ(slurp(first), slurp(second));
}

// ---- hostile and broken files: each is refused with its line, none crashes ------------

TEST_F(yaml_model, SkeletonThatNamesTheFileItselfIsRefused) {
    // Read with its own importer, it used to recurse until the stack overflowed (signal 11).
    const std::string text = "sinew_model: 1\nskeleton: model.yaml\n";
    expectOnlyProblem(text, "skeleton:", "skeleton: 'model.yaml' is this file itself");
    const std::string viaFolder = "sinew_model: 1\nskeleton: .\n";  // a folder means its model.yaml
    expectOnlyProblem(viaFolder, "skeleton:", "skeleton: '.' is this file itself");
}

TEST_F(yaml_model, SkeletonsThatNameEachOtherAreRefused) {
    write("sinew_model: 1\n# b\nskeleton: model.yaml\n", "b.yaml");
    const std::string text = "sinew_model: 1\nskeleton: b.yaml\n";
    const std::string error = errorOf(text);
    expectProblem(error, 2, "skeleton: 'b.yaml' cannot be read:");
    EXPECT_NE(error.find(path("b.yaml") + ":3: skeleton: 'model.yaml' is already being read: skeletons would name "
                                          "each other forever (" + path("model.yaml") + " -> " + path("b.yaml") +
                         " -> " + path("model.yaml") + ")"),
              std::string::npos)
        << error;
}

TEST_F(yaml_model, SecondDocumentIsAnError) {
    const std::string text = std::string(kLeg) + "---\nname: another\n";
    expectOnlyProblem(text, "---", "a second YAML document (after '---'); a model file holds one document");
    // Even an empty one: a stray '---' at the end is not what anybody meant either.
    expectOnlyProblem(std::string(kLeg) + "---\n", "---", "a second YAML document");
    // A document start before the only document is fine.
    EXPECT_NO_THROW(readModelFile(write("---\n" + std::string(kLeg))));
}

TEST_F(yaml_model, NamesWithControlCharactersAreRefused) {
    // A NUL in an escape used to reach the spec, where C strings cut the name short.
    const std::string nul = edited(kLeg, "{name: knee_center,", "{name: \"knee\\0center\",");
    expectOnlyProblem(nul, "knee\\0center", "landmark 'knee\\x00center': name: text contains a NUL character (\\0)");
    const std::string bell = edited(kLeg, "{name: knee_center,", "{name: \"knee\\acenter\",");
    expectOnlyProblem(bell, "knee\\acenter", "landmark 'knee\\x07center': name contains a control character (0x07)");
    const std::string tab = edited(kLeg, "  - name: ham\n", "  - name: \"ham\\tstring\"\n");
    expectOnlyProblem(tab, "ham\\tstring", "name contains a control character (0x09)");
    const std::string mesh = edited(kLeg, "meshes: [thigh.vtp]", "meshes: [\"thigh\\e.vtp\"]");
    expectOnlyProblem(mesh, "thigh\\e.vtp", "segment 'thigh': a mesh file name contains a control character (0x1B)");
}

TEST_F(yaml_model, BytesThatAreNotTextAreRefusedNotMangled) {
    // yaml-cpp read "kn<NUL>ee" as "kn<ESC>e": the name changed without a word.
    std::string raw = edited(kLeg, "{name: knee_center,", std::string("{name: knee\0center,", 19));
    expectOnlyProblem(raw, std::string("knee\0center", 11), "a NUL byte in the file; a model file is text");
    raw = edited(kLeg, "credits: \"made up: for tests\"", "credits: \"made up:\x01 for tests\"");
    expectOnlyProblem(raw, "made up:", "a control character (byte 0x01) in the file");
    EXPECT_EQ(errorOf(std::string("\xFF\xFEs\0i\0", 6)), path("model.yaml") + ":1: the file is UTF-16 or UTF-32 text; a model file is UTF-8 (save it as UTF-8)");
    // Tabs in comments and a UTF-8 byte order mark are text.
    EXPECT_NO_THROW(readModelFile(write("\xEF\xBB\xBF# a\tcomment\n" + std::string(kLeg))));
}

TEST_F(yaml_model, NonFiniteAndOutOfRangeNumbersNameTheirLine) {
    // Every number of the format must be finite; each is refused on its own line,
    // also where its element starts on an earlier one.
    const std::pair<const char*, const char*> cases[] = {
        {"gravity: [0, -9.81, 0]", "gravity: [0, .inf, 0]"},
        {"joint_limit_stiffness: 2,", "joint_limit_stiffness: .nan,"},
        {"{name: shank, mass: 3,", "{name: shank, mass: -.inf,"},
        {"inertia: [0.1, 0.02, 0.1, 0, 0, 0]", "inertia: [0.1, 0.02, .Inf, 0, 0, 0]"},
        {"frame_in_parent: {translation: [0, 0.9, 0]", "frame_in_parent: {translation: [0, 1e999, 0]"},
        {"default: -10, range: [-120, 0]", "default: -10, range: [-120, .NaN]"},
        {"rotation1: {axis: [0, 0, 1], coordinate: hip_flexion}", "rotation1: {axis: [0, .inf, 1], coordinate: hip_flexion}"},
        {"slope: 0.0001, intercept: 0.002", "slope: 1e307, intercept: 0.002"},  // finite in degrees, not per radian
        {"y: [-0.01, -0.005, 0]", "y: [-0.01, -1e400, 0]"},
        {"{type: multiplier, scale: -1,", "{type: multiplier, scale: .inf,"},
        {"tendon_slack_length: 0.3\n", "tendon_slack_length: .inf\n"},
        {"{name: p1, segment: thigh, location: [0.03, -0.1, 0]}", "{name: p1, segment: thigh, location: [0.03, -.inf, 0]}"},
        {"range: [-120, -80]", "range: [-120, .inf]"},
        {"y: {type: constant, value: -0.05}", "y: {type: constant, value: .nan}"},
        {"location: [0, 0, 0]}\ngroups", "location: [0, 0, 1e-400]}\ngroups"},
    };
    const char* expected[] = {
        "gravity[1]: must be a finite number, got .inf",
        "dynamics: joint_limit_stiffness: must be a finite number, got .nan",
        "segment 'shank': mass: must be a finite number, got -.inf",
        "segment 'thigh': inertia[2]: must be a finite number, got .Inf",
        "joint 'hip': frame_in_parent.translation[1]: number out of the range of a double, got '1e999'",
        "coordinate 'knee_angle': range[1]: must be a finite number, got .NaN",
        "joint 'hip': rotation1.axis[1]: must be a finite number, got .inf",
        "joint 'knee': translation1.function.slope: number out of range: 1e307 in SI units is infinite",
        "joint 'knee': translation2.function.y[1]: number out of the range of a double, got '-1e400'",
        "joint 'patellofemoral': translation2.function.scale: must be a finite number, got .inf",
        "muscle 'quad': tendon_slack_length: must be a finite number, got .inf",
        "muscle 'quad' point 'p1': location[1]: must be a finite number, got -.inf",
        "muscle 'quad' point 'p2': active_when.range[1]: must be a finite number, got .inf",
        "muscle 'ham' point 'h2': moving.y.value: must be a finite number, got .nan",
        "landmark 'knee_center': location[2]: number out of the range of a double, got '1e-400'",
    };
    for (size_t i = 0; i < std::size(cases); ++i) {
        const std::string text = edited(kLeg, cases[i].first, cases[i].second);
        expectOnlyProblem(text, cases[i].second, expected[i]);
    }
}

TEST_F(yaml_model, WholeNumbersOutOfRangeAreRefusedNotCast) {
    // Converting 1e300 to int is undefined behaviour; the reader compares first.
    const std::string degree = edited(kLeg, "function: {type: spline, x: [0.4, 1, 1.6], y: [0, 1, 0]}",
                                      "function: {type: natural_spline, degree: 1e300, x: [0.4, 1, 1.6], y: [0, 1, 0]}");
    expectOnlyProblem(degree, "degree: 1e300", "curve 'active_fl': function: natural spline degree must be 1, 3, 5 or 7");
}

TEST_F(yaml_model, AliasesAreReadButCannotExplode) {
    // Sharing a value is fine.
    std::string text = edited(kLeg, "gravity: [0, -9.81, 0]", "gravity: &down [0, -9.81, 0]");
    text = edited(text, "{name: knee_center, segment: shank, location: [0, 0, 0]}",
                  "{name: knee_center, segment: shank, location: *down}");
    EXPECT_EQ(readModelFile(write(text)).landmarks[0].location[1], -9.81);

    // "Billion laughs": 9 levels of 10 aliases each would be 10^9 landmarks from 1 KB.
    std::string bomb = std::string(kLeg) + "bomb:\n  - &l0 {name: x, segment: shank, location: [0, 0, 0]}\n";
    for (int level = 1; level <= 9; ++level) {
        bomb += "  - &l" + std::to_string(level) + " [";
        for (int k = 0; k < 10; ++k) bomb += std::string(k ? ", " : "") + "*l" + std::to_string(level - 1);
        bomb += "]\n";
    }
    const std::string error = errorOf(bomb);
    EXPECT_NE(error.find(": aliases expand the file "), std::string::npos) << error;
    EXPECT_EQ(std::count(error.begin(), error.end(), '\n'), 0) << error;

    // Nor through text: a 100 kB name given to 1000 landmarks would be 100 MB of names.
    const std::string names = edited(kLeg, "landmarks:\n", "landmarks:\n" + [] {
        std::string list = "  - {name: &long " + std::string(100000, 'x') + ", segment: shank, location: [0, 0, 0]}\n";
        for (int i = 0; i < 1000; ++i) list += "  - {name: *long, segment: shank, location: [0, 0, 0]}\n";
        return list;
    }());
    const std::string copies = errorOf(names);
    EXPECT_NE(copies.find(": aliases expand the file "), std::string::npos) << copies.substr(0, 300);

    // An alias inside the node it names would be an infinite multiplier chain.
    const std::string cycle = edited(kLeg, "function: {type: linear, slope: 0.0002, intercept: -0.02}",
                                     "function: &f {type: multiplier, scale: 1, function: *f}");
    expectOnlyProblem(cycle, "*f}", "an alias inside the node its anchor names: the YAML would be infinite");
}

TEST_F(yaml_model, DeepNestingIsRefusedBeforeItReachesTheStack) {
    const std::string flow = edited(kLeg, "gravity: [0, -9.81, 0]",
                                    "gravity: " + std::string(200000, '[') + std::string(200000, ']'));
    expectOnlyProblem(flow, "gravity: [[[", "lists and maps nested more than 100 deep");
    // Aliases cannot stack nodes deeper than that either: each level here nests 60 deep.
    std::string aliased = std::string(kLeg) + "deep:\n  - &d0 " + std::string(60, '[') + std::string(60, ']') + "\n";
    aliased += "  - &d1 " + std::string(59, '[') + "*d0" + std::string(59, ']') + "\n";
    expectOnlyProblem(aliased, "*d0", "lists and maps nested more than 100 deep (through an alias)");
    std::string block = edited(kLeg, "groups:\n", "groups:\n  ");
    for (int i = 0; i < 20000; ++i) block.insert(block.find("groups:\n") + 10, "- ");
    const std::string error = errorOf(block);
    EXPECT_NE(error.find(": lists and maps nested more than 100 deep"), std::string::npos) << error;
}

TEST_F(yaml_model, MillionsOfProblemsAreCountedNotKept) {
    // 50000 landmarks on an unknown segment: the report keeps the first 50 in line
    // order and counts the others, instead of holding and printing every one.
    std::string text = edited(kLeg, "landmarks:\n", "");
    text = edited(text, "  - {name: knee_center, segment: shank, location: [0, 0, 0]}\n", "");
    text += "landmarks:\n";
    const int first = static_cast<int>(std::count(text.begin(), text.end(), '\n')) + 1;
    constexpr int kLandmarks = 50000;
    for (int i = 0; i < kLandmarks; ++i) text += "  - {name: l" + std::to_string(i) + ", segment: femur, location: [0, 0, 0]}\n";
    const std::string file = write(text);
    try {
        readModelFile(file);
        FAIL() << "the model was accepted";
    } catch (const ModelError& e) {
        ASSERT_EQ(e.diagnostics().size(), kMaxReportedProblems);
        EXPECT_EQ(e.count(), static_cast<size_t>(kLandmarks));
        for (size_t i = 0; i < e.diagnostics().size(); ++i) {
            EXPECT_EQ(e.diagnostics()[i].where.line, first + static_cast<int>(i));
            EXPECT_EQ(e.diagnostics()[i].message, "unknown segment 'femur'");
        }
        const std::string what = e.what();
        EXPECT_EQ(std::count(what.begin(), what.end(), '\n'), 50);
        EXPECT_NE(what.find("\n... and 49950 more problems (only the first 50 are shown)"), std::string::npos)
            << what.substr(what.size() - 200);
    }
}

TEST_F(yaml_model, DuplicateKeysAreFoundInLargeMaps) {
    // A muscle's curves may have any keys: 100000 of them, the last a repeat of the
    // first, once cost 5e9 key comparisons; now one look-up each.
    std::string curves = "    curves:\n";
    for (int i = 0; i < 100000; ++i) curves += "      c" + std::to_string(i) + ": active_fl\n";
    curves += "      c0: active_fl\n";
    const std::string text = edited(kLeg, "    curves:\n", curves);
    const std::string error = errorOf(text);
    expectProblem(error, lineOf(text, "      active_force_length: active_fl") - 1,
                  "muscle 'quad': curves: duplicate key 'c0'");
}

TEST(yaml_validation, ReportsAreCapped) {
    Diagnostic d;
    d.where = {"m.yaml", 3};
    d.element = "segment 'a'";
    d.message = "mass must be finite";
    const std::vector<Diagnostic> many(60, d);
    const ModelError e(many, 5);
    EXPECT_EQ(e.diagnostics().size(), kMaxReportedProblems);
    EXPECT_EQ(e.unreported(), 15u);
    EXPECT_EQ(e.count(), 65u);
    const std::string what = e.what();
    EXPECT_EQ(what.substr(what.rfind('\n') + 1), "... and 15 more problems (only the first 50 are shown)");
    DiagnosticList list;
    for (int i = 0; i < 1000; ++i) list.add({"m.yaml", i + 1}, "", "bad");
    EXPECT_EQ(list.size(), 1000u);
    try {
        list.throwIfAny();
        FAIL() << "nothing thrown";
    } catch (const ModelError& thrown) {
        EXPECT_EQ(thrown.diagnostics().size(), kMaxReportedProblems);
        EXPECT_EQ(thrown.diagnostics().back().where.line, 50);
        EXPECT_EQ(thrown.count(), 1000u);
    }
    const SourceLocation where{"m.yaml", 1};
    const ModelError one(where, "", "bad");
    EXPECT_EQ(std::string(one.what()), "m.yaml:1: bad");
}

TEST_F(yaml_model, WriteIsAtomic) {
    const ModelSpec spec = readModelFile(write(kLeg));
    EXPECT_THROW(writeModelFile(spec, path("no_such_folder/model.yaml")), std::runtime_error);
    for (const auto& entry : std::filesystem::directory_iterator(dir_))
        EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
}

}  // namespace
}  // namespace sinew

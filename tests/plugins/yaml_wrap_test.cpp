// Wrap surfaces and natural splines in the native format (plugins/yaml): read,
// written back the same, and bad input located by line.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "model/model.h"
#include "path/geometry_workspace.h"
#include "plugin/registry.h"
#include "spec/model_error.h"
#include "support/command.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

const char* const kModel = R"(sinew_model: 1
name: pulley
segments:
  - {name: arm, mass: 1, inertia: [0.01, 0.01, 0.01, 0, 0, 0]}
joints:
  - name: pin
    parent: ground
    child: arm
    coordinates: [{name: q, motion: rotational, range: [-90, 90]}]
    spatial_transform:
      rotation1: {axis: [0, 0, 1], coordinate: q}
      translation2: {axis: [0, 1, 0], coordinate: q, function: {type: natural_spline, degree: 3, x: [-90, 0, 45, 90], y: [0, 0.01, 0.005, 0]}}
wrap_surfaces:
  - {name: drum, type: cylinder, segment: arm, frame: {translation: [0, 0, 0], orientation: [0, 0, 10]}, radius: 0.05, length: 0.1, quadrant: +y}
  - {name: ball, type: sphere, segment: ground, radius: 0.02}
muscles:
  - name: cable
    max_isometric_force: 100
    optimal_fiber_length: 0.1
    tendon_slack_length: 0.2
    path:
      - {name: o, segment: ground, location: [-0.4, 0, 0]}
      - {name: i, segment: arm, location: [0.2, 0, 0]}
    wraps: [{surface: drum, range: [-1, -1]}, {surface: ball, range: [1, 2]}]
)";

class yaml_wrap : public ::testing::Test {
protected:
    void SetUp() override { loadBuildPlugins(); }
    std::string write(const std::string& text, const std::string& name = "model.yaml") {
        if (dir_.empty()) dir_ = tempDir();
        std::ofstream(dir_ + "/" + name) << text;
        return dir_ + "/" + name;
    }
    std::string errorOf(const std::string& text) { return modelErrorOf(write(text)); }
    std::string dir_;
};

std::string edited(std::string text, const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
}

TEST_F(yaml_wrap, ReadsAndWritesBackTheSame) {
    const ModelSpec spec = readModelFile(write(kModel));
    ASSERT_EQ(spec.wrapSurfaces.size(), 2u);
    EXPECT_EQ(spec.wrapSurfaces[0].quadrant, "+y");
    EXPECT_DOUBLE_EQ(spec.wrapSurfaces[0].frame.orientation[2], 10 * M_PI / 180);
    EXPECT_EQ(spec.wrapSurfaces[1].kind, WrapSurfaceKind::Sphere);
    ASSERT_EQ(spec.muscles[0].wraps.size(), 2u);
    EXPECT_EQ(spec.muscles[0].wraps[1].rangeEnd, 2);
    EXPECT_EQ(spec.joints[0].transform[4].function.kind, FunctionKind::NaturalSpline);
    EXPECT_EQ(spec.joints[0].transform[4].function.degree, 3);
    const std::string once = dir_ + "/once.yaml", twice = dir_ + "/twice.yaml";
    writeModelFile(spec, once);
    writeModelFile(readModelFile(once), twice);
    EXPECT_EQ(slurp(once), slurp(twice));
    const ModelSpec back = readModelFile(once);
    EXPECT_EQ(back.wrapSurfaces[0].frame.orientation, spec.wrapSurfaces[0].frame.orientation);
    EXPECT_EQ(back.joints[0].transform[4].function.x, spec.joints[0].transform[4].function.x);
}

TEST_F(yaml_wrap, EllipsoidsAndToriRoundTripWithTheSameLengths) {
    std::string text = edited(kModel, "type: sphere, segment: ground, radius: 0.02",
                              "type: ellipsoid, segment: ground, dimensions: [0.05, 0.03, 0.02], quadrant: -y");
    text = edited(text, "type: cylinder, segment: arm, frame: {translation: [0, 0, 0], orientation: [0, 0, 10]}, radius: 0.05, length: 0.1, quadrant: +y",
                  "type: torus, segment: arm, frame: {translation: [0.1, 0, 0], orientation: [0, 90, 0]}, inner_radius: 0.01, outer_radius: 0.04");
    const ModelSpec spec = readModelFile(write(text));
    ASSERT_EQ(spec.wrapSurfaces.size(), 2u);
    EXPECT_EQ(spec.wrapSurfaces[0].kind, WrapSurfaceKind::Torus);
    EXPECT_EQ(spec.wrapSurfaces[0].outerRadius, 0.04);
    EXPECT_EQ(spec.wrapSurfaces[1].kind, WrapSurfaceKind::Ellipsoid);
    EXPECT_EQ(spec.wrapSurfaces[1].dimensions[1], 0.03);
    const std::string once = dir_ + "/once.yaml", twice = dir_ + "/twice.yaml";
    writeModelFile(spec, once);
    EXPECT_NE(slurp(once).find("type: ellipsoid"), std::string::npos);
    EXPECT_NE(slurp(once).find("inner_radius: 0.01"), std::string::npos);
    const ModelSpec back = readModelFile(once);
    writeModelFile(back, twice);
    EXPECT_EQ(slurp(once), slurp(twice));
    // The same lengths over a sweep, some of them wrapped.
    const Model a(spec), b(back);
    ModelSpec straight = spec;
    straight.muscles[0].wraps.clear();
    const Model c(straight);
    GeometryWorkspace wa(a), wb(b), wc(c);
    int wrapped = 0;
    for (int i = 0; i <= 40; ++i) {
        const std::vector<double> q = {-1.5 + 3.0 * i / 40};
        wa.setPose(q);
        wb.setPose(q);
        wc.setPose(q);
        EXPECT_EQ(wa.length(0), wb.length(0)) << q[0];
        wrapped += wa.length(0) > wc.length(0) + 1e-6;
    }
    EXPECT_GT(wrapped, 0);
}

TEST_F(yaml_wrap, BadWrapsAreLocated) {
    const std::string badType = edited(kModel, "type: sphere", "type: cone");
    EXPECT_NE(errorOf(badType).find(
                  "model.yaml:15: wrap surface 'ball': type: expected cylinder, sphere, ellipsoid or torus, got 'cone'"),
              std::string::npos)
        << errorOf(badType);
    // Another type's dimensions, and a torus whose ring is not wider than its tube.
    const std::string otherKey = edited(kModel, "radius: 0.02}", "radius: 0.02, dimensions: [1, 2, 3]}");
    EXPECT_NE(errorOf(otherKey).find("model.yaml:15: wrap surface 'ball': dimensions: a sphere has none"),
              std::string::npos)
        << errorOf(otherKey);
    const std::string thin =
        edited(kModel, "type: sphere, segment: ground, radius: 0.02",
               "type: torus, segment: ground, inner_radius: 0.02, outer_radius: 0.01");
    EXPECT_NE(errorOf(thin).find("wrap surface 'ball': outer_radius must be > inner_radius"), std::string::npos)
        << errorOf(thin);
    const std::string flat = edited(kModel, "type: sphere, segment: ground, radius: 0.02",
                                    "type: ellipsoid, segment: ground, dimensions: [0.02, 0, 0.01]");
    EXPECT_NE(errorOf(flat).find("wrap surface 'ball': dimensions: the y radius must be > 0, got 0"),
              std::string::npos)
        << errorOf(flat);
    const std::string noLength = edited(kModel, ", length: 0.1", "");
    EXPECT_NE(errorOf(noLength).find("model.yaml:14: wrap surface 'drum': missing required key 'length'"),
              std::string::npos)
        << errorOf(noLength);
    const std::string quadrant = edited(kModel, "quadrant: +y", "quadrant: up");
    EXPECT_NE(errorOf(quadrant).find("model.yaml:14: wrap surface 'drum': quadrant must be all, +x"), std::string::npos)
        << errorOf(quadrant);
    const std::string unknown = edited(kModel, "{surface: ball", "{surface: bell");
    EXPECT_NE(errorOf(unknown).find("model.yaml:24: muscle 'cable': wraps over unknown wrap surface 'bell'"),
              std::string::npos)
        << errorOf(unknown);
    const std::string range = edited(kModel, "range: [1, 2]", "range: [1, 3]");
    EXPECT_NE(errorOf(range).find("wrap over 'ball': range [1, 3] must be 1-based point indices"), std::string::npos)
        << errorOf(range);
    const std::string degree = edited(kModel, "degree: 3", "degree: 4");
    EXPECT_NE(errorOf(degree).find("natural spline degree must be 1, 3, 5 or 7"), std::string::npos) << errorOf(degree);
}

}  // namespace
}  // namespace sinew::test

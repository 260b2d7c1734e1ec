// Wrap surfaces and natural splines in the native format (plugins/yaml): read,
// written back the same, and bad input located by line.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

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

TEST_F(yaml_wrap, BadWrapsAreLocated) {
    const std::string badType = edited(kModel, "type: sphere", "type: torus");
    EXPECT_NE(errorOf(badType).find("model.yaml:15: wrap surface 'ball': type: expected cylinder or sphere, got 'torus'"),
              std::string::npos)
        << errorOf(badType);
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

// OpenSim's ScaleTool setup and marker-set files (plugins/osim/setup): both
// layouts read alike, file names relative to the setup, and every malformed
// value refused with its file and line. The parser tests write the bad file
// inline and assert on the message (STYLE.md, Tests).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "scaling/scale_setup.h"
#include "spec/model_error.h"
#include "support/command.h"

namespace sinew::test {
namespace {

std::string writeFile(const std::string& dir, const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
}

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const ModelError& e) {
        return e.what();
    }
    return "(no error)";
}

// A 4.x setup (Version 40000), each element on its own line.
const char* kSetup4 = R"(<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
<ScaleTool name="subject02">
<mass>61.5</mass>
<GenericModelMaker>
<model_file>generic.osim</model_file>
<marker_set_file>Unassigned</marker_set_file>
</GenericModelMaker>
<ModelScaler>
<apply>true</apply>
<scaling_order> manualScale measurements</scaling_order>
<MeasurementSet>
<objects>
<Measurement name="thigh">
<apply>true</apply>
<MarkerPairSet><objects>
<MarkerPair><markers> A B</markers></MarkerPair>
</objects></MarkerPairSet>
<BodyScaleSet><objects>
<BodyScale name="femur_r"><axes> Y</axes></BodyScale>
</objects></BodyScaleSet>
</Measurement>
</objects>
</MeasurementSet>
<ScaleSet><objects>
<Scale><scales> 1.1 1.2 1.3</scales><segment>tibia_r</segment><apply>false</apply></Scale>
</objects></ScaleSet>
<marker_file>trials/static.trc</marker_file>
<time_range> 0.5 1.5</time_range>
<preserve_mass_distribution>true</preserve_mass_distribution>
<output_scale_file>factors.xml</output_scale_file>
</ModelScaler>
<MarkerPlacer>
<apply>true</apply>
<IKTaskSet><objects>
<IKMarkerTask name="A"><apply>true</apply><weight>10</weight></IKMarkerTask>
<IKCoordinateTask name="knee_angle_r"><apply>true</apply><weight>5</weight><value_type>manual_value</value_type><value>-0.1</value></IKCoordinateTask>
</objects></IKTaskSet>
<marker_file>/abs/static.trc</marker_file>
<time_range> 1 1.1</time_range>
<max_marker_movement> 0.02</max_marker_movement>
</MarkerPlacer>
</ScaleTool>
</OpenSimDocument>
)";

TEST(OsimSetup, ReadsThe4xLayoutWithPathsRelativeToTheSetup) {
    const std::string dir = tempDir();
    const ScaleSetup s = readScaleSetup(writeFile(dir, "setup.xml", kSetup4), DiagnosticPolicy::quiet());
    EXPECT_EQ(s.name, "subject02");
    EXPECT_DOUBLE_EQ(s.mass, 61.5);
    EXPECT_EQ(s.modelFile, dir + "/generic.osim");
    EXPECT_EQ(s.markerSetFile, "");  // Unassigned
    ASSERT_EQ(s.scaler.scalingOrder, (std::vector<std::string>{"manualScale", "measurements"}));
    ASSERT_EQ(s.scaler.measurements.size(), 1u);
    const ScaleMeasurement& m = s.scaler.measurements[0];
    EXPECT_EQ(m.name, "thigh");
    ASSERT_EQ(m.markerPairs.size(), 1u);
    EXPECT_EQ(m.markerPairs[0].first, "A");
    EXPECT_EQ(m.markerPairs[0].second, "B");
    EXPECT_EQ(m.markerPairs[0].where.line, 17);
    ASSERT_EQ(m.bodies.size(), 1u);
    EXPECT_EQ(m.bodies[0].segment, "femur_r");
    EXPECT_EQ(m.bodies[0].axes, (std::array<bool, 3>{false, true, false}));
    ASSERT_EQ(s.scaler.manualScales.size(), 1u);
    EXPECT_FALSE(s.scaler.manualScales[0].apply);
    EXPECT_DOUBLE_EQ(s.scaler.manualScales[0].factors[2], 1.3);
    EXPECT_EQ(s.scaler.markerFile, dir + "/trials/static.trc");
    EXPECT_DOUBLE_EQ(s.scaler.timeRange[0], 0.5);
    EXPECT_TRUE(s.scaler.preserveMassDistribution);
    EXPECT_EQ(s.scaler.outputScaleFile, "factors.xml");
    ASSERT_EQ(s.placer.markerTasks.size(), 1u);
    EXPECT_DOUBLE_EQ(s.placer.markerTasks[0].weight, 10);
    ASSERT_EQ(s.placer.coordinateTasks.size(), 1u);
    EXPECT_EQ(s.placer.coordinateTasks[0].valueType, CoordinateTask::Value::Manual);
    EXPECT_DOUBLE_EQ(s.placer.coordinateTasks[0].value, -0.1);
    EXPECT_EQ(s.placer.markerFile, "/abs/static.trc");
    EXPECT_DOUBLE_EQ(s.placer.maxMarkerMovement, 0.02);
    EXPECT_DOUBLE_EQ(s.placer.timeRange[1], 1.1);
}

TEST(OsimSetup, MalformedValuesAreRefusedWithTheirLines) {
    const std::string dir = tempDir();
    struct Case {
        std::string from, to, expected;
    };
    const Case cases[] = {
        {"<axes> Y</axes>", "<axes> Y W</axes>", "setup.xml:20: BodyScale 'femur_r' of Measurement 'thigh': <axes>: expected X, Y or Z, got 'W'"},
        {"<markers> A B</markers>", "<markers> A B C</markers>", "setup.xml:17: Measurement 'thigh': <MarkerPair>: <markers> must name two markers, got 3"},
        {"manualScale measurements", "manual measurements", "setup.xml:11: ModelScaler: <scaling_order>: expected 'measurements' or 'manualScale', got 'manual'"},
        {"<time_range> 0.5 1.5</time_range>", "<time_range> 1.5 0.5</time_range>", "setup.xml:29: ModelScaler: <time_range>: the start"},
        {"<mass>61.5</mass>", "<mass>heavy</mass>", "setup.xml:4: ScaleTool 'subject02': <mass>: expected numbers, got 'heavy'"},
        {"<weight>10</weight>", "<weight>-1</weight>", "setup.xml:36: IKMarkerTask 'A': <weight> must be >= 0"},
    };
    for (const Case& c : cases) {
        std::string text = kSetup4;
        text.replace(text.find(c.from), c.from.size(), c.to);
        const std::string path = writeFile(dir, "setup.xml", text);
        const std::string message = errorOf([&] { readScaleSetup(path, DiagnosticPolicy::quiet()); });
        EXPECT_NE(message.find(c.expected), std::string::npos) << message;
    }
    const std::string path = writeFile(dir, "setup.xml", "<OpenSimDocument><Model name=\"m\"/></OpenSimDocument>");
    EXPECT_NE(errorOf([&] { readScaleSetup(path); }).find("not an OpenSim ScaleTool setup"), std::string::npos);
}

ModelSpec twoSegments() {
    ModelSpec spec;
    spec.name = "m";
    spec.segments.resize(2);
    spec.segments[0].name = "pelvis";
    spec.segments[1].name = "femur_r";
    spec.markers.push_back({"ASIS", "pelvis", {0.01, 0, 0}, false, {}});
    return spec;
}

TEST(OsimSetup, MarkerSetFilesReplaceAndAddMarkersByName) {
    const std::string dir = tempDir();
    ModelSpec spec = twoSegments();
    // 4.x: a socket to a body; 2.x/3.x: <body>.
    readMarkerSetFile(writeFile(dir, "markers.xml", R"(<OpenSimDocument Version="40000"><MarkerSet name="s"><objects>
<Marker name="ASIS"><socket_parent_frame>/bodyset/pelvis</socket_parent_frame><location>0.1 0.2 0.3</location><fixed>true</fixed></Marker>
<Marker name="Knee"><body> femur_r </body><location>0 -0.4 0.05</location></Marker>
</objects></MarkerSet></OpenSimDocument>)"),
                      spec);
    ASSERT_EQ(spec.markers.size(), 2u);
    EXPECT_EQ(spec.markers[0].name, "ASIS");
    EXPECT_DOUBLE_EQ(spec.markers[0].location[2], 0.3);
    EXPECT_TRUE(spec.markers[0].fixed);
    EXPECT_EQ(spec.markers[1].segment, "femur_r");
    EXPECT_FALSE(spec.markers[1].fixed);
    EXPECT_EQ(spec.markers[1].where.line, 3);
}

TEST(OsimSetup, MarkerSetProblemsNameFileLineAndMarkerAndChangeNothing) {
    const std::string dir = tempDir();
    ModelSpec spec = twoSegments();
    const std::string path = writeFile(dir, "markers.xml", R"(<OpenSimDocument Version="40000"><MarkerSet name="s"><objects>
<Marker name="Good"><body>pelvis</body><location>0 0 0</location></Marker>
<Marker name="Arm"><body>humerus</body><location>0 0 0</location></Marker>
<Marker name="Offset"><socket_parent_frame>/bodyset/femur_r/femur_offset</socket_parent_frame><location>0 0 0</location></Marker>
<Marker name="NoPlace"><body>pelvis</body></Marker>
</objects></MarkerSet></OpenSimDocument>)");
    const std::string message = errorOf([&] { readMarkerSetFile(path, spec); });
    EXPECT_NE(message.find("markers.xml:3: Marker 'Arm': marker on body 'humerus', which model 'm' does not have"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("markers.xml:4: Marker 'Offset': <socket_parent_frame> '/bodyset/femur_r/femur_offset'"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("markers.xml:5: Marker 'NoPlace': a marker needs a <location>"), std::string::npos) << message;
    ASSERT_EQ(spec.markers.size(), 1u);  // unchanged
    EXPECT_DOUBLE_EQ(spec.markers[0].location[0], 0.01);
}

TEST(OsimSetup, ScaleSetIsWrittenAsOpenSimWritesIt) {
    std::ostringstream out;
    writeScaleSet({{"ground", {1, 1, 1}}, {"pelvis", {1.0245770378331935, 1.0245770378331935, 1.0245770378331935}}},
                  out);
    const std::string text = out.str();
    EXPECT_NE(text.find("<ScaleSet name=\"ScaleSet\">"), std::string::npos);
    EXPECT_NE(text.find("<scales> 1.0245770378331935 1.0245770378331935 1.0245770378331935</scales>\n\t\t\t\t<segment>"
                        "pelvis</segment>\n\t\t\t\t<apply>true</apply>"),
              std::string::npos)
        << text;
}

}  // namespace
}  // namespace sinew::test

// `sinew scale`: OpenSim's ScaleTool on its gait2354 example from the command
// line (the numbers themselves: tests/validation/opensim_scale_test.cpp), the
// YAML scale plan giving the same result as the XML setup, and bad input
// refused with file, line and element and no output.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "motion/motion_file.h"
#include "plugin/registry.h"
#include "scaling/scale_setup.h"
#include "support/command.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

struct Paths {
    std::string pipeline, models;
    std::string generic() const { return models + "/gait2354_simbody.osim"; }
    std::string setup() const { return pipeline + "/subject01_Setup_Scale.xml"; }
    std::string trial() const { return pipeline + "/subject01_static.trc"; }
    std::string markerSet() const { return pipeline + "/gait2354_Scale_MarkerSet.xml"; }
};

bool paths(Paths& p) {
    return referenceDir("opensim-pipelines/gait2354", p.pipeline) && referenceDir("osim-models", p.models);
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// The setup as a YAML scale plan (docs/scale.md), file names absolute.
std::string planOf(const ScaleSetup& s, const std::string& markerSet) {
    std::ostringstream y;
    y.precision(17);
    y << "sinew_scale_plan: 1\nname: " << s.name << "\nmass: " << s.mass << "\nmarker_set: " << markerSet
      << "\nscaling:\n  order: [measurements, manual]\n  static_trial: " << s.scaler.markerFile
      << "\n  time_range: [" << s.scaler.timeRange[0] << ", " << s.scaler.timeRange[1]
      << "]\n  preserve_mass_distribution: " << (s.scaler.preserveMassDistribution ? "true" : "false")
      << "\n  measurements:\n";
    for (const ScaleMeasurement& m : s.scaler.measurements) {
        y << "    - name: " << m.name << "\n      marker_pairs: [";
        for (size_t i = 0; i < m.markerPairs.size(); ++i)
            y << (i ? ", " : "") << "[" << m.markerPairs[i].first << ", " << m.markerPairs[i].second << "]";
        y << "]\n      bodies: [";
        for (size_t i = 0; i < m.bodies.size(); ++i) y << (i ? ", " : "") << m.bodies[i].segment;
        y << "]\n";
    }
    y << "  manual:\n";
    for (const ManualScale& m : s.scaler.manualScales)
        y << "    - {segment: " << m.segment << ", factors: [" << m.factors[0] << ", " << m.factors[1] << ", "
          << m.factors[2] << "]}\n";
    y << "placement:\n  static_trial: " << s.placer.markerFile << "\n  time_range: [" << s.placer.timeRange[0] << ", "
      << s.placer.timeRange[1] << "]\n  marker_weights:\n";
    for (const MarkerTask& t : s.placer.markerTasks) y << "    " << t.marker << ": " << t.weight << "\n";
    y << "  coordinates:\n";
    for (const CoordinateTask& t : s.placer.coordinateTasks)
        y << "    - {coordinate: " << t.coordinate << ", weight: " << t.weight
          << (t.valueType == CoordinateTask::Value::Manual ? ", value: " + std::to_string(t.value) + " rad" : "")
          << "}\n";
    return y.str();
}

TEST(ScaleCli, Gait2354WritesEveryOutputThatReadsBack) {
    Paths p;
    if (!paths(p)) GTEST_SKIP() << "no reference data at " << p.pipeline;
    const std::string out = tempDir() + "/subject01";
    const CommandResult r = sinew("scale " + p.generic() + " --setup " + p.setup() + " --out " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    for (const char* f : {"model.yaml", "model.osim", "subject01_scaleSet_applied.xml", "subject01_static_output.mot"})
        EXPECT_TRUE(exists(out + "/" + f)) << f;
    EXPECT_NE(r.output.find("body 'patella_r' is not in model"), std::string::npos) << r.output;
    loadBuildPlugins();
    const ModelSpec yaml = readModelFile(out + "/model.yaml");
    const ModelSpec osim = readModelFile(out + "/model.osim");
    const ModelSpec ref = readModelFile(p.pipeline + "/OutputReference/subject01_scaledOnly.osim");
    ASSERT_EQ(yaml.markers.size(), 39u);
    ASSERT_EQ(osim.markers.size(), 39u);
    double markers = 0.0, fibers = 0.0;
    for (const MarkerSpec& m : yaml.markers)
        for (int k = 0; k < 3; ++k) markers = std::max(markers, std::abs(m.location[k] - osim.findMarker(m.name)->location[k]));
    for (const MuscleSpec& m : yaml.muscles)
        fibers = std::max(fibers, std::abs(m.parameter("optimal_fiber_length", 0) -
                                           ref.findMuscle(m.name)->parameter("optimal_fiber_length", 0)));
    EXPECT_LT(markers, 1e-12);  // the two formats carry the same placed markers
    // The meshes scale with their segment, in both formats.
    EXPECT_NEAR(yaml.findSegment("pelvis")->meshScale[1], 1.0245770378, 1e-9);
    EXPECT_EQ(yaml.findSegment("pelvis")->meshScale, osim.findSegment("pelvis")->meshScale);
    EXPECT_LT(fibers, 1e-6);
    const MotionTable pose = readMotionFile(out + "/subject01_static_output.mot");
    ASSERT_EQ(pose.rows.size(), 1u);
    EXPECT_EQ(pose.labels.size(), 23u);
    EXPECT_TRUE(pose.inDegrees);
    EXPECT_NE(slurp(out + "/subject01_scaleSet_applied.xml").find("<segment>femur_r</segment>"), std::string::npos);
}

TEST(ScaleCli, YamlPlanGivesTheXmlSetupsResult) {
    Paths p;
    if (!paths(p)) GTEST_SKIP() << "no reference data at " << p.pipeline;
    const std::string dir = tempDir();
    write(dir + "/plan.yaml", planOf(readScaleSetup(p.setup(), DiagnosticPolicy::quiet()), p.markerSet()));
    const CommandResult a = sinew("scale " + p.generic() + " --setup " + p.setup() + " --out " + dir + "/xml");
    const CommandResult b = sinew("scale " + p.generic() + " --setup " + dir + "/plan.yaml --out " + dir + "/yaml");
    ASSERT_EQ(a.code, 0) << a.output;
    ASSERT_EQ(b.code, 0) << b.output << slurp(dir + "/plan.yaml");
    EXPECT_EQ(slurp(dir + "/xml/subject01_scaleSet_applied.xml"), slurp(dir + "/yaml/scale_set.xml"));
    EXPECT_EQ(slurp(dir + "/xml/model.yaml"), slurp(dir + "/yaml/model.yaml"));
    EXPECT_EQ(slurp(dir + "/xml/subject01_static_output.mot"), slurp(dir + "/yaml/static_pose.mot"));
}

// A plan of one measurement and one marker task, for the refusals.
std::string smallPlan(const Paths& p, const std::string& pair, const std::string& range, const std::string& marker,
                      const std::string& markerSet) {
    return "sinew_scale_plan: 1\nname: s\nmass: 70\nmarker_set: " + markerSet +
           "\nscaling:\n  static_trial: " + p.trial() + "\n  time_range: " + range +
           "\n  measurements:\n    - name: pelvis\n      marker_pairs: [" + pair +
           "]\n      bodies: [pelvis]\nplacement:\n  static_trial: " + p.trial() + "\n  time_range: " + range +
           "\n  marker_weights: {R.ASIS: 1, L.ASIS: 1, V.Sacral: 1, " + marker + ": 1}\n";
}

TEST(ScaleCli, BadInputIsRefusedWithFileLineAndElementAndNoOutput) {
    Paths p;
    if (!paths(p)) GTEST_SKIP() << "no reference data at " << p.pipeline;
    const std::string dir = tempDir();
    // A marker on the pelvis that the static trial does not have.
    write(dir + "/both.xml", slurp(p.markerSet()).replace(slurp(p.markerSet()).find("</objects>"), 10,
                                                             "<Marker name=\"Extra\"><body>pelvis</body><location>0 0.1 "
                                                             "0</location></Marker></objects>"));
    struct Case {
        std::string name, plan, expected;
    };
    const Case cases[] = {
        {"model lacks a measured marker", smallPlan(p, "[R.ASIS, Nope]", "[1, 2]", "Sternum", p.markerSet()),
         "plan.yaml:10: Measurement 'pelvis': marker 'Nope' is not a marker of model"},
        {"trial lacks a measured marker", smallPlan(p, "[R.ASIS, Extra]", "[1, 2]", "Sternum", dir + "/both.xml"),
         "plan.yaml:10: Measurement 'pelvis': marker 'Extra' is not in the static trial"},
        {"no frames in the time range", smallPlan(p, "[R.ASIS, L.ASIS]", "[20, 21]", "Sternum", p.markerSet()),
         "plan.yaml:7: ModelScaler: no frame of"},
        {"marker task the model lacks", smallPlan(p, "[R.ASIS, L.ASIS]", "[1, 2]", "Nope", p.markerSet()),
         "plan.yaml:15: IKMarkerTask 'Nope': the model has no marker 'Nope'"},
    };
    for (const Case& c : cases) {
        write(dir + "/plan.yaml", c.plan);
        const std::string out = dir + "/out";
        const CommandResult r = sinew("scale " + p.generic() + " --setup " + dir + "/plan.yaml --out " + out);
        EXPECT_EQ(r.code, 1) << c.name << "\n" << r.output;
        EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.name << "\n" << r.output << "\n" << c.plan;
        EXPECT_FALSE(exists(out)) << c.name << ": partial output";
    }
    // A marker-set file naming a body the model lacks: its file, line and marker.
    write(dir + "/bad.xml", "<OpenSimDocument Version=\"20302\">\n<MarkerSet name=\"x\">\n<objects>\n"
                            "<Marker name=\"M\">\n<body> humerus </body>\n<location>0 0 0</location>\n</Marker>\n"
                            "</objects>\n</MarkerSet>\n</OpenSimDocument>\n");
    write(dir + "/plan.yaml", smallPlan(p, "[R.ASIS, L.ASIS]", "[1, 2]", "Sternum", dir + "/bad.xml"));
    const CommandResult r = sinew("scale " + p.generic() + " --setup " + dir + "/plan.yaml --out " + dir + "/out");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("bad.xml:5: Marker 'M': marker on body 'humerus', which model"), std::string::npos)
        << r.output;
    EXPECT_FALSE(exists(dir + "/out"));
}

}  // namespace
}  // namespace sinew::test

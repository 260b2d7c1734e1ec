// The OpenSim setup readers (plugins/osim/setup): ExternalLoads and
// InverseDynamicsTool files, 2.x/3.x and 4.x layouts, paths relative to the
// file, and bad input named by file, line and element; `sinew id` end to end
// (an atomic .sto, nothing left behind on an error).
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cmath>
#include <fstream>

#include "inverse/inverse_dynamics.h"
#include "model/model.h"
#include "motion/external_loads.h"
#include "plugin/registry.h"
#include "support/command.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

const char* kData =
    "grf\nversion=1\nnRows=7\nnColumns=10\ninDegrees=no\nendheader\n"
    "time\tr_vx\tr_vy\tr_vz\tr_px\tr_py\tr_pz\tr_tx\tr_ty\tr_tz\n"
    "0.0\t1\t100\t0\t0.1\t0\t0\t0\t1\t0\n0.1\t1\t110\t0\t0.1\t0\t0\t0\t1\t0\n0.2\t1\t120\t0\t0.1\t0\t0\t0\t1\t0\n"
    "0.3\t1\t130\t0\t0.1\t0\t0\t0\t1\t0\n0.4\t1\t140\t0\t0.1\t0\t0\t0\t1\t0\n0.5\t1\t150\t0\t0.1\t0\t0\t0\t1\t0\n"
    "0.6\t1\t160\t0\t0.1\t0\t0\t0\t1\t0\n";

std::string loadsXml(const std::string& body, const std::string& forceId, int version = 40000) {
    return "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n<OpenSimDocument Version=\"" + std::to_string(version) +
           "\">\n\t<ExternalLoads name=\"loads\">\n\t\t<objects>\n"
           "\t\t\t<ExternalForce name=\"right\">\n"
           "\t\t\t\t<applied_to_body>" + body + "</applied_to_body>\n"
           "\t\t\t\t<force_expressed_in_body>ground</force_expressed_in_body>\n"
           "\t\t\t\t<point_expressed_in_body>ground</point_expressed_in_body>\n"
           "\t\t\t\t<force_identifier>" + forceId + "</force_identifier>\n"
           "\t\t\t\t<point_identifier>r_p</point_identifier>\n"
           "\t\t\t\t<torque_identifier>r_t</torque_identifier>\n"
           "\t\t\t</ExternalForce>\n\t\t</objects>\n\t\t<groups />\n"
           "\t\t<datafile>data/grf.mot</datafile>\n\t</ExternalLoads>\n</OpenSimDocument>\n";
}

TEST(osim_setup, ReadsOpenSimsExternalLoadsFiles) {
    std::string dir;
    if (!referenceDir("opensim-pipelines/gait2354", dir)) GTEST_SKIP() << "no reference data at " << dir;
    for (const char* file : {"/subject01_walk1_grf.xml", "/forces_grf.xml"}) {
        const ExternalLoads loads = readExternalLoads(dir + file);
        ASSERT_EQ(loads.forces().size(), 2u) << file;
        EXPECT_EQ(loads.forces()[1].appliedToBody, "calcn_l");
        EXPECT_EQ(loads.forces()[1].forceIdentifier, "1_ground_force_v");
        EXPECT_EQ(loads.dataFile(), dir + "/subject01_walk1_grf.mot");
        EXPECT_DOUBLE_EQ(loads.firstTime(), 0.0);
        // Columns at a data row are reproduced (interpolating spline): row 0.0017 s of the file.
        const ExternalForceSample s = loads.evaluate(0, 0.0017);
        EXPECT_NEAR(s.force[1], 743.0973413, 1e-7);
        EXPECT_NEAR(s.point[2], 0.12810137, 1e-9);
        EXPECT_NEAR(s.torque[1], 12.55074067, 1e-7);
    }
}

TEST(osim_setup, RelativeDataFileAndBadInput) {
    const std::string dir = tempDir();
    ::mkdir((dir + "/data").c_str(), 0755);
    write(dir + "/data/grf.mot", kData);
    write(dir + "/loads.xml", loadsXml("calcn_r", "r_v"));
    const ExternalLoads loads = readExternalLoads(dir + "/loads.xml");
    EXPECT_NEAR(loads.evaluate(0, 0.25).force[1], 125.0, 1e-9);

    // An identifier that names no column: the ExternalForce's line.
    write(dir + "/missing.xml", loadsXml("calcn_r", "ground_force_v"));
    try {
        readExternalLoads(dir + "/missing.xml");
        FAIL() << "expected ModelError";
    } catch (const ModelError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("missing.xml:5"), std::string::npos) << m;
        EXPECT_NE(m.find("ExternalForce 'right'"), std::string::npos) << m;
        EXPECT_NE(m.find("ground_force_v"), std::string::npos) << m;
    }
    // A body the model lacks: named when the loads meet the model.
    loadBuildPlugins();
    write(dir + "/nobody.xml", loadsXml("calcn_x", "r_v", 20302));
    const Model model(withoutMuscles(delp1990Spec()));
    try {
        InverseDynamicsSolver solver(model, std::make_shared<const ExternalLoads>(readExternalLoads(dir + "/nobody.xml")));
        FAIL() << "expected ModelError";
    } catch (const ModelError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("nobody.xml:5"), std::string::npos) << m;
        EXPECT_NE(m.find("calcn_x"), std::string::npos) << m;
    }
    // Not an ExternalLoads file at all.
    write(dir + "/other.xml", "<OpenSimDocument Version=\"40000\"><Model name=\"m\"/></OpenSimDocument>\n");
    EXPECT_THROW(readExternalLoads(dir + "/other.xml"), ModelError);
}

TEST(osim_setup, ReadsTheInverseDynamicsSetupInBothLayouts) {
    std::string ref;
    if (referenceDir("opensim-pipelines/gait2354", ref)) {
        const InverseDynamicsSetup s = readInverseDynamicsSetup(ref + "/subject01_Setup_InverseDynamics.xml");
        EXPECT_EQ(s.coordinatesFile, ref + "/subject01_walk1_ik.mot");
        EXPECT_EQ(s.resultsDirectory, ref + "/ResultsInverseDynamics");
        EXPECT_EQ(s.lowpassCutoff, 6.0);
    }
    const std::string dir = tempDir();
    write(dir + "/setup.xml",
          "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n<OpenSimDocument Version=\"40000\">\n"
          "\t<InverseDynamicsTool name=\"walk\">\n"
          "\t\t<results_directory>out</results_directory>\n"
          "\t\t<model_file>models/leg.osim</model_file>\n"
          "\t\t<time_range>0.1 Inf</time_range>\n"
          "\t\t<forces_to_exclude>Muscles</forces_to_exclude>\n"
          "\t\t<external_loads_file>/abs/grf.xml</external_loads_file>\n"
          "\t\t<coordinates_file>ik.mot</coordinates_file>\n"
          "\t\t<lowpass_cutoff_frequency_for_coordinates>-1</lowpass_cutoff_frequency_for_coordinates>\n"
          "\t\t<output_gen_force_file>id.sto</output_gen_force_file>\n"
          "\t</InverseDynamicsTool>\n</OpenSimDocument>\n");
    const InverseDynamicsSetup s = readInverseDynamicsSetup(dir + "/setup.xml");
    EXPECT_EQ(s.modelFile, dir + "/models/leg.osim");
    EXPECT_EQ(s.externalLoadsFile, "/abs/grf.xml");
    EXPECT_EQ(s.coordinatesFile, dir + "/ik.mot");
    EXPECT_EQ(s.resultsDirectory, dir + "/out");
    EXPECT_EQ(s.startTime, 0.1);
    EXPECT_TRUE(std::isinf(s.endTime));
    EXPECT_EQ(s.lowpassCutoff, -1.0);
    write(dir + "/bad.xml",
          "<OpenSimDocument Version=\"40000\">\n<InverseDynamicsTool>\n<time_range>0.4 x</time_range>\n"
          "</InverseDynamicsTool>\n</OpenSimDocument>\n");
    try {
        readInverseDynamicsSetup(dir + "/bad.xml");
        FAIL() << "expected ModelError";
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("bad.xml:3"), std::string::npos) << e.what();
    }
}

TEST(osim_setup, IdCommandWritesOpenSimsColumnsAndNothingOnError) {
    std::string ref;
    if (!referenceDir("opensim-pipelines/gait2354", ref)) GTEST_SKIP() << "no reference data at " << ref;
    const std::string dir = tempDir();
    const CommandResult r = sinew("id " + ref + "/subject01_simbody.osim --motion " + ref +
                                  "/OutputReference/subject01_walk1_ik.mot --external-loads " + ref +
                                  "/subject01_walk1_grf.xml --lowpass 6 --time-range 0.4 1.6 --out " + dir + "/id.sto");
    ASSERT_EQ(r.code, 0) << r.output;
    const std::string text = slurp(dir + "/id.sto");
    EXPECT_NE(text.find("Inverse Dynamics Generalized Forces"), std::string::npos);
    EXPECT_NE(text.find("\thip_flexion_r_moment\t"), std::string::npos);
    EXPECT_NE(text.find("\tpelvis_tx_force\t"), std::string::npos);
    EXPECT_NE(text.find("nRows=73"), std::string::npos);
    // Loads whose data lies outside the motion: refused, no file written.
    write(dir + "/late.mot", "late\nversion=1\nnRows=1\nnColumns=10\ninDegrees=no\nendheader\n"
                             "time\tr_vx\tr_vy\tr_vz\tr_px\tr_py\tr_pz\tr_tx\tr_ty\tr_tz\n"
                             "5.0\t1\t100\t0\t0.1\t0\t0\t0\t1\t0\n");
    std::string xml = loadsXml("calcn_r", "r_v");
    xml.replace(xml.find("data/grf.mot"), 12, "late.mot");
    write(dir + "/late.xml", xml);
    const CommandResult bad = sinew("id " + ref + "/subject01_simbody.osim --motion " + ref +
                                    "/OutputReference/subject01_walk1_ik.mot --external-loads " + dir +
                                    "/late.xml --out " + dir + "/late.sto");
    EXPECT_EQ(bad.code, 1) << bad.output;
    EXPECT_NE(bad.output.find("late.xml:15: datafile"), std::string::npos) << bad.output;
    EXPECT_NE(bad.output.find("late.mot"), std::string::npos) << bad.output;
    EXPECT_NE(bad.output.find("no external-load data"), std::string::npos) << bad.output;
    EXPECT_FALSE(exists(dir + "/late.sto"));
}

}  // namespace
}  // namespace sinew::test

// The diagnostics policy (engine/spec/diagnostics.h): where warnings go, warnings
// as errors, and the motion reader reporting to a policy it is given; and the
// error-type rule (docs/architecture.md, "Diagnostics and errors"): bad user
// values are ModelError at every face.
#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>

#include "analysis/motion_analysis.h"
#include "analysis/muscle_sweep.h"
#include "analysis/pose_grid.h"
#include "model/model.h"
#include "motion/motion_file.h"
#include "simulation/excitation.h"
#include "simulation/simulation.h"
#include "spec/diagnostics.h"
#include "support/command.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

const Diagnostic kTendon{{"model.yaml", 212}, "muscle 'soleus_r'", "tendon_slack_length is short"};

TEST(diagnostics, TheDefaultPrintsEachWarningOnStderrWithFileLineAndElement) {
    testing::internal::CaptureStderr();
    DiagnosticPolicy().warning(kTendon);
    EXPECT_EQ(testing::internal::GetCapturedStderr(),
              "warning: model.yaml:212: muscle 'soleus_r': tendon_slack_length is short\n");
}

TEST(diagnostics, ACollectingPolicyKeepsWarningsAndPrintsNothing) {
    std::vector<Diagnostic> kept;
    const DiagnosticPolicy policy = DiagnosticPolicy::collecting(kept);
    testing::internal::CaptureStderr();
    policy.warning(kTendon);
    policy.warning({"walk.mot", 3}, "", "the header says nRows=5");
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
    ASSERT_EQ(kept.size(), 2u);
    EXPECT_EQ(kept[0].where.file, "model.yaml");
    EXPECT_EQ(kept[0].where.line, 212);
    EXPECT_EQ(kept[0].element, "muscle 'soleus_r'");
    EXPECT_EQ(kept[1].str(), "walk.mot:3: the header says nRows=5");
}

TEST(diagnostics, WarningsAsErrorsThrowAModelErrorNamingFileAndLine) {
    std::vector<Diagnostic> kept, errors;
    DiagnosticPolicy policy = DiagnosticPolicy::collecting(kept);
    policy.setActionForErrors([&](const Diagnostic& d) { errors.push_back(d); });
    policy.setWarningsAsErrors(true);
    try {
        policy.warning(kTendon);
        FAIL() << "no ModelError";
    } catch (const ModelError& e) {
        EXPECT_EQ(std::string(e.what()), "model.yaml:212: muscle 'soleus_r': tendon_slack_length is short");
        ASSERT_EQ(e.diagnostics().size(), 1u);
        EXPECT_EQ(e.diagnostics()[0].where.line, 212);
    }
    EXPECT_TRUE(kept.empty());
    ASSERT_EQ(errors.size(), 1u);  // the error action saw it before the throw
    EXPECT_EQ(errors[0].element, "muscle 'soleus_r'");
}

TEST(diagnostics, ErrorAlwaysThrowsAfterItsAction) {
    int seen = 0;
    DiagnosticPolicy policy;
    policy.setActionForErrors([&](const Diagnostic&) { ++seen; });
    EXPECT_THROW(policy.error({"plan.yaml", 4}, "operation 2", "unknown muscle 'x'"), ModelError);
    EXPECT_EQ(seen, 1);
}

std::string writeFile(const std::string& name, const std::string& text) {
    const std::string path = tempDir() + "/" + name;
    std::ofstream(path) << text;
    return path;
}

TEST(diagnostics, TheMotionReaderReportsToTheGivenPolicyWithFileAndLine) {
    const std::string path = writeFile("counts.mot", "walk\nversion=1\nnRows=5\nendheader\ntime\tq\n0\t1\n");
    std::vector<Diagnostic> kept;
    testing::internal::CaptureStderr();
    const MotionTable m = readMotionFile(path, DiagnosticPolicy::collecting(kept));
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
    ASSERT_EQ(kept.size(), 1u);
    EXPECT_EQ(kept[0].where.file, path);
    EXPECT_EQ(kept[0].where.line, 3);
    EXPECT_NE(kept[0].message.find("the header says nRows=5 but the file has 1 rows of data"), std::string::npos)
        << kept[0].message;
    ASSERT_EQ(m.warnings.size(), 1u);  // the same, as text
    EXPECT_EQ(m.warnings[0], kept[0].str());
    // Warnings as errors stop the read.
    DiagnosticPolicy strict;
    strict.setWarningsAsErrors(true);
    EXPECT_THROW(readMotionFile(path, strict), ModelError);
}

// A value the user chose is bad input (ModelError) wherever it is refused;
// std::invalid_argument is left for callers' defects (sizes, indices).
TEST(diagnostics, BadUserValuesAreModelErrorsInTheEngine) {
    loadBuildPlugins();
    const Model model(delp1990Spec(), ModelOptions{true});
    MuscleSweepOptions sweep;
    sweep.activation = 1.5;
    try {
        sweepMuscles(model, PoseGrid{}, {}, sweep);
        FAIL() << "no ModelError";
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("activation must lie in [0, 1], got 1.5"), std::string::npos) << e.what();
    }
    MotionAnalysisOptions motion;
    motion.activation = -0.1;
    EXPECT_THROW(analyzeMotion(model, {}, {}, {}, motion), ModelError);
    motion.activation = 1.0;
    EXPECT_THROW(analyzeMotion(model, {0.0}, {}, {}, motion), std::invalid_argument);  // a caller's defect

    EXPECT_THROW(parseExcitation("1.5"), ModelError);
    EXPECT_THROW(parseExcitation("step:0.2@x"), ModelError);
    EXPECT_THROW(parseIntegrator("euler"), ModelError);
    SimulationOptions o;
    o.duration = -1;
    EXPECT_THROW(simulate(delp1990Spec(), o), ModelError);
}

}  // namespace
}  // namespace sinew::test

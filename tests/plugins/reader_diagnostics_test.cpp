// Every model reader reports its warnings to the DiagnosticPolicy the caller
// gives (ImportOptions::diagnostics), each with file, line and element, and
// writes nothing to stderr by itself (the .osim reader used to print its own).
#include <gtest/gtest.h>

#include <fstream>

#include "plugin/registry.h"
#include "spec/diagnostics.h"
#include "support/command.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

class reader_diagnostics : public ::testing::Test {
protected:
    void SetUp() override { loadBuildPlugins(); }

    std::string write(const std::string& name, const std::string& text) {
        if (dir_.empty()) dir_ = tempDir();
        const std::string path = dir_ + "/" + name;
        std::ofstream(path) << text;
        return path;
    }

    // Reads `path` with a collecting policy; stderr must stay empty.
    ModelSpec readCollecting(const std::string& path) {
        ImportOptions options;
        options.diagnostics = DiagnosticPolicy::collecting(warnings_);
        testing::internal::CaptureStderr();
        ModelSpec spec = readModelFile(path, options);
        EXPECT_EQ(testing::internal::GetCapturedStderr(), "") << path;
        return spec;
    }

    std::string dir_;
    std::vector<Diagnostic> warnings_;
};

// Body 'b' on line 6 has a negative Ixx: no rigid body has that inertia (a
// warning; only forward dynamics refuses it), and a PathActuator is not imported.
const char* const kOsim = R"(<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
<Model name="m">
<Ground name="ground"/>
<BodySet name="bodyset"><objects>
<Body name="b"><mass>1</mass><mass_center>0 0 0</mass_center><inertia>-0.1 0.1 0.3 0 0 0</inertia></Body>
</objects></BodySet>
<JointSet name="jointset"><objects>
<PinJoint name="j">
<socket_parent_frame>ground_offset</socket_parent_frame>
<socket_child_frame>b_offset</socket_child_frame>
<coordinates><Coordinate name="q0"><default_value>0</default_value><range>-3 3</range></Coordinate></coordinates>
<frames>
<PhysicalOffsetFrame name="ground_offset"><socket_parent>/ground</socket_parent></PhysicalOffsetFrame>
<PhysicalOffsetFrame name="b_offset"><socket_parent>/bodyset/b</socket_parent></PhysicalOffsetFrame>
</frames>
</PinJoint>
</objects></JointSet>
<ForceSet name="forceset"><objects>
<PathActuator name="act"><optimal_force>1</optimal_force></PathActuator>
</objects></ForceSet>
</Model>
</OpenSimDocument>
)";

TEST_F(reader_diagnostics, OsimWarningsReachTheGivenPolicyAndNotStderr) {
    const std::string path = write("model.osim", kOsim);
    const ModelSpec spec = readCollecting(path);
    ASSERT_EQ(warnings_.size(), 2u);
    EXPECT_EQ(warnings_[0].where.file, path);
    EXPECT_NE(warnings_[0].message.find("not imported (Sinew has no counterpart yet): ForceSet: PathActuator 'act'"),
              std::string::npos)
        << warnings_[0].str();
    EXPECT_EQ(warnings_[1].where.file, path);
    EXPECT_EQ(warnings_[1].where.line, 6);
    EXPECT_EQ(warnings_[1].element, "Body 'b'");
    EXPECT_EQ(warnings_[1].message.rfind("inertia is not physical", 0), 0u) << warnings_[1].message;
    // ModelSpec::importWarnings is fed from the same warnings, as before.
    ASSERT_EQ(spec.importWarnings.size(), 2u);
    EXPECT_EQ(spec.importWarnings[1].rfind("line 6: Body 'b': inertia is not physical", 0), 0u)
        << spec.importWarnings[1];
}

TEST_F(reader_diagnostics, OsimWarningsGoToStderrOnlyThroughTheDefaultPolicy) {
    const std::string path = write("model.osim", kOsim);
    testing::internal::CaptureStderr();
    readModelFile(path);
    const std::string said = testing::internal::GetCapturedStderr();
    EXPECT_NE(said.find("warning: " + path + ":6: Body 'b': inertia is not physical"), std::string::npos) << said;
    // Once each: the reader no longer prints a copy of its own.
    EXPECT_EQ(said.find("inertia is not physical"), said.rfind("inertia is not physical")) << said;
}

TEST_F(reader_diagnostics, OsimWarningsAsErrorsRefuseTheFile) {
    ImportOptions options;
    options.diagnostics.setWarningsAsErrors(true);
    try {
        readModelFile(write("model.osim", kOsim), options);
        FAIL() << "no ModelError";
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("not imported"), std::string::npos) << e.what();
    }
}

TEST_F(reader_diagnostics, UrdfWarningsReachTheGivenPolicyWithFileLineAndElement) {
    // Link 'b' (line 3) has mass 0 and an inertia: dropped, with a warning.
    const std::string path = write("two.urdf", R"(<robot name="two">
  <link name="a"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="b"><inertial><mass value="0"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>
</robot>
)");
    readCollecting(path);
    ASSERT_EQ(warnings_.size(), 1u);
    EXPECT_EQ(warnings_[0].where.file, path);
    EXPECT_EQ(warnings_[0].where.line, 3);
    EXPECT_EQ(warnings_[0].element, "link 'b'");
    EXPECT_EQ(warnings_[0].message, "has mass 0 and a non-zero inertia; the inertia is ignored");
    // The older text sink still gets the same text.
    std::vector<std::string> texts;
    ImportOptions options;
    options.warning = [&](const std::string& w) { texts.push_back(w); };
    readModelFile(path, options);
    ASSERT_EQ(texts.size(), 1u);
    EXPECT_EQ(texts[0], warnings_[0].str());
}

}  // namespace
}  // namespace sinew::test

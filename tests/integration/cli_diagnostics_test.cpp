// `sinew` prints every reader's warnings through one policy: once each, as
// "warning: FILE:LINE: ELEMENT: MESSAGE" on stderr, and goes on (exit 0).
#include <gtest/gtest.h>

#include <fstream>

#include "support/command.h"

namespace sinew::test {
namespace {

// Body 'b' (line 6) has an inertia no rigid body has; a PathActuator is not imported.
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

size_t count(const std::string& text, const std::string& what) {
    size_t n = 0;
    for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
}

TEST(CliDiagnostics, OsimWarningsArePrintedOnceEachWithFileLineAndElement) {
    const std::string path = tempDir() + "/model.osim";
    std::ofstream(path) << kOsim;
    const CommandResult r = sinew("info " + path);
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(count(r.output, "warning: " + path + ":6: Body 'b': inertia is not physical"), 1u) << r.output;
    EXPECT_EQ(count(r.output, "warning: " + path + ": not imported (Sinew has no counterpart yet): ForceSet: "
                              "PathActuator 'act'"),
              1u)
        << r.output;
}

}  // namespace
}  // namespace sinew::test

// .osim output from the command line: `sinew convert MODEL --out model.osim`
// (the writer chosen by extension) and `sinew surgery ... --osim` (the
// post-operative model for OpenSim beside model.yaml), docs/osim.md.
#include <gtest/gtest.h>

#include <string>

#include "support/command.h"

namespace sinew::test {
namespace {

// The text of <tag> inside the element `<Type name="NAME">` of `xml`, "" if none.
std::string propertyOf(const std::string& xml, const std::string& name, const std::string& tag) {
    const size_t at = xml.find(" name=\"" + name + "\">");
    if (at == std::string::npos) return "";
    const size_t open = xml.find("<" + tag + ">", at);
    if (open == std::string::npos) return "";
    const size_t start = open + tag.size() + 2;
    return xml.substr(start, xml.find("</" + tag + ">", start) - start);
}

TEST(OsimCli, ConvertWritesAnOsimThatEveryCommandReads) {
    const std::string dir = tempDir();
    const CommandResult r = sinew("convert delp1990 --out " + dir + "/delp1990.osim");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("43 muscles"), std::string::npos) << r.output;
    const std::string xml = slurp(dir + "/delp1990.osim");
    EXPECT_NE(xml.find("<OpenSimDocument Version=\"40000\">"), std::string::npos);
    EXPECT_NE(xml.find("<CoordinateCouplerConstraint"), std::string::npos);
    EXPECT_NE(xml.find("<Millard2012EquilibriumMuscle name=\"soleus_r\">"), std::string::npos);
    // And back to the native format through the importer, as any .osim.
    const CommandResult back = sinew("convert " + dir + "/delp1990.osim --out " + dir + "/back.yaml");
    ASSERT_EQ(back.code, 0) << back.output;
    EXPECT_NE(back.output.find("43 muscles"), std::string::npos) << back.output;
}

TEST(OsimCli, SurgeryWritesThePostOperativeModelAsOsimWithOsim) {
    const std::string dir = tempDir() + "/postop";
    const std::string plan = std::string(SINEW_MODELS_DIR) + "/delp1990/surgeries/hamstring-lengthening.yaml";
    const CommandResult r = sinew("surgery delp1990 " + plan + " --vary knee_angle_r=-90:0:30 --osim --out " + dir);
    ASSERT_EQ(r.code, 0) << r.output;
    ASSERT_TRUE(exists(dir + "/model.osim")) << r.output;
    // The lengthened tendon is in the .osim as in the native file: 2 cm on semimembranosus' 0.359 m.
    const std::string xml = slurp(dir + "/model.osim");
    const std::string slack = propertyOf(xml, "semimem_r", "tendon_slack_length");
    ASSERT_FALSE(slack.empty());
    EXPECT_NEAR(std::stod(slack), 0.359 + 0.02, 1e-12) << slack;
    // Without --osim there is no .osim.
    const std::string plain = tempDir() + "/postop";
    ASSERT_EQ(sinew("surgery delp1990 " + plan + " --vary knee_angle_r=-90:0:30 --out " + plain).code, 0);
    EXPECT_FALSE(exists(plain + "/model.osim"));
}

}  // namespace
}  // namespace sinew::test

// The YAML support library (plugins/yaml/support) that the model reader and
// the surgery plan reader share: units, key checking with "did you mean", the
// document's guards named for the kind of file, and the plan reader over them.
#include <gtest/gtest.h>

#include <string>

#include "spec/model_error.h"
#include "surgery/surgery.h"
#include "units.h"
#include "yaml_document.h"
#include "yaml_values.h"

namespace sinew::yaml {
namespace {

TEST(YamlUnits, AmountsBecomeExactSI) {
    double si = 0;
    bool percent = false;
    EXPECT_EQ(parseAmount("1 cm", Quantity::Length, si, percent), "");
    EXPECT_EQ(si, 0.01);
    EXPECT_EQ(parseAmount(" 5 mm ", Quantity::LengthOrPercent, si, percent), "");
    EXPECT_EQ(si, 0.005);
    EXPECT_FALSE(percent);
    EXPECT_EQ(parseAmount("10 %", Quantity::LengthOrPercent, si, percent), "");
    EXPECT_EQ(si, 0.1);
    EXPECT_TRUE(percent);
    // The model files' degree: "8 deg" here is "8" in a model file in degrees.
    EXPECT_EQ(parseAmount("8 deg", Quantity::Angle, si, percent), "");
    EXPECT_EQ(si, 8 * kRadiansPerDegree);
    EXPECT_EQ(parseAmount("1.5 kN", Quantity::Force, si, percent), "");
    EXPECT_EQ(si, 1500.0);
    EXPECT_EQ(parseAmount("10 ms", Quantity::Time, si, percent), "");
    EXPECT_EQ(si, 0.01);
    EXPECT_EQ(parseAmount("0", Quantity::Angle, si, percent), "");  // zero is zero in both
    EXPECT_EQ(si, 0.0);
}

TEST(YamlUnits, BadAmountsSayWhatIsWrong) {
    double si = 0;
    bool percent = false;
    EXPECT_EQ(parseAmount("8", Quantity::Angle, si, percent), "an angle needs its unit: write '8 deg' or '8 rad'");
    EXPECT_EQ(parseAmount("1 cmm", Quantity::LengthOrPercent, si, percent),
              "malformed amount '1 cmm': unknown unit 'cmm' (expected m, cm, mm or %)");
    EXPECT_EQ(parseAmount("2 deg", Quantity::Length, si, percent),
              "malformed amount '2 deg': unit 'deg' does not fit a length (expected m, cm or mm)");
    EXPECT_EQ(parseAmount("1.5 N", Quantity::Number, si, percent),
              "malformed amount '1.5 N': expected a plain number, without a unit");
    EXPECT_EQ(parseAmount("1e400 m", Quantity::Length, si, percent),
              "malformed amount '1e400 m': the number is out of range");
    EXPECT_NE(parseAmount("", Quantity::Force, si, percent).find("expected a force such as '1500 N'"), std::string::npos);
}

TEST(YamlValues, NearestNameIsAtMostTwoEditsAway) {
    const std::vector<std::string> keys = {"name", "mass", "mass_center", "inertia"};
    EXPECT_EQ(nearestName("nam", keys), "name");
    EXPECT_EQ(nearestName("masss", keys), "mass");
    EXPECT_EQ(nearestName("mass_cetner", keys), "mass_center");  // a transposition is one edit
    EXPECT_EQ(nearestName("colour", keys), "");
    EXPECT_EQ(nearestName("ab", {"xy"}), "");  // two edits of two letters is no misspelling
}

// A Document read from text, and its problems by line.
struct Read {
    Document document{"a surgery plan"};
    DocumentProblem problem;
    bool ok = false;
    explicit Read(const std::string& text) { ok = document.loadText(text, problem); }
};

TEST(YamlValues, AnUnknownKeyNamesFileLineAndTheNearestKey) {
    Read r("name: knee\nmas: 3\ncolour: red\n");
    ASSERT_TRUE(r.ok) << r.problem.message;
    Found found("seg.yaml");
    Problems problems("seg.yaml", found);
    const Node root = r.document.root();
    const Fields f(problems, Value{root, root.Mark(), "", root.Mark()}, "segment 'knee'", {"name", "mass"});
    EXPECT_TRUE(f.ok());
    ASSERT_NE(f.find("name"), nullptr);
    try {
        found.raise();
    } catch (const ModelError& e) {
        ASSERT_EQ(e.diagnostics().size(), 2u) << e.what();
        EXPECT_EQ(e.diagnostics()[0].str(),
                  "seg.yaml:2: segment 'knee': unknown key 'mas' (expected one of: name, mass); did you mean 'mass'?");
        EXPECT_EQ(e.diagnostics()[1].str(), "seg.yaml:3: segment 'knee': unknown key 'colour' (expected one of: name, mass)");
    }
}

TEST(YamlValues, TypedValuesReportFileAndLine) {
    Read r("x: [1, two, 3]\n");
    ASSERT_TRUE(r.ok);
    Found found("v.yaml");
    Problems problems("v.yaml", found);
    const Node root = r.document.root();
    const Fields f(problems, Value{root, root.Mark(), "", root.Mark()}, "element", {"x"});
    std::vector<double> x;
    f.required("x", x, Scale{kRadiansPerDegree, false});
    EXPECT_FALSE(found.empty());
    try {
        found.raise();
    } catch (const ModelError& e) {
        ASSERT_EQ(e.diagnostics().size(), 1u);
        EXPECT_EQ(e.diagnostics()[0].str(), "v.yaml:1: element: x[1]: expected a number, got 'two'");
    }
    ASSERT_EQ(x.size(), 3u);
    EXPECT_EQ(x[2], 3 * kRadiansPerDegree);
}

TEST(YamlDocument, TheGuardsNameTheKindOfFile) {
    Read second("a: 1\n---\nb: 2\n");
    EXPECT_FALSE(second.ok);
    EXPECT_EQ(second.problem.message, "a second YAML document (after '---'); a surgery plan holds one document");
    EXPECT_EQ(second.problem.mark.line + 1, 2);
    Read control(std::string("a: 1\nb: x\x01y\n"));
    EXPECT_FALSE(control.ok);
    EXPECT_NE(control.problem.message.find("a control character (byte 0x01) in the file; a surgery plan is text"),
              std::string::npos)
        << control.problem.message;
    EXPECT_EQ(control.problem.mark.line + 1, 2);
    Read deep(std::string(200, '[') + std::string(200, ']') + "\n");
    EXPECT_FALSE(deep.ok);
    EXPECT_NE(deep.problem.message.find("nested more than 100 deep"), std::string::npos) << deep.problem.message;
    Document model;  // a model file by default, as the model reader reads it
    DocumentProblem p;
    EXPECT_FALSE(model.loadText("a: 1\n---\n", p));
    EXPECT_NE(p.message.find("a model file holds one document"), std::string::npos) << p.message;
}

}  // namespace
}  // namespace sinew::yaml

namespace sinew {
namespace {

// The plan reader goes through the same guards and key checking as the model reader.
std::string planError(const std::string& text) {
    try {
        readSurgeryPlanText(text, "plan.yaml");
    } catch (const ModelError& e) {
        return e.what();
    }
    return "";
}

TEST(SurgeryPlanYaml, AnUnknownKeyOrOpSaysWhatWasMeant) {
    const std::string head = "sinew_surgery_plan: 1\nname: x\noperations:\n";
    EXPECT_NE(planError(head + "  - {op: lengthen_tendon, muscle: soleus_r, amout: 1 cm}\n")
                  .find("plan.yaml:4: operation 1 (lengthen_tendon): unknown key 'amout' (expected one of: op, "
                        "description, muscles, muscle, amount); did you mean 'amount'?"),
              std::string::npos);
    EXPECT_NE(planError(head + "  - {op: lengthen_tendn, muscle: soleus_r, amount: 1 cm}\n")
                  .find("; did you mean 'lengthen_tendon'?"),
              std::string::npos);
}

TEST(SurgeryPlanYaml, HostileTextIsRefusedByLine) {
    const std::string head = "sinew_surgery_plan: 1\nname: x\noperations:\n";
    // A raw control byte: yaml-cpp would read it silently.
    EXPECT_NE(planError(head + "  - {op: lengthen_tendon, muscle: sol\x02us_r, amount: 1 cm}\n")
                  .find("plan.yaml:4: a control character (byte 0x02) in the file; a surgery plan is text"),
              std::string::npos);
    // Aliases that expand beyond any sensible sharing (the "billion laughs").
    std::string bomb = "a: &a [x, x, x, x, x, x, x, x, x, x]\n";
    for (char c = 'b'; c <= 'k'; ++c) {
        const char p = static_cast<char>(c - 1);
        bomb += std::string(1, c) + ": &" + c + " [*" + p + ", *" + p + ", *" + p + ", *" + p + ", *" + p + ", *" +
                p + ", *" + p + ", *" + p + ", *" + p + ", *" + p + "]\n";
    }
    EXPECT_NE(planError(bomb).find("aliases expand the file"), std::string::npos) << planError(bomb);
    // A function in a plan is the model format's (here with a quoted number, which is text there).
    EXPECT_NE(planError(head + "  - op: set\n    muscle: soleus_r\n    parameter: active_force_length\n"
                               "    function: {type: constant, value: '1'}\n")
                  .find("plan.yaml:7: operation 1 (set): function.value: expected a number, got quoted text '1'"),
              std::string::npos)
        << planError(head + "  - op: set\n    muscle: soleus_r\n    parameter: active_force_length\n"
                            "    function: {type: constant, value: '1'}\n");
}

TEST(SurgeryPlanYaml, APlanInMemoryReadsAsAFileDoes) {
    const SurgeryPlan p = readSurgeryPlanText(
        "sinew_surgery_plan: 1\nname: x\noperations:\n  - {op: lengthen_tendon, muscle: soleus_r, amount: 5 mm}\n",
        "plan.yaml");
    ASSERT_EQ(p.operations.size(), 1u);
    EXPECT_EQ(p.operations[0].amount, 0.005);
    EXPECT_EQ(p.operations[0].at("amount").line, 4);
    EXPECT_EQ(p.file, "plan.yaml");
}

}  // namespace
}  // namespace sinew

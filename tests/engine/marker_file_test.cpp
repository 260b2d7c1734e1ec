// The .trc reader (engine/motion/marker_file): units to metres, missing
// entries, bad files named by line, and OpenSim's frame averaging.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "motion/marker_file.h"
#include "spec/model_error.h"
#include "support/command.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

std::string writeFile(const std::string& name, const std::string& text) {
    static const std::string dir = tempDir();
    const std::string path = dir + "/" + name;
    std::ofstream(path) << text;
    return path;
}

std::string errorOf(const std::string& text) {
    try {
        readMarkerFile(writeFile("bad.trc", text), DiagnosticPolicy::quiet());
    } catch (const ModelError& e) {
        return e.what();
    }
    return "";
}

const std::string kHeader =
    "PathFileType\t4\t(X/Y/Z)\tx.trc\n"
    "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n";

std::string header(const std::string& units, int frames = 3) {
    return kHeader + "100\t100\t" + std::to_string(frames) + "\t2\t" + units + "\t100\t1\t" + std::to_string(frames) +
           "\n"
           "Frame#\tTime\tA\t\t\tB\t\t\n"
           "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
           "\n";
}

TEST(marker_file, MillimetresToMetresAndMissingEntries) {
    const std::string path = writeFile("a.trc", header("mm") +
                                                    "1\t0.00\t1000\t2000\t3000\t10\t20\t30\n"
                                                    "2\t0.01\t1001\t2000\t3000\t\t\t\n"
                                                    "3\t0.02\tNaN\tNaN\tNaN\t12\t\t32\t\n");
    const MarkerTrajectories m = readMarkerFile(path);
    ASSERT_EQ(m.names, (std::vector<std::string>{"A", "B"}));
    ASSERT_EQ(m.numFrames(), 3u);
    EXPECT_EQ(m.time, (std::vector<double>{0.0, 0.01, 0.02}));
    EXPECT_EQ(m.frameNumbers, (std::vector<int>{1, 2, 3}));
    EXPECT_DOUBLE_EQ(m.position(0, 0)[0], 1.0);
    EXPECT_DOUBLE_EQ(m.position(0, 0)[2], 3.0);
    EXPECT_DOUBLE_EQ(m.position(1, 0)[0], 1.001);
    EXPECT_DOUBLE_EQ(m.position(0, 1)[1], 0.02);
    EXPECT_FALSE(m.isMissing(0, 1));
    EXPECT_TRUE(m.isMissing(1, 1));
    EXPECT_TRUE(m.isMissing(2, 0));
    EXPECT_TRUE(m.isMissing(2, 1));  // one blank component: the whole marker is missing, as in OpenSim
    EXPECT_EQ(m.findMarker("B"), 1);
    EXPECT_EQ(m.findMarker("C"), -1);
    EXPECT_EQ(m.lines[0], 7);
    EXPECT_DOUBLE_EQ(m.dataRate, 100);
}

TEST(marker_file, MetresAsWritten) {
    const MarkerTrajectories m = readMarkerFile(writeFile("m.trc", header("m", 1) + "1\t0\t1\t2\t3\t4\t5\t6\n"));
    EXPECT_DOUBLE_EQ(m.position(0, 1)[2], 6.0);
    EXPECT_EQ(m.units, "m");
}

TEST(marker_file, BadFilesNamedByLine) {
    EXPECT_NE(errorOf("Hello\n").find("bad.trc:1: not a .trc file"), std::string::npos) << errorOf("Hello\n");
    const std::string unit = errorOf(header("inch") + "1\t0\t1\t2\t3\t4\t5\t6\n");
    EXPECT_NE(unit.find("bad.trc:3: Units must be mm or m, got 'inch'"), std::string::npos) << unit;
    const std::string ragged = errorOf(header("mm") + "1\t0\t1\t2\t3\t4\t5\t6\n2\t0.1\t1\t2\t3\t4\n");
    EXPECT_NE(ragged.find("bad.trc:8: a row of 6 fields"), std::string::npos) << ragged;
    const std::string backwards = errorOf(header("mm") + "1\t0.1\t1\t2\t3\t4\t5\t6\n2\t0.1\t1\t2\t3\t4\t5\t6\n");
    EXPECT_NE(backwards.find("bad.trc:8: time must increase"), std::string::npos) << backwards;
    const std::string word = errorOf(header("mm") + "1\t0\t1\t2\tx3\t4\t5\t6\n");
    EXPECT_NE(word.find("bad.trc:7: marker 'A' Z: expected a number, got 'x3'"), std::string::npos) << word;
    std::string names = header("mm");
    names.replace(names.find("B\t"), 1, "");
    const std::string count = errorOf(names + "1\t0\t1\t2\t3\t4\t5\t6\n");
    EXPECT_NE(count.find("bad.trc:4: 1 marker names, but NumMarkers (line 3) says 2"), std::string::npos) << count;
    std::string xyz = header("mm");
    xyz.replace(xyz.find("Y2"), 2, "Q2");
    const std::string label = errorOf(xyz + "1\t0\t1\t2\t3\t4\t5\t6\n");
    EXPECT_NE(label.find("bad.trc:5: expected the label 'Y2' for marker 'B', got 'Q2'"), std::string::npos) << label;
    EXPECT_NE(errorOf(header("mm")).find("no frames"), std::string::npos);
    std::string noUnits = kHeader;
    noUnits.replace(noUnits.find("Units"), 5, "Unitz");
    const std::string missing = errorOf(noUnits + "100\t100\t1\t2\tmm\t100\t1\t1\n");
    EXPECT_NE(missing.find("bad.trc:3: the header has no 'Units'"), std::string::npos) << missing;
}

TEST(marker_file, NumFramesDisagreeingIsAWarning) {
    std::vector<Diagnostic> warnings;
    const MarkerTrajectories m = readMarkerFile(writeFile("n.trc", header("mm", 5) + "1\t0\t1\t2\t3\t4\t5\t6\n"),
                                                DiagnosticPolicy::collecting(warnings));
    EXPECT_EQ(m.numFrames(), 1u);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].str().find("NumFrames=5 but the file has 1 frames"), std::string::npos);
}

TEST(marker_file, AverageFramesAsOpenSim) {
    const MarkerTrajectories m = readMarkerFile(writeFile("avg.trc", header("m", 4) +
                                                                         "1\t0.0\t1\t0\t0\t\t\t\n"
                                                                         "2\t0.1\t2\t0\t0\t\t\t\n"
                                                                         "3\t0.2\t3\t0\t0\t\t\t\n"
                                                                         "4\t0.3\t4\t0\t0\t\t\t\n"));
    size_t first, last;
    // MarkerData::findFrameRange: the last frame at or before the start, the first at or after the end.
    findFrameRange(m, 0.15, 0.25, first, last);
    EXPECT_EQ(first, 1u);
    EXPECT_EQ(last, 3u);
    findFrameRange(m, 0.1, 0.2, first, last);
    EXPECT_EQ(first, 1u);
    EXPECT_EQ(last, 2u);
    findFrameRange(m, -1, 9, first, last);
    EXPECT_EQ(first, 0u);
    EXPECT_EQ(last, 3u);
    EXPECT_THROW(findFrameRange(m, 0.3, 0.1, first, last), std::invalid_argument);

    std::vector<Diagnostic> warnings;
    const MarkerTrajectories a = averageFrames(m, 0.1, 0.2, 0.5, DiagnosticPolicy::collecting(warnings));
    ASSERT_EQ(a.numFrames(), 1u);
    EXPECT_DOUBLE_EQ(a.time[0], 0.1);
    EXPECT_EQ(a.frameNumbers[0], 2);
    EXPECT_DOUBLE_EQ(a.position(0, 0)[0], 2.5);
    EXPECT_TRUE(a.isMissing(0, 1));
    // A moves 1 m > 0.5 m, B is missing throughout.
    ASSERT_EQ(warnings.size(), 2u);
    EXPECT_NE(warnings[0].str().find("marker 'A': moves 1"), std::string::npos) << warnings[0].str();
    EXPECT_NE(warnings[1].str().find("marker 'B': missing in frames 2 to 3"), std::string::npos) << warnings[1].str();
}

TEST(marker_file, Subject01Walk) {
    std::string dir;
    if (!referenceDir("opensim-pipelines/gait2354", dir)) GTEST_SKIP() << "no ../shared/reference/opensim-pipelines";
    const MarkerTrajectories m = readMarkerFile(dir + "/subject01_walk1.trc");
    EXPECT_EQ(m.numMarkers(), 41u);
    EXPECT_EQ(m.numFrames(), 151u);
    EXPECT_EQ(m.names[0], "R.ASIS");
    EXPECT_DOUBLE_EQ(m.position(0, 0)[0], 0.61724762);  // 617.247620 mm
    EXPECT_DOUBLE_EQ(m.time[1], 0.017);
}

}  // namespace
}  // namespace sinew::test

// The motion-file reader (engine/motion): OpenSim legacy and version-3 headers,
// plain and path-style labels, CSV; bad files named by line.
#include <gtest/gtest.h>

#include <fstream>

#include "motion/motion_file.h"
#include "spec/model_error.h"
#include "support/command.h"

namespace sinew::test {
namespace {

std::string writeFile(const std::string& name, const std::string& text) {
    static const std::string dir = tempDir();
    const std::string path = dir + "/" + name;
    std::ofstream(path) << text;
    return path;
}

std::string errorOf(const std::string& name, const std::string& text) {
    try {
        readMotionFile(writeFile(name, text));
    } catch (const ModelError& e) {
        return e.what();
    }
    return "";
}

TEST(motion_file, LegacyHeaderTabsAndDegrees) {
    const MotionTable m = readMotionFile(writeFile("a.mot",
                                                   "Coordinates\nversion=1\nnRows=2\nnColumns=3\ninDegrees=yes\n\n"
                                                   "Units are S.I. units\nendheader\n"
                                                   "time\tknee_angle_r\tpelvis_tx\n"
                                                   "      0.0\t  -10.5\t 0.25\n 0.5\t-20\t0.5\n"));
    EXPECT_TRUE(m.inDegrees);
    ASSERT_EQ(m.labels, (std::vector<std::string>{"knee_angle_r", "pelvis_tx"}));
    ASSERT_EQ(m.time, (std::vector<double>{0.0, 0.5}));
    EXPECT_EQ(m.rows[0], (std::vector<double>{-10.5, 0.25}));
    EXPECT_EQ(m.rows[1], (std::vector<double>{-20, 0.5}));
}

TEST(motion_file, Version3HeaderWithPathLabels) {
    const MotionTable m =
        readMotionFile(writeFile("b.sto",
                                 "DataType=double\nversion=3\nOpenSimVersion=4.4\ninDegrees=no\nendheader\n"
                                 "time /jointset/knee_r/knee_angle_r/value /jointset/knee_r/knee_angle_r/speed\n"
                                 "0 -1.5 0.1\n"));
    EXPECT_FALSE(m.inDegrees);
    ASSERT_EQ(m.labels.size(), 2u);
    EXPECT_EQ(coordinateOfLabel(m.labels[0]), "knee_angle_r");
    EXPECT_EQ(coordinateOfLabel(m.labels[1]), "");  // a speed, not a coordinate value
    EXPECT_EQ(coordinateOfLabel("hip_flexion_r"), "hip_flexion_r");
    EXPECT_EQ(coordinateOfLabel("/forceset/soleus_r|length"), "");
}

TEST(motion_file, CsvWithTimeColumnAnywhere) {
    const MotionTable m = readMotionFile(writeFile("c.csv", "knee_angle_r,time\n-10,0\n-20,0.1\n"));
    ASSERT_EQ(m.labels, (std::vector<std::string>{"knee_angle_r"}));
    EXPECT_EQ(m.time, (std::vector<double>{0, 0.1}));
    EXPECT_EQ(m.rows[1][0], -20);
}

TEST(motion_file, ErrorsNameFileAndLine) {
    const std::string noHeader = errorOf("d.mot", "time\tq\n0\t1\n");
    EXPECT_NE(noHeader.find("d.mot:2: no 'endheader' line"), std::string::npos) << noHeader;
    const std::string width = errorOf("e.mot", "endheader\ntime\tq\n0\t1\n0.1\n");
    EXPECT_NE(width.find("e.mot:4: a row of 1 values, but there are 2 column labels"), std::string::npos) << width;
    const std::string number = errorOf("f.mot", "endheader\ntime\tq\n0\tabc\n");
    EXPECT_NE(number.find("f.mot:3: column 'q': expected a finite number, got 'abc'"), std::string::npos) << number;
    const std::string backwards = errorOf("g.csv", "time,q\n1,0\n0.5,0\n");
    EXPECT_NE(backwards.find("g.csv:3: time goes backwards"), std::string::npos) << backwards;
    const std::string noTime = errorOf("h.csv", "q,r\n1,0\n");
    EXPECT_NE(noTime.find("h.csv:1: no 'time' column"), std::string::npos) << noTime;
    const std::string twice = errorOf("i.csv", "time,q,q\n1,0,0\n");
    EXPECT_NE(twice.find("i.csv:1: column label 'q' appears twice"), std::string::npos) << twice;
    const std::string degrees = errorOf("j.mot", "inDegrees=maybe\nendheader\n");
    EXPECT_NE(degrees.find("j.mot:1: inDegrees must be yes or no"), std::string::npos) << degrees;
    const std::string missing = errorOf("k.mot", "");
    EXPECT_NE(missing.find("no 'endheader'"), std::string::npos) << missing;
}

// OpenSim's Storage trusts nRows and nColumns; Sinew reads the data and says
// where the header disagrees, naming the file, the header line and both numbers.
TEST(motion_file, HeaderCountsThatDisagreeWithTheDataAreWarnings) {
    const std::string path = writeFile("counts.mot",
                                       "walk\nversion=1\nnRows=5\nnColumns=4\ninDegrees=yes\nendheader\n"
                                       "time\tknee_angle_r\thip_flexion_r\n0\t-10\t5\n0.1\t-20\t6\n");
    const MotionTable m = readMotionFile(path);
    ASSERT_EQ(m.rows.size(), 2u);  // the data, not the header
    ASSERT_EQ(m.warnings.size(), 2u);
    EXPECT_EQ(m.warnings[0], path + ":3: the header says nRows=5 but the file has 2 rows of data "
                                    "(OpenSim would trust the header; Sinew reads all 2)");
    EXPECT_EQ(m.warnings[1], path + ":4: the header says nColumns=4 but the file has 3 columns (time included) "
                                    "(OpenSim would trust the header; Sinew reads all 3)");
    // Counts that agree, or no counts (version 3, CSV), say nothing.
    EXPECT_TRUE(readMotionFile(writeFile("agree.mot", "nRows=2\nnColumns=2\nendheader\ntime\tq\n0\t1\n1\t2\n"))
                    .warnings.empty());
    EXPECT_TRUE(readMotionFile(writeFile("v3.sto", "version=3\nendheader\ntime\tq\n0\t1\n")).warnings.empty());
}

TEST(motion_file, RowsKnowTheirLines) {
    const MotionTable m =
        readMotionFile(writeFile("lines.mot", "inDegrees=no\nendheader\n\ntime\tq\n0\t1\n\n0.5\t2\n"));
    EXPECT_EQ(m.labelLine, 4);
    EXPECT_EQ(m.lines, (std::vector<int>{5, 7}));  // blank lines skipped, still counted
    const MotionTable c = readMotionFile(writeFile("lines.csv", "time,q\n0,1\n0.5,2\n"));
    EXPECT_EQ(c.labelLine, 1);
    EXPECT_EQ(c.lines, (std::vector<int>{2, 3}));
}

}  // namespace
}  // namespace sinew::test

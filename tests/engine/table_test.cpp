// Tables: a unit per number column, shown in display units (radians as
// degrees, bit for bit as the analyses used to write them); and findPeak, the
// one peak rule of the commands that print peaks.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "table/table.h"
#include "table/table_peak.h"

namespace sinew {
namespace {

TEST(TableUnits, RadiansAreShownInDegreesAndNothingElseChanges) {
    EXPECT_EQ(displayUnitOf("rad").unit, "deg");
    EXPECT_EQ(displayUnitOf("rad").scale, 180.0 / M_PI);
    EXPECT_EQ(displayUnitOf("rad/s").unit, "deg/s");
    EXPECT_EQ(displayScaleOf("rad/s"), 180.0 / M_PI);
    for (const char* u : {"", "m", "N", "N m", "s", "deg", "radius"}) {
        EXPECT_EQ(displayUnitOf(u).unit, u);
        EXPECT_EQ(displayScaleOf(u), 1.0) << u;
    }
    Table t;
    const int angle = t.addNumberColumn("knee_angle_r", "rad");
    const int length = t.addNumberColumn("mt_length", "m");
    const int plain = t.addNumberColumn("pose");
    const int text = t.addTextColumn("muscle");
    EXPECT_EQ(t.column(angle).unit, "rad");
    EXPECT_EQ(t.column(plain).unit, "");
    EXPECT_EQ(t.column(text).unit, "");
    t.appendRows(3);
    const double degrees[3] = {-120.0, -1.875, 37.5};
    for (size_t r = 0; r < 3; ++r) {
        // As a grid in degrees is built (each value converted on its own).
        t.set(r, angle, degrees[r] * (M_PI / 180.0));
        t.set(r, length, 0.1 * (r + 1));
        t.set(r, plain, -0.0);
    }
    for (size_t r = 0; r < 3; ++r) {
        // What the analyses wrote before tables held SI: q * (180 / pi), the same bits.
        EXPECT_EQ(t.displayNumber(r, angle), t.number(r, angle) * (180.0 / M_PI));
        EXPECT_NEAR(t.displayNumber(r, angle), degrees[r], 1e-12);
        EXPECT_EQ(t.displayNumber(r, length), 0.1 * (r + 1));
        EXPECT_TRUE(std::signbit(t.displayNumber(r, plain)));  // shown as stored, -0 included
    }
}

Table column(const std::vector<double>& values) {
    Table t;
    t.addTextColumn("label");
    t.addNumberColumn("moment", "N m");
    t.appendRows(values.size());
    for (size_t r = 0; r < values.size(); ++r) t.set(r, 1, values[r]);
    return t;
}

TEST(FindPeak, TheExtremeOfEachKindAndItsFirstRow) {
    const Table t = column({3.0, -7.0, 7.0, -7.0, 5.0, 7.0});
    const auto max = findPeak(t, 1, PeakKind::Maximum);
    const auto min = findPeak(t, 1, PeakKind::Minimum);
    const auto largest = findPeak(t, 1, PeakKind::LargestMagnitude);
    ASSERT_TRUE(max && min && largest);
    EXPECT_EQ(max->row, 2u);  // 7 at rows 2 and 5: the first
    EXPECT_EQ(max->value, 7.0);
    EXPECT_EQ(min->row, 1u);  // -7 at rows 1 and 3
    EXPECT_EQ(min->value, -7.0);
    EXPECT_EQ(largest->row, 1u);  // |-7| = |7|: the first of rows 1, 2, 3, 5, with its sign
    EXPECT_EQ(largest->value, -7.0);
}

TEST(FindPeak, NaNIsNeverAPeakAndAnEmptyColumnHasNone) {
    const Table t = column({NAN, 2.0, NAN, -4.0, NAN});
    EXPECT_EQ(findPeak(t, 1, PeakKind::Maximum)->row, 1u);
    EXPECT_EQ(findPeak(t, 1, PeakKind::Minimum)->row, 3u);
    EXPECT_EQ(findPeak(t, 1, PeakKind::LargestMagnitude)->value, -4.0);
    EXPECT_FALSE(findPeak(column({NAN, NAN}), 1, PeakKind::Maximum));
    EXPECT_FALSE(findPeak(column({}), 1, PeakKind::LargestMagnitude));
    // One row: it is every kind of peak, whatever its sign (callers decide what to print).
    EXPECT_EQ(findPeak(column({-2.0}), 1, PeakKind::Maximum)->value, -2.0);
    EXPECT_EQ(findPeak(column({0.0}), 1, PeakKind::LargestMagnitude)->value, 0.0);
}

TEST(FindPeak, RefusesTextAndMissingColumns) {
    const Table t = column({1.0});
    EXPECT_THROW(findPeak(t, 0, PeakKind::Maximum), std::invalid_argument);
    try {
        findPeak(t, 2, PeakKind::Maximum);
        FAIL() << "expected a throw";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("column 2 of a table of 2 columns"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace sinew

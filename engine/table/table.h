// The one table type analyses return: named columns of numbers or text.
//
// Numbers are stored row-major in one array (an analysis fills a row at a time
// and a writer reads a row at a time); each text column has its own array.
//
// Numbers are SI and each number column says its unit ("rad", "m", "N",
// "N m", "s"; "" for counts and ratios). Writers show them in the units people
// read (displayUnitOf: radians as degrees), so that analyses never convert.
#pragma once

#include <string>
#include <vector>

namespace sinew {

/// How numbers stored in one unit are shown: the unit written in files and
/// labels, and the factor from the stored value to the shown one.
struct DisplayUnit {
    std::string unit;
    double scale = 1.0;  ///< shown = stored x scale
};

/// Radians ("rad", and "rad/..." as "rad/s") are shown in degrees, scaled by
/// 180/pi; every other unit as it is stored (scale 1).
DisplayUnit displayUnitOf(const std::string& storedUnit);
/// displayUnitOf(storedUnit).scale, without building the unit's text.
double displayScaleOf(const std::string& storedUnit);

class Table {
public:
    struct Column {
        std::string name;
        bool isText = false;
        size_t slot = 0;   ///< index among the number columns, or among the text columns
        std::string unit;  ///< of the stored numbers ("" for text, counts and ratios)
    };

    /// Adds a column; all columns must be added before the first row.
    /// `unit` is the unit of the stored numbers (SI, e.g. "rad", "m", "N m").
    int addNumberColumn(const std::string& name, const std::string& unit = "");
    int addTextColumn(const std::string& name);

    /// Appends `count` rows (numbers 0, text empty) and returns the first new row.
    size_t appendRows(size_t count = 1);

    size_t numRows() const { return rows_; }
    size_t numColumns() const { return columns_.size(); }
    const Column& column(size_t i) const { return columns_[i]; }
    /// Index of the column with this name, or -1.
    int findColumn(const std::string& name) const;

    void set(size_t row, size_t col, double v) { numbers_[row * numberColumns_ + columns_[col].slot] = v; }
    void set(size_t row, size_t col, std::string s) { text_[columns_[col].slot][row] = std::move(s); }
    /// The stored (SI) number.
    double number(size_t row, size_t col) const { return numbers_[row * numberColumns_ + columns_[col].slot]; }
    /// The number as people read it (displayUnitOf the column's unit: degrees for radians).
    double displayNumber(size_t row, size_t col) const;
    /// The number cells of a row, contiguous, in column order with text columns
    /// skipped (for analyses that fill a whole row at once).
    double* numbersOfRow(size_t row) { return &numbers_[row * numberColumns_]; }
    const std::string& text(size_t row, size_t col) const { return text_[columns_[col].slot][row]; }

private:
    std::vector<Column> columns_;
    size_t rows_ = 0;
    size_t numberColumns_ = 0;
    std::vector<double> numbers_;                 // rows_ x numberColumns_
    std::vector<std::vector<std::string>> text_;  // per text column
};

}  // namespace sinew

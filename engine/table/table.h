// The one table type analyses return: named columns of numbers or text.
//
// Numbers are stored row-major in one array (an analysis fills a row at a time
// and a writer reads a row at a time); each text column has its own array.
#pragma once

#include <string>
#include <vector>

namespace sinew {

class Table {
public:
    struct Column {
        std::string name;
        bool isText = false;
        size_t slot = 0;  ///< index among the number columns, or among the text columns
    };

    /// Adds a column; all columns must be added before the first row.
    int addNumberColumn(const std::string& name);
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
    double number(size_t row, size_t col) const { return numbers_[row * numberColumns_ + columns_[col].slot]; }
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

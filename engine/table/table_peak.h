// The peak of a number column of a Table, by one rule for every command that
// reports peaks (sinew sweep's totals, sinew surgery's summary).
#pragma once

#include <cstddef>
#include <optional>

#include "table/table.h"

namespace sinew {

/// Which extreme a peak is.
enum class PeakKind {
    Maximum,           ///< the largest value (the peak in the positive direction)
    Minimum,           ///< the smallest value (the peak in the negative direction)
    LargestMagnitude,  ///< the value of largest |value|, with its sign
};

struct TablePeak {
    size_t row = 0;     ///< where the peak is
    double value = 0;   ///< the stored (SI) number there
};

/// The peak of number column `column` over all rows. The rule: the row whose
/// value is the extreme of `kind`; when several rows share it, the first of
/// them; NaN cells are never a peak. Empty (std::nullopt) when the table has no
/// rows or only NaN in the column.
/// @throws std::invalid_argument if `column` is not a number column of `table`.
std::optional<TablePeak> findPeak(const Table& table, size_t column, PeakKind kind);

}  // namespace sinew

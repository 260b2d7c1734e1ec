#include "table/table_peak.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace sinew {

std::optional<TablePeak> findPeak(const Table& table, size_t column, PeakKind kind) {
    if (column >= table.numColumns())
        throw std::invalid_argument("findPeak: column " + std::to_string(column) + " of a table of " +
                                    std::to_string(table.numColumns()) + " columns");
    if (table.column(column).isText)
        throw std::invalid_argument("findPeak: column '" + table.column(column).name + "' holds text");
    std::optional<TablePeak> peak;
    for (size_t r = 0; r < table.numRows(); ++r) {
        const double v = table.number(r, column);
        if (std::isnan(v)) continue;
        // Strictly beyond the peak so far: a tie keeps the earlier row.
        const bool beyond = !peak                                   ? true
                            : kind == PeakKind::Maximum             ? v > peak->value
                            : kind == PeakKind::Minimum             ? v < peak->value
                                                                    : std::abs(v) > std::abs(peak->value);
        if (beyond) peak = TablePeak{r, v};
    }
    return peak;
}

}  // namespace sinew

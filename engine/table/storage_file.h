// OpenSim's Storage (.sto / .mot) text layout for time series, legacy header:
// name, version=1, nRows, nColumns, inDegrees, endheader, then a tab-separated
// label line and one line per row. OpenSim's plotter and scripts read it.
#pragma once

#include <functional>
#include <string>

#include "table/table.h"

namespace sinew {

/// Writes `table` atomically. Columns stored in radians (Table::Column::unit,
/// displayUnitOf) and columns for which `isAngle(index)` holds are converted
/// from radians to degrees; the header then says inDegrees=yes.
void writeStorageFile(const Table& table, const std::string& path, const std::string& name,
                      const std::function<bool(size_t column)>& isAngle = {});

}  // namespace sinew

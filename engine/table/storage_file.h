// OpenSim's Storage (.sto / .mot) text layout for time series, legacy header:
// name, version=1, nRows, nColumns, inDegrees, endheader, then a tab-separated
// label line and one line per row. OpenSim's plotter and scripts read it.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "table/table.h"

namespace sinew {

/// Writes `table` atomically. Columns stored in radians (Table::Column::unit,
/// displayUnitOf) and columns for which `isAngle(index)` holds are converted
/// from radians to degrees; the header then says inDegrees=yes.
void writeStorageFile(const Table& table, const std::string& path, const std::string& name,
                      const std::function<bool(size_t column)>& isAngle = {});

/// Writes a motion atomically as OpenSim's coordinates file (.mot, named
/// "Coordinates", as its IK and Scale tools write them): `time` (s), then one
/// column per coordinate, values[i][j] of coordinates[j] at time[i] (rad or m);
/// the `rotational` columns are written in degrees (inDegrees=yes).
/// @throws std::invalid_argument unless every row has one value per coordinate.
void writeMotionFile(const std::string& path, const std::vector<std::string>& coordinates,
                     const std::vector<bool>& rotational, const std::vector<double>& time,
                     const std::vector<std::vector<double>>& values);

}  // namespace sinew

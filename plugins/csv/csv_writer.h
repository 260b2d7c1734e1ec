#pragma once

#include "plugin/registry.h"

namespace sinew {

/// Comma-separated values: a header of column names, one line per row.
/// Numbers with 10 significant digits (sub-micrometre for lengths in metres),
/// in their display units: columns stored in radians are written in degrees
/// (displayUnitOf); the column names carry no units.
class CsvWriter final : public TableWriter {
public:
    void write(const Table& table, const std::string& path) const override;
};

}  // namespace sinew

// Reading motions: OpenSim .mot/.sto tables and CSV files of coordinate values over time.
//
// Used by `sinew analyze` (per-frame muscle geometry) and meant for forward
// dynamics too. Accepted:
// - OpenSim legacy headers: a name line, then `version=1`, `nRows=`, `nColumns=`,
//   `inDegrees=yes|no` (any order, other lines are free text), `endheader`;
// - OpenSim version-3 headers: `key=value` lines (`DataType=double`, `version=3`,
//   `inDegrees=...`), `endheader`;
// - CSV (`.csv`): a first line of comma-separated labels, one of them `time`.
// After the header: one line of column labels, then one row of numbers per frame,
// separated by tabs or spaces (commas for CSV). The `time` column (first, or
// named `time`) is taken out into MotionTable::time.
#pragma once

#include <string>
#include <vector>

#include "spec/diagnostics.h"

namespace sinew {

/// A motion read from a file: values exactly as written (no unit conversion).
struct MotionTable {
    std::vector<std::string> labels;            ///< column labels, the time column excluded
    std::vector<double> time;                   ///< s, one per row, non-decreasing
    std::vector<std::vector<double>> rows;      ///< rows[i][j]: value of labels[j] at time[i]
    bool inDegrees = false;                     ///< rotational values are in degrees (`inDegrees=yes`)
    std::string file;                           ///< path as given
    int labelLine = 0;                          ///< line (from 1) of the column labels
    std::vector<int> lines;                     ///< lines[i]: line (from 1) of row i, for messages
    /// What the reader noticed but read past, each naming the file and line:
    /// a header `nRows` or `nColumns` that disagrees with the data (OpenSim's
    /// Storage trusts the header; Sinew reads the data and says so). The text
    /// (Diagnostic::str()) of the warnings given to readMotionFile's policy.
    std::vector<std::string> warnings;
};

/// Reads a .mot, .sto or .csv motion.
/// @throws ModelError naming file and line: unreadable file, no `endheader`, no
/// time column, a row of the wrong width, a value that is not a number, time
/// going backwards, duplicate labels. A header count that disagrees with the
/// data is a warning (to `diagnostics`, and kept in MotionTable::warnings), not
/// an error.
MotionTable readMotionFile(const std::string& path, const DiagnosticPolicy& diagnostics = {});

/// The coordinate a column label holds the value of: a plain label is itself
/// (`knee_angle_r`); a path label `/jointset/knee_r/knee_angle_r/value` gives
/// `knee_angle_r`; any other path (a speed, `/forceset/...`) gives "".
std::string coordinateOfLabel(const std::string& label);

}  // namespace sinew

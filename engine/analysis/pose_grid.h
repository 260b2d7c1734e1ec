// A grid of poses: a base pose with some coordinates varied over value lists
// (the Cartesian product; the first varied coordinate changes slowest).
#pragma once

#include <string>
#include <vector>

namespace sinew {

class Model;

/// The most poses a grid may have (makePoseGrid refuses more).
constexpr size_t kMaxPoses = 100000000;

/// The most rows a sweep table may have (poses x muscles): about 10 GB.
constexpr size_t kMaxSweepRows = 50000000;

struct PoseGrid {
    struct Axis {
        int coordinate = -1;          ///< index into Model::coordinates()
        std::vector<double> values;   ///< rad or m
    };
    std::vector<double> base;         ///< every independent coordinate, rad or m
    std::vector<Axis> axes;

    size_t size() const;
    /// Writes pose number `index` into `pose`.
    void pose(size_t index, std::vector<double>& pose) const;
};

/// The values FROM, FROM+STEP, ... up to TO inclusive (within 1e-9 of a step).
/// Throws std::invalid_argument if STEP is 0, has the wrong sign, or gives more
/// than `maxCount` values.
std::vector<double> rangeValues(double from, double to, double step, size_t maxCount = 10000000);

/// Builds a grid from command-line style specs, in display units (degrees for
/// rotational coordinates): `vary` items "COORD=FROM:TO:STEP" (or "COORD=V1,V2,..."),
/// `set` items "COORD=VALUE". Throws ModelError for unknown or locked coordinates,
/// malformed values and unreachable poses.
PoseGrid makePoseGrid(const Model& model, const std::vector<std::string>& vary, const std::vector<std::string>& set);

}  // namespace sinew

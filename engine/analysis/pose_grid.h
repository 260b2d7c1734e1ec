// A grid of poses: a base pose with some coordinates varied over value lists
// (the Cartesian product; the first varied coordinate changes slowest).
//
// PoseGridBuilder makes one from typed SI values and checks it; the command
// line's text grammar ("knee_angle_r=-120:0:5", in degrees) is the CLI's own
// (tools/sinew/pose_grid_args.h) and ends in this builder.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace sinew {

class Model;

/// The most poses a grid may have (PoseGridBuilder::build refuses more).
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

/// Builds a PoseGrid from values in SI units (rad for rotational coordinates,
/// m for translational ones), checking each call's arguments:
///
///     PoseGrid grid = PoseGridBuilder(model)
///                         .set(model.coordinateIndex("hip_flexion_r"), 30 * M_PI / 180)
///                         .varyRange(model.coordinateIndex("knee_angle_r"), -2.0, 0.0, 0.05)
///                         .build();
///
/// Every coordinate not set stays at its default. Coordinates are indices into
/// Model::coordinates() (Model::coordinateIndex finds one by name).
class PoseGridBuilder {
public:
    explicit PoseGridBuilder(const Model& model);

    /// Holds `coordinate` at `value` (a later set wins). A locked coordinate
    /// may be held away from its default.
    /// @throws std::invalid_argument for an index out of range; ModelError for a non-finite value.
    PoseGridBuilder& set(int coordinate, double value);

    /// Varies `coordinate` over `values`, in this order (an axis of the grid,
    /// after those added before).
    /// @throws std::invalid_argument for an index out of range; ModelError
    /// naming the coordinate for a locked one, one varied twice, no values or a
    /// non-finite value.
    PoseGridBuilder& vary(int coordinate, std::vector<double> values);
    /// Varies it over rangeValues(from, to, step).
    /// @throws as vary, and ModelError naming the coordinate for a bad step.
    PoseGridBuilder& varyRange(int coordinate, double from, double to, double step);
    /// Varies it over `count` >= 2 evenly spaced values from `from` to `to`:
    /// from + (to - from) i / (count - 1), i = 0 .. count - 1 (the last is `to`
    /// within rounding; the pose check allows 1e-9 beyond a range's end).
    /// @throws as vary, and ModelError for count < 2.
    PoseGridBuilder& varyEvenly(int coordinate, double from, double to, size_t count);

    /// The grid, after checking that it has at most kMaxPoses poses (before
    /// anything is allocated for them) and that every pose is reachable: the
    /// base pose, and each value of each axis in order (Model::checkPose; the
    /// first unreachable value is named). Throws ModelError.
    PoseGrid build() const;

private:
    void checkIndex(int coordinate) const;
    const Model& model_;
    PoseGrid grid_;
};

}  // namespace sinew

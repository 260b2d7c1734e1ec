#pragma once

#include <string>

#include "plugin/registry.h"

namespace sinew {

/// OpenSim storage files in the layout of OpenSim's MuscleAnalysis.
///
/// A sweep table (long format: `pose`, the coordinates, `muscle`, then numeric
/// quantities) written to `DIR/NAME.sto` becomes one file per quantity,
/// `DIR/NAME_<Quantity>.sto` (`mt_length` -> `Length`, `moment_arm:knee_angle_r`
/// -> `MomentArm_knee_angle_r`, ...), each with one row per pose and one column
/// per muscle, plus `DIR/NAME_Coordinates.sto` with every coordinate per pose.
/// The first column is the swept coordinate when exactly one coordinate varies
/// (monotonically) across poses, else `pose` (the 0-based pose index). Every
/// file says `inDegrees=yes`: all angles in them (rotational coordinates,
/// pennation angle) are in degrees; lengths are in m, forces in N, moments in N m.
///
/// A table without a `muscle` text column is written as it is, to `path`.
/// All files are written to temporary files first and then renamed; on any
/// failure no new file is left (files replaced so far are restored).
class StoWriter final : public TableWriter {
public:
    /// @throws PluginError for a table that cannot be laid out (duplicate
    /// (pose, muscle) rows, two quantities with the same file name, text columns
    /// in a table without `muscle`), std::runtime_error naming the file for I/O failures.
    void write(const Table& table, const std::string& path) const override;
    bool writesSeveralFiles() const override { return true; }

    /// The OpenSim quantity name of a sweep column: `mt_length` -> `Length`,
    /// `moment_arm:c` -> `MomentArm_c`, `moment:c` -> `Moment_c`, the muscle
    /// quantities by OpenSim's names, others CamelCased (`fiber_velocity` ->
    /// `FiberVelocity`, `foo:c` -> `Foo_c`).
    static std::string quantityName(const std::string& column);
};

}  // namespace sinew

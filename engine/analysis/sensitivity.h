// Sensitivity of a muscle's force-angle curve to one of its parameters (the
// 1990 paper's Figures 10 and 11): the joint angle theta0 at which each muscle
// develops its peak active fiber force, how far theta0 moves when tendon slack
// length or optimal fiber length changes by a few percent, how much the force
// at the old theta0 changes, and the ratios that explain it (lTs/ma, l0/ma,
// lTs/l0).
#pragma once

#include <string>
#include <vector>

#include "spec/model_spec.h"
#include "table/table.h"

namespace sinew {

class Model;
class GeometryWorkspace;
class MuscleModel;

/// The angle tolerance of the peak search (rad): 1e-4 degrees, 100 times finer
/// than the 0.01 degrees the results are promised to.
constexpr double kSensitivitySearchTolerance = 1e-4 * 3.14159265358979323846 / 180.0;

struct SensitivityOptions {
    /// "tendon_slack_length" or "optimal_fiber_length".
    std::string parameter = "tendon_slack_length";
    /// Relative change of the parameter: 0.05 = +5 %. Must be > -1.
    double change = 0.05;
    /// Muscles (indices into the model's muscles), in output order.
    std::vector<int> muscles;
    /// The coordinate to search over, for every muscle; "" means, per muscle, the
    /// unlocked rotational coordinate about which it has the largest |moment
    /// arm| at `basePose`.
    std::string coordinate;
    /// Every independent coordinate (rad or m); the other coordinates stay here.
    /// Empty: the model's default pose. Checked with Model::checkPose.
    std::vector<double> basePose;
    /// Search [rangeFrom, rangeTo] (rad) instead of the coordinate's range. It may
    /// reach past the range on purpose (a warning says so): the geometry is then
    /// evaluated there as it is defined, with moving path points held at the
    /// values of the range's ends (OpenSim's MovingPathPoint rule).
    bool customRange = false;
    double rangeFrom = 0.0, rangeTo = 0.0;
    int threads = 0;  ///< <= 0: all hardware threads; results do not depend on it
};

struct Sensitivity {
    /// One row per muscle with the columns muscle, coordinate, theta0,
    /// theta0_after, delta_theta0 (deg), force_change_percent,
    /// tendon_slack_to_moment_arm, fiber_to_moment_arm, tendon_to_fiber,
    /// at_range_end (1 or 0). See docs/analyses.md, "Sensitivity".
    Table table;
    /// Things a reader should know: a range widened past a coordinate's range,
    /// a peak at the end of the searched range, a muscle with no active force.
    std::vector<std::string> warnings;
};

/// @pre model built with ModelOptions::muscleForces (else std::invalid_argument).
/// Makes, for each selected muscle, a second muscle model with its parameter
/// scaled by (1 + change) (MuscleModel::withParameters, no second Model: the
/// geometry is the same), keeping the muscle's rigid- or compliant-tendon
/// variant; the muscle model must support that (all of Sinew's do). Throws ModelError for an unknown parameter, a change
/// <= -100 %, an unknown, locked, translational or unspanned coordinate, a muscle
/// that spans no unlocked rotational coordinate, or a range that is empty or not
/// finite.
Sensitivity calcSensitivity(const Model& model, const SensitivityOptions& options);

/// The peak of a muscle's active fiber force at activation 1 over one coordinate.
struct ActiveForcePeak {
    double angle = 0.0;        ///< theta0 (rad)
    double force = 0.0;        ///< active fiber force there (N); 0 if none anywhere
    bool atRangeEnd = false;   ///< within 0.01 deg of `from` or `to`
};

/// Computes the peak over [from, to] (rad), the other coordinates at `pose`: a scan
/// at steps of at most 0.5 deg, then Brent's minimization (parabolic steps,
/// golden-section fallback) of minus the force in the bracket around the best
/// sample, to kSensitivitySearchTolerance. Lengths come from `workspace` (of a
/// model with the same geometry as `forceModel`); forces from
/// forceModel.muscleModel(muscle), so a model that differs only in muscle
/// parameters can share the geometry of another.
ActiveForcePeak calcActiveForcePeak(GeometryWorkspace& workspace, const Model& forceModel, int muscle,
                                    int coordinate, std::vector<double> pose, double from, double to);
/// The same with the force from `forceModel` (a muscle model with changed
/// parameters: MuscleModel::withParameters), the lengths of `muscle` from `workspace`.
ActiveForcePeak calcActiveForcePeak(GeometryWorkspace& workspace, const MuscleModel& forceModel, int muscle,
                                    int coordinate, std::vector<double> pose, double from, double to);

/// Parses a relative change: "5%", "-5%", "+2.5 %" or a plain fraction "0.05"
/// (= 5 %) with magnitude below 1 (a plain "5" is refused as ambiguous). Returns
/// the fraction (0.05). Throws ModelError naming the text.
double parseRelativeChange(const std::string& text);

/// A copy of `spec` with `parameter` of the named muscles scaled by (1 + change).
/// Throws ModelError for a parameter other than tendon_slack_length and
/// optimal_fiber_length, an unknown muscle, or a muscle without the parameter.
ModelSpec scaleMuscleParameter(const ModelSpec& spec, const std::vector<std::string>& muscles,
                               const std::string& parameter, double change);

}  // namespace sinew

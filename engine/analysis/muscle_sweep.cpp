#include "analysis/muscle_sweep.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/geometry_sweep.h"
#include "analysis/muscle_state.h"
#include "model/model.h"
#include "muscle/muscle_model.h"
#include "path/geometry_workspace.h"
#include "spec/model_error.h"

namespace sinew {

std::vector<SweepColumn> muscleSweepColumns(const Model& model) {
    // pennation_angle alone is kept in degrees (unit "deg", shown as stored):
    // POST /api/sweep answers the table's own numbers in degrees and its test
    // compares them with this column (docs/web-api.md, tests/server).
    std::vector<SweepColumn> c = {{"fiber_length", "m"},       {"normalized_fiber_length", ""},
                                  {"pennation_angle", "deg"},  {"tendon_length", "m"},
                                  {"active_fiber_force", "N"}, {"passive_fiber_force", "N"},
                                  {"tendon_force", "N"}};
    for (const auto& coord : model.coordinates()) c.push_back({"moment:" + coord.name, momentUnit(coord.motion)});
    return c;
}

void fillMuscleStateCells(const MuscleState& s, double* cells) {
    const MuscleEquilibrium& e = s.equilibrium;
    const double values[7] = {e.fiberLength,        e.normalizedFiberLength, e.pennationAngle * (180.0 / M_PI),
                              e.tendonLength,       e.activeFiberForce,      e.passiveFiberForce,
                              e.tendonForce};
    std::copy(values, values + 7, cells);
    std::copy(s.moments.begin(), s.moments.end(), cells + 7);
}

MuscleSweep sweepMuscles(const Model& model, const PoseGrid& grid, const std::vector<int>& muscles,
                         const MuscleSweepOptions& options) {
    const double a = options.activation;
    // A value the user chose: bad input, as the CLI and the server say it.
    if (!(a >= 0.0 && a <= 1.0))
        throw ModelError(SourceLocation{}, "", "activation must lie in [0, 1], got " + std::to_string(a));
    const auto& coords = model.coordinates();
    const size_t nc = coords.size();
    const size_t nm = muscles.size();
    MuscleSweep out;
    out.muscles = makeSweepTable(model, grid, muscles, muscleSweepColumns(model));
    if (options.totals) {
        out.totals.addNumberColumn("pose");
        for (const auto& c : coords) out.totals.addNumberColumn(c.name, coordinateUnit(c.motion));
        for (const auto& c : coords) {
            const char* unit = momentUnit(c.motion);
            out.totals.addNumberColumn("moment:" + c.name, unit);
            out.totals.addNumberColumn("active_moment:" + c.name, unit);
            out.totals.addNumberColumn("passive_moment:" + c.name, unit);
        }
        out.totals.appendRows(grid.size());
    }
    MuscleStateOptions stateOptions;
    stateOptions.activation = a;
    stateOptions.passiveMoments = options.totals;

    // Workers fill disjoint rows (and their own poses' totals), so no locks are needed.
    forEachPose(model, grid, options.threads, options.progress,
                [&](size_t p, GeometryWorkspace& ws, const std::vector<double>& poseCells) {
            double* total = options.totals ? out.totals.numbersOfRow(p) : nullptr;
            if (total) std::copy(poseCells.begin(), poseCells.end(), total);
            MuscleState s;  // one per pose: its vectors serve every muscle of the pose
            for (size_t k = 0; k < nm; ++k) {
                double* row = out.muscles.numbersOfRow(p * nm + k);
                std::copy(poseCells.begin(), poseCells.end(), row);
                calcMuscleState(model, ws, muscles[k], stateOptions, s);
                row[1 + nc] = s.musculotendonLength;
                std::copy(s.momentArms.begin(), s.momentArms.end(), row + 2 + nc);
                fillMuscleStateCells(s, row + 2 + 2 * nc);
                if (total) {
                    for (size_t c = 0; c < nc; ++c) {
                        total[1 + nc + 3 * c] += s.moments[c];
                        total[1 + nc + 3 * c + 1] += s.activeMoments[c];
                        total[1 + nc + 3 * c + 2] += s.passiveMoments[c];
                    }
                }
            }
        });
    return out;
}

}  // namespace sinew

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

void fillEquilibriumCells(const MuscleEquilibrium& e, double* cells) {
    cells[0] = e.fiberLength;
    cells[1] = e.normalizedFiberLength;
    cells[2] = e.pennationAngle * (180.0 / M_PI);
    cells[3] = e.tendonLength;
    cells[4] = e.activeFiberForce;
    cells[5] = e.passiveFiberForce;
    cells[6] = e.tendonForce;
}

void fillMuscleStateCells(const MuscleState& s, double* cells) {
    fillEquilibriumCells(s.equilibrium, cells);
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
            MuscleState s;  // the scalars; the moment arms and moments go straight into the row
            for (size_t k = 0; k < nm; ++k) {
                double* row = out.muscles.numbersOfRow(p * nm + k);
                std::copy(poseCells.begin(), poseCells.end(), row);
                double* arms = row + 2 + nc;
                double* equilibriumCells = arms + nc;
                double* moments = equilibriumCells + 7;
                // No passive/active cells: the totals sum passiveTendonForce x r_c
                // here, in the one pass over the coordinates that adds the moments.
                calcMuscleState(model, ws, muscles[k], stateOptions, s, {arms, moments, nullptr, nullptr});
                row[1 + nc] = s.musculotendonLength;
                fillEquilibriumCells(s.equilibrium, equilibriumCells);
                if (total) {
                    const double passive = s.passiveTendonForce;
                    for (size_t c = 0; c < nc; ++c) {
                        const double passiveMoment = passive * arms[c];
                        total[1 + nc + 3 * c] += moments[c];
                        total[1 + nc + 3 * c + 1] += moments[c] - passiveMoment;
                        total[1 + nc + 3 * c + 2] += passiveMoment;
                    }
                }
            }
        });
    return out;
}

}  // namespace sinew

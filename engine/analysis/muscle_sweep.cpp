#include "analysis/muscle_sweep.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/geometry_sweep.h"
#include "model/model.h"
#include "muscle/muscle_model.h"
#include "path/geometry_workspace.h"

namespace sinew {

std::vector<std::string> muscleSweepColumns(const Model& model) {
    std::vector<std::string> c = {"fiber_length",        "normalized_fiber_length", "pennation_angle", "tendon_length",
                                  "active_fiber_force",  "passive_fiber_force",     "tendon_force"};
    for (const auto& coord : model.coordinates()) c.push_back("moment:" + coord.name);
    return c;
}

MuscleSweep sweepMuscles(const Model& model, const PoseGrid& grid, const std::vector<int>& muscles,
                         const MuscleSweepOptions& options) {
    const double a = options.activation;
    if (!(a >= 0.0 && a <= 1.0)) throw std::invalid_argument("activation must lie in [0, 1]");
    const auto& coords = model.coordinates();
    const size_t nc = coords.size();
    const size_t nm = muscles.size();
    MuscleSweep out;
    out.muscles = makeSweepTable(model, grid, muscles, muscleSweepColumns(model));
    if (options.totals) {
        out.totals.addNumberColumn("pose");
        for (const auto& c : coords) out.totals.addNumberColumn(c.name);
        for (const auto& c : coords) {
            out.totals.addNumberColumn("moment:" + c.name);
            out.totals.addNumberColumn("active_moment:" + c.name);
            out.totals.addNumberColumn("passive_moment:" + c.name);
        }
        out.totals.appendRows(grid.size());
    }

    // Workers fill disjoint rows (and their own poses' totals), so no locks are needed.
    forEachPose(model, grid, options.threads, options.progress,
                [&](size_t p, GeometryWorkspace& ws, const std::vector<double>& poseCells) {
            double* total = options.totals ? out.totals.numbersOfRow(p) : nullptr;
            if (total) std::copy(poseCells.begin(), poseCells.end(), total);
            for (size_t k = 0; k < nm; ++k) {
                double* row = out.muscles.numbersOfRow(p * nm + k);
                std::copy(poseCells.begin(), poseCells.end(), row);
                double* arms = row + 2 + nc;
                const double lMT = ws.lengthAndMomentArms(muscles[k], arms);
                row[1 + nc] = lMT;
                const MuscleModel& mm = model.muscleModel(muscles[k]);
                const MuscleEquilibrium e = mm.equilibrium(lMT, a);
                double* f = arms + nc;
                f[0] = e.fiberLength;
                f[1] = e.normalizedFiberLength;
                f[2] = e.pennationAngle * (180.0 / M_PI);
                f[3] = e.tendonLength;
                f[4] = e.activeFiberForce;
                f[5] = e.passiveFiberForce;
                f[6] = e.tendonForce;
                double* moment = f + 7;
                for (size_t c = 0; c < nc; ++c) moment[c] = e.tendonForce * arms[c];
                if (total) {
                    // Moment at activation 0 (passive) needs its own equilibrium:
                    // with a compliant tendon the fiber length changes with a.
                    const double passive = a == 0.0 ? e.tendonForce : mm.equilibrium(lMT, 0.0).tendonForce;
                    for (size_t c = 0; c < nc; ++c) {
                        total[1 + nc + 3 * c] += moment[c];
                        total[1 + nc + 3 * c + 1] += moment[c] - passive * arms[c];
                        total[1 + nc + 3 * c + 2] += passive * arms[c];
                    }
                }
            }
        });
    return out;
}

}  // namespace sinew

#include "analysis/motion_analysis.h"

#include <algorithm>
#include <stdexcept>

#include "analysis/geometry_sweep.h"
#include "analysis/muscle_state.h"
#include "analysis/muscle_sweep.h"
#include "model/model.h"
#include "path/geometry_workspace.h"
#include "spec/model_error.h"

namespace sinew {

Table analyzeMotion(const Model& model, const std::vector<double>& times, const std::vector<std::vector<double>>& poses,
                    const std::vector<int>& muscles, const MotionAnalysisOptions& options) {
    const double a = options.activation;
    // A value the user chose: bad input, as the CLI and the server say it.
    if (!(a >= 0.0 && a <= 1.0))
        throw ModelError(SourceLocation{}, "", "activation must lie in [0, 1], got " + std::to_string(a));
    if (times.size() != poses.size()) throw std::invalid_argument("analyzeMotion: one time per frame");
    const auto& coords = model.coordinates();
    const size_t nc = coords.size(), nm = muscles.size();
    Table t;
    t.addNumberColumn("time", "s");
    t.addNumberColumn("pose");
    for (const auto& c : coords) t.addNumberColumn(c.name, coordinateUnit(c.motion));
    const int muscleCol = t.addTextColumn("muscle");
    t.addNumberColumn("mt_length", "m");
    for (const auto& c : coords) t.addNumberColumn("moment_arm:" + c.name, momentArmUnit(c.motion));
    if (options.forces)
        for (const auto& column : muscleSweepColumns(model)) t.addNumberColumn(column.name, column.unit);
    t.appendRows(poses.size() * nm);

    GeometryWorkspace ws(model);
    MuscleStateOptions stateOptions;
    stateOptions.activation = a;
    stateOptions.forces = options.forces;
    MuscleState s;
    for (size_t f = 0; f < poses.size(); ++f) {
        if (poses[f].size() != nc) throw std::invalid_argument("analyzeMotion: a frame of the wrong size");
        ws.setPose(poses[f]);
        for (size_t k = 0; k < nm; ++k) {
            const size_t r = f * nm + k;
            t.set(r, muscleCol, model.muscleName(muscles[k]));
            // Number cells in column order, the text column skipped.
            double* row = t.numbersOfRow(r);
            row[0] = times[f];
            fillPoseCells(model, f, poses[f], row + 1);
            calcMuscleState(model, ws, muscles[k], stateOptions, s);
            row[2 + nc] = s.musculotendonLength;
            std::copy(s.momentArms.begin(), s.momentArms.end(), row + 3 + nc);
            if (options.forces) fillMuscleStateCells(s, row + 3 + 2 * nc);
        }
    }
    return t;
}

}  // namespace sinew

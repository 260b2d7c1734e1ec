#include "analysis/motion_analysis.h"

#include <cmath>
#include <stdexcept>

#include "analysis/geometry_sweep.h"
#include "analysis/muscle_sweep.h"
#include "model/model.h"
#include "muscle/muscle_model.h"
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
    t.addNumberColumn("time");
    t.addNumberColumn("pose");
    for (const auto& c : coords) t.addNumberColumn(c.name);
    const int muscleCol = t.addTextColumn("muscle");
    t.addNumberColumn("mt_length");
    for (const auto& c : coords) t.addNumberColumn("moment_arm:" + c.name);
    if (options.forces)
        for (const auto& name : muscleSweepColumns(model)) t.addNumberColumn(name);
    t.appendRows(poses.size() * nm);

    GeometryWorkspace ws(model);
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
            double* arms = row + 3 + nc;
            const double lMT = ws.lengthAndMomentArms(muscles[k], arms);
            row[2 + nc] = lMT;
            if (!options.forces) continue;
            const MuscleEquilibrium e = model.muscleModel(muscles[k]).equilibrium(lMT, a);
            double* out = arms + nc;
            const double values[7] = {e.fiberLength,     e.normalizedFiberLength, e.pennationAngle * (180.0 / M_PI),
                                      e.tendonLength,    e.activeFiberForce,      e.passiveFiberForce,
                                      e.tendonForce};
            std::copy(values, values + 7, out);
            for (size_t c = 0; c < nc; ++c) out[7 + c] = e.tendonForce * arms[c];
        }
    }
    return t;
}

}  // namespace sinew

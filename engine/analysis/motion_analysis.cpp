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

Table compareMotionAnalyses(const Table& before, const Table& after, const MotionComparisonOptions& options) {
    const int timeCol = before.findColumn("time"), poseCol = before.findColumn("pose"),
              muscleCol = before.findColumn("muscle");
    if (timeCol < 0 || poseCol < 0 || muscleCol < 0 || after.findColumn("muscle") != muscleCol ||
        after.findColumn("time") != timeCol)
        throw std::invalid_argument("compareMotionAnalyses: tables not made by analyzeMotion");
    if (before.numRows() != after.numRows())
        throw std::invalid_argument("compareMotionAnalyses: the two analyses have different numbers of rows");
    std::vector<std::pair<int, int>> columns;  // (column in before, column in after) per quantity
    for (const auto& q : options.quantities) {
        const int b = before.findColumn(q), a = after.findColumn(q);
        if (b < 0 || a < 0 || before.column(b).isText || after.column(a).isText)
            throw std::invalid_argument("compareMotionAnalyses: no number column '" + q + "' in both analyses");
        columns.push_back({b, a});
    }
    const size_t rows = before.numRows();
    // Frames are runs of rows with the same pose index (analyzeMotion's order).
    const size_t frames = rows == 0 ? 0 : static_cast<size_t>(before.number(rows - 1, poseCol)) + 1;
    const bool cycle = !options.cyclePercent.empty();
    if (cycle && options.cyclePercent.size() != frames)
        throw std::invalid_argument("compareMotionAnalyses: cyclePercent needs one value per frame");

    Table t;
    t.addNumberColumn("time", before.column(timeCol).unit);
    if (cycle) t.addNumberColumn("gait_cycle_percent");
    t.addNumberColumn("frame");
    t.addTextColumn("muscle");
    for (size_t k = 0; k < columns.size(); ++k) {
        const std::string& q = options.quantities[k];
        const std::string& unit = before.column(columns[k].first).unit;
        t.addNumberColumn("pre_" + q, unit);
        t.addNumberColumn("post_" + q, unit);
        t.addNumberColumn("change_" + q, unit);
    }
    t.appendRows(rows);
    for (size_t r = 0; r < rows; ++r) {
        if (before.number(r, timeCol) != after.number(r, timeCol) ||
            before.text(r, muscleCol) != after.text(r, muscleCol))
            throw std::invalid_argument("compareMotionAnalyses: the two analyses differ in frames or muscles");
        size_t col = 0;
        const double frame = before.number(r, poseCol);
        t.set(r, col++, before.number(r, timeCol));
        if (cycle) t.set(r, col++, options.cyclePercent[static_cast<size_t>(frame)]);
        t.set(r, col++, frame);
        t.set(r, col++, before.text(r, muscleCol));
        for (const auto& [b, a] : columns) {
            const double pre = before.number(r, b), post = after.number(r, a);
            t.set(r, col++, pre);
            t.set(r, col++, post);
            t.set(r, col++, post - pre);
        }
    }
    return t;
}

}  // namespace sinew

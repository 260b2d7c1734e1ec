#include "analysis/geometry_sweep.h"

#include <algorithm>

#include "analysis/parallel.h"
#include "model/model.h"
#include "path/geometry_workspace.h"
#include "spec/model_error.h"

namespace sinew {

const char* coordinateUnit(MotionType m) { return m == MotionType::Rotational ? "rad" : "m"; }
const char* momentArmUnit(MotionType m) { return m == MotionType::Rotational ? "m" : ""; }
const char* momentUnit(MotionType m) { return m == MotionType::Rotational ? "N m" : "N"; }

Table makeSweepTable(const Model& model, const PoseGrid& grid, const std::vector<int>& muscles,
                     const std::vector<SweepColumn>& extraColumns) {
    const auto& coords = model.coordinates();
    Table t;
    t.addNumberColumn("pose");
    for (const auto& c : coords) t.addNumberColumn(c.name, coordinateUnit(c.motion));
    const int muscleCol = t.addTextColumn("muscle");
    t.addNumberColumn("mt_length", "m");
    for (const auto& c : coords) t.addNumberColumn("moment_arm:" + c.name, momentArmUnit(c.motion));
    for (const auto& column : extraColumns) t.addNumberColumn(column.name, column.unit);
    const size_t nm = muscles.size();
    if (grid.size() > kMaxSweepRows / std::max<size_t>(1, nm))
        throw ModelError(SourceLocation{}, "",
                         "the sweep would have " + std::to_string(grid.size()) + " poses x " + std::to_string(nm) +
                             " muscles; the limit is " + std::to_string(kMaxSweepRows) + " rows");
    t.appendRows(grid.size() * nm);
    for (size_t p = 0; p < grid.size(); ++p)
        for (size_t k = 0; k < nm; ++k) t.set(p * nm + k, muscleCol, model.muscleName(muscles[k]));
    return t;
}

void fillPoseCells(const Model& model, size_t p, const std::vector<double>& q, double* row) {
    row[0] = static_cast<double>(p);
    std::copy(q.begin(), q.begin() + model.coordinates().size(), row + 1);
}

void forEachPose(const Model& model, const PoseGrid& grid, int threads, const ProgressCallback& progress,
                 const PoseVisitor& visit) {
    auto work = [&](size_t begin, size_t end, std::atomic<size_t>& done) {
        GeometryWorkspace ws(model);
        std::vector<double> q, poseCells(1 + model.coordinates().size());
        for (size_t p = begin; p < end; ++p) {
            grid.pose(p, q);
            ws.setPose(q);
            fillPoseCells(model, p, q, poseCells.data());
            visit(p, ws, poseCells);
            ++done;
        }
    };
    parallelFor(grid.size(), threads, work, progress);
}

Table sweepGeometry(const Model& model, const PoseGrid& grid, const std::vector<int>& muscles, int threads) {
    const size_t nc = model.coordinates().size();
    const size_t nm = muscles.size();
    Table t = makeSweepTable(model, grid, muscles, {});
    // Workers fill disjoint rows, so no locks are needed.
    forEachPose(model, grid, threads, {}, [&](size_t p, GeometryWorkspace& ws, const std::vector<double>& cells) {
        for (size_t k = 0; k < nm; ++k) {
            double* row = t.numbersOfRow(p * nm + k);
            std::copy(cells.begin(), cells.end(), row);
            row[1 + nc] = ws.lengthAndMomentArms(muscles[k], row + 2 + nc);
        }
    });
    return t;
}

}  // namespace sinew

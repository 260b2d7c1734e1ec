#include "analysis/geometry_sweep.h"

#include <algorithm>
#include <exception>
#include <thread>

#include "model/model.h"
#include "path/geometry_workspace.h"

namespace sinew {

int hardwareThreads() { return std::max(1u, std::thread::hardware_concurrency()); }

Table sweepGeometry(const Model& model, const PoseGrid& grid, const std::vector<int>& muscles, int threads) {
    const auto& coords = model.coordinates();
    const size_t nc = coords.size();
    Table t;
    t.addNumberColumn("pose");
    for (const auto& c : coords) t.addNumberColumn(c.name);
    const int muscleCol = t.addTextColumn("muscle");
    t.addNumberColumn("mt_length");
    for (const auto& c : coords) t.addNumberColumn("moment_arm:" + c.name);

    const size_t nPoses = grid.size();
    const size_t nm = muscles.size();
    t.appendRows(nPoses * nm);
    // Text and pose columns are filled here; numbers by the workers, each on
    // its own rows, so no locks are needed.
    for (size_t p = 0; p < nPoses; ++p)
        for (size_t k = 0; k < nm; ++k) t.set(p * nm + k, muscleCol, model.muscleName(muscles[k]));

    if (threads <= 0) threads = hardwareThreads();
    threads = static_cast<int>(std::min<size_t>(threads, std::max<size_t>(1, nPoses)));

    // Number cells of a row, in order: pose, the coordinates, mt_length, the moment arms.
    auto work = [&](size_t begin, size_t end) {
        GeometryWorkspace ws(model);
        std::vector<double> q, display(nc);
        for (size_t p = begin; p < end; ++p) {
            grid.pose(p, q);
            ws.setPose(q);
            for (size_t c = 0; c < nc; ++c) display[c] = toDisplayUnits(coords[c].motion, q[c]);
            for (size_t k = 0; k < nm; ++k) {
                double* row = t.numbersOfRow(p * nm + k);
                row[0] = static_cast<double>(p);
                std::copy(display.begin(), display.end(), row + 1);
                row[1 + nc] = ws.lengthAndMomentArms(muscles[k], row + 2 + nc);
            }
        }
    };

    if (threads == 1) {
        work(0, nPoses);
        return t;
    }
    std::vector<std::thread> pool;
    std::vector<std::exception_ptr> errors(threads);
    const size_t chunk = (nPoses + threads - 1) / threads;
    for (int i = 0; i < threads; ++i) {
        const size_t b = i * chunk, e = std::min(nPoses, b + chunk);
        pool.emplace_back([&, i, b, e] {
            try {
                if (b < e) work(b, e);
            } catch (...) {
                errors[i] = std::current_exception();
            }
        });
    }
    for (auto& th : pool) th.join();
    for (auto& e : errors)
        if (e) std::rethrow_exception(e);
    return t;
}

}  // namespace sinew

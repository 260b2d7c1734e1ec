// sinew sweep MODEL --vary ... --out FILE.csv: lengths and moment arms over a grid of poses.
#include <cstdio>
#include <iostream>

#include "analysis/geometry_sweep.h"
#include "common.h"
#include "model/model.h"
#include "plugin/registry.h"
#include "spec/model_error.h"

namespace sinew {

namespace {
struct SweepOptions {
    std::string model;
    std::vector<std::string> vary, set;
    std::string muscles = "all";
    std::string out;
    std::string print;
    int threads = 0;
};

// A short table for people: one line per pose, one column per muscle, of one
// output column (lengths and moment arms about rotations in mm).
void printPivot(const Model& model, const PoseGrid& grid, const std::vector<int>& muscles, const Table& t,
                const std::string& column) {
    const int col = t.findColumn(column);
    if (col < 0 || t.column(col).isText)
        throw ModelError(SourceLocation{}, "", "--print: no numeric column '" + column + "' in the sweep output");
    const bool mm = column == "mt_length" || (column.rfind("moment_arm:", 0) == 0 &&
                                              model.coordinates()[model.coordinateIndex(column.substr(11))].motion ==
                                                  MotionType::Rotational);
    std::printf("%s%s\n", column.c_str(), mm ? " (mm)" : "");
    for (const auto& a : grid.axes) {
        const auto& c = model.coordinates()[a.coordinate];
        std::printf("%10.10s", (c.name).c_str());
    }
    for (int m : muscles) std::printf(" %10.10s", model.muscleName(m).c_str());
    std::printf("\n");
    const size_t nm = muscles.size();
    for (size_t p = 0; p < grid.size(); ++p) {
        for (const auto& a : grid.axes) std::printf("%10.2f", t.number(p * nm, 1 + a.coordinate));
        for (size_t k = 0; k < nm; ++k) std::printf(" %10.2f", t.number(p * nm + k, col) * (mm ? 1000.0 : 1.0));
        std::printf("\n");
    }
}

int runSweep(const SweepOptions& o) {
    const auto model = loadModel(o.model);
    const PoseGrid grid = makePoseGrid(*model, o.vary, o.set);
    const std::vector<int> muscles = model->selectMuscles(o.muscles);
    const TableWriter& writer = PluginRegistry::instance().writerFor(o.out);
    const Table table = sweepGeometry(*model, grid, muscles, o.threads);
    if (!o.print.empty()) printPivot(*model, grid, muscles, table, o.print);
    writer.write(table, o.out);
    std::printf("wrote %zu rows (%zu poses x %zu muscles) to %s\n", table.numRows(), grid.size(), muscles.size(),
                o.out.c_str());
    return kExitOk;
}
}  // namespace

void addSweepCommand(CLI::App& app, std::function<int()>& run) {
    auto o = std::make_shared<SweepOptions>();
    CLI::App* cmd = app.add_subcommand("sweep", "Musculotendon lengths and moment arms over a grid of poses");
    cmd->footer(
        "Rotational coordinates are given in degrees. Output columns: pose, each coordinate,\n"
        "muscle, mt_length (m), moment_arm:<coord> (m) for every independent coordinate.\n\n"
        "Example:\n"
        "  sinew sweep delp1990 --vary knee_angle_r=-120:0:5 --set hip_flexion_r=30 \\\n"
        "        --muscles group:knee_extensors,semimem_r --out knee.csv");
    cmd->add_option("MODEL", o->model, "model file, folder with model.yaml, or shipped model name")->required();
    cmd->add_option("--vary", o->vary, "COORD=FROM:TO:STEP (or COORD=V1,V2,...); repeat for a grid")
        ->type_name("COORD=FROM:TO:STEP");
    cmd->add_option("--set", o->set, "COORD=VALUE for a coordinate held fixed")->type_name("COORD=VALUE");
    cmd->add_option("--muscles", o->muscles, "comma-separated names, group:NAME, or all")->type_name("LIST");
    cmd->add_option("--out", o->out, "output file (.csv)")->required()->type_name("FILE");
    cmd->add_option("--threads", o->threads, "worker threads (0: all cores)")->check(CLI::NonNegativeNumber);
    cmd->add_option("--print", o->print, "also print one output column as a table, e.g. moment_arm:knee_angle_r")
        ->type_name("COLUMN");
    cmd->callback([o, &run] { run = [o] { return runSweep(*o); }; });
}

}  // namespace sinew

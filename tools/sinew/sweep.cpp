// sinew sweep MODEL --vary ... --out FILE: lengths, moment arms, isometric
// muscle forces and moments over a grid of poses; totals, plots.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <unistd.h>

#include "analysis/muscle_sweep.h"
#include "common.h"
#include "model/model.h"
#include "plugin/registry.h"
#include "pose_grid_args.h"
#include "spec/model_error.h"
#include "table/table_peak.h"
#include "util/atomic_file.h"
#include "util/model_path.h"

namespace sinew {

namespace {
struct SweepOptions {
    std::string model;
    std::vector<std::string> vary, set;
    std::string muscles = "all";
    std::string out, totals, print;
    std::string plot, plotX, plotY;
    bool plotTotal = false;
    bool rigidTendon = false;
    double activation = 1.0;
    int threads = 0;
    ModelSource source;
};

// The unit a column is shown in (the table's unit per column, radians as
// degrees), for labels; "" for text, counts, ratios and unknown columns.
std::string unitOf(const Table& t, const std::string& column) {
    const int c = t.findColumn(column);
    return c < 0 ? std::string() : displayUnitOf(t.column(c).unit).unit;
}

std::string labelOf(const Table& t, const std::string& column) {
    const std::string u = unitOf(t, column);
    return u.empty() ? column : column + " (" + u + ")";
}

// A short table for people: one line per pose, one column per muscle, of one
// output column (lengths and moment arms about rotations in mm).
void printPivot(const Model& model, const PoseGrid& grid, const std::vector<int>& muscles, const Table& t,
                const std::string& column) {
    const int col = t.findColumn(column);
    if (col < 0 || t.column(col).isText)
        throw ModelError(SourceLocation{}, "", "--print: no numeric column '" + column + "' in the sweep output");
    // Moment arms about translations are in m per m (unit ""): never in mm.
    const std::string unit = unitOf(t, column);
    const bool mm = unit == "m";
    std::printf("%s%s\n", column.c_str(), mm ? " (mm)" : unit.empty() ? "" : (" (" + unit + ")").c_str());
    for (const auto& a : grid.axes) std::printf("%10.10s", model.coordinates()[a.coordinate].name.c_str());
    for (int m : muscles) std::printf(" %10.10s", model.muscleName(m).c_str());
    std::printf("\n");
    const size_t nm = muscles.size();
    for (size_t p = 0; p < grid.size(); ++p) {
        for (const auto& a : grid.axes) std::printf("%10.2f", t.displayNumber(p * nm, 1 + a.coordinate));
        for (size_t k = 0; k < nm; ++k) std::printf(" %10.2f", t.displayNumber(p * nm + k, col) * (mm ? 1000.0 : 1.0));
        std::printf("\n");
    }
}

// For each coordinate whose total moments are not all zero: the peak of each
// total (its largest magnitude, findPeak) and the pose where it occurs.
void printTotalsSummary(const Model& model, const PoseGrid& grid, const Table& totals) {
    std::printf("peak total moments over %zu poses (N m):\n", grid.size());
    for (const auto& c : model.coordinates()) {
        for (const char* kind : {"moment:", "active_moment:", "passive_moment:"}) {
            const int col = totals.findColumn(kind + c.name);
            const auto peak = findPeak(totals, col, PeakKind::LargestMagnitude);
            if (!peak || peak->value == 0.0) continue;
            std::printf("  %-36s %9.2f at", (kind + c.name).c_str(), totals.displayNumber(peak->row, col));
            for (const auto& a : grid.axes) {
                const auto& ac = model.coordinates()[a.coordinate];
                std::printf(" %s = %.4g %s", ac.name.c_str(), totals.displayNumber(peak->row, 1 + a.coordinate),
                            displayUnit(ac.motion));
            }
            std::printf("\n");
        }
    }
}

int runSweep(const SweepOptions& o) {
    if (!(o.activation >= 0.0 && o.activation <= 1.0))
        throw ModelError(SourceLocation{}, "", "--activation must lie in [0, 1], got " + std::to_string(o.activation));
    // --muscles overlay.yaml adds that file's muscles and sweeps them all.
    ModelSource source = o.source;
    std::string selection = o.muscles;
    if (isMuscleOverlay(o.muscles)) {
        source.overlay = o.muscles;
        selection.clear();
    }
    checkOutputPaths({o.out, o.totals, o.plot}, {resolveModelPath(o.model), source.overlay});
    const size_t baseMuscles = source.overlay.empty() ? 0 : loadModelSpec(o.model, {o.source.import, ""}).muscles.size();
    const auto model = loadModel(o.model, ModelOptions{true, o.rigidTendon}, false, source);
    if (!source.overlay.empty())
        for (int m = static_cast<int>(baseMuscles); m < model->numMuscles(); ++m)
            selection += (selection.empty() ? "" : ",") + model->muscleName(m);
    const PoseGrid grid = makePoseGrid(*model, o.vary, o.set);
    const std::vector<int> muscles = model->selectMuscles(selection);
    const auto& registry = PluginRegistry::instance();
    // Find every writer before computing, so that a bad file name fails fast.
    const TableWriter& writer = registry.writerFor(o.out);
    const TableWriter* totalsWriter = o.totals.empty() ? nullptr : &registry.writerFor(o.totals);
    const PlotWriter* plotter = o.plot.empty() ? nullptr : &registry.plotterFor(o.plot);
    PlotRequest plot;
    if (plotter) {
        if (o.plotY.empty()) throw ModelError(SourceLocation{}, "", "--plot needs --y QUANTITY (an output column)");
        std::string x = o.plotX;
        if (x.empty() && grid.axes.size() == 1) x = model->coordinates()[grid.axes[0].coordinate].name;
        if (grid.axes.size() != 1 || model->findCoordinate(x) != grid.axes[0].coordinate)
            throw ModelError(SourceLocation{}, "", "--plot needs exactly one varied coordinate, given as --x");
        plot.title = model->spec().name + ": " + o.plotY + " at activation " + std::to_string(o.activation).substr(0, 4);
        plot.xColumn = x;
        plot.yColumn = o.plotY;
        plot.seriesColumn = "muscle";
        plot.total = o.plotTotal;
    }

    MuscleSweepOptions options;
    options.activation = o.activation;
    options.totals = totalsWriter != nullptr;
    options.threads = o.threads;
    options.progress = progressBar("poses");
    const MuscleSweep result = sweepMuscles(*model, grid, muscles, options);
    if (plotter && result.muscles.findColumn(o.plotY) < 0)
        throw ModelError(SourceLocation{}, "", "--y: no column '" + o.plotY + "' in the sweep output");
    plot.xLabel = labelOf(result.muscles, plot.xColumn);
    plot.yLabel = labelOf(result.muscles, plot.yColumn);

    if (!o.print.empty()) printPivot(*model, grid, muscles, result.muscles, o.print);
    OutputSet outputs;  // all files or none
    outputs.write(o.out, [&](const std::string& path) { writer.write(result.muscles, path); });
    if (totalsWriter) outputs.write(o.totals, [&](const std::string& path) { totalsWriter->write(result.totals, path); });
    if (plotter) outputs.write(o.plot, [&](const std::string& path) { plotter->plot(result.muscles, plot, path); });
    outputs.commit();
    std::printf("wrote %zu rows (%zu poses x %zu muscles) to %s%s\n", result.muscles.numRows(), grid.size(),
                muscles.size(), o.out.c_str(), writer.writesSeveralFiles() ? " (one file per quantity: NAME_<Quantity>.sto)" : "");
    if (totalsWriter) {
        std::printf("wrote totals over %zu muscles to %s\n", muscles.size(), o.totals.c_str());
        printTotalsSummary(*model, grid, result.totals);
    }
    if (plotter) std::printf("wrote plot to %s\n", o.plot.c_str());
    return kExitOk;
}
}  // namespace

void addSweepCommand(CLI::App& app, std::function<int()>& run) {
    auto o = std::make_shared<SweepOptions>();
    CLI::App* cmd = app.add_subcommand(
        "sweep", "Musculotendon lengths, moment arms, isometric forces and moments over a grid of poses");
    cmd->footer(
        "Rotational coordinates are given in degrees. Output columns: pose, each coordinate, muscle,\n"
        "mt_length (m), moment_arm:<coord> (m), fiber_length (m), normalized_fiber_length,\n"
        "pennation_angle (deg), tendon_length (m), active_fiber_force, passive_fiber_force,\n"
        "tendon_force (N), moment:<coord> (N m). Totals (--totals): moment, active_moment and\n"
        "passive_moment per coordinate, summed over the muscles (active = at a minus at 0).\n\n"
        "Examples:\n"
        "  sinew sweep delp1990 --vary knee_angle_r=-120:0:5 --set hip_flexion_r=30 \\\n"
        "        --muscles group:knee_extensors,semimem_r --out knee.csv\n"
        "  sinew sweep delp1990 --vary ankle_angle_r=-30:20:1 --muscles group:plantarflexors \\\n"
        "        --totals totals.csv --plot ankle.png --y moment:ankle_angle_r --plot-total --out ankle.csv");
    cmd->add_option("MODEL", o->model, "model file, folder with model.yaml, or shipped model name")->required();
    cmd->add_option("--vary", o->vary, "COORD=FROM:TO:STEP (or COORD=V1,V2,...); repeat for a grid")
        ->check(finiteNumbersIn())->type_name("COORD=FROM:TO:STEP");
    cmd->add_option("--set", o->set, "COORD=VALUE for a coordinate held fixed")->check(finiteNumbersIn())->type_name("COORD=VALUE");
    cmd->add_option("--muscles", o->muscles,
                    "comma-separated names, group:NAME, or all; or a muscle overlay file (.yaml) whose muscles are "
                    "added to the model and swept")
        ->type_name("LIST|FILE");
    addImportOptions(cmd, o->source);
    addNumberOption(cmd, "--activation", o->activation, "activation of every muscle, in [0, 1] (default 1)")
        ->type_name("A");
    cmd->add_flag("--rigid-tendon", o->rigidTendon, "use every muscle's rigid-tendon variant");
    cmd->add_option("--out", o->out, "output file (.csv, or .sto for OpenSim's MuscleAnalysis files)")
        ->required()
        ->type_name("FILE");
    cmd->add_option("--totals", o->totals, "also write per-pose totals over the muscles (.csv)")->type_name("FILE");
    cmd->add_option("--plot", o->plot, "also draw --y against --x, one curve per muscle (.svg or .png)")
        ->type_name("FILE");
    cmd->add_option("--x", o->plotX, "the plot's x: the varied coordinate (default: the only one)")->type_name("COORD");
    cmd->add_option("--y", o->plotY, "the plot's y: an output column, e.g. moment:ankle_angle_r")->type_name("QUANTITY");
    cmd->add_flag("--plot-total", o->plotTotal, "also draw the sum over the muscles");
    cmd->add_option("--threads", o->threads, "worker threads (0: all cores)")->check(CLI::NonNegativeNumber);
    cmd->add_option("--print", o->print, "also print one output column as a table, e.g. moment_arm:knee_angle_r")
        ->type_name("COLUMN");
    cmd->callback([o, &run] { run = [o] { return runSweep(*o); }; });
}

}  // namespace sinew

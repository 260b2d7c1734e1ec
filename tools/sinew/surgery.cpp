// sinew surgery MODEL PLAN.yaml --out DIR [sweep options]: the pre- and
// post-operative model swept over the same poses, and what changed.
#include <cmath>
#include <cstdio>
#include <sys/stat.h>
#include <unistd.h>

#include "analysis/muscle_sweep.h"
#include "common.h"
#include "model/model.h"
#include "plugin/registry.h"
#include "pose_grid_args.h"
#include "spec/model_error.h"
#include "surgery/surgery.h"
#include "table/table_peak.h"
#include "util/atomic_file.h"
#include "util/model_path.h"

namespace sinew {

namespace {
struct SurgeryOptions {
    std::string model, plan, out;
    std::vector<std::string> vary, set;
    std::string muscles = "all";
    double activation = 1.0;
    bool rigidTendon = false;
    bool osim = false;  // also DIR/model.osim (OpenSim 4.x)
    int threads = 0;
};

// 100 (post - pre) / |pre|: positive when the moment moved in the positive
// direction (so a smaller plantarflexion moment, which is negative, shows as
// positive). NaN where pre is 0.
double percentChange(double pre, double post) { return pre == 0.0 ? std::nan("") : 100.0 * (post - pre) / std::abs(pre); }

// One row per pose: the coordinates, then per coordinate pre/post moment,
// active and passive moment, then their percentage changes.
Table comparisonTable(const Model& model, const Table& pre, const Table& post) {
    const auto& coords = model.coordinates();
    Table t;
    t.addNumberColumn("pose");
    for (size_t c = 0; c < coords.size(); ++c) t.addNumberColumn(coords[c].name, pre.column(1 + c).unit);
    const char* kinds[3] = {"moment", "active_moment", "passive_moment"};
    for (const auto& c : coords)
        for (const char* k : kinds) {
            const std::string unit = pre.column(pre.findColumn(std::string(k) + ":" + c.name)).unit;
            t.addNumberColumn(std::string("pre_") + k + ":" + c.name, unit);
            t.addNumberColumn(std::string("post_") + k + ":" + c.name, unit);
        }
    // Text columns: a change relative to a pre-operative 0 is an empty field
    // (docs/surgery-plans.md), as the printed summary's "n/a", not "nan".
    for (const auto& c : coords)
        for (const char* k : kinds) t.addTextColumn(std::string("change_percent_") + k + ":" + c.name);
    t.appendRows(pre.numRows());
    for (size_t r = 0; r < pre.numRows(); ++r) {
        size_t col = 0;
        t.set(r, col++, pre.number(r, 0));
        for (size_t c = 0; c < coords.size(); ++c) t.set(r, col++, pre.number(r, 1 + c));
        for (const auto& c : coords)
            for (const char* k : kinds) {
                const std::string name = std::string(k) + ":" + c.name;
                t.set(r, col++, pre.number(r, pre.findColumn(name)));
                t.set(r, col++, post.number(r, post.findColumn(name)));
            }
        for (const auto& c : coords)
            for (const char* k : kinds) {
                const std::string name = std::string(k) + ":" + c.name;
                const double change =
                    percentChange(pre.number(r, pre.findColumn(name)), post.number(r, post.findColumn(name)));
                char text[32] = "";
                if (!std::isnan(change)) std::snprintf(text, sizeof text, "%.10g", change);
                t.set(r, col++, std::string(text));
            }
    }
    return t;
}

// Figure 9 of Delp 1990: pre and post moments of the muscles acting in each
// direction about the swept coordinate (e.g. plantarflexion and dorsiflexion
// about the ankle), against that coordinate. Each pose's muscle moments are
// split by sign, so a transferred muscle moves from one curve to the other.
Table directionCurves(const Model& model, int x, const Table& pre, const Table& post, size_t numMuscles) {
    const auto& cx = model.coordinates()[x];
    const int preCol = pre.findColumn("moment:" + cx.name), postCol = post.findColumn("moment:" + cx.name);
    Table t;
    t.addNumberColumn(cx.name, pre.column(1 + x).unit);
    t.addTextColumn("curve");
    t.addNumberColumn("moment", pre.column(preCol).unit);
    const size_t poses = pre.numRows() / numMuscles;
    t.appendRows(poses * 4);
    const char* names[4] = {"pre, muscles moving it negative", "post, muscles moving it negative",
                            "pre, muscles moving it positive", "post, muscles moving it positive"};
    for (int curve = 0; curve < 4; ++curve) {
        const Table& src = curve % 2 ? post : pre;
        const int col = curve % 2 ? postCol : preCol;
        const bool positive = curve >= 2;
        for (size_t p = 0; p < poses; ++p) {
            double sum = 0;
            for (size_t k = 0; k < numMuscles; ++k) {
                const double m = src.number(p * numMuscles + k, col);
                if ((m > 0) == positive) sum += m;
            }
            const size_t row = curve * poses + p;
            t.set(row, 0, src.number(p * numMuscles, 1 + x));
            t.set(row, 1, std::string(names[curve]));
            t.set(row, 2, sum);
        }
    }
    return t;
}

// At each end of the sweep and at 0: the change of each total moment about
// the swept coordinate; and the shift of each peak in magnitude and angle.
void printSummary(const Model& model, const PoseGrid& grid, const Table& pre, const Table& post) {
    if (grid.axes.size() != 1) {
        std::printf("(summary needs exactly one varied coordinate)\n");
        return;
    }
    const int x = grid.axes[0].coordinate;
    const auto& cx = model.coordinates()[x];
    const char* u = displayUnit(cx.motion);
    // The first pose, the pose at 0 and the last pose, each once.
    std::vector<size_t> rows = {0};
    for (size_t r = 1; r + 1 < pre.numRows(); ++r)
        if (std::abs(pre.displayNumber(r, 1 + x)) < 1e-9) rows.push_back(r);
    if (pre.numRows() > 1) rows.push_back(pre.numRows() - 1);
    for (const char* k : {"moment", "active_moment", "passive_moment"}) {
        const std::string name = std::string(k) + ":" + cx.name;
        const int a = pre.findColumn(name), b = post.findColumn(name);
        std::printf("%s (N m)\n", name.c_str());
        for (size_t r : rows) {
            const double change = percentChange(pre.number(r, a), post.number(r, b));
            char percent[32] = "n/a";
            if (!std::isnan(change)) std::snprintf(percent, sizeof percent, "%+.1f%%", change);
            std::printf("  at %s = %7.2f %s: %9.2f -> %9.2f (change %+.2f N m, %s of |pre|)\n", cx.name.c_str(),
                        pre.displayNumber(r, 1 + x), u, pre.number(r, a), post.number(r, b),
                        post.number(r, b) - pre.number(r, a), percent);
        }
        // The peak in each direction (findPeak's minimum and maximum), printed
        // when the moment goes that way before or after the operation.
        for (int sign : {-1, 1}) {
            const PeakKind kind = sign < 0 ? PeakKind::Minimum : PeakKind::Maximum;
            const auto pa = findPeak(pre, a, kind), pb = findPeak(post, b, kind);
            if (!pa || !pb || (sign * pa->value <= 0 && sign * pb->value <= 0)) continue;
            const double xa = pre.displayNumber(pa->row, 1 + x), xb = post.displayNumber(pb->row, 1 + x);
            std::printf("  peak %s: %9.2f at %.2f %s -> %9.2f at %.2f %s (%+.2f N m, %+.2f %s)\n",
                        sign < 0 ? "negative" : "positive", pa->value, xa, u, pb->value, xb, u,
                        pb->value - pa->value, xb - xa, u);
        }
    }
}

int runSurgery(const SurgeryOptions& o) {
    const std::string modelFile = resolveModelPath(o.model);
    // The folder may exist (its files are replaced) but must not hold the inputs.
    struct stat outStat;
    if (::stat(o.out.c_str(), &outStat) == 0 && !S_ISDIR(outStat.st_mode))
        throw ModelError(SourceLocation{o.out, 0}, "", "--out must be a folder, and this is a file");
    const size_t slash = o.out.find_last_of('/');
    const std::string parent = slash == std::string::npos ? "." : slash == 0 ? "/" : o.out.substr(0, slash);
    if (::access(parent.c_str(), W_OK) != 0)
        throw ModelError(SourceLocation{o.out, 0}, "", "cannot create the output folder: " + parent +
                                                           " does not exist or is not writable");
    if (::stat(o.out.c_str(), &outStat) == 0)
        checkOutputPaths({o.out + "/model.yaml", o.out + "/model.osim", o.out + "/pre.csv", o.out + "/post.csv",
                          o.out + "/comparison.csv", o.out + "/moments.png"},
                         {modelFile, o.plan});
    ImportOptions import;
    import.diagnostics = commandDiagnostics();
    const ModelSpec preSpec = readModelFile(modelFile, import);
    const SurgeryPlan plan = readSurgeryPlan(o.plan);
    ModelSpec postSpec = applySurgeryPlan(preSpec, plan);
    const Model pre(preSpec, ModelOptions{true, o.rigidTendon});
    const Model post(postSpec, ModelOptions{true, o.rigidTendon});
    const PoseGrid grid = makePoseGrid(pre, o.vary, o.set);
    const std::vector<int> muscles = pre.selectMuscles(o.muscles);
    auto& registry = PluginRegistry::instance();
    const TableWriter& csv = registry.writerFor("x.csv");

    MuscleSweepOptions options;
    options.activation = o.activation;
    options.totals = true;
    options.threads = o.threads;
    const MuscleSweep before = sweepMuscles(pre, grid, muscles, options);
    const MuscleSweep after = sweepMuscles(post, grid, muscles, options);

    // Everything is computed before anything is written, and the files
    // appear together or not at all (a folder made for them goes again).
    OutputSet outputs;
    try {
        outputs.createFolder(o.out);
    } catch (const std::exception& e) {
        throw ModelError(SourceLocation{o.out, 0}, "", std::string("cannot create the output folder: ") + e.what());
    }
    postSpec.sourceFile = o.out + "/model.yaml";
    outputs.write(o.out + "/model.yaml", [&](const std::string& path) { writeModelFile(postSpec, path); });
    // For OpenSim users: the same model in OpenSim's 4.x layout (docs/osim.md, "Writing .osim");
    // a model OpenSim cannot hold is an error before anything is written.
    if (o.osim)
        outputs.write(o.out + "/model.osim", [&](const std::string& path) { writeModelFile(postSpec, path); });
    outputs.write(o.out + "/pre.csv", [&](const std::string& path) { csv.write(before.muscles, path); });
    outputs.write(o.out + "/post.csv", [&](const std::string& path) { csv.write(after.muscles, path); });
    outputs.write(o.out + "/comparison.csv",
                  [&](const std::string& path) { csv.write(comparisonTable(pre, before.totals, after.totals), path); });
    bool plotted = false;
    if (grid.axes.size() == 1) {
        const int x = grid.axes[0].coordinate;
        const Table curves = directionCurves(pre, x, before.muscles, after.muscles, muscles.size());
        PlotRequest r;
        r.title = plan.name + ": moments about " + pre.coordinates()[x].name + " before and after";
        r.xColumn = pre.coordinates()[x].name;
        r.yColumn = "moment";
        r.seriesColumn = "curve";
        r.xLabel = r.xColumn + " (" + displayUnit(pre.coordinates()[x].motion) + ")";
        r.yLabel = "moment about " + r.xColumn + " (N m)";
        try {
            outputs.write(o.out + "/moments.png", [&](const std::string& path) {
                registry.plotterFor(o.out + "/moments.png").plot(curves, r, path);
            });
            plotted = true;
        } catch (const std::exception& e) {
            warn(std::string("no plot: ") + e.what());
        }
    }
    outputs.commit();
    std::printf("plan %s: %zu operation(s) on %s\n", plan.name.c_str(), plan.operations.size(), modelFile.c_str());
    for (const auto& op : plan.operations) std::printf("  %d. %s\n", op.index, op.description.c_str());
    std::printf("wrote %s/model.yaml%s, pre.csv, post.csv, comparison.csv\n", o.out.c_str(), o.osim ? ", model.osim" : "");
    if (plotted) std::printf("wrote %s/moments.png\n", o.out.c_str());
    printSummary(pre, grid, before.totals, after.totals);
    return kExitOk;
}
}  // namespace

void addSurgeryCommand(CLI::App& app, std::function<int()>& run) {
    auto o = std::make_shared<SurgeryOptions>();
    CLI::App* cmd = app.add_subcommand("surgery", "Apply a surgery plan and compare pre- and post-operative sweeps");
    cmd->footer(
        "Writes DIR/model.yaml (the post-operative model; with --osim also DIR/model.osim for OpenSim), DIR/pre.csv and DIR/post.csv (as sinew sweep),\n"
        "DIR/comparison.csv (per pose: pre and post total, active and passive moments and their change in\n"
        "percent) and, for one varied coordinate, DIR/moments.png (Delp 1990, Figure 9). Plans: docs/surgery-plans.md.\n\n"
        "Example:\n"
        "  sinew surgery delp1990 models/delp1990/surgeries/achilles-lengthening-tp-transfer.yaml \\\n"
        "        --vary ankle_angle_r=-30:20:1 --muscles group:plantarflexors,group:dorsiflexors,tib_post_r --out post-op");
    cmd->add_option("MODEL", o->model, "model file, folder with model.yaml, or shipped model name")->required();
    cmd->add_option("PLAN", o->plan, "surgery plan (.yaml)")->required();
    cmd->add_option("--out", o->out, "output folder")->required()->type_name("DIR");
    cmd->add_option("--vary", o->vary, "COORD=FROM:TO:STEP (or COORD=V1,V2,...)")->check(finiteNumbersIn())->type_name("COORD=FROM:TO:STEP");
    cmd->add_option("--set", o->set, "COORD=VALUE for a coordinate held fixed")->check(finiteNumbersIn())->type_name("COORD=VALUE");
    cmd->add_option("--muscles", o->muscles, "comma-separated names, group:NAME, or all")->type_name("LIST");
    addNumberOption(cmd, "--activation", o->activation, "activation of every muscle, in [0, 1] (default 1)")->type_name("A");
    cmd->add_flag("--rigid-tendon", o->rigidTendon, "use every muscle's rigid-tendon variant");
    cmd->add_flag("--osim", o->osim, "also write the post-operative model as DIR/model.osim (OpenSim 4.x, docs/osim.md)");
    cmd->add_option("--threads", o->threads, "worker threads (0: all cores)")->check(CLI::NonNegativeNumber);
    cmd->callback([o, &run] { run = [o] { return runSurgery(*o); }; });
}

}  // namespace sinew

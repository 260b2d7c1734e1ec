// sinew surgery MODEL PLAN.yaml --out DIR [sweep options]: the pre- and
// post-operative model swept over the same poses, and what changed; with
// --motion FILE, the two analysed over the frames of a motion instead (a gait
// cycle), as `sinew analyze` does.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sys/stat.h>
#include <unistd.h>

#include "analysis/motion_analysis.h"
#include "analysis/muscle_sweep.h"
#include "common.h"
#include "model/model.h"
#include "motion_poses.h"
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
    // --motion mode
    std::string motion;
    std::string cycle;                 ///< "T0:T1", or "" for the whole motion against time
    std::vector<std::string> plotY;    ///< quantities plotted pre vs post (default below)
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

// The folder may exist (its files are replaced) but must not hold the inputs.
void checkOutputFolder(const std::string& out, const std::vector<std::string>& files,
                       const std::vector<std::string>& inputs) {
    struct stat outStat;
    if (::stat(out.c_str(), &outStat) == 0 && !S_ISDIR(outStat.st_mode))
        throw ModelError(SourceLocation{out, 0}, "", "--out must be a folder, and this is a file");
    if (::stat(out.c_str(), &outStat) == 0) checkOutputPaths(files, inputs);
    else checkOutputFolderCanBeMade(out);
}

// The output folder made and the post-operative model written into it, first
// of both modes' files: DIR/model.yaml and, with --osim, DIR/model.osim
// (OpenSim's 4.x layout, docs/osim.md "Writing .osim"; a model OpenSim cannot
// hold is an error before anything is written).
void writePostOperativeModel(OutputSet& outputs, const SurgeryOptions& o, ModelSpec& postSpec) {
    try {
        outputs.createFolder(o.out);
    } catch (const std::exception& e) {
        throw ModelError(SourceLocation{o.out, 0}, "", std::string("cannot create the output folder: ") + e.what());
    }
    postSpec.sourceFile = o.out + "/model.yaml";
    outputs.write(o.out + "/model.yaml", [&](const std::string& path) { writeModelFile(postSpec, path); });
    if (o.osim)
        outputs.write(o.out + "/model.osim", [&](const std::string& path) { writeModelFile(postSpec, path); });
}

int runSurgery(const SurgeryOptions& o) {
    const std::string modelFile = resolveModelPath(o.model);
    checkOutputFolder(o.out, {o.out + "/model.yaml", o.out + "/model.osim", o.out + "/pre.csv", o.out + "/post.csv",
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
    writePostOperativeModel(outputs, o, postSpec);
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

// ---- --motion: the plan's effect over the frames of a motion ----

// "T0:T1" (s): the times of two successive heel strikes of the same foot.
bool parseCycle(const std::string& text, double& t0, double& t1) {
    const size_t colon = text.find(':');
    if (colon == std::string::npos) return false;
    char* end = nullptr;
    const std::string a = text.substr(0, colon), b = text.substr(colon + 1);
    t0 = std::strtod(a.c_str(), &end);
    if (a.empty() || *end != '\0') return false;
    t1 = std::strtod(b.c_str(), &end);
    if (b.empty() || *end != '\0') return false;
    return std::isfinite(t0) && std::isfinite(t1) && t0 < t1;
}

// "moment_arm:knee_angle_r" -> "moment_arm_knee_angle_r": a file name.
std::string fileWord(const std::string& quantity) {
    std::string s = quantity;
    std::replace(s.begin(), s.end(), ':', '_');
    return s;
}

// The quantities compared, in the order of `sinew analyze`'s files: the
// length, the fiber states and forces, then moment arms and moments about the
// coordinates some selected muscle spans, before or after the operation (a
// transfer can change which joints a muscle crosses).
std::vector<std::string> motionQuantities(const Model& pre, const Model& post, const std::vector<int>& muscles) {
    std::set<int> spanned = spannedByAny(pre, muscles);
    for (int c : spannedByAny(post, muscles)) spanned.insert(c);
    std::vector<std::string> q = {"mt_length", "fiber_length", "normalized_fiber_length", "pennation_angle",
                                  "tendon_length", "active_fiber_force", "passive_fiber_force", "tendon_force"};
    for (int c : spanned) q.push_back("moment_arm:" + pre.coordinates()[c].name);
    for (int c : spanned) q.push_back("moment:" + pre.coordinates()[c].name);
    return q;
}

// Pre and post curves of one quantity against time or the gait cycle: a long
// table (x, curve, value) for the plot writer, two curves per muscle.
Table motionCurves(const Table& comparison, const std::string& xColumn, const std::string& quantity) {
    const int x = comparison.findColumn(xColumn), m = comparison.findColumn("muscle"),
              pre = comparison.findColumn("pre_" + quantity), post = comparison.findColumn("post_" + quantity);
    Table t;
    t.addNumberColumn(xColumn, comparison.column(x).unit);
    t.addTextColumn("curve");
    t.addNumberColumn(quantity, comparison.column(pre).unit);
    const size_t n = comparison.numRows();
    t.appendRows(2 * n);
    // All pre curves first, then all post, so that with coloursPerRound = the
    // number of muscles each muscle keeps its colour, pre solid and post dashed.
    for (int side = 0; side < 2; ++side)
        for (size_t r = 0; r < n; ++r) {
            const size_t row = side * n + r;
            t.set(row, 0, comparison.number(r, x));
            t.set(row, 1, comparison.text(r, m) + (side ? ", post" : ", pre"));
            t.set(row, 2, comparison.number(r, side ? post : pre));
        }
    return t;
}

// Per muscle and quantity: the range before and after and the range of the
// change over the frames, in the units people read (deg for the pennation).
void printMotionSummary(const Table& comparison, const std::vector<std::string>& quantities,
                        const std::vector<int>& muscles, const Model& model) {
    const int m = comparison.findColumn("muscle");
    for (const int muscle : muscles) {
        const std::string& name = model.muscleName(muscle);
        std::printf("%s\n", name.c_str());
        for (const auto& q : quantities) {
            const int pre = comparison.findColumn("pre_" + q), post = comparison.findColumn("post_" + q),
                      change = comparison.findColumn("change_" + q);
            double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
            for (size_t r = 0; r < comparison.numRows(); ++r) {
                if (comparison.text(r, m) != name) continue;
                const int cols[3] = {pre, post, change};
                for (int k = 0; k < 3; ++k) {
                    const double v = comparison.displayNumber(r, cols[k]);
                    lo[k] = std::min(lo[k], v);
                    hi[k] = std::max(hi[k], v);
                }
            }
            const std::string unit = displayUnitOf(comparison.column(pre).unit).unit;
            std::printf("  %-28s pre %10.6g .. %-10.6g post %10.6g .. %-10.6g change %+.6g .. %+.6g %s\n", q.c_str(),
                        lo[0], hi[0], lo[1], hi[1], lo[2], hi[2], unit.c_str());
        }
    }
}

int runSurgeryMotion(const SurgeryOptions& o) {
    if (!(o.activation >= 0.0 && o.activation <= 1.0))
        throw ModelError(SourceLocation{}, "", "--activation must lie in [0, 1], got " + std::to_string(o.activation));
    double t0 = 0, t1 = 0;
    if (!o.cycle.empty() && !parseCycle(o.cycle, t0, t1))
        throw ModelError(SourceLocation{}, "",
                         "--cycle: expected T0:T1, two times in s with T0 < T1, got '" + o.cycle + "'");
    const std::string modelFile = resolveModelPath(o.model);
    const std::vector<std::string> plotY = o.plotY.empty() ? std::vector<std::string>{"mt_length", "fiber_length"}
                                                           : o.plotY;
    std::vector<std::string> files = {o.out + "/model.yaml", o.out + "/model.osim", o.out + "/pre.csv",
                                      o.out + "/post.csv", o.out + "/motion_comparison.csv"};
    for (const auto& y : plotY) files.push_back(o.out + "/motion_" + fileWord(y) + ".png");
    checkOutputFolder(o.out, files, {modelFile, o.plan, o.motion});

    ImportOptions import;
    import.diagnostics = commandDiagnostics();
    const ModelSpec preSpec = readModelFile(modelFile, import);
    const SurgeryPlan plan = readSurgeryPlan(o.plan);
    ModelSpec postSpec = applySurgeryPlan(preSpec, plan);
    ModelOptions build;
    build.muscleForces = true;
    build.rigidTendon = o.rigidTendon;
    const Model pre(preSpec, build);
    const Model post(postSpec, build);
    const std::vector<int> muscles = pre.selectMuscles(o.muscles);

    // The frames, by the rules of `sinew analyze`; an operation changes no
    // coordinate, so the post-operative model takes the same poses.
    MotionTable motion = readMotion(o.motion);
    std::vector<std::vector<double>> poses = motionPoses(pre, motion);
    std::vector<double> times = motion.time, percent;
    if (!o.cycle.empty()) {
        // The frames of one cycle, with a tolerance for times written to a few
        // digits (OpenSim writes 8 significant ones).
        const double slack = 1e-9 * std::max(1.0, std::abs(t1));
        std::vector<std::vector<double>> kept;
        std::vector<double> keptTimes;
        for (size_t i = 0; i < poses.size(); ++i)
            if (times[i] >= t0 - slack && times[i] <= t1 + slack) {
                kept.push_back(poses[i]);
                keptTimes.push_back(times[i]);
                percent.push_back(100.0 * (times[i] - t0) / (t1 - t0));
            }
        if (kept.size() < 2)
            throw ModelError(SourceLocation{o.motion, 0}, "",
                             "--cycle " + o.cycle + ": " + std::to_string(kept.size()) +
                                 " frame(s) of the motion lie in that time range (it spans " +
                                 std::to_string(times.front()) + " to " + std::to_string(times.back()) +
                                 " s); a cycle needs at least 2");
        poses = std::move(kept);
        times = std::move(keptTimes);
    }

    MotionAnalysisOptions analysis;
    analysis.activation = o.activation;
    const Table before = analyzeMotion(pre, times, poses, muscles, analysis);
    const Table after = analyzeMotion(post, times, poses, muscles, analysis);
    MotionComparisonOptions compare;
    compare.quantities = motionQuantities(pre, post, muscles);
    compare.cyclePercent = percent;
    const Table comparison = compareMotionAnalyses(before, after, compare);
    for (const auto& y : plotY)
        if (std::find(compare.quantities.begin(), compare.quantities.end(), y) == compare.quantities.end()) {
            std::string list;
            for (const auto& q : compare.quantities) list += (list.empty() ? "" : ", ") + q;
            throw ModelError(SourceLocation{}, "", "--y " + y + ": not a compared quantity (" + list + ")");
        }

    auto& registry = PluginRegistry::instance();
    const TableWriter& csv = registry.writerFor("x.csv");
    OutputSet outputs;  // all files or none (a folder made for them goes again)
    writePostOperativeModel(outputs, o, postSpec);
    outputs.write(o.out + "/pre.csv", [&](const std::string& path) { csv.write(before, path); });
    outputs.write(o.out + "/post.csv", [&](const std::string& path) { csv.write(after, path); });
    outputs.write(o.out + "/motion_comparison.csv", [&](const std::string& path) { csv.write(comparison, path); });
    const std::string x = percent.empty() ? "time" : "gait_cycle_percent";
    std::vector<std::string> plotted;
    for (const auto& y : plotY) {
        const std::string file = o.out + "/motion_" + fileWord(y) + ".png";
        PlotRequest r;
        r.title = plan.name + ": " + y + ", before (solid) and after (dashed)";
        r.xColumn = x;
        r.yColumn = y;
        r.seriesColumn = "curve";
        r.coloursPerRound = muscles.size();
        r.xLabel = percent.empty() ? "time (s)" : "gait cycle (%)";
        const std::string unit = displayUnitOf(comparison.column(comparison.findColumn("pre_" + y)).unit).unit;
        r.yLabel = y + (unit.empty() ? "" : " (" + unit + ")");
        try {
            outputs.write(file, [&](const std::string& path) {
                registry.plotterFor(file).plot(motionCurves(comparison, x, y), r, path);
            });
            plotted.push_back(file);
        } catch (const std::exception& e) {
            warn(std::string("no plot: ") + e.what());
        }
    }
    outputs.commit();
    std::printf("plan %s: %zu operation(s) on %s\n", plan.name.c_str(), plan.operations.size(), modelFile.c_str());
    for (const auto& op : plan.operations) std::printf("  %d. %s\n", op.index, op.description.c_str());
    std::printf("motion %s: %zu frames (%.6g to %.6g s)%s\n", o.motion.c_str(), times.size(), times.front(),
                times.back(), percent.empty() ? "" : (", one gait cycle " + o.cycle + " s").c_str());
    std::printf("wrote %s/model.yaml%s, pre.csv, post.csv, motion_comparison.csv\n", o.out.c_str(),
                o.osim ? ", model.osim" : "");
    for (const auto& f : plotted) std::printf("wrote %s\n", f.c_str());
    printMotionSummary(comparison, compare.quantities, muscles, pre);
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
        "With --motion FILE the two models are analysed over the motion's frames as `sinew analyze` does:\n"
        "DIR/pre.csv and DIR/post.csv (as `sinew analyze --out FILE.csv`), DIR/motion_comparison.csv (per frame and\n"
        "muscle: pre_Q, post_Q and change_Q = post - pre of each quantity Q) and DIR/motion_<Q>.png, pre vs post\n"
        "over time, or over % of the gait cycle with --cycle T0:T1.\n\n"
        "Example:\n"
        "  sinew surgery delp1990 models/delp1990/surgeries/achilles-lengthening-tp-transfer.yaml \\\n"
        "        --vary ankle_angle_r=-30:20:1 --muscles group:plantarflexors,group:dorsiflexors,tib_post_r --out post-op\n"
        "  sinew surgery subject01.osim docs/examples/gait-lab/hamstring-lengthening-gait2354.yaml --motion walk_ik.mot \\\n"
        "        --cycle 0.6183:1.8533 --muscles bifemlh_r,psoas_r --y mt_length,fiber_length --out walk-post-op");
    cmd->add_option("MODEL", o->model, "model file, folder with model.yaml, or shipped model name")->required();
    cmd->add_option("PLAN", o->plan, "surgery plan (.yaml)")->required();
    cmd->add_option("--out", o->out, "output folder (created if missing)")->required()->type_name("DIR");
    CLI::Option* vary = cmd->add_option("--vary", o->vary, "COORD=FROM:TO:STEP (or COORD=V1,V2,...)")
                            ->check(finiteNumbersIn())
                            ->type_name("COORD=FROM:TO:STEP");
    CLI::Option* set = cmd->add_option("--set", o->set, "COORD=VALUE for a coordinate held fixed")
                           ->check(finiteNumbersIn())
                           ->type_name("COORD=VALUE");
    CLI::Option* motion =
        cmd->add_option("--motion", o->motion, "compare over the frames of a motion (.mot, .sto, .csv) instead of a sweep")
            ->type_name("FILE")
            ->excludes(vary)
            ->excludes(set);
    cmd->add_option("--cycle", o->cycle, "with --motion: one gait cycle, from one heel strike to the next (s)")
        ->check(finiteNumbersIn())
        ->needs(motion)
        ->type_name("T0:T1");
    cmd->add_option("--y", o->plotY, "with --motion: quantities plotted pre vs post (default mt_length,fiber_length)")
        ->delimiter(',')
        ->needs(motion)
        ->type_name("QUANTITY");
    cmd->add_option("--muscles", o->muscles, "comma-separated names, group:NAME, or all")->type_name("LIST");
    addNumberOption(cmd, "--activation", o->activation, "activation of every muscle, in [0, 1] (default 1)")->type_name("A");
    cmd->add_flag("--rigid-tendon", o->rigidTendon, "use every muscle's rigid-tendon variant");
    cmd->add_flag("--osim", o->osim, "also write the post-operative model as DIR/model.osim (OpenSim 4.x, docs/osim.md)");
    cmd->add_option("--threads", o->threads, "worker threads (0: all cores)")->check(CLI::NonNegativeNumber);
    cmd->callback([o, &run] { run = [o] { return o->motion.empty() ? runSurgery(*o) : runSurgeryMotion(*o); }; });
}

}  // namespace sinew

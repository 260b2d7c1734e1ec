// sinew sensitivity MODEL --parameter P --change 5% --out FILE: how far each
// muscle's angle of peak active force moves, and how much its force at the old
// angle changes, when tendon slack length or optimal fiber length changes.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "analysis/pose_grid.h"
#include "pose_grid_args.h"
#include "analysis/sensitivity.h"
#include "common.h"
#include "util/atomic_file.h"
#include "util/model_path.h"
#include "model/model.h"
#include "plugin/registry.h"
#include "spec/model_error.h"

namespace sinew {

namespace {
struct SensitivityCliOptions {
    std::string model;
    std::string parameter, change;
    std::string muscles = "all";
    std::string coordinate;
    std::vector<std::string> set;
    std::string range;
    std::string out, plot;
    bool rigidTendon = false;
    int threads = 0;
};

// "FROM:TO" in degrees -> radians.
void parseRange(const std::string& text, double& from, double& to) {
    const size_t colon = text.find(':');
    auto bad = [&] {
        return ModelError(SourceLocation{}, "", "--range '" + text + "': expected FROM:TO in degrees, FROM < TO");
    };
    if (colon == std::string::npos || text.find(':', colon + 1) != std::string::npos) throw bad();
    auto number = [&](const std::string& s) {
        size_t used = 0;
        double v = 0;
        try {
            v = std::stod(s, &used);
        } catch (const std::exception&) {
            throw bad();
        }
        if (used != s.size() || !std::isfinite(v)) throw bad();
        return v * M_PI / 180.0;
    };
    from = number(text.substr(0, colon));
    to = number(text.substr(colon + 1));
    if (!(from < to)) throw bad();
}

int runSensitivity(const SensitivityCliOptions& o) {
    SensitivityOptions options;
    options.parameter = o.parameter;
    options.change = parseRelativeChange(o.change);
    if (!o.range.empty()) {
        options.customRange = true;
        parseRange(o.range, options.rangeFrom, options.rangeTo);
    }
    checkOutputPaths({o.out, o.plot}, {resolveModelPath(o.model)});
    const auto model = loadModel(o.model, ModelOptions{true, o.rigidTendon});
    options.muscles = model->selectMuscles(o.muscles);
    options.coordinate = o.coordinate;
    options.basePose = makePoseGrid(*model, {}, o.set).base;
    options.threads = o.threads;
    const auto& registry = PluginRegistry::instance();
    // Find the writers before computing, so that a bad file name fails fast.
    const TableWriter& writer = registry.writerFor(o.out);
    const PlotWriter* plotter = o.plot.empty() ? nullptr : &registry.plotterFor(o.plot);

    const Sensitivity result = calcSensitivity(*model, options);
    const Table& t = result.table;
    OutputSet outputs;  // the table and the plot, or neither
    outputs.write(o.out, [&](const std::string& path) { writer.write(t, path); });

    // The most sensitive muscles first, as the paper discusses them.
    const int dCol = t.findColumn("delta_theta0"), fCol = t.findColumn("force_change_percent");
    const int rCol = t.findColumn("tendon_slack_to_moment_arm"), qCol = t.findColumn("tendon_to_fiber");
    std::vector<size_t> order(t.numRows());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    auto magnitude = [&](size_t r) {
        const double d = t.number(r, dCol);
        return std::isfinite(d) ? std::abs(d) : -1.0;
    };
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return magnitude(a) > magnitude(b); });
    const char* sign = options.change >= 0 ? "+" : "";
    std::printf("%s %s%.4g%%: largest shifts of the angle of peak active force\n", o.parameter.c_str(), sign,
                100.0 * options.change);
    std::printf("  %-14s %-18s %9s %9s %9s %8s %8s\n", "muscle", "coordinate", "theta0", "delta", "force%", "lTs/ma",
                "lTs/l0");
    for (size_t i = 0; i < order.size() && i < 8; ++i) {
        const size_t r = order[i];
        std::printf("  %-14s %-18s %9.2f %9.2f %9.2f %8.2f %8.2f%s\n", t.text(r, 0).c_str(), t.text(r, 1).c_str(),
                    t.number(r, t.findColumn("theta0")), t.number(r, dCol), t.number(r, fCol), t.number(r, rCol),
                    t.number(r, qCol), t.number(r, t.findColumn("at_range_end")) != 0.0 ? "  (at range end)" : "");
    }

    PlotRequest plot;
    if (plotter) {
        char title[200];
        std::snprintf(title, sizeof title, "%s: %s %s%.4g%%", model->spec().name.c_str(), o.parameter.c_str(), sign,
                      100.0 * options.change);
        plot.title = title;
        plot.bars = true;
        plot.categoryColumn = "muscle";
        plot.barPanels = {{"delta_theta0", "shift of the angle of peak active force (deg)"},
                          {"force_change_percent", "change of active force at the old angle (%)"}};
        plot.flagColumn = "at_range_end";
        plot.flagLabel = "peak at the end of the range";
        plot.otherLabel = "peak inside the range";
        outputs.write(o.plot, [&](const std::string& path) { plotter->plot(t, plot, path); });
    }
    outputs.commit();
    std::printf("wrote %zu rows (one per muscle) to %s\n", t.numRows(), o.out.c_str());
    if (plotter) std::printf("wrote plot to %s\n", o.plot.c_str());
    std::fflush(stdout);  // the warnings follow the summary they are about
    for (const auto& w : result.warnings) warn(w);
    return kExitOk;
}
}  // namespace

void addSensitivityCommand(CLI::App& app, std::function<int()>& run) {
    auto o = std::make_shared<SensitivityCliOptions>();
    CLI::App* cmd = app.add_subcommand(
        "sensitivity",
        "How the angle of peak active force moves when tendon slack length or optimal fiber length changes");
    cmd->footer(
        "For each muscle: theta0, the joint angle of peak active fiber force at activation 1 over the\n"
        "coordinate's range (to 0.01 deg); theta0 after the change; the shift; the percentage change of\n"
        "active force at the old theta0 (negative for a decrease); and the ratios at theta0 that explain\n"
        "them: lTs/|ma|, l0/|ma|, lTs/l0. The coordinate is, per muscle, the one about which it has the\n"
        "largest |moment arm| (others stay at their defaults or --set values). A peak at the end of the\n"
        "searched range is flagged (at_range_end = 1). --change takes a percentage (5%, -5%) or a\n"
        "fraction (0.05 = 5%). Angles are in degrees.\n\n"
        "Output columns: muscle, coordinate, theta0, theta0_after, delta_theta0 (deg),\n"
        "force_change_percent, tendon_slack_to_moment_arm, fiber_to_moment_arm, tendon_to_fiber,\n"
        "at_range_end. See docs/analyses.md, \"Sensitivity\".\n\n"
        "Examples:\n"
        "  sinew sensitivity delp1990 --parameter tendon_slack_length --change 5% \\\n"
        "        --out lts.csv --plot lts.png\n"
        "  sinew sensitivity delp1990 --parameter optimal_fiber_length --change -5% \\\n"
        "        --muscles group:knee_flexors --coordinate knee_angle_r --set hip_flexion_r=30 --out l0.csv\n"
        "  sinew sensitivity delp1990 --parameter tendon_slack_length --change 5% --muscles soleus_r \\\n"
        "        --range -60:60 --out wide.csv     (past the anatomical range, with a warning)");
    cmd->add_option("MODEL", o->model, "model file, folder with model.yaml, or shipped model name")->required();
    cmd->add_option("--parameter", o->parameter, "tendon_slack_length or optimal_fiber_length")
        ->required()
        ->type_name("NAME");
    cmd->add_option("--change", o->change, "relative change: 5%, -5%, or a fraction such as 0.05")
        ->required()
        ->check(finiteNumbersIn())->type_name("PERCENT");
    cmd->add_option("--muscles", o->muscles, "comma-separated names, group:NAME, or all (default)")->type_name("LIST");
    cmd->add_option("--coordinate", o->coordinate,
                    "search over this coordinate for every muscle (default: per muscle, the largest |moment arm|)")
        ->type_name("COORD");
    cmd->add_option("--set", o->set, "COORD=VALUE for a coordinate held fixed (deg)")->check(finiteNumbersIn())->type_name("COORD=VALUE");
    cmd->add_option("--range", o->range,
                    "search FROM:TO deg instead of the coordinate's range; may go past it, with a warning")
        ->check(finiteNumbersIn())->type_name("FROM:TO");
    cmd->add_flag("--rigid-tendon", o->rigidTendon, "use every muscle's rigid-tendon variant");
    cmd->add_option("--out", o->out, "output file, one row per muscle (.csv)")->required()->type_name("FILE");
    cmd->add_option("--plot", o->plot, "also draw delta_theta0 and force_change_percent as bar charts (.svg or .png)")
        ->type_name("FILE");
    cmd->add_option("--threads", o->threads, "worker threads (0: all cores)")->check(CLI::NonNegativeNumber);
    cmd->callback([o, &run] { run = [o] { return runSensitivity(*o); }; });
}

}  // namespace sinew

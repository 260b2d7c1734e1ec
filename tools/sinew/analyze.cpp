// sinew analyze MODEL --motion FILE --out DIR|FILE.csv: OpenSim's MuscleAnalysis
// over a motion (docs/analyses.md, "Motions").
#include <cmath>
#include <cstdio>
#include <iostream>
#include <set>
#include <sys/stat.h>

#include "analysis/motion_analysis.h"
#include "common.h"
#include "motion_poses.h"
#include "model/model.h"
#include "motion/motion_file.h"
#include "plugin/registry.h"
#include "spec/model_error.h"
#include "util/atomic_file.h"
#include "util/model_path.h"

namespace sinew {

namespace {
struct AnalyzeOptions {
    std::string model, motion, out;
    std::string muscles = "all";
    double activation = 1.0;
    bool geometryOnly = false;
    bool rigidTendon = false;
};

bool endsWith(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::string stem(const std::string& path) {
    const size_t slash = path.find_last_of('/');
    std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
    const size_t dot = name.find_last_of('.');
    return dot == std::string::npos || dot == 0 ? name : name.substr(0, dot);
}

// MuscleAnalysis layout: one table per quantity, time then one column per muscle.
Table quantityTable(const Table& t, const std::string& column, const std::vector<int>& muscles, const Model& model,
                    size_t frames) {
    const int col = t.findColumn(column);
    Table q;  // the units of the analysis, so that the writer shows radians in degrees
    q.addNumberColumn("time", t.column(0).unit);
    for (int m : muscles) q.addNumberColumn(model.muscleName(m), t.column(col).unit);
    q.appendRows(frames);
    const size_t nm = muscles.size();
    for (size_t f = 0; f < frames; ++f) {
        q.set(f, 0, t.number(f * nm, 0));
        for (size_t k = 0; k < nm; ++k) q.set(f, 1 + k, t.number(f * nm + k, col));
    }
    return q;
}

std::string camelCase(const std::string& column) {
    std::string out;
    bool upper = true;
    for (char c : column) {
        if (c == '_') {
            upper = true;
            continue;
        }
        out += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
        upper = false;
    }
    return out;
}

int runAnalyze(const AnalyzeOptions& o) {
    if (!(o.activation >= 0.0 && o.activation <= 1.0))
        throw ModelError(SourceLocation{}, "", "--activation must lie in [0, 1], got " + std::to_string(o.activation));
    const bool csv = endsWith(o.out, ".csv");
    const std::string modelPath = resolveModelPath(o.model);
    const std::string prefix = o.out + "/" + stem(o.motion) + "_MuscleAnalysis_";
    if (csv) {
        checkOutputPaths({o.out}, {modelPath, o.motion});
    } else {
        struct stat st;
        if (::stat(o.out.c_str(), &st) == 0 && !S_ISDIR(st.st_mode))
            throw ModelError(SourceLocation{o.out, 0}, "", "--out: not a folder (give a folder, or a file ending in .csv)");
        if (::stat(o.out.c_str(), &st) == 0) checkOutputPaths({prefix + "Length.sto"}, {modelPath, o.motion});
        else checkOutputFolderCanBeMade(o.out);
    }
    const MotionTable motion = readMotion(o.motion);
    const auto model = loadModel(modelPath, ModelOptions{!o.geometryOnly, o.rigidTendon});
    const std::vector<int> muscles = model->selectMuscles(o.muscles);
    const std::vector<std::vector<double>> poses = motionPoses(*model, motion);
    MotionAnalysisOptions options;
    options.activation = o.activation;
    options.forces = !o.geometryOnly;
    const Table t = analyzeMotion(*model, motion.time, poses, muscles, options);

    const auto& registry = PluginRegistry::instance();
    OutputSet outputs;  // all files or none
    if (csv) {
        outputs.write(o.out, [&](const std::string& path) { registry.writerFor(o.out).write(t, path); });
        outputs.commit();
        std::printf("wrote %zu rows (%zu frames x %zu muscles) to %s\n", t.numRows(), poses.size(), muscles.size(),
                    o.out.c_str());
        return kExitOk;
    }
    outputs.createFolder(o.out);  // with its parents; removed again if writing fails
    // Moment arms and moments only about coordinates some selected muscle spans
    // (from the path topology), as OpenSim's MuscleAnalysis is told to.
    const std::set<int> spanned = spannedByAny(*model, muscles);
    std::vector<std::string> columns = {"mt_length"};
    if (!o.geometryOnly)
        for (const char* c : {"fiber_length", "normalized_fiber_length", "pennation_angle", "tendon_length",
                              "active_fiber_force", "passive_fiber_force", "tendon_force"})
            columns.push_back(c);
    for (int c : spanned) columns.push_back("moment_arm:" + model->coordinates()[c].name);
    if (!o.geometryOnly)
        for (int c : spanned) columns.push_back("moment:" + model->coordinates()[c].name);
    const TableWriter& writer = registry.writerFor(prefix + "Length.sto");
    for (const auto& column : columns) {
        const size_t colon = column.find(':');
        const std::string quantity = column == "mt_length" ? "Length"
                                     : colon == std::string::npos
                                         ? camelCase(column)
                                         : camelCase(column.substr(0, colon)) + "_" + column.substr(colon + 1);
        outputs.write(prefix + quantity + ".sto", [&](const std::string& path) {
            writer.write(quantityTable(t, column, muscles, *model, poses.size()), path);
        });
    }
    outputs.commit();
    std::printf("wrote %zu files (%zu frames x %zu muscles) to %s*.sto\n", columns.size(), poses.size(),
                muscles.size(), prefix.c_str());
    return kExitOk;
}
}  // namespace

void addAnalyzeCommand(CLI::App& app, std::function<int()>& run) {
    auto o = std::make_shared<AnalyzeOptions>();
    CLI::App* cmd = app.add_subcommand(
        "analyze", "OpenSim's MuscleAnalysis over a motion: lengths, moment arms, fiber lengths, forces, moments");
    cmd->footer(
        "The motion is an OpenSim .mot/.sto (inDegrees=yes|no) or a .csv with a time column; columns are\n"
        "coordinate names or /jointset/<joint>/<coordinate>/value paths. Coordinates the motion lacks keep\n"
        "their defaults. --out DIR writes <motion>_MuscleAnalysis_<Quantity>.sto files (moment arms and\n"
        "moments for the coordinates the muscles span); --out FILE.csv writes one row per frame and muscle\n"
        "with the columns of `sinew sweep`, preceded by time.\n\n"
        "Examples:\n"
        "  sinew analyze walk.osim --motion walk.mot --out results/\n"
        "  sinew analyze delp1990 --motion knee.mot --muscles group:knee_extensors --out knee.csv");
    cmd->add_option("MODEL", o->model, "model file (.yaml, .osim), folder with model.yaml, or shipped model name")
        ->required();
    cmd->add_option("--motion", o->motion, "motion file (.mot, .sto, .csv)")->required()->type_name("FILE");
    cmd->add_option("--out", o->out, "output folder for .sto files (created if missing), or a .csv file")->required()->type_name("DIR|FILE");
    cmd->add_option("--muscles", o->muscles, "comma-separated names, group:NAME, or all")->type_name("LIST");
    addNumberOption(cmd, "--activation", o->activation, "activation of every muscle, in [0, 1] (default 1)")
        ->type_name("A");
    cmd->add_flag("--geometry-only", o->geometryOnly, "lengths and moment arms only (no muscle models needed)");
    cmd->add_flag("--rigid-tendon", o->rigidTendon, "use every muscle's rigid-tendon variant");
    cmd->callback([o, &run] { run = [o] { return runAnalyze(*o); }; });
}

}  // namespace sinew

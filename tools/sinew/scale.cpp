// sinew scale GENERIC --setup Setup_Scale.xml|plan.yaml --out DIR: OpenSim's
// ScaleTool (docs/scale.md): the generic model scaled to the subject, its
// markers placed on the static trial; every output in DIR or none.
#include <cstdio>
#include <map>
#include <sys/stat.h>

#include "common.h"
#include "model/model.h"
#include "motion/marker_file.h"
#include "plugin/registry.h"
#include "scaling/marker_placement.h"
#include "scaling/scaling.h"
#include "spec/model_error.h"
#include "inverse/inverse_kinematics.h"
#include "util/atomic_file.h"
#include "util/model_path.h"

namespace sinew {

namespace {

struct ScaleOptions {
    std::string model, setup, out;
    bool noPlacement = false;
};

bool endsWith(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::string baseName(const std::string& path, const std::string& fallback) {
    if (path.empty()) return fallback;
    const size_t slash = path.find_last_of('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

int runScale(const ScaleOptions& o) {
    const DiagnosticPolicy& diagnostics = commandDiagnostics();
    const ScaleSetup setup = endsWith(o.setup, ".yaml") || endsWith(o.setup, ".yml")
                                 ? readScalePlan(o.setup, diagnostics)
                                 : readScaleSetup(o.setup, diagnostics);
    std::string modelArgument = o.model;
    if (modelArgument.empty()) {
        if (setup.modelFile.empty())
            throw ModelError(setup.where, "ScaleTool", "no generic model: give GENERIC or <model_file> in the setup");
        modelArgument = setup.modelFile;
    }
    const std::string modelPath = resolveModelPath(modelArgument);

    struct stat st;
    if (::stat(o.out.c_str(), &st) == 0 && !S_ISDIR(st.st_mode))
        throw ModelError(SourceLocation{o.out, 0}, "", "--out must be a folder, and this is a file");
    const std::string modelOut = o.out + "/model.yaml";
    const std::string osimOut = o.out + "/model.osim";
    const std::string scaleOut = o.out + "/" + baseName(setup.scaler.outputScaleFile, "scale_set.xml");
    const std::string poseOut = o.out + "/" + baseName(setup.placer.outputMotionFile, "static_pose.mot");
    const bool place = setup.placer.apply && !o.noPlacement;
    std::vector<std::string> inputs = {modelPath, o.setup, setup.markerSetFile, setup.scaler.markerFile,
                                       setup.placer.markerFile};
    if (::stat(o.out.c_str(), &st) == 0) checkOutputPaths({modelOut, osimOut, scaleOut, place ? poseOut : ""}, inputs);
    else checkOutputFolderCanBeMade(o.out);

    ModelSpec generic = readModelFile(modelPath, ImportOptions{});
    if (!setup.markerSetFile.empty()) readMarkerSetFile(setup.markerSetFile, generic, diagnostics);

    // Each marker file read once (the setup usually names the static trial twice).
    std::map<std::string, MarkerTrajectories> trials;
    auto trialOf = [&](const std::string& file) -> const MarkerTrajectories& {
        auto it = trials.find(file);
        if (it == trials.end()) it = trials.emplace(file, readMarkerFile(file, diagnostics)).first;
        return it->second;
    };
    ModelSpec scaled = generic;
    ScaleFactors factors;
    ScaleReport report;
    if (setup.scaler.apply) {
        const MarkerTrajectories* trial = setup.scaler.markerFile.empty() ? nullptr : &trialOf(setup.scaler.markerFile);
        factors = calcScaleFactors(generic, setup.scaler, trial, diagnostics);
        scaled = scaleModel(generic, factors.segments, setup.scaler.preserveMassDistribution, setup.mass, &report);
        for (const MeasurementResult& m : factors.measurements)
            std::printf("measurement %s: scale factor %.6f (%zu marker pair%s)\n", m.name.c_str(), m.factor,
                        m.pairs.size(), m.pairs.size() == 1 ? "" : "s");
    } else {
        warn("the setup's ModelScaler is absent or not applied: the model is not scaled");
        factors.segments.push_back({"ground", {1, 1, 1}});
        for (const SegmentSpec& s : generic.segments) factors.segments.push_back({s.name, {1, 1, 1}});
    }

    ModelSpec final = scaled;
    MarkerPlacement placement;
    if (place) {
        if (setup.placer.markerFile.empty())
            throw ModelError(setup.placer.where, "MarkerPlacer", "marker placement needs a <marker_file>");
        final = placeMarkers(scaled, setup.placer, trialOf(setup.placer.markerFile), diagnostics, &placement);
        std::printf("static pose: marker error RMS %.4g m, max %.4g m (%s), %zu markers moved\n",
                    placement.fit.rmsError, placement.fit.maxError, placement.fit.worstMarker.c_str(),
                    placement.moved.size());
    }
    final.name = setup.name.empty() ? final.name : setup.name;
    // Built once: a model that could not be built is not written.
    const Model built(final);

    OutputSet outputs;  // all files or none
    if (::stat(o.out.c_str(), &st) != 0) outputs.createFolder(o.out);
    final.sourceFile = modelOut;
    outputs.write(modelOut, [&](const std::string& path) { writeModelFile(final, path); });
    // For OpenSim users: the same model as .osim (the osim plugin's writer).
    outputs.write(osimOut, [&](const std::string& path) { writeModelFile(final, path); });
    outputs.write(scaleOut, [&](const std::string& path) {
        writeFileAtomically(path, [&](std::ostream& out) { writeScaleSet(factors.segments, out); });
    });
    if (place)
        outputs.write(poseOut, [&](const std::string& path) {
            const double time = std::max(setup.placer.timeRange[0], placement.averaged.time.empty()
                                                                         ? setup.placer.timeRange[0]
                                                                         : placement.averaged.time.front());
            writeMotionFile(built, {time}, {placement.fit.pose}, path);
        });
    outputs.commit();
    std::printf("wrote %s, %s, %s%s%s\n", modelOut.c_str(), osimOut.c_str(), scaleOut.c_str(), place ? ", " : "",
                place ? poseOut.c_str() : "");
    if (setup.mass > 0)
        std::printf("mass %.6g kg (generic %.6g kg)\n", report.totalMassAfter, report.totalMassBefore);
    return kExitOk;
}

}  // namespace

void addScaleCommand(CLI::App& app, std::function<int()>& run) {
    auto o = std::make_shared<ScaleOptions>();
    CLI::App* cmd = app.add_subcommand("scale", "Scale a generic model to a subject (OpenSim's ScaleTool setup or a "
                                                "YAML scale plan) and place its markers");
    cmd->footer("Writes DIR/model.yaml and DIR/model.osim (the scaled model, markers placed), the scale factors as\n"
                "OpenSim writes them "
                "(the setup's output_scale_file name, else scale_set.xml) and the static pose (.mot). Example:\n"
                "  sinew scale gait2354_simbody.osim --setup subject01_Setup_Scale.xml --out subject01");
    cmd->add_option("GENERIC", o->model, "the generic model (default: the setup's <model_file>)");
    cmd->add_option("--setup", o->setup, "ScaleTool setup (.xml) or scale plan (.yaml)")->required()->type_name("FILE");
    cmd->add_option("--out", o->out, "output folder (created if missing)")->required()->type_name("DIR");
    cmd->add_flag("--no-placement", o->noPlacement, "scale only: do not place the markers");
    cmd->callback([o, &run] { run = [o] { return runScale(*o); }; });
}

}  // namespace sinew

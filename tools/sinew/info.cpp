// sinew info MODEL: what a model holds.
#include <cstdio>
#include <iostream>

#include "common.h"
#include "model/model.h"
#include "plugin/registry.h"

namespace sinew {

namespace {
struct InfoOptions {
    std::string model;
    ModelSource source;
};

double deg(double rad) { return rad * 180.0 / M_PI; }

int runInfo(const InfoOptions& o) {
    const auto model = loadModel(o.model, ModelOptions{}, true, o.source);
    const ModelSpec& s = model->spec();
    std::printf("model %s (%s)\n", s.name.c_str(), s.sourceFile.c_str());
    if (!s.credits.empty()) std::printf("  %s\n", s.credits.c_str());

    std::printf("\nsegments (%zu)\n", s.segments.size());
    for (const auto& seg : s.segments) {
        std::string meshes;
        for (const auto& m : seg.meshes) meshes += (meshes.empty() ? "" : " ") + m;
        std::printf("  %-12s %8.4f kg  meshes: %s\n", seg.name.c_str(), seg.mass, meshes.empty() ? "-" : meshes.c_str());
    }
    std::printf("\njoints (%zu)\n", s.joints.size());
    for (const auto& j : s.joints)
        std::printf("  %-16s %-10s -> %-10s %s\n", j.name.c_str(), j.parent.c_str(), j.child.c_str(),
                    model->mobilizerKind(j.name).c_str());

    std::printf("\ncoordinates (%zu independent)\n", model->coordinates().size());
    for (const auto& c : model->coordinates()) {
        const char* u = displayUnit(c.motion);
        std::printf("  %-18s default %8.3f %s  range [%9.3f, %9.3f] %s%s%s\n", c.name.c_str(),
                    toDisplayUnits(c.motion, c.defaultValue), u, toDisplayUnits(c.motion, c.rangeMin),
                    toDisplayUnits(c.motion, c.rangeMax), u, c.clamped ? "  clamped" : "", c.locked ? "  locked" : "");
    }
    for (const auto& cp : s.couplings) std::printf("  %-18s follows %s (coupling %s)\n", cp.dependent.c_str(),
                                                   cp.independent.c_str(), cp.name.c_str());

    std::printf("\nmuscles (%zu)\n  %-14s %-6s %9s %9s %9s %8s %6s  spans\n", s.muscles.size(), "name", "model",
                "F0 (N)", "l0 (m)", "lTs (m)", "penn(deg)", "points");
    for (int i = 0; i < model->numMuscles(); ++i) {
        const MuscleSpec& m = s.muscles[i];
        std::string spans;
        for (int c : model->spannedCoordinates(i)) spans += (spans.empty() ? "" : " ") + model->coordinates()[c].name;
        std::printf("  %-14s %-6s %9.1f %9.4f %9.4f %8.1f %6zu  %s\n", m.name.c_str(), m.model.c_str(),
                    m.parameter("max_isometric_force", 0), m.parameter("optimal_fiber_length", 0),
                    m.parameter("tendon_slack_length", 0), deg(m.parameter("pennation_angle", 0)), m.path.size(),
                    spans.c_str());
    }
    std::printf("\ngroups (%zu)\n", s.groups.size());
    for (const auto& g : s.groups) {
        std::string ms;
        for (const auto& m : g.muscles) ms += (ms.empty() ? "" : " ") + m;
        std::printf("  %-22s %s\n", g.name.c_str(), ms.c_str());
    }
    if (!s.landmarks.empty()) {
        std::printf("\nlandmarks (%zu)\n", s.landmarks.size());
        for (const auto& l : s.landmarks)
            std::printf("  %-24s on %-10s at (%.4f, %.4f, %.4f) m\n", l.name.c_str(), l.segment.c_str(),
                        l.location[0], l.location[1], l.location[2]);
    }
    if (!s.markers.empty()) {
        std::printf("\nmarkers (%zu)\n", s.markers.size());
        for (const auto& k : s.markers)
            std::printf("  %-24s on %-10s at (%.4f, %.4f, %.4f) m%s\n", k.name.c_str(), k.segment.c_str(),
                        k.location[0], k.location[1], k.location[2], k.fixed ? "  fixed" : "");
    }
    if (!s.actuators.empty()) {
        std::printf("\nactuators (%zu)\n", s.actuators.size());
        for (const auto& a : s.actuators) {
            const std::string on = a.kind == ActuatorKind::Coordinate ? a.coordinate
                                   : a.kind == ActuatorKind::Point    ? a.body
                                                                      : a.bodyA + (a.bodyB.empty() ? "" : " / " + a.bodyB);
            std::printf("  %-18s %-10s on %-18s optimal force %g, control [%g, %g]\n", a.name.c_str(),
                        actuatorKindName(a.kind), on.c_str(), a.optimalForce, a.minControl, a.maxControl);
        }
    }
    for (const auto& c : s.controls)
        std::printf("  control of %s prescribed (%s)%s%s\n", c.target.c_str(), functionKindName(c.function.kind),
                    c.controller.empty() ? "" : " by ", c.controller.c_str());
    std::printf("\nplugins\n");
    for (const auto& e : PluginRegistry::instance().entries()) {
        std::string ext;
        for (const auto& x : e.extensions) ext += (ext.empty() ? "" : " ") + x;
        std::printf("  %-8s %-15s %-12s %s\n", e.name.c_str(), toString(e.kind), ext.c_str(), e.description.c_str());
    }
    return kExitOk;
}
}  // namespace

void addInfoCommand(CLI::App& app, std::function<int()>& run) {
    auto opts = std::make_shared<InfoOptions>();
    CLI::App* cmd = app.add_subcommand("info", "List a model's segments, joints, coordinates, muscles, groups, landmarks, markers and plugins");
    cmd->footer("Example:\n  sinew info delp1990");
    cmd->add_option("MODEL", opts->model, "model file, folder with model.yaml, or shipped model name")->required();
    addImportOptions(cmd, opts->source);
    cmd->callback([opts, &run] { run = [opts] { return runInfo(*opts); }; });
}

}  // namespace sinew

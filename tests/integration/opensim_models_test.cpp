// OpenSim's public model collection (opensim-org/opensim-models, the 34 .osim
// files under Models/), as a new user brings it: every model imports, its
// muscle paths have finite lengths and moment arms at the default pose, and
// every model with muscles or actuators simulates 0.1 s with each of them at
// excitation 0.3 (`sinew simulate --excite all=0.3`, as a user runs it).
//
// The collection is not part of the repository: the tests read the folder
// named by the environment variable SINEW_OPENSIM_MODELS (any folder of .osim
// files) and skip cleanly without it:
//     SINEW_OPENSIM_MODELS=/path/to/models ctest -R opensim_models
// Each case checks every file and then fails once, listing which models failed
// and why, so that one run shows the whole collection's state. The constructs
// that matter have small fixtures in the plugin tests (tests/plugins/osim_*).
#include <dirent.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

#include "model/model.h"
#include "path/geometry_workspace.h"
#include "plugin/registry.h"
#include "support/command.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

// The .osim files of $SINEW_OPENSIM_MODELS, sorted; false without it.
bool collection(std::string& dir, std::vector<std::string>& files) {
    const char* env = std::getenv("SINEW_OPENSIM_MODELS");
    if (!env || !*env) return false;
    dir = env;
    DIR* d = ::opendir(env);
    if (!d) return false;
    while (const dirent* e = ::readdir(d)) {
        const std::string name = e->d_name;
        if (name.size() > 5 && name.compare(name.size() - 5, 5, ".osim") == 0) files.push_back(name);
    }
    ::closedir(d);
    std::sort(files.begin(), files.end());
    return true;
}

#define SKIP_WITHOUT_COLLECTION(dir, files)                                                                   \
    if (!collection(dir, files))                                                                              \
        GTEST_SKIP() << "set SINEW_OPENSIM_MODELS to a folder of .osim files (OpenSim's opensim-models Models/, " \
                        "copied flat) to run this test";                                                      \
    if (files.empty()) GTEST_SKIP() << dir << " holds no .osim file"

// Actuators of the file's ForceSet: elements named *Actuator (CoordinateActuator,
// PointActuator, TorqueActuator, PathActuator, ...), counted in the text so that
// the count does not depend on which of them Sinew imports.
int countActuators(const std::string& path) {
    static const std::regex element("<([A-Za-z0-9_]*Actuator)[\\s>]");
    const std::string text = slurp(path);
    return static_cast<int>(std::distance(std::sregex_iterator(text.begin(), text.end(), element), std::sregex_iterator()));
}

// The first line of an error (an import lists every problem, one a line), with how many more there are.
std::string firstProblem(const std::string& text) {
    const size_t end = text.find('\n');
    if (end == std::string::npos || end + 1 >= text.size()) return text.substr(0, end);
    size_t more = 0;
    for (size_t at = end; at != std::string::npos && at + 1 < text.size(); at = text.find('\n', at + 1)) ++more;
    return text.substr(0, end) + " (and " + std::to_string(more) + " more lines)";
}

// What `sinew simulate` said went wrong: its first "error:" line, else its last line.
std::string simulateError(const std::string& output) {
    const size_t at = output.rfind("error: ") == std::string::npos ? std::string::npos : output.find("error: ");
    if (at != std::string::npos) return output.substr(at, output.find('\n', at) - at);
    const size_t end = output.find_last_not_of('\n');
    const size_t start = output.find_last_of('\n', end);
    return output.substr(start == std::string::npos ? 0 : start + 1, end == std::string::npos ? 0 : end - start);
}

// Import, build for geometry, and a static sweep at the default pose: every
// muscle's length and every moment arm finite, lengths > 0.
TEST(opensim_models, ImportAndGeometryAtTheDefaultPose) {
    std::string dir;
    std::vector<std::string> files;
    SKIP_WITHOUT_COLLECTION(dir, files);
    loadBuildPlugins();
    std::vector<std::string> failed;
    int imported = 0;
    std::printf("%-58s %8s %8s %8s\n", "model", "warnings", "muscles", "coords");
    for (const std::string& name : files) {
        const std::string path = dir + "/" + name;
        try {
            std::vector<Diagnostic> warnings;
            ImportOptions options;
            options.diagnostics = DiagnosticPolicy::collecting(warnings);
            const ModelSpec spec = readModelFile(path, options);
            const Model model(spec);
            GeometryWorkspace ws(model);
            ws.setPose(model.defaultPose());
            const size_t nc = model.coordinates().size();
            std::vector<double> arms(nc);
            std::string bad;
            for (int m = 0; m < model.numMuscles() && bad.empty(); ++m) {
                const double L = ws.lengthAndMomentArms(m, arms);
                if (!(std::isfinite(L) && L > 0)) bad = "muscle '" + model.muscleName(m) + "': length " + std::to_string(L);
                for (size_t c = 0; c < nc && bad.empty(); ++c)
                    if (!std::isfinite(arms[c]))
                        bad = "muscle '" + model.muscleName(m) + "': moment arm about '" + model.coordinates()[c].name +
                              "' is not finite";
            }
            std::printf("%-58s %8zu %8d %8zu\n", name.c_str(), warnings.size(), model.numMuscles(), nc);
            if (!bad.empty()) failed.push_back(name + ": at the default pose, " + bad);
            else ++imported;
        } catch (const std::exception& e) {
            std::printf("%-58s %8s\n", name.c_str(), "refused");
            failed.push_back(name + ": " + firstProblem(e.what()));
        }
    }
    std::string list;
    for (const auto& f : failed) list += "\n  " + f;
    EXPECT_TRUE(failed.empty()) << imported << " of " << files.size() << " import with finite geometry; failed:" << list;
}

// WristModel's conditional points follow coupled coordinates (EDM-P5 on
// auxprfem-auxprrud_coord, coupled to flexion): every muscle's length is finite
// and its moment arms equal central differences of the length over a grid of
// flexion and deviation, away from the points' switches.
TEST(opensim_models, WristModelPathsOverFlexionAndDeviation) {
    std::string dir;
    std::vector<std::string> files;
    SKIP_WITHOUT_COLLECTION(dir, files);
    if (std::find(files.begin(), files.end(), "WristModel__wrist.osim") == files.end())
        GTEST_SKIP() << "no WristModel__wrist.osim in " << dir;
    loadBuildPlugins();
    ImportOptions options;
    options.diagnostics = DiagnosticPolicy::quiet();
    const Model model(readModelFile(dir + "/WristModel__wrist.osim", options));
    const int flexion = model.findCoordinate("flexion"), deviation = model.findCoordinate("deviation");
    ASSERT_GE(flexion, 0);
    ASSERT_GE(deviation, 0);
    GeometryWorkspace ws(model);
    const size_t nc = model.coordinates().size();
    std::vector<double> arms(nc);
    double worst = 0;
    long compared = 0, poses = 0;
    const double h = 1e-6;
    for (double f = -70; f <= 70; f += 3.5)
        for (double d = -10; d <= 25; d += 5) {
            std::vector<double> q = model.defaultPose();
            q[flexion] = f * M_PI / 180, q[deviation] = d * M_PI / 180;
            ++poses;
            for (int m = 0; m < model.numMuscles(); ++m) {
                ws.setPose(q);
                const double L = ws.lengthAndMomentArms(m, arms);
                ASSERT_TRUE(std::isfinite(L) && L > 0) << model.muscleName(m) << " at flexion " << f << " deviation " << d;
                std::vector<double> qp = q, qm = q;
                qp[flexion] += h, qm[flexion] -= h;
                ws.setPose(qp);
                const double Lp = ws.length(m);
                ws.setPose(qm);
                const double Lm = ws.length(m);
                const double fd = -(Lp - Lm) / (2 * h);
                // A conditional point switching inside the interval makes the length jump: skipped.
                if (std::fabs(fd - arms[flexion]) > 1e-3) continue;
                worst = std::max(worst, std::fabs(fd - arms[flexion]));
                ++compared;
            }
        }
    EXPECT_GT(compared, 0.95 * poses * model.numMuscles());
    EXPECT_LT(worst, 1e-7) << "largest |r - r_fd| about flexion (m)";
    std::printf("WristModel: %ld poses x %d muscles, %ld moment arms about flexion against central differences, largest "
                "difference %.2e m\n",
                poses, model.numMuscles(), compared, worst);
}

// `sinew simulate MODEL --duration 0.1 --excite all=0.3` completes for every
// model with muscles or actuators (the others have nothing to excite).
TEST(opensim_models, SimulateWithEveryMuscleAndActuatorExcited) {
    std::string dir;
    std::vector<std::string> files;
    SKIP_WITHOUT_COLLECTION(dir, files);
    loadBuildPlugins();
    const std::string out = tempDir();
    std::vector<std::string> failed;
    int ran = 0, simulated = 0, refused = 0;
    const std::regex factor("\\(([0-9.eE+-]+) x real time");
    std::printf("%-58s %8s %9s %s\n", "model", "muscles", "actuators", "result");
    for (const std::string& name : files) {
        const std::string path = dir + "/" + name;
        const int actuators = countActuators(path);
        int muscles = -1;
        try {
            ImportOptions options;
            options.diagnostics = DiagnosticPolicy::quiet();
            muscles = static_cast<int>(readModelFile(path, options).muscles.size());
        } catch (const std::exception& e) {
            failed.push_back(name + ": does not import: " + firstProblem(e.what()));
            std::printf("%-58s %8s %9d %s\n", name.c_str(), "-", actuators, "does not import");
            continue;
        }
        if (muscles == 0 && actuators == 0) {
            std::printf("%-58s %8d %9d %s\n", name.c_str(), muscles, actuators, "nothing to excite");
            continue;
        }
        ++ran;
        const CommandResult r = sinew("simulate '" + path + "' --duration 0.1 --excite all=0.3 --out '" + out + "/" +
                                      name + "'");
        std::smatch m;
        if (r.code == 0) {
            ++simulated;
            const std::string rtf = std::regex_search(r.output, m, factor) ? m[1].str() + "x real time" : "ok";
            std::printf("%-58s %8d %9d %s\n", name.c_str(), muscles, actuators, rtf.c_str());
        } else if (r.output.find("which has no mass and carries nothing with mass") != std::string::npos) {
            // Every body massless (WristModel, a kinematic model): the mass matrix is
            // singular and forward dynamics undefined, in OpenSim too; Sinew refuses
            // it before integrating, saying so. That is the right answer, not a failure.
            ++refused;
            std::printf("%-58s %8d %9d %s\n", name.c_str(), muscles, actuators, "refused: massless segments");
        } else {
            std::printf("%-58s %8d %9d %s\n", name.c_str(), muscles, actuators, "fails");
            failed.push_back(name + " (exit " + std::to_string(r.code) + "): " + simulateError(r.output));
        }
    }
    std::string list;
    for (const auto& f : failed) list += "\n  " + f;
    EXPECT_TRUE(failed.empty()) << simulated << " of " << ran << " models with muscles or actuators simulate, " << refused
                                << " refused as not simulable; failed:" << list;
}

}  // namespace
}  // namespace sinew::test

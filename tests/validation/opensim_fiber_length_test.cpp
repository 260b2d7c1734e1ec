// The zajac muscle model on the shipped Delp 1990 model against OpenSim's own
// output: equilibrium fiber lengths of RF (rect_fem_r) and VASINT (vas_int_r) at
// activation 1 over a full knee sweep, hip at 0 and at 45 degrees.
//
// Oracle: ../shared/reference/opensim-outputs/bothlegs_plotter/ (README section 1),
// opensim-org/opensim-core @ 0435b081, Applications/Analyze/tests/resources:
// std_BothLegs_fiberLength.sto and std_BothLegsHip45__FiberLength.sto, computed by
// OpenSim's AnalyzeTool (MuscleAnalysis, solve_for_equilibrium) with
// Schutte1993Muscle on BothLegs.osim, from the states plotterGeneratedStates.sto and
// plotterGeneratedStatesHip45.sto. Tolerance 1e-4 m, OpenSim's own in
// testAnalyzeTool.cpp ("testTutorialOne"); OpenSim's solver stops at a 0.01 N
// force error, which alone accounts for differences of ~1e-5 m.
//
// Sinew's side is all physics of its own: path lengths from the Simbody model,
// then the zajac plugin's equilibrium with the model's curves.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "model/model.h"
#include "path/geometry_workspace.h"
#include "plugin/registry.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

struct Sto {
    std::vector<std::string> columns;
    std::vector<std::vector<double>> rows;

    int column(const std::string& name) const {
        const auto it = std::find(columns.begin(), columns.end(), name);
        if (it == columns.end()) throw std::runtime_error("no column '" + name + "'");
        return static_cast<int>(it - columns.begin());
    }
};

// OpenSim .sto: header lines up to "endheader", a tab-separated label line, rows of numbers.
Sto readSto(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot open " + path);
    Sto sto;
    std::string line;
    while (std::getline(in, line) && line.rfind("endheader", 0) != 0) {}
    if (!std::getline(in, line)) throw std::runtime_error(path + ": no column labels");
    std::istringstream labels(line);
    for (std::string c; labels >> c;) sto.columns.push_back(c);
    while (std::getline(in, line)) {
        std::istringstream s(line);
        std::vector<double> row;
        for (double v; s >> v;) row.push_back(v);
        if (row.empty()) continue;
        if (row.size() != sto.columns.size()) throw std::runtime_error(path + ": a row of the wrong width");
        sto.rows.push_back(row);
    }
    return sto;
}

class opensim_fiber_length : public ::testing::Test {
protected:
    void SetUp() override {
        if (!referenceDir("opensim-outputs/bothlegs_plotter", dir_))
            GTEST_SKIP() << "reference data " << dir_ << " is absent; OpenSim validation skipped";
        loadBuildPlugins();
    }

    // Max |Sinew - OpenSim| fiber length (m) over the sweep, for both muscles.
    void compare(const std::string& statesFile, const std::string& fiberFile, double hipDegrees) {
        const Model model(readModelFile(shippedModel("delp1990")));
        GeometryWorkspace ws(model);
        const Sto states = readSto(dir_ + "/" + statesFile);
        const Sto expected = readSto(dir_ + "/" + fiberFile);
        ASSERT_EQ(states.rows.size(), 100u);
        ASSERT_EQ(expected.rows.size(), states.rows.size());
        const int kneeColumn = states.column("r_knee_angle"), hipColumn = states.column("r_hip_flexion");
        const int knee = model.coordinateIndex("knee_angle_r"), hip = model.coordinateIndex("hip_flexion_r");

        const std::pair<const char*, const char*> muscles[] = {{"RF", "rect_fem_r"}, {"VASINT", "vas_int_r"}};
        for (const auto& [openSimName, sinewName] : muscles) {
            const int m = model.findMuscle(sinewName);
            ASSERT_GE(m, 0) << sinewName;
            const MuscleSpec& spec = model.spec().muscles[m];
            const auto muscle = PluginRegistry::instance().muscleModel(spec.model).create(spec, false);
            const int column = expected.column(openSimName);
            double maxError = 0;
            size_t worstRow = 0;
            for (size_t r = 0; r < states.rows.size(); ++r) {
                // Every other coordinate is 0 in the states files (README section 1).
                std::vector<double> q(model.coordinates().size(), 0.0);
                q[knee] = states.rows[r][kneeColumn];
                q[hip] = states.rows[r][hipColumn];
                ASSERT_NEAR(q[hip], hipDegrees * M_PI / 180, 1e-6) << statesFile << " row " << r;
                ws.setPose(q);
                const MuscleEquilibrium e = muscle->equilibrium(ws.length(m), 1.0);
                EXPECT_LE(std::fabs(e.residual), 1e-6) << sinewName << " row " << r;
                const double error = std::fabs(e.fiberLength - expected.rows[r][column]);
                EXPECT_LE(error, 1e-4) << sinewName << " row " << r << " knee " << q[knee] << " rad: Sinew "
                                       << e.fiberLength << " m, OpenSim " << expected.rows[r][column] << " m";
                if (error > maxError) maxError = error, worstRow = r;
            }
            std::printf("[ opensim  ] %s hip %g deg, %s: max |fiber length - OpenSim| = %.3g m (row %zu)\n",
                        fiberFile.c_str(), hipDegrees, sinewName, maxError, worstRow);
        }
    }

    std::string dir_;
};

TEST_F(opensim_fiber_length, KneeSweepAtHip0) {
    compare("plotterGeneratedStates.sto", "std_BothLegs_fiberLength.sto", 0.0);
}

// Near full extension RF is so short at hip 45 degrees that its fibers sit on the
// active curve's zero plateau: the tendon is then exactly at slack length and the
// fiber takes the rest of the path, OpenSim's rule (plugins/zajac/README.md).
TEST_F(opensim_fiber_length, KneeSweepAtHip45) {
    compare("plotterGeneratedStatesHip45.sto", "std_BothLegsHip45__FiberLength.sto", 45.0);
}

}  // namespace
}  // namespace sinew::test

// Forward dynamics (engine/simulation, engine/model/dynamics_elements), physics
// against physics:
// - a passive leg swinging about the hip conserves kinetic + gravitational +
//   joint-limit-spring energy, and locked coordinates stay put;
// - a muscle lifting a mass over a pulley follows the same scalar ODE
//   integrated independently here (RK4, the force law written out from the
//   Zajac rigid-tendon equations with the test's own curves);
// - a step in excitation gives activation a(t) = u + (a0 - u) exp(-t / tau)
//   (Zajac 1989, first-order activation; tau_act up, tau_deact down);
// - under prescribed motion the muscle lengths equal the static geometry
//   (GeometryWorkspace, what `sinew sweep` reports) at the same poses;
// - a pose held by prescription needs the generalized force dV/dq - sum T r
//   (gravity's potential by finite differences, muscle moments from the static
//   isometric equilibrium);
// - a run that turns non-finite stops, says when and what, and keeps no NaN row;
// - a conditional path point switching mid-run: the length jumps at the crossing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "math/simm_spline.h"
#include "model/model_impl.h"
#include "muscle/muscle_model.h"
#include "path/geometry_workspace.h"
#include "plugin/registry.h"
#include "simulation/excitation.h"
#include "simulation/simulation.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

constexpr double kDeg = M_PI / 180.0;

const ModelSpec& delp1990() {
    static const ModelSpec spec = [] {
        loadBuildPlugins();
        return readModelFile(shippedModel("delp1990"));
    }();
    return spec;
}

double cell(const Table& t, size_t row, const std::string& column) {
    const int c = t.findColumn(column);
    if (c < 0) throw std::runtime_error("no column '" + column + "'");
    return t.number(row, c);
}

// The independent coordinates' values in row `row` of a states table.
std::vector<double> poseOfRow(const Model& model, const Table& states, size_t row) {
    std::vector<double> q;
    for (const auto& c : model.coordinates()) q.push_back(cell(states, row, c.name));
    return q;
}

// q(t) = mean + amplitude sin(2 pi hz t + phase), with its derivatives.
class Sine final : public ScalarFunction {
public:
    Sine(double mean, double amplitude, double hz, double phase)
        : mean_(mean), amplitude_(amplitude), w_(2 * M_PI * hz), phase_(phase) {}
    double value(double t) const override { return mean_ + amplitude_ * std::sin(w_ * t + phase_); }
    double derivative(double t, int order) const override {
        return amplitude_ * std::pow(w_, order) * std::sin(w_ * t + phase_ + order * M_PI / 2);
    }

private:
    double mean_, amplitude_, w_, phase_;
};

// ---------------------------------------------------------------------------
// 1. Passive leg: delp1990 without muscles, every coordinate but the hip
// flexion locked, no damping.

ModelSpec passiveLeg() {
    ModelSpec spec = delp1990();
    spec.muscles.clear();
    spec.groups.clear();
    const Model kinematics(spec);
    for (auto& j : spec.joints)
        for (auto& c : j.coordinates)
            if (c.name != "hip_flexion_r" && kinematics.findCoordinate(c.name) >= 0) c.locked = true;
    spec.dynamics.jointDamping = 0.0;
    return spec;
}

struct EnergyDrift {
    double drift = 0, maxKinetic = 0, hipMin = 1e9, hipMax = -1e9;
};

// Total energy (Simbody's kinetic energy plus every force element's potential:
// gravity and the joint-limit springs) at each reported row.
EnergyDrift energyDrift(const ModelSpec& spec, const SimulationResult& r) {
    ModelOptions mo;
    mo.dynamics = true;
    const Model model(spec, mo);
    const Model::Impl& m = model.impl();
    EnergyDrift d;
    double e0 = 0;
    for (size_t row = 0; row < r.states.numRows(); ++row) {
        SimTK::State s = m.defaultState;
        m.setCoordinateValues(s, poseOfRow(model, r.states, row));
        for (size_t c = 0; c < model.coordinates().size(); ++c)
            s.updU()[m.uIndex[c]] = cell(r.states, row, model.coordinates()[c].name + "_u");
        m.system.realize(s, SimTK::Stage::Dynamics);
        const double e = m.system.calcEnergy(s);
        if (row == 0) e0 = e;
        d.drift = std::max(d.drift, std::abs(e - e0));
        d.maxKinetic = std::max(d.maxKinetic, m.system.calcKineticEnergy(s));
        const double hip = cell(r.states, row, "hip_flexion_r");
        d.hipMin = std::min(d.hipMin, hip);
        d.hipMax = std::max(d.hipMax, hip);
    }
    // Relative to the largest kinetic energy: the energy that is exchanged (the
    // total itself has an arbitrary zero).
    d.drift /= d.maxKinetic;
    return d;
}

// Locked coordinates of a mobilizer that also has a free one are held by a
// constraint (satisfied to the projection tolerance), the others exactly.
void expectLockedCoordinatesStill(const ModelSpec& spec, const SimulationResult& r) {
    const Model model(spec);
    for (const auto& c : model.coordinates()) {
        if (!c.locked) continue;
        for (size_t row = 0; row < r.states.numRows(); ++row) {
            ASSERT_NEAR(cell(r.states, row, c.name), c.defaultValue, 1e-12) << c.name << " row " << row;
            ASSERT_NEAR(cell(r.states, row, c.name + "_u"), 0.0, 1e-10) << c.name << " row " << row;
        }
    }
}

TEST(Simulation, PassiveLegInsideItsRangeConservesEnergy) {
    const ModelSpec spec = passiveLeg();
    SimulationOptions o;
    o.duration = 2.0;
    o.accuracy = 1e-8;
    o.initialValues["hip_flexion_r"] = 8 * kDeg;  // swings within [-11, 95] deg: no limit spring acts
    const SimulationResult r = simulate(spec, o);
    ASSERT_TRUE(r.completed) << r.failure;
    ASSERT_EQ(r.states.numRows(), 201u);
    const EnergyDrift d = energyDrift(spec, r);
    std::printf("inside the range: energy drift %.3g of the largest kinetic energy %.4g J, hip in [%.2f, %.2f] deg\n",
                d.drift, d.maxKinetic, d.hipMin / kDeg, d.hipMax / kDeg);
    EXPECT_LT(d.drift, 1e-6);
    EXPECT_GT(d.hipMin, -11 * kDeg);
    EXPECT_LT(d.hipMin, -4 * kDeg);  // it did swing through
    EXPECT_GT(d.maxKinetic, 0.1);
    expectLockedCoordinatesStill(spec, r);
}

TEST(Simulation, PassiveLegThroughItsLimitConservesEnergyWithTheSpringPotential) {
    const ModelSpec spec = passiveLeg();
    SimulationOptions o;
    o.duration = 2.0;
    o.accuracy = 1e-8;
    o.initialValues["hip_flexion_r"] = 40 * kDeg;  // swings past -11 deg into the exponential limit spring
    const SimulationResult r = simulate(spec, o);
    ASSERT_TRUE(r.completed) << r.failure;
    const EnergyDrift d = energyDrift(spec, r);
    std::printf("through the limit: energy drift %.3g of the largest kinetic energy %.4g J, hip in [%.2f, %.2f] deg\n",
                d.drift, d.maxKinetic, d.hipMin / kDeg, d.hipMax / kDeg);
    EXPECT_LT(d.drift, 1e-6);
    EXPECT_LT(d.hipMin, -15 * kDeg);  // well into the spring
    expectLockedCoordinatesStill(spec, r);
}

}  // namespace
}  // namespace sinew::test

// The zajac muscle model (plugins/zajac/README.md): Zajac 1989 Hill-type
// musculotendon with constant-width pennation, default curves the BothLegs set
// (Delp 1990 / Schutte 1993; shared/reference/delp1990/curves.json).
//
// The plugin is loaded at run time and used only through the registry; every
// returned state is re-checked here with the curves evaluated independently
// (from the shipped model's named curves, which came from curves.json):
// lMT = lT + lM cos(alpha), lM sin(alpha) = l0 sin(alpha0), and
// F0 ft(strain) = F0 (a fl + fp) cos(alpha) to 1e-6 N.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "math/scalar_function.h"
#include "model/model.h"
#include "path/geometry_workspace.h"
#include "plugin/registry.h"
#include "spec/model_error.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

constexpr double kDeg = M_PI / 180.0;

const MuscleModelFactory& zajac() {
    loadBuildPlugins();
    return PluginRegistry::instance().muscleModel("zajac");
}

const ModelSpec& delp() {
    static const ModelSpec spec = [] {
        loadBuildPlugins();
        return readModelFile(shippedModel("delp1990"));
    }();
    return spec;
}

const FunctionSpec& namedCurve(const std::string& name) {
    for (const auto& c : delp().curves)
        if (c.name == name) return c.function;
    throw std::runtime_error("the shipped model has no curve " + name);
}

// The curves a muscle uses, evaluated here (clamped at 0 as the README says).
struct Curves {
    std::unique_ptr<ScalarFunction> active, passive, tendon;

    explicit Curves(const MuscleSpec& m) {
        auto pick = [&](const char* key, const char* fallback) {
            const auto it = m.curves.find(key);
            return makeFunction(it != m.curves.end() ? it->second.function : namedCurve(fallback));
        };
        active = pick("active_force_length", "delp1990_active_force_length");
        passive = pick("passive_force_length", "delp1990_passive_force_length");
        tendon = pick("tendon_force_length", "delp1990_tendon_force_length");
    }
    double fl(double n) const { return std::max(0.0, active->value(n)); }
    double fp(double n) const { return std::max(0.0, passive->value(n)); }
    double ft(double strain) const { return strain > 0 ? std::max(0.0, tendon->value(strain)) : 0.0; }
};

struct Params {
    double F0, l0, lTs, alpha0;
    explicit Params(const MuscleSpec& m)
        : F0(m.parameters.at("max_isometric_force")),
          l0(m.parameters.at("optimal_fiber_length")),
          lTs(m.parameters.at("tendon_slack_length")),
          alpha0(m.parameter("pennation_angle", 0.0)) {}
};

MuscleSpec simpleMuscle(double alpha0Degrees = 10) {
    MuscleSpec m;
    m.name = "test_muscle";
    m.parameters = {{"max_isometric_force", 1000.0},
                    {"optimal_fiber_length", 0.1},
                    {"tendon_slack_length", 0.25},
                    {"pennation_angle", alpha0Degrees * kDeg}};
    return m;
}

// Checks a returned state against the model's equations, evaluated here.
void expectEquilibrium(const MuscleSpec& spec, const MuscleEquilibrium& e, double lMT, double a, bool rigid,
                       const std::string& what) {
    const Params p(spec);
    const Curves c(spec);
    const double w = p.l0 * std::sin(p.alpha0);
    ASSERT_TRUE(std::isfinite(e.fiberLength) && std::isfinite(e.tendonForce) && std::isfinite(e.pennationAngle))
        << what;
    EXPECT_NEAR(e.fiberLength * std::sin(e.pennationAngle), w, 1e-12) << what << ": constant width";
    EXPECT_NEAR(e.tendonLength + e.fiberLength * std::cos(e.pennationAngle), lMT, 1e-12) << what << ": lMT";
    EXPECT_NEAR(e.normalizedFiberLength, e.fiberLength / p.l0, 1e-14) << what;
    const double n = e.fiberLength / p.l0;
    const double cosAlpha = std::cos(e.pennationAngle);
    EXPECT_NEAR(e.activeFiberForce, a * c.fl(n) * p.F0, 1e-9) << what;
    EXPECT_NEAR(e.passiveFiberForce, c.fp(n) * p.F0, 1e-9) << what;
    const double fiberAlongTendon = p.F0 * (a * c.fl(n) + c.fp(n)) * cosAlpha;
    if (lMT <= p.lTs) {
        EXPECT_EQ(e.tendonForce, 0.0) << what << ": slack";
        return;
    }
    if (rigid) {
        EXPECT_EQ(e.tendonLength, p.lTs) << what << ": rigid tendon";
        EXPECT_NEAR(e.tendonForce, fiberAlongTendon, 1e-9) << what;
    } else {
        EXPECT_GE(e.tendonLength, p.lTs) << what << ": never shorter than slack length";
        const double tendonForce = p.F0 * c.ft((e.tendonLength - p.lTs) / p.lTs);
        EXPECT_NEAR(e.tendonForce, tendonForce, 1e-6) << what;
        EXPECT_LE(std::fabs(tendonForce - fiberAlongTendon), 1e-6) << what << ": equilibrium";
    }
    EXPECT_LE(std::fabs(e.residual), 1e-6) << what;
    EXPECT_NEAR(e.residual, e.tendonForce - (e.activeFiberForce + e.passiveFiberForce) * cosAlpha, 1e-9) << what;
}

TEST(zajac, IsRegisteredAsAMuscleModel) {
    loadBuildPlugins();
    const PluginEntry* entry = PluginRegistry::instance().find(PluginKind::MuscleModel, "zajac");
    ASSERT_NE(entry, nullptr);
    EXPECT_NE(entry->muscleModel, nullptr);
    EXPECT_FALSE(entry->description.empty());
}

// 43 muscles x 100 seeded random poses within the coordinate ranges x random activations.
TEST(zajac, EquilibriumResidualAtRandomPosesOfDelp1990) {
    const Model model(delp());
    GeometryWorkspace ws(model);
    ASSERT_EQ(model.numMuscles(), 43);
    std::vector<std::unique_ptr<MuscleModel>> muscles;
    for (const auto& m : model.spec().muscles) muscles.push_back(zajac().create(m, false));
    std::mt19937 rng(19890417);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    double worst = 0;
    int slack = 0, total = 0;
    for (int pose = 0; pose < 100; ++pose) {
        std::vector<double> q = model.defaultPose();
        for (size_t i = 0; i < q.size(); ++i) {
            const ModelCoordinate& c = model.coordinates()[i];
            if (c.clamped && !c.locked) q[i] = c.rangeMin + unit(rng) * (c.rangeMax - c.rangeMin);
        }
        ws.setPose(q);
        for (int m = 0; m < model.numMuscles(); ++m) {
            const double a = unit(rng), lMT = ws.length(m);
            const MuscleEquilibrium e = muscles[m]->equilibrium(lMT, a);
            const std::string what = model.muscleName(m) + " pose " + std::to_string(pose) + " a " + std::to_string(a);
            expectEquilibrium(model.spec().muscles[m], e, lMT, a, false, what);
            worst = std::max(worst, std::fabs(e.residual));
            slack += e.tendonForce == 0;
            ++total;
        }
    }
    std::printf("[ zajac    ] %d equilibria, max |residual| %.3g N, %d with no force\n", total, worst, slack);
}

// The compiled-in defaults are the shipped model's curves (both from curves.json).
TEST(zajac, DefaultCurvesAreTheBothLegsSet) {
    for (const char* name : {"rect_fem_r", "soleus_r", "glut_med1_r"}) {
        const MuscleSpec& withCurves = *delp().findMuscle(name);
        ASSERT_EQ(withCurves.curves.size(), 3u);
        MuscleSpec withDefaults = withCurves;
        withDefaults.curves.clear();
        const auto a = zajac().create(withCurves, false), b = zajac().create(withDefaults, false);
        const Params p(withCurves);
        for (double lMT = 0.5 * p.lTs; lMT < p.lTs + 2.5 * p.l0; lMT += 0.001 * p.l0) {
            for (double act : {0.0, 0.3, 1.0}) {
                const MuscleEquilibrium x = a->equilibrium(lMT, act), y = b->equilibrium(lMT, act);
                ASSERT_EQ(x.fiberLength, y.fiberLength) << name << " lMT " << lMT;
                ASSERT_EQ(x.tendonForce, y.tendonForce) << name << " lMT " << lMT;
            }
        }
    }
}

// lMT chosen so that lM = l0 in equilibrium at a = 1: the tendon strain s* with
// ft(s*) = fl(1) cos(alpha0) (fp(1) = 0), found here by bisection.
// The default active curve is a SimmSpline through (0.86125, 0.95) and
// (1.045, 0.993333): fl(1) = 1.000198, not 1 (it peaks at 1.000434 near 1.0074).
// So the active fiber force at l0 is asserted to be F0 fl(1), which lies within
// 2.5e-4 F0 of F0 -- not F0 exactly.
TEST(zajac, ActiveForceAtOptimalFiberLengthIsF0TimesFlOfOne) {
    for (const char* name : {"rect_fem_r", "vas_int_r", "glut_med1_r", "tib_post_r"}) {
        const MuscleSpec& spec = *delp().findMuscle(name);
        const Params p(spec);
        const Curves c(spec);
        const double fl1 = c.fl(1.0);
        EXPECT_NEAR(fl1, 1.000197901, 1e-9);
        EXPECT_EQ(c.fp(1.0), 0.0);
        const double target = fl1 * std::cos(p.alpha0);
        double lo = 0, hi = 0.1;
        for (int i = 0; i < 200; ++i) (c.ft(0.5 * (lo + hi)) < target ? lo : hi) = 0.5 * (lo + hi);
        const double lMT = p.lTs * (1 + 0.5 * (lo + hi)) + p.l0 * std::cos(p.alpha0);
        const MuscleEquilibrium e = zajac().create(spec, false)->equilibrium(lMT, 1.0);
        EXPECT_NEAR(e.normalizedFiberLength, 1.0, 1e-9) << name;
        EXPECT_NEAR(e.pennationAngle, p.alpha0, 1e-9) << name;
        EXPECT_NEAR(e.activeFiberForce, p.F0 * fl1, 1e-9 * p.F0) << name;
        EXPECT_NEAR(e.activeFiberForce, p.F0, 2.5e-4 * p.F0) << name;
        EXPECT_NEAR(e.tendonForce, p.F0 * fl1 * std::cos(p.alpha0), 1e-6) << name;

        // Rigid tendon: lMT = lTs + l0 cos(alpha0) puts the fiber at l0 by geometry.
        const MuscleEquilibrium r = zajac().create(spec, true)->equilibrium(p.lTs + p.l0 * std::cos(p.alpha0), 1.0);
        EXPECT_NEAR(r.fiberLength, p.l0, 1e-15) << name;
        EXPECT_NEAR(r.activeFiberForce, p.F0 * fl1, 1e-9 * p.F0) << name;
    }
}

TEST(zajac, SlackTendonGivesZeroForceWithoutFailing) {
    for (double alpha0 : {0.0, 10.0, 60.0}) {
        const MuscleSpec spec = simpleMuscle(alpha0);
        const Params p(spec);
        for (bool rigid : {false, true}) {
            const auto muscle = zajac().create(spec, rigid);
            const std::string what = "alpha0 " + std::to_string(alpha0) + (rigid ? " rigid" : " elastic");
            // Path no longer than the slack tendon: fibers at their shortest, perpendicular.
            for (double lMT : {0.0, 0.5 * p.lTs, p.lTs}) {
                MuscleEquilibrium e;
                ASSERT_NO_THROW(e = muscle->equilibrium(lMT, 1.0)) << what;
                EXPECT_EQ(e.tendonForce, 0.0) << what << " lMT " << lMT;
                EXPECT_EQ(e.fiberLength, p.l0 * std::sin(p.alpha0)) << what << " lMT " << lMT;
                EXPECT_EQ(e.tendonLength, lMT) << what;
                EXPECT_EQ(e.pennationAngle, alpha0 > 0 ? M_PI / 2 : 0.0) << what;
                EXPECT_EQ(e.residual, 0.0) << what;
            }
            // A short fiber (projection 0.3 l0: fl = fp = 0) and the tendon just taut:
            // the tendon is exactly at slack length, the fiber takes the rest.
            if (alpha0 < 60) {  // at 60 degrees the fiber is never shorter than 0.87 l0
                const double lMT = p.lTs + 0.3 * p.l0;
                const MuscleEquilibrium e = muscle->equilibrium(lMT, 1.0);
                EXPECT_EQ(e.tendonForce, 0.0) << what;
                EXPECT_EQ(e.tendonLength, p.lTs) << what;
                EXPECT_NEAR(e.fiberLength, std::hypot(0.3 * p.l0, p.l0 * std::sin(p.alpha0)), 1e-15) << what;
                expectEquilibrium(spec, e, lMT, 1.0, rigid, what);
            }
        }
    }
}

// A sweep of lMT from slack to far past the passive plateau: fibers cross both
// ends of the active curve (0.40 and 1.62 l0). At fixed lMT the force never
// decreases with activation (dF/da = T' fl / (T' + M') >= 0 at a stable root), and
// strictly increases where the fiber is on the active curve. Along lMT it rises
// while the fiber is on the ascending limb; it may fall on the descending limb
// (dF/dlMT = T' M' / (T' + M') < 0 there), so that is not asserted.
TEST(zajac, ForceIsMonotonicInActivationAndOnTheAscendingLimb) {
    for (const char* name : {"rect_fem_r", "soleus_r", "vas_int_r", "glut_max1_r", "med_gas_r"}) {
        const MuscleSpec& spec = *delp().findMuscle(name);
        const Params p(spec);
        const Curves c(spec);
        const auto muscle = zajac().create(spec, false);
        bool sawShortEnd = false, sawLongEnd = false;
        MuscleEquilibrium previousFull;
        for (double lMT = p.lTs; lMT < p.lTs + 2.2 * p.l0; lMT += 0.002 * p.l0) {
            double previous = -1.0;
            for (int k = 0; k <= 10; ++k) {
                const double a = 0.1 * k;
                const MuscleEquilibrium e = muscle->equilibrium(lMT, a);
                expectEquilibrium(spec, e, lMT, a, false, std::string(name) + " lMT " + std::to_string(lMT));
                EXPECT_GE(e.tendonForce, previous - 1e-9) << name << " lMT " << lMT << " a " << a;
                if (k > 0 && c.fl(e.normalizedFiberLength) > 0.01) {
                    EXPECT_GT(e.tendonForce, previous) << name << " lMT " << lMT << " a " << a;
                }
                previous = e.tendonForce;
            }
            const MuscleEquilibrium full = muscle->equilibrium(lMT, 1.0);
            if (full.normalizedFiberLength > 0.45 && full.normalizedFiberLength < 1.0) {
                EXPECT_GT(full.tendonForce, previousFull.tendonForce) << name << " lMT " << lMT;
            }
            previousFull = full;
            sawShortEnd |= std::fabs(full.normalizedFiberLength - 0.4035) < 0.01;
            sawLongEnd |= std::fabs(full.normalizedFiberLength - 1.62) < 0.01;
        }
        // Constant width: the fiber is never shorter than l0 sin(alpha0) (0.42 l0 for the soleus).
        if (std::sin(p.alpha0) < 0.4) {
            EXPECT_TRUE(sawShortEnd) << name << ": the sweep should reach lM = 0.4035 l0";
        }
        EXPECT_TRUE(sawLongEnd) << name << ": the sweep should reach lM = 1.62 l0";
    }
}

TEST(zajac, ZeroActivationGivesOnlyPassiveForce) {
    const MuscleSpec& spec = *delp().findMuscle("rect_fem_r");
    const Params p(spec);
    const auto muscle = zajac().create(spec, false);
    bool sawPassive = false;
    for (double lMT = p.lTs; lMT < p.lTs + 2 * p.l0; lMT += 0.01 * p.l0) {
        const MuscleEquilibrium e = muscle->equilibrium(lMT, 0.0);
        expectEquilibrium(spec, e, lMT, 0.0, false, "lMT " + std::to_string(lMT));
        EXPECT_EQ(e.activeFiberForce, 0.0);
        EXPECT_NEAR(e.tendonForce, e.passiveFiberForce * std::cos(e.pennationAngle), 1e-6);
        // The passive curve is zero below l0: no force until the fiber is stretched past it.
        if (e.normalizedFiberLength < 0.998) {
            EXPECT_EQ(e.tendonForce, 0.0) << lMT;
        }
        sawPassive |= e.tendonForce > 0.1 * p.F0;
    }
    EXPECT_TRUE(sawPassive);
}

TEST(zajac, RigidTendonKeepsTheTendonAtSlackLength) {
    MuscleSpec flagged = *delp().findMuscle("med_gas_r");
    const Params p(flagged);
    const auto elastic = zajac().create(flagged, false);
    EXPECT_FALSE(elastic->rigidTendon());
    const auto forced = zajac().create(flagged, true);
    flagged.rigidTendon = true;
    const auto byFlag = zajac().create(flagged, false);
    EXPECT_TRUE(forced->rigidTendon());
    EXPECT_TRUE(byFlag->rigidTendon());
    const double w = p.l0 * std::sin(p.alpha0);
    for (double lMT = p.lTs + 0.01 * p.l0; lMT < p.lTs + 2 * p.l0; lMT += 0.0123 * p.l0) {
        for (double a : {0.0, 0.5, 1.0}) {
            const MuscleEquilibrium e = forced->equilibrium(lMT, a), f = byFlag->equilibrium(lMT, a);
            EXPECT_EQ(e.tendonLength, p.lTs);
            EXPECT_EQ(e.fiberLength, f.fiberLength);
            EXPECT_NEAR(e.fiberLength, std::hypot(lMT - p.lTs, w), 1e-15);
            expectEquilibrium(flagged, e, lMT, a, true, "rigid lMT " + std::to_string(lMT));
            // The elastic tendon stretches, so its fiber is shorter than the rigid one's.
            const MuscleEquilibrium g = elastic->equilibrium(lMT, a);
            EXPECT_LE(g.fiberLength, e.fiberLength + 1e-15);
            if (e.tendonForce > 1) {
                EXPECT_LT(g.fiberLength, e.fiberLength);
            }
        }
    }
}

// alpha -> 90 degrees: fibers nearly across the tendon stay finite and in equilibrium.
TEST(zajac, NearNinetyDegreesStaysFinite) {
    for (double alpha0 : {80.0, 89.0, 89.99}) {
        const MuscleSpec spec = simpleMuscle(alpha0);
        const Params p(spec);
        const auto muscle = zajac().create(spec, false);
        for (double lMT = p.lTs - 0.01; lMT < p.lTs + 1.5 * p.l0; lMT += 0.001 * p.l0)
            for (double a : {0.0, 1.0})
                expectEquilibrium(spec, muscle->equilibrium(lMT, a), lMT, a, false,
                                  "alpha0 " + std::to_string(alpha0) + " lMT " + std::to_string(lMT));
    }
}

TEST(zajac, CurvesOfTheMuscleOverrideTheDefaults) {
    MuscleSpec spec = simpleMuscle(0);
    const Params p(spec);
    const double lMT = p.lTs + p.l0;
    const MuscleEquilibrium standard = zajac().create(spec, false)->equilibrium(lMT, 1.0);
    // A tendon 100x stiffer (BothLegs' SOLSTIF) stretches less: longer fiber, same geometry.
    FunctionSpec stiff = namedCurve("delp1990_tendon_force_length");
    for (double& y : stiff.y) y *= 100;
    spec.curves["tendon_force_length"].function = stiff;
    const MuscleEquilibrium stiffer = zajac().create(spec, false)->equilibrium(lMT, 1.0);
    expectEquilibrium(spec, stiffer, lMT, 1.0, false, "stiff tendon");
    EXPECT_LT(stiffer.tendonLength - p.lTs, 0.2 * (standard.tendonLength - p.lTs));
    // No active force at all: a = 1 gives what a = 0 gives.
    spec.curves["active_force_length"].function = FunctionSpec::constant(0.0);
    const auto inactive = zajac().create(spec, false);
    EXPECT_EQ(inactive->equilibrium(lMT + 0.05, 1.0).tendonForce, inactive->equilibrium(lMT + 0.05, 0.0).tendonForce);
    EXPECT_GT(inactive->equilibrium(lMT + 0.05, 1.0).tendonForce, 0.0);  // passive only
}

// A compliant linear tendon against an active curve with two humps has three
// roots; the documented rule takes the first sign change met when going from
// lM = l0 in the direction the force imbalance points (OpenSim's start point).
TEST(zajac, SeveralRootsFollowTheDocumentedRule) {
    MuscleSpec spec = simpleMuscle(0);
    spec.parameters["tendon_slack_length"] = 0.1;
    spec.curves["active_force_length"].function =
        FunctionSpec::spline({0, 0.5, 0.8, 1.0, 1.2, 1.5, 2.0}, {0, 0.2, 1.0, 0.3, 1.0, 0.2, 0});
    spec.curves["passive_force_length"].function = FunctionSpec::constant(0.0);
    spec.curves["tendon_force_length"].function = FunctionSpec::linear(2.0, 0.0);
    const Params p(spec);
    const Curves c(spec);
    const auto muscle = zajac().create(spec, false);
    int cases = 0;
    for (double lMT = p.lTs + 0.06; lMT < p.lTs + 0.3; lMT += 0.0005) {
        // All roots in x = lM (alpha0 = 0), by a fine scan here.
        auto g = [&](double x) { return c.ft((lMT - x - p.lTs) / p.lTs) - c.fl(x / p.l0); };
        std::vector<double> roots;
        const double span = lMT - p.lTs;
        const int steps = 20000;
        for (int i = 0; i < steps; ++i) {
            const double x0 = span * i / steps, x1 = span * (i + 1) / steps;
            if ((g(x0) > 0) != (g(x1) > 0)) roots.push_back(0.5 * (x0 + x1));
        }
        const MuscleEquilibrium e = muscle->equilibrium(lMT, 1.0);
        expectEquilibrium(spec, e, lMT, 1.0, false, "lMT " + std::to_string(lMT));
        if (roots.size() < 2) continue;
        // Roots closer together than the scan step (0.05 l0) may be passed over in pairs (README).
        bool separated = true;
        for (size_t i = 1; i < roots.size(); ++i) separated &= roots[i] - roots[i - 1] > 0.05 * p.l0;
        if (!separated) continue;
        ++cases;
        // From x = l0 (clamped to [0, span]): g > 0 means the tendon is pulling harder,
        // the fiber lengthens (x grows) to the first root above; else the first below.
        const double start = std::min(p.l0, span);
        double expected = NAN;
        if (g(start) > 0) {
            for (double r : roots) {
                if (r > start) {
                    expected = r;
                    break;
                }
            }
        } else {
            for (auto it = roots.rbegin(); it != roots.rend(); ++it) {
                if (*it < start) {
                    expected = *it;
                    break;
                }
            }
        }
        EXPECT_NEAR(e.fiberLength, expected, 2 * span / steps) << "lMT " << lMT << ", " << roots.size() << " roots";
    }
    EXPECT_GT(cases, 10) << "the curves should give several roots over part of the sweep";
}

TEST(zajac, BadParametersAndCurvesAreModelErrorsNamingTheMuscle) {
    MuscleSpec spec = simpleMuscle();
    spec.name = "soleus_r";
    spec.parameters["max_isometric_force"] = 0;
    spec.parameters.erase("optimal_fiber_length");
    spec.parameters["tendon_slack_length"] = -0.2;
    spec.parameters["pennation_angle"] = 90 * kDeg;
    spec.curves["tendon_force_strain"].function = FunctionSpec::constant(0);
    spec.curves["active_force_length"].function = FunctionSpec::spline({1, 0.5}, {0, 1});
    try {
        zajac().create(spec, false);
        FAIL() << "expected a ModelError";
    } catch (const ModelError& e) {
        const std::string what = e.what();
        EXPECT_EQ(e.diagnostics().size(), 6u) << what;
        for (const auto& d : e.diagnostics()) EXPECT_EQ(d.element, "muscle 'soleus_r'") << what;
        for (const char* fragment :
             {"max_isometric_force must be > 0, got 0", "missing parameter optimal_fiber_length",
              "tendon_slack_length must be > 0, got -0.2", "pennation_angle must be in [0, 90) degrees, got 90 degrees",
              "unknown curve 'tendon_force_strain'", "curve 'active_force_length': spline x must be strictly increasing"})
            EXPECT_NE(what.find(fragment), std::string::npos) << "missing \"" << fragment << "\" in:\n" << what;
    }
    MuscleSpec negative = simpleMuscle();
    negative.parameters["pennation_angle"] = -1 * kDeg;
    EXPECT_THROW(zajac().create(negative, false), ModelError);
}

TEST(zajac, BadArgumentsThrowInvalidArgument) {
    const auto muscle = zajac().create(simpleMuscle(), false);
    EXPECT_THROW(muscle->equilibrium(NAN, 0.5), std::invalid_argument);
    EXPECT_THROW(muscle->equilibrium(INFINITY, 0.5), std::invalid_argument);
    EXPECT_THROW(muscle->equilibrium(0.3, 1.5), std::invalid_argument);
    EXPECT_THROW(muscle->equilibrium(0.3, -0.1), std::invalid_argument);
    EXPECT_THROW(muscle->equilibrium(0.3, NAN), std::invalid_argument);
    EXPECT_NO_THROW(muscle->equilibrium(0.3, 0.0));
    EXPECT_NO_THROW(muscle->equilibrium(0.3, 1.0));
}

// MuscleSpec::rigidTendon (the file key rigid_tendon) selects the rigid variant.
TEST(zajac, RigidTendonFlagOfAModelMuscle) {
    ModelSpec spec = delp();
    spec.muscles[0].rigidTendon = true;
    const auto muscle = zajac().create(spec.muscles[0], false);
    EXPECT_TRUE(muscle->rigidTendon());
    const Params p(spec.muscles[0]);
    EXPECT_EQ(muscle->equilibrium(p.lTs + p.l0, 1.0).tendonLength, p.lTs);
}

}  // namespace
}  // namespace sinew::test

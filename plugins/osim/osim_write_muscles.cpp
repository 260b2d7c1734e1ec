// The ForceSet of a written .osim: each muscle as the OpenSim class its
// muscle model reproduces (thelen2003: Thelen2003Muscle, millard2012:
// Millard2012EquilibriumMuscle), with its path, wraps and parameters; the
// zajac (Delp 1990) muscles as Millard2012EquilibriumMuscle with curve
// parameters fitted to their curves (docs/osim.md, "Writing .osim").
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <mutex>
#include <set>

#include "muscle/muscle_model.h"
#include "osim_writer.h"
#include "plugin/registry.h"

namespace sinew::osim {
namespace {

// OpenSim's Muscle properties, which every class has (as the importer reads them).
const std::pair<const char*, const char*> kMuscleProperties[] = {
    {"max_isometric_force", "max_isometric_force"},
    {"optimal_fiber_length", "optimal_fiber_length"},
    {"tendon_slack_length", "tendon_slack_length"},
    {"pennation_angle", "pennation_angle_at_optimal"},
    {"max_contraction_velocity", "max_contraction_velocity"},
};

const char* const kMillard = "Millard2012EquilibriumMuscle";

// ---- wrap objects ----

std::string quadrantText(const std::string& q) {
    // OpenSim's own files write "x" for the positive half-space (WrapObject.cpp reads both).
    return q.size() == 2 && q[0] == '+' ? q.substr(1) : q;
}

// ---- Delp 1990 curves as Millard 2012 curve parameters ----

// Nelder and Mead (1965), with the standard coefficients: the curve fits
// below have a handful of parameters and no derivatives.
std::vector<double> nelderMead(const std::function<double(const std::vector<double>&)>& f, std::vector<double> x0,
                               const std::vector<double>& step, int iterations) {
    const size_t n = x0.size();
    std::vector<std::vector<double>> p(n + 1, x0);
    for (size_t i = 0; i < n; ++i) p[i + 1][i] += step[i];
    std::vector<double> v(n + 1);
    for (size_t i = 0; i <= n; ++i) v[i] = f(p[i]);
    for (int it = 0; it < iterations; ++it) {
        std::vector<size_t> order(n + 1);
        for (size_t i = 0; i <= n; ++i) order[i] = i;
        std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
        const size_t best = order[0], worst = order[n], second = order[n - 1];
        std::vector<double> c(n, 0.0);
        for (size_t i = 0; i <= n; ++i)
            if (i != worst)
                for (size_t k = 0; k < n; ++k) c[k] += p[i][k] / n;
        auto along = [&](double t) {
            std::vector<double> q(n);
            for (size_t k = 0; k < n; ++k) q[k] = c[k] + t * (p[worst][k] - c[k]);
            return q;
        };
        const std::vector<double> r = along(-1.0);
        const double fr = f(r);
        if (fr < v[best]) {
            const std::vector<double> e = along(-2.0);
            const double fe = f(e);
            if (fe < fr) p[worst] = e, v[worst] = fe;
            else p[worst] = r, v[worst] = fr;
        } else if (fr < v[second]) {
            p[worst] = r, v[worst] = fr;
        } else {
            const std::vector<double> k = along(fr < v[worst] ? -0.5 : 0.5);
            const double fk = f(k);
            if (fk < std::min(fr, v[worst])) {
                p[worst] = k, v[worst] = fk;
            } else {
                for (size_t i = 0; i <= n; ++i)
                    if (i != best) {
                        for (size_t m = 0; m < n; ++m) p[i][m] = p[best][m] + 0.5 * (p[i][m] - p[best][m]);
                        v[i] = f(p[i]);
                    }
            }
        }
    }
    return p[std::min_element(v.begin(), v.end()) - v.begin()];
}

// A muscle of `model` with unit F0, l0 and lTs, no pennation: its rigid-tendon
// forces at fiber length x are fl(x) + fp(x) (a = 1) and fp(x) (a = 0), and its
// compliant tendon's force-strain curve shows in the equilibria.
struct UnitMuscle {
    std::unique_ptr<MuscleModel> rigid, compliant;
    UnitMuscle(const MuscleModelFactory& factory, MuscleSpec m) {
        m.parameters["max_isometric_force"] = 1.0;
        m.parameters["optimal_fiber_length"] = 1.0;
        m.parameters["tendon_slack_length"] = 1.0;
        m.parameters["pennation_angle"] = 0.0;
        m.path.clear();
        rigid = factory.create(m, true);
        compliant = factory.create(m, false);
    }
    double passive(double x) const { return rigid->equilibrium(1.0 + x, 0.0).tendonForce; }
    double active(double x) const { return rigid->equilibrium(1.0 + x, 1.0).tendonForce - passive(x); }
    // The tendon strain at which the tendon carries F0, with the fiber at its
    // optimal length (fl = 1 there, fp ~ 0): bisection on the path length.
    double tendonStrainAtOneNormForce() const {
        double lo = 1.5, hi = 2.5;
        for (int i = 0; i < 80; ++i) {
            const double mid = 0.5 * (lo + hi);
            (compliant->equilibrium(mid, 1.0).tendonForce < 1.0 ? lo : hi) = mid;
        }
        const MuscleEquilibrium e = compliant->equilibrium(0.5 * (lo + hi), 1.0);
        return e.tendonLength - 1.0;
    }
};

struct MillardCurves {
    std::map<std::string, double> parameters;  // MuscleSpec keys of the millard2012 model
};

const char* const kActiveKeys[] = {"active_min_norm_fiber_length", "active_transition_norm_fiber_length",
                                   "active_max_norm_fiber_length", "active_shallow_ascending_slope",
                                   "active_minimum_value"};
const char* const kPassiveKeys[] = {"passive_strain_at_zero_force", "passive_strain_at_one_norm_force",
                                    "passive_stiffness_at_low_force", "passive_stiffness_at_one_norm_force",
                                    "passive_curviness"};

// Least squares over fiber lengths 0.3..1.9 l0 (active) and 0.5..1.6 l0
// (passive: the Delp curve ends at 1.6, flat beyond), curve by curve and then
// together on fl + fp and fp, within the bounds OpenSim's curve factory checks
// (SmoothSegmentedFunctionFactory.cpp: createFiberActiveForceLengthCurve,
// createFiberForceLengthCurve), so that OpenSim accepts the file.
MillardCurves fitMillard(const MuscleModelFactory& zajac, const MuscleModelFactory& millard, const MuscleSpec& m) {
    const UnitMuscle target(zajac, m);
    std::vector<double> xa, fa, xp, fp;
    for (double x = 0.3; x <= 1.9 + 1e-9; x += 0.02) xa.push_back(x), fa.push_back(target.active(x));
    for (double x = 0.5; x <= 1.6 + 1e-9; x += 0.02) xp.push_back(x), fp.push_back(target.passive(x));
    const double e0 = target.tendonStrainAtOneNormForce();

    MillardCurves out;
    out.parameters["tendon_strain_at_one_norm_force"] = e0;
    MuscleSpec candidate;
    candidate.name = m.name;
    candidate.model = "millard2012";
    candidate.parameters["tendon_strain_at_one_norm_force"] = e0;
    const double kBad = 1e9;
    auto curvesFor = [&](const std::vector<double>& a, const std::vector<double>& p) -> std::unique_ptr<UnitMuscle> {
        for (int k = 0; k < 5; ++k) candidate.parameters[kActiveKeys[k]] = a[k];
        for (int k = 0; k < 5; ++k) candidate.parameters[kPassiveKeys[k]] = p[k];
        try {
            return std::make_unique<UnitMuscle>(millard, candidate);
        } catch (const std::exception&) {
            return nullptr;
        }
    };
    auto activeValid = [](const std::vector<double>& a) {
        return a[0] >= 0 && a[1] > a[0] + 0.01 && a[1] < 0.99 && a[2] > 1.01 && a[4] >= 0 && a[4] < 0.5 &&
               a[3] >= 0 && a[3] < (1 - a[4]) / (1 - a[1]);
    };
    auto passiveValid = [](const std::vector<double>& p) {
        const double span = p[1] - p[0];
        // Sinew's millard2012 model also wants strain_at_zero_force >= 0.
        return p[0] >= 0 && span > 0.01 && p[3] > 1.0 / span && p[2] > 0 && p[2] < 1.0 / span && p[4] >= 0 && p[4] <= 1;
    };
    std::vector<double> active = {0.4441, 0.73, 1.8123, 0.8616, 0.0};
    std::vector<double> passive = {0.01, 0.6, 0.2, 2.0 / 0.6, 0.75};
    // One curve's parameters by least squares against its samples, the other curve's held.
    using Params = std::vector<double>;
    auto fit = [&](const Params& start, const Params& step, const std::function<bool(const Params&)>& valid,
                   const std::function<std::unique_ptr<UnitMuscle>(const Params&)>& make,
                   double (UnitMuscle::*curve)(double) const, const std::vector<double>& x,
                   const std::vector<double>& target) {
        return nelderMead(
            [&](const Params& q) {
                if (!valid(q)) return kBad;
                const auto c = make(q);
                if (!c) return kBad;
                double s = 0;
                for (size_t i = 0; i < x.size(); ++i) s += std::pow(((*c).*curve)(x[i]) - target[i], 2);
                return s;
            },
            start, step, 400);
    };
    // Active first (the passive part cancels: both are taken from the same muscle), then passive.
    active = fit(active, {0.05, 0.05, 0.1, 0.2, 0.02}, activeValid, [&](const Params& a) { return curvesFor(a, passive); },
                 &UnitMuscle::active, xa, fa);
    passive = fit(passive, {0.05, 0.1, 0.1, 0.5, 0.1}, passiveValid,
                  [&](const Params& p) { return curvesFor(active, p); }, &UnitMuscle::passive, xp, fp);
    // Then both together on what the muscle's force is made of: fl + fp at full
    // activation and fp alone, so that an error of one curve may offset the other's.
    {
        Params both(active);
        both.insert(both.end(), passive.begin(), passive.end());
        both = nelderMead(
            [&](const Params& q) {
                const Params a(q.begin(), q.begin() + 5), p(q.begin() + 5, q.end());
                if (!activeValid(a) || !passiveValid(p)) return kBad;
                const auto c = curvesFor(a, p);
                if (!c) return kBad;
                double s = 0;
                for (size_t i = 0; i < xa.size(); ++i) {
                    const double fpz = xa[i] >= 0.5 ? target.passive(xa[i]) : 0.0;
                    const double fpm = c->passive(xa[i]);
                    if (xa[i] <= 1.6 + 1e-9) s += std::pow(c->active(xa[i]) + fpm - fa[i] - fpz, 2) + std::pow(fpm - fpz, 2);
                    else s += std::pow(c->active(xa[i]) - fa[i], 2);
                }
                return s;
            },
            both, {0.02, 0.02, 0.05, 0.1, 0.01, 0.02, 0.05, 0.05, 0.2, 0.05}, 800);
        active.assign(both.begin(), both.begin() + 5);
        passive.assign(both.begin() + 5, both.end());
    }
    for (int k = 0; k < 5; ++k) out.parameters[kActiveKeys[k]] = active[k];
    for (int k = 0; k < 5; ++k) out.parameters[kPassiveKeys[k]] = passive[k];
    return out;
}

// The curves a zajac muscle has, as text: muscles with the same curves share one fit.
std::string curveKey(const MuscleSpec& m) {
    std::string key;
    for (const auto& [name, curve] : m.curves) {
        key += name + ":" + functionKindName(curve.function.kind) + ":" + numbers(curve.function.x) + "|" +
               numbers(curve.function.y) + "|" + numbers(curve.function.coefficients) + ";";
    }
    return key;
}

// ---- muscles ----

class MuscleWriter {
public:
    MuscleWriter(XmlOut& x, WriteContext& ctx) : x_(x), ctx_(ctx) {}

    void write(const MuscleSpec& m) {
        const std::string element = "muscle '" + m.name + "'";
        ctx_.checkName(m.name, m.where, element);
        const PluginRegistry& registry = PluginRegistry::instance();
        const PluginEntry* entry = registry.find(PluginKind::MuscleModel, m.model);
        if (!entry || !entry->muscleModel) {
            ctx_.error(m.where, element, "muscle model '" + m.model + "' is not loaded");
            return;
        }
        // The class written, and the parameters it holds (the importer's own table, inverted).
        std::string type;
        std::map<std::string, double> parameters = m.parameters;
        if (m.model == "zajac") {
            type = kMillard;
            const PluginEntry* millard = registry.find(PluginKind::MuscleModel, "millard2012");
            if (!millard || !millard->muscleModel) {
                ctx_.error(m.where, element, "writing a zajac muscle needs the millard2012 muscle-model plugin");
                return;
            }
            for (const auto& [k, v] : millardFit(*entry->muscleModel, *millard->muscleModel, m).parameters)
                parameters[k] = v;
            entry = millard;
        } else if (!m.curves.empty()) {
            ctx_.error(m.where, element, "curves of a " + m.model + " muscle have no OpenSim property");
            return;
        }
        const std::vector<OpenSimMuscleClass> classes = entry->muscleModel->openSimClasses();
        const OpenSimMuscleClass* cls = nullptr;
        for (const auto& c : classes)
            if (type.empty() || c.type == type) {
                cls = &c;
                break;
            }
        if (!cls) {
            ctx_.error(m.where, element, "muscle model '" + m.model + "' reproduces no OpenSim muscle class");
            return;
        }
        if (m.rigidTendon && cls->rigidTendonFlag.empty() && !cls->rigidTendon) {
            // ActivationFiberLengthMuscle.cpp throws "ignore_tendon_compliance flag is not currently implemented".
            ctx_.error(m.where, element, cls->type + " has no rigid-tendon variant (OpenSim refuses "
                                                     "ignore_tendon_compliance for it); use the millard2012 model");
            return;
        }
        // Where each parameter goes: the Muscle's own properties, then the class's.
        std::map<std::string, std::pair<std::string, std::string>> where;  // key -> (holder, property)
        for (const auto& [key, property] : kMuscleProperties) where[key] = {"", property};
        for (const auto& p : cls->parameters) where[p.key] = {p.holder, p.property};
        std::map<std::string, std::vector<std::pair<std::string, double>>> held;  // holder -> properties
        for (const auto& [key, value] : parameters) {
            const auto w = where.find(key);
            if (w == where.end()) {
                ctx_.error(m.where, element, "parameter " + key + " has no " + cls->type + " property");
                continue;
            }
            held[w->second.first].push_back({w->second.second, value});
        }

        x_.open(cls->type, m.name);
        x_.leaf("appliesForce", "true");
        writePath(m);
        for (const auto& [property, value] : held[""]) x_.leaf(property, number(value));
        if (!cls->rigidTendonFlag.empty()) x_.leaf(cls->rigidTendonFlag, flag(m.rigidTendon));
        for (const auto& [holder, properties] : held) {
            if (holder.empty()) continue;
            x_.open(holder, m.name + "_" + holder);
            for (const auto& [property, value] : properties) x_.leaf(property, number(value));
            x_.close();
        }
        x_.close();
    }

private:
    // One fit per distinct set of curves, kept for the process (a browser
    // session downloads the same model's curves again and again; the fit is
    // deterministic, so a kept one is the one a new fit would give).
    static MillardCurves millardFit(const MuscleModelFactory& zajac, const MuscleModelFactory& millard,
                                    const MuscleSpec& m) {
        static std::mutex mutex;
        static std::map<std::string, MillardCurves> fits;
        const std::string key = curveKey(m);
        {
            std::lock_guard<std::mutex> lock(mutex);
            const auto it = fits.find(key);
            if (it != fits.end()) return it->second;
        }
        MillardCurves fit = fitMillard(zajac, millard, m);
        std::lock_guard<std::mutex> lock(mutex);
        return fits.emplace(key, std::move(fit)).first->second;
    }

    void coordinateSocket(const std::string& tag, const std::string& coordinate, const std::string& element) {
        const std::string path = ctx_.coordinatePath(coordinate);
        if (path.empty()) ctx_.error({}, element, "names coordinate '" + coordinate + "', which no joint has");
        x_.leaf(tag, path);
    }

    void writePath(const MuscleSpec& m) {
        x_.open("GeometryPath", "geometrypath");
        x_.openSet("PathPointSet", "");
        for (const PathPointSpec& p : m.path) {
            const std::string element = "muscle '" + m.name + "' path point '" + p.name + "'";
            ctx_.checkName(p.name, p.where, element);
            if (p.kind == PathPointKind::Fixed) {
                x_.open("PathPoint", p.name);
                x_.leaf("socket_parent_frame", ctx_.framePath(p.segment));
                x_.leaf("location", vec3(p.location));
            } else if (p.kind == PathPointKind::Conditional) {
                x_.open("ConditionalPathPoint", p.name);
                x_.leaf("socket_parent_frame", ctx_.framePath(p.segment));
                x_.leaf("location", vec3(p.location));
                coordinateSocket("socket_coordinate", p.coordinate, element);
                x_.leaf("range", number(p.rangeMin) + " " + number(p.rangeMax));
            } else {
                x_.open("MovingPathPoint", p.name);
                x_.leaf("socket_parent_frame", ctx_.framePath(p.segment));
                for (const char* axis : {"x", "y", "z"})
                    coordinateSocket(std::string("socket_") + axis + "_coordinate", p.coordinate, element);
                for (int k = 0; k < 3; ++k) {
                    x_.open(std::string(1, "xyz"[k]) + "_location");
                    writeFunction(x_, ctx_, p.moving[k], "", element);
                    x_.close();
                }
            }
            x_.close();
        }
        x_.closeSet();
        x_.open("PathWrapSet");
        x_.open("objects");
        int n = 0;
        for (const PathWrapSpec& w : m.wraps) {
            x_.open("PathWrap", m.name + "-wrap" + (n++ ? "-" + std::to_string(n) : ""));
            x_.leaf("wrap_object", w.surface);
            x_.leaf("method", "hybrid");
            x_.leaf("range", std::to_string(w.rangeBegin) + " " + std::to_string(w.rangeEnd));
            x_.close();
            if (!ctx_.spec.findWrapSurface(w.surface))
                ctx_.error(w.where, "muscle '" + m.name + "'", "wraps over unknown surface '" + w.surface + "'");
        }
        x_.close();
        x_.empty("groups");
        x_.close();
        x_.close();
    }

    XmlOut& x_;
    WriteContext& ctx_;
};

}  // namespace

void writeWrapObjects(XmlOut& x, WriteContext& ctx, const std::string& segment) {
    x.open("WrapObjectSet", "wrapobjectset");
    bool any = false;
    for (const WrapSurfaceSpec& s : ctx.spec.wrapSurfaces) {
        if (s.segment != segment) continue;
        if (!any) x.open("objects");
        any = true;
        const char* type = s.kind == WrapSurfaceKind::Cylinder    ? "WrapCylinder"
                           : s.kind == WrapSurfaceKind::Sphere    ? "WrapSphere"
                           : s.kind == WrapSurfaceKind::Ellipsoid ? "WrapEllipsoid"
                                                                  : "WrapTorus";
        ctx.checkName(s.name, s.where, "wrap surface '" + s.name + "'");
        x.open(type, s.name);
        x.leaf("active", flag(s.active));
        x.leaf("xyz_body_rotation", vec3(s.frame.orientation));
        x.leaf("translation", vec3(s.frame.translation));
        x.leaf("quadrant", quadrantText(s.quadrant));
        if (s.kind == WrapSurfaceKind::Cylinder || s.kind == WrapSurfaceKind::Sphere) x.leaf("radius", number(s.radius));
        if (s.kind == WrapSurfaceKind::Cylinder) x.leaf("length", number(s.length));
        if (s.kind == WrapSurfaceKind::Ellipsoid) x.leaf("dimensions", vec3(s.dimensions));
        if (s.kind == WrapSurfaceKind::Torus) {
            x.leaf("inner_radius", number(s.innerRadius));
            x.leaf("outer_radius", number(s.outerRadius));
        }
        x.close();
    }
    if (any) x.close();
    else x.empty("objects");
    x.empty("groups");
    x.close();
}

void writeForceSet(XmlOut& x, WriteContext& ctx) {
    x.open("ForceSet", "forceset");
    MuscleWriter muscles(x, ctx);
    if (ctx.spec.muscles.empty() && ctx.spec.actuators.empty() && ctx.spec.forceElements.empty()) {
        x.empty("objects");
    } else {
        x.open("objects");
        for (const MuscleSpec& m : ctx.spec.muscles) muscles.write(m);
        writeActuators(x, ctx);  // osim_write_actuators.cpp
        writeForceElements(x, ctx);  // osim_write_forces.cpp
        x.close();
    }
    if (ctx.spec.groups.empty()) {
        x.empty("groups");
    } else {
        x.open("groups");
        for (const MuscleGroupSpec& g : ctx.spec.groups) {
            // An ObjectGroup is an Object, not a Component: any name will do (BothLegs'
            // "knee flexors"); its members are muscles, whose names are checked.
            x.open("ObjectGroup", g.name);
            std::string members;
            for (const std::string& name : g.muscles) members += (members.empty() ? "" : " ") + name;
            x.leaf("members", members);
            x.close();
        }
        x.close();
    }
    x.close();
}

}  // namespace sinew::osim

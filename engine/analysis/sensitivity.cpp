#include "analysis/sensitivity.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <set>
#include <stdexcept>

#include "analysis/parallel.h"
#include "model/model.h"
#include "muscle/muscle_model.h"
#include "path/geometry_workspace.h"
#include "spec/model_error.h"

namespace sinew {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kRangeEndTolerance = 0.01 * kDeg;  // the promised precision of theta0
constexpr double kMaxScanStep = 0.5 * kDeg;

const char* const kParameters[] = {"tendon_slack_length", "optimal_fiber_length"};

std::string degrees(double rad) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", rad / kDeg);
    return buf;
}

void checkParameterName(const std::string& parameter) {
    for (const char* p : kParameters)
        if (parameter == p) return;
    throw ModelError(SourceLocation{}, "",
                     "unknown sensitivity parameter '" + parameter +
                         "' (expected tendon_slack_length or optimal_fiber_length)");
}

// Brent's minimization without derivatives (Brent 1973, ch. 5; the fmin of
// Forsythe, Malcolm & Moler 1977): parabolic interpolation through the three
// best points, golden-section steps whenever the parabola is not trusted. It
// never evaluates f at a or b. Returns the abscissa; `fx` gets f there.
double brentMinimize(const std::function<double(double)>& f, double a, double b, double tol, double& fx) {
    const double golden = 0.5 * (3.0 - std::sqrt(5.0));
    const double eps = std::sqrt(std::numeric_limits<double>::epsilon());
    double x = a + golden * (b - a), w = x, v = x;
    fx = f(x);
    double fw = fx, fv = fx;
    double d = 0.0, e = 0.0;
    for (int iteration = 0; iteration < 200; ++iteration) {
        const double xm = 0.5 * (a + b);
        const double tol1 = eps * std::abs(x) + tol / 3.0, tol2 = 2.0 * tol1;
        if (std::abs(x - xm) <= tol2 - 0.5 * (b - a)) break;
        bool goldenStep = true;
        if (std::abs(e) > tol1) {
            double r = (x - w) * (fx - fv);
            double q = (x - v) * (fx - fw);
            double p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if (q > 0.0) p = -p;
            q = std::abs(q);
            r = e;
            e = d;
            if (std::abs(p) < std::abs(0.5 * q * r) && p > q * (a - x) && p < q * (b - x)) {
                d = p / q;
                const double u = x + d;
                if (u - a < tol2 || b - u < tol2) d = xm >= x ? tol1 : -tol1;
                goldenStep = false;
            }
        }
        if (goldenStep) {
            e = x >= xm ? a - x : b - x;
            d = golden * e;
        }
        const double u = x + (std::abs(d) >= tol1 ? d : (d > 0 ? tol1 : -tol1));
        const double fu = f(u);
        if (fu <= fx) {
            (u >= x ? a : b) = x;
            v = w, fv = fw;
            w = x, fw = fx;
            x = u, fx = fu;
        } else {
            (u < x ? a : b) = u;
            if (fu <= fw || w == x) {
                v = w, fv = fw;
                w = u, fw = fu;
            } else if (fu <= fv || v == x || v == w) {
                v = u, fv = fu;
            }
        }
    }
    return x;
}

// The coordinate a muscle is analysed about: `named` if given, else its
// unlocked rotational coordinate of largest |moment arm| at the base pose.
int chooseCoordinate(const Model& model, GeometryWorkspace& ws, int muscle, int named) {
    const auto& coords = model.coordinates();
    const std::string element = "muscle '" + model.muscleName(muscle) + "'";
    const std::vector<int>& spanned = model.spannedCoordinates(muscle);
    if (named >= 0) {
        if (std::find(spanned.begin(), spanned.end(), named) == spanned.end())
            throw ModelError(SourceLocation{}, element,
                             "does not span coordinate '" + coords[named].name +
                                 "', so its force does not depend on it; leave it out of --muscles");
        return named;
    }
    std::vector<double> arms(coords.size());
    ws.lengthAndMomentArms(muscle, arms.data());
    int best = -1;
    for (int c : spanned) {
        if (coords[c].locked || coords[c].motion != MotionType::Rotational) continue;
        if (best < 0 || std::abs(arms[c]) > std::abs(arms[best])) best = c;
    }
    if (best < 0)
        throw ModelError(SourceLocation{}, element, "spans no unlocked rotational coordinate to search over");
    return best;
}

double nan() { return std::numeric_limits<double>::quiet_NaN(); }

}  // namespace

double parseRelativeChange(const std::string& text) {
    auto bad = [&](const std::string& why) {
        return ModelError(SourceLocation{}, "",
                          "--change '" + text + "': " + why + " (expected a percentage such as 5% or -5%, or a fraction such as 0.05)");
    };
    std::string s = text;
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
    size_t start = 0;
    while (start < s.size() && std::isspace(static_cast<unsigned char>(s[start]))) ++start;
    s = s.substr(start);
    const bool percent = !s.empty() && s.back() == '%';
    if (percent) {
        s.pop_back();
        while (!s.empty() && s.back() == ' ') s.pop_back();
    }
    if (s.empty()) throw bad("no number");
    // stod would accept "inf", "nan", hexadecimal and leading blanks; keep to plain decimals.
    for (char c : s)
        if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == '+' || c == '-' || c == 'e' || c == 'E'))
            throw bad("not a number");
    size_t used = 0;
    double v = 0.0;
    try {
        v = std::stod(s, &used);
    } catch (const std::exception&) {
        throw bad("not a number");
    }
    if (used != s.size() || !std::isfinite(v)) throw bad("not a number");
    if (!percent && std::abs(v) >= 1.0) throw bad("a plain number is a fraction and must lie in (-1, 1); add % for a percentage");
    const double fraction = percent ? v / 100.0 : v;
    if (!(fraction > -1.0)) throw bad("a change of -100% or less leaves no muscle");
    return fraction;
}

ModelSpec scaleMuscleParameter(const ModelSpec& spec, const std::vector<std::string>& muscles,
                               const std::string& parameter, double change) {
    checkParameterName(parameter);
    if (!(change > -1.0) || !std::isfinite(change))
        throw ModelError(SourceLocation{}, "", parameter + ": the relative change must be finite and > -100%");
    ModelSpec out = spec;
    for (const std::string& name : muscles) {
        auto it = std::find_if(out.muscles.begin(), out.muscles.end(), [&](const MuscleSpec& m) { return m.name == name; });
        if (it == out.muscles.end()) throw ModelError(SourceLocation{}, "", "unknown muscle '" + name + "'");
        auto p = it->parameters.find(parameter);
        if (p == it->parameters.end())
            throw ModelError(it->where, "muscle '" + name + "'", "has no parameter " + parameter);
        p->second *= 1.0 + change;
    }
    return out;
}

ActiveForcePeak calcActiveForcePeak(GeometryWorkspace& ws, const Model& forceModel, int muscle, int coordinate,
                                    std::vector<double> pose, double from, double to) {
    return calcActiveForcePeak(ws, forceModel.muscleModel(muscle), muscle, coordinate, std::move(pose), from, to);
}

ActiveForcePeak calcActiveForcePeak(GeometryWorkspace& ws, const MuscleModel& mm, int muscle, int coordinate,
                                    std::vector<double> pose, double from, double to) {
    if (!(std::isfinite(from) && std::isfinite(to) && from < to))
        throw ModelError(SourceLocation{}, "",
                         "search range [" + degrees(from) + ", " + degrees(to) + "] deg is empty or not finite");
    auto force = [&](double q) {
        pose[coordinate] = q;
        ws.setPose(pose);
        const double lMT = ws.length(muscle);
        return mm.equilibrium(lMT, 1.0).activeFiberForce;
    };
    // The scan finds the right hump when the force-angle curve has more than
    // one (a moment arm that changes sign); Brent then needs only a bracket.
    const int steps = std::max(20, static_cast<int>(std::ceil((to - from) / kMaxScanStep)));
    const double h = (to - from) / steps;
    int best = 0;
    double bestForce = -1.0;
    for (int i = 0; i <= steps; ++i) {
        const double f = force(i == steps ? to : from + i * h);
        if (f > bestForce) best = i, bestForce = f;
    }
    ActiveForcePeak peak;
    peak.angle = best == steps ? to : from + best * h;
    peak.force = bestForce;
    if (bestForce > 0.0) {
        const double a = std::max(from, from + (best - 1) * h), b = std::min(to, from + (best + 1) * h);
        double fx = 0.0;
        const double x = brentMinimize([&](double q) { return -force(q); }, a, b, kSensitivitySearchTolerance, fx);
        // Brent never samples the bracket's ends; a peak at the range's end is the scan's sample.
        if (-fx > bestForce) peak.angle = x, peak.force = -fx;
    }
    peak.atRangeEnd = peak.angle - from < kRangeEndTolerance || to - peak.angle < kRangeEndTolerance;
    return peak;
}

Sensitivity calcSensitivity(const Model& model, const SensitivityOptions& o) {
    if (!model.hasMuscleForces())
        throw std::invalid_argument("calcSensitivity needs a model built with ModelOptions::muscleForces");
    checkParameterName(o.parameter);
    const auto& coords = model.coordinates();
    std::vector<double> base = o.basePose.empty() ? model.defaultPose() : o.basePose;
    if (base.size() != coords.size())
        throw std::invalid_argument("calcSensitivity: basePose has " + std::to_string(base.size()) +
                                    " values, the model has " + std::to_string(coords.size()) + " coordinates");
    model.checkPose(base);
    int named = -1;
    if (!o.coordinate.empty()) {
        named = model.coordinateIndex(o.coordinate);
        const std::string element = "coordinate '" + o.coordinate + "'";
        if (coords[named].locked) throw ModelError(SourceLocation{}, element, "is locked and cannot be searched over");
        if (coords[named].motion != MotionType::Rotational)
            throw ModelError(SourceLocation{}, element, "is translational; the search is over joint angles");
    }
    if (o.customRange && !(std::isfinite(o.rangeFrom) && std::isfinite(o.rangeTo) && o.rangeFrom < o.rangeTo))
        throw ModelError(SourceLocation{}, "",
                         "--range " + degrees(o.rangeFrom) + ":" + degrees(o.rangeTo) +
                             ": FROM must be less than TO, both finite (degrees)");
    for (int m : o.muscles)
        if (m < 0 || m >= model.numMuscles()) throw std::invalid_argument("calcSensitivity: muscle index out of range");

    // The changed muscles: the same geometry (so no new Model), the selected
    // muscles' parameter scaled, each keeping the tendon variant it has in
    // `model` (which may have been built with ModelOptions::rigidTendon):
    // MuscleModel::withParameters precomputes only that muscle's force model.
    std::vector<std::string> names;
    for (int m : o.muscles) names.push_back(model.muscleName(m));
    const ModelSpec changedSpec = scaleMuscleParameter(model.spec(), names, o.parameter, o.change);
    std::vector<std::unique_ptr<MuscleModel>> changed(model.numMuscles());
    for (int m : o.muscles)
        if (!changed[m]) changed[m] = model.muscleModel(m).withParameters(*changedSpec.findMuscle(model.muscleName(m)));

    struct Row {
        int coordinate = -1;
        ActiveForcePeak before, after;
        double forceAfterAtTheta0 = 0.0, momentArm = 0.0;
    };
    const size_t n = o.muscles.size();
    std::vector<Row> rows(n);
    // Geometry does not depend on muscle parameters, so one workspace of the
    // original model gives the lengths for both force models.
    parallelFor(n, o.threads, [&](size_t begin, size_t end, std::atomic<size_t>& done) {
        GeometryWorkspace ws(model);
        std::vector<double> arms(coords.size());
        for (size_t k = begin; k < end; ++k) {
            const int m = o.muscles[k];
            Row& r = rows[k];
            ws.setPose(base);
            r.coordinate = chooseCoordinate(model, ws, m, named);
            const ModelCoordinate& c = coords[r.coordinate];
            const double from = o.customRange ? o.rangeFrom : c.rangeMin;
            const double to = o.customRange ? o.rangeTo : c.rangeMax;
            r.before = calcActiveForcePeak(ws, model, m, r.coordinate, base, from, to);
            r.after = calcActiveForcePeak(ws, *changed[m], m, r.coordinate, base, from, to);
            std::vector<double> q = base;
            q[r.coordinate] = r.before.angle;
            ws.setPose(q);
            const double lMT = ws.lengthAndMomentArms(m, arms.data());
            r.momentArm = arms[r.coordinate];
            r.forceAfterAtTheta0 = changed[m]->equilibrium(lMT, 1.0).activeFiberForce;
            ++done;
        }
    });

    Sensitivity out;
    Table& t = out.table;
    t.addTextColumn("muscle");
    t.addTextColumn("coordinate");
    for (const char* name : {"theta0", "theta0_after", "delta_theta0", "force_change_percent",
                             "tendon_slack_to_moment_arm", "fiber_to_moment_arm", "tendon_to_fiber", "at_range_end"})
        t.addNumberColumn(name);
    t.appendRows(n);
    if (o.customRange) {
        std::set<int> warned;
        for (const Row& r : rows) {
            const ModelCoordinate& c = coords[r.coordinate];
            if (!warned.insert(r.coordinate).second) continue;
            if (o.rangeFrom < c.rangeMin - 1e-12 || o.rangeTo > c.rangeMax + 1e-12)
                out.warnings.push_back("--range " + degrees(o.rangeFrom) + ":" + degrees(o.rangeTo) +
                                       " deg reaches past the range of " + c.name + " [" + degrees(c.rangeMin) +
                                       ", " + degrees(c.rangeMax) +
                                       "] deg: the model is not meant to be used there (path points that move "
                                       "with it stay at their end values)");
        }
    }
    size_t atEnd = 0;
    std::string atEndNames;
    for (size_t k = 0; k < n; ++k) {
        const int m = o.muscles[k];
        const Row& r = rows[k];
        const MuscleSpec& spec = *model.spec().findMuscle(model.muscleName(m));
        const double lTs = spec.parameter("tendon_slack_length", nan());
        const double l0 = spec.parameter("optimal_fiber_length", nan());
        const double ma = std::abs(r.momentArm);
        t.set(k, 0, model.muscleName(m));
        t.set(k, 1, coords[r.coordinate].name);
        double* row = t.numbersOfRow(k);
        if (r.before.force <= 0.0 || r.after.force <= 0.0) {
            out.warnings.push_back("muscle '" + model.muscleName(m) + "' develops no active force over " +
                                   coords[r.coordinate].name + (r.before.force <= 0.0 ? "" : " after the change") +
                                   ": its row is NaN");
            for (int i = 0; i < 7; ++i) row[i] = nan();
            row[7] = 0.0;
            continue;
        }
        row[0] = r.before.angle / kDeg;
        row[1] = r.after.angle / kDeg;
        row[2] = row[1] - row[0];
        row[3] = 100.0 * (r.forceAfterAtTheta0 - r.before.force) / r.before.force;
        // A muscle whose moment arm vanishes at theta0 gives infinite ratios: it is
        // then infinitely sensitive in the paper's sense, which is what inf says.
        row[4] = lTs / ma;
        row[5] = l0 / ma;
        row[6] = lTs / l0;
        row[7] = r.before.atRangeEnd || r.after.atRangeEnd ? 1.0 : 0.0;
        if (row[7] != 0.0) {
            ++atEnd;
            atEndNames += (atEndNames.empty() ? "" : ", ") + model.muscleName(m) + " (" + coords[r.coordinate].name + ")";
        }
    }
    // One line for all of them: with anatomical ranges that is often half the muscles.
    if (atEnd > 0)
        out.warnings.push_back(std::to_string(atEnd) + " of " + std::to_string(n) +
                               " muscles peak at the end of the searched range, before or after the change, so "
                               "their shifts say little (at_range_end = 1): " + atEndNames);
    return out;
}

}  // namespace sinew

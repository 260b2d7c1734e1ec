#include "inverse/inverse_dynamics.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>

#include "math/natural_spline.h"
#include "math/signal_filter.h"
#include "model/applied_loads.h"
#include "model/model_impl.h"
#include "spec/argument_check.h"
#include "spec/model_error.h"

namespace sinew {

namespace {

std::string numberText(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

// Storage::findIndex: the last sample at or before t (0 if none).
size_t lastAtOrBefore(const std::vector<double>& times, double t) {
    const size_t i = static_cast<size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin());
    return i == 0 ? 0 : i - 1;
}

}  // namespace

struct InverseDynamicsSolver::Impl {
    Impl(const Model& model, std::shared_ptr<const ExternalLoads> externalLoads)
        : m(model.impl()), s(m.defaultState) {
        if (externalLoads) loads = std::make_unique<BoundExternalLoads>(m, std::move(externalLoads));
        const int nb = m.matter.getNumBodies();
        bodyForces.resize(nb);
        mobilityForces.resize(s.getNU());
        udot.resize(s.getNU());
    }
    const Model::Impl& m;
    SimTK::State s;
    std::unique_ptr<BoundExternalLoads> loads;
    SimTK::Vector_<SimTK::SpatialVec> bodyForces;
    SimTK::Vector mobilityForces, udot, residual;
};

InverseDynamicsSolver::InverseDynamicsSolver(const Model& model, std::shared_ptr<const ExternalLoads> loads)
    : impl_(std::make_unique<Impl>(model, std::move(loads))) {}
InverseDynamicsSolver::~InverseDynamicsSolver() = default;

void InverseDynamicsSolver::solve(double t, const std::vector<double>& q, const std::vector<double>& u,
                                  const std::vector<double>& a, std::vector<double>& tau) {
    Impl& w = *impl_;
    const Model::Impl& m = w.m;
    const size_t nc = m.coordinates.size();
    checkArgumentSize("inverse dynamics values", q.size(), nc, "the number of coordinates");
    checkArgumentSize("inverse dynamics speeds", u.size(), nc, "the number of coordinates");
    checkArgumentSize("inverse dynamics accelerations", a.size(), nc, "the number of coordinates");
    SimTK::State& s = w.s;
    s.setTime(t);
    m.setCoordinateValues(s, q);
    // Every mobilizer Sinew builds has u = dq/dt; a follower's q copies its
    // coordinate's, and so do its speed and acceleration.
    s.updU() = 0.0;
    w.udot = 0.0;
    for (size_t c = 0; c < nc; ++c) {
        s.updU()[m.uIndex[c]] = u[c];
        w.udot[m.uIndex[c]] = a[c];
    }
    for (const FollowerMobility& f : m.followers) {
        s.updU()[f.u] = u[f.coordinate];
        w.udot[f.u] = a[f.coordinate];
    }
    m.system.realize(s, SimTK::Stage::Velocity);
    w.bodyForces = SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0));
    w.mobilityForces = 0.0;
    addGravityBodyForces(m, s, w.bodyForces);
    if (w.loads) w.loads->addBodyForces(s, w.bodyForces);
    m.matter.calcResidualForceIgnoringConstraints(s, w.mobilityForces, w.bodyForces, w.udot, w.residual);
    tau.resize(nc);
    for (size_t c = 0; c < nc; ++c) tau[c] = w.residual[m.uIndex[c]];
    for (const FollowerMobility& f : m.followers) tau[f.coordinate] += w.residual[f.u];
}


Table inverseDynamics(const Model& model, const MotionTable& motion, const InverseDynamicsOptions& options) {
    const SourceLocation file{motion.file, 0};
    const std::vector<ModelCoordinate>& coords = model.coordinates();
    const size_t nc = coords.size(), n = motion.time.size();
    constexpr size_t kQuinticPoints = 6;
    if (n < kQuinticPoints)
        throw ModelError(file, "", "inverse dynamics needs at least " + std::to_string(kQuinticPoints) +
                                       " frames (a quintic spline through them), the motion has " + std::to_string(n));
    const double cutoff = options.lowpassCutoff;
    if (!std::isfinite(cutoff) || cutoff == 0.0)
        throw ModelError(SourceLocation{}, "low-pass cutoff",
                         "must be a finite number of Hz > 0 (negative: no filtering), got " + numberText(cutoff));

    // Each coordinate's samples in SI; those the motion lacks stay at their default.
    std::vector<int> column(nc, -1);
    bool any = false;
    for (size_t j = 0; j < motion.labels.size(); ++j) {
        const int c = model.findCoordinate(coordinateOfLabel(motion.labels[j]));
        if (c >= 0 && column[c] < 0) {
            column[c] = static_cast<int>(j);
            any = true;
        }
    }
    if (!any) throw ModelError(file, "", "no column names a coordinate of the model");
    std::vector<double> times = motion.time;
    for (size_t i = 1; i < n; ++i)
        if (!(times[i] > times[i - 1]))
            throw ModelError(SourceLocation{motion.file, motion.lines.empty() ? 0 : motion.lines[i]}, "",
                             "time must increase from frame to frame for the splines of inverse dynamics");
    std::vector<std::vector<double>> values(nc);
    for (size_t c = 0; c < nc; ++c) {
        if (column[c] < 0) continue;
        const double scale = coords[c].motion == MotionType::Rotational && motion.inDegrees ? M_PI / 180.0 : 1.0;
        values[c].resize(n);
        for (size_t i = 0; i < n; ++i) values[c][i] = motion.rows[i][column[c]] * scale;
    }

    // InverseDynamicsTool::run: pad by half the length, then Storage::lowpassIIR,
    // which first resamples uneven samples at the smallest step with quintic
    // splines (a motion's times written to 8 digits are uneven by 1e-8 s).
    if (cutoff > 0) {
        const int pad = static_cast<int>(n / 2);
        times = padByReflection(times, pad);
        for (auto& v : values)
            if (!v.empty()) v = padByReflection(v, pad);
        double dtmin = INFINITY;
        for (size_t i = 1; i < times.size(); ++i) dtmin = std::min(dtmin, times[i] - times[i - 1]);
        const double average = (times.back() - times.front()) / static_cast<double>(times.size() - 1);
        if (average - dtmin > DBL_EPSILON) {
            // GCVSplineSet::constructStorage: x from the first time by repeated addition of the step.
            std::vector<double> grid;
            for (double x = times.front(); x <= times.back(); x += dtmin) grid.push_back(x);
            for (auto& v : values) {
                if (v.empty()) continue;
                const NaturalSpline spline(5, times, v);
                std::vector<double> r(grid.size());
                for (size_t i = 0; i < grid.size(); ++i) r[i] = spline.value(grid[i]);
                v = std::move(r);
            }
            times = std::move(grid);
        }
        if (times.size() >= 4)
            for (auto& v : values)
                if (!v.empty()) v = lowpassButterworth(v, dtmin, cutoff).values;
    }

    // The frames: the processed samples within the time range of the motion.
    const double start = std::max(motion.time.front(), options.startTime);
    const double end = std::min(motion.time.back(), options.endTime);
    if (!(start <= end))
        throw ModelError(file, "", "no frame in the time range " + numberText(options.startTime) + " to " +
                                       numberText(options.endTime) + " s (the motion runs from " +
                                       numberText(motion.time.front()) + " to " + numberText(motion.time.back()) + " s)");
    const size_t first = lastAtOrBefore(times, start), last = lastAtOrBefore(times, end);
    if (options.externalLoads && options.externalLoads->rowsWithin(times[first], times[last]) == 0) {
        const ExternalLoads& l = *options.externalLoads;
        throw ModelError(l.dataFileElement(), "datafile",
                         "no external-load data between " + numberText(times[first]) + " and " + numberText(times[last]) +
                             " s, the motion's frames (" + l.dataFile() + " runs from " + numberText(l.firstTime()) +
                             " to " + numberText(l.lastTime()) + " s)");
    }

    std::vector<std::unique_ptr<NaturalSpline>> splines(nc);
    for (size_t c = 0; c < nc; ++c)
        if (!values[c].empty()) splines[c] = std::make_unique<NaturalSpline>(5, times, values[c]);

    Table out;
    out.addNumberColumn("time", "s");
    for (const ModelCoordinate& c : coords) {
        const bool rotational = c.motion == MotionType::Rotational;
        out.addNumberColumn(c.name + (rotational ? "_moment" : "_force"), rotational ? "N m" : "N");
    }
    InverseDynamicsSolver solver(model, options.externalLoads);
    const std::vector<double> defaults = model.defaultPose();
    std::vector<double> q(nc), u(nc), a(nc), tau;
    for (size_t k = first; k <= last; ++k) {
        const double t = times[k];
        for (size_t c = 0; c < nc; ++c) {
            if (!splines[c]) {
                q[c] = defaults[c];
                u[c] = a[c] = 0.0;
                continue;
            }
            q[c] = splines[c]->value(t);
            u[c] = splines[c]->derivative(t, 1);
            a[c] = splines[c]->derivative(t, 2);
        }
        solver.solve(t, q, u, a, tau);
        double* row = out.numbersOfRow(out.appendRows());
        row[0] = t;
        for (size_t c = 0; c < nc; ++c) row[1 + c] = tau[c];
    }
    return out;
}

ModelSpec withoutMuscles(ModelSpec spec) {
    spec.muscles.clear();
    spec.groups.clear();
    return spec;
}

}  // namespace sinew

#include "scaling/scaling.h"

#include <cmath>
#include <limits>
#include <map>

#include "model/model.h"
#include "path/geometry_workspace.h"
#include "spec/frame_math.h"
#include "spec/model_error.h"

namespace sinew {

const Vec3d* ScaleFactors::find(const std::string& segment) const {
    for (const SegmentScale& s : segments)
        if (s.segment == segment) return &s.factors;
    return nullptr;
}

namespace {

std::string measurementElement(const ScaleMeasurement& m) { return "Measurement '" + m.name + "'"; }

// Marker positions in ground at the model's default pose (ModelScaler's
// takeModelMeasurement realizes the state initSystem gives: the defaults).
class DefaultPoseMarkers {
public:
    explicit DefaultPoseMarkers(const ModelSpec& spec) : spec_(spec), model_(spec), workspace_(model_) {
        workspace_.setPose(model_.defaultPose());
    }
    Vec3d inGround(const MarkerSpec& m) {
        if (m.segment == "ground") return m.location;
        std::array<double, 9> R;
        std::array<double, 3> p;
        workspace_.segmentPose(m.segment, R, p);
        Vec3d out;
        for (int i = 0; i < 3; ++i)
            out[i] = p[i] + R[3 * i] * m.location[0] + R[3 * i + 1] * m.location[1] + R[3 * i + 2] * m.location[2];
        return out;
    }

private:
    const ModelSpec& spec_;
    Model model_;
    GeometryWorkspace workspace_;
};

double distance(const Vec3d& a, const Vec3d& b) {
    return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

// SimTK::isNumericallyEqual's default tolerance (SignificantReal, eps^(7/8)),
// relative to the larger magnitude when above 1.
bool numericallyEqual(double a, double b) {
    const double tol = std::pow(std::numeric_limits<double>::epsilon(), 7.0 / 8.0);
    return std::abs(a - b) <= tol * std::max({1.0, std::abs(a), std::abs(b)});
}

Vec3d times(const Vec3d& a, const Vec3d& s) { return {a[0] * s[0], a[1] * s[1], a[2] * s[2]}; }

void scaleFunction(FunctionSpec& f, double factor) {
    if (f.kind == FunctionKind::Multiplier) f.scale *= factor;
    else if (f.kind == FunctionKind::Constant) f.value *= factor;
    else {
        const SourceLocation where = f.where;
        f = FunctionSpec::multiplier(factor, f);
        f.where = where;
    }
}

// Body::scaleInertialProperties (OpenSim/Simulation/SimbodyEngine/Body.cpp).
void scaleInertia(SegmentSpec& s, const Vec3d& sf, bool scaleMass) {
    const double unscaledMass = s.mass;
    const double massScale = std::abs(sf[0] * sf[1] * sf[2]);
    if (scaleMass) s.mass *= massScale;
    // {Ixx Iyy Izz Ixy Ixz Iyz} as a symmetric matrix.
    double I[3][3] = {{s.inertia[0], s.inertia[3], s.inertia[4]},
                      {s.inertia[3], s.inertia[1], s.inertia[5]},
                      {s.inertia[4], s.inertia[5], s.inertia[2]}};
    if (s.mass <= std::numeric_limits<double>::epsilon()) {
        s.inertia = {0, 0, 0, 0, 0, 0};
        return;
    }
    if (numericallyEqual(sf[0], sf[1]) && numericallyEqual(sf[1], sf[2])) {
        const double k = (scaleMass ? massScale : 1.0) * sf[0] * sf[0];
        for (double& v : s.inertia) v *= k;
        return;
    }
    // Unequal factors: the segment taken as a cylinder about its axis of least
    // inertia, its inertia about one end (OpenSim's rule).
    int axis;
    if (I[0][0] <= I[1][1]) axis = I[0][0] <= I[2][2] ? 0 : 2;
    else axis = I[1][1] <= I[2][2] ? 1 : 2;
    double term = 2.0 * I[axis][axis] / unscaledMass;
    const double radius = term < 0.0 ? 0.0 : std::sqrt(term);
    const int oa = axis == 0 ? 1 : 0;
    term = 12.0 * (I[oa][oa] - 0.25 * unscaledMass * radius * radius) / unscaledMass;
    double length = term < 0.0 ? 0.0 : std::sqrt(term);
    length *= sf[axis];
    const int a1 = axis == 0 ? 1 : 0, a2 = axis == 2 ? 1 : 2;
    const double radiusSquared = radius * sf[a1] * radius * sf[a2];
    for (int k = 0; k < 3; ++k)
        I[k][k] = k == axis ? 0.5 * s.mass * radiusSquared
                            : s.mass * (length * length / 12.0 + 0.25 * radiusSquared);
    const double productScale = scaleMass ? massScale : 1.0;
    s.inertia = {I[0][0], I[1][1], I[2][2], I[0][1] * sf[0] * sf[1] * productScale,
                 I[0][2] * sf[0] * sf[2] * productScale, I[1][2] * sf[1] * sf[2] * productScale};
}

// The lengths of the surface's axes (columns of its rotation in the segment)
// once scaled elementwise: how much the surface stretches along each
// (WrapCylinder/WrapEllipsoid/WrapTorus::extendScale).
Vec3d axisScales(const FrameSpec& frame, const Vec3d& s) {
    const Mat3 R = frameRotation(frame.orientation);
    Vec3d out;
    for (int c = 0; c < 3; ++c) out[c] = std::sqrt(std::pow(R[0][c] * s[0], 2) + std::pow(R[1][c] * s[1], 2) + std::pow(R[2][c] * s[2], 2));
    return out;
}

std::vector<double> defaultPoseLengths(const ModelSpec& spec) {
    const Model model(spec);
    GeometryWorkspace w(model);
    w.setPose(model.defaultPose());
    std::vector<double> out;
    for (const MuscleSpec& m : spec.muscles) out.push_back(w.length(model.findMuscle(m.name)));
    return out;
}

double totalMass(const ModelSpec& spec) {
    double m = 0.0;
    for (const SegmentSpec& s : spec.segments) m += s.mass;
    return m;
}

}  // namespace

ScaleFactors calcScaleFactors(const ModelSpec& model, const ModelScalerSetup& setup, const MarkerTrajectories* trial,
                              const DiagnosticPolicy& diagnostics) {
    ScaleFactors out;
    out.segments.push_back({"ground", {1, 1, 1}});
    for (const SegmentSpec& s : model.segments) out.segments.push_back({s.name, {1, 1, 1}});
    auto factorsOf = [&](const std::string& segment) -> Vec3d* {
        for (SegmentScale& s : out.segments)
            if (s.segment == segment) return &s.factors;
        return nullptr;
    };

    DiagnosticList errors;
    std::unique_ptr<DefaultPoseMarkers> modelMarkers;
    bool framesFound = false;
    for (const std::string& step : setup.scalingOrder) {
        if (step == "measurements") {
            bool any = false;
            for (const ScaleMeasurement& m : setup.measurements) any = any || m.apply;
            if (!any) continue;
            if (!trial) {
                errors.add(setup.markerFileWhere.line ? setup.markerFileWhere : setup.where, "ModelScaler",
                           "measurements are applied but no <marker_file> (static trial) is given");
                break;
            }
            if (!framesFound) {
                if (trial->numFrames() == 0 || trial->time.front() > setup.timeRange[1] ||
                    trial->time.back() < setup.timeRange[0]) {
                    errors.add(setup.timeRangeWhere.line ? setup.timeRangeWhere : setup.where, "ModelScaler",
                               "no frame of " + trial->file + " (" +
                                   (trial->numFrames() ? std::to_string(trial->time.front()) + " to " +
                                                             std::to_string(trial->time.back()) + " s"
                                                       : std::string("no frames")) +
                                   ") lies in the time range " + std::to_string(setup.timeRange[0]) + " to " +
                                   std::to_string(setup.timeRange[1]) + " s");
                    break;
                }
                findFrameRange(*trial, setup.timeRange[0], setup.timeRange[1], out.firstFrame, out.lastFrame);
                framesFound = true;
            }
            if (!modelMarkers) modelMarkers = std::make_unique<DefaultPoseMarkers>(model);
            for (const ScaleMeasurement& m : setup.measurements) {
                if (!m.apply) continue;
                const std::string element = measurementElement(m);
                if (m.markerPairs.empty()) {
                    errors.add(m.where, element, "a measurement needs at least one marker pair");
                    continue;
                }
                MeasurementResult result;
                result.name = m.name;
                double sum = 0.0;
                bool ok = true;
                for (const ScaleMeasurement::MarkerPair& pair : m.markerPairs) {
                    const MarkerSpec* a = model.findMarker(pair.first);
                    const MarkerSpec* b = model.findMarker(pair.second);
                    for (const auto* name : {&pair.first, &pair.second})
                        if (!model.findMarker(*name)) {
                            errors.add(pair.where, element, "marker '" + *name + "' is not a marker of model '" +
                                                                model.name + "' (nor of the marker set file)");
                            ok = false;
                        }
                    const int ia = trial->findMarker(pair.first), ib = trial->findMarker(pair.second);
                    for (const auto* name : {&pair.first, &pair.second})
                        if (trial->findMarker(*name) < 0) {
                            errors.add(pair.where, element,
                                       "marker '" + *name + "' is not in the static trial " + trial->file);
                            ok = false;
                        }
                    if (!a || !b || ia < 0 || ib < 0) continue;
                    MarkerPairDistance d{pair.first, pair.second, 0.0, 0.0};
                    d.model = distance(modelMarkers->inGround(*a), modelMarkers->inGround(*b));
                    size_t count = 0, missing = 0;
                    for (size_t f = out.firstFrame; f <= out.lastFrame; ++f) {
                        if (trial->isMissing(f, ia) || trial->isMissing(f, ib)) {
                            ++missing;
                            continue;
                        }
                        const auto& pa = trial->position(f, ia);
                        const auto& pb = trial->position(f, ib);
                        d.experimental += distance({pa[0], pa[1], pa[2]}, {pb[0], pb[1], pb[2]});
                        ++count;
                    }
                    const std::string frames = "frames " + std::to_string(trial->frameNumbers[out.firstFrame]) +
                                               " to " + std::to_string(trial->frameNumbers[out.lastFrame]) + " of " +
                                               trial->file;
                    if (count == 0) {
                        errors.add(pair.where, element,
                                   "markers '" + pair.first + "' and '" + pair.second + "' are never both present in " +
                                       frames);
                        ok = false;
                        continue;
                    }
                    if (missing > 0)
                        diagnostics.warning(pair.where, element,
                                            "markers '" + pair.first + "' and '" + pair.second + "': missing in " +
                                                std::to_string(missing) + " of " + frames +
                                                "; the distance is the mean over the others");
                    d.experimental /= static_cast<double>(count);
                    if (!(d.model > 0.0)) {
                        errors.add(pair.where, element,
                                   "markers '" + pair.first + "' and '" + pair.second +
                                       "' coincide on the model: their distance cannot scale anything");
                        ok = false;
                        continue;
                    }
                    sum += d.experimental / d.model;
                    result.pairs.push_back(d);
                }
                if (!ok) continue;
                // ModelScaler::computeMeasurementScaleFactor: the mean ratio over the pairs.
                result.factor = sum / static_cast<double>(m.markerPairs.size());
                for (const ScaleMeasurement::Body& body : m.bodies) {
                    Vec3d* f = factorsOf(body.segment);
                    if (!f) {
                        diagnostics.warning(body.where, element,
                                            "body '" + body.segment + "' is not in model '" + model.name +
                                                "': not scaled (as OpenSim)");
                        continue;
                    }
                    for (int k = 0; k < 3; ++k)
                        if (body.axes[k]) (*f)[k] = result.factor;
                }
                out.measurements.push_back(std::move(result));
            }
        } else if (step == "manualScale") {
            for (const ManualScale& s : setup.manualScales) {
                if (!s.apply) continue;
                Vec3d* f = factorsOf(s.segment);
                if (!f) {
                    diagnostics.warning(s.where, "Scale", "segment '" + s.segment + "' is not in model '" + model.name +
                                                              "': not scaled (as OpenSim)");
                    continue;
                }
                *f = s.factors;
            }
        }
    }
    errors.throwIfAny();
    return out;
}

ModelSpec scaleModel(const ModelSpec& generic, const std::vector<SegmentScale>& scales, bool preserveMassDistribution,
                     double subjectMass, ScaleReport* report) {
    std::map<std::string, Vec3d> factors;
    for (const SegmentScale& s : scales)
        if (s.segment != "ground") factors[s.segment] = s.factors;
    auto of = [&](const std::string& segment) -> const Vec3d* {
        const auto it = factors.find(segment);
        return it == factors.end() ? nullptr : &it->second;
    };

    ModelSpec out = generic;
    // Model::scale: the musculotendon lengths in the default pose first (preScale).
    const std::vector<double> before = defaultPoseLengths(generic);

    for (SegmentSpec& s : out.segments)
        if (const Vec3d* f = of(s.name)) {
            s.massCenter = times(s.massCenter, *f);
            s.meshScale = times(s.meshScale, *f);  // Frame::scaleAttachedGeometry
            scaleInertia(s, *f, !preserveMassDistribution);
        }
    std::map<std::string, const JointSpec*> jointOfCoordinate;
    for (JointSpec& j : out.joints) {
        if (const Vec3d* f = of(j.parent)) {
            j.frameInParent.translation = times(j.frameInParent.translation, *f);
            // SpatialTransform::scale: translations only, each by |axis| . s,
            // except a coordinate's own identity (a degree of freedom).
            for (int k = 3; k < 6; ++k) {
                TransformAxisSpec& t = j.transform[k];
                if (t.function.kind == FunctionKind::Linear && t.function.slope == 1.0 && t.function.intercept == 0.0)
                    continue;
                const double factor = std::abs(t.axis[0]) * (*f)[0] + std::abs(t.axis[1]) * (*f)[1] +
                                      std::abs(t.axis[2]) * (*f)[2];
                scaleFunction(t.function, factor);
            }
        }
        if (const Vec3d* f = of(j.child)) j.frameInChild.translation = times(j.frameInChild.translation, *f);
        for (const CoordinateSpec& c : j.coordinates) jointOfCoordinate[c.name] = &j;
    }
    // CoordinateCouplerConstraint::extendScale: a translational dependent
    // coordinate scales with its joint's parent (uniform factors only).
    for (CouplingSpec& c : out.couplings) {
        const auto it = jointOfCoordinate.find(c.dependent);
        if (it == jointOfCoordinate.end()) continue;
        const CoordinateSpec* dep = out.findCoordinate(c.dependent);
        if (!dep || dep->motion != MotionType::Translational) continue;
        const Vec3d* f = of(it->second->parent);
        if (!f) continue;
        if ((*f)[0] != (*f)[1] || (*f)[0] != (*f)[2])
            throw ModelError(c.where, "coupling '" + c.name + "'",
                             "non-uniform scaling of a coupling with a translational dependent coordinate is not "
                             "defined (OpenSim refuses it too)");
        scaleFunction(c.function, (*f)[0]);
    }
    for (MuscleSpec& m : out.muscles)
        for (PathPointSpec& p : m.path)
            if (const Vec3d* f = of(p.segment)) {
                p.location = times(p.location, *f);
                if (p.kind == PathPointKind::Moving)
                    for (int i = 0; i < 3; ++i) scaleFunction(p.moving[i], (*f)[i]);
            }
    for (MarkerSpec& m : out.markers)
        if (const Vec3d* f = of(m.segment)) m.location = times(m.location, *f);
    for (LandmarkSpec& l : out.landmarks)
        if (const Vec3d* f = of(l.segment)) l.location = times(l.location, *f);
    for (WrapSurfaceSpec& w : out.wrapSurfaces)
        if (const Vec3d* f = of(w.segment)) {
            const Vec3d a = axisScales(w.frame, *f);
            w.frame.translation = times(w.frame.translation, *f);
            switch (w.kind) {
                case WrapSurfaceKind::Cylinder:
                    w.radius *= 0.5 * (a[0] + a[1]);
                    w.length *= a[2];
                    break;
                case WrapSurfaceKind::Sphere: w.radius *= ((*f)[0] + (*f)[1] + (*f)[2]) / 3.0; break;
                case WrapSurfaceKind::Ellipsoid:
                    for (int i = 0; i < 3; ++i) w.dimensions[i] *= a[i];
                    break;
                case WrapSurfaceKind::Torus:
                    w.innerRadius *= 0.5 * (a[0] + a[1]);
                    w.outerRadius *= 0.5 * (a[0] + a[1]);
                    break;
            }
        }

    // Model::scale: masses (and inertias with them) brought to the subject's total.
    const double massBefore = totalMass(generic);
    if (subjectMass > 0.0) {
        const double mass = totalMass(out);
        if (mass > 0.0) {
            const double k = subjectMass / mass;
            for (SegmentSpec& s : out.segments) {
                s.mass *= k;
                for (double& v : s.inertia) v *= k;
            }
        }
    }

    // ActivationFiberLengthMuscle::extendPostScale: optimal fiber and tendon
    // slack lengths keep their share of the musculotendon length.
    const std::vector<double> after = defaultPoseLengths(out);
    for (size_t i = 0; i < out.muscles.size(); ++i) {
        if (!(before[i] > 0.0)) continue;
        const double ratio = after[i] / before[i];
        for (const char* key : {"optimal_fiber_length", "tendon_slack_length"}) {
            const auto it = out.muscles[i].parameters.find(key);
            if (it != out.muscles[i].parameters.end()) it->second *= ratio;
        }
    }
    if (report) {
        report->lengthBefore = before;
        report->lengthAfter = after;
        report->totalMassBefore = massBefore;
        report->totalMassAfter = totalMass(out);
    }
    return out;
}

}  // namespace sinew

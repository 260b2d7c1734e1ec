// Model: a ModelSpec built into a Simbody system, immutable after construction.
//
// Everything that changes per evaluation (pose, caches) lives in a workspace
// with its own SimTK::State (engine/path/geometry_workspace.h), so one Model can
// be evaluated by many threads at once. Simbody stays behind Model::Impl.
//
// Declared on the floor `model`, which builds its skeleton (model/skeleton.h);
// constructed by the assembly (engine/assembly/model.cpp), which attaches the
// paths and muscles of the floors above to that skeleton.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "math/scalar_function.h"
#include "spec/model_spec.h"

namespace sinew {

/// An independent (generalized) coordinate of the built model: one Simbody q.
struct ModelCoordinate {
    std::string name;
    MotionType motion = MotionType::Rotational;
    double defaultValue = 0.0;     ///< rad or m
    double rangeMin = 0.0, rangeMax = 0.0;  ///< rad or m
    bool clamped = true;
    bool locked = false;
    std::string joint;
};

class ExternalLoads;
class MuscleModel;
class MuscleModelFactory;

/// Finds the factory of the muscle model named by a MuscleSpec::model; throws
/// (a std::exception whose message names the known models) when there is none.
using MuscleModelLookup = std::function<const MuscleModelFactory&(const std::string& model)>;

struct ModelOptions {
    /// Create each muscle's force model (with `muscleModelFactory`) and add it to
    /// the system as a force element.
    bool muscleForces = false;
    /// Use every muscle's rigid-tendon variant.
    bool rigidTendon = false;
    /// Build for forward dynamics (implies muscleForces; engine/model/dynamics_elements.h,
    /// engine/assembly/path_point_events.h): gravity, each muscle's activation and
    /// (compliant tendon) fiber length as continuous states driven by `excitations`,
    /// the passive joint structures of ModelSpec::dynamics, and an event at each
    /// conditional path point's range ends.
    bool dynamics = false;
    /// With dynamics, muscles whose tendon slack length is below this many
    /// optimal fiber lengths get the rigid-tendon variant: such tendons stretch
    /// too little to matter (Zajac 1989; Millard et al. 2013 advise a rigid
    /// tendon below lTs/l0 = 1), and their stiff fiber-tendon dynamics (time
    /// constants down to 0.04 ms for Delp's pectineus, lTs = 1 mm) would set
    /// the integrator's step. 0: every tendon compliant.
    double rigidTendonBelowRatio = 0.0;
    /// Excitation u(t) in [0, 1] per muscle index; absent or null: 0.
    std::vector<std::shared_ptr<const ScalarFunction>> excitations;
    /// Independent coordinates driven as q(t) (rad or m), by name, with dynamics
    /// (locked coordinates are held at their defaults in any case).
    std::map<std::string, std::shared_ptr<const ScalarFunction>> prescribed;
    /// With dynamics: external loads applied over time (motion/external_loads.h,
    /// model/applied_loads.h). Null: none. A body the model lacks is a ModelError.
    std::shared_ptr<const ExternalLoads> externalLoads;
    /// Where muscle models come from, with muscleForces. Empty: the plugin
    /// registry's muscle models (PluginRegistry::muscleModel; the plugins must be
    /// loaded), chosen by the Model constructor, never by the builder steps.
    MuscleModelLookup muscleModelFactory;
};

class Model {
public:
    /// Validates and builds (engine/assembly/model.cpp). Throws ModelError
    /// naming the element on anything the builder cannot represent, or on a
    /// muscle model that `options.muscleModelFactory` does not know.
    explicit Model(ModelSpec spec, ModelOptions options = {});
    ~Model();
    Model(const Model&) = delete;
    Model& operator=(const Model&) = delete;

    const ModelSpec& spec() const;

    /// Independent coordinates, in Simbody q order. Dependent (coupled)
    /// coordinates are not among them: they are functions of these.
    const std::vector<ModelCoordinate>& coordinates() const;
    /// Index into coordinates(), or -1 if `name` is not an independent coordinate.
    int findCoordinate(const std::string& name) const;
    /// Index of the coordinate; throws ModelError if unknown or dependent.
    int coordinateIndex(const std::string& name) const;

    int numMuscles() const;
    const std::string& muscleName(int muscle) const;
    /// Index of the muscle (0 .. numMuscles()-1), or -1 if none has this name.
    int findMuscle(const std::string& name) const;
    /// Resolves a comma-separated list of muscle names, `group:NAME` and `all`,
    /// without duplicates, in model order. Throws ModelError for unknown names.
    std::vector<int> selectMuscles(const std::string& list) const;

    /// Default value of every independent coordinate.
    std::vector<double> defaultPose() const;
    /// Throws ModelError if a clamped coordinate of `pose` lies outside its range
    /// or a value is not finite ("unreachable pose").
    void checkPose(const std::vector<double>& pose) const;

    /// For each muscle, the coordinates whose moment arm is structurally non-zero.
    const std::vector<int>& spannedCoordinates(int muscle) const;

    /// True if built with ModelOptions::muscleForces.
    bool hasMuscleForces() const;
    /// The force model of a muscle; throws std::logic_error without muscleForces.
    const MuscleModel& muscleModel(int muscle) const;

    /// How a joint was mapped: "Weld", "Pin", "Gimbal", "SpatialFunction",
    /// "FunctionBased", "Slider", "Bushing", "Planar", "driven frame", or a
    /// kind followed by " (follows COORDINATE)" for a coupled joint with its own
    /// body (docs/architecture.md, coupled coordinates).
    std::string mobilizerKind(const std::string& joint) const;

    struct Impl;
    const Impl& impl() const { return *impl_; }
    /// For the in-place parameter setters only (muscle_parameters.h,
    /// path_parameters.h, joint_function_parameters.h): a change between
    /// evaluations, never while another thread evaluates this Model.
    Impl& updImpl() { return *impl_; }
    /// Incremented by every in-place parameter change: a workspace compares it
    /// with the value it realized its pose at.
    uint64_t parameterVersion() const;

private:
    std::unique_ptr<Impl> impl_;
};

/// Converts a value of a coordinate to the unit people read (degrees for
/// rotational coordinates, metres otherwise) and back.
double toDisplayUnits(MotionType motion, double si);
double fromDisplayUnits(MotionType motion, double display);
const char* displayUnit(MotionType motion);

/// True if the segment's inertia (about its mass center, in its axes) is one a
/// rigid body can have: finite, with principal moments that are >= 0 and each
/// at most the sum of the other two (triangle inequality), within a tolerance
/// of 1e-9 of the trace. Whatever the axes: Simbody re-expresses the inertia
/// in each mobilizer's frame and throws its own error there when a test fails.
/// A Model built for dynamics refuses a segment without one; otherwise the
/// segment is a point mass there, as kinematic and static analyses never use
/// inertia. Importers call it to warn at import, naming file, line and segment.
bool hasPhysicalInertia(const SegmentSpec& segment);

/// Why a segment's inertia is not physical, as a clause for a message, or ""
/// when it is: principal moments that break the triangle inequality, or an
/// inertia on a segment without mass.
std::string inertiaProblem(const SegmentSpec& segment);

/// The principal-moment test alone (the triangle inequality, in any frame).
bool hasPrincipalMomentsOfABody(const SegmentSpec& segment);

/// The principal moments of the segment's inertia, smallest first (Ixx Iyy Izz
/// Ixy Ixz Iyz in, any frame).
std::array<double, 3> principalMoments(const std::array<double, 6>& inertia);

/// For an inertia that breaks only the triangle inequality (principal moments
/// a <= b <= c, all >= 0, c > a + b): the inertia with the same principal axes
/// and the same largest moment c whose two smaller moments are each raised by
/// (c - a - b) / 2, so that c = a + b. Rotation about the largest axis (the toes'
/// pin of the gait2354 family, whose toes give 0 0 Izz) then has exactly the
/// file's inertia. `false` when a principal moment is negative (no nearby
/// physical inertia: the kinetic energy of a spin about that axis would be
/// negative) or a value is not finite; `out` is then unchanged.
bool raiseToTriangleInequality(const std::array<double, 6>& inertia, std::array<double, 6>& out);

}  // namespace sinew

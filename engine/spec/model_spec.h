// ModelSpec: the plain-data description of a musculoskeletal model.
//
// Importers (plugins/yaml, plugins/urdf, plugins/osim) fill a ModelSpec; the builder
// (engine/model) turns it into a Simbody system. Nothing here includes Simbody,
// so every tool and plugin can use it cheaply. Everything is in SI units:
// metres, kilograms, newtons, seconds, radians. Degrees appear only in files.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

namespace sinew {

using Vec3d = std::array<double, 3>;

/// Where an element came from, so that errors can name file and line.
struct SourceLocation {
    std::string file;  ///< path as given by the user, may be empty for models built in code
    int line = 0;      ///< 1-based line, 0 when unknown
};

/// A scalar function of one variable: joint motion, couplers, muscle curves.
enum class FunctionKind { Constant, Linear, Spline, Multiplier, PiecewiseLinear, Polynomial, NaturalSpline };
/// The model format's name of a kind: "constant", "piecewise_linear", ...
const char* functionKindName(FunctionKind kind);

struct FunctionSpec {
    FunctionKind kind = FunctionKind::Constant;
    double value = 0.0;                 ///< Constant: f(x) = value
    double slope = 1.0;                 ///< Linear:   f(x) = slope*x + intercept
    double intercept = 0.0;
    std::vector<double> x, y;           ///< Spline (OpenSim SimmSpline), PiecewiseLinear, NaturalSpline: knots, x strictly increasing
    int degree = 5;                     ///< NaturalSpline: odd, 1..7 (OpenSim GCVSpline's degree)
    std::vector<double> coefficients;   ///< Polynomial: highest power first, f(x) = c0 x^n + ... + cn (OpenSim's order)
    double scale = 1.0;                 ///< Multiplier: f(x) = scale * inner(x)
    std::vector<FunctionSpec> inner;    ///< Multiplier: exactly one element
    SourceLocation where;

    static FunctionSpec constant(double v);
    static FunctionSpec linear(double slope, double intercept);
    static FunctionSpec identity() { return linear(1.0, 0.0); }
    static FunctionSpec spline(std::vector<double> x, std::vector<double> y);
    static FunctionSpec multiplier(double scale, FunctionSpec inner);
    /// Straight lines between knots, extrapolated with the end pieces' slopes (OpenSim's PiecewiseLinearFunction).
    static FunctionSpec piecewiseLinear(std::vector<double> x, std::vector<double> y);
    static FunctionSpec polynomial(std::vector<double> coefficients);
    /// The interpolating natural spline of odd `degree` (OpenSim's GCVSpline at zero error variance).
    static FunctionSpec naturalSpline(int degree, std::vector<double> x, std::vector<double> y);
};

/// The physical dimension of a quantity, used to convert file units.
enum class MotionType { Rotational, Translational };

struct CoordinateSpec {
    std::string name;
    MotionType motion = MotionType::Rotational;
    double defaultValue = 0.0;          ///< rad or m
    double rangeMin = -3.141592653589793, rangeMax = 3.141592653589793;  ///< rad or m
    bool clamped = true;                ///< values outside [rangeMin, rangeMax] are refused
    bool locked = false;                ///< stays at defaultValue
    SourceLocation where;
};

/// A frame fixed on a body: origin (m) and body-fixed X-Y-Z Euler angles (rad),
/// R = Rx(o0)*Ry(o1)*Rz(o2), as in OpenSim.
struct FrameSpec {
    Vec3d translation{0, 0, 0};
    Vec3d orientation{0, 0, 0};
};

/// One of the six spatial functions of a joint (OpenSim's TransformAxis).
/// The function's argument is the named coordinate; empty `coordinate` means the
/// function is evaluated at 0 (it must then be a constant in practice).
struct TransformAxisSpec {
    Vec3d axis{1, 0, 0};                ///< need not be unit length; normalized when built
    std::string coordinate;             ///< empty: constant
    FunctionSpec function;              ///< value is an angle (rad) for rotations, a length (m) for translations
    SourceLocation where;
};

/// A joint between a parent and a child segment. Its motion X_FM is
/// R1*R2*R3 (successive body-fixed rotations about axes[0..2] by their functions)
/// and the translation sum_k f_{3+k} * unit(axis_{3+k}), expressed in F.
/// X_parent_child = X_PF * X_FM * inverse(X_BM).
struct JointSpec {
    std::string name;
    std::string parent;                 ///< segment name or "ground"
    std::string child;                  ///< segment name
    FrameSpec frameInParent;            ///< F in the parent
    FrameSpec frameInChild;             ///< M in the child
    std::vector<CoordinateSpec> coordinates;
    std::array<TransformAxisSpec, 6> transform;  ///< rotation1..3, translation1..3
    SourceLocation where;
};

/// A rigid segment (body). Inertia is about the mass center, in body axes:
/// {Ixx, Iyy, Izz, Ixy, Ixz, Iyz} in kg m^2.
struct SegmentSpec {
    std::string name;
    double mass = 0.0;                  ///< kg
    Vec3d massCenter{0, 0, 0};          ///< m, body frame
    std::array<double, 6> inertia{0, 0, 0, 0, 0, 0};
    std::vector<std::string> meshes;    ///< file names, searched in the model's geometry/ folder
    /// Scale factors of the segment's meshes along its axes (OpenSim's Mesh
    /// <scale_factors>): 1 1 1 for a generic model, the segment's factors once scaled.
    Vec3d meshScale{1, 1, 1};
    SourceLocation where;
};

/// dependent = function(independent): OpenSim's CoordinateCouplerConstraint
/// (its scale factor is expressed as a Multiplier function).
struct CouplingSpec {
    std::string name;
    std::string dependent;
    std::string independent;
    FunctionSpec function;
    SourceLocation where;
};

enum class PathPointKind { Fixed, Conditional, Moving };

/// One point of a musculotendon path.
/// - Fixed: `location` on `segment`.
/// - Conditional (Delp 1990 "wrapping point"): as Fixed, but in the path only
///   while `coordinate` lies in [rangeMin - 1e-5, rangeMax + 1e-5] (OpenSim's rule).
/// - Moving: location = (x(q), y(q), z(q)) on `segment`, q = `coordinate`
///   clamped to its range; `location` is ignored.
struct PathPointSpec {
    std::string name;
    PathPointKind kind = PathPointKind::Fixed;
    std::string segment;
    Vec3d location{0, 0, 0};            ///< m, segment frame
    std::string coordinate;             ///< Conditional and Moving
    double rangeMin = 0.0, rangeMax = 0.0;  ///< Conditional: rad or m, like the coordinate
    std::array<FunctionSpec, 3> moving; ///< Moving: x, y, z (m) as functions of the coordinate
    SourceLocation where;
};

/// A wrap surface fixed on a segment (OpenSim's WrapCylinder, WrapSphere,
/// WrapEllipsoid, WrapTorus). Its frame W on the segment: a cylinder's axis is
/// W's z, centred at W's origin; a sphere and an ellipsoid (axes along W's) are
/// centred there; a torus lies round W's z, its centre circle in W's x-y plane.
enum class WrapSurfaceKind { Cylinder, Sphere, Ellipsoid, Torus };
struct WrapSurfaceSpec {
    std::string name;
    WrapSurfaceKind kind = WrapSurfaceKind::Cylinder;
    std::string segment;
    FrameSpec frame;                    ///< W in the segment (m, rad body-fixed X-Y-Z)
    double radius = 0.0;                ///< m (cylinder, sphere)
    double length = 0.0;                ///< m, cylinder only: extent along z, centred
    Vec3d dimensions{0, 0, 0};          ///< m, ellipsoid only: semi-axes along W's x, y, z
    double innerRadius = 0.0;           ///< m, torus only: the tube's radius
    double outerRadius = 0.0;           ///< m, torus only: the centre circle's radius (> innerRadius)
    /// "all", or the half-space of W the path must wrap over: "+x", "-x", "+y", "-y", "+z", "-z".
    std::string quadrant = "all";
    bool active = true;
    SourceLocation where;
};

/// A muscle's use of a wrap surface (OpenSim's PathWrap): the surface may bend
/// the path between consecutive points whose 1-based indices lie in
/// [rangeBegin, rangeEnd] (-1: from the first / to the last point).
struct PathWrapSpec {
    std::string surface;
    int rangeBegin = -1, rangeEnd = -1;
    SourceLocation where;
};

/// A muscle curve: either a reference to a named curve of the model (`ref`
/// non-empty; `function` then holds the resolved copy) or an inline function.
struct MuscleCurveSpec {
    std::string ref;
    FunctionSpec function;
};

/// A musculotendon actuator. Parameters are in SI (N, m, rad, s); the names are
/// the known ones listed by knownMuscleParameters().
struct MuscleSpec {
    std::string name;
    std::string model = "zajac";        ///< muscle-model plugin name
    bool rigidTendon = false;           ///< use the model's rigid-tendon variant (lT = lTs)
    std::map<std::string, double> parameters;
    std::map<std::string, MuscleCurveSpec> curves;  ///< e.g. "active_force_length"
    std::vector<PathPointSpec> path;
    std::vector<PathWrapSpec> wraps;    ///< applied in order, after the points
    SourceLocation where;
    std::map<std::string, SourceLocation> parameterWhere;  ///< line of each parameter, when read from a file

    double parameter(const std::string& key, double fallback) const;
};

struct LandmarkSpec {
    std::string name;
    std::string segment;
    Vec3d location{0, 0, 0};            ///< m, segment frame
    SourceLocation where;
};

/// A motion-capture marker on a segment, as OpenSim's Marker: what inverse
/// kinematics fits to a marker file (.trc) and scaling measures between.
/// Unlike a landmark (an anatomical site that surgery plans name), a marker's
/// place is a guess that marker placement may move, unless it is `fixed`
/// (OpenSim's <fixed>: "do not move when placing markers").
struct MarkerSpec {
    std::string name;
    std::string segment;
    Vec3d location{0, 0, 0};            ///< m, segment frame
    bool fixed = false;
    SourceLocation where;
};

struct MuscleGroupSpec {
    std::string name;
    std::vector<std::string> muscles;
    SourceLocation where;
};

struct NamedCurveSpec {
    std::string name;
    FunctionSpec function;
    SourceLocation where;
};

/// Passive joint structures for forward dynamics, applied to every rotational
/// independent coordinate with a clamped range. Beyond the range end q_max by
/// d = q - q_max > 0 the moment is -K (exp(d / theta) - 1), and symmetrically
/// below q_min: an exponential spring that starts at zero moment and stiffness
/// K / theta at the range end (as OpenSim's CoordinateLimitForce, with
/// Anderson & Pandy's exponential form). Damping -c dq/dt acts everywhere.
struct DynamicsSpec {
    double jointLimitStiffness = 1.0;                         ///< K (N m)
    double jointLimitTransition = 5.0 * 3.141592653589793 / 180.0;  ///< theta (rad)
    double jointDamping = 0.0;                                ///< c (N m s / rad)
    SourceLocation where;
};

struct ModelSpec {
    std::string name;
    std::string credits;
    std::string sourceFile;             ///< file it was read from, for relative mesh paths
    Vec3d gravity{0, -9.80665, 0};      ///< m/s^2, in ground
    std::vector<SegmentSpec> segments;
    std::vector<JointSpec> joints;
    std::vector<CouplingSpec> couplings;
    std::vector<NamedCurveSpec> curves;
    std::vector<MuscleSpec> muscles;
    std::vector<LandmarkSpec> landmarks;
    std::vector<MarkerSpec> markers;
    std::vector<MuscleGroupSpec> groups;
    DynamicsSpec dynamics;
    std::vector<WrapSurfaceSpec> wrapSurfaces;
    /// What an importer read but could not carry over, one line each (for
    /// example wrap surfaces an .osim file gives its muscles); not saved.
    std::vector<std::string> importWarnings;

    /// The element with this name, or nullptr (find: cheap, never throws).
    const SegmentSpec* findSegment(const std::string& name) const;
    const MuscleSpec* findMuscle(const std::string& name) const;
    const WrapSurfaceSpec* findWrapSurface(const std::string& name) const;
    const MarkerSpec* findMarker(const std::string& name) const;
    /// The coordinate with this name in any joint, or nullptr.
    const CoordinateSpec* findCoordinate(const std::string& name) const;
};

/// Joints that move a segment which, with everything below it, has no mass:
/// forward dynamics of them is undefined (Simbody's accelerations come out NaN).
/// Left out: joints without coordinates or with every coordinate locked, and a
/// massless leaf whose coordinates all follow couplings (a driven frame, as the
/// patella: the builder gives it no body).
std::vector<const JointSpec*> masslessMovingJoints(const ModelSpec& spec);

/// A muscle parameter Sinew knows, and its dimension (for file units and checks).
enum class ParameterDimension { Force, Length, Angle, Time, PerTime, Dimensionless };
struct MuscleParameterInfo {
    const char* name;
    ParameterDimension dimension;
    bool mustBePositive;                ///< > 0 (else >= 0, unless mayBeNegative)
    const char* description;
    bool mayBeNegative = false;         ///< any finite value (an offset, e.g. a strain where a curve starts)
};
/// max_isometric_force, optimal_fiber_length, tendon_slack_length, pennation_angle, ...
const std::vector<MuscleParameterInfo>& knownMuscleParameters();
/// The parameter with this name, or nullptr.
const MuscleParameterInfo* findMuscleParameter(const std::string& name);

}  // namespace sinew

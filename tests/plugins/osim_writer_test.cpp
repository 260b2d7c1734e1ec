// The .osim writer (plugins/osim/osim_writer.cpp, docs/osim.md "Writing .osim"):
// write -> read back with Sinew's own importer gives the same musculotendon
// lengths and moment arms (to 1e-12 m at 200 random poses within the
// coordinate ranges) for models/delp1990 and every reference .osim; the
// written file uses only element paths OpenSim's own 4.x files use; a model
// OpenSim cannot hold is an error naming the element, with no file left.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <dirent.h>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

#include "model/model.h"
#include "path/geometry_workspace.h"
#include "plugin/registry.h"
#include "spec/model_error.h"
#include "support/plugins.h"

namespace sinew {
namespace {

std::string tempPath(const std::string& name) {
    const char* tmp = std::getenv("TMPDIR");
    return std::string(tmp && *tmp ? tmp : "/tmp") + "/sinew_osimw_" + std::to_string(::getpid()) + "_" + name;
}

std::string readText(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// Every element path ("OpenSimDocument/Model/BodySet/objects/Body/mass") in an
// XML text; comments and the declaration skipped. OpenSim's files are plain
// enough for this (no CDATA, no '>' inside attribute values).
std::set<std::string> elementPaths(const std::string& xml) {
    std::set<std::string> out;
    std::vector<std::string> stack;
    size_t i = 0;
    while ((i = xml.find('<', i)) != std::string::npos) {
        if (xml.compare(i, 4, "<!--") == 0) {
            i = xml.find("-->", i);
            if (i == std::string::npos) break;
            continue;
        }
        const size_t end = xml.find('>', i);
        if (end == std::string::npos) break;
        const std::string tag = xml.substr(i + 1, end - i - 1);
        i = end + 1;
        if (tag.empty() || tag[0] == '?' || tag[0] == '!') continue;
        if (tag[0] == '/') {
            if (!stack.empty()) stack.pop_back();
            continue;
        }
        const size_t nameEnd = tag.find_first_of(" \t\r\n/");
        stack.push_back(tag.substr(0, nameEnd));
        std::string path;
        for (const auto& s : stack) path += (path.empty() ? "" : "/") + s;
        out.insert(path);
        if (tag.back() == '/') stack.pop_back();
    }
    return out;
}

// A muscle's GeometryPath is its base class's (OpenSim's PathActuator), the
// same whatever the muscle's class: "ForceSet/objects/Thelen2003Muscle/
// GeometryPath/..." and the Millard one compare as "ForceSet/objects/*/GeometryPath/...".
std::set<std::string> anyMuscleClass(const std::set<std::string>& paths) {
    std::set<std::string> out;
    const std::string set = "OpenSimDocument/Model/ForceSet/objects/";
    for (const std::string& p : paths) {
        const size_t path = p.find("/GeometryPath");
        if (p.compare(0, set.size(), set) == 0 && path != std::string::npos && p.find('/', set.size()) == path)
            out.insert(set + "*" + p.substr(path));
        else
            out.insert(p);
    }
    return out;
}

std::vector<std::string> referenceModels(const std::string& dir) {
    std::vector<std::string> out;
    if (DIR* d = ::opendir(dir.c_str())) {
        while (dirent* e = ::readdir(d)) {
            const std::string name = e->d_name;
            if (name.size() > 5 && name.substr(name.size() - 5) == ".osim") out.push_back(dir + "/" + name);
        }
        ::closedir(d);
    }
    std::sort(out.begin(), out.end());
    return out;
}

ModelSpec quietRead(const std::string& path) {
    ImportOptions options;
    options.warning = [](const std::string&) {};
    return readModelFile(path, options);
}

struct RoundTrip {
    double maxLength = 0, maxMomentArm = 0;
    long values = 0;
    size_t bytes = 0;
    double firstWriteMs = 0, writeMs = 0;
};

// Writes `spec`, reads it back, and compares lengths and moment arms of every
// muscle about every independent coordinate at `poses` random poses.
RoundTrip roundTrip(const ModelSpec& spec, const std::string& name, int poses) {
    const std::string file = tempPath(name + ".osim");
    RoundTrip r;
    const auto t0 = std::chrono::steady_clock::now();
    writeModelFile(spec, file);
    const auto t1 = std::chrono::steady_clock::now();
    writeModelFile(spec, file);  // again: the Delp 1990 curve fit is kept from the first
    r.firstWriteMs = std::chrono::duration<double, std::milli>(t1 - t0).count();
    r.writeMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
    r.bytes = readText(file).size();
    const ModelSpec back = quietRead(file);
    std::remove(file.c_str());
    const Model a(spec), b(back);
    EXPECT_EQ(a.numMuscles(), b.numMuscles()) << name;
    EXPECT_EQ(a.coordinates().size(), b.coordinates().size()) << name;
    if (a.numMuscles() != b.numMuscles() || a.coordinates().size() != b.coordinates().size()) return r;
    const auto& coords = a.coordinates();
    const size_t nc = coords.size();
    std::vector<int> inB(nc);
    for (size_t c = 0; c < nc; ++c) {
        inB[c] = b.findCoordinate(coords[c].name);
        EXPECT_GE(inB[c], 0) << name << ": coordinate " << coords[c].name << " not read back";
        if (inB[c] < 0) return r;
    }
    for (int m = 0; m < a.numMuscles(); ++m) EXPECT_EQ(a.muscleName(m), b.muscleName(m)) << name;
    // Muscles of the OpenSim classes Sinew reproduces come back with every parameter
    // (zajac muscles come back as millard2012, with their own parameters and fitted curves).
    for (size_t m = 0; m < spec.muscles.size() && m < back.muscles.size(); ++m) {
        const MuscleSpec &x = spec.muscles[m], &y = back.muscles[m];
        EXPECT_EQ(x.rigidTendon, y.rigidTendon) << name << " " << x.name;
        if (x.model == "zajac") continue;
        EXPECT_EQ(x.model, y.model) << name << " " << x.name;
        EXPECT_EQ(x.parameters, y.parameters) << name << " " << x.name;
    }
    GeometryWorkspace wa(a), wb(b);
    std::mt19937 rng(15);
    std::vector<double> qa(nc), qb(nc), ra(nc), rb(nc);
    for (int p = 0; p < poses; ++p) {
        for (size_t c = 0; c < nc; ++c) {
            std::uniform_real_distribution<double> d(coords[c].rangeMin, coords[c].rangeMax);
            qa[c] = coords[c].locked ? coords[c].defaultValue : d(rng);
            qb[inB[c]] = qa[c];
        }
        wa.setPose(qa);
        wb.setPose(qb);
        for (int m = 0; m < a.numMuscles(); ++m) {
            const double la = wa.lengthAndMomentArms(m, ra.data()), lb = wb.lengthAndMomentArms(m, rb.data());
            r.maxLength = std::max(r.maxLength, std::fabs(la - lb));
            for (size_t c = 0; c < nc; ++c) r.maxMomentArm = std::max(r.maxMomentArm, std::fabs(ra[c] - rb[inB[c]]));
            r.values += 1 + static_cast<long>(nc);
        }
    }
    return r;
}

void expectRoundTrip(const ModelSpec& spec, const std::string& name) {
    const RoundTrip r = roundTrip(spec, name, 200);
    std::printf("%-34s %8zu bytes, written in %7.2f ms (first time %7.2f ms); %ld values, max |dL| %.3g m, "
                "max |dr| %.3g m\n",
                name.c_str(), r.bytes, r.writeMs, r.firstWriteMs, r.values, r.maxLength, r.maxMomentArm);
    EXPECT_LE(r.maxLength, 1e-12) << name;
    EXPECT_LE(r.maxMomentArm, 1e-12) << name;
}

TEST(OsimWriter, Delp1990RoundTripsLengthsAndMomentArms) {
    test::loadBuildPlugins();
    expectRoundTrip(test::delp1990Spec(), "delp1990");
}

// OpenSim refuses collinear CustomJoint axes even where they move nothing: an
// unused axis is turned aside, and the motion stays the same.
TEST(OsimWriter, CollinearUnusedAxesAreMadeIndependent) {
    test::loadBuildPlugins();
    ModelSpec spec = test::delp1990Spec();
    JointSpec* knee = nullptr;
    for (JointSpec& j : spec.joints)
        if (j.name == "knee_r") knee = &j;
    ASSERT_NE(knee, nullptr);
    ASSERT_TRUE(knee->transform[1].coordinate.empty());
    knee->transform[1].axis = knee->transform[0].axis;  // rotation2 along rotation1's axis, angle 0
    const std::string file = tempPath("collinear.osim");
    writeModelFile(spec, file);
    const ModelSpec back = quietRead(file);
    std::remove(file.c_str());
    const JointSpec* written = nullptr;
    for (const JointSpec& j : back.joints)
        if (j.name == "knee_r") written = &j;
    ASSERT_NE(written, nullptr);
    const Vec3d a = written->transform[0].axis, b = written->transform[1].axis;
    const Vec3d c{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    EXPECT_GT(std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]), 0.5);
    expectRoundTrip(spec, "delp1990 with a collinear unused axis");
}

// Every function kind Sinew holds has its OpenSim class: the patella couplers'
// splines as a natural (GCV) spline, a piecewise-linear function and a scaled
// polynomial, round trip to the same lengths and moment arms.
TEST(OsimWriter, EveryFunctionKindRoundTrips) {
    test::loadBuildPlugins();
    ModelSpec spec = test::delp1990Spec();
    ASSERT_GE(spec.couplings.size(), 3u);
    const FunctionSpec& a = spec.couplings[0].function;
    ASSERT_EQ(a.kind, FunctionKind::Spline);
    spec.couplings[0].function = FunctionSpec::naturalSpline(3, a.x, a.y);
    const FunctionSpec b = spec.couplings[1].function;
    spec.couplings[1].function = FunctionSpec::piecewiseLinear(b.x, b.y);
    // The third: its value at the knee's ends kept by a line through them, scaled by 1 (a MultiplierFunction).
    const FunctionSpec c = spec.couplings[2].function;
    const double slope = (c.y.back() - c.y.front()) / (c.x.back() - c.x.front());
    spec.couplings[2].function =
        FunctionSpec::multiplier(1.0, FunctionSpec::polynomial({slope, c.y.front() - slope * c.x.front()}));
    const std::string file = tempPath("functions.osim");
    writeModelFile(spec, file);
    const std::string xml = readText(file);
    std::remove(file.c_str());
    for (const char* tag : {"<GCVSpline>", "<PiecewiseLinearFunction>", "<MultiplierFunction>", "<PolynomialFunction>"})
        EXPECT_NE(xml.find(tag), std::string::npos) << tag;
    expectRoundTrip(spec, "delp1990 with every function kind");
}

// A URDF skeleton with a muscle overlay (fixed joints become WeldJoints).
TEST(OsimWriter, UrdfLegRoundTripsLengthsAndMomentArms) {
    test::loadBuildPlugins();
    ModelSpec spec;
    try {
        spec = quietRead(test::shippedModel("urdf_leg"));
    } catch (const PluginError& e) {
        GTEST_SKIP() << "no URDF importer in this build: " << e.what();
    }
    expectRoundTrip(spec, "urdf_leg");
}

TEST(OsimWriter, ReferenceModelsRoundTripLengthsAndMomentArms) {
    test::loadBuildPlugins();
    std::string dir;
    if (!test::referenceDir("osim-models", dir)) GTEST_SKIP() << "no reference folder " << dir;
    const auto files = referenceModels(dir);
    ASSERT_FALSE(files.empty()) << dir;
    for (const std::string& f : files) {
        SCOPED_TRACE(f);
        expectRoundTrip(quietRead(f), f.substr(f.find_last_of('/') + 1));
    }
}

// The reference folder's other OpenSim files (none if it is absent).
std::vector<std::string> otherReferenceModels() {
    std::vector<std::string> files;
    std::string outputs, pipeline;
    if (test::referenceDir("opensim-outputs", outputs))
        for (const char* sub : {"bothlegs_plotter", "gait1018_lengths"})
            for (const std::string& f : referenceModels(outputs + "/" + sub)) files.push_back(f);
    if (test::referenceDir("opensim-pipelines/gait2354", pipeline))
        for (const char* sub : {"", "/OutputReference", "/OpenSim46"})
            for (const std::string& f : referenceModels(pipeline + sub)) files.push_back(f);
    return files;
}

// The other OpenSim files of the reference folder: BothLegs (document 20303)
// and gait1018 (30000), read in the old layout and written in the new; the
// gait2354 pipeline's generic, scaled and marker-placed models (4.0 and 4.6,
// with markers).
TEST(OsimWriter, OlderLayoutsAndScaledModelsRoundTrip) {
    test::loadBuildPlugins();
    const std::vector<std::string> files = otherReferenceModels();
    if (files.empty()) GTEST_SKIP() << "no reference folders opensim-outputs and opensim-pipelines/gait2354";
    for (const std::string& f : files) {
        SCOPED_TRACE(f);
        expectRoundTrip(quietRead(f), f.substr(f.find_last_of('/') + 1));
    }
}

// What the written file says round-trips too: markers, landmarks, groups,
// coordinates' flags and the muscles' parameters.
TEST(OsimWriter, Delp1990KeepsMarkersLandmarksGroupsAndCoordinates) {
    test::loadBuildPlugins();
    ModelSpec spec = test::delp1990Spec();
    // Markers on two segments, one fixed (whatever the shipped model has besides).
    spec.markers.push_back({"Test.Pelvis", "pelvis", {0.0128, -0.0007, 0.1237}, false, {}});
    spec.markers.push_back({"Test.Knee", "femur_r", {0.0, -0.404, 0.05}, true, {}});
    const std::string file = tempPath("delp_items.osim");
    writeModelFile(spec, file);
    const ModelSpec back = quietRead(file);
    std::remove(file.c_str());
    ASSERT_EQ(spec.markers.size(), back.markers.size());
    for (size_t i = 0; i < spec.markers.size(); ++i) {
        EXPECT_EQ(spec.markers[i].name, back.markers[i].name);
        EXPECT_EQ(spec.markers[i].segment, back.markers[i].segment);
        EXPECT_EQ(spec.markers[i].location, back.markers[i].location);
        EXPECT_EQ(spec.markers[i].fixed, back.markers[i].fixed);
    }
    ASSERT_EQ(spec.landmarks.size(), back.landmarks.size());
    // Written body by body: the same landmarks, perhaps in another order.
    for (const LandmarkSpec& l : spec.landmarks) {
        const auto it = std::find_if(back.landmarks.begin(), back.landmarks.end(),
                                     [&](const LandmarkSpec& b) { return b.name == l.name; });
        ASSERT_NE(it, back.landmarks.end()) << l.name;
        EXPECT_EQ(l.segment, it->segment);
        EXPECT_EQ(l.location, it->location);
    }
    ASSERT_EQ(spec.groups.size(), back.groups.size());
    for (size_t i = 0; i < spec.groups.size(); ++i) EXPECT_EQ(spec.groups[i].muscles, back.groups[i].muscles);
    for (const JointSpec& j : spec.joints)
        for (const CoordinateSpec& c : j.coordinates) {
            const CoordinateSpec* d = back.findCoordinate(c.name);
            ASSERT_NE(d, nullptr) << c.name;
            EXPECT_EQ(c.rangeMin, d->rangeMin);
            EXPECT_EQ(c.rangeMax, d->rangeMax);
            EXPECT_EQ(c.defaultValue, d->defaultValue);
            EXPECT_EQ(c.clamped, d->clamped);
            EXPECT_EQ(c.locked, d->locked);
            EXPECT_EQ(c.motion, d->motion);
        }
    // Delp 1990 (zajac) muscles become Millard2012EquilibriumMuscles with their own parameters.
    for (size_t i = 0; i < spec.muscles.size(); ++i) {
        EXPECT_EQ(back.muscles[i].model, "millard2012");
        for (const char* key : {"max_isometric_force", "optimal_fiber_length", "tendon_slack_length", "pennation_angle"})
            EXPECT_EQ(spec.muscles[i].parameter(key, -1), back.muscles[i].parameter(key, -2)) << key;
    }
}

// The fitted Millard curves give nearly the Delp 1990 muscle's isometric force:
// at the same musculotendon lengths (the fiber from 0.5 to 1.5 l0 at full
// activation, and passive stretch), OpenSim's Millard muscle as Sinew's
// millard2012 model computes it is within 0.08 F0 from 0.5 to 1.5 l0.
TEST(OsimWriter, Delp1990MusclesAsMillardKeepTheirIsometricForce) {
    test::loadBuildPlugins();
    const ModelSpec& spec = test::delp1990Spec();
    const std::string file = tempPath("delp_force.osim");
    writeModelFile(spec, file);
    const ModelSpec back = quietRead(file);
    std::remove(file.c_str());
    const auto& registry = PluginRegistry::instance();
    double worst = 0;
    std::string where;
    for (size_t i = 0; i < spec.muscles.size(); ++i) {
        const MuscleSpec& m = spec.muscles[i];
        const auto zajac = registry.muscleModel(m.model).create(m, false);
        const auto millard = registry.muscleModel(back.muscles[i].model).create(back.muscles[i], false);
        const double l0 = m.parameter("optimal_fiber_length", 0), lts = m.parameter("tendon_slack_length", 0);
        const double f0 = m.parameter("max_isometric_force", 0), alpha = m.parameter("pennation_angle", 0);
        for (double x = 0.5; x <= 1.5 + 1e-9; x += 0.05)
            for (double a : {0.0, 1.0}) {
                if (a == 0.0 && x < 1.0) continue;
                // A musculotendon length that puts the Delp fiber near x l0.
                const double lmt = lts * 1.02 + x * l0 * std::cos(alpha);
                const double d = std::fabs(zajac->equilibrium(lmt, a).tendonForce - millard->equilibrium(lmt, a).tendonForce) / f0;
                if (d > worst) {
                    worst = d;
                    where = m.name + " at l/l0 " + std::to_string(x) + " a " + std::to_string(a);
                }
            }
    }
    std::printf("Delp 1990 muscles as Millard2012EquilibriumMuscle: max |F_millard - F_delp| / F0 = %.4f (%s)\n",
                worst, where.c_str());
    // Measured: 0.0748 (flex_dig_r at 1.3 l0), docs/osim.md.
    EXPECT_LT(worst, 0.08) << where;
}

TEST(OsimWriter, WrittenFilesUseOnlyElementPathsOfOpenSim4Files) {
    test::loadBuildPlugins();
    std::string dir;
    if (!test::referenceDir("osim-models", dir)) GTEST_SKIP() << "no reference folder " << dir;
    // Every 4.x document of the reference folder: the opensim-models files and
    // those OpenSim 4.6 itself wrote (the gait2354 pipeline's scaled models, whose
    // MovingPathPoints hold MultiplierFunctions as a scaled model's do).
    std::set<std::string> known;
    std::vector<std::string> references = referenceModels(dir);
    for (const std::string& f : otherReferenceModels()) references.push_back(f);
    for (const std::string& f : references) {
        const std::string text = readText(f);
        if (text.find("Version=\"4") == std::string::npos) continue;  // 4.x documents only (40000 and on)
        const auto paths = anyMuscleClass(elementPaths(text));
        known.insert(paths.begin(), paths.end());
    }
    ASSERT_GT(known.size(), 100u);
    // Properties OpenSim 4 declares that no reference file happens to write
    // (optional curve properties: FiberForceLengthCurve.h, TendonForceLengthCurve.h
    // OpenSim_DECLARE_OPTIONAL_PROPERTY), written for the fitted Delp 1990 curves.
    const std::string muscle = "OpenSimDocument/Model/ForceSet/objects/Millard2012EquilibriumMuscle/";
    for (const char* p : {"FiberForceLengthCurve/stiffness_at_low_force", "FiberForceLengthCurve/stiffness_at_one_norm_force",
                          "FiberForceLengthCurve/curviness", "TendonForceLengthCurve/strain_at_one_norm_force"})
        known.insert(muscle + p);
    std::vector<std::pair<std::string, ModelSpec>> models = {{"delp1990", test::delp1990Spec()}};
    for (const std::string& f : referenceModels(dir)) models.push_back({f, quietRead(f)});
    for (const std::string& f : otherReferenceModels()) models.push_back({f, quietRead(f)});
    for (const auto& [name, spec] : models) {
        const std::string file = tempPath("paths.osim");
        writeModelFile(spec, file);
        const std::string text = readText(file);
        std::remove(file.c_str());
        EXPECT_NE(text.find("<OpenSimDocument Version=\"40000\">"), std::string::npos) << name;
        int unknown = 0;
        for (const std::string& p : anyMuscleClass(elementPaths(text)))
            if (!known.count(p)) {
                ADD_FAILURE() << name << ": element path not in any OpenSim 4.x reference file: " << p;
                if (++unknown > 10) break;
            }
    }
}

// A model OpenSim cannot hold is refused, naming the element, and leaves no file.
TEST(OsimWriter, UnwritableModelIsAnErrorNamingTheElementAndWritesNothing) {
    test::loadBuildPlugins();
    ModelSpec spec = test::delp1990Spec();
    spec.muscles[0].parameters["made_up_parameter"] = 1.0;
    spec.muscles[1].model = "thelen2003";
    spec.muscles[1].curves.clear();
    spec.muscles[1].rigidTendon = true;
    for (JointSpec& j : spec.joints) {
        if (j.name == "hip_r") j.transform[1].axis = j.transform[0].axis;  // two turning axes in one line
        if (j.name == "knee_r") j.coordinates[0].motion = MotionType::Translational;  // its axis turns
        if (j.name == "ankle_r") {
            CoordinateSpec spare;  // moves nothing
            spare.name = "spare_r";
            j.coordinates.push_back(spare);
        }
    }
    MarkerSpec badName;
    badName.name = "R ASIS";  // OpenSim 4 refuses white space in component names
    badName.segment = "pelvis";
    spec.markers.push_back(badName);
    const std::string file = tempPath("refused.osim");
    std::remove(file.c_str());
    try {
        writeModelFile(spec, file);
        FAIL() << "expected a ModelError";
    } catch (const ModelError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("muscle '" + spec.muscles[0].name + "'"), std::string::npos) << what;
        EXPECT_NE(what.find("made_up_parameter"), std::string::npos) << what;
        EXPECT_NE(what.find("muscle '" + spec.muscles[1].name + "'"), std::string::npos) << what;
        EXPECT_NE(what.find("rigid-tendon"), std::string::npos) << what;
        EXPECT_NE(what.find("marker 'R ASIS'"), std::string::npos) << what;
        EXPECT_NE(what.find("coordinate 'knee_angle_r': cannot be written as OpenSim .osim: its motion is translational"),
                  std::string::npos) << what;
        EXPECT_NE(what.find("coordinate 'spare_r': cannot be written as OpenSim .osim: no TransformAxis of joint 'ankle_r'"),
                  std::string::npos) << what;
        EXPECT_NE(what.find("joint 'hip_r': cannot be written as OpenSim .osim: rotation1 and rotation2 have collinear"),
                  std::string::npos) << what;
    }
    struct stat st;
    EXPECT_NE(::stat(file.c_str(), &st), 0) << "a refused model left " << file;
}

}  // namespace
}  // namespace sinew

// sinew simulate MODEL --duration T [drivers] --out DIR: forward dynamics with
// excited muscles and prescribed coordinates; OpenSim-readable .sto results.
#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <set>
#include <stdexcept>

#include "common.h"
#include "motion/external_loads.h"
#include "motion/motion_file.h"
#include "simulation/excitation.h"
#include "simulation/simulation.h"
#include "spec/model_error.h"
#include "util/atomic_file.h"
#include "util/model_path.h"

namespace sinew {

namespace {
struct SimulateOptions {
    std::string model, out, excitationFile, prescribe, externalLoads, integrator = "rk-merson";
    double duration = 0.0, accuracy = 1e-4, reportInterval = 0.01, maxWallTime = 600.0, rigidBelow = 1.0;
    std::vector<std::string> excite, set, speed;
    bool rigidTendon = false;
    ModelSource source;
};

const SourceLocation kCommandLine{"command line", 0};

std::pair<std::string, std::string> assignment(const std::string& item, const char* option) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
        throw ModelError(kCommandLine, option, "expected NAME=VALUE, got '" + item + "'");
    return {item.substr(0, eq), item.substr(eq + 1)};
}

std::string numberText(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

double numberOf(const std::string& text, const std::string& what) {
    size_t used = 0;
    double v = 0;
    try {
        v = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != text.size() || !std::isfinite(v)) throw ModelError(kCommandLine, what, "'" + text + "' is not a number");
    return v;
}

// Coordinate values in display units (degrees for rotations) to SI.
std::map<std::string, double> coordinateValues(const Model& model, const std::vector<std::string>& items,
                                               const char* option) {
    std::map<std::string, double> out;
    for (const auto& item : items) {
        const auto [name, text] = assignment(item, option);
        const int c = model.coordinateIndex(name);
        out[name] = fromDisplayUnits(model.coordinates()[c].motion, numberOf(text, std::string(option) + " " + name));
    }
    return out;
}

// --excite TARGET=SPEC, TARGET a muscle, an actuator, group:NAME or all (every
// muscle and actuator); later items win. Muscles take [0, 1], an actuator its
// [min_control, max_control].
void addExcitations(const Model& model, const std::vector<std::string>& items, SimulationOptions& options) {
    const ModelSpec& spec = model.spec();
    for (const auto& item : items) {
        const auto [target, text] = assignment(item, "--excite");
        const auto parsed = [&](double lo, double hi) {
            try {
                return parseControl(text, lo, hi);
            } catch (const ModelError& e) {
                throw ModelError(kCommandLine, "--excite " + target, e.what());
            }
        };
        std::vector<const ActuatorSpec*> actuators;
        if (target == "all")
            for (const auto& a : spec.actuators) actuators.push_back(&a);
        else if (const ActuatorSpec* a = spec.findActuator(target))
            actuators.push_back(a);
        const bool single = target != "all" && target.find(',') == std::string::npos && target.rfind("group:", 0) != 0;
        if (single && actuators.empty() && model.findMuscle(target) < 0)
            throw ModelError(kCommandLine, "--excite " + target,
                             "'" + target + "' is neither a muscle nor an actuator of the model");
        for (const ActuatorSpec* a : actuators) options.excitations[a->name] = parsed(a->minControl, a->maxControl);
        // `all` on a model of actuators only selects no muscle, which is fine.
        if (!actuators.empty() && (target != "all" || model.numMuscles() == 0)) continue;
        const std::vector<int> muscles = model.selectMuscles(target);
        if (muscles.empty()) continue;
        const std::shared_ptr<const ScalarFunction> u = parsed(0.0, 1.0);
        for (int m : muscles) options.excitations[model.muscleName(m)] = u;
    }
}

// Excitations over time: a column per muscle (plain name or /forceset/NAME...).
void readExcitationFile(const Model& model, const std::string& path, SimulationOptions& options) {
    const MotionTable t = readMotion(path);
    for (size_t j = 0; j < t.labels.size(); ++j) {
        std::string name = t.labels[j];
        if (name.rfind("/forceset/", 0) == 0) name = name.substr(10, name.find('/', 10) - 10);
        const ActuatorSpec* actuator = model.spec().findActuator(name);
        if (model.findMuscle(name) < 0 && !actuator)
            throw ModelError(SourceLocation{path, t.labelLine}, "column '" + t.labels[j] + "'",
                             "is neither a muscle nor an actuator of the model");
        // A muscle's excitation lies in [0, 1], an actuator's control in its [min_control, max_control].
        const double lo = actuator ? actuator->minControl : 0.0, hi = actuator ? actuator->maxControl : 1.0;
        std::vector<double> u;
        for (size_t i = 0; i < t.rows.size(); ++i) {
            const double v = t.rows[i][j];
            if (!(v >= lo && v <= hi) || !std::isfinite(v))
                throw ModelError(SourceLocation{path, t.lines[i]}, "column '" + t.labels[j] + "'",
                                 std::string(actuator ? "controls" : "excitations") + " must lie in [" +
                                     numberText(lo) + ", " + numberText(hi) + "], got " + numberText(v) +
                                     " at time " + numberText(t.time[i]) + " s");
            u.push_back(v);
        }
        options.excitations[name] = piecewiseLinear(t.time, u);
    }
}

// --prescribe FILE: every column that is an independent coordinate becomes
// q(t), a SimmSpline through the frames (continuous velocity and acceleration).
std::vector<std::string> readPrescription(const Model& model, const std::string& path, double duration,
                                          SimulationOptions& options) {
    const MotionTable t = readMotion(path);
    if (t.time.size() < 2)
        throw ModelError(SourceLocation{path, t.lines.front()}, "", "a prescribed motion needs >= 2 frames");
    for (size_t i = 1; i < t.time.size(); ++i)
        if (!(t.time[i] > t.time[i - 1]))
            throw ModelError(SourceLocation{path, t.lines[i]}, "column 'time'",
                             "must increase strictly to be interpolated, got " + numberText(t.time[i]) +
                                 " s twice");
    if (duration > t.time.back() - t.time.front() + 1e-9)
        throw ModelError(SourceLocation{path, t.lines.back()}, "column 'time'",
                         "the motion lasts " + std::to_string(t.time.back() - t.time.front()) +
                             " s, shorter than --duration");
    std::vector<std::string> ignored;
    for (size_t j = 0; j < t.labels.size(); ++j) {
        const std::string name = coordinateOfLabel(t.labels[j]);
        const int c = name.empty() ? -1 : model.findCoordinate(name);
        if (c < 0) {
            ignored.push_back(t.labels[j]);
            continue;
        }
        const bool degrees = t.inDegrees && model.coordinates()[c].motion == MotionType::Rotational;
        std::vector<double> time, q;
        for (size_t i = 0; i < t.rows.size(); ++i) {
            time.push_back(t.time[i] - t.time.front());  // the simulation starts at the motion's first frame
            q.push_back(degrees ? t.rows[i][j] * M_PI / 180.0 : t.rows[i][j]);
        }
        options.prescribed[name] = makeFunction(FunctionSpec::spline(time, q));
    }
    return ignored;
}

// An OpenSim Storage file (the layout of writeStorageFile) written a row at a
// time as the simulation reports it, so that rows cost no memory and their
// writing counts against --max-wall-time. The header says the rows a complete
// run has; a run that stops early has its count written over it at finish()
// (left-aligned in the same width: readers take the number before the spaces).
class StorageStream {
public:
    StorageStream(const std::string& path, const std::string& shownPath, const std::string& name, const Table& t,
                  long expectedRows, std::function<bool(size_t)> isAngle)
        : path_(shownPath), file_(std::fopen(path.c_str(), "wb")), isAngle_(std::move(isAngle)) {
        if (!file_) throw std::runtime_error("cannot write '" + shownPath + "': " + std::strerror(errno));
        std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
        std::fprintf(file_, "%s\nversion=1\nnRows=", name.c_str());
        rowsAt_ = std::ftell(file_);
        const std::string expected = std::to_string(expectedRows);
        rowsWidth_ = expected.size();
        std::fprintf(file_, "%s\nnColumns=%zu\ninDegrees=%s\nendheader\n", expected.c_str(), t.numColumns(),
                     isAngle_ ? "yes" : "no");
        for (size_t c = 0; c < t.numColumns(); ++c) std::fprintf(file_, "%s%s", c ? "\t" : "", t.column(c).name.c_str());
        std::fputc('\n', file_);
        check();
    }
    ~StorageStream() {
        if (file_) std::fclose(file_);
    }

    void append(const Table& t, size_t row) {
        for (size_t c = 0; c < t.numColumns(); ++c) {
            double v = t.number(row, c);
            if (isAngle_ && isAngle_(c)) v *= 180.0 / M_PI;
            std::fprintf(file_, c ? "\t%.17g" : "%.17g", v);
        }
        std::fputc('\n', file_);
        ++rows_;
        if (rows_ % 64 == 0) check();
    }

    // Writes the row count into the header and closes the file.
    void finish() {
        std::string count = std::to_string(rows_);
        if (count.size() < rowsWidth_) count.resize(rowsWidth_, ' ');
        if (count.size() == rowsWidth_) {  // else the complete count already stands there
            std::fflush(file_);
            std::fseek(file_, rowsAt_, SEEK_SET);
            std::fputs(count.c_str(), file_);
        }
        check();
        const int closed = std::fclose(file_);
        file_ = nullptr;
        if (closed != 0) throw std::runtime_error("cannot write '" + path_ + "': " + std::strerror(errno));
    }

private:
    void check() {
        if (std::ferror(file_)) throw std::runtime_error("cannot write '" + path_ + "': " + std::strerror(errno));
    }
    std::string path_;
    std::FILE* file_;
    std::function<bool(size_t)> isAngle_;
    long rowsAt_ = 0;
    size_t rowsWidth_ = 0, rows_ = 0;
};

int runSimulate(const SimulateOptions& o) {
    const ModelSpec spec = loadModelSpec(o.model, o.source);
    const Model kinematics(spec);  // for names, groups and units
    SimulationOptions options;
    options.duration = o.duration;
    options.accuracy = o.accuracy;
    options.reportInterval = o.reportInterval;
    options.maxWallTime = o.maxWallTime;
    options.rigidTendon = o.rigidTendon;
    options.rigidTendonBelowRatio = o.rigidBelow;
    try {
        options.integrator = parseIntegrator(o.integrator);
    } catch (const ModelError& e) {
        throw ModelError(kCommandLine, "--integrator", e.what());
    }
    if (!o.excitationFile.empty()) readExcitationFile(kinematics, o.excitationFile, options);
    addExcitations(kinematics, o.excite, options);
    std::vector<std::string> ignored;
    if (!o.prescribe.empty()) ignored = readPrescription(kinematics, o.prescribe, o.duration, options);
    if (!o.externalLoads.empty())
        options.externalLoads =
            std::make_shared<const ExternalLoads>(readExternalLoads(o.externalLoads, commandDiagnostics()));
    options.initialValues = coordinateValues(kinematics, o.set, "--set");
    options.initialSpeeds = coordinateValues(kinematics, o.speed, "--speed");
    for (const auto& [name, v] : options.initialValues)
        if (options.prescribed.count(name))
            throw ModelError(kCommandLine, "--set " + name, "the coordinate is prescribed by " + o.prescribe);

    const std::string dir = o.out.empty() || o.out.back() == '/' ? o.out : o.out + "/";
    // The tables written: states, muscles, moments, then prescribed forces and
    // actuators (actuators.sto: controls and actuations) when there are any.
    std::vector<std::string> files = {dir + "states.sto", dir + "muscles.sto", dir + "moments.sto"};
    const bool withPrescribed = !options.prescribed.empty(), withActuators = !spec.actuators.empty();
    if (withPrescribed) files.push_back(dir + "prescribed_forces.sto");
    if (withActuators) files.push_back(dir + "actuators.sto");
    // Check where the files go before computing, but make the folder only to
    // write them: a run refused before it starts leaves nothing behind.
    struct stat st {};
    const bool folderExists = ::stat(o.out.c_str(), &st) == 0;
    if (folderExists && !S_ISDIR(st.st_mode))
        throw ModelError(kCommandLine, "--out", "'" + o.out + "' exists and is not a folder");
    const std::vector<std::string> inputs = {resolveModelPath(o.model), o.excitationFile, o.prescribe, o.externalLoads};
    if (folderExists) checkOutputPaths(files, inputs);
    else checkOutputFolderCanBeMade(o.out);  // made with its parents when the first row comes
    if (!ignored.empty()) {
        std::string list;
        for (const auto& l : ignored) list += (list.empty() ? "" : ", ") + l;
        std::fprintf(stderr, "note: %s: columns that are not coordinates of the model were not prescribed: %s\n",
                     o.prescribe.c_str(), list.c_str());
    }
    const ProgressCallback bar = progressBar("ms simulated");
    if (bar) options.progress = [bar](double t, double T) { bar(static_cast<size_t>(t * 1000), static_cast<size_t>(T * 1000)); };

    // Rows go to the files as they come (into a temporary folder: the files
    // appear together when the run ends, or not at all if writing fails).
    OutputSet outputs;
    std::vector<std::unique_ptr<StorageStream>> streams;
    const long expectedRows = static_cast<long>(std::ceil(o.duration / o.reportInterval - 1e-9)) + 1;
    // Degrees for rotational coordinates and their speeds, as OpenSim writes states.
    const auto isAngle = [&kinematics](const Table& t) {
        return [&t, &kinematics](size_t c) {
            std::string name = t.column(c).name;
            if (name.size() > 2 && name.compare(name.size() - 2, 2, "_u") == 0) name.resize(name.size() - 2);
            const int k = kinematics.findCoordinate(name);
            return k >= 0 && kinematics.coordinates()[k].motion == MotionType::Rotational;
        };
    };
    options.keepRows = false;
    options.onRow = [&](const SimulationResult& r, size_t row) {
        std::vector<const Table*> tables = {&r.states, &r.muscles, &r.moments};
        std::vector<const char*> names = {"_states", "_muscles", "_moments"};
        if (withPrescribed) {
            tables.push_back(&r.prescribedForces);
            names.push_back("_prescribed_forces");
        }
        if (withActuators) {
            tables.push_back(&r.actuators);
            names.push_back("_actuators");
        }
        if (streams.empty()) {
            if (!folderExists) outputs.createFolder(o.out);
            for (size_t i = 0; i < files.size(); ++i)
                streams.push_back(std::make_unique<StorageStream>(
                    outputs.stage(files[i]), files[i], spec.name + names[i], *tables[i], expectedRows,
                    i == 0 ? std::function<bool(size_t)>(isAngle(r.states)) : std::function<bool(size_t)>()));
        }
        for (size_t i = 0; i < streams.size(); ++i) streams[i]->append(*tables[i], row);
    };

    const SimulationResult r = simulate(spec, options);

    for (auto& s : streams) s->finish();
    outputs.commit();
    std::printf("simulated %.4g s in %.3g s of wall time (%.1f x real time, %d steps, %s)\n", r.simulatedTime,
                r.wallTime, r.realTimeFactor(), r.steps, o.integrator.c_str());
    std::printf("wrote %zu rows to %sstates.sto, muscles.sto, moments.sto%s%s\n", r.numRows, dir.c_str(),
                withPrescribed ? ", prescribed_forces.sto" : "", withActuators ? ", actuators.sto" : "");
    if (!r.completed) {
        std::fprintf(stderr, "error: %s (the files hold the rows before it)\n", r.failure.c_str());
        return kExitInputError;
    }
    return kExitOk;
}
}  // namespace

void addSimulateCommand(CLI::App& app, std::function<int()>& run) {
    auto o = std::make_shared<SimulateOptions>();
    CLI::App* cmd = app.add_subcommand("simulate", "Forward dynamics: excited muscles, prescribed coordinates");
    cmd->footer(
        "Excitations: U, step:U0:U1@T or sin:MEAN:AMPLITUDE:HZ, for a muscle, an actuator, group:NAME\n"
        "or all (every muscle and actuator); muscles take [0, 1], actuators their [min_control,\n"
        "max_control]; those not mentioned follow the model's prescribed controls or are at 0. Coordinates in a --prescribe motion (.mot/.sto/.csv) follow\n"
        "it; the others move freely. Rotational --set values are degrees, --speed degrees/s.\n"
        "Writes DIR/states.sto, muscles.sto, moments.sto (and prescribed_forces.sto, actuators.sto).\n\n"
        "Examples:\n"
        "  sinew simulate delp1990 --duration 1 --excite all=0.3 --out run\n"
        "  sinew simulate delp1990 --duration 0.5 --excite group:plantarflexors=step:0:1@0.1 \\\n"
        "        --set knee_angle_r=-60 --integrator cpodes --out step");
    cmd->add_option("MODEL", o->model, "model file, folder with model.yaml, or shipped model name")->required();
    addNumberOption(cmd, "--duration", o->duration, "simulated time (s)")->required()->check(CLI::PositiveNumber);
    cmd->add_option("--excite", o->excite, "TARGET=EXCITATION; repeat, later ones win")->check(finiteNumbersIn())->type_name("TARGET=U");
    cmd->add_option("--excitations", o->excitationFile, "excitations over time: a .sto or .csv with a time column "
                                                         "and one column per muscle or actuator (linear interpolation)")
        ->type_name("FILE");
    cmd->add_option("--prescribe", o->prescribe, "motion file whose coordinates are prescribed")->type_name("FILE");
    cmd->add_option("--external-loads", o->externalLoads,
                    "OpenSim ExternalLoads .xml: forces and torques on bodies over time (its datafile beside it)")
        ->type_name("FILE");
    cmd->add_option("--set", o->set, "COORD=VALUE initial value")->check(finiteNumbersIn())->type_name("COORD=VALUE");
    cmd->add_option("--speed", o->speed, "COORD=VALUE initial speed")->check(finiteNumbersIn())->type_name("COORD=VALUE");
    cmd->add_option("--integrator", o->integrator, std::string("one of ") + integratorNames())->type_name("NAME");
    addNumberOption(cmd, "--accuracy", o->accuracy, "integrator accuracy (default 1e-4)")->check(CLI::PositiveNumber);
    addNumberOption(cmd, "--report-interval", o->reportInterval, "time between output rows (s, default 0.01)")
        ->check(CLI::PositiveNumber);
    addNumberOption(cmd, "--max-wall-time", o->maxWallTime, "stop after this much wall time (s, default 600)")
        ->check(CLI::PositiveNumber);
    cmd->add_flag("--rigid-tendon", o->rigidTendon, "use every muscle's rigid-tendon variant (no fiber state)");
    addNumberOption(cmd, "--rigid-below", o->rigidBelow,
                    "muscles with tendon slack length < R optimal fiber lengths use a rigid tendon (default 1; 0: "
                    "every tendon compliant)")
        ->type_name("R")
        ->check(CLI::NonNegativeNumber);
    addImportOptions(cmd, o->source);
    cmd->add_option("--out", o->out, "output folder (created if missing)")->required()->type_name("DIR");
    cmd->callback([o, &run] {
        // A usage error, before anything is read: an interval that would give
        // more rows than a run may write (1e-12 s gives 1e12).
        if (o->duration / o->reportInterval + 1 > kMaxReportRows)
            throw CLI::ValidationError("--report-interval",
                                       numberText(o->reportInterval) + " s over --duration " + numberText(o->duration) +
                                           " s gives more than " + std::to_string(kMaxReportRows) +
                                           " rows; give a longer interval or a shorter duration");
        run = [o] { return runSimulate(*o); };
    });
}

}  // namespace sinew

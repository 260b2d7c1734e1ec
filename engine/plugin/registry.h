// The plugin registry: named factories of four kinds.
//
// A plugin is a shared library with one entry point,
//   extern "C" void sinew_register_plugin(sinew::PluginRegistry& registry);
// (declare it with SINEW_PLUGIN_ENTRY), which calls registry.add(...) for each
// thing it provides. Names are unique within a kind; empty or duplicate names
// are refused with a PluginError. Model files and command lines name plugins by
// string; there is no central list.
#pragma once

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "muscle/muscle_model.h"
#include "spec/diagnostics.h"
#include "spec/model_spec.h"

namespace sinew {

class Table;

class PluginError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// What a user can ask of an import, the same for every format. Formats for
/// which an option means nothing ignore it.
struct ImportOptions {
    /// Join the root segment to ground with a free (6-dof) joint instead of a
    /// weld: for formats whose root has no joint to ground (URDF). `--floating-base`.
    bool floatingBase = false;
    /// Where each warning of the import goes (a parser's own warnings,
    /// something dropped), with file, line and element. By default written to
    /// stderr as "warning: FILE:LINE: ELEMENT: MESSAGE" (spec/diagnostics.h).
    DiagnosticPolicy diagnostics;
    /// Older form of a warning sink: when set, each warning's text
    /// (Diagnostic::str()) goes here instead of to `diagnostics`' warning action.
    /// Prefer `diagnostics.setActionForWarnings`.
    std::function<void(const std::string&)> warning;
    /// The model files whose reading led to this one, outermost first, as
    /// given. A reader of a format that names other model files (the native
    /// format's `skeleton:`) appends its own file before reading them, so that
    /// a cycle is refused with the chain in the message, without any state
    /// outside the call (no thread_local list).
    std::vector<std::string> filesBeingRead;

    /// The policy readers report to: `diagnostics`, its warnings sent to
    /// `warning` when that is set.
    DiagnosticPolicy policy() const;
    /// policy().warning(d).
    void warn(const Diagnostic& d) const;
};

/// Reads (and optionally writes) a model file format, chosen by file extension.
class ModelImporter {
public:
    virtual ~ModelImporter() = default;
    /// Parses and validates; throws ModelError naming file and line on bad input.
    virtual ModelSpec read(const std::string& path) const = 0;
    /// The same with options; by default ignores them.
    virtual ModelSpec read(const std::string& path, const ImportOptions& options) const { return read(path); }
    /// Reads a file of model elements (muscles, curves, landmarks, groups) that
    /// reference `base`'s segments and coordinates by name, adds them to `base`
    /// and validates the result (a muscle overlay, docs/model-format.md).
    /// By default throws PluginError: the format has no overlays.
    virtual ModelSpec readOverlay(const std::string& path, ModelSpec base, const ImportOptions& options) const;
    /// True if write() is implemented.
    virtual bool canWrite() const { return false; }
    /// Writes `spec` to `path` atomically (temporary file, then rename).
    virtual void write(const ModelSpec& spec, const std::string& path) const;
};

/// Writes a Table to a file (CSV, STO, ...), chosen by extension or name.
class TableWriter {
public:
    virtual ~TableWriter() = default;
    /// Writes atomically: a temporary file in the same folder, then rename.
    virtual void write(const Table& table, const std::string& path) const = 0;
    /// True if `path` names a family of files rather than one (the .sto writer).
    virtual bool writesSeveralFiles() const { return false; }
};

/// What to draw: one curve of `yColumn` against `xColumn` per distinct value
/// of `seriesColumn` (e.g. per muscle), plus their sum when `total` is set.
/// Rows with the same series value are in x order.
struct PlotRequest {
    std::string title;
    std::string xColumn, yColumn;
    std::string seriesColumn;      ///< text column, or "" for a single curve
    std::string xLabel, yLabel;    ///< with units, e.g. "ankle_angle_r (deg)"
    bool total = false;            ///< also draw the sum over series at each x
    /// 0: each series its own colour (dashes once the colours run out). n > 0:
    /// series i takes colour i % n and the dash of round i / n, so that series
    /// given in rounds of the same n things (pre-operative curves of n muscles,
    /// then their post-operative ones) match in colour and differ in dash.
    size_t coloursPerRound = 0;
    std::string totalLabel = "total";

    /// Bar charts instead of curves, for tables of one row per item (muscle):
    /// one bar per row, in row order, labelled below by the text of
    /// `categoryColumn`. One panel per entry of `barPanels`, stacked top to
    /// bottom, each with its own y axis; with none, a single panel of
    /// yColumn / yLabel. xColumn, seriesColumn and total are then ignored.
    bool bars = false;
    std::string categoryColumn;
    struct BarPanel {
        std::string column;        ///< number column drawn as bars
        std::string label;         ///< its y-axis label, with units
    };
    std::vector<BarPanel> barPanels;
    /// Bars: rows whose number in this column is non-zero are drawn in grey and
    /// the legend names them `flagLabel` (e.g. "peak at the end of the range"),
    /// the others `otherLabel`.
    std::string flagColumn, flagLabel, otherLabel = "others";
};

/// Draws a Table as a picture (.svg, .png), chosen by extension.
class PlotWriter {
public:
    virtual ~PlotWriter() = default;
    /// Writes atomically; throws PluginError (or std::runtime_error) naming the file on failure.
    virtual void plot(const Table& table, const PlotRequest& request, const std::string& path) const = 0;
};

/// An analysis that can be run by name from the command line.
class AnalysisFactory {
public:
    virtual ~AnalysisFactory() = default;
    virtual std::string description() const = 0;
};

enum class PluginKind { ModelImporter, MuscleModel, Analysis, Writer };
const char* toString(PluginKind kind);

struct PluginEntry {
    std::string name;
    PluginKind kind = PluginKind::ModelImporter;
    std::string description;
    std::vector<std::string> extensions;  ///< ModelImporter and Writer: ".yaml", ".csv" (lower case)
    std::string library;                   ///< shared library it came from ("" if built in)
    std::shared_ptr<ModelImporter> importer;
    std::shared_ptr<TableWriter> writer;   ///< Writer kind: a table writer, or
    std::shared_ptr<PlotWriter> plotter;   ///< Writer kind: a plot writer
    std::shared_ptr<MuscleModelFactory> muscleModel;
    std::shared_ptr<AnalysisFactory> analysis;
};

class PluginRegistry {
public:
    /// The process-wide registry.
    static PluginRegistry& instance();

    /// Adds an entry; throws PluginError on an empty name, a duplicate (kind, name),
    /// or a missing factory for its kind.
    void add(PluginEntry entry);

    const std::vector<PluginEntry>& entries() const { return entries_; }
    /// The entry of this kind and name, or nullptr.
    const PluginEntry* find(PluginKind kind, const std::string& name) const;
    /// The importer for this file's extension; throws PluginError naming the known ones.
    const ModelImporter& importerFor(const std::string& path) const;
    /// The writer for this file's extension; throws PluginError naming the known ones.
    const TableWriter& writerFor(const std::string& path) const;
    /// The plot writer for this file's extension (.svg, .png); throws PluginError naming the known ones.
    const PlotWriter& plotterFor(const std::string& path) const;
    /// The muscle model registered under `name`; throws PluginError naming the known ones.
    const MuscleModelFactory& muscleModel(const std::string& name) const;

    /// Loads every plugin library (lib*.so) found in `folders`, skipping those
    /// already loaded. Throws PluginError if a library cannot be opened or has no
    /// entry point. Returns the number of libraries loaded.
    int loadFrom(const std::vector<std::string>& folders);

    /// The default search path: the build's plugin folder (next to the executable,
    /// ../lib/sinew/plugins), then each folder of SINEW_PLUGIN_PATH, then `extra`.
    static std::vector<std::string> searchPath(const std::vector<std::string>& extra = {});

    /// Name of the library currently being registered (set by loadFrom).
    std::string loadingLibrary;

private:
    std::vector<PluginEntry> entries_;
    std::vector<std::string> loaded_;
};

/// Registers a muscle-model factory under `name`: the whole entry point of a
/// muscle-model plugin.
void addMuscleModel(PluginRegistry& registry, const std::string& name, std::shared_ptr<MuscleModelFactory> factory);

/// Loads the plugins from searchPath(extra) once per process (later calls with
/// new folders load those too).
void loadDefaultPlugins(const std::vector<std::string>& extra = {});

/// Reads a model with the importer its extension selects (plugins must be loaded).
/// A folder means its model.yaml.
ModelSpec readModelFile(const std::string& path, const ImportOptions& options = {});
/// Adds the muscles (and curves, landmarks, groups) of an overlay file to
/// `base`, with the importer the overlay's extension selects.
ModelSpec readMuscleOverlay(const std::string& overlay, ModelSpec base, const ImportOptions& options = {});
/// Writes a model with the importer its extension selects.
void writeModelFile(const ModelSpec& spec, const std::string& path);

}  // namespace sinew

#define SINEW_PLUGIN_ENTRY extern "C" __attribute__((visibility("default"))) void sinew_register_plugin(sinew::PluginRegistry& registry)

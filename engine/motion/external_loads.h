// External loads: OpenSim's ExternalLoads (a set of ExternalForce over one data
// file of force, point and torque columns), as data that can be evaluated at a
// time. Read from OpenSim's XML by readExternalLoads (plugins/osim/setup,
// CMake target sinew_osim_setup; docs/id.md); applied to a built model by
// engine/model/applied_loads.h (inverse dynamics, forward simulation).
//
// Each force's three columns of force, point and torque are splines of time as
// OpenSim's ExternalForce makes them (OpenSim/Simulation/Model/ExternalForce.cpp):
// a constant for one data row, the broken line for two or three, else the
// interpolating natural cubic spline (its GCVSpline of degree 3 with zero error
// variance; math/natural_spline.h).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "motion/motion_file.h"
#include "spec/model_error.h"

namespace sinew {

class NaturalSpline;

/// One ExternalForce: what it applies to, and where its columns are.
struct ExternalForceSpec {
    std::string name;
    std::string appliedToBody;              ///< segment name
    std::string forceExpressedIn = "ground";///< segment name or "ground"
    std::string pointExpressedIn = "ground";
    /// Column-label prefixes in the data file; each names exactly three columns
    /// (x, y, z in file order). Empty: none (no point: the body's origin).
    std::string forceIdentifier, pointIdentifier, torqueIdentifier;
    SourceLocation where;                   ///< the ExternalForce element
};

/// The value of one force at a time: in the frames its spec names (N, m, N m).
struct ExternalForceSample {
    bool appliesForce = false, specifiesPoint = false, appliesTorque = false;
    std::array<double, 3> force{}, point{}, torque{};
};

class ExternalLoads {
public:
    /// Finds each force's columns in `data` and fits their splines.
    /// @throws ModelError naming the force's element (file and line): a data
    /// file without rows, an identifier that names other than three columns, a
    /// force that applies neither force nor torque, a point without a force.
    /// `dataFileElement`: where the data file was named (the XML's <datafile>), for messages.
    ExternalLoads(std::string file, std::vector<ExternalForceSpec> forces, MotionTable data,
                  SourceLocation dataFileElement = {});
    ~ExternalLoads();
    ExternalLoads(ExternalLoads&&) noexcept;
    ExternalLoads& operator=(ExternalLoads&&) noexcept;

    const std::string& file() const { return file_; }       ///< the XML (or what described the loads)
    const std::string& dataFile() const { return data_.file; }
    /// Where the data file was named (file and line of <datafile>), else the data file itself.
    const SourceLocation& dataFileElement() const { return dataFileElement_; }
    const std::vector<ExternalForceSpec>& forces() const { return forces_; }
    /// First and last time of the data (s).
    double firstTime() const { return data_.time.front(); }
    double lastTime() const { return data_.time.back(); }
    /// Number of data rows with time in [t0, t1].
    size_t rowsWithin(double t0, double t1) const;

    /// Force `i` at time t (the splines extrapolate outside the data).
    ExternalForceSample evaluate(size_t i, double t) const;

private:
    struct Columns;
    std::string file_;
    std::vector<ExternalForceSpec> forces_;
    MotionTable data_;
    SourceLocation dataFileElement_;
    std::vector<std::unique_ptr<Columns>> columns_;  // per force
};

/// Reads an ExternalLoads XML file (OpenSim 2.x/3.x or 4.x layout) and the data
/// file its <datafile> names (relative to the XML's folder), as OpenSim does.
/// Implemented in plugins/osim/setup/external_loads_reader.cpp (link
/// sinew_osim_setup). @throws ModelError naming file, line and element.
ExternalLoads readExternalLoads(const std::string& xmlPath, const DiagnosticPolicy& diagnostics = {});

}  // namespace sinew

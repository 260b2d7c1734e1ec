#include "pose_grid_args.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "model/model.h"
#include "spec/model_error.h"

namespace sinew {

namespace {

double parseNumber(const std::string& text, const std::string& item) {
    size_t used = 0;
    double v = 0;
    try {
        v = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    while (used < text.size() && text[used] == ' ') ++used;
    if (text.empty() || used != text.size() || !std::isfinite(v))
        throw ModelError(SourceLocation{}, "", "'" + item + "': '" + text + "' is not a finite number");
    return v;
}

std::pair<int, std::string> splitAssignment(const Model& model, const std::string& item, bool varying) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
        throw ModelError(SourceLocation{}, "", "'" + item + "': expected COORD=" + (varying ? "FROM:TO:STEP" : "VALUE"));
    const int c = model.coordinateIndex(item.substr(0, eq));
    if (varying && model.coordinates()[c].locked)
        throw ModelError(SourceLocation{}, "coordinate '" + model.coordinates()[c].name + "'",
                         "is locked and cannot be varied");
    return {c, item.substr(eq + 1)};
}

}  // namespace

PoseGrid makePoseGrid(const Model& model, const std::vector<std::string>& vary, const std::vector<std::string>& set) {
    // Each item is read completely (coordinate, lock, repetition, numbers) before
    // the next, so that the first bad item is the one reported.
    PoseGridBuilder builder(model);
    const auto& coords = model.coordinates();
    for (const auto& item : set) {
        auto [c, text] = splitAssignment(model, item, false);
        builder.set(c, fromDisplayUnits(coords[c].motion, parseNumber(text, item)));
    }
    std::vector<int> varied;
    double poses = 1;
    for (const auto& item : vary) {
        auto [c, text] = splitAssignment(model, item, true);
        for (int v : varied)
            if (v == c) throw ModelError(SourceLocation{}, "coordinate '" + coords[c].name + "'", "is varied twice");
        varied.push_back(c);
        std::vector<double> display;
        if (text.find(':') != std::string::npos) {
            const size_t a = text.find(':'), b = text.find(':', a + 1);
            if (b == std::string::npos)
                throw ModelError(SourceLocation{}, "", "'" + item + "': expected COORD=FROM:TO:STEP");
            try {
                display = rangeValues(parseNumber(text.substr(0, a), item), parseNumber(text.substr(a + 1, b - a - 1), item),
                                      parseNumber(text.substr(b + 1), item));
            } catch (const std::invalid_argument& e) {
                throw ModelError(SourceLocation{}, "", "'" + item + "': " + e.what());
            }
        } else {
            size_t start = 0;
            while (start <= text.size()) {
                size_t comma = text.find(',', start);
                if (comma == std::string::npos) comma = text.size();
                display.push_back(parseNumber(text.substr(start, comma - start), item));
                start = comma + 1;
            }
        }
        // Each value converted on its own, so that a grid in degrees holds the
        // radians of exactly the degrees written (not FROM plus multiples of STEP in radians).
        std::vector<double> values;
        values.reserve(display.size());
        for (double v : display) values.push_back(fromDisplayUnits(coords[c].motion, v));
        poses *= static_cast<double>(values.size());
        builder.vary(c, std::move(values));
    }
    // The builder refuses a grid this large too, but the command line says
    // which option to change.
    if (poses > static_cast<double>(kMaxPoses)) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "the grid has %.4g poses; the limit is %zu: use fewer or coarser --vary axes",
                      poses, kMaxPoses);
        throw ModelError(SourceLocation{}, "", buf);
    }
    return builder.build();
}

}  // namespace sinew

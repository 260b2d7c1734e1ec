#include "motion_poses.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "common.h"
#include "spec/model_error.h"

namespace sinew {

namespace {
std::string numberText(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

}  // namespace

std::vector<std::vector<double>> motionPoses(const Model& model, const MotionTable& motion) {
    std::vector<std::pair<size_t, int>> columns;
    std::vector<std::string> ignored;
    std::set<int> given;
    for (size_t j = 0; j < motion.labels.size(); ++j) {
        const int c = model.findCoordinate(coordinateOfLabel(motion.labels[j]));
        if (c < 0 || !given.insert(c).second) ignored.push_back(motion.labels[j]);
        else columns.push_back({j, c});
    }
    if (columns.empty())
        throw ModelError(SourceLocation{motion.file, 0}, "", "no column names a coordinate of the model");
    auto list = [](const std::vector<std::string>& names) {
        std::string s;
        for (size_t i = 0; i < names.size() && i < 8; ++i) s += (i ? ", " : "") + names[i];
        return names.size() > 8 ? s + ", ... (" + std::to_string(names.size()) + " in all)" : s;
    };
    if (!ignored.empty())
        commandDiagnostics().warning(SourceLocation{motion.file, motion.labelLine}, "",
                                     "columns that are not coordinates of the model are ignored: " + list(ignored));
    std::vector<std::string> missing;
    for (size_t c = 0; c < model.coordinates().size(); ++c)
        if (!given.count(static_cast<int>(c))) missing.push_back(model.coordinates()[c].name);
    if (!missing.empty())
        commandDiagnostics().warning(SourceLocation{motion.file, 0}, "",
                                     "not in the motion, held at their defaults: " + list(missing));

    std::vector<std::vector<double>> poses;
    for (size_t i = 0; i < motion.rows.size(); ++i) {
        std::vector<double> q = model.defaultPose();
        for (const auto& [j, c] : columns) {
            const bool rotational = model.coordinates()[c].motion == MotionType::Rotational;
            q[c] = motion.rows[i][j] * (rotational && motion.inDegrees ? M_PI / 180.0 : 1.0);
        }
        try {
            model.checkPose(q);
        } catch (const ModelError& e) {
            // Say where in the file: the row's line, its time and the column of the coordinate.
            const Diagnostic& d = e.diagnostics().front();
            std::string column;
            for (const auto& [j, c] : columns)
                if (d.element == "coordinate '" + model.coordinates()[c].name + "'") column = motion.labels[j];
            throw ModelError(SourceLocation{motion.file, motion.lines[i]},
                             column.empty() ? d.element : "column '" + column + "'",
                             "frame at time " + numberText(motion.time[i]) + " s: " + d.message);
        }
        poses.push_back(std::move(q));
    }
    return poses;
}

std::set<int> spannedByAny(const Model& model, const std::vector<int>& muscles) {
    std::set<int> spanned;
    for (int m : muscles)
        for (int c : model.spannedCoordinates(m)) spanned.insert(c);
    return spanned;
}

}  // namespace sinew

// Motions for playback: a .mot/.sto file the server may read, or one a client
// uploads, as coordinate values (display units) over time.
#include <algorithm>

#include "motion/motion_file.h"
#include "server_state.h"
#include "upload.h"

namespace sinew::server {

namespace {
constexpr size_t kMaxFrames = 200000;

// `warnings`: the reader's, as text with `shownName` for the file read.
Json motionJson(const Model& model, const MotionTable& table, const std::vector<Diagnostic>& warnings,
                const std::string& shownName) {
    if (table.time.size() > kMaxFrames) throw badRequest("motion: more than 200000 frames");
    Json coordinates = Json::object(), ignored = Json::array(), outOfRange = Json::array();
    for (size_t j = 0; j < table.labels.size(); ++j) {
        const std::string name = coordinateOfLabel(table.labels[j]);
        const int c = name.empty() ? -1 : model.findCoordinate(name);
        if (c < 0) {
            ignored.push_back(table.labels[j]);
            continue;
        }
        const ModelCoordinate& coord = model.coordinates()[c];
        // Files in degrees already hold display units; radians need converting.
        const bool convert = coord.motion == MotionType::Rotational && !table.inDegrees;
        Json values = Json::array();
        bool outside = false;
        const double lo = toDisplayUnits(coord.motion, coord.rangeMin), hi = toDisplayUnits(coord.motion, coord.rangeMax);
        for (const auto& row : table.rows) {
            const double v = convert ? toDisplayUnits(coord.motion, row[j]) : row[j];
            outside = outside || (coord.clamped && (v < lo - 1e-9 || v > hi + 1e-9));
            values.push_back(v);
        }
        coordinates[name] = values;
        // Kept as recorded; a pose outside a clamped range is refused, so the player must clamp.
        if (outside) outOfRange.push_back(name);
    }
    Json said = Json::array();
    for (Diagnostic d : warnings) {
        if (d.where.file == table.file) d.where.file = shownName;
        said.push_back(d.str());
    }
    return {{"time", table.time}, {"coordinates", coordinates}, {"ignored", ignored}, {"out_of_range", outOfRange},
            {"warnings", said}, {"units", {{"time", "s"}, {"rotations", "deg"}, {"translations", "m"}}}};
}
}  // namespace

void addMotionEndpoints(ServerState& state) {
    state.http.Get("/api/motion", guarded([&state](const httplib::Request& req, httplib::Response& res) {
        if (!req.has_param("file")) throw badRequest("GET /api/motion: missing query parameter 'file'");
        const std::string name = req.get_param_value("file");
        checkPlainFileName(name, "motion");
        const auto files = motionFiles(state);
        auto it = std::find_if(files.begin(), files.end(), [&](const auto& f) { return f.first == name; });
        if (it == files.end()) throw notFound("motion '" + name + "' is not among the model's motions");
        std::vector<Diagnostic> warnings;  // this request's own: answered, not printed
        const MotionTable table = readMotionFile(it->second, DiagnosticPolicy::collecting(warnings));
        auto s = requestSession(state, req);
        std::lock_guard<std::mutex> lock(s->mutex);
        sendJson(res, motionJson(*s->model, table, warnings, name));
    }));

    state.http.Post("/api/motion", guarded([&state](const httplib::Request& req, httplib::Response& res) {
        const std::string what = "POST /api/motion";
        const Json body = parseBody(req.body);
        checkKeys(body, {"text", "name"}, what);
        const std::string text = toText(requireField(body, "text", what), what + ": text");
        const std::string name = body.contains("name") ? toText(body["name"], what + ": name") : "motion.mot";
        checkPlainFileName(name, what + ": name");
        const size_t dot = name.find_last_of('.');
        const std::string ext = dot == std::string::npos ? "" : name.substr(dot);
        if (ext != ".mot" && ext != ".sto" && ext != ".csv") throw badRequest(what + ": name must end in .mot, .sto or .csv");
        std::vector<Diagnostic> warnings;
        const MotionTable table = readUploadedFile(text, name, [&](const std::string& path) {
            return readMotionFile(path, DiagnosticPolicy::collecting(warnings));
        });
        auto s = requestSession(state, req);
        std::lock_guard<std::mutex> lock(s->mutex);
        sendJson(res, motionJson(*s->model, table, warnings, name));
    }));
}

}  // namespace sinew::server

// Experimental markers for playback beside a motion: a .trc file the server may
// read, or one a client uploads, as positions in ground (m) per frame, read by
// the engine's .trc reader (engine/motion/marker_file.h).
#include <algorithm>

#include "motion/marker_file.h"
#include "server_state.h"
#include "upload.h"

namespace sinew::server {

namespace {
// As GET /api/motion: a bound on what one answer may hold (a 200 000-frame,
// 5-marker file or a 20 000-frame, 50-marker one), so that a long capture
// cannot make an answer of gigabytes.
constexpr size_t kMaxFrames = 200000;
constexpr size_t kMaxEntries = 1000000;  // frames x markers

// `warnings`: the reader's, as text with `shownName` for the file read.
Json markersJson(const ModelSpec& spec, const MarkerTrajectories& trc, const std::vector<Diagnostic>& warnings,
                 const std::string& shownName) {
    if (trc.numFrames() > kMaxFrames) throw badRequest("markers: more than 200000 frames");
    if (trc.numFrames() * std::max<size_t>(trc.numMarkers(), 1) > kMaxEntries)
        throw badRequest("markers: more than 1000000 marker positions (frames x markers)");
    Json positions = Json::array();
    std::vector<size_t> seen(trc.numMarkers(), 0);
    for (size_t f = 0; f < trc.numFrames(); ++f) {
        Json frame = Json::array();
        for (size_t m = 0; m < trc.numMarkers(); ++m) {
            if (trc.isMissing(f, m)) {
                frame.push_back(nullptr);  // not seen in this frame: drawn hidden
                continue;
            }
            const auto& p = trc.position(f, m);
            frame.push_back(Json::array({p[0], p[1], p[2]}));
            ++seen[m];
        }
        positions.push_back(std::move(frame));
    }
    // Which of them the model has (by name, as scaling and IK match them).
    Json inModel = Json::array(), notInModel = Json::array(), neverSeen = Json::array();
    for (size_t m = 0; m < trc.numMarkers(); ++m) {
        (spec.findMarker(trc.names[m]) ? inModel : notInModel).push_back(trc.names[m]);
        if (seen[m] == 0) neverSeen.push_back(trc.names[m]);
    }
    Json said = Json::array();
    for (Diagnostic d : warnings) {
        if (d.where.file == trc.file) d.where.file = shownName;
        said.push_back(d.str());
    }
    return {{"file", shownName},          {"names", trc.names},        {"time", trc.time},
            {"positions", positions},     {"in_model", inModel},       {"not_in_model", notInModel},
            {"never_seen", neverSeen},    {"data_rate", trc.dataRate}, {"file_units", trc.units},
            {"warnings", said},           {"units", {{"time", "s"}, {"positions", "m"}, {"frame", "ground"}}}};
}
}  // namespace

void addMarkerEndpoints(ServerState& state) {
    state.http.Get("/api/markers", guarded([&state](const httplib::Request& req, httplib::Response& res) {
        if (!req.has_param("file")) throw badRequest("GET /api/markers: missing query parameter 'file'");
        const std::string name = req.get_param_value("file");
        checkPlainFileName(name, "markers");
        const auto files = markerFiles(state);
        auto it = std::find_if(files.begin(), files.end(), [&](const auto& f) { return f.first == name; });
        if (it == files.end()) throw notFound("marker file '" + name + "' is not among the model's marker files");
        std::vector<Diagnostic> warnings;  // this request's own: answered, not printed
        const MarkerTrajectories trc = readMarkerFile(it->second, DiagnosticPolicy::collecting(warnings));
        auto s = requestSession(state, req);
        std::lock_guard<std::mutex> lock(s->mutex);
        sendJson(res, markersJson(s->current, trc, warnings, name));
    }));

    state.http.Post("/api/markers", guarded([&state](const httplib::Request& req, httplib::Response& res) {
        const std::string what = "POST /api/markers";
        const Json body = parseBody(req.body);
        checkKeys(body, {"text", "name"}, what);
        const std::string text = toText(requireField(body, "text", what), what + ": text");
        const std::string name = body.contains("name") ? toText(body["name"], what + ": name") : "markers.trc";
        checkPlainFileName(name, what + ": name");
        if (name.size() < 5 || name.compare(name.size() - 4, 4, ".trc") != 0)
            throw badRequest(what + ": name must end in .trc");
        std::vector<Diagnostic> warnings;
        const MarkerTrajectories trc = readUploadedFile(text, name, [&](const std::string& path) {
            return readMarkerFile(path, DiagnosticPolicy::collecting(warnings));
        });
        auto s = requestSession(state, req);
        std::lock_guard<std::mutex> lock(s->mutex);
        sendJson(res, markersJson(s->current, trc, warnings, name));
    }));
}

}  // namespace sinew::server

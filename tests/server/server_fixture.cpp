#include "server_fixture.h"

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

#include "plugin/registry.h"
#include "support/plugins.h"

namespace sinew::test {

TestServer::TestServer() {
    const ModelSpec& spec = delp1990Spec();
    std::string pattern = "/tmp/sinew-server-test-XXXXXX";
    if (!::mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    scratch_ = pattern;
    webRoot_ = scratch_ + "/web";
    saveDir_ = scratch_ + "/saved";
    ::mkdir(webRoot_.c_str(), 0755);
    ::mkdir(saveDir_.c_str(), 0755);
    std::ofstream(webRoot_ + "/index.html") << "<!doctype html><title>Sinew</title><div id=view></div>\n";
    std::ofstream(webRoot_ + "/app.js") << "export const answer = 42;\n";
    std::ofstream(scratch_ + "/secret.txt") << "outside the web root\n";
    // A link inside the web root to a file outside it must not be served either.
    if (::symlink((scratch_ + "/secret.txt").c_str(), (webRoot_ + "/link.txt").c_str()) != 0)
        throw std::runtime_error("symlink failed");

    server::ServerConfig config;
    config.modelFile = shippedModel("delp1990");
    config.webRoot = webRoot_;
    config.saveDir = saveDir_;
    std::string dir;
    if (referenceDir("geometry", dir)) {
        geometry_ = dir;
        config.geometryDirs.push_back(dir);
    }
    // A second mesh folder of our own: a unit square as one quad, and a mesh with binary data.
    const std::string meshes = scratch_ + "/meshes";
    ::mkdir(meshes.c_str(), 0755);
    const std::string head = "<?xml version=\"1.0\"?><VTKFile type=\"PolyData\"><PolyData><Piece NumberOfPoints=\"4\" NumberOfPolys=\"1\">";
    const std::string polys = "<Polys><DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">0 1 2 3</DataArray>"
                              "<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">4</DataArray></Polys></Piece></PolyData></VTKFile>";
    std::ofstream(meshes + "/square.vtp") << head << "<Points><DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">"
                                             "0 0 0 1 0 0 1 1 0 0 1 0</DataArray></Points>" << polys;
    std::ofstream(meshes + "/binary.vtp") << head << "<Points><DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"binary\">"
                                             "AAAAAA==</DataArray></Points>" << polys;
    config.geometryDirs.push_back(meshes);
    // A marker file given with --motion (ServerMarkers): 3 frames at 100 Hz in mm, R.Heel
    // missing in the second frame (blank entries, as Vicon writes them).
    std::ofstream(scratch_ + "/standing.trc")
        << "PathFileType\t4\t(X/Y/Z)\tstanding.trc\n"
           "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n"
           "100\t100\t3\t2\tmm\t100\t1\t3\n"
           "Frame#\tTime\tR.Heel\t\t\tLab.Origin\t\t\n"
           "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n"
           "\n"
           "1\t0.00\t-144.7\t-914.1\t91.4\t0\t0\t0\n"
           "2\t0.01\t\t\t\t0\t0\t0\n"
           "3\t0.02\t-140.7\t-910.1\t91.4\t0\t0\t0\n";
    config.motionFiles.push_back(scratch_ + "/standing.trc");
    // And the walking trial of OpenSim's gait2354 pipeline, when the reference is there.
    std::string pipelines;
    if (referenceDir("opensim-pipelines", pipelines)) config.motionFiles.push_back(pipelines + "/gait2354/subject01_walk1.trc");
    server_ = std::make_unique<server::Server>(spec, config);
    port_ = server_->bindToAnyPort("127.0.0.1");
    if (port_ <= 0) throw std::runtime_error("cannot bind a loopback port");
    thread_ = std::thread([this] { server_->listenAfterBind(); });
    for (int i = 0; i < 200 && !server_->isRunning(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    client_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
    client_->set_read_timeout(60, 0);
    client_->set_keep_alive(true);
    client_->set_tcp_nodelay(true);
}

TestServer::~TestServer() {
    client_.reset();
    server_->stop();
    if (thread_.joinable()) thread_.join();
    std::system(("rm -rf '" + scratch_ + "'").c_str());
}

namespace {
Reply toReply(const httplib::Result& r) {
    Reply out;
    if (!r) return out;
    out.status = r->status;
    out.text = r->body;
    out.body = Json::parse(r->body, nullptr, false);
    if (out.body.is_discarded()) out.body = nullptr;
    return out;
}
}  // namespace

std::string TestServer::newSession() {
    Reply r = send("POST", "/api/sessions", "{}");
    if (r.status != 200) throw std::runtime_error("POST /api/sessions: " + r.text);
    return r.body.at("session").get<std::string>();
}

Reply TestServer::get(const std::string& path, const std::string& session) {
    httplib::Headers headers;
    if (!session.empty()) headers.emplace("X-Sinew-Session", session);
    return toReply(client_->Get(path.c_str(), headers));
}

Reply TestServer::send(const std::string& method, const std::string& path, const std::string& body,
                       const std::string& session, const char* type, const httplib::Headers& extraHeaders) {
    httplib::Headers headers = extraHeaders;
    if (!session.empty()) headers.emplace("X-Sinew-Session", session);
    if (method == "POST") return toReply(client_->Post(path.c_str(), headers, body, type));
    if (method == "PATCH") return toReply(client_->Patch(path.c_str(), headers, body, type));
    if (method == "PUT") return toReply(client_->Put(path.c_str(), headers, body, type));
    if (method == "DELETE") return toReply(client_->Delete(path.c_str(), headers, body, type));
    return toReply(client_->Get(path.c_str(), headers));
}

TestServer& testServer() {
    static TestServer server;
    return server;
}

}  // namespace sinew::test

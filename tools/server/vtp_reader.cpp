#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include <tinyxml2.h>

#include "mesh.h"

namespace sinew::server {

namespace {
using tinyxml2::XMLElement;

[[noreturn]] void fail(const std::string& path, const std::string& why) {
    throw std::runtime_error("mesh " + path + ": " + why);
}

// The numbers of an ASCII DataArray.
template <class T>
std::vector<T> readArray(const XMLElement* array, const std::string& path, const std::string& what) {
    const char* format = array->Attribute("format");
    if (format && std::string(format) != "ascii")
        fail(path, what + ": only ascii DataArrays are supported, got format=\"" + format + "\"");
    std::vector<T> out;
    const char* text = array->GetText();
    if (!text) return out;
    const char* s = text;
    char* end = nullptr;
    for (;;) {
        while (*s == ' ' || *s == '\t' || *s == '\n' || *s == '\r') ++s;
        if (!*s) break;
        const double v = std::strtod(s, &end);
        if (end == s) fail(path, what + ": not a number near '" + std::string(s).substr(0, 20) + "'");
        out.push_back(static_cast<T>(v));
        s = end;
    }
    return out;
}

const XMLElement* namedArray(const XMLElement* parent, const char* name) {
    for (const XMLElement* a = parent->FirstChildElement("DataArray"); a; a = a->NextSiblingElement("DataArray"))
        if (a->Attribute("Name") && std::string(a->Attribute("Name")) == name) return a;
    return nullptr;
}

// Cells of a Polys or Strips element: connectivity split by offsets (one past each cell's end).
std::vector<std::vector<long>> readCells(const XMLElement* cells, const std::string& path, const std::string& what) {
    std::vector<std::vector<long>> out;
    if (!cells) return out;
    const XMLElement* conn = namedArray(cells, "connectivity");
    const XMLElement* offs = namedArray(cells, "offsets");
    if (!conn || !offs) fail(path, what + ": needs connectivity and offsets DataArrays");
    const auto c = readArray<long>(conn, path, what + " connectivity");
    const auto o = readArray<long>(offs, path, what + " offsets");
    long begin = 0;
    for (long end : o) {
        if (end < begin || end > static_cast<long>(c.size())) fail(path, what + ": offsets are not increasing within the connectivity");
        out.emplace_back(c.begin() + begin, c.begin() + end);
        begin = end;
    }
    return out;
}
}  // namespace

Mesh readVtpMesh(const std::string& path) {
    tinyxml2::XMLDocument doc;
    if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) fail(path, std::string("cannot read: ") + doc.ErrorStr());
    const XMLElement* root = doc.FirstChildElement("VTKFile");
    if (!root || !root->Attribute("type") || std::string(root->Attribute("type")) != "PolyData")
        fail(path, "not a VTK PolyData file");
    const XMLElement* poly = root->FirstChildElement("PolyData");
    if (!poly) fail(path, "no PolyData element");
    Mesh mesh;
    // Several pieces are one mesh: each piece's indices are offset by the points before it.
    for (const XMLElement* piece = poly->FirstChildElement("Piece"); piece; piece = piece->NextSiblingElement("Piece")) {
        const size_t base = mesh.positions.size();
        const XMLElement* points = piece->FirstChildElement("Points");
        const XMLElement* array = points ? points->FirstChildElement("DataArray") : nullptr;
        if (!array) fail(path, "a Piece has no Points DataArray");
        const auto xyz = readArray<double>(array, path, "Points");
        if (xyz.size() % 3) fail(path, "Points: the number of values is not a multiple of 3");
        for (size_t i = 0; i < xyz.size(); i += 3) mesh.positions.push_back({xyz[i], xyz[i + 1], xyz[i + 2]});
        const size_t count = mesh.positions.size() - base;
        auto add = [&](long a, long b, long c) {
            for (long i : {a, b, c})
                if (i < 0 || static_cast<size_t>(i) >= count)
                    fail(path, "a polygon refers to point " + std::to_string(i) + " of " + std::to_string(count));
            if (a == b || b == c || a == c) return;  // degenerate: nothing to draw or snap to
            mesh.triangles.push_back({unsigned(base + a), unsigned(base + b), unsigned(base + c)});
        };
        for (const auto& cell : readCells(piece->FirstChildElement("Polys"), path, "Polys"))
            for (size_t k = 1; k + 1 < cell.size(); ++k) add(cell[0], cell[k], cell[k + 1]);
        // A strip's every other triangle is wound the other way round.
        for (const auto& cell : readCells(piece->FirstChildElement("Strips"), path, "Strips"))
            for (size_t k = 0; k + 2 < cell.size(); ++k)
                k % 2 ? add(cell[k + 1], cell[k], cell[k + 2]) : add(cell[k], cell[k + 1], cell[k + 2]);
    }
    computeVertexNormals(mesh);
    return mesh;
}

}  // namespace sinew::server

// Bone surfaces: VTK PolyData (.vtp) meshes, as the front end draws them and
// as "snap to bone" (Delp et al. 1990's muscle editor) searches them.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace sinew::server {

/// A triangle mesh in its segment's frame (m).
struct Mesh {
    std::vector<std::array<double, 3>> positions;
    std::vector<std::array<unsigned, 3>> triangles;
    std::vector<std::array<double, 3>> normals;  ///< per vertex, unit (0 where no triangle touches it)
};

/// Reads a VTK XML PolyData file with ASCII DataArrays: its points, and its
/// polygons split into triangles (a fan from each polygon's first vertex).
/// Triangle strips are split too; verts and lines are ignored. Computes the
/// normals. Throws std::runtime_error naming the file and what is wrong
/// (unreadable, not PolyData, binary data, indices out of range).
Mesh readVtpMesh(const std::string& path);

/// Per-vertex normals: the area-weighted sum of the adjacent triangles' normals.
void computeVertexNormals(Mesh& mesh);

struct NearestPoint {
    std::array<double, 3> point{0, 0, 0};
    double distance = -1.0;  ///< < 0: the mesh has no triangles
};
/// The point of the mesh's triangles nearest to `p` (Ericson, Real-Time
/// Collision Detection, 5.1.5: closest point on a triangle).
NearestPoint nearestPointOnMesh(const Mesh& mesh, const std::array<double, 3>& p);

/// True for the file names the server reads as meshes (.vtp).
bool isMeshFileName(const std::string& file);

/// Meshes by file name, found in a list of folders and read once.
class MeshCache {
public:
    explicit MeshCache(std::vector<std::string> folders) : folders_(std::move(folders)) {}
    /// The full path of `file` in the first folder holding it, or "". `file`
    /// must be a plain name (no folder parts): the caller checks.
    std::string locate(const std::string& file) const;
    /// The mesh (read on first use), or null when no folder holds it. Throws
    /// std::runtime_error if the file exists but cannot be read.
    std::shared_ptr<const Mesh> find(const std::string& file);
    /// Its JSON text for GET /api/mesh, made once.
    std::shared_ptr<const std::string> json(const std::string& file);
    const std::vector<std::string>& folders() const { return folders_; }

private:
    std::vector<std::string> folders_;
    std::mutex mutex_;
    std::map<std::string, std::shared_ptr<const Mesh>> meshes_;
    std::map<std::string, std::shared_ptr<const std::string>> json_;
};

}  // namespace sinew::server

// Reading and writing raw triangle-mesh files (OBJ, OFF, PLY, STL) without losing anything:
// every face is kept exactly as written (repeated indices, duplicates, non-manifold parts),
// polygons are split into triangle fans, and vertices keep their file order.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "wavemesh/wavemesh.h"

namespace meshio {

// Reads `path` into `mesh`; the format is chosen by the extension (.obj .off .ply .stl, any
// case). On failure returns false and sets `error` to a message naming the file and the
// problem (missing file, unknown extension, malformed line or header, index out of range,
// truncated binary data). Binary STL and ASCII STL are both accepted; STL has no shared
// vertices, so identical positions are welded into one vertex.
bool readMesh(const std::string& path, wavemesh::Mesh* mesh, std::string* error);

// Writes `mesh` to `path` as .obj, .off or .ply (binary little-endian PLY), chosen by the
// extension. The file is written to a temporary name beside `path` and renamed at the end,
// so a failed write never leaves a half-written file. On failure returns false and sets
// `error`.
bool writeMesh(const std::string& path, const wavemesh::Mesh& mesh, std::string* error);

// ---- Additions beyond the original interface ---------------------------------------------

// What readMesh saw in the file besides the mesh itself.
struct ReadReport {
  std::string format;   // "OBJ", "OFF", "PLY ascii", "PLY binary_little_endian",
                        // "PLY binary_big_endian", "STL binary" or "STL ascii"
  size_t faces = 0;     // faces in the file, a polygon counting once (STL: facets)
  size_t polygons = 0;  // faces with more than 3 vertices, split into triangle fans
  size_t welded = 0;    // STL only: corners merged into an earlier identical position
};

// readMesh that also fills `report` (may be null). On failure `mesh` is left empty.
bool readMesh(const std::string& path, wavemesh::Mesh* mesh, std::string* error,
              ReadReport* report);

// readMesh on bytes already in memory: `name` (a file name or path) picks the format by its
// extension and names the data in error messages. For in-memory pipelines and fuzzing.
bool parseMesh(const std::string& name, std::string_view data, wavemesh::Mesh* mesh, std::string* error,
               ReadReport* report = nullptr);

// Whether the extension of `path` names a format readMesh / writeMesh handles.
bool canReadMesh(const std::string& path);
bool canWriteMesh(const std::string& path);

// Reads a whole file into `data`. On failure returns false and sets `error` (naming the file).
bool readFile(const std::string& path, std::string* data, std::string* error);

// Writes `size` bytes to `path` through a temporary file beside it (`path` + ".tmp-XXXXXXXX")
// that is renamed over `path` at the end and removed on any failure.
bool writeFileAtomic(const std::string& path, const void* data, size_t size, std::string* error);

}  // namespace meshio

// Reading and writing raw triangle-mesh files (OBJ, OFF, PLY, STL) without losing anything:
// every face is kept exactly as written (repeated indices, duplicates, non-manifold parts),
// polygons are split into triangle fans, and vertices keep their file order.
#pragma once

#include <string>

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

}  // namespace meshio

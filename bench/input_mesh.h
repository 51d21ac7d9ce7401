// The meshes the bench reads: which files the command line names, and each file read once
// for all the bit depths of a run. Both codecs are measured on the same triangles over the
// referenced vertices only (CompactMesh), so that bpv counts the same vertices for both and
// unreferenced vertices, which Wavemesh drops, cost neither codec anything.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "wavemesh/wavemesh.h"

namespace wmbench {

// The triangles of a mesh over its referenced vertices only, renumbered in file order.
struct CompactMesh {
  std::vector<float> positions;   // 3 per vertex
  std::vector<uint32_t> indices;  // 3 per triangle
  size_t vertexCount() const { return positions.size() / 3; }
  size_t triangleCount() const { return indices.size() / 3; }
};

CompactMesh compact(const wavemesh::Mesh& mesh);

// A mesh file as read, once for all the bit depths of a run.
struct InputMesh {
  std::string path;
  std::string name;  // file name
  bool ok = false;
  std::string error;    // why it could not be read
  wavemesh::Mesh mesh;  // as read (Wavemesh encodes this)
  CompactMesh input;    // its referenced vertices and triangles (Draco and the checks use this)
};

// Reads `path`, reporting progress and any failure on stderr; never throws.
InputMesh readInput(const std::string& path);

// The files the command line names: a file as given, a directory as the .obj .off .ply .stl
// files in it (not recursive), sorted by name, so that a run over a folder is reproducible.
std::vector<std::string> meshFiles(const std::vector<std::string>& inputs);

}  // namespace wmbench

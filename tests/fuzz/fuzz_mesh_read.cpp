// The OBJ / OFF / PLY / STL readers of transcoder/mesh_io.h, on bytes in memory: the first
// byte picks the format, the rest is the file. A mesh that reads must be consistent: three
// coordinates per vertex, three indices per triangle, every index below the vertex count.
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_util.h"
#include "mesh_io.h"

using wavemesh_fuzz::finding;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* const kNames[] = {"fuzz.obj", "fuzz.off", "fuzz.ply", "fuzz.stl"};
  const char* name = kNames[data[0] % 4];
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  wavemesh::Mesh mesh;
  std::string error;
  meshio::ReadReport report;
  if (!meshio::parseMesh(name, text, &mesh, &error, &report)) {
    if (error.empty()) finding(std::string(name) + ": failed without a message");
    return 0;
  }
  if (mesh.positions.size() % 3 != 0 || mesh.indices.size() % 3 != 0) finding("arrays not in threes");
  for (uint32_t i : mesh.indices)
    if (i >= mesh.vertexCount()) finding(std::string(name) + ": index " + std::to_string(i) + " out of range");
  return 0;
}

#include "input_mesh.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <limits>
#include <system_error>

#include "mesh_io.h"
#include "text_format.h"

namespace wmbench {

namespace fs = std::filesystem;

CompactMesh compact(const wavemesh::Mesh& mesh) {
  const uint32_t kUnused = std::numeric_limits<uint32_t>::max();
  std::vector<uint32_t> remap(mesh.vertexCount(), kUnused);
  CompactMesh out;
  out.indices.reserve(mesh.indices.size());
  uint32_t next = 0;
  for (uint32_t v : mesh.indices) {
    if (remap[v] == kUnused) {
      remap[v] = next++;
      out.positions.insert(out.positions.end(), mesh.positions.begin() + 3 * size_t{v},
                           mesh.positions.begin() + 3 * size_t{v} + 3);
    }
    out.indices.push_back(remap[v]);
  }
  return out;
}

InputMesh readInput(const std::string& path) {
  InputMesh in;
  in.path = path;
  in.name = fs::path(path).filename().string();
  progress("reading " + path);
  std::string error;
  if (!meshio::readMesh(path, &in.mesh, &error)) {
    in.error = "read: " + error;
    progress(in.name + ": " + in.error);
    return in;
  }
  in.ok = true;
  in.input = compact(in.mesh);
  progress(format("%s: %zu vertices, %zu triangles", in.name.c_str(), in.input.vertexCount(),
                  in.input.triangleCount()));
  return in;
}

namespace {

bool isMeshFile(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl";
}

}  // namespace

std::vector<std::string> meshFiles(const std::vector<std::string>& inputs) {
  std::vector<std::string> files;
  for (const std::string& input : inputs) {
    std::error_code ec;
    if (!fs::is_directory(input, ec)) {
      files.push_back(input);
      continue;
    }
    std::vector<std::string> found;
    for (const fs::directory_entry& entry : fs::directory_iterator(input, ec)) {
      std::error_code entry_ec;
      if (entry.is_regular_file(entry_ec) && isMeshFile(entry.path())) {
        found.push_back(entry.path().string());
      }
    }
    if (ec) progress("cannot list " + input + ": " + ec.message());
    if (found.empty()) progress("no mesh files in " + input);
    std::sort(found.begin(), found.end());
    files.insert(files.end(), found.begin(), found.end());
  }
  return files;
}

}  // namespace wmbench

// wavemesh-make-samples FOLDER: writes the sample meshes of samples/README.md into FOLDER.
// Every mesh comes from the deterministic generators of tests/support, so running this again
// rewrites the same files.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "mesh_generators.h"
#include "mesh_io.h"
#include "sample_folder.h"

namespace {

struct Sample {
  const char* file;
  wavemesh::Mesh mesh;
};

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path folder;
  const int rc = wavemesh_samples::prepareOutputFolder(argc, argv, "wavemesh-make-samples", &folder);
  if (rc != 0) return rc;
  std::error_code ec;
  const std::vector<Sample> samples = {
      // Irregular closed genus-0 mesh, valences 3 to 12, on a bumpy sphere.
      {"bumpy-sphere.obj", wavemesh_test::randomIrregular(2500, 2024)},
      // The icosahedron subdivided 1:4 four times: 2562 vertices, every level regular.
      {"subdivided-icosahedron.obj", wavemesh_test::loopSubdividedIcosahedron(4)},
      // A 48 x 24 torus with a 6 x 4-quad hole: genus 1 with one boundary loop.
      {"torus-with-boundary.ply", wavemesh_test::torusWithHole(48, 24, 6, 4)},
  };
  int failures = 0;
  for (const Sample& s : samples) {
    const std::string path = (folder / s.file).string();
    std::string error;
    if (!meshio::writeMesh(path, s.mesh, &error)) {
      std::fprintf(stderr, "%s\n", error.c_str());
      ++failures;
      continue;
    }
    std::printf("%s: %zu vertices, %zu triangles, %llu bytes\n", path.c_str(),
                s.mesh.vertexCount(), s.mesh.triangleCount(),
                static_cast<unsigned long long>(std::filesystem::file_size(path, ec)));
  }
  return failures == 0 ? 0 : 1;
}

// Everything the bench does with the Draco library, so that one place says how Draco is
// asked to compress: positions only, quantized to the same number of bits as Wavemesh's
// grid, at compression level L = SetSpeedOptions(10 - L, 10 - L) (cl7 = (3, 3), cl10 =
// (0, 0)), which is what Draco's own tools do with -cl.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "draco/mesh/mesh.h"
#include "input_mesh.h"
#include "stats.h"

namespace wmbench {

// Draco crashes on non-finite coordinates, so such meshes are not given to it.
bool dracoCanEncode(const CompactMesh& mesh);
extern const char* const kDracoSkipped;  // the error for a mesh dracoCanEncode refuses

// The mesh as a draco::Mesh with one float POSITION attribute, built outside the timings.
std::unique_ptr<draco::Mesh> toDraco(const CompactMesh& mesh);

// Sizes and median times of `runs` encodes and decodes.
struct DracoFigures {
  bool ok = false;
  std::string error;
  uint64_t bytes = 0;
  double bpv = kNaN;  // 8 * bytes / `vertices`
  double encode_ms = kNaN;
  double decode_ms = kNaN;
  uint64_t decoded_faces = 0;  // Draco may drop degenerate triangles
};

DracoFigures runDraco(const draco::Mesh& mesh, size_t vertices, int bits, int level, int runs);

// One encode and one decode, untimed: the stream's size and the decoded mesh, for measuring
// its distance to the original.
struct DracoRoundTrip {
  bool ok = false;
  std::string error;
  uint64_t bytes = 0;
  std::vector<float> positions;   // 3 per decoded point
  std::vector<uint32_t> indices;  // 3 per decoded face
};

DracoRoundTrip dracoRoundTrip(const CompactMesh& mesh, int bits, int level);

}  // namespace wmbench

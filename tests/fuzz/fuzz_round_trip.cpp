// Lossless round trip of any small triangle list: the fuzzer's bytes become a mesh
// (degenerate, duplicate and non-manifold triangles included), which is encoded and decoded;
// the full decode must be the lossless reproduction of the input (tests/support/
// lossless_check.h, as the lossless tests check it) and every coarser level consistent.
//
// Bytes: [bits-8 (mod 17)] [flags] [vertex count - 1] then per vertex 3 x int16 (flags bit 0
// clear: coordinate = value / 16) or 3 x float32 bit patterns (bit 0 set; non-finite ones
// become 0), then 3 bytes per triangle (indices mod the vertex count), at most 300.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_util.h"
#include "lossless_check.h"
#include "wavemesh/wavemesh.h"

using wavemesh_fuzz::Bytes;
using wavemesh_fuzz::finding;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Bytes in(data, size);
  const int bits = 8 + in.u8() % 17;
  const uint8_t flags = in.u8();
  const bool rawFloats = flags & 1;
  const size_t vertices = size_t{in.u8()} + 1;
  wavemesh::Mesh mesh;
  for (size_t v = 0; v < 3 * vertices; ++v) {
    float x;
    if (rawFloats) {
      const uint32_t u = in.u32();
      std::memcpy(&x, &u, 4);
      if (!std::isfinite(x)) x = 0;
    } else {
      x = static_cast<float>(static_cast<int16_t>(in.u16())) / 16.0f;
    }
    mesh.positions.push_back(x);
  }
  while (in.left() >= 3 && mesh.triangleCount() < 300)
    for (int c = 0; c < 3; ++c) mesh.indices.push_back(in.u8() % vertices);
  if (mesh.indices.empty()) return 0;

  wavemesh::EncodeOptions options;
  options.position_bits = bits;
  options.effort = (flags >> 1) & 1;
  options.prediction = flags & 4 ? wavemesh::EncodeOptions::Prediction::kMidpointOnly
                                 : wavemesh::EncodeOptions::Prediction::kAdaptive;
  std::vector<uint8_t> stream;
  wavemesh::StreamInfo info;
  const wavemesh::Status encoded = wavemesh::encode(mesh, options, &stream, &info);
  if (!encoded.ok()) {
    // Small finite coordinates are always encodable; huge ones may overflow the grid's range.
    if (!rawFloats) finding("encode failed: " + encoded.message);
    return 0;
  }
  wavemesh::DecodedMesh decoded;
  const wavemesh::Status s = wavemesh::decode(stream.data(), stream.size(), &decoded);
  if (!s.ok()) finding("decode of the encoder's stream failed: " + s.message);
  const std::string mismatch = wavemesh_test::losslessMismatch(mesh, decoded, bits);
  if (!mismatch.empty()) finding("not lossless: " + mismatch);
  for (int level = 0; level + 1 < decoded.level_count; ++level) {
    wavemesh::DecodedMesh coarse;
    const wavemesh::Status c = wavemesh::decode(stream.data(), stream.size(), &coarse, level);
    if (!c.ok()) finding("decode at level " + std::to_string(level) + " failed: " + c.message);
    const std::string problem = wavemesh_test::structuralProblem(coarse, bits);
    if (!problem.empty()) finding("level " + std::to_string(level) + " inconsistent: " + problem);
  }
  return 0;
}

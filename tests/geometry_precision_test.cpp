// Since stream version 5 each level's geometry says whether its predictions are in whole
// grid units or in quarter units (spec/bitstream.md 7.1, 7.8). The encoder picks per level,
// so both precisions, and every residue class of the quarter-unit coding, must round-trip
// exactly. Checked on generated meshes where both occur, which the test verifies by reading
// the precision bit of every level's geometry payload, with the flag's model carried from
// level to level as the decoder carries it.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "../codec/src/entropy.h"
#include "../codec/src/stream_format.h"
#include "../codec/src/stream_header.h"
#include "lossless_check.h"
#include "mesh_generators.h"

namespace {

// The precision bit of every refinement level's geometry payload, in level order.
std::vector<int> precisionBits(const std::vector<uint8_t>& stream) {
  wavemesh::StreamHeader header;
  size_t offset = 0;
  EXPECT_TRUE(wavemesh::parseHeader(stream.data(), stream.size(), &header, &offset).ok());
  std::vector<int> bits;
  wavemesh::BitModel fraction;  // one model for the whole stream, as GeometryModels::fraction
  for (size_t level = 0; level < header.levels.size(); ++level) {
    const size_t size = static_cast<size_t>(header.levels[level].chunkBytes);
    EXPECT_LE(offset + size, stream.size());
    if (offset + size > stream.size()) break;
    std::vector<wavemesh::SubStream> parts;
    EXPECT_TRUE(wavemesh::splitChunk(stream.data() + offset, size - wavemesh::kCheckBytes, &parts));
    offset += size;
    if (level == 0) continue;
    const wavemesh::SubStream* geometry = wavemesh::findSubStream(parts, wavemesh::kResiduals);
    EXPECT_NE(geometry, nullptr);
    if (geometry == nullptr) break;
    wavemesh::RangeDecoder rc(geometry->data, geometry->size);
    bits.push_back(rc.decode(fraction));
  }
  return bits;
}

struct Case {
  std::string name;
  wavemesh::Mesh mesh;
};

TEST(GeometryPrecision, WholeAndQuarterUnitLevelsRoundTrip) {
  const std::vector<Case> cases = {
      {"icosahedron-5", wavemesh_test::loopSubdividedIcosahedron(5)},
      {"torus", wavemesh_test::torus(48, 96)},
      {"open-grid", wavemesh_test::openGrid(60, 50)},
      {"random-irregular", wavemesh_test::randomIrregular(6000, 7)},
  };
  int whole = 0, quarter = 0;
  for (const Case& c : cases) {
    for (int bits : {8, 10, 12, 16}) {
      SCOPED_TRACE(c.name + " at " + std::to_string(bits) + " bits");
      wavemesh::EncodeOptions options;
      options.position_bits = bits;
      std::vector<uint8_t> stream;
      ASSERT_TRUE(wavemesh::encode(c.mesh, options, &stream).ok());
      for (int b : precisionBits(stream)) (b ? quarter : whole) += 1;
      wavemesh::DecodedMesh decoded;
      ASSERT_TRUE(wavemesh::decode(stream.data(), stream.size(), &decoded).ok());
      EXPECT_EQ(wavemesh_test::losslessMismatch(c.mesh, decoded, bits), "");
    }
  }
  // Both precisions must have been exercised, or the test proves nothing about one of them.
  EXPECT_GT(whole, 0);
  EXPECT_GT(quarter, 0);
  std::printf("levels in whole units: %d, in quarter units: %d\n", whole, quarter);
}

// Found by fuzz_round_trip: a mesh whose extent is so small that the grid step,
// extent / (2^bits - 1), is a subnormal float. The header stores the step as a float32, which
// below 2^-126 keeps only a few significant bits, so origin + q * step lands far from the grid
// point the encoder quantized to (here the far corner came back at 0.9 times its place). The
// encoder must either refuse such a mesh or give it back on its grid.
TEST(GeometryPrecision, SubnormalGridStepIsRefusedOrLossless) {
  float tiny;
  const uint32_t pattern = 0x474;  // 1140 * 2^-149, about 1.6e-42
  std::memcpy(&tiny, &pattern, 4);
  for (int bits : {10, 14, 24}) {
    SCOPED_TRACE(std::to_string(bits) + " bits");
    wavemesh::Mesh mesh;
    mesh.positions = {0, 0, 0, tiny, 0, 0, 0, tiny, 0};
    mesh.indices = {0, 1, 2};
    wavemesh::EncodeOptions options;
    options.position_bits = bits;
    std::vector<uint8_t> stream;
    const wavemesh::Status s = wavemesh::encode(mesh, options, &stream);
    if (!s.ok()) {
      EXPECT_EQ(s.code, wavemesh::StatusCode::kInvalidArgument);
      continue;
    }
    wavemesh::DecodedMesh decoded;
    ASSERT_TRUE(wavemesh::decode(stream.data(), stream.size(), &decoded).ok());
    EXPECT_EQ(wavemesh_test::losslessMismatch(mesh, decoded, bits), "");
  }
}

}  // namespace

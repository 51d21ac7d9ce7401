// A vertex shared by a huge number of triangles (a fan triangulation of a disk, a cone's
// apex) is valid input; every search around a vertex must walk the smaller star, or such a
// mesh costs quadratic time. These round trips run in well under a second when that holds.
#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"
#include "wavemesh/wavemesh.h"

namespace {

// A wavy disk: one centre vertex and `n` rim vertices, n triangles around the centre.
wavemesh::Mesh fan(uint32_t n, bool closedByCone) {
  wavemesh::Mesh m;
  m.positions = {0, 0, 0};
  for (uint32_t i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    m.positions.insert(m.positions.end(), {float(std::cos(a)), float(std::sin(a)), float(0.1 * std::sin(7 * a))});
  }
  for (uint32_t i = 0; i < n; ++i) m.indices.insert(m.indices.end(), {0, 1 + i, 1 + (i + 1) % n});
  if (closedByCone) {  // a second apex below: two vertices of valence n
    m.positions.insert(m.positions.end(), {0, 0, -1});
    for (uint32_t i = 0; i < n; ++i) m.indices.insert(m.indices.end(), {n + 1, 1 + (i + 1) % n, 1 + i});
  }
  return m;
}

TEST(HighValence, OpenFanRoundTrips) {
  const wavemesh::Mesh m = fan(200000, false);
  wavemesh::EncodeOptions options;
  options.position_bits = 16;
  std::vector<uint8_t> stream;
  ASSERT_TRUE(wavemesh_test::isOk(wavemesh::encode(m, options, &stream)));
  wavemesh::DecodedMesh out;
  ASSERT_TRUE(wavemesh_test::isOk(wavemesh::decode(stream.data(), stream.size(), &out)));
  EXPECT_TRUE(wavemesh_test::isLossless(m, out, 16));
}

TEST(HighValence, DoubleConeRoundTrips) {
  const wavemesh::Mesh m = fan(100000, true);
  std::vector<uint8_t> stream;
  ASSERT_TRUE(wavemesh_test::isOk(wavemesh::encode(m, wavemesh::EncodeOptions(), &stream)));
  wavemesh::DecodedMesh out;
  ASSERT_TRUE(wavemesh_test::isOk(wavemesh::decode(stream.data(), stream.size(), &out)));
  EXPECT_TRUE(wavemesh_test::isLossless(m, out, 14));
}

}  // namespace

// The base mesh and the side data each have two codings since stream version 4 (a list of
// recent vertices or not, positions predicted from the base triangles or from the previous
// vertex; side triangles by pattern and id differences). The encoder picks per payload, so
// both ways of each must round-trip exactly: checked on generated bases chosen so that every
// mode occurs, which the test verifies by reading each payload's first decision.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <set>
#include <random>
#include <string>
#include <vector>

#include "../codec/src/base_mesh_coder.h"
#include "../codec/src/base_traversal.h"
#include "../codec/src/entropy.h"
#include "../codec/src/side_data.h"
#include "../codec/src/stream_format.h"
#include "../codec/src/stream_header.h"
#include "fuzz/fuzz_util.h"  // repairChecks: a crafted stream past its CRCs
#include "mesh_generators.h"
#include "wavemesh/wavemesh.h"

namespace {

// Vertices renumbered by first appearance, as the base coding requires; positions follow.
void numberByFirstAppearance(const wavemesh::Mesh& mesh, int bits, std::vector<uint32_t>* tris,
                             std::vector<int32_t>* positions) {
  std::vector<int64_t> id(mesh.vertexCount(), -1);
  float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], mesh.positions[i]);
    hi[i % 3] = std::max(hi[i % 3], mesh.positions[i]);
  }
  const double maxq = static_cast<double>((1 << bits) - 1);
  tris->clear();
  positions->clear();
  for (uint32_t v : mesh.indices) {
    if (id[v] < 0) {
      id[v] = static_cast<int64_t>(positions->size() / 3);
      for (int ax = 0; ax < 3; ++ax) {
        const double extent = hi[ax] > lo[ax] ? hi[ax] - lo[ax] : 1.0;
        positions->push_back(static_cast<int32_t>((mesh.positions[3 * v + ax] - lo[ax]) / extent * maxq + 0.5));
      }
    }
    tris->push_back(static_cast<uint32_t>(id[v]));
  }
}

// The first decision of a payload: the mode bit of both base codings.
int modeBit(const std::vector<uint8_t>& payload) {
  wavemesh::RangeDecoder rc(payload.data(), payload.size());
  wavemesh::BitModel model;
  return rc.decode(model);
}

// The base geometry's coding: 0 from the previous vertex, 1 from the triangles, 2 raw (its
// first two bits, 4.2).
int geometryMode(const std::vector<uint8_t>& payload) {
  wavemesh::RangeDecoder rc(payload.data(), payload.size());
  wavemesh::BitModel raw, predicted;
  return rc.decode(raw) ? 2 : rc.decode(predicted);
}

TEST(BaseCoding, BothCodingsRoundTrip) {
  const std::vector<wavemesh::Mesh> bases = {
      wavemesh_test::triangleSoup(1, 7),  // one triangle: nothing to gain, the plain codings
      wavemesh_test::triangleSoup(300, 11),
      wavemesh_test::openGrid(30, 20),
      wavemesh_test::randomIrregular(2000, 5),
      wavemesh_test::loopSubdividedIcosahedron(2),
  };
  int connectivityModes[2] = {0, 0}, geometryModes[3] = {0, 0, 0};
  for (size_t i = 0; i < bases.size(); ++i) {
    SCOPED_TRACE("base " + std::to_string(i));
    for (int bits : {8, 14, 24}) {
      std::vector<uint32_t> tris;
      std::vector<int32_t> positions;
      numberByFirstAppearance(bases[i], bits, &tris, &positions);
      const uint32_t vertices = static_cast<uint32_t>(positions.size() / 3);
      const uint32_t triangles = static_cast<uint32_t>(tris.size() / 3);

      const std::vector<uint8_t> connectivity = wavemesh::encodeBaseConnectivity(tris);
      std::vector<uint32_t> decodedTris;
      ASSERT_TRUE(wavemesh::decodeBaseConnectivity(connectivity.data(), connectivity.size(), vertices, triangles,
                                                   &decodedTris));
      EXPECT_EQ(decodedTris, tris);
      ++connectivityModes[modeBit(connectivity)];

      const std::vector<uint8_t> geometry = wavemesh::encodeBaseGeometry(positions, tris, bits);
      std::vector<int32_t> decodedPositions;
      ASSERT_TRUE(wavemesh::decodeBaseGeometry(geometry.data(), geometry.size(), vertices, bits, tris,
                                               &decodedPositions));
      EXPECT_EQ(decodedPositions, positions);
      ++geometryModes[geometryMode(geometry)];

    }
  }
  // Every mode was exercised (the test data would otherwise prove nothing about one of them).
  EXPECT_GT(connectivityModes[0], 0);
  EXPECT_GT(connectivityModes[1], 0);
  EXPECT_GT(geometryModes[0], 0);
  EXPECT_GT(geometryModes[1], 0);
  EXPECT_GT(geometryModes[2], 0);
}

TEST(SideCoding, SideTrianglesOfEveryPatternRoundTrip) {
  std::mt19937 rng(20261212);
  for (uint32_t outputVertices : {1u, 2u, 50u, 100000u}) {
    SCOPED_TRACE("output vertices " + std::to_string(outputVertices));
    wavemesh::SideData side;
    std::uniform_int_distribution<uint32_t> id(0, outputVertices - 1);
    uint32_t last = 0;
    for (int t = 0; t < 400; ++t) {
      // Mostly near the previous triangle, as CAD slivers are, sometimes anywhere.
      const uint32_t a = t % 7 == 0 ? id(rng) : std::min(outputVertices - 1, last + id(rng) % 4);
      const uint32_t b = std::min(outputVertices - 1, a + id(rng) % 3);
      last = a;
      switch (t % 4) {
        case 0: side.sideTriangles.insert(side.sideTriangles.end(), {a, a, b}); break;
        case 1: side.sideTriangles.insert(side.sideTriangles.end(), {a, b, b}); break;
        case 2: side.sideTriangles.insert(side.sideTriangles.end(), {a, b, a}); break;
        default: side.sideTriangles.insert(side.sideTriangles.end(), {a, a, a}); break;
      }
    }
    uint32_t used = 0;
    for (uint32_t v : side.sideTriangles) used = std::max(used, v + 1);
    const std::vector<uint8_t> payload = wavemesh::encodeSideData(side, 12);
    wavemesh::SideData decoded;
    ASSERT_TRUE(wavemesh::decodeSideData(payload.data(), payload.size(), used, 400, 12, &decoded));
    EXPECT_EQ(decoded.sideTriangles, side.sideTriangles);
    EXPECT_TRUE(decoded.mergeCopy.empty());
    // Fewer side triangles allowed than coded: refused.
    EXPECT_FALSE(wavemesh::decodeSideData(payload.data(), payload.size(), used, 399, 12, &decoded));
  }
}

// The triangle of `t` starting at its smallest id, orientation kept.
std::array<uint32_t, 3> canonical(const uint32_t* t) {
  const int k = t[0] <= t[1] && t[0] <= t[2] ? 0 : t[1] <= t[2] ? 1 : 2;
  return {t[k], t[(k + 1) % 3], t[(k + 2) % 3]};
}

TEST(BaseTraversal, SameOrientedTrianglesEachReachedByAnEdge) {
  wavemesh::Mesh several = wavemesh_test::severalComponents();
  wavemesh_test::appendMesh(&several, wavemesh_test::openGrid(9, 7), 3.0);
  const std::vector<wavemesh::Mesh> meshes = {wavemesh_test::randomIrregular(3000, 3), wavemesh_test::openGrid(25, 12),
                                              several, wavemesh_test::torusWithHole(12, 16, 3, 4)};
  for (size_t i = 0; i < meshes.size(); ++i) {
    SCOPED_TRACE("mesh " + std::to_string(i));
    const std::vector<uint32_t>& in = meshes[i].indices;
    const std::vector<uint32_t> out = wavemesh::baseTraversalOrder(in, meshes[i].vertexCount());
    ASSERT_EQ(out.size(), in.size());
    std::multiset<std::array<uint32_t, 3>> a, b;
    for (size_t f = 0; f < in.size(); f += 3) a.insert(canonical(&in[f])), b.insert(canonical(&out[f]));
    EXPECT_EQ(a, b);
    // A triangle whose first edge is not a reversed edge of an earlier one starts a component:
    // then none of its edges is (components are walked whole, one after the other).
    std::set<std::pair<uint32_t, uint32_t>> seen;
    size_t starts = 0;
    for (size_t f = 0; f < out.size(); f += 3) {
      const uint32_t* t = &out[f];
      if (!seen.count({t[1], t[0]})) {
        ++starts;
        for (int k = 0; k < 3; ++k) EXPECT_FALSE(seen.count({t[(k + 1) % 3], t[k]})) << "triangle " << f / 3;
      }
      for (int k = 0; k < 3; ++k) seen.insert({t[k], t[(k + 1) % 3]});
    }
    // As many starts as components (these meshes' components share no vertex).
    std::vector<uint32_t> root(meshes[i].vertexCount());
    for (uint32_t v = 0; v < root.size(); ++v) root[v] = v;
    auto find = [&](uint32_t v) {
      while (root[v] != v) v = root[v] = root[root[v]];
      return v;
    };
    for (size_t f = 0; f < in.size(); f += 3)
      for (int k = 1; k < 3; ++k) root[find(in[f + k])] = find(in[f]);
    std::set<uint32_t> components;
    for (uint32_t v : in) components.insert(find(v));
    EXPECT_EQ(starts, components.size());
  }
  // Not an oriented manifold (an edge used twice in one direction): returned as it came.
  const std::vector<uint32_t> broken = {0, 1, 2, 0, 1, 3};
  EXPECT_EQ(wavemesh::baseTraversalOrder(broken, 4), broken);
}

// What the walk is for: on a large base its order codes in far fewer bytes than the
// triangles' spatial order (Morton order of a random irregular mesh's faces, as the encoder
// has them before any level is built).
TEST(BaseTraversal, CodesSmallerThanSpatialOrder) {
  const wavemesh::Mesh mesh = wavemesh_test::randomIrregular(4000, 9);
  std::vector<uint32_t> tris;
  std::vector<int32_t> positions;
  numberByFirstAppearance(mesh, 12, &tris, &positions);
  // Faces sorted by their first corner's position along a diagonal: an order with locality
  // but no adjacency, like the finest level's Morton order.
  std::vector<size_t> order(tris.size() / 3);
  for (size_t f = 0; f < order.size(); ++f) order[f] = f;
  auto key = [&](size_t f) { const int32_t* p = &positions[3 * size_t{tris[3 * f]}]; return p[0] + p[1] + p[2]; };
  std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) { return key(x) < key(y); });
  std::vector<uint32_t> spatial;
  for (size_t f : order) spatial.insert(spatial.end(), {tris[3 * f], tris[3 * f + 1], tris[3 * f + 2]});
  auto codedBytes = [&](std::vector<uint32_t> t) {
    // Renumbered by first appearance, as the encoder does before coding.
    std::vector<int64_t> id(positions.size() / 3, -1);
    int64_t next = 0;
    for (uint32_t& v : t) v = static_cast<uint32_t>(id[v] < 0 ? (id[v] = next++) : id[v]);
    return wavemesh::encodeBaseConnectivity(t).size();
  };
  const size_t walked = codedBytes(wavemesh::baseTraversalOrder(spatial, static_cast<uint32_t>(positions.size() / 3)));
  const size_t unwalked = codedBytes(spatial);
  std::printf("base connectivity of %zu triangles: %zu bytes walked, %zu in spatial order\n", order.size(), walked, unwalked);
  EXPECT_LT(2 * walked, unwalked);
}

// Where each base vertex first appears, found by brute force: baseCorners, which the base
// geometry's prediction and the attributes' BaseParents (spec 8.3) both take, must agree.
TEST(BaseCorners, AreTheFirstTriangleAndTheParallelogramVertex) {
  const std::vector<wavemesh::Mesh> bases = {wavemesh_test::randomIrregular(500, 21), wavemesh_test::openGrid(7, 5),
                                             wavemesh_test::severalComponents(), wavemesh_test::triangleSoup(20, 4)};
  for (size_t i = 0; i < bases.size(); ++i) {
    SCOPED_TRACE("base " + std::to_string(i));
    std::vector<uint32_t> tris;
    std::vector<int32_t> positions;
    numberByFirstAppearance(bases[i], 12, &tris, &positions);
    const uint32_t vertices = static_cast<uint32_t>(positions.size() / 3);
    const std::vector<wavemesh::BaseCorners> corners = wavemesh::baseCorners(tris, vertices);
    ASSERT_EQ(corners.size(), vertices);
    for (uint32_t v = 0; v < vertices; ++v) {
      size_t c = 0;
      while (tris[c] != v) ++c;
      const size_t t = c - c % 3;
      const uint32_t a = tris[t + (c + 1) % 3], b = tris[t + (c + 2) % 3];
      EXPECT_EQ(corners[v].a, a);
      EXPECT_EQ(corners[v].b, b);
      EXPECT_EQ(corners[v].knowA, a < v);
      EXPECT_EQ(corners[v].knowB, b < v);
      // The first earlier triangle holding the edge a-b, either way round.
      bool found = false;
      uint32_t opposite = 0;
      for (size_t u = 0; u < t && !found && a < v && b < v; u += 3) {
        for (int k = 0; k < 3 && !found; ++k) {
          const uint32_t x = tris[u + k], y = tris[u + (k + 1) % 3];
          if ((x == a && y == b) || (x == b && y == a)) found = true, opposite = tris[u + (k + 2) % 3];
        }
      }
      EXPECT_EQ(corners[v].hasOpposite, found) << "vertex " << v;
      if (found) {
        EXPECT_EQ(corners[v].opposite, opposite) << "vertex " << v;
      }
    }
  }
}

// Stream version 8: the merges in chunk 0 (kind 3), the extra vertices and side triangles in
// the last chunk only (kind 7), so that a coarse level does not carry them; read here by the
// framing alone, and the coarse prefix decodes without the last chunk.
TEST(SideCoding, SideTrianglesTravelInTheLastChunk) {
  wavemesh::Mesh mesh = wavemesh_test::loopSubdividedIcosahedron(3);
  const uint32_t n = static_cast<uint32_t>(mesh.vertexCount());
  // Degenerate triangles (side triangles), one on a vertex of its own (an extra vertex).
  mesh.indices.insert(mesh.indices.end(), {0, 0, 1, 5, 7, 5, 9, 9, 9});
  mesh.positions.insert(mesh.positions.end(), {0.25f, 0.5f, 0.125f});
  mesh.indices.insert(mesh.indices.end(), {n, n, 3});
  std::vector<uint8_t> stream;
  wavemesh::EncodeOptions options;
  options.position_bits = 12;
  ASSERT_TRUE(wavemesh::encode(mesh, options, &stream).ok());
  wavemesh::StreamHeader h;
  size_t offset = 0;
  ASSERT_TRUE(wavemesh::parseHeader(stream.data(), stream.size(), &h, &offset).ok());
  ASSERT_GT(h.levels.size(), 2u);
  const size_t last = h.levels.size() - 1;
  size_t chunk0End = 0;
  for (size_t k = 0; k < h.levels.size(); ++k) {
    std::vector<wavemesh::SubStream> parts;
    ASSERT_TRUE(wavemesh::splitChunk(stream.data() + offset, h.levels[k].chunkBytes - wavemesh::kCheckBytes, &parts));
    int kind3 = 0, kind7 = 0;
    for (const wavemesh::SubStream& p : parts) {
      wavemesh::SideData side;
      if (p.kind == wavemesh::kSideData) {
        ++kind3;
        ASSERT_TRUE(wavemesh::decodeSideData(p.data, p.size, h.levels[last].vertices, 0, 12, &side));
        EXPECT_TRUE(side.extraPositions.empty());
      }
      if (p.kind == wavemesh::kSideTriangles) {
        ++kind7;
        ASSERT_TRUE(wavemesh::decodeSideData(p.data, p.size, h.levels[last].vertices, 4, 12, &side));
        EXPECT_TRUE(side.mergeCopy.empty());
        EXPECT_EQ(side.sideTriangles.size(), 3u * 4);
        EXPECT_EQ(side.extraPositions.size(), 3u);
      }
    }
    EXPECT_EQ(kind3, k == 0 ? 1 : 0) << "chunk " << k;
    EXPECT_EQ(kind7, k == last ? 1 : 0) << "chunk " << k;
    offset += h.levels[k].chunkBytes;
    if (k == 0) chunk0End = offset;
  }
  // Crafted streams, their checks made to match (fuzz_util.h): every misplaced side datum is
  // refused with its message, never decoded into a wrong mesh.
  auto refused = [&](std::vector<uint8_t> bytes, const std::string& words) {
    wavemesh_fuzz::repairChecks(&bytes);
    wavemesh::DecodedMesh out;
    const wavemesh::Status s = wavemesh::decode(bytes.data(), bytes.size(), &out);
    EXPECT_EQ(s.code, wavemesh::StatusCode::kCorrupt) << words;
    EXPECT_NE(s.message.find(words), std::string::npos) << s.message;
  };
  const size_t lastChunk = stream.size() - h.levels[last].chunkBytes;
  size_t kind7 = 0;  // where the kind-7 payload starts
  std::vector<wavemesh::SubStream> parts;
  ASSERT_TRUE(wavemesh::splitChunk(stream.data() + lastChunk, h.levels[last].chunkBytes - wavemesh::kCheckBytes, &parts));
  for (const wavemesh::SubStream& p : parts)
    if (p.kind == wavemesh::kSideTriangles) kind7 = static_cast<size_t>(p.data - stream.data());
  ASSERT_GT(kind7, lastChunk + 2);
  ASSERT_EQ(stream[kind7 - 2], wavemesh::kSideTriangles);  // kind, then a one-byte size
  {
    std::vector<uint8_t> bytes = stream;  // kind 7 renamed to an unknown kind: the side triangles are missing
    bytes[kind7 - 2] = 0x55;
    refused(bytes, "side data does not match the header's counts");
  }
  // The header and chunk 0 alone: the base level, without the side triangles.
  wavemesh::DecodedMesh base, full;
  ASSERT_TRUE(wavemesh::decode(stream.data(), chunk0End, &base).ok());
  EXPECT_EQ(base.level, 0);
  EXPECT_EQ(base.mesh.triangleCount(), h.levels[0].triangles);
  ASSERT_TRUE(wavemesh::decode(stream.data(), stream.size(), &full).ok());
  EXPECT_EQ(full.mesh.triangleCount(), mesh.triangleCount());
  EXPECT_EQ(full.mesh.vertexCount(), mesh.vertexCount());
}

}  // namespace

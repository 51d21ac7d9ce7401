// The test meshes themselves: counts, topology, orientation, 1:4 structure, determinism.
// Everything the other suites assume of the generators is checked here, without the codec.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <numeric>
#include <set>

#include "lossless_check.h"
#include "mesh_generators.h"
#include "mesh_stats.h"

namespace {

using wavemesh::Mesh;
using namespace wavemesh_test;

// Six times the signed volume enclosed (positive for outward-oriented closed surfaces).
double signedVolume6(const Mesh& m) {
  double v = 0;
  for (size_t f = 0; f < m.triangleCount(); ++f) {
    const float* a = &m.positions[3 * m.indices[3 * f]];
    const float* b = &m.positions[3 * m.indices[3 * f + 1]];
    const float* c = &m.positions[3 * m.indices[3 * f + 2]];
    v += double(a[0]) * (double(b[1]) * c[2] - double(b[2]) * c[1]) -
         double(a[1]) * (double(b[0]) * c[2] - double(b[2]) * c[0]) +
         double(a[2]) * (double(b[0]) * c[1] - double(b[1]) * c[0]);
  }
  return v;
}

std::vector<uint32_t> valences(const Mesh& m) {
  std::set<std::pair<uint32_t, uint32_t>> edges;
  for (size_t f = 0; f < m.triangleCount(); ++f) {
    for (int k = 0; k < 3; ++k) {
      uint32_t a = m.indices[3 * f + k], b = m.indices[3 * f + (k + 1) % 3];
      edges.insert({std::min(a, b), std::max(a, b)});
    }
  }
  std::vector<uint32_t> val(m.vertexCount(), 0);
  for (auto& e : edges) ++val[e.first], ++val[e.second];
  return val;
}

bool sameMesh(const Mesh& a, const Mesh& b) {
  return a.indices == b.indices && a.positions.size() == b.positions.size() &&
         std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * 4) == 0;
}

bool allIndicesInRange(const Mesh& m) {
  return std::all_of(m.indices.begin(), m.indices.end(),
                     [&](uint32_t i) { return i < m.vertexCount(); });
}

bool allFinite(const Mesh& m) {
  return std::all_of(m.positions.begin(), m.positions.end(),
                     [](float x) { return std::isfinite(x); });
}

TEST(Generators, IcosahedronLevelsCountsAndTopology) {
  for (int levels = 0; levels <= 5; ++levels) {
    SCOPED_TRACE("levels = " + std::to_string(levels));
    const Mesh m = loopSubdividedIcosahedron(levels);
    const size_t p = size_t{1} << (2 * levels);
    EXPECT_EQ(m.vertexCount(), 10 * p + 2);
    EXPECT_EQ(m.triangleCount(), 20 * p);
    ASSERT_TRUE(allIndicesInRange(m));
    const Topology t = topology(m);
    EXPECT_EQ(t.vertices, m.vertexCount());
    EXPECT_EQ(t.euler(), 2);
    EXPECT_TRUE(t.closedManifoldOriented());
    EXPECT_GT(signedVolume6(m), 0) << "faces must point outward";
    for (size_t v = 0; v < m.vertexCount(); ++v) {
      const float* q = &m.positions[3 * v];
      ASSERT_NEAR(std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]), 1.0, 1e-6);
    }
    const std::vector<uint32_t> val = valences(m);
    for (size_t v = 0; v < m.vertexCount(); ++v) {
      ASSERT_EQ(val[v], v < 12 ? 5u : 6u) << "vertex " << v;
    }
  }
}

TEST(Generators, IcosahedronLevelIsExactOneToFourSubdivisionOfThePrevious) {
  for (int levels = 0; levels < 4; ++levels) {
    SCOPED_TRACE("levels = " + std::to_string(levels));
    const Mesh coarse = loopSubdividedIcosahedron(levels);
    const Mesh fine = loopSubdividedIcosahedron(levels + 1);
    const uint32_t oldCount = static_cast<uint32_t>(coarse.vertexCount());
    ASSERT_EQ(fine.triangleCount(), 4 * coarse.triangleCount());
    // Old vertices keep index and position.
    ASSERT_GE(fine.positions.size(), coarse.positions.size());
    EXPECT_EQ(0, std::memcmp(fine.positions.data(), coarse.positions.data(),
                             coarse.positions.size() * sizeof(float)));
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> midpoint;
    std::set<uint32_t> newVertices;
    auto edgeVertex = [&](uint32_t a, uint32_t b, uint32_t m) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = midpoint.emplace(key, m);
      EXPECT_EQ(it.first->second, m) << "edge " << a << "-" << b << " split twice";
      EXPECT_GE(m, oldCount);
      newVertices.insert(m);
    };
    for (size_t f = 0; f < coarse.triangleCount(); ++f) {
      const uint32_t a = coarse.indices[3 * f], b = coarse.indices[3 * f + 1],
                     c = coarse.indices[3 * f + 2];
      const uint32_t* s = &fine.indices[12 * f];
      const uint32_t ab = s[1], bc = s[5], ca = s[2];
      const std::vector<uint32_t> expected = {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca};
      ASSERT_EQ(std::vector<uint32_t>(s, s + 12), expected) << "coarse triangle " << f;
      edgeVertex(a, b, ab);
      edgeVertex(b, c, bc);
      edgeVertex(c, a, ca);
      // The new vertex lies on the sphere above the edge's midpoint.
      for (auto e : {std::array<uint32_t, 3>{a, b, ab}, std::array<uint32_t, 3>{b, c, bc}}) {
        double mid[3], n = 0;
        for (int k = 0; k < 3; ++k) {
          mid[k] = double(fine.positions[3 * e[0] + k]) + fine.positions[3 * e[1] + k];
          n += mid[k] * mid[k];
        }
        for (int k = 0; k < 3; ++k) {
          ASSERT_NEAR(fine.positions[3 * e[2] + k], mid[k] / std::sqrt(n), 1e-6);
        }
      }
    }
    EXPECT_EQ(newVertices.size(), fine.vertexCount() - oldCount) << "one vertex per edge";
  }
}

TEST(Generators, TorusIsClosedGenusOne) {
  for (auto rs : {std::pair<int, int>{3, 3}, {12, 8}, {40, 25}}) {
    const Mesh m = torus(rs.first, rs.second);
    EXPECT_EQ(m.vertexCount(), size_t(rs.first * rs.second));
    EXPECT_EQ(m.triangleCount(), size_t(2 * rs.first * rs.second));
    ASSERT_TRUE(allIndicesInRange(m));
    const Topology t = topology(m);
    EXPECT_EQ(t.euler(), 0);
    EXPECT_TRUE(t.closedManifoldOriented());
    EXPECT_GT(signedVolume6(m), 0);
    EXPECT_EQ(componentCount(m), 1u);
  }
}

TEST(Generators, TorusWithHoleIsGenusOneWithOneBoundary) {
  const Mesh m = torusWithHole(16, 10, 3, 2);
  ASSERT_TRUE(allIndicesInRange(m));
  EXPECT_EQ(m.triangleCount(), 2u * (16u * 10u - 3u * 2u));
  // The hole's inner vertices ((3 - 1) x (2 - 1)) are gone.
  EXPECT_EQ(m.vertexCount(), 16u * 10u - 2u);
  const Topology t = topology(m);
  EXPECT_EQ(t.vertices, m.vertexCount());
  EXPECT_EQ(t.euler(), -1);  // 2 - 2g - b with g = 1, b = 1
  EXPECT_EQ(t.boundaryEdges, 2u * (3u + 2u));
  EXPECT_EQ(t.nonManifoldEdges, 0u);
  EXPECT_EQ(t.nonManifoldVertices, 0u);
  EXPECT_EQ(t.orientationConflicts, 0u);
  EXPECT_EQ(componentCount(m), 1u);
}

TEST(Generators, OpenGridHasOneBoundaryAndNoise) {
  const Mesh m = openGrid(9, 7, 3);
  EXPECT_EQ(m.vertexCount(), 10u * 8u);
  EXPECT_EQ(m.triangleCount(), 2u * 9u * 7u);
  ASSERT_TRUE(allIndicesInRange(m));
  const Topology t = topology(m);
  EXPECT_EQ(t.euler(), 1);
  EXPECT_EQ(t.boundaryEdges, 2u * (9u + 7u));
  EXPECT_EQ(t.nonManifoldEdges, 0u);
  EXPECT_EQ(t.nonManifoldVertices, 0u);
  EXPECT_EQ(t.orientationConflicts, 0u);
  // Counter-clockwise seen from +z.
  for (size_t f = 0; f < m.triangleCount(); ++f) {
    const float* a = &m.positions[3 * m.indices[3 * f]];
    const float* b = &m.positions[3 * m.indices[3 * f + 1]];
    const float* c = &m.positions[3 * m.indices[3 * f + 2]];
    ASSERT_GT((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]), 0) << f;
  }
  // Both diagonals occur (alternating).
  std::set<bool> diagonals;
  for (size_t f = 0; f < m.triangleCount(); f += 2) {
    diagonals.insert(m.indices[3 * f + 2] == m.indices[3 * f + 4]);
  }
  EXPECT_EQ(diagonals.size(), 2u);
  float zmin = 1, zmax = -1;
  for (size_t v = 0; v < m.vertexCount(); ++v) {
    zmin = std::min(zmin, m.positions[3 * v + 2]);
    zmax = std::max(zmax, m.positions[3 * v + 2]);
  }
  EXPECT_GT(zmax - zmin, 0.01f);
  EXPECT_LE(zmax, 0.05f);
  EXPECT_GE(zmin, -0.05f);
  EXPECT_TRUE(sameMesh(m, openGrid(9, 7, 3)));
  EXPECT_FALSE(sameMesh(m, openGrid(9, 7, 4)));
}

TEST(Generators, SeveralComponentsAreFourClosedSurfaces) {
  const Mesh m = severalComponents();
  ASSERT_TRUE(allIndicesInRange(m));
  EXPECT_EQ(componentCount(m), 4u);
  const Topology t = topology(m);
  EXPECT_EQ(t.euler(), 2 + 2 + 2 + 0);
  EXPECT_TRUE(t.closedManifoldOriented());
  EXPECT_EQ(m.vertexCount(), 42u + 162u + 642u + 96u);
}

TEST(Generators, NonManifoldFinHasFinEdgesAndABowtieVertex) {
  const Mesh m = nonManifoldFin();
  ASSERT_TRUE(allIndicesInRange(m));
  const Topology t = topology(m);
  EXPECT_EQ(t.edgesWithThreeFaces, 1u);
  EXPECT_EQ(t.edgesWithFourFaces, 1u);
  EXPECT_EQ(t.nonManifoldEdges, 2u);
  // The bowtie vertex and the endpoints of the two fin edges are non-manifold by fan count.
  EXPECT_GE(t.nonManifoldVertices, 1u);
  EXPECT_EQ(t.degenerateFaces, 0u);
  EXPECT_EQ(componentCount(m), 1u);
  EXPECT_EQ(m.vertexCount(), 42u + 3u + 11u);

  const Mesh edgeOnly = nonManifoldEdgeOnly();
  const Topology te = topology(edgeOnly);
  EXPECT_EQ(te.nonManifoldEdges, 2u);
  EXPECT_EQ(componentCount(edgeOnly), 1u);

  const Mesh vertexOnly = nonManifoldVertexOnly();
  const Topology tv = topology(vertexOnly);
  EXPECT_EQ(tv.nonManifoldEdges, 0u);
  EXPECT_EQ(tv.boundaryEdges, 0u);
  EXPECT_EQ(tv.orientationConflicts, 0u);
  EXPECT_EQ(tv.nonManifoldVertices, 1u);
  EXPECT_EQ(componentCount(vertexOnly), 1u);
  EXPECT_EQ(tv.euler(), 2 + 2 - 1);  // two spheres glued at one vertex
  EXPECT_GT(signedVolume6(vertexOnly), 0);
}

TEST(Generators, TriangleSoupIsDisconnected) {
  const Mesh m = triangleSoup(100, 9);
  EXPECT_EQ(m.vertexCount(), 300u);
  EXPECT_EQ(m.triangleCount(), 100u);
  ASSERT_TRUE(allIndicesInRange(m));
  EXPECT_EQ(componentCount(m), 100u);
  EXPECT_EQ(topology(m).boundaryEdges, 300u);
  std::set<std::array<float, 3>> distinct;
  for (size_t v = 0; v < m.vertexCount(); ++v) {
    distinct.insert({m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]});
  }
  EXPECT_EQ(distinct.size(), 300u);
  EXPECT_TRUE(sameMesh(m, triangleSoup(100, 9)));
  EXPECT_FALSE(sameMesh(m, triangleSoup(100, 10)));
}

TEST(Generators, RandomIrregularIsClosedGenusZeroAndIrregular) {
  for (uint32_t target : {12u, 13u, 200u, 5000u, 40000u}) {
    SCOPED_TRACE("target = " + std::to_string(target));
    const Mesh m = randomIrregular(target, 42);
    EXPECT_EQ(m.vertexCount(), target);
    EXPECT_EQ(m.triangleCount(), 2u * target - 4u);
    ASSERT_TRUE(allIndicesInRange(m));
    ASSERT_TRUE(allFinite(m));
    const Topology t = topology(m);
    EXPECT_EQ(t.vertices, target);
    EXPECT_EQ(t.euler(), 2);
    EXPECT_TRUE(t.closedManifoldOriented());
    EXPECT_EQ(t.edges, 3u * target - 6u) << "no duplicate edges";
    EXPECT_GT(signedVolume6(m), 0);
    const std::vector<uint32_t> val = valences(m);
    EXPECT_GE(*std::min_element(val.begin(), val.end()), 3u);
    if (target >= 5000) {
      std::map<uint32_t, size_t> histogram;
      for (uint32_t v : val) ++histogram[v];
      EXPECT_GE(histogram.size(), 6u) << "valences should vary";
      EXPECT_LT(histogram[6], target * 7 / 10) << "too regular";
      EXPECT_GT(histogram[3] + histogram[4], target / 50) << "few low valences";
      EXPECT_GT(histogram[8] + histogram[9], target / 50) << "few high valences";
      EXPECT_LE(histogram.rbegin()->first, 40u) << "valence runaway";
    }
    // Vertices lie on a bumpy sphere around radius 1.
    for (size_t v = 0; v < m.vertexCount(); ++v) {
      const float* q = &m.positions[3 * v];
      const double r = std::sqrt(double(q[0]) * q[0] + double(q[1]) * q[1] + double(q[2]) * q[2]);
      ASSERT_GT(r, 0.85);
      ASSERT_LT(r, 1.15);
    }
  }
}

TEST(Generators, RandomIrregularIsDeterministic) {
  const Mesh a = randomIrregular(3000, 8);
  EXPECT_TRUE(sameMesh(a, randomIrregular(3000, 8)));
  EXPECT_FALSE(sameMesh(a, randomIrregular(3000, 9)));
  // Fingerprints of the exact output, so that a change of the generator (which changes every
  // stream and benchmark figure built on it) is noticed. Update them deliberately.
  uint64_t connectivity = 1469598103934665603ull, geometry = 1469598103934665603ull;
  for (uint32_t i : a.indices) connectivity = (connectivity ^ i) * 1099511628211ull;
  for (float x : a.positions) {
    uint32_t bits;
    std::memcpy(&bits, &x, 4);
    geometry = (geometry ^ bits) * 1099511628211ull;
  }
  EXPECT_EQ(connectivity, 7046098588051785628ull);
  EXPECT_EQ(geometry, 14700826290438231473ull);
}

TEST(Generators, RandomIrregularMillionVerticesIsFast) {
  const auto start = std::chrono::steady_clock::now();
  const Mesh m = randomIrregular(1000000, 1);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(m.vertexCount(), 1000000u);
  EXPECT_EQ(m.triangleCount(), 1999996u);
  ASSERT_TRUE(allIndicesInRange(m));
  const Topology t = topology(m);
  EXPECT_EQ(t.euler(), 2);
  EXPECT_TRUE(t.closedManifoldOriented());
  std::printf("randomIrregular(1000000): %.2f s\n", seconds);
  // Only a bound that a quadratic generator would break by far (it takes 4 to 11 s in
  // Release, depending on the machine's load): a tighter one fails on a busy machine.
  EXPECT_LT(seconds, 120.0);
}

TEST(Generators, DuplicateDegenerateMixHasEveryCase) {
  const Mesh m = duplicateDegenerateMix();
  ASSERT_TRUE(allIndicesInRange(m));
  const size_t closed = 80;
  ASSERT_EQ(m.triangleCount(), closed + 7);
  const Topology t = topology(m);
  EXPECT_EQ(t.degenerateFaces, 3u);
  auto tri = [&](size_t f) {
    return std::array<uint32_t, 3>{m.indices[3 * f], m.indices[3 * f + 1], m.indices[3 * f + 2]};
  };
  auto rotatedEqual = [](std::array<uint32_t, 3> a, std::array<uint32_t, 3> b) {
    for (int r = 0; r < 3; ++r) {
      if (a[0] == b[r] && a[1] == b[(r + 1) % 3] && a[2] == b[(r + 2) % 3]) return true;
    }
    return false;
  };
  // The same triangle twice, and one with both orientations.
  size_t same = 0, opposite = 0;
  for (size_t f = 0; f < m.triangleCount(); ++f) {
    for (size_t g = f + 1; g < m.triangleCount(); ++g) {
      if (rotatedEqual(tri(f), tri(g))) ++same;
      auto r = tri(g);
      std::swap(r[1], r[2]);
      const auto v = tri(f);
      if (rotatedEqual(v, r) && v[0] != v[1] && v[1] != v[2] && v[0] != v[2]) {
        ++opposite;
      }
    }
  }
  EXPECT_EQ(same, 1u);
  EXPECT_EQ(opposite, 1u);
  // Zero-area triangles on distinct vertices: the collinear one and the coincident one.
  size_t zeroArea = 0;
  for (size_t f = closed; f < m.triangleCount(); ++f) {
    const auto v = tri(f);
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;
    double e1[3], e2[3];
    for (int k = 0; k < 3; ++k) {
      e1[k] = double(m.positions[3 * v[1] + k]) - m.positions[3 * v[0] + k];
      e2[k] = double(m.positions[3 * v[2] + k]) - m.positions[3 * v[0] + k];
    }
    const double cx = e1[1] * e2[2] - e1[2] * e2[1], cy = e1[2] * e2[0] - e1[0] * e2[2],
                 cz = e1[0] * e2[1] - e1[1] * e2[0];
    if (std::sqrt(cx * cx + cy * cy + cz * cz) < 1e-6) ++zeroArea;
  }
  EXPECT_EQ(zeroArea, 2u);
}

TEST(Generators, StandardMeshesAreValidAndNamed) {
  const std::vector<std::string> names = standardTestMeshNames();
  EXPECT_GE(names.size(), 10u);
  std::set<std::string> unique(names.begin(), names.end());
  EXPECT_EQ(unique.size(), names.size());
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    EXPECT_TRUE(std::all_of(name.begin(), name.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    }));
    const Mesh m = standardTestMesh(name);
    EXPECT_GT(m.triangleCount(), 0u);
    EXPECT_EQ(m.positions.size() % 3, 0u);
    EXPECT_TRUE(allIndicesInRange(m));
    EXPECT_TRUE(allFinite(m));
    EXPECT_TRUE(sameMesh(m, standardTestMesh(name))) << "not deterministic";
  }
  EXPECT_EQ(standardTestMesh("no such mesh").triangleCount(), 0u);
}

TEST(LosslessCheck, AcceptsAPermutedCopyAndRejectsChanges) {
  // The check itself, on a hand-made "decoded" mesh built from the input: vertices in a
  // permuted order, triangles permuted and rotated.
  const Mesh in = duplicateDegenerateMix();
  const int bits = 12;
  const Grid grid = dracoGrid(in, bits);
  const std::vector<uint32_t> q = quantizePositions(in, grid);
  const size_t n = in.vertexCount();
  std::vector<uint32_t> perm(n);
  std::iota(perm.begin(), perm.end(), 0u);
  std::reverse(perm.begin(), perm.end());  // new index of old vertex v = perm[v]
  wavemesh::DecodedMesh out;
  out.level = 0;
  out.level_count = 1;
  out.mesh.positions.resize(3 * n);
  out.grid_positions.resize(3 * n);
  for (size_t v = 0; v < n; ++v) {
    for (int a = 0; a < 3; ++a) {
      out.grid_positions[3 * perm[v] + a] = q[3 * v + a];
      out.mesh.positions[3 * perm[v] + a] =
          static_cast<float>(grid.origin[a] + q[3 * v + a] * grid.step);
    }
  }
  for (size_t t = in.triangleCount(); t-- > 0;) {
    const uint32_t* i = &in.indices[3 * t];
    const int r = static_cast<int>(t % 3);
    for (int k = 0; k < 3; ++k) out.mesh.indices.push_back(perm[i[(k + r) % 3]]);
  }
  EXPECT_EQ(losslessMismatch(in, out, bits), "");

  {  // one triangle flipped
    wavemesh::DecodedMesh bad = out;
    std::swap(bad.mesh.indices[4], bad.mesh.indices[5]);
    const std::string msg = losslessMismatch(in, bad, bits);
    EXPECT_NE(msg, "");
    EXPECT_NE(msg.find("opposite orientation"), std::string::npos) << msg;
  }
  {  // one grid coordinate off by one
    wavemesh::DecodedMesh bad = out;
    bad.grid_positions[7] += 1;
    EXPECT_NE(losslessMismatch(in, bad, bits), "");
  }
  {  // one position off by a step
    wavemesh::DecodedMesh bad = out;
    bad.mesh.positions[7] += static_cast<float>(grid.step);
    EXPECT_NE(losslessMismatch(in, bad, bits), "");
  }
  {  // a triangle missing
    wavemesh::DecodedMesh bad = out;
    bad.mesh.indices.resize(bad.mesh.indices.size() - 3);
    EXPECT_NE(losslessMismatch(in, bad, bits), "");
  }
  {  // the first triangle replaced by a copy of the second
    wavemesh::DecodedMesh bad = out;
    bad.mesh.indices.erase(bad.mesh.indices.begin(), bad.mesh.indices.begin() + 3);
    bad.mesh.indices.insert(bad.mesh.indices.end(), bad.mesh.indices.begin(),
                            bad.mesh.indices.begin() + 3);
    EXPECT_NE(losslessMismatch(in, bad, bits), "");
  }
  {  // an index out of range
    wavemesh::DecodedMesh bad = out;
    bad.mesh.indices[0] = static_cast<uint32_t>(n);
    EXPECT_NE(losslessMismatch(in, bad, bits), "");
  }
  {  // an extra unreferenced vertex
    wavemesh::DecodedMesh bad = out;
    for (int a = 0; a < 3; ++a) {
      bad.mesh.positions.push_back(out.mesh.positions[a]);
      bad.grid_positions.push_back(out.grid_positions[a]);
    }
    EXPECT_NE(losslessMismatch(in, bad, bits), "");
  }
  {  // a grid coordinate beyond 2^bits
    wavemesh::DecodedMesh bad = out;
    bad.grid_positions[0] = 1u << bits;
    EXPECT_NE(structuralProblem(bad, bits), "");
  }
}

TEST(TopologyStats, SeesFlipsHolesAndPinches) {
  Mesh m = loopSubdividedIcosahedron(1);
  std::swap(m.indices[1], m.indices[2]);  // one triangle against its three neighbours
  Topology t = topology(m);
  EXPECT_EQ(t.orientationConflicts, 3u);
  EXPECT_EQ(t.boundaryEdges, 0u);
  m.indices.resize(m.indices.size() - 3);  // a hole
  t = topology(m);
  EXPECT_EQ(t.boundaryEdges, 3u);
  EXPECT_EQ(t.euler(), 1);
  // Two triangles sharing only a vertex: one pinched vertex, one component.
  Mesh bowtie;
  bowtie.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0};
  bowtie.indices = {0, 1, 2, 0, 3, 4};
  t = topology(bowtie);
  EXPECT_EQ(t.nonManifoldVertices, 1u);
  EXPECT_EQ(componentCount(bowtie), 1u);
}

TEST(LosslessCheck, DracoGridOverReferencedVerticesOnly) {
  Mesh m;
  m.positions = {100, 100, 100,  // unreferenced
                 0, 0, 0, 2, 1, 0, 0, 4, 1};
  m.indices = {1, 2, 3};
  const Grid g = dracoGrid(m, 8);
  EXPECT_EQ(g.origin[0], 0);
  EXPECT_EQ(g.origin[1], 0);
  EXPECT_EQ(g.origin[2], 0);
  EXPECT_EQ(g.range, 4);
  EXPECT_DOUBLE_EQ(g.step, 4.0 / 255.0);
  const std::vector<uint32_t> q = quantizePositions(m, g);
  EXPECT_EQ(q[3 * 2 + 0], 128u);  // 2 * 255 / 4 = 127.5 -> 128
  EXPECT_EQ(q[3 * 3 + 1], 255u);
  EXPECT_EQ(q[3 * 3 + 2], 64u);   // 63.75 -> 64
  Mesh flat;
  flat.positions = {1, 1, 1, 1, 1, 1, 1, 1, 1};
  flat.indices = {0, 1, 2};
  const Grid gf = dracoGrid(flat, 12);
  EXPECT_EQ(gf.range, 0);
  for (uint32_t v : quantizePositions(flat, gf)) EXPECT_EQ(v, 0u);
  EXPECT_EQ(componentCount(m), 1u);
  EXPECT_EQ(referencedVertexCount(m), 3u);
}

}  // namespace

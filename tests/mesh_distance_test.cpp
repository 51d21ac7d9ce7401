// The benchmark's surface distance (bench/mesh_distance.h): closest points on triangles in
// each Voronoi region, degenerate triangles, and the one-sided and symmetric distances of
// simple meshes whose answer is known.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "mesh_distance.h"

namespace {

using wmbench::closestPointOnTriangle;
using wmbench::meshDistance;
using wmbench::oneSidedDistance;
using wmbench::Point3;
using wmbench::Surface;

struct TestMesh {
  std::vector<float> positions;
  std::vector<uint32_t> indices;

  // push_back rather than insert of a braced list, which GCC 12 warns about wrongly.
  void vertex(double x, double y, double z) {
    positions.push_back(static_cast<float>(x));
    positions.push_back(static_cast<float>(y));
    positions.push_back(static_cast<float>(z));
  }
  void triangle(uint32_t a, uint32_t b, uint32_t c) {
    indices.push_back(a);
    indices.push_back(b);
    indices.push_back(c);
  }
};

// An n x n grid of quads over [0, 1]^2 at height z, two triangles per quad.
TestMesh square(int n, float z) {
  TestMesh m;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      m.vertex(static_cast<float>(i) / n, static_cast<float>(j) / n, z);
    }
  }
  auto id = [n](int i, int j) { return static_cast<uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      m.triangle(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      m.triangle(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  }
  return m;
}

// A closed, slightly irregular surface: a UV sphere of radius 1.
TestMesh uvSphere(int rings, int segments) {
  TestMesh m;
  const double pi = 3.14159265358979323846;
  m.vertex(0, 0, 1);
  for (int r = 1; r < rings; ++r) {
    const double theta = pi * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * pi * s / segments;
      m.vertex(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
    }
  }
  m.vertex(0, 0, -1);
  const uint32_t south = static_cast<uint32_t>(m.positions.size() / 3 - 1);
  auto id = [segments](int r, int s) {
    return static_cast<uint32_t>(1 + (r - 1) * segments + (s % segments));
  };
  for (int s = 0; s < segments; ++s) m.triangle(0, id(1, s), id(1, s + 1));
  for (int r = 1; r + 1 < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      m.triangle(id(r, s), id(r + 1, s), id(r + 1, s + 1));
      m.triangle(id(r, s), id(r + 1, s + 1), id(r, s + 1));
    }
  }
  for (int s = 0; s < segments; ++s) {
    m.triangle(id(rings - 1, s + 1), id(rings - 1, s), south);
  }
  return m;
}

TEST(ClosestPointOnTriangle, Regions) {
  const Point3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  Point3 q;
  // Face region: straight above the interior.
  EXPECT_NEAR(closestPointOnTriangle({0.25, 0.25, 2}, a, b, c, &q), 4.0, 1e-12);
  EXPECT_NEAR(q.x, 0.25, 1e-12);
  EXPECT_NEAR(q.y, 0.25, 1e-12);
  EXPECT_NEAR(q.z, 0.0, 1e-12);
  EXPECT_NEAR(closestPointOnTriangle({0.1, 0.2, -0.5}, a, b, c), 0.25, 1e-12);
  // Vertex regions.
  EXPECT_NEAR(closestPointOnTriangle({-1, -2, 0}, a, b, c, &q), 5.0, 1e-12);
  EXPECT_NEAR(q.x, 0.0, 1e-12);
  EXPECT_NEAR(q.y, 0.0, 1e-12);
  EXPECT_NEAR(closestPointOnTriangle({3, -1, 1}, a, b, c, &q), 4.0 + 1.0 + 1.0, 1e-12);
  EXPECT_NEAR(q.x, 1.0, 1e-12);
  EXPECT_NEAR(closestPointOnTriangle({-0.5, 2, 0}, a, b, c, &q), 0.25 + 1.0, 1e-12);
  EXPECT_NEAR(q.y, 1.0, 1e-12);
  // Edge regions: below ab, left of ac, beyond the hypotenuse bc.
  EXPECT_NEAR(closestPointOnTriangle({0.5, -1, 1}, a, b, c, &q), 2.0, 1e-12);
  EXPECT_NEAR(q.x, 0.5, 1e-12);
  EXPECT_NEAR(q.y, 0.0, 1e-12);
  EXPECT_NEAR(closestPointOnTriangle({-2, 0.3, 0}, a, b, c, &q), 4.0, 1e-12);
  EXPECT_NEAR(q.y, 0.3, 1e-12);
  EXPECT_NEAR(closestPointOnTriangle({1, 1, 0}, a, b, c, &q), 0.5, 1e-12);
  EXPECT_NEAR(q.x, 0.5, 1e-12);
  EXPECT_NEAR(q.y, 0.5, 1e-12);
  // A point on the triangle is at distance 0.
  EXPECT_EQ(closestPointOnTriangle({0.2, 0.3, 0}, a, b, c), 0.0);
}

TEST(ClosestPointOnTriangle, DegenerateTriangles) {
  // Collinear corners: the segment from (0,0,0) to (2,0,0).
  const Point3 a{0, 0, 0}, b{2, 0, 0}, m{1, 0, 0};
  EXPECT_NEAR(closestPointOnTriangle({1, 3, 4}, a, b, m), 25.0, 1e-12);
  EXPECT_NEAR(closestPointOnTriangle({3, 0, 0}, a, m, b), 1.0, 1e-12);
  // Two coincident corners, then all three.
  EXPECT_NEAR(closestPointOnTriangle({0.5, 1, 0}, a, a, b), 1.0, 1e-12);
  Point3 q;
  EXPECT_NEAR(closestPointOnTriangle({1, 2, 2}, a, a, a, &q), 9.0, 1e-12);
  EXPECT_EQ(q.x, 0.0);
  EXPECT_TRUE(std::isfinite(closestPointOnTriangle({1, 2, 2}, b, a, b)));
}

TEST(MeshDistance, IdenticalMeshesAreAtZero) {
  const TestMesh m = uvSphere(12, 16);
  const Surface a(m.positions, m.indices), b(m.positions, m.indices);
  const wmbench::MeshDistance d = meshDistance(a, b);
  EXPECT_LT(d.rms, 1e-12);
  EXPECT_LT(d.hausdorff, 1e-12);
  EXPECT_GT(a.sampleCount(), 90000u);  // about min_samples triangle samples, plus the vertices
  EXPECT_NEAR(a.boundingBoxDiagonal(), std::sqrt(12.0), 1e-3);
}

TEST(MeshDistance, ShiftedSquare) {
  // Seen from either side, every point of one square is at exactly d from the other.
  const float d = 0.125f;
  const TestMesh lower = square(4, 0), upper = square(7, d);
  const Surface a(lower.positions, lower.indices), b(upper.positions, upper.indices);
  EXPECT_NEAR(a.area(), 1.0, 1e-9);
  const wmbench::MeshDistance m = meshDistance(a, b);
  EXPECT_NEAR(m.a_to_b.rms, d, 1e-7);
  EXPECT_NEAR(m.b_to_a.rms, d, 1e-7);
  EXPECT_NEAR(m.a_to_b.mean, d, 1e-7);
  EXPECT_NEAR(m.a_to_b.max, d, 1e-7);
  EXPECT_NEAR(m.rms, d, 1e-7);
  EXPECT_NEAR(m.hausdorff, d, 1e-7);
}

TEST(MeshDistance, SubsetIsAtZeroOneWayOnly) {
  // Half of the triangles of a sphere: on the whole sphere, but the whole is not on it.
  const TestMesh whole = uvSphere(16, 24);
  TestMesh half = whole;
  half.indices.resize(whole.indices.size() / 2 / 3 * 3);
  const Surface full(whole.positions, whole.indices), part(half.positions, half.indices);
  const wmbench::OneSidedDistance part_to_full = oneSidedDistance(part, full);
  const wmbench::OneSidedDistance full_to_part = oneSidedDistance(full, part);
  EXPECT_LT(part_to_full.max, 1e-6);
  EXPECT_LT(part_to_full.rms, 1e-6);
  EXPECT_GT(full_to_part.rms, 0.1);
  EXPECT_GT(full_to_part.max, 1.0);  // the far pole is ~2 away from the near half
  const wmbench::MeshDistance m = meshDistance(part, full);
  EXPECT_EQ(m.rms, full_to_part.rms);
  EXPECT_EQ(m.hausdorff, full_to_part.max);
  EXPECT_GT(m.rms, 0);
}

TEST(MeshDistance, BruteForceAgreesWithTree) {
  // The tree search must find the same closest points as trying every triangle.
  const TestMesh m = uvSphere(9, 13);
  const Surface s(m.positions, m.indices);
  uint64_t state = 12345;
  auto next = [&state]() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  for (int i = 0; i < 2000; ++i) {
    const Point3 p{4 * next() - 2, 4 * next() - 2, 4 * next() - 2};
    double best = std::numeric_limits<double>::infinity();
    for (size_t t = 0; t < m.indices.size(); t += 3) {
      auto corner = [&](int k) {
        const uint32_t v = m.indices[t + k];
        return Point3{m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]};
      };
      best = std::min(best, closestPointOnTriangle(p, corner(0), corner(1), corner(2)));
    }
    ASSERT_NEAR(s.squaredDistance(p), best, 1e-12) << "query " << i;
  }
}

TEST(MeshDistance, DegenerateInputsDoNotCrash) {
  // Zero-area triangles only (a fan of collinear points), out-of-range indices, nothing at all.
  TestMesh line;
  line.positions = {0, 0, 0, 1, 0, 0, 2, 0, 0, 2, 0, 0};
  line.indices = {0, 1, 2, 1, 2, 3, 0, 0, 0, 0, 1, 9};
  const Surface l(line.positions, line.indices);
  EXPECT_EQ(l.area(), 0.0);
  EXPECT_EQ(l.triangleCount(), 3u);
  const TestMesh sq = square(2, 0);
  TestMesh mixed = sq;
  mixed.triangle(0, 0, 1);
  mixed.triangle(4, 4, 4);
  const Surface s(sq.positions, sq.indices), x(mixed.positions, mixed.indices);
  const wmbench::MeshDistance d = meshDistance(s, x);
  EXPECT_LT(d.hausdorff, 1e-12);
  const wmbench::MeshDistance e = meshDistance(l, s);
  EXPECT_TRUE(std::isfinite(e.rms));
  EXPECT_NEAR(e.a_to_b.max, 1.0, 1e-9);  // (2, 0, 0) is 1 from the unit square
  const Surface empty(std::vector<float>{}, std::vector<uint32_t>{});
  EXPECT_TRUE(std::isinf(empty.squaredDistance({0, 0, 0})));
  EXPECT_EQ(oneSidedDistance(empty, s).samples, 0u);
}

}  // namespace

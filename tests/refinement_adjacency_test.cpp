// The refinement derives the adjacency of the finer mesh from its own structure instead of
// searching for it (decoder speed). It must be exactly what a search finds: checked on
// random refinements (random split, centre, diagonal and flip symbols) of generated meshes.
// So must the rings of fine neighbours the geometry's blend rule reads from it, and the fine
// triangles the attributes are predicted over (stream version 9).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <initializer_list>
#include <random>
#include <vector>

#include "../codec/src/fine_rings.h"
#include "../codec/src/mesh_topology.h"
#include "../codec/src/refinement.h"
#include "../codec/src/wedges.h"
#include "mesh_generators.h"

namespace {

// Answers every refinement symbol at random.
struct RandomSymbols {
  std::mt19937* rng;
  unsigned percent;  // chance of a 1, except for the regular flag (always 0)
  int coin() { return static_cast<int>((*rng)() % 100 < percent); }
  int regular(wavemesh::BitModel&) { return 0; }
  int split(wavemesh::BitModel&, uint32_t, uint32_t) { return coin(); }
  void newVertex(uint32_t, int32_t) {}
  int centre(wavemesh::BitModel&, const uint32_t*) { return coin(); }
  void newCentre(uint32_t, const uint32_t*) {}
  int diagonal(wavemesh::BitModel&, uint32_t, uint32_t, uint32_t, uint32_t) { return coin(); }
  int flip(wavemesh::BitModel&, const uint32_t*, int) { return coin(); }
  int side(wavemesh::BitModel&, const uint32_t*) { return coin(); }
};

// Both phases of a refinement, the faces' decisions with the coarse contexts and the fine
// topology complete (as a level whose geometry uses a fine rule).
template <class Symbols>
bool refine(const std::vector<uint32_t>& coarse, const wavemesh::Topology& topo, uint32_t vertexCount,
            const std::vector<int32_t>& positions, int bits, wavemesh::RefinementModels& models, Symbols& symbols,
            wavemesh::RefinedLevel* out) {
  wavemesh::RefinementProgress progress;
  return wavemesh::refineVertices(coarse, topo, vertexCount, positions, bits, models, symbols, &progress, out) &&
         wavemesh::refineFaces(coarse, topo, models, symbols, progress, nullptr, wavemesh::FineAdjacency::kTwinsAndStars,
                               out);
}

// The mesh's positions on an integer grid (times 1000, plus `offset`).
std::vector<int32_t> gridPositions(const wavemesh::Mesh& mesh, int32_t offset) {
  std::vector<int32_t> positions(mesh.positions.size());
  for (size_t i = 0; i < positions.size(); ++i) positions[i] = static_cast<int32_t>(mesh.positions[i] * 1000) + offset;
  return positions;
}

// Calls visit(mesh, coarse, refined, searched) for `rounds` random refinements of each mesh at
// each chance of `percents` (symbols from `rng`) whose fine mesh is manifold: random flips can
// make a non-manifold one (a flipped edge that already exists), which the encoder never writes.
// `searched` is the fine mesh's adjacency found by a search.
template <class Visit>
void forEachManifoldRefinement(const std::vector<wavemesh::Mesh>& meshes, std::initializer_list<unsigned> percents,
                               int rounds, std::mt19937* rng, Visit visit) {
  for (const wavemesh::Mesh& mesh : meshes) {
    const uint32_t vertices = static_cast<uint32_t>(mesh.vertexCount());
    wavemesh::Topology coarse;
    ASSERT_TRUE(coarse.build(mesh.indices, vertices));
    const std::vector<int32_t> positions = gridPositions(mesh, 0);
    for (unsigned percent : percents) {
      for (int round = 0; round < rounds; ++round) {
        wavemesh::RefinementModels models;
        RandomSymbols symbols{rng, percent};
        wavemesh::RefinedLevel refined;
        ASSERT_TRUE(refine(mesh.indices, coarse, vertices, positions, 14, models, symbols, &refined));
        const uint32_t fineVertices = vertices + static_cast<uint32_t>(refined.splitEdge.size() + refined.centreFace.size());
        wavemesh::Topology searched;
        if (!searched.build(refined.triangles, fineVertices)) continue;
        visit(mesh, coarse, refined, searched);
      }
    }
  }
}

TEST(RefinementAdjacency, EqualsTheSearchedAdjacency) {
  const std::vector<wavemesh::Mesh> meshes = {wavemesh_test::randomIrregular(800, 3), wavemesh_test::torusWithHole(16, 10, 3, 2),
                                              wavemesh_test::openGrid(12, 9), wavemesh_test::loopSubdividedIcosahedron(2)};
  std::mt19937 rng(20261212);
  int compared = 0;
  size_t rings = 0;
  forEachManifoldRefinement(meshes, {10u, 40u, 80u}, 5, &rng, [&](const wavemesh::Mesh& mesh, const wavemesh::Topology& coarse,
                                                                  const wavemesh::RefinedLevel& refined,
                                                                  const wavemesh::Topology& searched) {
    const uint32_t vertices = static_cast<uint32_t>(mesh.vertexCount());
    ++compared;
    ASSERT_EQ(refined.topology.twin, searched.twin);
    ASSERT_EQ(refined.topology.valence, searched.valence);
    ASSERT_EQ(refined.topology.vertexEdge, searched.vertexEdge);
    // The rings of the edge vertices (their half-edges' other ends and a boundary far
    // end) must be exactly the vertices they share an undirected fine edge with, each
    // once, none left out by the bound of six.
    std::vector<std::vector<uint32_t>> expected(refined.splitEdge.size());
    for (size_t f = 0; f < refined.triangles.size(); f += 3)
      for (int i = 0; i < 3; ++i) {
        const uint32_t a = refined.triangles[f + i], b = refined.triangles[f + (i + 1) % 3];
        for (uint32_t u : {a, b}) {
          const uint32_t v = u == a ? b : a;
          if (u < vertices || u - vertices >= expected.size()) continue;
          std::vector<uint32_t>& e = expected[u - vertices];
          if (std::find(e.begin(), e.end(), v) == e.end()) e.push_back(v);
        }
      }
    wavemesh::FineRings fine;
    fine.build(mesh.indices, coarse, refined, vertices);
    ASSERT_EQ(fine.edgeVertices(), expected.size());
    for (size_t j = 0; j < expected.size(); ++j) {
      std::vector<uint32_t> ring(fine.neighbours(j), fine.neighbours(j) + fine.count(j));
      std::sort(ring.begin(), ring.end());
      std::sort(expected[j].begin(), expected[j].end());
      ASSERT_EQ(ring, expected[j]) << "edge vertex " << j;
      ++rings;
    }
  });
  EXPECT_GT(compared, 30);  // most random refinements are manifold
  EXPECT_GT(rings, 1000);
}

// newVertexFineTriangles (spec 8.3, FineTriangles) from the refinement's own twins must be
// what a search of the fine triangles finds: for each new vertex c, its faces in order,
// rotated to (c, a, b), with a, b < c, the face holding b -> a with third corner d < c, at
// most four; through an owner map that sends some vertices to lower ones.
TEST(RefinementAdjacency, FineTrianglesAreTheSearchedNeighbours) {
  const std::vector<wavemesh::Mesh> meshes = {wavemesh_test::randomIrregular(500, 9), wavemesh_test::torusWithHole(14, 9, 3, 2),
                                              wavemesh_test::openGrid(10, 8)};
  std::mt19937 rng(20261224);
  size_t triangles = 0, capped = 0;
  forEachManifoldRefinement(meshes, {20u, 60u}, 4, &rng, [&](const wavemesh::Mesh& mesh, const wavemesh::Topology&,
                                                             const wavemesh::RefinedLevel& refined, const wavemesh::Topology&) {
    const uint32_t vertices = static_cast<uint32_t>(mesh.vertexCount());
    const std::vector<uint32_t>& t = refined.triangles;
    const uint32_t added = static_cast<uint32_t>(refined.splitEdge.size() + refined.centreFace.size());
    std::vector<uint32_t> owner(vertices + added);
    for (uint32_t v = 0; v < owner.size(); ++v) owner[v] = v % 7 == 3 ? v / 2 : v;
    std::vector<wavemesh::Parents> parents(added);
    wavemesh::NewVertexFaces faces;
    faces.build(t, vertices, added);
    wavemesh::newVertexFineTriangles(t, refined.topology.twin, faces, owner, &parents);
    for (uint32_t i = 0; i < added; ++i) {
      const uint32_t c = vertices + i;
      std::vector<std::array<uint32_t, 3>> expected;
      for (size_t f = 0; f < t.size(); f += 3)
        for (size_t r = 0; r < 3; ++r) {
          if (t[f + r] != c) continue;
          const uint32_t a = t[f + (r + 1) % 3], b = t[f + (r + 2) % 3];
          if (a >= c || b >= c) continue;
          for (size_t g = 0; g < t.size(); g += 3)
            for (size_t q = 0; q < 3; ++q)
              if (t[g + q] == b && t[g + (q + 1) % 3] == a && t[g + (q + 2) % 3] < c)
                expected.push_back({owner[a], owner[b], owner[t[g + (q + 2) % 3]]});
        }
      if (expected.size() > 4) expected.resize(4), ++capped;
      ASSERT_EQ(parents[i].fineCount, static_cast<int>(expected.size())) << "vertex " << c;
      for (size_t k = 0; k < expected.size(); ++k) {
        const std::array<uint32_t, 3> got = {parents[i].fine[k][0], parents[i].fine[k][1], parents[i].fine[k][2]};
        ASSERT_EQ(got, expected[k]) << "vertex " << c << ", fine triangle " << k;
      }
      triangles += expected.size();
    }
  });
  EXPECT_GT(triangles, 1000u);
  EXPECT_GT(capped, 0u);  // the bound of four is reached
}

// Answers like RandomSymbols and counts the models the face decisions were given.
struct CountingSymbols : RandomSymbols {
  const wavemesh::RefinementModels* models;
  int byLength = 0, byCoarseLengths = 0;
  void count(const wavemesh::BitModel& m) {
    const auto* p = reinterpret_cast<const char*>(&m);
    const auto* first = reinterpret_cast<const char*>(&models->diagonalByLength[0]);
    const auto* end = reinterpret_cast<const char*>(&models->sideByLength[0] + wavemesh::RefinementModels::kRatioBuckets * 3);
    (p >= first && p < end ? byLength : byCoarseLengths)++;
  }
  int diagonal(wavemesh::BitModel& m, uint32_t, uint32_t, uint32_t, uint32_t) { return count(m), coin(); }
  int flip(wavemesh::BitModel& m, const uint32_t*, int) { return count(m), coin(); }
  int side(wavemesh::BitModel& m, const uint32_t*) { return count(m), coin(); }
};

// The faces' decisions take other contexts when the new vertices' positions are known
// (refinement.h), but the same symbols must give the same fine mesh either way.
TEST(RefinementAdjacency, ContextsFromPositionsGiveTheSameMesh) {
  const std::vector<wavemesh::Mesh> meshes = {wavemesh_test::randomIrregular(600, 5), wavemesh_test::torusWithHole(12, 8, 2, 2)};
  std::mt19937 rng(7);
  int withFlips = 0;
  for (const wavemesh::Mesh& mesh : meshes) {
    const uint32_t vertices = static_cast<uint32_t>(mesh.vertexCount());
    wavemesh::Topology coarse;
    ASSERT_TRUE(coarse.build(mesh.indices, vertices));
    const std::vector<int32_t> positions = gridPositions(mesh, 5000);
    for (unsigned percent : {30u, 60u}) {
      for (int round = 0; round < 4; ++round) {
        const std::mt19937 start = rng;
        wavemesh::RefinementModels models;
        // Symbols answered from `generator`, counting the models they are given.
        auto counting = [&](std::mt19937* generator) {
          CountingSymbols symbols;
          symbols.rng = generator, symbols.percent = percent, symbols.models = &models;
          return symbols;
        };
        CountingSymbols plain = counting(&rng);
        wavemesh::RefinedLevel expected;
        ASSERT_TRUE(refine(mesh.indices, coarse, vertices, positions, 14, models, plain, &expected));
        EXPECT_EQ(plain.byLength, 0);

        std::mt19937 again = start;
        CountingSymbols placed = counting(&again);
        wavemesh::RefinedLevel refined;
        wavemesh::RefinementProgress progress;
        ASSERT_TRUE(wavemesh::refineVertices(mesh.indices, coarse, vertices, positions, 14, models, placed, &progress, &refined));
        // The new vertices somewhere near the middle of their edges, at random (from another
        // generator: `again` must give the faces' symbols as `rng` did).
        std::mt19937 jitter(round);
        std::vector<int32_t> fine = positions;
        for (int32_t h : refined.splitEdge)
          for (int ax = 0; ax < 3; ++ax)
            fine.push_back((positions[3 * mesh.indices[h] + ax] + positions[3 * mesh.indices[wavemesh::nextHalfEdge(h)] + ax]) / 2 +
                           static_cast<int32_t>(jitter() % 41) - 20);
        for (uint32_t f : refined.centreFace)
          for (int ax = 0; ax < 3; ++ax) fine.push_back(positions[3 * mesh.indices[3 * f] + ax]);
        ASSERT_TRUE(wavemesh::refineFaces(mesh.indices, coarse, models, placed, progress, fine.data(),
                                          wavemesh::FineAdjacency::kTwinsAndStars, &refined));
        EXPECT_EQ(refined.triangles, expected.triangles);
        EXPECT_EQ(refined.topology.twin, expected.topology.twin);
        // Without the fine adjacency (after a decode's last level) the same faces, flips included.
        std::mt19937 third = start;
        CountingSymbols bare = counting(&third);
        wavemesh::RefinedLevel faces;
        wavemesh::RefinementProgress progressBare;
        ASSERT_TRUE(wavemesh::refineVertices(mesh.indices, coarse, vertices, positions, 14, models, bare, &progressBare, &faces));
        ASSERT_TRUE(wavemesh::refineFaces(mesh.indices, coarse, models, bare, progressBare, fine.data(),
                                          wavemesh::FineAdjacency::kNone, &faces));
        EXPECT_EQ(faces.triangles, expected.triangles);
        EXPECT_TRUE(faces.topology.twin.empty());
        EXPECT_EQ(placed.byCoarseLengths, 0);
        EXPECT_EQ(placed.byLength, plain.byCoarseLengths);
        withFlips += placed.byLength > 0;
        rng = again;
      }
    }
  }
  EXPECT_GT(withFlips, 10);
}

}  // namespace

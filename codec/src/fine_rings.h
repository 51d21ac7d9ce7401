// The fine neighbours of every edge vertex of a refined level, which the geometry's blend
// rule averages: the other ends of the fine half-edges leaving the vertex, in the order of
// the fine triangles, then, for an edge vertex on a boundary coarse edge a -> b, the far end
// a of its fan (no fine half-edge leaves the vertex towards it). An edge vertex lies in at
// most three fine faces on each side of its coarse edge, so it has at most six neighbours;
// only a corrupt stream has more, and those are left out (spec/bitstream.md 7.4).
//
// Built only for a level that uses the rule: gathering them for every level cost the
// decoder about 6 % of its time on meshes that never use it.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "mesh_topology.h"
#include "refinement.h"

namespace wavemesh {

class FineRings {
 public:
  static constexpr uint32_t kSize = 6;

  size_t edgeVertices() const { return size.empty() ? 0 : size.size() - 1; }
  uint32_t count(size_t j) const { return size[j]; }
  const uint32_t* neighbours(size_t j) const { return &ring[kSize * j]; }

  // `coarse` and `coarseTopo`: the level's coarse mesh; `firstNew`: its vertex count.
  void build(const std::vector<uint32_t>& coarse, const Topology& coarseTopo, const RefinedLevel& level,
             uint32_t firstNew) {
    const size_t edges = level.splitEdge.size();
    // One slot more, at index `edges`, takes the half-edges from other vertices: no branch
    // on the kind of vertex, which alternates unpredictably along the triangles.
    ring.resize(kSize * (edges + 1));
    size.assign(edges + 1, 0);
    auto add = [&](uint32_t u, uint32_t v) {
      const size_t j = std::min<size_t>(u - firstNew, edges);  // `edges` for a coarse or centre vertex
      if (size[j] < kSize) ring[kSize * j + size[j]++] = v;
      size[edges] = 0;
    };
    const std::vector<uint32_t>& tri = level.triangles;
    for (size_t f = 0; f + 2 < tri.size(); f += 3) {
      add(tri[f], tri[f + 1]);
      add(tri[f + 1], tri[f + 2]);
      add(tri[f + 2], tri[f]);
    }
    for (size_t h = 0; h < coarse.size(); ++h) {
      const int32_t m = level.edgeVertex[h];
      if (coarseTopo.twin[h] < 0 && m >= 0) add(static_cast<uint32_t>(m), coarse[h]);
    }
  }

 private:
  std::vector<uint32_t> ring;  // kSize slots per edge vertex, size[j] of them used
  std::vector<uint8_t> size;
};

}  // namespace wavemesh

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

#include <cstdint>
#include <vector>

#include "mesh_topology.h"
#include "refinement.h"

namespace wavemesh {

struct FineRings {
  static constexpr uint32_t kSize = 6;
  std::vector<uint32_t> ring;  // kSize slots per edge vertex, size[j] of them used
  std::vector<uint8_t> size;

  // `coarse` and `coarseTopo`: the level's coarse mesh; `firstNew`: its vertex count.
  void build(const std::vector<uint32_t>& coarse, const Topology& coarseTopo, const RefinedLevel& level,
             uint32_t firstNew) {
    const size_t edges = level.splitEdge.size();
    ring.resize(kSize * edges);
    size.assign(edges, 0);
    auto add = [&](uint32_t u, uint32_t v) {
      const size_t j = u - firstNew;  // huge for a coarse vertex
      if (j < edges && size[j] < kSize) ring[kSize * j + size[j]++] = v;
    };
    const std::vector<uint32_t>& tri = level.triangles;
    for (size_t h = 0; h < tri.size(); ++h) add(tri[h], tri[nextHalfEdge(static_cast<int32_t>(h))]);
    for (size_t h = 0; h < coarse.size(); ++h) {
      const int32_t m = level.edgeVertex[h];
      if (coarseTopo.twin[h] < 0 && m >= 0) add(static_cast<uint32_t>(m), coarse[h]);
    }
  }
};

}  // namespace wavemesh

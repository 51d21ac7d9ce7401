// One level of subdivision inversion (encoder only): finds a coarser mesh whose irregular
// 1:4 / 1:3 / 1:2 / 1:1 refinement (refinement.h) is exactly the given mesh.
//
// Every removed vertex (a child) splits one coarse edge whose endpoints are its parents, or
// is the centre of a 1:3 split of a coarse face (a vertex of valence 3, which can never split
// an edge). The search follows the paper: seed groups of four faces with an irregular vertex
// at a corner, each grown with 4:1 merges only; then seeds without that condition; then the
// irregular growth of all regions with 3:1, 2:1, swap (two coarse faces and one edge flip)
// and 1:1 merges, children finished first, a look-ahead keeping every unfinished child
// finishable, and equally good merges chosen by geometry (children near the middle of their
// edge). Each connected component is seeded on its own. What the greedy growth cannot finish
// is repaired locally: an unfinished child is finished with any valid merge, or else kept as
// a vertex and the merge that made it a child is redone without it, so a failure does not
// cascade and a level always covers every face. Time is linear in the size of the level.
// The encoder's default effort simplifies each level three ways (seed orders, far-off
// vertices left) and keeps the one of least estimated cost (simplifyLevel below).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "mesh_topology.h"

namespace wavemesh {

struct SimplifiedLevel {
  std::vector<uint32_t> coarse;    // coarse triangles over the fine level's vertex ids
  std::vector<uint32_t> children;  // removed vertices
  std::vector<uint32_t> parentA;   // per child: the endpoints of the coarse edge it splits
  std::vector<uint32_t> parentB;
  std::vector<uint32_t> centres;      // removed vertices that are centres of 1:3 splits
  std::vector<uint32_t> centreFaces;  // per centre: its coarse triangle (3 ids)
};

// `fine` must be a valid oriented manifold (topo built from it with `vertexCount` vertices).
// `positions` (3 grid coordinates per vertex) steer the choice between equally good merges
// towards small wavelet details; the result is valid whatever they are. With `effort` 0 the
// level is simplified once, seeds in face order; with 1 also with seeds in order of how close
// their children are to the middle of their edges, and once more like that but leaving the
// vertices far from the middle of their edge, and the one of least estimated cost is kept.
// `threads` (>= 1) bounds the threads used, this one included: with 2 or 3, the other ways run
// beside the first on large levels. The result does not depend on it.
void simplifyLevel(const std::vector<uint32_t>& fine, const Topology& topo, uint32_t vertexCount,
                   const int32_t* positions, int effort, int threads, SimplifiedLevel* out);

}  // namespace wavemesh

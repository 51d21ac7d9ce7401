// One level of subdivision inversion (encoder only): finds a coarser mesh whose irregular
// 1:4 / 1:3 / 1:2 / 1:1 refinement (refinement.h) is exactly the given mesh.
//
// Every removed vertex (a child) splits one coarse edge whose endpoints are its parents.
// The search follows the paper: seed groups of four faces with an irregular vertex at a
// corner, each grown with 4:1 merges only; then seeds without that condition; then the
// irregular growth of all regions with 3:1, 2:1 and 1:1 merges. Each connected component is
// seeded on its own. Whatever the greedy growth cannot finish is repaired locally: a child
// whose surroundings cannot be completed is kept as a vertex, and the faces around it pass
// 1:1, so a level always covers every face. Time is linear in the size of the level.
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
// towards small wavelet details; the result is valid whatever they are.
void simplifyLevel(const std::vector<uint32_t>& fine, const Topology& topo, uint32_t vertexCount,
                   const int32_t* positions, SimplifiedLevel* out);

}  // namespace wavemesh

// The order in which the encoder writes the base mesh's triangles. The base coder takes any
// order (base_mesh_coder.h), but what it spends depends on it: a corner costs a few bits when
// its vertex is one of the last few used, and a new vertex is predicted well when an earlier
// triangle holds the edge it is built on. An Edgebreaker-like walk gives both.
#pragma once

#include <cstdint>
#include <vector>

namespace wavemesh {

// `tris` in the order of a walk over edge-adjacent triangles, component by component (in the
// order of their first triangle in `tris`), each triangle after the first of its component
// rotated so that its first two corners are the edge it was reached by, and each walk turning
// to the triangle beyond the edge after that one first. The same triangles with the same
// orientation, so the same mesh. Vertex ids must be below `vertexCount`; a list that is not an
// oriented manifold is returned unchanged.
std::vector<uint32_t> baseTraversalOrder(const std::vector<uint32_t>& tris, uint32_t vertexCount);

}  // namespace wavemesh

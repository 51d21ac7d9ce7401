// Turns any triangle list into an oriented manifold mesh plus what it takes to restore the
// original exactly: vertices are split where the surface is non-manifold or inconsistently
// oriented, and triangles that can never be part of a manifold (a repeated vertex) are set
// aside. Encoder only; the decoder undoes it with the side data (vertex merges, extra
// vertices, side triangles).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "mesh_topology.h"

namespace wavemesh {

struct ManifoldCut {
  uint32_t vertexCount = 0;            // vertices of the manifold mesh
  std::vector<uint32_t> triangles;     // manifold triangles over manifold vertex ids
  std::vector<uint32_t> original;      // manifold vertex -> input vertex
  std::vector<uint32_t> sideTriangles; // triangles with a repeated vertex, input vertex ids
  std::vector<uint32_t> extraVertices; // input vertices used by side triangles only
  Topology topology;                   // of `triangles` when the input was manifold already
  bool hasTopology = false;            // (its .triangles pointer must be rebound)
};

// `indices` holds 3 * triangleCount ids below `vertexCount`. Unreferenced vertices are dropped.
// The manifold triangles keep the input orientation; every input triangle without a repeated
// vertex appears exactly once, as a triangle of copies of its vertices.
ManifoldCut cutToManifold(const uint32_t* indices, size_t triangleCount, uint32_t vertexCount);

}  // namespace wavemesh

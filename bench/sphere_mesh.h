// Synthetic test meshes for the scaling benchmark: closed, irregular triangle meshes of any
// size on a bumpy sphere, generated in linear time from a deterministic seed.
#pragma once

#include <cstdint>

#include "wavemesh/wavemesh.h"

namespace wmbench {

struct SphereMeshStats {
  uint32_t vertices = 0;
  uint32_t triangles = 0;
  uint64_t flips = 0;        // edge flips applied
  uint32_t max_valence = 0;  // largest vertex valence of the result
  uint32_t min_valence = 0;  // smallest vertex valence of the result
};

// A closed genus-0 manifold mesh of `vertices` vertices (at least 12) and 2 * vertices - 4
// triangles, consistently oriented outwards. Built by inserting random points into random
// triangles of an icosahedron (1:3 splits, each followed by Lawson's Delaunay edge flips on the
// unit sphere), then applying random valid edge flips, so that the connectivity is irregular
// and not a subdivision hierarchy. Positions lie on a sphere of radius ~1 with smooth bumps.
// Linear time; deterministic: the same (vertices, seed) gives the same mesh.
wavemesh::Mesh generateSphereMesh(uint32_t vertices, uint64_t seed, SphereMeshStats* stats = nullptr);

}  // namespace wmbench

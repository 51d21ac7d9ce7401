// Half-edge adjacency of an oriented manifold triangle mesh (with boundaries), built from a
// plain triangle list. Half-edge h = 3f + i runs from corner i of face f to corner i + 1.
// Shared by the simplifier (encoder) and the refinement (both sides).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "edge_map.h"

namespace wavemesh {

inline int32_t nextHalfEdge(int32_t h) { return (h % 3 == 2) ? h - 2 : h + 1; }

inline int32_t prevHalfEdge(int32_t h) { return (h % 3 == 0) ? h + 2 : h - 1; }

struct Topology {
  const std::vector<uint32_t>* triangles = nullptr;  // 3 vertex ids per face
  std::vector<int32_t> twin;        // opposite half-edge, -1 on a boundary
  std::vector<int32_t> vertexEdge;  // one outgoing half-edge per vertex (the boundary one if
                                    // the vertex is on a boundary), -1 if isolated
  std::vector<uint32_t> valence;    // incident faces per vertex
  // Edges between two vertices of more than kBigValence faces, filled by build(): asking
  // whether two such vertices are adjacent would otherwise walk a huge star every time.
  static constexpr uint32_t kBigValence = 64;
  EdgeMap bigEdges;  // value unused
  bool hasBigEdges = false;

  // Builds the adjacency. Returns false on an id out of range and, when `validate`, when the
  // triangles are not an oriented manifold: a directed edge used twice, a repeated vertex in
  // a face, or a vertex whose faces form more than one fan. Without validation (the
  // decoder's refined meshes, manifold by construction) the adjacency of a broken mesh is
  // still in range but walks around a vertex must be bounded by its valence.
  bool build(const std::vector<uint32_t>& tris, uint32_t vertexCount, bool validate = true);

  uint32_t from(int32_t h) const { return (*triangles)[h]; }
  uint32_t to(int32_t h) const { return (*triangles)[nextHalfEdge(h)]; }
  bool onBoundary(uint32_t v) const { return vertexEdge[v] >= 0 && twin[vertexEdge[v]] < 0; }
  // Next outgoing half-edge around from(h), turning towards the face before h's face.
  // -1 at a boundary.
  int32_t rotate(int32_t h) const { return twin[prevHalfEdge(h)]; }
  // The half-edge a -> b, or -1. Costs at most the smaller valence of a and b.
  int32_t find(uint32_t a, uint32_t b) const;
  // Whether a and b share an edge (either direction). Costs at most the smaller valence.
  bool adjacent(uint32_t a, uint32_t b) const;
};

}  // namespace wavemesh

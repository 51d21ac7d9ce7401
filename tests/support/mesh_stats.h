// Topology figures of triangle lists, for checking generators and decoded levels.
#pragma once

#include <cstddef>

#include "wavemesh/wavemesh.h"

namespace wavemesh_test {

// Counts over the triangle list as given (no welding).
struct Topology {
  size_t vertices = 0;  // referenced
  size_t edges = 0;
  size_t faces = 0;
  size_t boundaryEdges = 0;     // one face
  size_t nonManifoldEdges = 0;  // more than two faces
  size_t edgesWithThreeFaces = 0;
  size_t edgesWithFourFaces = 0;
  size_t orientationConflicts = 0;  // directed edge used by more than one face
  size_t nonManifoldVertices = 0;   // faces around it form more than one fan
  size_t degenerateFaces = 0;       // a repeated index
  long long euler() const {
    return static_cast<long long>(vertices) - static_cast<long long>(edges) +
           static_cast<long long>(faces);
  }
  bool closedManifoldOriented() const {
    return boundaryEdges == 0 && nonManifoldEdges == 0 && orientationConflicts == 0 &&
           nonManifoldVertices == 0 && degenerateFaces == 0;
  }
};

// The figures of `m` (indices must be in range). O(n log n).
Topology topology(const wavemesh::Mesh& m);

// Number of distinct vertex indices used by triangles.
size_t referencedVertexCount(const wavemesh::Mesh& mesh);

// Connected components of the triangles, vertices linked through shared indices
// (union-find over triangle vertex indices; unreferenced vertices do not count).
size_t componentCount(const wavemesh::Mesh& mesh);

}  // namespace wavemesh_test

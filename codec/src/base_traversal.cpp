#include "base_traversal.h"

#include "mesh_topology.h"

namespace wavemesh {

std::vector<uint32_t> baseTraversalOrder(const std::vector<uint32_t>& tris, uint32_t vertexCount) {
  Topology topo;
  if (!topo.build(tris, vertexCount)) return tris;
  const size_t faces = tris.size() / 3;
  std::vector<uint8_t> visited(faces, 0);
  std::vector<uint32_t> out;
  out.reserve(tris.size());
  // Half-edges of emitted triangles whose far side is still to be walked, most recent last.
  std::vector<int32_t> pending;
  // Emits the face of `h`, rotated to start at h, and moves on: to the face beyond the edge
  // after h if it is new, else beyond the edge before h; the other is left for later.
  auto walk = [&](int32_t h) {
    while (h >= 0) {
      visited[h / 3] = 1;
      const int32_t n = nextHalfEdge(h), p = prevHalfEdge(h);
      out.insert(out.end(), {tris[h], tris[n], tris[p]});
      const int32_t right = topo.twin[n], left = topo.twin[p];
      const bool goRight = right >= 0 && !visited[right / 3], goLeft = left >= 0 && !visited[left / 3];
      if (goRight && goLeft) pending.push_back(right);
      h = goLeft ? left : goRight ? right : -1;
      while (h < 0 && !pending.empty()) {
        const int32_t next = pending.back();
        pending.pop_back();
        if (!visited[next / 3]) h = next;
      }
    }
  };
  for (size_t f = 0; f < faces; ++f) {
    if (visited[f]) continue;
    const int32_t h = static_cast<int32_t>(3 * f);
    // The first triangle's own first edge is walked last.
    if (topo.twin[h] >= 0) pending.push_back(topo.twin[h]);
    walk(h);
  }
  return out;
}

}  // namespace wavemesh

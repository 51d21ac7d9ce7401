#include "mesh_topology.h"

#include <algorithm>

namespace wavemesh {

bool Topology::build(const std::vector<uint32_t>& tris, uint32_t vertexCount, bool validate) {
  triangles = &tris;
  const size_t halfEdges = tris.size();
  twin.assign(halfEdges, -1);
  vertexEdge.assign(vertexCount, -1);
  valence.assign(vertexCount, 0);
  if (halfEdges % 3 != 0) return false;
  for (size_t f = 0; f < halfEdges; f += 3) {
    const uint32_t a = tris[f], b = tris[f + 1], c = tris[f + 2];
    if (a >= vertexCount || b >= vertexCount || c >= vertexCount) return false;
    if (validate && (a == b || b == c || c == a)) return false;
  }
  // Bucket half-edges by origin vertex (counting sort), then pair a->b with b->a.
  std::vector<uint32_t> target(halfEdges);
  for (size_t h = 0; h < halfEdges; ++h) target[h] = tris[nextHalfEdge(static_cast<int32_t>(h))];
  std::vector<uint32_t> start(vertexCount + 1, 0);
  for (size_t h = 0; h < halfEdges; ++h) ++start[tris[h] + 1];
  for (uint32_t v = 0; v < vertexCount; ++v) start[v + 1] += start[v];
  std::vector<int32_t> byOrigin(halfEdges);
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (size_t h = 0; h < halfEdges; ++h) byOrigin[fill[tris[h]]++] = static_cast<int32_t>(h);
  }
  std::vector<uint32_t> sorted;
  for (uint32_t a = 0; a < vertexCount; ++a) {
    const uint32_t begin = start[a], end = start[a + 1];
    valence[a] = end - begin;
    if (validate) {
      // No directed edge may repeat: the targets of a's outgoing half-edges are distinct.
      if (end - begin <= 16) {
        for (uint32_t i = begin + 1; i < end; ++i)
          for (uint32_t j = begin; j < i; ++j)
            if (target[byOrigin[i]] == target[byOrigin[j]]) return false;
      } else {
        sorted.clear();
        for (uint32_t i = begin; i < end; ++i) sorted.push_back(target[byOrigin[i]]);
        std::sort(sorted.begin(), sorted.end());
        if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) return false;
      }
    }
    for (uint32_t i = begin; i < end; ++i) {
      const int32_t h = byOrigin[i];
      if (twin[h] >= 0) continue;
      const uint32_t b = target[h];
      for (uint32_t j = start[b]; j < start[b + 1]; ++j) {
        const int32_t g = byOrigin[j];
        if (target[g] == a && twin[g] < 0) {
          twin[h] = g;
          twin[g] = h;
          break;
        }
      }
    }
  }
  // One outgoing half-edge per vertex, the boundary one if any; when validating, one fan per
  // vertex: walking around from it meets every face.
  for (uint32_t v = 0; v < vertexCount; ++v) {
    const uint32_t begin = start[v], end = start[v + 1];
    if (begin == end) continue;
    int32_t first = byOrigin[begin];
    int boundaries = 0;
    for (uint32_t i = begin; i < end; ++i) {
      if (twin[byOrigin[i]] < 0) {
        first = byOrigin[i];
        ++boundaries;
      }
    }
    vertexEdge[v] = first;
    if (!validate) continue;
    if (boundaries > 1) return false;
    uint32_t count = 0;
    int32_t h = first;
    do {
      ++count;
      h = rotate(h);
    } while (h >= 0 && h != first && count <= end - begin);
    if (count != end - begin) return false;
  }
  return true;
}

int32_t Topology::find(uint32_t a, uint32_t b) const {
  const int32_t first = vertexEdge[a];
  if (first < 0) return -1;
  int32_t h = first;
  uint32_t steps = 0;
  do {
    if (to(h) == b) return h;
    h = rotate(h);
  } while (h >= 0 && h != first && ++steps < valence[a]);
  return -1;
}

}  // namespace wavemesh

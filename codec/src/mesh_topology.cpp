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
  // Large buckets (a vertex with many faces) are sorted by target so that a search in them
  // is a binary search: pairing stays O(n log n) even around a vertex of valence 100 000.
  constexpr uint32_t kLinearSearch = 16;
  // The pairs formed do not depend on it: the search still finds the lowest-numbered free
  // candidate, and half-edges are still visited in increasing order within each vertex.
  auto byTarget = [&](int32_t x, int32_t y) { return target[x] != target[y] ? target[x] < target[y] : x < y; };
  std::vector<int32_t> sortedBig;  // byOrigin with its large buckets sorted, if there are any
  for (uint32_t v = 0; v < vertexCount; ++v) {
    if (start[v + 1] - start[v] <= kLinearSearch) continue;
    if (sortedBig.empty()) sortedBig = byOrigin;
    std::sort(sortedBig.begin() + start[v], sortedBig.begin() + start[v + 1], byTarget);
  }
  const std::vector<int32_t>& searchIn = sortedBig.empty() ? byOrigin : sortedBig;
  for (uint32_t a = 0; a < vertexCount; ++a) {
    const uint32_t begin = start[a], end = start[a + 1];
    valence[a] = end - begin;
    if (validate) {
      // No directed edge may repeat: the targets of a's outgoing half-edges are distinct.
      if (end - begin <= kLinearSearch) {
        for (uint32_t i = begin + 1; i < end; ++i)
          for (uint32_t j = begin; j < i; ++j)
            if (target[byOrigin[i]] == target[byOrigin[j]]) return false;
      } else {
        for (uint32_t i = begin + 1; i < end; ++i)  // sorted by target
          if (target[searchIn[i]] == target[searchIn[i - 1]]) return false;
      }
    }
    for (uint32_t i = begin; i < end; ++i) {
      const int32_t h = byOrigin[i];
      if (twin[h] >= 0) continue;
      const uint32_t b = target[h];
      uint32_t j = start[b];
      const uint32_t jEnd = start[b + 1];
      if (jEnd - j > kLinearSearch) {  // first half-edge b -> a in the sorted bucket
        j = static_cast<uint32_t>(std::partition_point(searchIn.begin() + j, searchIn.begin() + jEnd,
                                                       [&](int32_t g) { return target[g] < a; }) -
                                  searchIn.begin());
      }
      // In a large bucket at most kLinearSearch candidates b -> a are looked at: more can
      // only be repeated directed edges (a broken mesh), whose pairing must not cost O(n^2).
      for (uint32_t looked = 0; j < jEnd && looked < kLinearSearch; ++j, ++looked) {
        const int32_t g = searchIn[j];
        if (target[g] == a && twin[g] < 0) {
          twin[h] = g;
          twin[g] = h;
          break;
        }
        if (jEnd - start[b] > kLinearSearch && target[g] > a) break;
      }
    }
  }
  bigEdges = EdgeMap();
  for (size_t h = 0; h < halfEdges; ++h)
    if (valence[tris[h]] > kBigValence && valence[target[h]] > kBigValence) bigEdges.set(edgeKey(tris[h], target[h]), 1);
  hasBigEdges = true;
  // One outgoing half-edge per vertex: the boundary one if any (the highest-numbered when a
  // broken mesh has several), else the lowest-numbered; when validating, one fan per vertex:
  // walking around from it meets every face.
  for (uint32_t v = 0; v < vertexCount; ++v) {
    const uint32_t begin = start[v], end = start[v + 1];
    if (begin == end) continue;
    int32_t lowest = byOrigin[begin], boundary = -1;
    int boundaries = 0;
    for (uint32_t i = begin; i < end; ++i) {
      const int32_t h = byOrigin[i];
      lowest = std::min(lowest, h);
      if (twin[h] < 0) {
        boundary = std::max(boundary, h);
        ++boundaries;
      }
    }
    const int32_t first = boundary >= 0 ? boundary : lowest;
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
  // Walk the smaller star: a's outgoing half-edges, or b's (a -> b precedes b -> c).
  const bool fromA = valence[a] <= valence[b];
  const uint32_t v = fromA ? a : b;
  const int32_t first = vertexEdge[v];
  if (first < 0) return -1;
  int32_t h = first;
  uint32_t steps = 0;
  do {
    if (fromA ? to(h) == b : from(prevHalfEdge(h)) == a) return fromA ? h : prevHalfEdge(h);
    h = rotate(h);
  } while (h >= 0 && h != first && ++steps < valence[v]);
  return -1;
}

bool Topology::adjacent(uint32_t a, uint32_t b) const {
  // The neighbours of the smaller star: the ends of its outgoing half-edges, and at a
  // boundary the far end of its last face.
  if (hasBigEdges && valence[a] > kBigValence && valence[b] > kBigValence) return bigEdges.contains(edgeKey(a, b));
  const uint32_t v = valence[a] <= valence[b] ? a : b, w = v == a ? b : a;
  const int32_t first = vertexEdge[v];
  if (first < 0) return false;
  int32_t h = first;
  uint32_t steps = 0;
  do {
    if (to(h) == w) return true;
    const int32_t next = rotate(h);
    if (next < 0 && (*triangles)[prevHalfEdge(h)] == w) return true;
    h = next;
  } while (h >= 0 && h != first && ++steps < valence[v]);
  return false;
}

}  // namespace wavemesh

#include "manifold_cut.h"

#include <algorithm>
#include <numeric>

#include "mesh_topology.h"

namespace wavemesh {
namespace {

struct UnionFind {
  std::vector<uint32_t> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t find(uint32_t x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  }
  void unite(uint32_t a, uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

inline uint32_t nextCorner(uint32_t c) { return c % 3 == 2 ? c - 2 : c + 1; }

}  // namespace

ManifoldCut cutToManifold(const uint32_t* indices, size_t triangleCount, uint32_t vertexCount) {
  ManifoldCut cut;
  // 1. Triangles with a repeated vertex go to the side; the rest form the surface.
  std::vector<uint32_t> tris;
  tris.reserve(triangleCount * 3);
  std::vector<uint8_t> onSurface(vertexCount, 0), onSide(vertexCount, 0);
  for (size_t t = 0; t < triangleCount; ++t) {
    const uint32_t a = indices[3 * t], b = indices[3 * t + 1], c = indices[3 * t + 2];
    if (a == b || b == c || c == a) {
      cut.sideTriangles.insert(cut.sideTriangles.end(), {a, b, c});
      onSide[a] = onSide[b] = onSide[c] = 1;
    } else {
      tris.insert(tris.end(), {a, b, c});
      onSurface[a] = onSurface[b] = onSurface[c] = 1;
    }
  }
  for (uint32_t v = 0; v < vertexCount; ++v)
    if (onSide[v] && !onSurface[v]) cut.extraVertices.push_back(v);

  // Most inputs are oriented manifolds already: then the cut is only a renumbering by first
  // appearance (what the general path below gives them too), found at the cost of one
  // adjacency build.
  {
    std::vector<int32_t> id(vertexCount, -1);
    std::vector<uint32_t> local(tris.size());
    for (size_t c = 0; c < tris.size(); ++c) {
      int32_t& slot = id[tris[c]];
      if (slot < 0) {
        slot = static_cast<int32_t>(cut.original.size());
        cut.original.push_back(tris[c]);
      }
      local[c] = static_cast<uint32_t>(slot);
    }
    if (cut.topology.build(local, static_cast<uint32_t>(cut.original.size()))) {
      cut.vertexCount = static_cast<uint32_t>(cut.original.size());
      cut.triangles = std::move(local);
      cut.hasTopology = true;
      return cut;
    }
    cut.original.clear();
  }

  // 2. Group half-edges by undirected edge (counting sort on the smaller endpoint, then sort
  //    each small bucket by the larger one).
  const uint32_t halfEdges = static_cast<uint32_t>(tris.size());
  auto lo = [&](uint32_t h) { return std::min(tris[h], tris[nextCorner(h)]); };
  auto hi = [&](uint32_t h) { return std::max(tris[h], tris[nextCorner(h)]); };
  std::vector<uint32_t> start(vertexCount + 1, 0);
  for (uint32_t h = 0; h < halfEdges; ++h) ++start[lo(h) + 1];
  for (uint32_t v = 0; v < vertexCount; ++v) start[v + 1] += start[v];
  std::vector<uint32_t> order(halfEdges);
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (uint32_t h = 0; h < halfEdges; ++h) order[fill[lo(h)]++] = h;
  }
  auto before = [&](uint32_t x, uint32_t y) { return hi(x) != hi(y) ? hi(x) < hi(y) : x < y; };
  for (uint32_t v = 0; v < vertexCount; ++v) {
    uint32_t* b = order.data() + start[v];
    const uint32_t n = start[v + 1] - start[v];
    if (n > 16) {
      std::sort(b, b + n, before);
      continue;
    }
    for (uint32_t i = 1; i < n; ++i)  // small buckets: insertion sort
      for (uint32_t j = i; j > 0 && before(b[j], b[j - 1]); --j) std::swap(b[j], b[j - 1]);
  }

  // 3. Pair opposite half-edges of each edge, first come first served; whatever is left over
  //    (non-manifold edges, same-direction neighbours) becomes boundary. `group[h]` is the
  //    first slot of h's edge in `order`, so that an edge can be unpaired as a whole.
  std::vector<int32_t> mate(halfEdges, -1);
  std::vector<uint32_t> group(halfEdges);
  for (uint32_t i = 0; i < halfEdges;) {
    uint32_t j = i;
    while (j < halfEdges && lo(order[j]) == lo(order[i]) && hi(order[j]) == hi(order[i])) ++j;
    for (uint32_t k = i; k < j; ++k) group[order[k]] = i;
    for (uint32_t k = i; k < j; ++k) {
      const uint32_t h = order[k];
      if (mate[h] >= 0) continue;
      for (uint32_t m = k + 1; m < j; ++m) {
        const uint32_t g = order[m];
        if (mate[g] < 0 && tris[g] == tris[nextCorner(h)]) {
          mate[h] = static_cast<int32_t>(g);
          mate[g] = static_cast<int32_t>(h);
          break;
        }
      }
    }
    i = j;
  }

  // 4. Fans: corners around a vertex joined through paired edges share one new vertex. If two
  //    pairs of the same edge end up between the same two new vertices, that edge is cut
  //    entirely and the fans are recomputed (each round removes pairings, so it ends).
  std::vector<uint32_t> cornerVertex(halfEdges);
  for (;;) {
    UnionFind fans(halfEdges);
    for (uint32_t h = 0; h < halfEdges; ++h) {
      if (mate[h] < 0) continue;
      const uint32_t g = static_cast<uint32_t>(mate[h]);
      // h: a->b, g: b->a. Corner of h at a meets the corner of g's next (at a); likewise at b.
      fans.unite(h, nextCorner(g));
      fans.unite(nextCorner(h), g);
    }
    std::vector<uint32_t> rootId(halfEdges, UINT32_MAX);
    cut.original.clear();
    for (uint32_t c = 0; c < halfEdges; ++c) {
      const uint32_t r = fans.find(c);
      if (rootId[r] == UINT32_MAX) {
        rootId[r] = static_cast<uint32_t>(cut.original.size());
        cut.original.push_back(tris[c]);
      }
      cornerVertex[c] = rootId[r];
    }
    // Detect a directed edge of new vertices used twice: bucket half-edges by origin, then
    // compare the targets within each (small) bucket.
    const uint32_t newCount = static_cast<uint32_t>(cut.original.size());
    std::vector<uint32_t> first(newCount + 1, 0);
    for (uint32_t h = 0; h < halfEdges; ++h) ++first[cornerVertex[h] + 1];
    for (uint32_t v = 0; v < newCount; ++v) first[v + 1] += first[v];
    std::vector<uint32_t> byOrigin(halfEdges);
    {
      std::vector<uint32_t> fill(first.begin(), first.end() - 1);
      for (uint32_t h = 0; h < halfEdges; ++h) byOrigin[fill[cornerVertex[h]]++] = h;
    }
    bool changed = false;
    auto cutEdgeOf = [&](uint32_t h) {
      const uint32_t g0 = group[h];
      for (uint32_t k = g0; k < halfEdges && group[order[k]] == g0; ++k) {
        if (mate[order[k]] >= 0) changed = true;
        mate[order[k]] = -1;
      }
    };
    std::vector<uint32_t> bucket;
    for (uint32_t v = 0; v < newCount; ++v) {
      bucket.assign(byOrigin.begin() + first[v], byOrigin.begin() + first[v + 1]);
      auto target = [&](uint32_t h) { return cornerVertex[nextCorner(h)]; };
      auto byTarget = [&](uint32_t x, uint32_t y) { return target(x) < target(y); };
      if (bucket.size() > 16) {
        std::sort(bucket.begin(), bucket.end(), byTarget);
      } else {
        for (size_t i = 1; i < bucket.size(); ++i)  // small buckets: insertion sort
          for (size_t j = i; j > 0 && byTarget(bucket[j], bucket[j - 1]); --j) std::swap(bucket[j], bucket[j - 1]);
      }
      for (size_t i = 1; i < bucket.size(); ++i)
        if (target(bucket[i]) == target(bucket[i - 1])) {
          cutEdgeOf(bucket[i]);
          cutEdgeOf(bucket[i - 1]);
        }
    }
    if (!changed) break;
  }
  cut.vertexCount = static_cast<uint32_t>(cut.original.size());
  cut.triangles = std::move(cornerVertex);
  return cut;
}

}  // namespace wavemesh

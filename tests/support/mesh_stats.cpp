// Topology figures; see mesh_stats.h.
#include "mesh_stats.h"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

namespace wavemesh_test {

using wavemesh::Mesh;

Topology topology(const Mesh& m) {
  Topology t;
  t.faces = m.triangleCount();
  t.vertices = referencedVertexCount(m);
  struct Entry {
    uint64_t key;
    uint32_t corner;  // half-edge 3f+k from corner k to corner k+1
    bool operator<(const Entry& o) const {
      return key < o.key || (key == o.key && corner < o.corner);
    }
  };
  std::vector<Entry> entries;
  entries.reserve(m.indices.size());
  for (size_t f = 0; f < t.faces; ++f) {
    const uint32_t* v = &m.indices[3 * f];
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) ++t.degenerateFaces;
    for (int k = 0; k < 3; ++k) {
      uint32_t a = v[k], b = v[(k + 1) % 3];
      if (a == b) continue;
      if (a > b) std::swap(a, b);
      entries.push_back({(uint64_t{a} << 32) | b, static_cast<uint32_t>(3 * f + k)});
    }
  }
  std::sort(entries.begin(), entries.end());
  // Union-find over corners: corners at one vertex are in one fan when they are joined
  // through manifold edges.
  std::vector<uint32_t> parent(m.indices.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  auto unite = [&](uint32_t a, uint32_t b) { parent[find(a)] = find(b); };
  auto cornerOf = [&](uint32_t halfEdge, uint32_t vertex) {
    const uint32_t f = halfEdge / 3;
    for (uint32_t k = 0; k < 3; ++k) {
      if (m.indices[3 * f + k] == vertex) return 3 * f + k;
    }
    return halfEdge;  // unreachable
  };
  for (size_t i = 0; i < entries.size();) {
    size_t j = i;
    while (j < entries.size() && entries[j].key == entries[i].key) ++j;
    const size_t n = j - i;
    ++t.edges;
    if (n == 1) ++t.boundaryEdges;
    if (n > 2) ++t.nonManifoldEdges;
    if (n == 3) ++t.edgesWithThreeFaces;
    if (n == 4) ++t.edgesWithFourFaces;
    // Directions: from the smaller index to the larger, or back.
    size_t forward = 0;
    for (size_t e = i; e < j; ++e) {
      const uint32_t h = entries[e].corner;
      if (m.indices[h] < m.indices[3 * (h / 3) + (h % 3 + 1) % 3]) ++forward;
    }
    t.orientationConflicts += (forward > 1 ? forward - 1 : 0) +
                              (n - forward > 1 ? n - forward - 1 : 0);
    if (n == 2) {
      const uint32_t a = static_cast<uint32_t>(entries[i].key >> 32);
      const uint32_t b = static_cast<uint32_t>(entries[i].key & 0xffffffffu);
      unite(cornerOf(entries[i].corner, a), cornerOf(entries[i + 1].corner, a));
      unite(cornerOf(entries[i].corner, b), cornerOf(entries[i + 1].corner, b));
    }
    i = j;
  }
  std::vector<std::vector<uint32_t>> rootsByVertex(m.vertexCount());
  for (uint32_t c = 0; c < m.indices.size(); ++c) rootsByVertex[m.indices[c]].push_back(find(c));
  for (auto& roots : rootsByVertex) {
    std::sort(roots.begin(), roots.end());
    if (std::unique(roots.begin(), roots.end()) - roots.begin() > 1) ++t.nonManifoldVertices;
  }
  return t;
}


size_t referencedVertexCount(const Mesh& mesh) {
  std::vector<uint32_t> v = mesh.indices;
  std::sort(v.begin(), v.end());
  return static_cast<size_t>(std::unique(v.begin(), v.end()) - v.begin());
}

size_t componentCount(const Mesh& mesh) {
  const size_t n = mesh.vertexCount();
  std::vector<uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](uint32_t x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  };
  for (size_t t = 0; t < mesh.triangleCount(); ++t) {
    const uint32_t r0 = find(mesh.indices[3 * t]);
    for (int k = 1; k < 3; ++k) {
      const uint32_t r = find(mesh.indices[3 * t + k]);
      if (r != r0) parent[r] = r0;
    }
  }
  std::vector<bool> used(n, false);
  for (uint32_t v : mesh.indices) used[v] = true;
  size_t count = 0;
  for (size_t v = 0; v < n; ++v) {
    if (used[v] && find(static_cast<uint32_t>(v)) == v) ++count;
  }
  return count;
}

}  // namespace wavemesh_test

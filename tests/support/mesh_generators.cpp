// Deterministic test meshes; see mesh_generators.h.
#include "mesh_generators.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <unordered_map>

namespace wavemesh_test {
namespace {

using wavemesh::Mesh;

struct Vec3 {
  double x = 0, y = 0, z = 0;
};

Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 operator*(Vec3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
Vec3 normalized(Vec3 a) {
  const double n = std::sqrt(dot(a, a));
  return n > 0 ? a * (1.0 / n) : a;
}

Vec3 position(const Mesh& m, uint32_t v) {
  return {m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]};
}
void pushPosition(Mesh* m, Vec3 p) {
  m->positions.push_back(static_cast<float>(p.x));
  m->positions.push_back(static_cast<float>(p.y));
  m->positions.push_back(static_cast<float>(p.z));
}
void pushTriangle(Mesh* m, uint32_t a, uint32_t b, uint32_t c) {
  m->indices.push_back(a);
  m->indices.push_back(b);
  m->indices.push_back(c);
}

// Random numbers from std::mt19937 (whose output sequence the standard fixes) through our
// own arithmetic, so that a seed gives the same mesh with every standard library.
class Random {
 public:
  explicit Random(uint32_t seed) : engine_(seed) {}
  uint32_t next() { return static_cast<uint32_t>(engine_()); }
  // Uniform in [0, n), n >= 1.
  uint32_t below(uint32_t n) { return static_cast<uint32_t>((uint64_t{next()} * n) >> 32); }
  // Uniform in [0, 1).
  double unit() { return (next() >> 8) * (1.0 / 16777216.0); }

 private:
  std::mt19937 engine_;
};

uint64_t edgeKey(uint32_t a, uint32_t b) {
  if (a > b) std::swap(a, b);
  return (uint64_t{a} << 32) | b;
}

// The 12 vertices and 20 outward triangles of the regular icosahedron on the unit sphere.
Mesh icosahedron() {
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> v;
  for (int s1 : {-1, 1}) {
    for (int s2 : {-1, 1}) {
      v.push_back({0.0 + s1, phi * s2, 0.0});
      v.push_back({0.0, 0.0 + s1, phi * s2});
      v.push_back({phi * s2, 0.0, 0.0 + s1});
    }
  }
  // Faces = triples of mutually adjacent vertices (edge length 2 before normalisation).
  auto adjacent = [&](int i, int j) {
    const Vec3 d = v[i] - v[j];
    return std::fabs(dot(d, d) - 4.0) < 1e-9;
  };
  Mesh m;
  for (const Vec3& p : v) pushPosition(&m, normalized(p));
  for (int i = 0; i < 12; ++i) {
    for (int j = i + 1; j < 12; ++j) {
      if (!adjacent(i, j)) continue;
      for (int k = j + 1; k < 12; ++k) {
        if (!adjacent(i, k) || !adjacent(j, k)) continue;
        const Vec3 n = cross(v[j] - v[i], v[k] - v[i]);
        if (dot(n, v[i] + v[j] + v[k]) > 0) {
          pushTriangle(&m, i, j, k);
        } else {
          pushTriangle(&m, i, k, j);
        }
      }
    }
  }
  return m;
}

// One exact 1:4 subdivision; new vertices pushed to the unit sphere.
Mesh subdivide(const Mesh& in) {
  Mesh out;
  out.positions = in.positions;
  out.indices.reserve(in.indices.size() * 4);
  std::unordered_map<uint64_t, uint32_t> midpoints;
  midpoints.reserve(in.indices.size());
  auto midpoint = [&](uint32_t a, uint32_t b) {
    auto it = midpoints.emplace(edgeKey(a, b), 0u);
    if (it.second) {
      it.first->second = static_cast<uint32_t>(out.positions.size() / 3);
      pushPosition(&out, normalized(position(in, a) + position(in, b)));
    }
    return it.first->second;
  };
  for (size_t t = 0; t < in.triangleCount(); ++t) {
    const uint32_t a = in.indices[3 * t], b = in.indices[3 * t + 1], c = in.indices[3 * t + 2];
    const uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
    pushTriangle(&out, a, ab, ca);
    pushTriangle(&out, ab, b, bc);
    pushTriangle(&out, ca, bc, c);
    pushTriangle(&out, ab, bc, ca);
  }
  return out;
}

// Radius of the bumpy sphere in direction d (unit).
double bumpyRadius(Vec3 d) {
  return 1.0 + 0.08 * std::sin(4.0 * d.x + 1.0) * std::sin(3.0 * d.y + 2.0) *
                   std::sin(5.0 * d.z + 0.5) +
         0.03 * std::sin(11.0 * d.x - 7.0 * d.z);
}

}  // namespace

void appendMesh(Mesh* mesh, const Mesh& part, double scale, double dx, double dy, double dz) {
  const uint32_t offset = static_cast<uint32_t>(mesh->vertexCount());
  for (size_t v = 0; v < part.vertexCount(); ++v) {
    const Vec3 p = position(part, static_cast<uint32_t>(v));
    pushPosition(mesh, Vec3{p.x * scale + dx, p.y * scale + dy, p.z * scale + dz});
  }
  for (uint32_t i : part.indices) mesh->indices.push_back(i + offset);
}

Mesh loopSubdividedIcosahedron(int levels) {
  Mesh m = icosahedron();
  for (int l = 0; l < levels; ++l) m = subdivide(m);
  return m;
}

Mesh torus(int rings, int segments) {
  rings = std::max(rings, 3);
  segments = std::max(segments, 3);
  const double kPi = 3.14159265358979323846;
  const double major = 1.0, minor = 0.35;
  Mesh m;
  for (int i = 0; i < rings; ++i) {
    const double u = 2.0 * kPi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double v = 2.0 * kPi * j / segments;
      const double r = major + minor * std::cos(v);
      pushPosition(&m, {r * std::cos(u), r * std::sin(u), minor * std::sin(v)});
    }
  }
  auto id = [&](int i, int j) {
    return static_cast<uint32_t>((i % rings) * segments + (j % segments));
  };
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      // Along u then along v is outward (d/du x d/dv points away from the tube's axis).
      pushTriangle(&m, id(i, j), id(i + 1, j), id(i + 1, j + 1));
      pushTriangle(&m, id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  }
  return m;
}

Mesh torusWithHole(int rings, int segments, int holeRings, int holeSegments) {
  rings = std::max(rings, 3);
  segments = std::max(segments, 3);
  holeRings = std::clamp(holeRings, 1, rings - 2);
  holeSegments = std::clamp(holeSegments, 1, segments - 2);
  const Mesh full = torus(rings, segments);
  // torus() writes two triangles per quad, quad (i, j) at triangles 2 * (i * segments + j).
  std::vector<uint32_t> kept;
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      if (i < holeRings && j < holeSegments) continue;
      const size_t t = 2 * (size_t(i) * segments + j);
      kept.insert(kept.end(), full.indices.begin() + 3 * t, full.indices.begin() + 3 * t + 6);
    }
  }
  std::vector<uint32_t> remap(full.vertexCount(), UINT32_MAX);
  for (uint32_t v : kept) remap[v] = 0;
  Mesh m;
  for (size_t v = 0; v < full.vertexCount(); ++v) {
    if (remap[v] == UINT32_MAX) continue;
    remap[v] = static_cast<uint32_t>(m.vertexCount());
    pushPosition(&m, position(full, static_cast<uint32_t>(v)));
  }
  for (uint32_t v : kept) m.indices.push_back(remap[v]);
  return m;
}

Mesh openGrid(int nx, int ny, uint32_t seed) {
  nx = std::max(nx, 1);
  ny = std::max(ny, 1);
  Random rng(seed);
  Mesh m;
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      pushPosition(&m, {double(i), double(j), 0.1 * (rng.unit() - 0.5)});
    }
  }
  auto id = [&](int i, int j) { return static_cast<uint32_t>(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const uint32_t v00 = id(i, j), v10 = id(i + 1, j), v11 = id(i + 1, j + 1),
                     v01 = id(i, j + 1);
      if ((i + j) % 2 == 0) {
        pushTriangle(&m, v00, v10, v11);
        pushTriangle(&m, v00, v11, v01);
      } else {
        pushTriangle(&m, v00, v10, v01);
        pushTriangle(&m, v10, v11, v01);
      }
    }
  }
  return m;
}

Mesh severalComponents() {
  Mesh m;
  appendMesh(&m, loopSubdividedIcosahedron(1), 1.0, -3.0, 0.0, 0.0);
  appendMesh(&m, loopSubdividedIcosahedron(2), 0.8, 0.0, 0.0, 0.5);
  appendMesh(&m, loopSubdividedIcosahedron(3), 1.2, 3.0, 0.5, 0.0);
  appendMesh(&m, torus(12, 8), 1.0, 0.0, 3.0, -0.5);
  return m;
}

namespace {

// Adds to `m` a fin triangle on the edge of triangle t from corner k to corner k+1, its apex
// a new vertex pushed out from the edge's midpoint.
void addFin(Mesh* m, size_t t, int k, double push, bool flip) {
  const uint32_t a = m->indices[3 * t + k], b = m->indices[3 * t + (k + 1) % 3];
  const Vec3 mid = (position(*m, a) + position(*m, b)) * 0.5;
  const uint32_t apex = static_cast<uint32_t>(m->vertexCount());
  pushPosition(m, mid * push);
  if (flip) {
    pushTriangle(m, b, a, apex);
  } else {
    pushTriangle(m, a, b, apex);
  }
}

// Appends an icosahedron scaled by 0.5 that touches vertex `v` of `m` with one of its own
// vertices, which is replaced by `v` (so `v` becomes a non-manifold vertex).
void addTouchingIcosahedron(Mesh* m, uint32_t v) {
  const Mesh ico = icosahedron();
  const Vec3 at = position(*m, v);
  const Vec3 dir = normalized(at);
  // The icosahedron vertex farthest against `dir` is the touching one.
  uint32_t w = 0;
  for (uint32_t i = 1; i < 12; ++i) {
    if (dot(position(ico, i), dir) < dot(position(ico, w), dir)) w = i;
  }
  const Vec3 center = at - position(ico, w) * 0.5;
  std::vector<uint32_t> remap(12);
  for (uint32_t i = 0; i < 12; ++i) {
    if (i == w) {
      remap[i] = v;
    } else {
      remap[i] = static_cast<uint32_t>(m->vertexCount());
      pushPosition(m, position(ico, i) * 0.5 + center);
    }
  }
  for (uint32_t i : ico.indices) m->indices.push_back(remap[i]);
}

}  // namespace

Mesh nonManifoldEdgeOnly() {
  Mesh m = loopSubdividedIcosahedron(1);
  addFin(&m, 0, 0, 1.4, false);
  addFin(&m, 10, 1, 1.3, false);
  addFin(&m, 10, 1, 1.5, true);
  return m;
}

Mesh nonManifoldVertexOnly() {
  Mesh m = loopSubdividedIcosahedron(1);
  addTouchingIcosahedron(&m, 17);
  return m;
}

Mesh nonManifoldFin() {
  Mesh m = nonManifoldEdgeOnly();
  // The bowtie vertex: the first vertex inserted by the subdivision (valence 6) that is on
  // neither fin edge's triangle (triangles 0 and 10 of the closed mesh).
  auto inTriangle = [&](uint32_t v, size_t t) {
    return m.indices[3 * t] == v || m.indices[3 * t + 1] == v || m.indices[3 * t + 2] == v;
  };
  uint32_t v = 12;
  while (inTriangle(v, 0) || inTriangle(v, 10)) ++v;
  addTouchingIcosahedron(&m, v);
  return m;
}

Mesh triangleSoup(int n, uint32_t seed) {
  Random rng(seed);
  Mesh m;
  for (int t = 0; t < n; ++t) {
    const Vec3 c{rng.unit() * 10.0, rng.unit() * 10.0, rng.unit() * 10.0};
    for (int k = 0; k < 3; ++k) {
      pushPosition(&m, c + Vec3{rng.unit() - 0.5, rng.unit() - 0.5, rng.unit() - 0.5});
    }
    pushTriangle(&m, 3 * t, 3 * t + 1, 3 * t + 2);
  }
  return m;
}

Mesh duplicateDegenerateMix() {
  Mesh m = loopSubdividedIcosahedron(1);
  const std::vector<uint32_t> closed = m.indices;
  pushTriangle(&m, 0, 0, 1);
  pushTriangle(&m, 2, 3, 3);
  pushTriangle(&m, 4, 4, 4);
  // Three distinct collinear vertices.
  const uint32_t p = static_cast<uint32_t>(m.vertexCount());
  pushPosition(&m, {1.5, 0.0, 0.0});
  pushPosition(&m, {1.75, 0.25, 0.5});
  pushPosition(&m, {2.0, 0.5, 1.0});
  pushTriangle(&m, p, p + 1, p + 2);
  // Three distinct vertices at one position.
  const uint32_t q = p + 3;
  for (int i = 0; i < 3; ++i) pushPosition(&m, {-1.5, 0.25, 0.25});
  pushTriangle(&m, q, q + 1, q + 2);
  pushTriangle(&m, closed[15], closed[16], closed[17]);
  pushTriangle(&m, closed[21], closed[23], closed[22]);
  return m;
}

// ------------------------------------------------------------------------------------------
// randomIrregular: a half-edge mesh kept in flat arrays. Half-edge h = 3 * f + k goes from
// corner k of triangle f to corner (k + 1) % 3; twin[h] is the opposite half-edge.

namespace {

class IrregularBuilder {
 public:
  IrregularBuilder(uint32_t targetVertices, uint32_t seed) : rng_(seed) {
    const Mesh ico = icosahedron();
    const size_t maxVertices = std::max<size_t>(targetVertices, 12);
    dirs_.reserve(maxVertices);
    valence_.reserve(maxVertices);
    corner_.reserve(6 * maxVertices);
    twin_.reserve(6 * maxVertices);
    for (uint32_t v = 0; v < 12; ++v) {
      dirs_.push_back(position(ico, v));
      valence_.push_back(0);
    }
    corner_ = ico.indices;
    for (uint32_t v : corner_) ++valence_[v];
    // Twins of the icosahedron through an edge map (only 30 edges).
    twin_.assign(corner_.size(), 0);
    std::unordered_map<uint64_t, uint32_t> directed;
    for (uint32_t h = 0; h < corner_.size(); ++h) {
      directed[(uint64_t{corner_[h]} << 32) | corner_[next(h)]] = h;
    }
    for (uint32_t h = 0; h < corner_.size(); ++h) {
      twin_[h] = directed.at((uint64_t{corner_[next(h)]} << 32) | corner_[h]);
    }
    while (dirs_.size() < maxVertices) {
      const uint32_t f = rng_.below(triangleCount());
      split(f);
      // The edges opposite the new vertex (left in triangles f, F - 2, F - 1 as their first
      // half-edge): flipping them moves valence from the old corners, which the split just
      // raised, to the new vertex; without this the oldest vertices' valences grow without
      // bound (as the square root of the number of splits).
      const uint32_t n = triangleCount();
      tryFlip(3 * f);
      tryFlip(3 * (n - 2));
      tryFlip(3 * (n - 1));
      tryFlip(rng_.below(halfEdgeCount()));
    }
    for (uint32_t i = 0, n = halfEdgeCount(); i < n / 2; ++i) {
      tryFlip(rng_.below(halfEdgeCount()));
    }
  }

  Mesh mesh() const {
    Mesh m;
    m.positions.reserve(3 * dirs_.size());
    for (const Vec3& d : dirs_) pushPosition(&m, d * bumpyRadius(d));
    m.indices = corner_;
    return m;
  }

 private:
  static uint32_t next(uint32_t h) { return h % 3 == 2 ? h - 2 : h + 1; }
  static uint32_t prev(uint32_t h) { return h % 3 == 0 ? h + 2 : h - 1; }
  uint32_t triangleCount() const { return static_cast<uint32_t>(corner_.size() / 3); }
  uint32_t halfEdgeCount() const { return static_cast<uint32_t>(corner_.size()); }

  void link(uint32_t h, uint32_t g) {
    twin_[h] = g;
    twin_[g] = h;
  }

  // Splits triangle f = (a, b, c) 1:3 at a new vertex inside it:
  // f becomes (a, b, v) and (b, c, v), (c, a, v) are appended.
  void split(uint32_t f) {
    const uint32_t a = corner_[3 * f], b = corner_[3 * f + 1], c = corner_[3 * f + 2];
    const uint32_t t0 = twin_[3 * f], t1 = twin_[3 * f + 1], t2 = twin_[3 * f + 2];
    // Barycentric weights kept away from the edges.
    const double wa = 1.0 + 3.0 * rng_.unit(), wb = 1.0 + 3.0 * rng_.unit(),
                 wc = 1.0 + 3.0 * rng_.unit();
    const uint32_t v = static_cast<uint32_t>(dirs_.size());
    dirs_.push_back(normalized(dirs_[a] * wa + dirs_[b] * wb + dirs_[c] * wc));
    valence_.push_back(3);
    ++valence_[a];
    ++valence_[b];
    ++valence_[c];
    const uint32_t g = triangleCount(), k = g + 1;
    corner_[3 * f + 2] = v;
    corner_.insert(corner_.end(), {b, c, v, c, a, v});
    twin_.resize(corner_.size());
    link(3 * f, t0);
    link(3 * g, t1);
    link(3 * k, t2);
    link(3 * f + 1, 3 * g + 2);  // b->v / v->b
    link(3 * g + 1, 3 * k + 2);  // c->v / v->c
    link(3 * k + 1, 3 * f + 2);  // a->v / v->a
  }

  // Whether the vertex that half-edge outHalfEdge leaves has an edge to `to`: walks the
  // half-edges leaving that vertex.
  bool hasEdge(uint32_t outHalfEdge, uint32_t to) const {
    uint32_t h = outHalfEdge;
    do {
      if (corner_[next(h)] == to) return true;
      h = twin_[prev(h)];
    } while (h != outHalfEdge);
    return false;
  }

  static bool positive(Vec3 p, Vec3 q, Vec3 r) {
    return dot(cross(q - p, r - p), p + q + r) > 0;
  }

  static int deviation(int valence) { return (valence - 6) * (valence - 6); }

  // Flips the edge of half-edge h when that keeps the mesh valid and does not fold it.
  // Flips that move valences towards 6 are always taken, neutral ones often, the others
  // sometimes: valences stay varied but bounded.
  void tryFlip(uint32_t h) {
    const uint32_t g = twin_[h];
    const uint32_t a = corner_[h], b = corner_[next(h)], c = corner_[prev(h)],
                   d = corner_[prev(g)];
    if (c == d || valence_[a] <= 3 || valence_[b] <= 3) return;
    const int before = deviation(valence_[a]) + deviation(valence_[b]) +
                       deviation(valence_[c]) + deviation(valence_[d]);
    const int after = deviation(valence_[a] - 1) + deviation(valence_[b] - 1) +
                      deviation(valence_[c] + 1) + deviation(valence_[d] + 1);
    const uint32_t roll = rng_.below(16);
    if (after > before && roll >= 3) return;
    if (after == before && roll >= 8) return;
    if (!positive(dirs_[c], dirs_[a], dirs_[d]) || !positive(dirs_[d], dirs_[b], dirs_[c])) {
      return;
    }
    const bool fromC = valence_[c] <= valence_[d];
    if (fromC ? hasEdge(prev(h), d) : hasEdge(prev(g), c)) return;
    const uint32_t f = h / 3, e = g / 3;
    const uint32_t tCA = twin_[prev(h)], tBC = twin_[next(h)];
    const uint32_t tAD = twin_[next(g)], tDB = twin_[prev(g)];
    // f = (c, a, d), e = (d, b, c).
    corner_[3 * f] = c;
    corner_[3 * f + 1] = a;
    corner_[3 * f + 2] = d;
    corner_[3 * e] = d;
    corner_[3 * e + 1] = b;
    corner_[3 * e + 2] = c;
    link(3 * f, tCA);
    link(3 * f + 1, tAD);
    link(3 * e, tDB);
    link(3 * e + 1, tBC);
    link(3 * f + 2, 3 * e + 2);
    --valence_[a];
    --valence_[b];
    ++valence_[c];
    ++valence_[d];
  }

  Random rng_;
  std::vector<Vec3> dirs_;
  std::vector<uint32_t> valence_;
  std::vector<uint32_t> corner_;
  std::vector<uint32_t> twin_;
};

}  // namespace

Mesh randomIrregular(uint32_t targetVertices, uint32_t seed) {
  return IrregularBuilder(targetVertices, seed).mesh();
}

// ------------------------------------------------------------------------------------------

namespace {

struct StandardEntry {
  const char* name;
  Mesh (*make)();
};

const std::vector<StandardEntry>& standardEntries() {
  static const std::vector<StandardEntry> entries = {
      {"icosahedron", [] { return loopSubdividedIcosahedron(0); }},
      {"ico_subdiv1", [] { return loopSubdividedIcosahedron(1); }},
      {"ico_subdiv3", [] { return loopSubdividedIcosahedron(3); }},
      {"torus_12x8", [] { return torus(12, 8); }},
      {"torus_30x17", [] { return torus(30, 17); }},
      {"torus_with_hole", [] { return torusWithHole(16, 10, 3, 2); }},
      {"grid_9x7", [] { return openGrid(9, 7, 3); }},
      {"grid_1x1", [] { return openGrid(1, 1, 4); }},
      {"several_components", [] { return severalComponents(); }},
      {"nonmanifold_fin", [] { return nonManifoldFin(); }},
      {"nonmanifold_edge_only", [] { return nonManifoldEdgeOnly(); }},
      {"nonmanifold_vertex_only", [] { return nonManifoldVertexOnly(); }},
      {"soup_1", [] { return triangleSoup(1, 5); }},
      {"soup_60", [] { return triangleSoup(60, 6); }},
      {"irregular_200", [] { return randomIrregular(200, 7); }},
      {"irregular_3000", [] { return randomIrregular(3000, 8); }},
      {"duplicate_degenerate_mix", [] { return duplicateDegenerateMix(); }},
  };
  return entries;
}

}  // namespace

std::vector<std::string> standardTestMeshNames() {
  std::vector<std::string> names;
  for (const StandardEntry& e : standardEntries()) names.push_back(e.name);
  return names;
}

Mesh standardTestMesh(const std::string& name) {
  for (const StandardEntry& e : standardEntries()) {
    if (name == e.name) return e.make();
  }
  return Mesh{};
}

}  // namespace wavemesh_test

// Closed irregular meshes on a bumpy sphere (see sphere_mesh.h).
//
// The mesh is kept as a corner table while it is built: corner c (0..3T-1) belongs to
// triangle c / 3, corner_vertex[c] is its vertex and opposite[c] is the corner facing it
// across the edge that c does not touch. A 1:3 split and an edge flip both update the
// table locally, so the whole construction is linear in the number of vertices.
#include "sphere_mesh.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace wmbench {
namespace {

// splitmix64: tiny, fast and fully specified (unlike the standard distributions).
class Random {
 public:
  explicit Random(uint64_t seed) : state_(seed) {}
  uint64_t next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, n), n < 2^32.
  uint32_t below(uint64_t n) { return static_cast<uint32_t>(((next() >> 32) * n) >> 32); }
  // Uniform in [0, 1).
  double unit() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }

 private:
  uint64_t state_;
};

struct Vec3 {
  double x, y, z;
};

Vec3 normalized(Vec3 v) {
  const double n = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
  return {v.x / n, v.y / n, v.z / n};
}

double det(const Vec3& a, const Vec3& b, const Vec3& c) {
  return a.x * (b.y * c.z - b.z * c.y) - a.y * (b.x * c.z - b.z * c.x) +
         a.z * (b.x * c.y - b.y * c.x);
}

inline uint32_t nextCorner(uint32_t c) { return c % 3 == 2 ? c - 2 : c + 1; }
inline uint32_t prevCorner(uint32_t c) { return c % 3 == 0 ? c + 2 : c - 1; }

class Builder {
 public:
  Builder(uint32_t vertices, uint64_t seed)
      : n_(vertices),
        rng_(seed),
        corner_vertex_(3 * (2 * static_cast<size_t>(vertices) - 4)),
        opposite_(corner_vertex_.size()),
        dir_(vertices),
        valence_(vertices, 0) {}

  void build(SphereMeshStats* stats) {
    icosahedron();
    // Each inserted point is followed by Lawson's edge flips, which keep the mesh the
    // Delaunay triangulation of its points on the unit sphere (expected O(1) flips each).
    for (uint32_t v = 12; v < n_; ++v) insert(v);
    // Then random valid flips, whatever the Delaunay criterion says (a few per cent of the
    // edges flip), so that the connectivity is not a function of the points alone.
    const uint64_t corners = corner_vertex_.size();
    for (uint64_t i = 0; i < corners / 40; ++i) tryFlip(rng_.below(corners), false);
    if (stats) {
      stats->vertices = n_;
      stats->triangles = static_cast<uint32_t>(corner_vertex_.size() / 3);
      stats->flips = flips_;
      stats->max_valence = *std::max_element(valence_.begin(), valence_.end());
      stats->min_valence = *std::min_element(valence_.begin(), valence_.end());
    }
  }

  wavemesh::Mesh mesh() const {
    wavemesh::Mesh m;
    m.positions.resize(3 * static_cast<size_t>(n_));
    for (uint32_t v = 0; v < n_; ++v) {
      const Vec3& u = dir_[v];
      // Smooth bumps: a few low-frequency waves, radius within [0.85, 1.15].
      const double bump = 0.08 * std::sin(5.0 * u.x + 0.3) * std::sin(4.0 * u.y + 1.1) *
                              std::sin(6.0 * u.z + 2.0) +
                          0.05 * std::sin(11.0 * u.x + 7.0 * u.z) +
                          0.02 * std::cos(17.0 * u.y - 9.0 * u.x);
      const double r = 1.0 + bump;
      m.positions[3 * static_cast<size_t>(v) + 0] = static_cast<float>(u.x * r);
      m.positions[3 * static_cast<size_t>(v) + 1] = static_cast<float>(u.y * r);
      m.positions[3 * static_cast<size_t>(v) + 2] = static_cast<float>(u.z * r);
    }
    m.indices = corner_vertex_;
    return m;
  }

 private:
  void icosahedron() {
    const double p = (1.0 + std::sqrt(5.0)) / 2.0;
    const Vec3 verts[12] = {{-1, p, 0}, {1, p, 0},  {-1, -p, 0}, {1, -p, 0}, {0, -1, p}, {0, 1, p},
                            {0, -1, -p}, {0, 1, -p}, {p, 0, -1},  {p, 0, 1},  {-p, 0, -1}, {-p, 0, 1}};
    static const uint32_t faces[20][3] = {
        {0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
        {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
        {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    for (int v = 0; v < 12; ++v) dir_[v] = normalized(verts[v]);
    for (uint32_t f = 0; f < 20; ++f) {
      uint32_t a = faces[f][0], b = faces[f][1], c = faces[f][2];
      if (det(dir_[a], dir_[b], dir_[c]) < 0) std::swap(b, c);  // orient outwards
      corner_vertex_[3 * f + 0] = a;
      corner_vertex_[3 * f + 1] = b;
      corner_vertex_[3 * f + 2] = c;
      ++valence_[a];
      ++valence_[b];
      ++valence_[c];
    }
    // Opposites of the 60 corners by brute force: corner c faces the edge
    // next(c) -> prev(c); its opposite faces the same edge the other way round.
    for (uint32_t c = 0; c < 60; ++c) {
      const uint32_t from = corner_vertex_[nextCorner(c)], to = corner_vertex_[prevCorner(c)];
      bool found = false;
      for (uint32_t d = 0; d < 60 && !found; ++d) {
        if (corner_vertex_[nextCorner(d)] == to && corner_vertex_[prevCorner(d)] == from) {
          opposite_[c] = d;
          found = true;
        }
      }
      if (!found) throw std::logic_error("icosahedron is not a closed oriented manifold");
    }
    triangles_ = 20;
  }

  // Twice the area of triangle t on the unit sphere's chords.
  double area(uint32_t t) const {
    const Vec3 &a = dir_[corner_vertex_[3 * t]], &b = dir_[corner_vertex_[3 * t + 1]],
               &c = dir_[corner_vertex_[3 * t + 2]];
    const Vec3 u{b.x - a.x, b.y - a.y, b.z - a.z}, v{c.x - a.x, c.y - a.y, c.z - a.z};
    const double x = u.y * v.z - u.z * v.y, y = u.z * v.x - u.x * v.z, z = u.x * v.y - u.y * v.x;
    return x * x + y * y + z * z;
  }

  // Splits a random triangle (v0, v1, v2) into (v0, v1, p), (v1, v2, p), (v2, v0, p). The
  // triangle is the largest of three drawn at random, which keeps the point density even.
  void insert(uint32_t p) {
    uint32_t t = rng_.below(triangles_);
    double best = area(t);
    for (int k = 0; k < 2; ++k) {
      const uint32_t u = rng_.below(triangles_);
      const double a = area(u);
      if (a > best) best = a, t = u;
    }
    const uint32_t t1 = triangles_, t2 = triangles_ + 1;
    triangles_ += 2;
    const uint32_t c = 3 * t;
    const uint32_t v0 = corner_vertex_[c], v1 = corner_vertex_[c + 1], v2 = corner_vertex_[c + 2];
    const uint32_t o0 = opposite_[c], o1 = opposite_[c + 1], o2 = opposite_[c + 2];

    const double w0 = 0.1 + rng_.unit(), w1 = 0.1 + rng_.unit(), w2 = 0.1 + rng_.unit();
    const Vec3 &a = dir_[v0], &b = dir_[v1], &d = dir_[v2];
    dir_[p] = normalized({w0 * a.x + w1 * b.x + w2 * d.x, w0 * a.y + w1 * b.y + w2 * d.y,
                          w0 * a.z + w1 * b.z + w2 * d.z});

    setTriangle(t, v0, v1, p);
    setTriangle(t1, v1, v2, p);
    setTriangle(t2, v2, v0, p);
    link(3 * t + 2, o2);
    link(3 * t1 + 2, o0);
    link(3 * t2 + 2, o1);
    link(3 * t + 0, 3 * t1 + 1);
    link(3 * t + 1, 3 * t2 + 0);
    link(3 * t1 + 0, 3 * t2 + 1);
    ++valence_[v0];
    ++valence_[v1];
    ++valence_[v2];
    valence_[p] = 3;

    // Legalize the edges facing p; a flip exposes two new edges facing p.
    stack_.clear();
    stack_.push_back(3 * t + 2);
    stack_.push_back(3 * t1 + 2);
    stack_.push_back(3 * t2 + 2);
    while (!stack_.empty()) {
      const uint32_t k = stack_.back();
      stack_.pop_back();
      const uint32_t tk = k - k % 3, tn = opposite_[k] - opposite_[k] % 3;
      if (!tryFlip(k, true)) continue;
      // The flip rewrote triangles tk = (p, b, d) and tn = (d, e, p).
      stack_.push_back(tk + 0);
      stack_.push_back(tn + 2);
    }
  }

  // Flips the edge that corner c faces, if the flip is valid (and, with `delaunay`, if the
  // edge is not locally Delaunay): triangles (a, b, e) and (d, e, b) become (a, b, d) and
  // (d, e, a), in the same two triangle slots.
  bool tryFlip(uint32_t c, bool delaunay) {
    const uint32_t o = opposite_[c];
    const uint32_t cn = nextCorner(c), cp = prevCorner(c), on = nextCorner(o), op = prevCorner(o);
    const uint32_t a = corner_vertex_[c], b = corner_vertex_[cn], e = corner_vertex_[cp];
    const uint32_t d = corner_vertex_[o];
    if (a == d || valence_[b] <= 3 || valence_[e] <= 3) return false;
    const Vec3 &pa = dir_[a], &pb = dir_[b], &pe = dir_[e], &pd = dir_[d];
    if (delaunay) {
      // Flip only when d lies above the plane of (a, b, e), i.e. inside its circumcircle
      // on the sphere.
      const Vec3 ab{pb.x - pa.x, pb.y - pa.y, pb.z - pa.z},
          ae{pe.x - pa.x, pe.y - pa.y, pe.z - pa.z}, ad{pd.x - pa.x, pd.y - pa.y, pd.z - pa.z};
      if (det(ab, ae, ad) <= 1e-15) return false;
    }
    // No fold: both new triangles must still face outwards on the unit sphere.
    const double eps = 1e-15;
    if (det(pa, pb, pd) <= eps || det(pd, pe, pa) <= eps) return false;
    // No duplicate edge: a and d must not be neighbours already.
    if (valence_[a] <= valence_[d] ? adjacent(c, d) : adjacent(o, a)) return false;

    const uint32_t o_ab = opposite_[cp], o_ea = opposite_[cn];
    const uint32_t o_bd = opposite_[on], o_de = opposite_[op];
    const uint32_t tb = c - c % 3, to = o - o % 3;
    setTriangle(tb / 3, a, b, d);
    setTriangle(to / 3, d, e, a);
    link(tb + 0, o_bd);
    link(tb + 2, o_ab);
    link(to + 0, o_ea);
    link(to + 2, o_de);
    link(tb + 1, to + 1);
    --valence_[b];
    --valence_[e];
    ++valence_[a];
    ++valence_[d];
    ++flips_;
    return true;
  }

  // Whether `target` is a neighbour of the vertex of corner k (walks around that vertex).
  bool adjacent(uint32_t k, uint32_t target) const {
    const uint32_t start = k;
    do {
      if (corner_vertex_[nextCorner(k)] == target) return true;
      k = prevCorner(opposite_[prevCorner(k)]);
    } while (k != start);
    return false;
  }

  void setTriangle(uint32_t t, uint32_t a, uint32_t b, uint32_t c) {
    corner_vertex_[3 * t + 0] = a;
    corner_vertex_[3 * t + 1] = b;
    corner_vertex_[3 * t + 2] = c;
  }
  void link(uint32_t c, uint32_t d) {
    opposite_[c] = d;
    opposite_[d] = c;
  }

  uint32_t n_;
  Random rng_;
  std::vector<uint32_t> corner_vertex_;
  std::vector<uint32_t> opposite_;
  std::vector<Vec3> dir_;
  std::vector<uint32_t> valence_;
  std::vector<uint32_t> stack_;
  uint32_t triangles_ = 0;
  uint64_t flips_ = 0;
};

}  // namespace

wavemesh::Mesh generateSphereMesh(uint32_t vertices, uint64_t seed, SphereMeshStats* stats) {
  Builder builder(std::max<uint32_t>(vertices, 12), seed);
  builder.build(stats);
  return builder.mesh();
}

}  // namespace wmbench

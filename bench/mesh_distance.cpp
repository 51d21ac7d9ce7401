// Metro-like surface distance (see mesh_distance.h).
#include "mesh_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace wmbench {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

Point3 operator+(const Point3& a, const Point3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Point3 operator-(const Point3& a, const Point3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Point3 operator*(double s, const Point3& a) { return {s * a.x, s * a.y, s * a.z}; }
double dot(const Point3& a, const Point3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Point3 cross(const Point3& a, const Point3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double coord(const Point3& p, int axis) { return axis == 0 ? p.x : axis == 1 ? p.y : p.z; }

// Closest point of segment [a, b] to p (a when the segment is a point); squared distance.
double closestPointOnSegment(const Point3& p, const Point3& a, const Point3& b, Point3* closest) {
  const Point3 d = b - a;
  const double dd = dot(d, d);
  double t = dd > 0 ? dot(p - a, d) / dd : 0.0;
  t = std::min(1.0, std::max(0.0, t));
  const Point3 q = a + t * d;
  const Point3 e = p - q;
  *closest = q;
  return dot(e, e);
}

}  // namespace

double closestPointOnTriangle(const Point3& p, const Point3& a, const Point3& b, const Point3& c,
                              Point3* closest) {
  Point3 best_point;
  const Point3 ab = b - a;
  const Point3 ac = c - a;
  const Point3 n = cross(ab, ac);
  const double nn = dot(n, n);
  const double longest = std::max({dot(ab, ab), dot(ac, ac), dot(c - b, c - b)});
  // |n|^2 = |ab|^2 |ac|^2 sin^2(angle at a): below about 1e-24 of longest^2 the triangle is
  // taken as its segments (collinear corners, or a sliver whose plane is numerically unsure).
  bool use_edges[3] = {true, true, true};  // ab, bc, ca
  if (nn > 1e-24 * longest * longest) {
    const Point3 ap = p - a;
    const double lb = dot(cross(ap, ac), n) / nn;
    const double lc = dot(cross(ab, ap), n) / nn;
    const double la = 1.0 - lb - lc;
    if (la >= 0 && lb >= 0 && lc >= 0) {
      best_point = a + lb * ab + lc * ac;
      if (closest) *closest = best_point;
      const Point3 e = p - best_point;
      return dot(e, e);
    }
    // Outside the triangle in its plane: the closest point is on an edge whose line separates
    // the projection from the triangle, i.e. opposite a negative barycentric coordinate.
    use_edges[0] = lc < 0;
    use_edges[1] = la < 0;
    use_edges[2] = lb < 0;
  }
  const Point3* ends[3][2] = {{&a, &b}, {&b, &c}, {&c, &a}};
  double best = kInfinity;
  for (int e = 0; e < 3; ++e) {
    if (!use_edges[e]) continue;
    Point3 q;
    const double d = closestPointOnSegment(p, *ends[e][0], *ends[e][1], &q);
    if (d < best) {
      best = d;
      best_point = q;
    }
  }
  if (closest) *closest = best_point;
  return best;
}

// A uniform grid of cubic cells over the bounding box of the triangles; each cell lists the
// triangles that may meet it.
struct Surface::Grid {
  Point3 origin;
  double cell = 1;
  int n[3] = {1, 1, 1};
  std::vector<uint32_t> start;  // cells + 1 offsets into items
  std::vector<uint32_t> items;  // triangle indices
  mutable std::vector<uint32_t> stamp;  // last query that measured each triangle
  mutable uint32_t query = 0;

  size_t cellIndex(int i, int j, int k) const {
    return (static_cast<size_t>(k) * n[1] + j) * n[0] + i;
  }
  int cellOf(double x, int axis) const {
    const double f = std::floor((x - coord(origin, axis)) / cell);
    if (!(f >= 0)) return 0;  // also NaN
    return f >= n[axis] ? n[axis] - 1 : static_cast<int>(f);
  }
};

Surface::~Surface() = default;

Surface::Surface(const std::vector<float>& positions, const std::vector<uint32_t>& indices,
                 const SamplingOptions& sampling) {
  const size_t vertex_count = positions.size() / 3;
  auto vertex = [&](uint32_t v) {
    return Point3{positions[3 * size_t{v}], positions[3 * size_t{v} + 1],
                  positions[3 * size_t{v} + 2]};
  };
  auto finite = [](const Point3& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  };

  // Usable triangles and the vertices they reference, in first-use order.
  std::vector<char> referenced(vertex_count, 0);
  std::vector<uint32_t> vertex_order;
  for (size_t t = 0; t + 2 < indices.size(); t += 3) {
    const uint32_t* f = &indices[t];
    if (f[0] >= vertex_count || f[1] >= vertex_count || f[2] >= vertex_count) continue;
    const Point3 p[3] = {vertex(f[0]), vertex(f[1]), vertex(f[2])};
    if (!finite(p[0]) || !finite(p[1]) || !finite(p[2])) continue;
    corners_.insert(corners_.end(), p, p + 3);
    for (int k = 0; k < 3; ++k) {
      if (!referenced[f[k]]) {
        referenced[f[k]] = 1;
        vertex_order.push_back(f[k]);
      }
    }
  }
  const size_t triangles = corners_.size() / 3;

  // Bounding box and areas.
  Point3 lo{kInfinity, kInfinity, kInfinity}, hi{-kInfinity, -kInfinity, -kInfinity};
  for (const Point3& p : corners_) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  if (triangles > 0) {
    const Point3 d = hi - lo;
    diagonal_ = std::sqrt(dot(d, d));
  }
  std::vector<double> areas(triangles);
  for (size_t t = 0; t < triangles; ++t) {
    const Point3* c = &corners_[3 * t];
    const Point3 n = cross(c[1] - c[0], c[2] - c[0]);
    areas[t] = 0.5 * std::sqrt(dot(n, n));
    area_ += areas[t];
  }

  // Samples: the vertices, then the centroids of the k x k sub-triangles of each triangle.
  for (uint32_t v : vertex_order) sample_points_.push_back(vertex(v));
  sample_weights_.assign(sample_points_.size(), area_ > 0 ? 0.0 : 1.0);
  const double target = std::max(sampling.samples_per_vertex * static_cast<double>(vertex_order.size()),
                                  static_cast<double>(sampling.min_samples));
  const double density = area_ > 0 ? target / area_ : 0;
  for (size_t t = 0; t < triangles; ++t) {
    if (!(areas[t] > 0)) continue;
    const double wanted = std::sqrt(areas[t] * density);
    const long k = std::max(1L, std::min(4096L, std::lround(wanted)));
    const Point3& a = corners_[3 * t];
    const Point3 ab = corners_[3 * t + 1] - a;
    const Point3 ac = corners_[3 * t + 2] - a;
    const double inv = 1.0 / static_cast<double>(k);
    const double weight = areas[t] * inv * inv;
    for (long i = 0; i < k; ++i) {
      for (long j = 0; i + j < k; ++j) {
        // The sub-triangle (i, j) (i+1, j) (i, j+1) pointing like the triangle ...
        const double u = (static_cast<double>(i) + 1.0 / 3.0) * inv;
        const double v = (static_cast<double>(j) + 1.0 / 3.0) * inv;
        sample_points_.push_back(a + u * ab + v * ac);
        sample_weights_.push_back(weight);
        // ... and the one (i+1, j) (i, j+1) (i+1, j+1) pointing the other way.
        if (i + j + 2 <= k) {
          const double u2 = (static_cast<double>(i) + 2.0 / 3.0) * inv;
          const double v2 = (static_cast<double>(j) + 2.0 / 3.0) * inv;
          sample_points_.push_back(a + u2 * ab + v2 * ac);
          sample_weights_.push_back(weight);
        }
      }
    }
  }

  // The grid: about two cells per triangle, cubic cells, at least one cell per axis.
  grid_ = std::make_unique<Grid>();
  Grid& g = *grid_;
  g.stamp.assign(triangles, 0);
  if (triangles == 0) {
    g.start.assign(2, 0);
    return;
  }
  g.origin = lo;
  const double extent[3] = {hi.x - lo.x, hi.y - lo.y, hi.z - lo.z};
  const double largest = std::max({extent[0], extent[1], extent[2]});
  const double wanted_cells = std::min(2.0 * static_cast<double>(triangles), double{1 << 22});
  auto cellsFor = [&](double h, int* n) {
    double product = 1;
    for (int axis = 0; axis < 3; ++axis) {
      const double c = std::ceil(extent[axis] / h);
      n[axis] = c < 1 ? 1 : c > 4096 ? 4096 : static_cast<int>(c);
      product *= n[axis];
    }
    return product;
  };
  if (largest > 0) {
    // The largest cell size that gives at least wanted_cells cells, by bisection on log h.
    double h_lo = largest / 4096, h_hi = largest;
    for (int it = 0; it < 60; ++it) {
      const double h = std::sqrt(h_lo * h_hi);
      int n[3];
      (cellsFor(h, n) >= wanted_cells ? h_lo : h_hi) = h;
    }
    g.cell = h_lo;
    cellsFor(g.cell, g.n);
  } else {
    g.cell = 1;  // every corner at one point: one cell
  }
  const size_t cells = static_cast<size_t>(g.n[0]) * g.n[1] * g.n[2];

  // (cell, triangle) pairs: every cell of the triangle's box, and when the box spans more than
  // a few cells, only those whose centre is within half a cell diagonal of the triangle.
  std::vector<std::pair<uint32_t, uint32_t>> pairs;
  pairs.reserve(triangles * 4);
  const double reach2 = 0.75 * g.cell * g.cell * (1 + 1e-9);
  for (size_t t = 0; t < triangles; ++t) {
    const Point3* c = &corners_[3 * t];
    int from[3], to[3];
    for (int axis = 0; axis < 3; ++axis) {
      const double a = coord(c[0], axis), b = coord(c[1], axis), d = coord(c[2], axis);
      from[axis] = g.cellOf(std::min({a, b, d}), axis);
      to[axis] = g.cellOf(std::max({a, b, d}), axis);
    }
    const long span =
        static_cast<long>(to[0] - from[0] + 1) * (to[1] - from[1] + 1) * (to[2] - from[2] + 1);
    for (int k = from[2]; k <= to[2]; ++k) {
      for (int j = from[1]; j <= to[1]; ++j) {
        for (int i = from[0]; i <= to[0]; ++i) {
          if (span > 8) {
            const Point3 centre = g.origin + Point3{(i + 0.5) * g.cell, (j + 0.5) * g.cell,
                                                    (k + 0.5) * g.cell};
            if (closestPointOnTriangle(centre, c[0], c[1], c[2]) > reach2) continue;
          }
          pairs.emplace_back(static_cast<uint32_t>(g.cellIndex(i, j, k)), static_cast<uint32_t>(t));
        }
      }
    }
  }
  g.start.assign(cells + 1, 0);
  for (const auto& pr : pairs) ++g.start[pr.first + 1];
  for (size_t i = 0; i < cells; ++i) g.start[i + 1] += g.start[i];
  g.items.resize(pairs.size());
  std::vector<uint32_t> fill(g.start.begin(), g.start.end() - 1);
  for (const auto& pr : pairs) g.items[fill[pr.first]++] = pr.second;
}

double Surface::squaredDistance(const Point3& p) const {
  const Grid& g = *grid_;
  const size_t triangles = corners_.size() / 3;
  if (triangles == 0) return kInfinity;
  if (++g.query == 0) {  // wrapped: forget every stamp
    std::fill(g.stamp.begin(), g.stamp.end(), 0);
    g.query = 1;
  }
  const int ci[3] = {g.cellOf(p.x, 0), g.cellOf(p.y, 1), g.cellOf(p.z, 2)};
  int max_ring = 0;
  for (int axis = 0; axis < 3; ++axis) {
    max_ring = std::max({max_ring, ci[axis], g.n[axis] - 1 - ci[axis]});
  }
  double best = kInfinity;
  auto visit = [&](int i, int j, int k) {
    // Skip the cell when its box is already farther than the best triangle.
    double gap2 = 0;
    const int idx[3] = {i, j, k};
    for (int axis = 0; axis < 3; ++axis) {
      const double lo = coord(g.origin, axis) + idx[axis] * g.cell;
      const double x = coord(p, axis);
      const double gap = x < lo ? lo - x : x > lo + g.cell ? x - lo - g.cell : 0.0;
      gap2 += gap * gap;
    }
    if (gap2 >= best) return;
    const size_t cell = g.cellIndex(i, j, k);
    for (uint32_t s = g.start[cell]; s < g.start[cell + 1]; ++s) {
      const uint32_t t = g.items[s];
      if (g.stamp[t] == g.query) continue;
      g.stamp[t] = g.query;
      const Point3* c = &corners_[3 * size_t{t}];
      best = std::min(best, closestPointOnTriangle(p, c[0], c[1], c[2]));
    }
  };
  for (int r = 0; r <= max_ring; ++r) {
    const int k0 = std::max(0, ci[2] - r), k1 = std::min(g.n[2] - 1, ci[2] + r);
    const int j0 = std::max(0, ci[1] - r), j1 = std::min(g.n[1] - 1, ci[1] + r);
    const int i0 = std::max(0, ci[0] - r), i1 = std::min(g.n[0] - 1, ci[0] + r);
    for (int k = k0; k <= k1; ++k) {
      const bool k_face = std::abs(k - ci[2]) == r;
      for (int j = j0; j <= j1; ++j) {
        if (k_face || std::abs(j - ci[1]) == r) {
          for (int i = i0; i <= i1; ++i) visit(i, j, k);
        } else {
          if (ci[0] - r >= 0) visit(ci[0] - r, j, k);
          if (r > 0 && ci[0] + r < g.n[0]) visit(ci[0] + r, j, k);
        }
      }
    }
    // Every cell not visited yet is at least r whole cells away from p.
    const double reach = static_cast<double>(r) * g.cell;
    if (best <= reach * reach) break;
  }
  return best;
}

OneSidedDistance oneSidedDistance(const Surface& from, const Surface& to) {
  OneSidedDistance out;
  const std::vector<Point3>& points = from.samplePoints();
  const std::vector<double>& weights = from.sampleWeights();
  out.samples = points.size();
  double sum_w = 0, sum_d = 0, sum_d2 = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    const double d2 = to.squaredDistance(points[i]);
    const double d = std::sqrt(d2);
    out.max = std::max(out.max, d);
    const double w = weights[i];
    if (w > 0) {
      sum_w += w;
      sum_d += w * d;
      sum_d2 += w * d2;
    }
  }
  if (sum_w > 0) {
    out.rms = std::sqrt(sum_d2 / sum_w);
    out.mean = sum_d / sum_w;
  }
  return out;
}

MeshDistance meshDistance(const Surface& a, const Surface& b) {
  MeshDistance out;
  out.a_to_b = oneSidedDistance(a, b);
  out.b_to_a = oneSidedDistance(b, a);
  out.rms = std::max(out.a_to_b.rms, out.b_to_a.rms);
  out.hausdorff = std::max(out.a_to_b.max, out.b_to_a.max);
  return out;
}

}  // namespace wmbench

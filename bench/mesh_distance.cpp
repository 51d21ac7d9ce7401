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

// A triangle with what every query of it needs computed once.
struct PreparedTriangle {
  Point3 a, b, c;
  Point3 ab, ac, n;  // edges from a, and their cross product
  double inv_nn = 0;  // 1 / |n|^2; 0 for a degenerate triangle, measured as its segments
};

PreparedTriangle prepare(const Point3& a, const Point3& b, const Point3& c) {
  PreparedTriangle t;
  t.a = a;
  t.b = b;
  t.c = c;
  t.ab = b - a;
  t.ac = c - a;
  t.n = cross(t.ab, t.ac);
  const double nn = dot(t.n, t.n);
  const double longest = std::max({dot(t.ab, t.ab), dot(t.ac, t.ac), dot(c - b, c - b)});
  // |n|^2 = |ab|^2 |ac|^2 sin^2(angle at a): below about 1e-24 of longest^2 the triangle is
  // taken as its segments (collinear corners, or a sliver whose plane is numerically unsure).
  t.inv_nn = nn > 1e-24 * longest * longest ? 1.0 / nn : 0.0;
  return t;
}

// The closest point of t to p and the squared distance to it; when `bound` shows that the
// triangle cannot be nearer than `bound`, returns a value >= bound without *closest.
double nearestOnTriangle(const PreparedTriangle& t, const Point3& p, double bound, Point3* closest) {
  bool use_edges[3] = {true, true, true};  // ab, bc, ca
  if (t.inv_nn > 0) {
    const Point3 ap = p - t.a;
    const double h = dot(ap, t.n);
    const double plane2 = h * h * t.inv_nn;  // squared distance to the triangle's plane
    if (plane2 >= bound) return plane2;
    const double lb = dot(cross(ap, t.ac), t.n) * t.inv_nn;
    const double lc = dot(cross(t.ab, ap), t.n) * t.inv_nn;
    const double la = 1.0 - lb - lc;
    if (la >= 0 && lb >= 0 && lc >= 0) {
      *closest = t.a + lb * t.ab + lc * t.ac;
      const Point3 e = p - *closest;
      return dot(e, e);
    }
    // Outside the triangle in its plane: the closest point is on an edge whose line separates
    // the projection from the triangle, i.e. opposite a negative barycentric coordinate.
    use_edges[0] = lc < 0;
    use_edges[1] = la < 0;
    use_edges[2] = lb < 0;
  }
  const Point3* ends[3][2] = {{&t.a, &t.b}, {&t.b, &t.c}, {&t.c, &t.a}};
  double best = kInfinity;
  for (int e = 0; e < 3; ++e) {
    if (!use_edges[e]) continue;
    Point3 q;
    const double d = closestPointOnSegment(p, *ends[e][0], *ends[e][1], &q);
    if (d < best) {
      best = d;
      *closest = q;
    }
  }
  return best;
}

}  // namespace

double closestPointOnTriangle(const Point3& p, const Point3& a, const Point3& b, const Point3& c,
                              Point3* closest) {
  Point3 q;
  const double d2 = nearestOnTriangle(prepare(a, b, c), p, kInfinity, &q);
  if (closest) *closest = q;
  return d2;
}

// A bounding-volume hierarchy over the triangles: boxes split at the median of the triangle
// centroids along their longest axis, down to leaves of a few triangles. The triangles are
// stored in leaf order, so that a leaf is a range of them.
struct Surface::Tree {
  struct Node {
    Point3 lo, hi;
    uint32_t first = 0;  // leaf: first triangle; inner node: index of the first of two children
    uint32_t count = 0;  // leaf: triangles (> 0); inner node: 0
  };
  std::vector<Node> nodes;  // nodes[0] is the root
  std::vector<PreparedTriangle> triangles;  // in leaf order
};

namespace {

constexpr uint32_t kLeafSize = 4;

double boxDistanceSquared(const Point3& p, const Point3& lo, const Point3& hi) {
  double d2 = 0;
  const double gaps[3] = {std::max({lo.x - p.x, 0.0, p.x - hi.x}),
                          std::max({lo.y - p.y, 0.0, p.y - hi.y}),
                          std::max({lo.z - p.z, 0.0, p.z - hi.z})};
  for (double g : gaps) d2 += g * g;
  return d2;
}

}  // namespace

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
  std::vector<Point3> corners;  // 3 per triangle
  std::vector<char> referenced(vertex_count, 0);
  std::vector<uint32_t> vertex_order;
  for (size_t t = 0; t + 2 < indices.size(); t += 3) {
    const uint32_t* f = &indices[t];
    if (f[0] >= vertex_count || f[1] >= vertex_count || f[2] >= vertex_count) continue;
    const Point3 p[3] = {vertex(f[0]), vertex(f[1]), vertex(f[2])};
    if (!finite(p[0]) || !finite(p[1]) || !finite(p[2])) continue;
    corners.insert(corners.end(), p, p + 3);
    for (int k = 0; k < 3; ++k) {
      if (!referenced[f[k]]) {
        referenced[f[k]] = 1;
        vertex_order.push_back(f[k]);
      }
    }
  }
  const size_t triangles = corners.size() / 3;
  triangle_count_ = triangles;

  // Bounding box and areas.
  Point3 lo{kInfinity, kInfinity, kInfinity}, hi{-kInfinity, -kInfinity, -kInfinity};
  for (const Point3& p : corners) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  if (triangles > 0) {
    const Point3 d = hi - lo;
    diagonal_ = std::sqrt(dot(d, d));
  }
  std::vector<double> areas(triangles);
  for (size_t t = 0; t < triangles; ++t) {
    const Point3* c = &corners[3 * t];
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
    const Point3& a = corners[3 * t];
    const Point3 ab = corners[3 * t + 1] - a;
    const Point3 ac = corners[3 * t + 2] - a;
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

  // The tree, built without recursion from a stack of (node, range) tasks.
  tree_ = std::make_unique<Tree>();
  if (triangles == 0) return;
  std::vector<Point3> centroids(triangles);
  std::vector<uint32_t> order(triangles);
  for (size_t t = 0; t < triangles; ++t) {
    const Point3* c = &corners[3 * t];
    centroids[t] = (1.0 / 3.0) * (c[0] + c[1] + c[2]);
    order[t] = static_cast<uint32_t>(t);
  }
  std::vector<Tree::Node>& nodes = tree_->nodes;
  nodes.reserve(2 * (triangles / kLeafSize + 1));
  nodes.emplace_back();
  struct Task {
    uint32_t node, begin, end;
  };
  std::vector<Task> tasks = {{0, 0, static_cast<uint32_t>(triangles)}};
  while (!tasks.empty()) {
    const Task task = tasks.back();
    tasks.pop_back();
    Point3 lo{kInfinity, kInfinity, kInfinity}, hi{-kInfinity, -kInfinity, -kInfinity};
    Point3 clo = lo, chi = hi;  // bounds of the centroids
    for (uint32_t i = task.begin; i < task.end; ++i) {
      for (int k = 0; k < 3; ++k) {
        const Point3& p = corners[3 * size_t{order[i]} + k];
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
      }
      const Point3& c = centroids[order[i]];
      clo = {std::min(clo.x, c.x), std::min(clo.y, c.y), std::min(clo.z, c.z)};
      chi = {std::max(chi.x, c.x), std::max(chi.y, c.y), std::max(chi.z, c.z)};
    }
    nodes[task.node].lo = lo;
    nodes[task.node].hi = hi;
    const Point3 extent = chi - clo;
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
    if (task.end - task.begin <= kLeafSize || !(coord(extent, axis) > 0)) {
      // A leaf (also when every centroid is the same point: nothing to split on).
      nodes[task.node].first = task.begin;
      nodes[task.node].count = task.end - task.begin;
      continue;
    }
    const uint32_t mid = task.begin + (task.end - task.begin) / 2;
    std::nth_element(order.begin() + task.begin, order.begin() + mid, order.begin() + task.end,
                     [&](uint32_t x, uint32_t y) {
                       const double cx = coord(centroids[x], axis), cy = coord(centroids[y], axis);
                       return cx < cy || (cx == cy && x < y);
                     });
    const uint32_t child = static_cast<uint32_t>(nodes.size());
    nodes[task.node].first = child;
    nodes[task.node].count = 0;
    nodes.emplace_back();
    nodes.emplace_back();
    tasks.push_back({child, task.begin, mid});
    tasks.push_back({child + 1, mid, task.end});
  }
  // Triangles in leaf order.
  tree_->triangles.reserve(triangles);
  for (uint32_t t : order) {
    const Point3* c = &corners[3 * size_t{t}];
    tree_->triangles.push_back(prepare(c[0], c[1], c[2]));
  }
}

double Surface::squaredDistance(const Point3& p) const { return closestPoint(p, nullptr, nullptr); }

double Surface::closestPoint(const Point3& p, Point3* closest, const Point3* hint) const {
  const std::vector<Tree::Node>& nodes = tree_->nodes;
  double best = kInfinity;
  Point3 best_point;
  if (nodes.empty()) return best;
  if (hint) {
    const Point3 e = p - *hint;
    best = dot(e, e);
    best_point = *hint;
  }
  // Depth first, the nearer child first, skipping boxes no nearer than the best so far.
  struct Entry {
    uint32_t node;
    double d2;
  };
  Entry stack[128];
  int size = 0;
  stack[size++] = {0, boxDistanceSquared(p, nodes[0].lo, nodes[0].hi)};
  while (size > 0) {
    const Entry e = stack[--size];
    if (e.d2 >= best) continue;
    const Tree::Node& n = nodes[e.node];
    if (n.count > 0) {
      for (uint32_t t = n.first; t < n.first + n.count; ++t) {
        Point3 q;
        const double d2 = nearestOnTriangle(tree_->triangles[t], p, best, &q);
        if (d2 < best) {
          best = d2;
          best_point = q;
        }
      }
      continue;
    }
    const uint32_t a = n.first, b = n.first + 1;
    const double da = boxDistanceSquared(p, nodes[a].lo, nodes[a].hi);
    const double db = boxDistanceSquared(p, nodes[b].lo, nodes[b].hi);
    // Push the farther first so that the nearer is taken next.
    if (da <= db) {
      if (db < best) stack[size++] = {b, db};
      if (da < best) stack[size++] = {a, da};
    } else {
      if (da < best) stack[size++] = {a, da};
      if (db < best) stack[size++] = {b, db};
    }
  }
  if (closest) *closest = best_point;
  return best;
}

OneSidedDistance oneSidedDistance(const Surface& from, const Surface& to) {
  OneSidedDistance out;
  const std::vector<Point3>& points = from.samplePoints();
  const std::vector<double>& weights = from.sampleWeights();
  out.samples = points.size();
  double sum_w = 0, sum_d = 0, sum_d2 = 0;
  // Consecutive samples are near one another: the closest point of one bounds the search of
  // the next (an upper bound only, the answer is still the exact closest point).
  Point3 last;
  bool have_last = false;
  for (size_t i = 0; i < points.size(); ++i) {
    Point3 q;
    const double d2 = to.closestPoint(points[i], &q, have_last ? &last : nullptr);
    if (std::isfinite(d2)) {
      last = q;
      have_last = true;
    }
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

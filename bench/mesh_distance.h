// Symmetric surface-to-surface distance between two triangle meshes, in the manner of Metro
// (Cignoni, Rocchini, Scopigno 1998): each surface is sampled, and every sample is measured
// against the exact closest point of the other surface's triangles.
//
// Sampling is deterministic and area-weighted: every vertex referenced by a triangle is a
// sample (it counts for the maximum only), and every triangle of area A is cut into k x k
// similar sub-triangles (the regular 1:k^2 subdivision) with k = max(1, round(sqrt(A *
// density))), one sample at the centroid of each, of weight A / k^2. `density` is chosen so
// that the triangle samples number about max(samples_per_vertex * V, min_samples). Triangles
// of zero area get no samples of their own and are measured against as segments.
//
// Closest points come from a bounding-volume hierarchy over the triangles of the target
// surface (median splits, leaves of four triangles), searched depth first, nearer box first,
// skipping every box farther than the closest triangle found so far.
//
// No dependency beyond the C++ standard library.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace wmbench {

struct Point3 {
  double x = 0, y = 0, z = 0;
};

// The closest point of triangle (a, b, c) to p, and the squared distance to it. Works on
// degenerate triangles (collinear or coincident corners): the closest point of their segments.
double closestPointOnTriangle(const Point3& p, const Point3& a, const Point3& b, const Point3& c,
                              Point3* closest = nullptr);

struct SamplingOptions {
  double samples_per_vertex = 10;  // about this many triangle samples per referenced vertex ...
  size_t min_samples = 100000;     // ... but at least this many
};

// One triangle mesh prepared both as a sample set and as a closest-point target. Triangles
// whose indices are out of range are ignored. Build once, measure against as often as needed.
class Surface {
 public:
  Surface(const std::vector<float>& positions, const std::vector<uint32_t>& indices,
          const SamplingOptions& sampling = SamplingOptions());
  ~Surface();
  Surface(const Surface&) = delete;
  Surface& operator=(const Surface&) = delete;

  size_t triangleCount() const { return triangle_count_; }
  double area() const { return area_; }
  // Diagonal of the bounding box of the referenced vertices (0 for an empty surface).
  double boundingBoxDiagonal() const { return diagonal_; }
  size_t sampleCount() const { return sample_points_.size(); }
  // The samples: the referenced vertices first (weight 0), then the triangle samples (weight =
  // the area each stands for; the weights add up to area()). When the area is 0, every vertex
  // sample has weight 1 instead, so that a surface of degenerate triangles still has an RMS.
  const std::vector<Point3>& samplePoints() const { return sample_points_; }
  const std::vector<double>& sampleWeights() const { return sample_weights_; }

  // Squared distance from p to the closest point of the surface; infinity when the surface has
  // no triangle.
  double squaredDistance(const Point3& p) const;
  // The same, and the closest point itself. `hint`, when given, is a point of this surface (the
  // closest point of a nearby query, say): it is returned when no point is nearer, and only
  // speeds up the search otherwise.
  double closestPoint(const Point3& p, Point3* closest, const Point3* hint = nullptr) const;

 private:
  struct Tree;

  size_t triangle_count_ = 0;
  std::vector<Point3> sample_points_;
  std::vector<double> sample_weights_;
  double area_ = 0;
  double diagonal_ = 0;
  std::unique_ptr<Tree> tree_;
};

// Distance from the samples of `from` to the surface `to`.
struct OneSidedDistance {
  double rms = 0;   // sqrt(sum w d^2 / sum w) over the weighted samples (see sampleWeights())
  double mean = 0;  // sum w d / sum w
  double max = 0;   // over all samples, vertices included
  size_t samples = 0;
};
OneSidedDistance oneSidedDistance(const Surface& from, const Surface& to);

// Both directions, and the symmetric figures: the larger RMS of the two directions and the
// Hausdorff distance (the larger maximum). Absolute units (divide by a diagonal to normalise).
struct MeshDistance {
  OneSidedDistance a_to_b, b_to_a;
  double rms = 0;
  double hausdorff = 0;
};
MeshDistance meshDistance(const Surface& a, const Surface& b);

}  // namespace wmbench

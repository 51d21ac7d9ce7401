// Rate-distortion (--rate-distortion): how far each level of a Wavemesh stream is from the
// original surface against the bytes received so far, for the default (adaptive) prediction
// and for midpoint-only prediction (the published Wavemesh), with Draco cl10's decoded mesh as
// one point. Distances are mesh_distance.h's symmetric RMS and Hausdorff distances, divided by
// the bounding-box diagonal of the original's referenced vertices. bench/README.md says how
// the two curves are compared.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "input_mesh.h"
#include "mesh_distance.h"
#include "stats.h"

namespace wmbench {

// One point of a rate-distortion curve.
struct RdPoint {
  int level = 0;
  uint64_t vertices = 0;
  uint64_t triangles = 0;
  uint64_t bytes = 0;  // received: header + base + the chunks of the levels up to this one
  double bpv = kNaN;   // 8 * bytes / input vertices
  double rms = kNaN;
  double hausdorff = kNaN;
  double rms_to_original = kNaN, max_to_original = kNaN;      // samples of the level mesh
  double rms_from_original = kNaN, max_from_original = kNaN;  // samples of the original
};

struct RdCurve {
  bool ok = false;
  std::string error;
  std::vector<RdPoint> points;  // by level, bytes increasing
};

struct RdResult {
  std::string name;
  std::string path;
  int bits = 0;
  uint64_t vertices = 0;  // referenced vertices of the input
  double diagonal = kNaN;
  RdCurve adaptive, midpoint;
  bool draco_ok = false;
  std::string draco_error;
  RdPoint draco;  // level unused
  // The midpoint curve's RMS at each adaptive level's bytes (NaN: before its first point).
  std::vector<double> midpoint_at_adaptive;
  size_t checked = 0;
  std::vector<int> equal_levels, above_levels;  // adaptive levels level with / above midpoint
  bool same_pyramid = false;  // the same vertex and triangle counts at every level
  size_t meshes_measured = 0;  // distinct level meshes measured (Draco's not counted)
  size_t meshes_reused = 0;    // level meshes equal to one measured before, distances reused
  double seconds = kNaN;
  std::string svg_path;  // written plot, empty if none (set by the caller that writes it)
};

// `original` is the input mesh as read (float positions), built once for all bit depths.
RdResult rateDistortion(const InputMesh& in, int bits, int effort, const Surface& original);

}  // namespace wmbench

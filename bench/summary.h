// What is concluded over the meshes of one bit depth, for the markdown and the JSON reports
// alike: the geometric means of the three ratios (over the meshes where all three could be
// measured, so that the means compare the same meshes), and the size-ratio summary across
// bit depths (geometric mean, largest ratio, how many meshes are well above Draco cl10).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "measure.h"
#include "stats.h"

namespace wmbench {

struct Summary {
  size_t meshes = 0;  // meshes with all three ratios
  double size_ratio = kNaN, encode_ratio = kNaN, decode_ratio = kNaN;
};

Summary summarize(const std::vector<MeshRow>& rows);

// The results of one bit depth.
struct BitsRun {
  int bits = 0;
  std::vector<MeshRow> rows;  // one per input file, in input order
  Summary summary;
};

// A mesh whose Wavemesh stream is more than 20 % larger than Draco cl10's is counted apart.
constexpr double kRatioThreshold = 1.20;

// Wavemesh / Draco cl10 sizes of one bit depth over the meshes where both could be measured.
struct RatioSummary {
  size_t meshes = 0;  // meshes with a ratio
  double geomean = kNaN;
  double max = kNaN;
  std::string max_mesh;
  size_t above = 0;  // meshes whose ratio is above kRatioThreshold
};

RatioSummary ratioSummary(const std::vector<MeshRow>& rows);

}  // namespace wmbench

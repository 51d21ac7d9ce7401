// The scaling test (--generated-1m): how Wavemesh's encode time and memory grow from 50k to
// 1M vertices, on generated closed irregular meshes (sphere_mesh.h). Each case is encoded and
// decoded once in a fresh process (the bench re-executed in a hidden child mode), so that the
// peak resident set size measured around the encode is that of the mesh and the encoder alone,
// not what earlier meshes left in the heap.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "stats.h"

namespace wmbench {

struct ScalingRow {
  std::string name;
  uint32_t target_vertices = 0;
  bool ok = false;
  std::string error;
  uint64_t vertices = 0;
  uint64_t triangles = 0;
  int levels = 0;
  uint64_t bytes = 0;
  double bpv = kNaN;
  double encode_ms = kNaN;
  double encode_us_per_vertex = kNaN;
  double decode_ms = kNaN;
  uint64_t hwm_before = 0;  // child's peak RSS just before the encode, bytes
  uint64_t hwm_after = 0;   // child's peak RSS just after the encode, bytes
  double encode_peak_bytes_per_vertex = kNaN;
  bool lossless = false;
};

// The first argument that runs the hidden child mode instead of the bench.
extern const char* const kScalingChildFlag;

// The child mode: `wavemesh-bench --internal-scaling-child MESHFILE BITS EFFORT` (argv as
// main's). Returns the process's exit status.
int scalingChildMain(int argc, char** argv);

// The 1M case, then the 50k one, at `bits` and `effort`; problems are reported on stderr and
// in each row's `error`.
std::vector<ScalingRow> runScalingTest(int bits, int effort);

// Encode time per vertex of the largest case over that of the smallest; 1 = linear scaling.
double scalingRatio(const std::vector<ScalingRow>& rows);

}  // namespace wmbench

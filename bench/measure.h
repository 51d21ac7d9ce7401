// The main measurement: one mesh at one bit depth, Wavemesh against Draco cl7 and cl10 in the
// same process, on the same triangles and the same number of quantization bits. Only the
// encode and decode calls are timed (median of the runs); reading the file and building the
// draco::Mesh are not. The Wavemesh stream is also checked lossless (grid_lossless_check.h).
#pragma once

#include <cstdint>
#include <string>

#include "draco_codec.h"
#include "wavemesh/wavemesh.h"
#include "input_mesh.h"
#include "stats.h"

namespace wmbench {

struct MeshRow {
  std::string name;
  std::string path;
  bool read_ok = false;
  std::string error;  // first failure (read, encode, decode, lossless), empty when all is well
  uint64_t vertices = 0;
  uint64_t triangles = 0;

  bool wm_ok = false;  // encoded and decoded
  int levels = 0;
  uint64_t base_vertices = 0;
  uint64_t wm_bytes = 0;
  double wm_bpv = kNaN, conn_bpv = kNaN, geom_bpv = kNaN;
  double wm_encode_ms = kNaN, wm_decode_ms = kNaN;
  bool lossless = false;

  DracoFigures cl7, cl10;
  // Wavemesh / Draco cl10; set only when both codecs succeeded.
  double size_ratio = kNaN, encode_ratio = kNaN, decode_ratio = kNaN;
};

// `effort` is the Wavemesh encoder's EncodeOptions::effort; `runs` encodes and decodes per codec.
MeshRow benchMesh(const InputMesh& in, int bits, int runs, int effort);

// The Wavemesh encoder as every timed run uses it: `bits`, `effort`, one thread (the
// figures are one thread's CPU time, stats.h).
wavemesh::EncodeOptions benchEncodeOptions(int bits, int effort);

}  // namespace wmbench

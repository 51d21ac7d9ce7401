#include "grid_lossless_check.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "text_format.h"

namespace wmbench {

namespace {

// Quantizes on Draco's grid: origin at the bounding-box minimum, one scale for all axes
// from the largest extent, q = floor((x - min) * ((2^bits - 1) / range) + 0.5).
std::vector<uint32_t> quantize(const CompactMesh& mesh, int bits) {
  const size_t n = mesh.vertexCount();
  std::vector<uint32_t> q(3 * n, 0);
  if (n == 0) return q;
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a) lo[a] = hi[a] = mesh.positions[a];
  for (size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      const double x = mesh.positions[3 * i + a];
      lo[a] = std::min(lo[a], x);
      hi[a] = std::max(hi[a], x);
    }
  }
  const double range = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  if (!(range > 0)) return q;
  const double scale = static_cast<double>((uint64_t{1} << bits) - 1) / range;
  for (size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      const double x = mesh.positions[3 * i + a];
      q[3 * i + a] = static_cast<uint32_t>(std::floor((x - lo[a]) * scale + 0.5));
    }
  }
  return q;
}

using TriangleKey = std::array<uint32_t, 9>;

// The triangle as its three grid positions, rotated to the lexicographically smallest of its
// three rotations (orientation kept).
TriangleKey triangleKey(const uint32_t* grid, uint32_t a, uint32_t b, uint32_t c) {
  const uint32_t corners[3] = {a, b, c};
  TriangleKey best{};
  for (int r = 0; r < 3; ++r) {
    TriangleKey key;
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = corners[(r + k) % 3];
      for (int axis = 0; axis < 3; ++axis) key[3 * k + axis] = grid[3 * size_t{v} + axis];
    }
    if (r == 0 || key < best) best = key;
  }
  return best;
}

}  // namespace

bool checkLossless(const CompactMesh& input, int bits, const wavemesh::DecodedMesh& decoded,
                   std::string* why) {
  const size_t dv = decoded.mesh.vertexCount();
  if (decoded.grid_positions.size() != 3 * dv) {
    *why = format("decoded mesh has %zu grid coordinates for %zu vertices",
                  decoded.grid_positions.size(), dv);
    return false;
  }
  if (dv != input.vertexCount()) {
    *why = format("decoded %zu vertices, input references %zu", dv, input.vertexCount());
    return false;
  }
  if (decoded.mesh.triangleCount() != input.triangleCount() ||
      decoded.mesh.indices.size() % 3 != 0) {
    *why = format("decoded %zu triangles, input has %zu", decoded.mesh.triangleCount(),
                  input.triangleCount());
    return false;
  }
  for (uint32_t v : decoded.mesh.indices) {
    if (v >= dv) {
      *why = format("decoded index %u out of range (%zu vertices)", v, dv);
      return false;
    }
  }
  const std::vector<uint32_t> grid = quantize(input, bits);
  const size_t t = input.triangleCount();
  std::vector<TriangleKey> expected(t), got(t);
  for (size_t i = 0; i < t; ++i) {
    const uint32_t* in = &input.indices[3 * i];
    const uint32_t* out = &decoded.mesh.indices[3 * i];
    expected[i] = triangleKey(grid.data(), in[0], in[1], in[2]);
    got[i] = triangleKey(decoded.grid_positions.data(), out[0], out[1], out[2]);
  }
  std::sort(expected.begin(), expected.end());
  std::sort(got.begin(), got.end());
  const auto mismatch = std::mismatch(expected.begin(), expected.end(), got.begin());
  if (mismatch.first != expected.end()) {
    const TriangleKey& e = *mismatch.first;
    *why = format("triangle multisets differ (first: expected (%u %u %u)(%u %u %u)(%u %u %u))",
                  e[0], e[1], e[2], e[3], e[4], e[5], e[6], e[7], e[8]);
    return false;
  }
  return true;
}

}  // namespace wmbench

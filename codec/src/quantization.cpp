#include "quantization.h"

#include <cmath>
#include <limits>
#include <string>

namespace wavemesh {

Status quantizePositions(const std::vector<float>& positions, const std::vector<uint8_t>& used,
                         int bits, Grid* grid, std::vector<uint32_t>* quantized) {
  const size_t n = positions.size() / 3;
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (size_t v = 0; v < n; ++v) {
    if (!used[v]) continue;
    for (int a = 0; a < 3; ++a) {
      const float x = positions[3 * v + a];
      if (!std::isfinite(x)) {
        return Status::Error(StatusCode::kInvalidArgument,
                             "vertex " + std::to_string(v) + " has a coordinate that is not finite (" +
                                 (std::isnan(x) ? std::string("NaN") : std::string("infinite")) + ")");
      }
      lo[a] = std::min(lo[a], static_cast<double>(x));
      hi[a] = std::max(hi[a], static_cast<double>(x));
    }
  }
  double range = 0;
  for (int a = 0; a < 3; ++a) range = std::max(range, hi[a] - lo[a]);
  const uint32_t maxq = static_cast<uint32_t>((1ull << bits) - 1);
  // The header stores the step as a float32: a subnormal one keeps too few bits for
  // origin + q * step to stay on the grid (below 2^-149 it is 0).
  if (range > 0 && range / maxq < static_cast<double>(std::numeric_limits<float>::min()))
    return Status::Error(StatusCode::kInvalidArgument, "coordinates span too little for a float grid step (extent " +
                                                           std::to_string(range) + ")");
  const double scale = range > 0 ? maxq / range : 0.0;
  grid->bits = bits;
  for (int a = 0; a < 3; ++a) grid->origin[a] = static_cast<float>(std::isfinite(lo[a]) ? lo[a] : 0.0);
  grid->step = static_cast<float>(range > 0 ? range / maxq : 0.0);
  for (int a = 0; a < 3; ++a)  // the decoder must be able to dequantize the far corner
    if (!std::isfinite(grid->origin[a] + static_cast<float>(maxq) * grid->step))
      return Status::Error(StatusCode::kInvalidArgument, "coordinates too large for float dequantization (extent " +
                                                             std::to_string(range) + ")");
  quantized->assign(3 * n, 0);
  for (size_t v = 0; v < n; ++v) {
    if (!used[v]) continue;
    for (int a = 0; a < 3; ++a) {
      const double q = std::floor((positions[3 * v + a] - lo[a]) * scale + 0.5);
      (*quantized)[3 * v + a] = static_cast<uint32_t>(std::min<double>(std::max(q, 0.0), maxq));
    }
  }
  return Status::Ok();
}

}  // namespace wavemesh

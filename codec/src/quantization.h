// Quantization of positions on Draco's grid: origin at the bounding-box minimum, one step for
// all axes = largest extent / (2^bits - 1).
#pragma once

#include <cstdint>
#include <vector>

#include "wavemesh/wavemesh.h"

namespace wavemesh {

struct Grid {
  int bits = 0;
  float origin[3] = {0, 0, 0};
  float step = 0;  // 0 when every vertex is at the same point
};

// Quantizes the vertices flagged in `used` (others get 0). Fails with a message naming the
// vertex and the value when a used coordinate is not finite.
Status quantizePositions(const std::vector<float>& positions, const std::vector<uint8_t>& used,
                         int bits, Grid* grid, std::vector<uint32_t>* quantized);

inline float dequantize(const Grid& g, int axis, uint32_t q) {
  return g.origin[axis] + static_cast<float>(q) * g.step;
}

}  // namespace wavemesh

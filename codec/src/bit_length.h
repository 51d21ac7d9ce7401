// Bits needed to write an unsigned value: shared by the geometry coder's contexts and the
// simplifier's cost estimate.
#pragma once

#include <cstdint>

namespace wavemesh {

// 0 for 0, else the position of v's highest set bit plus one.
inline int bitLength(uint64_t v) {
#if defined(__GNUC__) || defined(__clang__)
  return v == 0 ? 0 : 64 - __builtin_clzll(v);
#else
  int n = 0;
  for (; v; v >>= 1) ++n;
  return n;
#endif
}

}  // namespace wavemesh

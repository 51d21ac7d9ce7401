#include "summary.h"

#include <cmath>

namespace wmbench {

Summary summarize(const std::vector<MeshRow>& rows) {
  std::vector<double> size, enc, dec;
  Summary s;
  for (const MeshRow& r : rows) {
    if (!(std::isfinite(r.size_ratio) && std::isfinite(r.encode_ratio) &&
          std::isfinite(r.decode_ratio))) {
      continue;
    }
    ++s.meshes;
    size.push_back(r.size_ratio);
    enc.push_back(r.encode_ratio);
    dec.push_back(r.decode_ratio);
  }
  s.size_ratio = geomean(size);
  s.encode_ratio = geomean(enc);
  s.decode_ratio = geomean(dec);
  return s;
}

RatioSummary ratioSummary(const std::vector<MeshRow>& rows) {
  RatioSummary s;
  std::vector<double> ratios;
  for (const MeshRow& r : rows) {
    if (!std::isfinite(r.size_ratio)) continue;
    ratios.push_back(r.size_ratio);
    ++s.meshes;
    if (!(r.size_ratio <= s.max)) {  // also true while max is still NaN
      s.max = r.size_ratio;
      s.max_mesh = r.name;
    }
    if (r.size_ratio > kRatioThreshold) ++s.above;
  }
  s.geomean = geomean(ratios);
  return s;
}

}  // namespace wmbench

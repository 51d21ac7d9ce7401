#include "geometry_coder.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace wavemesh {
namespace {

inline int64_t floorDiv(int64_t a, int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

inline int bitLength(uint64_t v) {
  int n = 0;
  while (v) {
    ++n;
    v >>= 1;
  }
  return n;
}

// Apex of the face beyond half-edge h's twin across edge `e` of h's face, or -1.
inline int64_t apexAcross(const std::vector<uint32_t>& tri, const Topology& topo, int32_t e) {
  const int32_t t = topo.twin[e];
  return t < 0 ? -1 : static_cast<int64_t>(tri[prevHalfEdge(t)]);
}

}  // namespace

void predictPositions(const std::vector<uint32_t>& tri, const Topology& topo, const RefinedLevel& level,
                      const std::vector<int32_t>& pos, Predictor predictor, int bits,
                      std::vector<int32_t>* predictions) {
  const int64_t maxq = (int64_t{1} << bits) - 1;
  const std::vector<int32_t>& splitEdge = level.splitEdge;
  predictions->resize((splitEdge.size() + level.centreFace.size()) * 3);
  for (size_t k = 0; k < splitEdge.size(); ++k) {
    const int32_t h = splitEdge[k];
    const uint32_t a = tri[h], b = tri[nextHalfEdge(h)];
    int64_t p[3];
    bool done = false;
    if (predictor == kButterfly && topo.twin[h] >= 0) {
      // Butterfly: 1/2 of the edge ends, 1/8 of the two apices, -1/16 of the four wings.
      const int32_t t = topo.twin[h];
      const uint32_t c = tri[prevHalfEdge(h)], d = tri[prevHalfEdge(t)];
      const int64_t w[4] = {apexAcross(tri, topo, nextHalfEdge(h)), apexAcross(tri, topo, prevHalfEdge(h)),
                            apexAcross(tri, topo, nextHalfEdge(t)), apexAcross(tri, topo, prevHalfEdge(t))};
      if (w[0] >= 0 && w[1] >= 0 && w[2] >= 0 && w[3] >= 0) {
        for (int ax = 0; ax < 3; ++ax) {
          const int64_t s = 8 * (int64_t{pos[3 * a + ax]} + pos[3 * b + ax]) + 2 * (int64_t{pos[3 * c + ax]} + pos[3 * d + ax]) -
                            (int64_t{pos[3 * w[0] + ax]} + pos[3 * w[1] + ax] + pos[3 * w[2] + ax] + pos[3 * w[3] + ax]);
          p[ax] = floorDiv(s + 8, 16);
        }
        done = true;
      }
    }
    if (!done) {
      for (int ax = 0; ax < 3; ++ax) p[ax] = floorDiv(int64_t{pos[3 * a + ax]} + pos[3 * b + ax], 2);
    }
    for (int ax = 0; ax < 3; ++ax) (*predictions)[3 * k + ax] = static_cast<int32_t>(std::clamp<int64_t>(p[ax], 0, maxq));
  }
  for (size_t k = 0; k < level.centreFace.size(); ++k) {
    const uint32_t* f = &tri[3 * level.centreFace[k]];
    int32_t* out = &(*predictions)[3 * (splitEdge.size() + k)];
    for (int ax = 0; ax < 3; ++ax)
      out[ax] = static_cast<int32_t>(floorDiv(int64_t{pos[3 * f[0] + ax]} + pos[3 * f[1] + ax] + pos[3 * f[2] + ax] + 1, 3));
  }
}

std::vector<uint8_t> lengthBuckets(const std::vector<uint32_t>& tri, const RefinedLevel& level,
                                   const std::vector<int32_t>& pos) {
  std::vector<uint8_t> buckets;
  buckets.reserve(level.splitEdge.size() + level.centreFace.size());
  auto bucket = [&](uint32_t a, uint32_t b) {
    uint32_t len = 0;
    for (int ax = 0; ax < 3; ++ax) len = std::max<uint32_t>(len, static_cast<uint32_t>(std::abs(pos[3 * a + ax] - pos[3 * b + ax])));
    return static_cast<uint8_t>(std::min(bitLength(len), GeometryModels::kLengthBuckets - 1));
  };
  for (int32_t h : level.splitEdge) buckets.push_back(bucket(tri[h], tri[nextHalfEdge(h)]));
  for (uint32_t f : level.centreFace) buckets.push_back(bucket(tri[3 * f], tri[3 * f + 1]));
  return buckets;
}

void encodeLevelGeometry(RangeEncoder& rc, GeometryModels& models, const std::vector<uint32_t>& tri,
                         const Topology& topo, const RefinedLevel& level,
                         const std::vector<int32_t>& pos, const std::vector<int32_t>& actual, int bits) {
  // Choose the predictor with the smaller estimated cost (sum of residual bit lengths).
  std::vector<int32_t> pred[kPredictorCount];
  double cost[kPredictorCount];
  for (int p = 0; p < kPredictorCount; ++p) {
    predictPositions(tri, topo, level, pos, static_cast<Predictor>(p), bits, &pred[p]);
    cost[p] = 0;
    for (size_t i = 0; i < actual.size(); ++i) cost[p] += bitLength(static_cast<uint32_t>(std::abs(actual[i] - pred[p][i])));
  }
  const int best = cost[kButterfly] < cost[kMidpoint] ? kButterfly : kMidpoint;
  rc.encode(models.predictor[0], best);
  const std::vector<uint8_t> buckets = lengthBuckets(tri, level, pos);
  for (size_t k = 0; k < buckets.size(); ++k)
    for (int ax = 0; ax < 3; ++ax) models.residual[ax][buckets[k]].encode(rc, actual[3 * k + ax] - pred[best][3 * k + ax]);
}

bool decodeLevelGeometry(RangeDecoder& rc, GeometryModels& models, const std::vector<uint32_t>& tri,
                         const Topology& topo, const RefinedLevel& level,
                         std::vector<int32_t>* pos, int bits) {
  const Predictor predictor = rc.decode(models.predictor[0]) ? kButterfly : kMidpoint;
  std::vector<int32_t> pred;
  predictPositions(tri, topo, level, *pos, predictor, bits, &pred);
  const std::vector<uint8_t> buckets = lengthBuckets(tri, level, *pos);
  const int64_t maxq = (int64_t{1} << bits) - 1;
  for (size_t k = 0; k < buckets.size(); ++k) {
    for (int ax = 0; ax < 3; ++ax) {
      int32_t r;
      if (!models.residual[ax][buckets[k]].decode(rc, &r)) return false;
      const int64_t v = int64_t{pred[3 * k + ax]} + r;
      if (v < 0 || v > maxq) return false;
      pos->push_back(static_cast<int32_t>(v));
    }
  }
  return true;
}

}  // namespace wavemesh

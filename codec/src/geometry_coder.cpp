#include "geometry_coder.h"

#include <algorithm>
#include <cstdlib>

namespace wavemesh {
namespace {

constexpr size_t kSearchSample = 256;  // vertices the encoder's predictor choice looks at

inline int64_t floorDiv(int64_t a, int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

inline int bitLength(uint64_t v) {
  int n = 0;
  while (v) {
    ++n;
    v >>= 1;
  }
  return n;
}

// Apex of the face across edge e (a half-edge of some face), or -1 on a boundary.
inline int64_t apexAcross(const std::vector<uint32_t>& tri, const Topology& topo, int32_t e) {
  const int32_t t = topo.twin[e];
  return t < 0 ? -1 : static_cast<int64_t>(tri[prevHalfEdge(t)]);
}

// Coarse-mesh prediction of every new vertex (edge vertices: midpoint or butterfly; centres:
// centroid), 3 per vertex in new-vertex order.
void coarsePredictions(const LevelGeometry& g, const std::vector<int32_t>& pos, bool butterfly,
                       std::vector<int32_t>* out) {
  const std::vector<uint32_t>& tri = g.coarse;
  const std::vector<int32_t>& splitEdge = g.level.splitEdge;
  out->resize((splitEdge.size() + g.level.centreFace.size()) * 3);
  for (size_t k = 0; k < splitEdge.size(); ++k) {
    const int32_t h = splitEdge[k];
    const uint32_t a = tri[h], b = tri[nextHalfEdge(h)];
    int32_t* p = &(*out)[3 * k];
    const int32_t t = g.coarseTopo.twin[h];
    if (butterfly && t >= 0) {
      const uint32_t c = tri[prevHalfEdge(h)], d = tri[prevHalfEdge(t)];
      const int64_t w[4] = {apexAcross(tri, g.coarseTopo, nextHalfEdge(h)), apexAcross(tri, g.coarseTopo, prevHalfEdge(h)),
                            apexAcross(tri, g.coarseTopo, nextHalfEdge(t)), apexAcross(tri, g.coarseTopo, prevHalfEdge(t))};
      if (w[0] >= 0 && w[1] >= 0 && w[2] >= 0 && w[3] >= 0) {
        // 1/2 of the edge's ends, 1/8 of its two apices, -1/16 of the four wings.
        for (int ax = 0; ax < 3; ++ax) {
          const int64_t s = 8 * (int64_t{pos[3 * a + ax]} + pos[3 * b + ax]) + 2 * (int64_t{pos[3 * c + ax]} + pos[3 * d + ax]) -
                            (int64_t{pos[3 * w[0] + ax]} + pos[3 * w[1] + ax] + pos[3 * w[2] + ax] + pos[3 * w[3] + ax]);
          p[ax] = static_cast<int32_t>(floorDiv(s + 8, 16));
        }
        continue;
      }
    }
    for (int ax = 0; ax < 3; ++ax) p[ax] = static_cast<int32_t>(floorDiv(int64_t{pos[3 * a + ax]} + pos[3 * b + ax], 2));
  }
  for (size_t k = 0; k < g.level.centreFace.size(); ++k) {
    const uint32_t* f = &tri[3 * g.level.centreFace[k]];
    int32_t* p = &(*out)[3 * (splitEdge.size() + k)];
    for (int ax = 0; ax < 3; ++ax)
      p[ax] = static_cast<int32_t>(floorDiv(int64_t{pos[3 * f[0] + ax]} + pos[3 * f[1] + ax] + pos[3 * f[2] + ax] + 1, 3));
  }
}

// Calls visit(h) for each fine half-edge h leaving vertex m, in rotation order from its
// vertexEdge, at most valence(m) of them (the adjacency of a corrupt stream may not close).
template <class Visit>
void aroundVertex(const Topology& ft, uint32_t m, Visit visit) {
  const int32_t first = ft.vertexEdge[m];
  if (first < 0) return;
  int32_t h = first;
  uint32_t steps = 0;
  do {
    visit(h);
    h = ft.rotate(h);
  } while (h >= 0 && h != first && ++steps < ft.valence[m]);
}

// Rounded mean of `count` summed vectors into out; false if count is 0.
bool mean(const int64_t* sum, int64_t count, int64_t* out) {
  if (count == 0) return false;
  for (int ax = 0; ax < 3; ++ax) out[ax] = floorDiv(2 * sum[ax] + count, 2 * count);
  return true;
}

// Mean of the known fine neighbours of new vertex m (coarse vertices and new vertices
// before m). False if there is none.
bool neighbourCentroid(const LevelGeometry& g, const std::vector<int32_t>& pos, uint32_t m, int64_t* out) {
  const std::vector<uint32_t>& tri = g.level.triangles;
  int64_t sum[3] = {0, 0, 0};
  int64_t count = 0;
  auto add = [&](uint32_t v) {
    if (v >= m) return;
    for (int ax = 0; ax < 3; ++ax) sum[ax] += pos[3 * v + ax];
    ++count;
  };
  aroundVertex(g.fineTopo, m, [&](int32_t h) {
    add(tri[nextHalfEdge(h)]);
    if (g.fineTopo.rotate(h) < 0) add(tri[prevHalfEdge(h)]);  // the far end of a boundary fan
  });
  return mean(sum, count, out);
}

// Mean of the fine parallelograms around new vertex m over known vertices (< m). False if
// there is none.
bool parallelogram(const LevelGeometry& g, const std::vector<int32_t>& pos, uint32_t m, int64_t* out) {
  const std::vector<uint32_t>& tri = g.level.triangles;
  int64_t sum[3] = {0, 0, 0};
  int64_t count = 0;
  aroundVertex(g.fineTopo, m, [&](int32_t h) {
    const uint32_t p = tri[nextHalfEdge(h)], q = tri[prevHalfEdge(h)];
    const int32_t t = g.fineTopo.twin[nextHalfEdge(h)];  // across p -> q
    if (t < 0 || p >= m || q >= m) return;
    const uint32_t r = tri[prevHalfEdge(t)];
    if (r >= m) return;
    for (int ax = 0; ax < 3; ++ax) sum[ax] += int64_t{pos[3 * p + ax]} + pos[3 * q + ax] - pos[3 * r + ax];
    ++count;
  });
  return mean(sum, count, out);
}

// Twice the summed area vectors of the coarse faces beside half-edge h.
void edgeNormal(const LevelGeometry& g, const std::vector<int32_t>& pos, int32_t h, int64_t* n) {
  const std::vector<uint32_t>& tri = g.coarse;
  auto at = [&](uint32_t v, int ax) { return int64_t{pos[3 * v + ax]}; };
  auto add = [&](uint32_t a, uint32_t b, uint32_t c) {
    const int64_t u[3] = {at(b, 0) - at(a, 0), at(b, 1) - at(a, 1), at(b, 2) - at(a, 2)};
    const int64_t w[3] = {at(c, 0) - at(a, 0), at(c, 1) - at(a, 1), at(c, 2) - at(a, 2)};
    n[0] += u[1] * w[2] - u[2] * w[1];
    n[1] += u[2] * w[0] - u[0] * w[2];
    n[2] += u[0] * w[1] - u[1] * w[0];
  };
  n[0] = n[1] = n[2] = 0;
  const uint32_t a = tri[h], b = tri[nextHalfEdge(h)];
  add(a, b, tri[prevHalfEdge(h)]);
  const int32_t t = g.coarseTopo.twin[h];
  if (t >= 0) add(b, a, tri[prevHalfEdge(t)]);
}

// Prediction of new vertex k (id firstNew + k) under `predictor` and `correction`, clamped
// to the grid. `coarse` holds the coarse predictions of the predictor's family, `residuals`
// the residuals against them of the vertices before k.
void predict(const LevelGeometry& g, const std::vector<int32_t>& pos, uint32_t firstNew, size_t k, int predictor,
             int correction, const std::vector<int32_t>& coarse, const std::vector<int32_t>& residuals, int32_t* out) {
  int64_t p[3] = {coarse[3 * k], coarse[3 * k + 1], coarse[3 * k + 2]};
  const bool edgeVertex = k < g.level.splitEdge.size();
  if (edgeVertex && predictor == kParallelogram) {
    int64_t q[3];
    if (parallelogram(g, pos, firstNew + static_cast<uint32_t>(k), q))
      for (int ax = 0; ax < 3; ++ax) p[ax] = q[ax];
  }
  if (edgeVertex && predictor == kBlend) {
    // Along the surface the centroid of the known fine neighbours, across it the butterfly:
    // p + (c - p) - n (n . (c - p)) / (n . n), n the coarse normal scaled below 2^15.
    int64_t c[3];
    if (neighbourCentroid(g, pos, firstNew + static_cast<uint32_t>(k), c)) {
      int64_t n[3];
      edgeNormal(g, pos, g.level.splitEdge[k], n);
      int64_t big = std::max({std::llabs(n[0]), std::llabs(n[1]), std::llabs(n[2])});
      int shift = 0;
      while ((big >> shift) >= (int64_t{1} << 15)) ++shift;
      for (int ax = 0; ax < 3; ++ax) n[ax] = n[ax] >= 0 ? n[ax] >> shift : -((-n[ax]) >> shift);
      const int64_t nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
      const int64_t d[3] = {c[0] - p[0], c[1] - p[1], c[2] - p[2]};
      const int64_t nd = n[0] * d[0] + n[1] * d[1] + n[2] * d[2];
      for (int ax = 0; ax < 3; ++ax) p[ax] += d[ax] - (nn > 0 ? floorDiv(2 * n[ax] * nd + nn, 2 * nn) : 0);
    }
  }
  if (correction != 0 && edgeVertex) {
    // Residuals of the new vertices on the other edges of the two coarse faces, decoded before.
    const int32_t h = g.level.splitEdge[k], t = g.coarseTopo.twin[h];
    const int32_t edges[4] = {nextHalfEdge(h), prevHalfEdge(h), t >= 0 ? nextHalfEdge(t) : -1, t >= 0 ? prevHalfEdge(t) : -1};
    int64_t sum[3] = {0, 0, 0};
    int64_t count = 0;
    for (int32_t e : edges) {
      if (e < 0) continue;
      const int32_t v = g.level.edgeVertex[e];
      if (v < 0 || static_cast<uint32_t>(v) - firstNew >= k) continue;
      for (int ax = 0; ax < 3; ++ax) sum[ax] += residuals[3 * (v - firstNew) + ax];
      ++count;
    }
    if (count > 0)
      for (int ax = 0; ax < 3; ++ax) p[ax] += floorDiv(sum[ax], count << correction);
  }
  const int64_t maxq = (int64_t{1} << g.bits) - 1;
  for (int ax = 0; ax < 3; ++ax) out[ax] = static_cast<int32_t>(std::clamp<int64_t>(p[ax], 0, maxq));
}

std::vector<ResidualContext> residualContexts(const LevelGeometry& g, const std::vector<int32_t>& pos) {
  const std::vector<uint32_t>& tri = g.coarse;
  std::vector<ResidualContext> out;
  out.reserve(g.level.splitEdge.size() + g.level.centreFace.size());
  auto at = [&](uint32_t v, int ax) { return int64_t{pos[3 * v + ax]}; };
  // Twice the area vector of face (a, b, c), accumulated into n.
  auto addNormal = [&](uint32_t a, uint32_t b, uint32_t c, int64_t* n) {
    const int64_t u[3] = {at(b, 0) - at(a, 0), at(b, 1) - at(a, 1), at(b, 2) - at(a, 2)};
    const int64_t w[3] = {at(c, 0) - at(a, 0), at(c, 1) - at(a, 1), at(c, 2) - at(a, 2)};
    n[0] += u[1] * w[2] - u[2] * w[1];
    n[1] += u[2] * w[0] - u[0] * w[2];
    n[2] += u[0] * w[1] - u[1] * w[0];
  };
  auto make = [&](uint32_t a, uint32_t b, const int64_t* n) {
    ResidualContext rc;
    uint32_t len = 0;
    for (int ax = 0; ax < 3; ++ax) len = std::max<uint32_t>(len, static_cast<uint32_t>(std::llabs(at(a, ax) - at(b, ax))));
    rc.bucket = static_cast<uint8_t>(std::min(bitLength(len), GeometryModels::kLengthBuckets - 1));
    int axis = 0;
    for (int ax = 1; ax < 3; ++ax)
      if (std::llabs(n[ax]) > std::llabs(n[axis])) axis = ax;
    rc.order[0] = static_cast<uint8_t>(axis);
    rc.flip = n[axis] < 0;
    rc.order[1] = static_cast<uint8_t>((axis + 1) % 3);
    rc.order[2] = static_cast<uint8_t>((axis + 2) % 3);
    return rc;
  };
  for (int32_t h : g.level.splitEdge) {
    const uint32_t a = tri[h], b = tri[nextHalfEdge(h)];
    int64_t n[3] = {0, 0, 0};
    addNormal(a, b, tri[prevHalfEdge(h)], n);
    const int32_t t = g.coarseTopo.twin[h];
    if (t >= 0) addNormal(b, a, tri[prevHalfEdge(t)], n);
    out.push_back(make(a, b, n));
  }
  for (uint32_t f : g.level.centreFace) {
    int64_t n[3] = {0, 0, 0};
    addNormal(tri[3 * f], tri[3 * f + 1], tri[3 * f + 2], n);
    out.push_back(make(tri[3 * f], tri[3 * f + 1], n));
  }
  return out;
}

}  // namespace

void encodeLevelGeometry(RangeEncoder& rc, GeometryModels& models, const LevelGeometry& g,
                         const std::vector<int32_t>& pos, bool midpointOnly) {
  const size_t count = g.level.splitEdge.size() + g.level.centreFace.size();
  const uint32_t firstNew = static_cast<uint32_t>(pos.size() / 3 - count);
  // Choose predictor and correction with the smallest estimated cost (sum of the residuals'
  // bit lengths). All positions are known here, so every candidate is evaluated directly.
  std::vector<int32_t> coarse[2], residuals[2];
  for (int b = 0; b < 2; ++b) {
    coarsePredictions(g, pos, b == 1, &coarse[b]);
    residuals[b].resize(3 * count);
    for (size_t i = 0; i < 3 * count; ++i) residuals[b][i] = pos[3 * firstNew + i] - coarse[b][i];
  }
  // Every combination, each evaluation stopping once it exceeds the best so far. Large
  // levels are judged on a regular sample of about kSearchSample vertices.
  const size_t stride = std::max<size_t>(1, count / kSearchSample);
  auto cost = [&](int p, int corr, uint64_t bound) {
    const int family = p == kMidpoint ? 0 : 1;
    uint64_t sum = 0;
    for (size_t k = 0; k < count && sum < bound; k += stride) {
      int32_t q[3];
      predict(g, pos, firstNew, k, p, corr, coarse[family], residuals[family], q);
      for (int ax = 0; ax < 3; ++ax) sum += bitLength(static_cast<uint32_t>(std::abs(pos[3 * (firstNew + k) + ax] - q[ax])));
    }
    return sum;
  };
  int bestPredictor = kMidpoint, bestCorrection = 0;
  uint64_t bestCost = UINT64_MAX;
  for (int p = 0; p < (midpointOnly ? 1 : kPredictorCount); ++p)
    for (int corr = 0; corr < (midpointOnly ? 1 : kCorrectionCount); ++corr) {
      const uint64_t c = cost(p, corr, bestCost);
      if (c < bestCost) bestCost = c, bestPredictor = p, bestCorrection = corr;
    }
  rc.encode(models.predictor[0], bestPredictor >> 1);
  rc.encode(models.predictor[1 + (bestPredictor >> 1)], bestPredictor & 1);
  rc.encode(models.correction[0], bestCorrection != 0);
  if (bestCorrection != 0) rc.encode(models.correction[1], bestCorrection == 2);

  const int family = bestPredictor == kMidpoint ? 0 : 1;
  const std::vector<ResidualContext> contexts = residualContexts(g, pos);
  for (size_t k = 0; k < count; ++k) {
    int32_t q[3];
    predict(g, pos, firstNew, k, bestPredictor, bestCorrection, coarse[family], residuals[family], q);
    for (int role = 0; role < 3; ++role) {
      const int ax = contexts[k].order[role];
      const int32_t r = pos[3 * (firstNew + k) + ax] - q[ax];
      models.residual[role][contexts[k].bucket].encode(rc, role == 0 && contexts[k].flip ? -r : r);
    }
  }
}

bool decodeLevelGeometry(RangeDecoder& rc, GeometryModels& models, const LevelGeometry& g,
                         std::vector<int32_t>* pos) {
  int predictor = rc.decode(models.predictor[0]) << 1;
  predictor |= rc.decode(models.predictor[1 + (predictor >> 1)]);
  int correction = rc.decode(models.correction[0]);
  if (correction) correction = 1 + rc.decode(models.correction[1]);

  const size_t count = g.level.splitEdge.size() + g.level.centreFace.size();
  const uint32_t firstNew = static_cast<uint32_t>(pos->size() / 3);
  std::vector<int32_t> coarse, residuals(3 * count);
  coarsePredictions(g, *pos, predictor != kMidpoint, &coarse);
  const std::vector<ResidualContext> contexts = residualContexts(g, *pos);
  const int64_t maxq = (int64_t{1} << g.bits) - 1;
  pos->resize(pos->size() + 3 * count);
  for (size_t k = 0; k < count; ++k) {
    int32_t q[3];
    predict(g, *pos, firstNew, k, predictor, correction, coarse, residuals, q);
    int32_t* v = &(*pos)[3 * (firstNew + k)];
    for (int role = 0; role < 3; ++role) {
      const int ax = contexts[k].order[role];
      int32_t r;
      if (!models.residual[role][contexts[k].bucket].decode(rc, &r)) return false;
      if (role == 0 && contexts[k].flip) r = -r;
      const int64_t x = int64_t{q[ax]} + r;
      if (x < 0 || x > maxq) return false;
      v[ax] = static_cast<int32_t>(x);
    }
    for (int ax = 0; ax < 3; ++ax) residuals[3 * k + ax] = v[ax] - coarse[3 * k + ax];
  }
  return true;
}

}  // namespace wavemesh

#include "geometry_coder.h"

#include <algorithm>
#include <cstdlib>
#include <memory>

#include "bit_length.h"

namespace wavemesh {
namespace {

constexpr size_t kSearchSample = 1024;  // vertices the encoder's predictor choice looks at
// What the encoder charges for the decoding time of a fine rule or a neighbour correction.
// Parallelogram and correction: 40/1024 of the choice's estimated cost each (either must
// save about 4 % to be chosen; measured on the corpus at 12 bits: +0.6 % size, and horse
// decoded 14 % faster; without the charge they saved 0.05 % and 0.5 %). Blend: 1/2 bit per
// vertex, since its decoding time goes with the vertices, not with the bits (against
// 40/1024: 0.2 % smaller on the corpus, horse decodes 1.5 % slower; against 80/1024: 1 %
// smaller, horse decodes 4.5 % slower, 1.44 to 1.46 times Draco cl10). Since version 6 the
// parallelogram's charge is 60/1024: a fine rule also costs the faces' contexts from the
// positions (refinement.h), and at 60 the corpus is 0.02 % smaller than at 40 (face 0.6 %),
// horse decodes 0.6 % faster; a blend charge of 3/4 bit instead was 0.5 % larger.
constexpr uint64_t kDecodeWorkCharge = 60;
constexpr uint64_t kBlendChargePerVertex = 128;  // in 1/256 bit, BitCost's unit
// Quarter units: 1/4 bit per vertex on a level of more than kUnchargedLevel new vertices.
// They decode 4 to 5 % slower than whole units (horse, bunny-34834, on every level), enough
// to take horse past 1.5 times Draco's decoding time; charged, they go where they save most
// (fandisk, face at 10 bits) and horse keeps whole units (spec/compression-choices.md,
// version 5 and "The encoder's levels"). A small level's decoding time is too little to
// matter, and there quarter units are taken whenever they are smaller: the intermediate
// levels are what a viewer sees first. (Until the levels of effort 1 the charge was 1/8
// bit on every level; those levels put horse's finest level in quarter units.)
constexpr uint64_t kFractionChargePerVertex = 64;
constexpr size_t kUnchargedLevel = 2048;

// a / b rounded down, for b > 0. Without a branch on the sign of a: the signs of the values
// divided here are as unpredictable as the data, and a mispredicted branch cost more than
// the division.
inline int64_t floorDiv(int64_t a, int64_t b) {
  const int64_t q = a / b, r = a % b;
  return q - (r < 0);
}

// a / 2^s rounded down: an arithmetic shift (C++20 defines >> so on negative values; every
// compiler this builds with does it already).
static_assert((-3 >> 1) == -2, "arithmetic right shift");
inline int64_t floorShift(int64_t a, int s) { return a >> s; }

// Apex of the face across edge e (a half-edge of some face), or -1 on a boundary.
inline int64_t apexAcross(const std::vector<uint32_t>& tri, const Topology& topo, int32_t e) {
  const int32_t t = topo.twin[e];
  return t < 0 ? -1 : static_cast<int64_t>(tri[prevHalfEdge(t)]);
}

// A value 0, 1 or 2 as two decisions: nonzero, then which.
void encodeTernary(RangeEncoder& rc, BitModel* m, int v) {
  rc.encode(m[0], v != 0);
  if (v != 0) rc.encode(m[1], v == 2);
}
int decodeTernary(RangeDecoder& rc, BitModel* m) {
  return rc.decode(m[0]) ? 1 + rc.decode(m[1]) : 0;
}

// v / 2^s rounded towards zero (a shift of the magnitude), without a branch.
inline int64_t shiftTowardsZero(int64_t v, int s) {
  const uint64_t magnitude = v < 0 ? 0 - static_cast<uint64_t>(v) : static_cast<uint64_t>(v);
  const int64_t r = static_cast<int64_t>(magnitude >> s);
  return v < 0 ? -r : r;
}

// Components of n shifted right (rounding towards zero) until the largest is below
// 2^bits, so that the products made with them stay inside 64 bits.
inline void scaleBelow(int64_t* n, int bits) {
  const uint64_t big = std::max({std::llabs(n[0]), std::llabs(n[1]), std::llabs(n[2])});
  const int shift = std::max(0, bitLength(big) - bits);
  for (int ax = 0; ax < 3; ++ax) n[ax] = shiftTowardsZero(n[ax], shift);
}

// Twice the area vector of face (a, b, c): (b - a) x (c - a).
void faceAreaVector(const std::vector<int32_t>& pos, uint32_t a, uint32_t b, uint32_t c, int64_t* n) {
  int64_t u[3], w[3];
  for (int ax = 0; ax < 3; ++ax) {
    u[ax] = int64_t{pos[3 * b + ax]} - pos[3 * a + ax];
    w[ax] = int64_t{pos[3 * c + ax]} - pos[3 * a + ax];
  }
  n[0] = u[1] * w[2] - u[2] * w[1];
  n[1] = u[2] * w[0] - u[0] * w[2];
  n[2] = u[0] * w[1] - u[1] * w[0];
}

// Twice the area vector of coarse face f (its corners 3f .. 3f + 2). It does not depend on
// which corner the face is read from (the cross product of two edges from any corner is the
// same integer vector); computed where it is needed rather than kept for every face, which
// cost the decoder more in fresh memory than the products cost again.
void coarseFaceArea(const LevelGeometry& g, const std::vector<int32_t>& pos, size_t f, int64_t* n) {
  const uint32_t* t = &g.coarse[3 * f];
  faceAreaVector(pos, t[0], t[1], t[2], n);
}

// Normal of every coarse vertex for the Hermite stencil: the sum of the area vectors of its
// faces (each shifted right by 2 * bits - 34 when bits > 17, so that sums over any valence
// stay in 64 bits), scaled below 2^15.
std::vector<int64_t> vertexNormals(const LevelGeometry& g, const std::vector<int32_t>& pos, size_t vertexCount) {
  const std::vector<uint32_t>& tri = g.coarse;
  const int shift = std::max(0, 2 * g.bits - 34);
  std::vector<int64_t> n(3 * vertexCount, 0);
  for (size_t f = 0; f + 2 < tri.size(); f += 3) {
    int64_t fn[3];
    coarseFaceArea(g, pos, f / 3, fn);
    if (shift > 0)  // only above 17 bits
      for (int ax = 0; ax < 3; ++ax) fn[ax] = shiftTowardsZero(fn[ax], shift);
    for (size_t i = f; i < f + 3; ++i)
      for (int ax = 0; ax < 3; ++ax) n[3 * tri[i] + ax] += fn[ax];
  }
  for (size_t v = 0; v < n.size(); v += 3) scaleBelow(&n[v], 15);
  return n;
}

// Coarse-mesh prediction of every new vertex, 3 per vertex in new-vertex order, each with
// the stencil of its edge class (classStencil[edgeClass]). Edge vertices: the midpoint, the
// butterfly or the Hermite midpoint of their edge; centres: the centroid of their face.
template <int f>
void coarsePredictions(const LevelGeometry& g, const std::vector<int32_t>& pos, const std::vector<ResidualContext>& contexts,
                       const int* classStencil, std::vector<int32_t>* out) {
  const std::vector<uint32_t>& tri = g.coarse;
  const std::vector<int32_t>& splitEdge = g.level.splitEdge;
  out->resize((splitEdge.size() + g.level.centreFace.size()) * 3);
  std::vector<int64_t> normals;
  for (int cl = 0; cl < GeometryModels::kEdgeClasses; ++cl)
    if (classStencil[cl] == kHermite && normals.empty()) normals = vertexNormals(g, pos, pos.size() / 3);
  for (size_t k = 0; k < splitEdge.size(); ++k) {
    const int stencil = classStencil[contexts[k].edgeClass];
    const int32_t h = splitEdge[k];
    const uint32_t a = tri[h], b = tri[nextHalfEdge(h)];
    int32_t* p = &(*out)[3 * k];
    const int32_t t = g.coarseTopo.twin[h];
    if (stencil == kButterfly && t >= 0) {
      const uint32_t c = tri[prevHalfEdge(h)], d = tri[prevHalfEdge(t)];
      const int64_t w[4] = {apexAcross(tri, g.coarseTopo, nextHalfEdge(h)), apexAcross(tri, g.coarseTopo, prevHalfEdge(h)),
                            apexAcross(tri, g.coarseTopo, nextHalfEdge(t)), apexAcross(tri, g.coarseTopo, prevHalfEdge(t))};
      if (w[0] >= 0 && w[1] >= 0 && w[2] >= 0 && w[3] >= 0) {
        // 1/2 of the edge's ends, 1/8 of its two apices, -1/16 of the four wings.
        for (int ax = 0; ax < 3; ++ax) {
          const int64_t s = 8 * (int64_t{pos[3 * a + ax]} + pos[3 * b + ax]) + 2 * (int64_t{pos[3 * c + ax]} + pos[3 * d + ax]) -
                            (int64_t{pos[3 * w[0] + ax]} + pos[3 * w[1] + ax] + pos[3 * w[2] + ax] + pos[3 * w[3] + ax]);
          p[ax] = static_cast<int32_t>(floorShift(s + (8 >> f), 4 - f));
        }
        continue;
      }
    }
    if (stencil == kHermite) {
      // The middle of the cubic from a to b whose end tangents are b - a projected onto the
      // tangent planes of a and b: (a + b) / 2 + ((d.nb) nb / |nb|^2 - (d.na) na / |na|^2) / 8,
      // d = b - a. Per end, s = (d.n) / |n|^2 is rounded in 2^-20 (one division), each
      // projection s n / 8 in 1/16, the sum in units.
      const int64_t d[3] = {int64_t{pos[3 * b]} - pos[3 * a], int64_t{pos[3 * b + 1]} - pos[3 * a + 1],
                            int64_t{pos[3 * b + 2]} - pos[3 * a + 2]};
      int64_t e[3] = {0, 0, 0};
      for (int end = 0; end < 2; ++end) {
        const int64_t* n = &normals[3 * (end ? b : a)];
        const int64_t nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
        if (nn == 0) continue;
        const int64_t dn = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];  // |dn| < 2^41
        const int64_t s = floorDiv(dn * (int64_t{2} << 20) + nn, 2 * nn);  // |s| < 2^45
        for (int ax = 0; ax < 3; ++ax) {
          const int64_t term = floorShift(s * n[ax] + (int64_t{1} << 15), 16);
          e[ax] += end ? term : -term;
        }
      }
      for (int ax = 0; ax < 3; ++ax)
        p[ax] = static_cast<int32_t>(floorShift(64 * (int64_t{pos[3 * a + ax]} + pos[3 * b + ax]) + e[ax] + (64 >> f), 7 - f));
      continue;
    }
    for (int ax = 0; ax < 3; ++ax) p[ax] = static_cast<int32_t>(floorShift((int64_t{pos[3 * a + ax]} + pos[3 * b + ax]) << f, 1));
  }
  for (size_t k = 0; k < g.level.centreFace.size(); ++k) {
    const uint32_t* v = &tri[3 * g.level.centreFace[k]];
    int32_t* p = &(*out)[3 * (splitEdge.size() + k)];
    for (int ax = 0; ax < 3; ++ax)
      p[ax] = static_cast<int32_t>(floorDiv(((int64_t{pos[3 * v[0] + ax]} + pos[3 * v[1] + ax] + pos[3 * v[2] + ax]) << f) + 1, 3));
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

// Sum and count of the fine neighbours of edge vertex m (id firstNew + k), those not known
// yet (new vertices from m on) standing in with their coarse prediction.
template <int f>
uint32_t neighbourSum(const FineRings& rings, const std::vector<int32_t>& pos, const std::vector<int32_t>& coarse,
                      uint32_t firstNew, size_t k, int64_t* sum) {
  const uint32_t m = firstNew + static_cast<uint32_t>(k);
  const uint32_t count = rings.count(k);
  const uint32_t* ring = rings.neighbours(k);
  for (uint32_t i = 0; i < count; ++i) {
    const uint32_t v = ring[i];
    if (v < m)
      for (int ax = 0; ax < 3; ++ax) sum[ax] += int64_t{pos[3 * size_t{v} + ax]} << f;
    else
      for (int ax = 0; ax < 3; ++ax) sum[ax] += coarse[3 * size_t{v - firstNew} + ax];
  }
  return count;
}

// Mean of the fine parallelograms around new vertex m over known vertices (< m). False if
// there is none.
template <int f>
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
    for (int ax = 0; ax < 3; ++ax) sum[ax] += (int64_t{pos[3 * p + ax]} + pos[3 * q + ax] - pos[3 * r + ax]) * (int64_t{1} << f);  // may be negative: no shift
    ++count;
  });
  return mean(sum, count, out);
}

// Prediction of new vertex k (id firstNew + k) under fine `rule` and `correction`, clamped
// to the grid. `coarse` holds the coarse (stencil) predictions, so a vertex decoded before
// k has the residual pos - coarse; `context` is k's residual context (its coarse normal).
template <int f>
void predict(const LevelGeometry& g, const std::vector<int32_t>& pos, uint32_t firstNew, size_t k, int rule,
             int correction, const std::vector<int32_t>& coarse,
             const FineRings& rings, const ResidualContext& context, int32_t* out) {
  int64_t p[3] = {coarse[3 * k], coarse[3 * k + 1], coarse[3 * k + 2]};
  const bool edgeVertex = k < g.level.splitEdge.size();
  if (edgeVertex && rule == kParallelogram) {
    int64_t q[3];
    if (parallelogram<f>(g, pos, firstNew + static_cast<uint32_t>(k), q))
      for (int ax = 0; ax < 3; ++ax) p[ax] = q[ax];
  }
  if (edgeVertex && rule == kBlend) {
    // Along the surface the centroid c of the fine neighbours, across it the stencil:
    // p + d - n (n . d) / (n . n), d = c - p, n the coarse normal of the split edge (the area
    // vectors of its faces, scaled below 2^15: ResidualContext::normal); (n . d) / (n . n)
    // rounded in 2^-16 (one division). The neighbours decoded before the vertex count at
    // their position, the others at their coarse prediction (neighbourSum).
    int64_t sum[3] = {0, 0, 0};
    const uint32_t count = neighbourSum<f>(rings, pos, coarse, firstNew, k, sum);
    if (count > 0) {
      // d = c - p = (sum - count p) / count, the division by count as a multiplication by
      // 2^20 / count rounded (one 32-bit division instead of three 64-bit ones).
      const int64_t reciprocal = ((uint32_t{1} << 20) + count / 2) / count;
      int64_t d[3];
      for (int ax = 0; ax < 3; ++ax) d[ax] = floorShift((sum[ax] - count * p[ax]) * reciprocal + (int64_t{1} << 19), 20);
      const int16_t* n = context.normal;
      const int64_t nn = int64_t{n[0]} * n[0] + int64_t{n[1]} * n[1] + int64_t{n[2]} * n[2];
      const int64_t nd = n[0] * d[0] + n[1] * d[1] + n[2] * d[2];  // |nd| < 2^42
      const int64_t s = nn > 0 ? floorDiv(nd * (int64_t{2} << 16) + nn, 2 * nn) : 0;
      for (int ax = 0; ax < 3; ++ax) p[ax] += d[ax] - floorShift(n[ax] * s + (int64_t{1} << 15), 16);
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
      const int32_t* decoded = &pos[3 * static_cast<size_t>(v)];
      const int32_t* predicted = &coarse[3 * static_cast<size_t>(v - firstNew)];
      for (int ax = 0; ax < 3; ++ax) sum[ax] += (int64_t{decoded[ax]} << f) - predicted[ax];  // its residual
      ++count;
    }
    if (count > 0)
      for (int ax = 0; ax < 3; ++ax) p[ax] += floorDiv(sum[ax], count << correction);
  }
  const int64_t maxq = ((int64_t{1} << g.bits) - 1) << f;
  for (int ax = 0; ax < 3; ++ax) out[ax] = static_cast<int32_t>(std::clamp<int64_t>(p[ax], 0, maxq));
}

// Prediction of the normal-most residual from the two along-surface ones (0, 1/2, 3/4 or 1
// times, by link, the value that puts the residual vector in the plane normal to c.normal).
int64_t linkedPrediction(const ResidualContext& c, int link, int64_t rb, int64_t rc) {
  const int64_t na = c.normal[c.order[0]];
  if (link == 0 || na == 0) return 0;
  static const int kScale[4] = {0, 2, 3, 4};
  int64_t num = -kScale[link] * (int64_t{c.normal[c.order[1]]} * rb + int64_t{c.normal[c.order[2]]} * rc);
  int64_t den = 4 * na;
  if (den < 0) num = -num, den = -den;
  return floorDiv(2 * num + den, 2 * den);
}

// Activity class of a coded value from the values of the same vertex coded before it: none
// for the first along-surface one, the first's bit length for the second, the larger of the
// two for the normal-most one, in grid units (values in 2^-f units); capped.
int activity(int role, int64_t c1, int64_t c2, int f) {
  const uint64_t m = (role == 1 ? 0 : role == 2 ? std::llabs(c1) : std::max(std::llabs(c1), std::llabs(c2))) >> f;
  return std::min(bitLength(m), GeometryModels::kActivityClasses - 1);
}

// The three coded values of residual r (by axis) under context c and link: the two
// along-surface residuals, then the normal-most one minus its linked prediction, signed.
void codedResidual(const ResidualContext& c, int link, const int32_t* r, int64_t* out) {
  out[1] = r[c.order[1]];
  out[2] = r[c.order[2]];
  const int64_t d = r[c.order[0]] - linkedPrediction(c, link, out[1], out[2]);
  out[0] = c.flip ? -d : d;
}

void writeChoice(RangeEncoder& rc, GeometryModels& m, int cl, const LevelChoice& ch) {
  encodeTernary(rc, m.stencil[cl], ch.stencil);
  encodeTernary(rc, m.rule[cl], ch.rule);
  encodeTernary(rc, m.correction[cl], ch.correction);
  rc.encode(m.link[cl][0], ch.link >> 1);
  rc.encode(m.link[cl][1], ch.link & 1);
}

LevelChoice readChoice(RangeDecoder& rc, GeometryModels& m, int cl) {
  LevelChoice ch;
  ch.stencil = decodeTernary(rc, m.stencil[cl]);
  ch.rule = decodeTernary(rc, m.rule[cl]);
  ch.correction = decodeTernary(rc, m.correction[cl]);
  ch.link = rc.decode(m.link[cl][0]) << 1;
  ch.link |= rc.decode(m.link[cl][1]);
  return ch;
}

// A coded value x in 2^-f units (f = 0 or 2), whose residue x mod 2^f the decoder knows
// from the prediction. For f = 0 or residue 0: x / 2^f through the SIntModel. Else x, with
// residue 3 negated to residue 1 (mirror), is 4 j + residue for an integer j: the sign of
// j (residueSign[0] for residue 2, [1] for residue 1), then j or -j - 1 through the
// SIntModel's magnitude. In class 1 the nearest candidates are +1/4 and -3/4 of a unit; no
// zero flag, since x cannot be 0.
static_assert(kFractionBits == 2, "the residue coding below is written for quarter units");
// The sign model of a value of residue 1 or 2 (residue 3 is coded as 1).
inline int residueSignModel(int residue) { return residue == 2 ? 0 : 1; }

template <class Coder>
void codeValue(Coder& coder, SIntModel& m, BitModel* residueSign, int64_t x, int f) {
  int residue = static_cast<int>(x & ((1 << f) - 1));
  if (residue == 0) {
    m.binarise(coder, static_cast<int32_t>(x >> f));
    return;
  }
  if (residue == 3) x = -x, residue = 1;
  const int64_t j = (x - residue) >> 2;
  coder.encode(residueSign[residueSignModel(residue)], j < 0);
  m.magnitude.binarise(coder, static_cast<uint32_t>(j < 0 ? -j - 1 : j));
}

// The decoder's codeValue for quarter units (whole units decode the SIntModel directly),
// `residue` being x mod 4. False on a corrupt value.
inline bool decodeQuarterValue(RangeDecoder& rc, SIntModel& m, BitModel* residueSign, int residue, int32_t* x) {
  if (residue == 0) {
    if (!m.decode(rc, x) || *x > (1 << 28) || *x < -(1 << 28)) return false;
    *x *= 4;
    return true;
  }
  const bool mirror = residue == 3;
  const int r = mirror ? 1 : residue;
  const int negative = rc.decodeUnpredictable(residueSign[residueSignModel(r)]);
  uint32_t u;
  if (!m.magnitude.decode(rc, &u) || u > (1u << 28)) return false;
  const int32_t v = 4 * (negative ? -static_cast<int32_t>(u) - 1 : static_cast<int32_t>(u)) + r;
  *x = mirror ? -v : v;
  return true;
}

// Codes the residual r (by axis) of one vertex: the along-surface values, then the
// normal-most one, each with the models of its role and activity. Coder: a RangeEncoder, or
// a BitCost for the encoder's estimates.
template <class Coder>
void encodeResidual(Coder& coder, GeometryModels& models, const ResidualContext& c, int link, int f, const int32_t* r) {
  int64_t coded[3];
  codedResidual(c, link, r, coded);
  for (int role : {1, 2, 0}) {
    const int a = activity(role, coded[1], coded[2], f);
    codeValue(coder, models.residual[role][a], models.residueSign[role][a], coded[role], f);
  }
}

// True if faces of area vectors u and v (each scaled below 2^13, so that the products below
// stay in 64 bits) meet at more than about 37 degrees (the cosine of their normals below
// 4/5), or one of them is degenerate.
bool sharpDihedral(const int64_t* u, const int64_t* v) {
  const int64_t uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2], vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  const int64_t uv = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
  if (uu == 0 || vv == 0) return true;
  return uv <= 0 || 25 * uv * uv < 16 * uu * vv;
}

std::vector<ResidualContext> residualContexts(const LevelGeometry& g, const std::vector<int32_t>& pos) {
  std::vector<ResidualContext> out;
  out.reserve(g.level.splitEdge.size() + g.level.centreFace.size());
  auto make = [&](const int64_t* n) {
    // The normal-most axis (ties to the lower axis) and the normal scaled below 2^15, from
    // one pass over the magnitudes (the largest of them is also scaleBelow's).
    const uint64_t m0 = static_cast<uint64_t>(std::llabs(n[0])), m1 = static_cast<uint64_t>(std::llabs(n[1])),
                   m2 = static_cast<uint64_t>(std::llabs(n[2]));
    const bool y = m1 > m0;
    const uint64_t m01 = y ? m1 : m0;
    const bool z = m2 > m01;
    const int axis = z ? 2 : y ? 1 : 0;
    static constexpr uint8_t kNext[3] = {1, 2, 0}, kAfter[3] = {2, 0, 1};
    ResidualContext rc;
    rc.edgeClass = 0;
    rc.order[0] = static_cast<uint8_t>(axis);
    rc.order[1] = kNext[axis];
    rc.order[2] = kAfter[axis];
    rc.flip = n[axis] < 0;
    const int shift = std::max(0, bitLength(z ? m2 : m01) - 15);
    for (int ax = 0; ax < 3; ++ax) rc.normal[ax] = static_cast<int16_t>(shiftTowardsZero(n[ax], shift));
    return rc;
  };
  for (int32_t h : g.level.splitEdge) {
    // The edge's normal n: the area vectors of its one or two faces.
    const int32_t t = g.coarseTopo.twin[h];
    int64_t u[3], v[3] = {0, 0, 0};
    coarseFaceArea(g, pos, static_cast<uint32_t>(h) / 3, u);
    if (t >= 0) coarseFaceArea(g, pos, static_cast<uint32_t>(t) / 3, v);
    int64_t n[3] = {u[0] + v[0], u[1] + v[1], u[2] + v[2]};
    ResidualContext c = make(n);
    if (t < 0) {
      c.edgeClass = 1;
    } else {
      // Each face's area vector scaled below 2^13, for the products of the dihedral test.
      scaleBelow(u, 13);
      scaleBelow(v, 13);
      c.edgeClass = sharpDihedral(u, v);
    }
    out.push_back(c);
  }
  for (uint32_t f : g.level.centreFace) {
    int64_t n[3];
    coarseFaceArea(g, pos, f, n);
    out.push_back(make(n));
  }
  return out;
}

}  // namespace

bool encodeLevelGeometry(GeometryModels& models, const LevelGeometry& g, const std::vector<int32_t>& pos,
                         bool midpointOnly, std::vector<uint8_t>* out) {
  const GeometryModels plainStart = models;
  const size_t count = g.level.splitEdge.size() + g.level.centreFace.size();
  const uint32_t firstNew = static_cast<uint32_t>(pos.size() / 3 - count);
  const std::vector<ResidualContext> contexts = residualContexts(g, pos);
  std::vector<int32_t> coarse[kStencilCount];
  const int stencils = midpointOnly ? 1 : kStencilCount;
  for (int st = 0; st < stencils; ++st) {
    const int uniform[GeometryModels::kEdgeClasses] = {st, st};
    coarsePredictions<0>(g, pos, contexts, uniform, &coarse[st]);
  }
  // Each class's choice is judged by the cost of coding a regular sample of at most
  // kSearchSample of its vertices with a copy of the models as they stand (BitCost: the
  // models adapt as in the real coding), keeping the cheapest: first stencil, rule and
  // correction (with a middle link), then the link. (The neighbour correction is judged
  // with the neighbours' residuals of the same stencil.)
  FineRings rings;  // for the blend rule
  if (!midpointOnly) rings.build(g.coarse, g.coarseTopo, g.level, firstNew);
  // Residuals in 2^-f units.
  auto residualsOf = [&](const LevelChoice& ch, const std::vector<int32_t>& co, size_t k, int f, int32_t* r) {
    int32_t q[3];
    if (f == 0)
      predict<0>(g, pos, firstNew, k, ch.rule, ch.correction, co, rings, contexts[k], q);
    else
      predict<kFractionBits>(g, pos, firstNew, k, ch.rule, ch.correction, co, rings, contexts[k], q);
    for (int ax = 0; ax < 3; ++ax) r[ax] = (pos[3 * (firstNew + k) + ax] << f) - q[ax];
  };
  std::vector<size_t> members;
  std::unique_ptr<GeometryModels> trial(new GeometryModels);
  // Cost of the sample under `ch`, or UINT64_MAX as soon as it passes `bound`.
  auto trialCost = [&](const LevelChoice& ch, uint64_t bound) {
    *trial = models;
    BitCost cost;
    for (size_t i = 0; i < members.size() && cost.total <= bound; ++i) {
      int32_t r[3];
      residualsOf(ch, coarse[ch.stencil], members[i], 0, r);
      encodeResidual(cost, *trial, contexts[members[i]], ch.link, 0, r);
    }
    return cost.total <= bound ? cost.total : UINT64_MAX;
  };
  LevelChoice choice[GeometryModels::kEdgeClasses];
  size_t classCount[GeometryModels::kEdgeClasses] = {};
  for (const ResidualContext& c : contexts) ++classCount[c.edgeClass];
  for (int cl = 0; cl < GeometryModels::kEdgeClasses; ++cl) {
    if (midpointOnly || classCount[cl] == 0) continue;
    members.clear();
    const size_t stride = (classCount[cl] + kSearchSample - 1) / kSearchSample;
    for (size_t k = 0, seen = 0; k < count; ++k)
      if (contexts[k].edgeClass == cl && seen++ % stride == 0) members.push_back(k);
    LevelChoice& best = choice[cl];
    // One parameter at a time, the others at their best so far (a full search over the 108
    // combinations finds streams under 0.1 % smaller, at several times the cost), each cost
    // charged for the decoding work of its choice.
    auto rate = [](const LevelChoice& ch) {  // in 1/1024
      return 1024 + kDecodeWorkCharge * ((ch.rule == kParallelogram) + (ch.correction != 0));
    };
    const uint64_t blendCharge = kBlendChargePerVertex * members.size();
    auto charged = [&](uint64_t cost, const LevelChoice& ch) {
      return cost * rate(ch) / 1024 + (ch.rule == kBlend ? blendCharge : 0);
    };
    best.link = 2;
    uint64_t bestCost = charged(trialCost(best, UINT64_MAX), best);
    auto tryEach = [&](int LevelChoice::*field, int values) {
      LevelChoice ch = best;
      for (int v = 0; v < values; ++v) {
        if (v == best.*field) continue;
        ch.*field = v;
        const uint64_t extra = ch.rule == kBlend ? blendCharge : 0;
        if (extra >= bestCost) continue;
        const uint64_t c = trialCost(ch, (bestCost - extra) * 1024 / rate(ch));
        if (c != UINT64_MAX && charged(c, ch) < bestCost) bestCost = charged(c, ch), best = ch;
      }
    };
    tryEach(&LevelChoice::stencil, kStencilCount);
    tryEach(&LevelChoice::rule, kFineRuleCount);
    tryEach(&LevelChoice::correction, kCorrectionCount);
    // The link changes only the normal-most values, coded with models of their own: the
    // links are compared on those alone, from the sample's residuals under the best so far.
    std::vector<int32_t> r(3 * members.size());
    for (size_t i = 0; i < members.size(); ++i) residualsOf(best, coarse[best.stencil], members[i], 0, &r[3 * i]);
    uint64_t bestLinkCost = UINT64_MAX;
    for (int link = 0; link < kLinkCount; ++link) {
      *trial = models;
      BitCost cost;
      for (size_t i = 0; i < members.size() && cost.total < bestLinkCost; ++i) {
        int64_t coded[3];
        codedResidual(contexts[members[i]], link, &r[3 * i], coded);
        trial->residual[0][activity(0, coded[1], coded[2], 0)].binarise(cost, static_cast<int32_t>(coded[0]));
      }
      if (cost.total < bestLinkCost) bestLinkCost = cost.total, best.link = link;
    }
  }

  // The coarse predictions in 2^-f units under each class's stencil, as the decoder makes
  // them: those of the search when f is 0 and every class present uses the same stencil,
  // else made once per precision (`mixed`; only the level's choices are ever mixed).
  std::vector<int32_t> mixed[2];
  auto predictionsFor = [&](const LevelChoice* ch, int f) -> const std::vector<int32_t>& {
    int classStencil[GeometryModels::kEdgeClasses] = {ch[0].stencil, ch[1].stencil};
    if (classCount[0] == 0) classStencil[0] = classStencil[1];
    if (classCount[1] == 0) classStencil[1] = classStencil[0];
    if (f == 0 && classStencil[0] == classStencil[1] && classStencil[0] < stencils) return coarse[classStencil[0]];
    std::vector<int32_t>& store = mixed[f != 0];
    if (store.empty()) {
      if (f == 0)
        coarsePredictions<0>(g, pos, contexts, classStencil, &store);
      else
        coarsePredictions<kFractionBits>(g, pos, contexts, classStencil, &store);
    }
    return store;
  };
  // The residuals of every stride-th vertex under the given choices and precision, into
  // `coder` (a RangeEncoder, or a BitCost for the precision's trial), updating m.
  auto codeVertices = [&](auto& coder, const LevelChoice* ch, int f, GeometryModels& m, size_t stride) {
    const std::vector<int32_t>& predictions = predictionsFor(ch, f);
    for (size_t k = 0; k < count; k += stride) {
      const LevelChoice& c = ch[contexts[k].edgeClass];
      int32_t r[3];
      residualsOf(c, predictions, k, f, r);
      encodeResidual(coder, m, contexts[k], c.link, f, r);
    }
  };
  // The level coded with the given choices into out, updating m.
  auto codeLevel = [&](const LevelChoice* ch, int f, GeometryModels& m, std::vector<uint8_t>* out) {
    out->clear();
    RangeEncoder rc(out);
    rc.encode(m.fraction, f != 0);
    for (int cl = 0; cl < GeometryModels::kEdgeClasses; ++cl)
      if (classCount[cl] != 0) writeChoice(rc, m, cl, ch[cl]);
    codeVertices(rc, ch, f, m, 1);
    rc.finish();
  };
  // Quarter units or whole units: the level coded both ways with its choices, quarter units
  // charged for their decoding work. (Judged on a sample of 256 vertices instead, the
  // precision was wrong on some levels: fandisk 12 589 bytes against 12 576, face 1 %.)
  int fraction = 0;
  codeLevel(choice, 0, models, out);
  if (!midpointOnly) {
    GeometryModels quarterModels = plainStart;  // the models before the coding above
    std::vector<uint8_t> quarter;
    codeLevel(choice, kFractionBits, quarterModels, &quarter);
    const uint64_t charge = count <= kUnchargedLevel ? 0 : kFractionChargePerVertex * count;
    if (256 * 8 * quarter.size() + charge < 256 * 8 * out->size()) {
      out->swap(quarter);
      models = quarterModels;
      fraction = kFractionBits;
    }
  }
  // On a small level the sample was all or half of it, and the choice bits and the
  // correction's mixed residuals were not counted: code it also with the plain midpoint and
  // keep that if it is not larger, so that the better predictors never cost bytes.
  const LevelChoice plain[GeometryModels::kEdgeClasses];
  bool nonPlain = fraction != 0;
  for (int cl = 0; cl < GeometryModels::kEdgeClasses; ++cl)
    nonPlain = nonPlain || (classCount[cl] != 0 && (choice[cl].stencil != 0 || choice[cl].rule != 0 ||
                                                      choice[cl].correction != 0 || choice[cl].link != 0));
  bool present[GeometryModels::kEdgeClasses];
  for (int cl = 0; cl < GeometryModels::kEdgeClasses; ++cl) present[cl] = classCount[cl] != 0;
  if (nonPlain && count <= 2 * kSearchSample) {
    *trial = plainStart;
    std::vector<uint8_t> bytes;
    codeLevel(plain, 0, *trial, &bytes);
    if (bytes.size() <= out->size()) {
      out->swap(bytes);
      models = *trial;
      return usesFineMesh(plain, present);
    }
  }
  return usesFineMesh(choice, present);
}

bool usesFineMesh(const LevelChoice* choice, const bool* present) {
  for (int cl = 0; cl < GeometryModels::kEdgeClasses; ++cl)
    if (present[cl] && choice[cl].rule != kCoarseOnly) return true;
  return false;
}

namespace {

// The residuals of a level's new vertices, decoded in 2^-F units and added to their
// predictions (F a template parameter: the whole-unit loop is the hot one and stays free
// of the residue logic).
template <int F>
bool decodeVertices(RangeDecoder& rc, GeometryModels& models, const LevelGeometry& g, const LevelChoice* choice,
                    const std::vector<ResidualContext>& contexts, const FineRings& rings, uint32_t firstNew,
                    std::vector<int32_t>* pos) {
  const int classStencil[GeometryModels::kEdgeClasses] = {choice[0].stencil, choice[1].stencil};
  std::vector<int32_t> coarse;
  coarsePredictions<F>(g, *pos, contexts, classStencil, &coarse);
  const size_t count = contexts.size();
  const int64_t maxq = ((int64_t{1} << g.bits) - 1) << F;
  pos->resize(pos->size() + 3 * count);
  for (size_t k = 0; k < count; ++k) {
    const ResidualContext& c = contexts[k];
    const int link = choice[c.edgeClass].link;
    int32_t q[3];
    predict<F>(g, *pos, firstNew, k, choice[c.edgeClass].rule, choice[c.edgeClass].correction, coarse, rings, c, q);
    int32_t coded[3] = {0, 0, 0};  // activity() reads the values not decoded yet, unused
    int64_t l;
    if constexpr (F == 0) {
      for (int role : {1, 2, 0})
        if (!models.residual[role][activity(role, coded[1], coded[2], 0)].decode(rc, &coded[role])) return false;
      l = linkedPrediction(c, link, coded[1], coded[2]);
    } else {
      // Each value's residue follows from its prediction: the along-surface values are
      // 2^F v - q, the normal-most one +-(2^F v - q - l), l its linked prediction.
      constexpr int kMask = (1 << F) - 1;
      for (int role : {1, 2}) {
        const int a = activity(role, coded[1], coded[2], F);
        if (!decodeQuarterValue(rc, models.residual[role][a], models.residueSign[role][a], -q[c.order[role]] & kMask,
                                &coded[role]))
          return false;
      }
      l = linkedPrediction(c, link, coded[1], coded[2]);
      const int64_t n = int64_t{q[c.order[0]]} + l;
      const int a = activity(0, coded[1], coded[2], F);
      if (!decodeQuarterValue(rc, models.residual[0][a], models.residueSign[0][a],
                              static_cast<int>((c.flip ? n : -n) & kMask), &coded[0]))
        return false;
    }
    const int64_t d = c.flip ? -int64_t{coded[0]} : int64_t{coded[0]};
    const int64_t r[3] = {d + l, coded[1], coded[2]};
    int32_t* v = &(*pos)[3 * (firstNew + k)];
    for (int role = 0; role < 3; ++role) {
      const int64_t x = int64_t{q[c.order[role]]} + r[role];
      if (x < 0 || x > maxq) return false;
      v[c.order[role]] = static_cast<int32_t>(x >> F);  // x is a multiple of 2^F by its residue
    }
  }
  return true;
}

}  // namespace

void decodeLevelGeometryHeader(RangeDecoder& rc, GeometryModels& models, const LevelGeometry& g,
                               const std::vector<int32_t>& pos, LevelGeometryHeader* header) {
  header->contexts = residualContexts(g, pos);
  header->fraction = rc.decode(models.fraction) ? kFractionBits : 0;
  for (int cl = 0; cl < GeometryModels::kEdgeClasses; ++cl) {
    header->present[cl] = false;
    header->choice[cl] = LevelChoice();
  }
  for (const ResidualContext& c : header->contexts) header->present[c.edgeClass] = true;
  for (int cl = 0; cl < GeometryModels::kEdgeClasses; ++cl)
    if (header->present[cl]) header->choice[cl] = readChoice(rc, models, cl);
}

bool decodeLevelGeometryValues(RangeDecoder& rc, GeometryModels& models, const LevelGeometry& g,
                               const LevelGeometryHeader& header, std::vector<int32_t>* pos) {
  const uint32_t firstNew = static_cast<uint32_t>(pos->size() / 3);
  const LevelChoice* choice = header.choice;
  FineRings rings;
  if (choice[0].rule == kBlend || choice[1].rule == kBlend) rings.build(g.coarse, g.coarseTopo, g.level, firstNew);
  return header.fraction == 0
             ? decodeVertices<0>(rc, models, g, choice, header.contexts, rings, firstNew, pos)
             : decodeVertices<kFractionBits>(rc, models, g, choice, header.contexts, rings, firstNew, pos);
}

}  // namespace wavemesh

#include "wedges.h"

#include <algorithm>
#include <cmath>
#include <climits>
#include <utility>

#include "bit_length.h"

namespace wavemesh {
namespace {

constexpr int kMaxTuples = 8;       // parent wedge tuples kept as candidates
constexpr int kMaxEnumerated = 64;  // combinations looked at (tuples, corner choices)

enum Kind { kParents = 0, kSameVertex = 1, kPrevious = 2, kParametric = 3, kGeometric = 4, kFace = 5, kFine = 6, kKinds = 7 };
constexpr int kParametricTuples = 2;  // the parents' first tuples extended to the vertex
constexpr int kFraction = 16;         // fixed-point bits of the triangle parameters

struct Tuple {
  uint32_t w[3] = {0, 0, 0};  // the first `count` of them used (a base vertex may have one parent)
  uint64_t distance = 0;
};

struct Candidate {
  Kind kind;
  int n;          // wedges averaged (0: the value 0); kParametric: the triangle's wedges
  uint32_t w[3];  // kFace, kFine: w[0] is the index of the face normal or fine triangle
};

// The parameters (s, t) of position P in the plane of triangle (A, B, C): the least-squares
// solution of P - A = s (B - A) + t (C - A), each as floor(value * 2^16) clamped to
// [-2^20, 2^20]; false for a degenerate triangle.
bool triangleParameters(const int32_t* pos, uint32_t a, uint32_t b, uint32_t c, uint32_t p, int64_t* s, int64_t* t) {
  int64_t e1[3], e2[3], d[3];
  for (int ax = 0; ax < 3; ++ax) {
    e1[ax] = int64_t{pos[3 * size_t{b} + ax]} - pos[3 * size_t{a} + ax];
    e2[ax] = int64_t{pos[3 * size_t{c} + ax]} - pos[3 * size_t{a} + ax];
    d[ax] = int64_t{pos[3 * size_t{p} + ax]} - pos[3 * size_t{a} + ax];
  }
  auto dot = [](const int64_t* x, const int64_t* y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
  const __int128 g11 = dot(e1, e1), g12 = dot(e1, e2), g22 = dot(e2, e2), r1 = dot(d, e1), r2 = dot(d, e2);
  const __int128 det = g11 * g22 - g12 * g12;
  if (det <= 0) return false;
  auto fixedPoint = [&det](__int128 num) {
    const __int128 x = num * (__int128{1} << kFraction);
    __int128 q = x / det;
    if (x < 0 && q * det != x) --q;  // floor (det > 0); one 128-bit division, not two
    const __int128 limit = __int128{1} << 20;
    return static_cast<int64_t>(q < -limit ? -limit : q > limit ? limit : q);
  };
  *s = fixedPoint(r1 * g22 - r2 * g12);
  *t = fixedPoint(r2 * g11 - r1 * g12);
  return true;
}

int32_t clampToInt32(int64_t x) { return static_cast<int32_t>(std::clamp<int64_t>(x, INT32_MIN, INT32_MAX)); }

// The parents' wedge tuples, most alike first (stable: mixed-radix order on ties).
int parentTuples(const AttributeChannels& ac, const WedgeTable& t, const Parents& p, Tuple* out) {
  bool single = true;
  for (int i = 0; i < p.count; ++i) single = single && t.count[p.id[i]] == 1;
  if (single) {  // one tuple: its distance orders nothing
    for (int i = 0; i < p.count; ++i) out->w[i] = t.first[p.id[i]];
    out->distance = 0;
    return 1;
  }
  // The first kMaxTuples of the enumeration stably sorted by distance, kept as it goes: an
  // entry goes after every kept one of no greater distance, so ties keep enumeration order.
  int kept = 0, n = 0;
  uint32_t digit[3] = {0, 0, 0};
  for (;;) {
    Tuple x;
    for (int i = 0; i < p.count; ++i) x.w[i] = t.first[p.id[i]] + digit[i];
    for (int i = 0; i < p.count; ++i)
      for (int k = i + 1; k < p.count; ++k) x.distance += wedgeDistance(ac, t.value(x.w[i]), t.value(x.w[k]));
    if (kept < kMaxTuples || x.distance < out[kMaxTuples - 1].distance) {
      int k = kept < kMaxTuples ? kept++ : kMaxTuples - 1;
      for (; k > 0 && out[k - 1].distance > x.distance; --k) out[k] = out[k - 1];
      out[k] = x;
    }
    if (++n == kMaxEnumerated) break;
    int i = p.count - 1;  // the last parent is the least significant digit
    while (i >= 0 && ++digit[i] == t.count[p.id[i]]) digit[i--] = 0;
    if (i < 0) break;
  }
  return kept;
}

// What one vertex's candidates are built from.
struct VertexCandidates {
  const Parents* p = nullptr;
  Tuple tuples[kMaxTuples];
  int tupleCount = 0;
  // The triangles the first tuples are extended over (kParametric), with the vertex's
  // parameters in their plane.
  uint32_t triangle[kParametricTuples][3];
  int triangles = 0;
  int64_t s = 0, t = 0;
  int faces = 0;  // face normals offered (kFace), those of VertexGeometry
  bool geometry = false;  // the vertex has a position (VertexGeometry::positions): kGeometric, kFace
  // The fine triangles (kFine), worked out when a prediction first reads them: a decoder
  // needs only the one its index names.
  struct Fine {
    bool ready = false;
    uint32_t w[3];
    int64_t s, t;
  };
  Fine fine[Parents::kFineTriangles];
};

// The opposite vertex's wedge most alike the tuple's two (the first on ties).
uint32_t closestWedge(const AttributeChannels& ac, const WedgeTable& t, uint32_t v, const uint32_t* w) {
  uint32_t best = t.first[v];
  if (t.count[v] == 1) return best;  // the usual case: nothing to compare
  uint64_t bestDistance = UINT64_MAX;
  for (uint32_t k = 0; k < t.count[v] && k < kMaxEnumerated; ++k) {
    const uint32_t x = t.first[v] + k;
    const uint64_t d = wedgeDistance(ac, t.value(x), t.value(w[0])) + wedgeDistance(ac, t.value(x), t.value(w[1]));
    if (d < bestDistance) bestDistance = d, best = x;
  }
  return best;
}

bool parametric(const AttributeLayout& a) {
  return a.desc.quantization == AttributeQuantization::kGrid || a.desc.quantization == AttributeQuantization::kWeights ||
         (a.desc.quantization == AttributeQuantization::kExact && a.desc.component_type == kFloat32);
}
bool geometric(const AttributeLayout& a) { return a.desc.quantization == AttributeQuantization::kOctahedral && a.desc.components == 3; }

void prepare(const AttributeChannels& ac, const WedgeTable& t, const Parents& p, const VertexGeometry& g, VertexCandidates* vc) {
  vc->p = &p;
  vc->faces = g.faces;
  vc->tupleCount = p.count > 0 ? parentTuples(ac, t, p, vc->tuples) : 0;
  vc->triangles = 0;
  // The parameters only for an attribute that reads them (none, for positions alone).
  vc->geometry = g.positions != nullptr;
  if (p.count >= 2 && (p.count == 3 || p.hasOpposite) && g.positions && ac.anyParametric) {
    const uint32_t c = p.count == 3 ? p.id[2] : p.opposite;
    if (triangleParameters(g.positions, p.id[0], p.id[1], c, g.vertex, &vc->s, &vc->t)) {
      for (int i = 0; i < vc->tupleCount && i < kParametricTuples; ++i) {
        uint32_t* w = vc->triangle[vc->triangles++];
        w[0] = vc->tuples[i].w[0], w[1] = vc->tuples[i].w[1];
        w[2] = p.count == 3 ? vc->tuples[i].w[2] : closestWedge(ac, t, c, w);
      }
    }
  }
}

// Fine triangle i of the vertex: the most alike wedge pair of its first two corners, the
// third corner's wedge most alike them, and the vertex's parameters in its plane (0, 0 for
// a degenerate triangle, which then predicts the first corner's value).
const VertexCandidates::Fine& fineTriangle(const AttributeChannels& ac, const WedgeTable& t, const VertexGeometry& g,
                                           VertexCandidates& vc, int i) {
  VertexCandidates::Fine& f = vc.fine[i];
  if (f.ready) return f;
  const uint32_t* v = vc.p->fine[i];
  Parents pair;
  pair.id[0] = v[0], pair.id[1] = v[1], pair.count = 2;
  Tuple tuples[kMaxTuples];
  parentTuples(ac, t, pair, tuples);
  f.w[0] = tuples[0].w[0], f.w[1] = tuples[0].w[1];
  f.w[2] = closestWedge(ac, t, v[2], f.w);
  if (!triangleParameters(g.positions, v[0], v[1], v[2], g.vertex, &f.s, &f.t)) f.s = f.t = 0;
  f.ready = true;
  return f;
}

// The candidates of attribute `a` of wedge j of vertex v (its wedges start at `start`), in
// list order: its earlier wedges, the latest first; the parents' first tuples extended to the
// vertex, then the fine triangles next to it extended to it (grid, weights and exact float
// attributes); the summed face normal then each distinct face normal around it (3-vector
// octahedral attributes); the parents' tuples; or, without parents, the previous wedge (or
// 0). Kept as the lengths of those runs, one kind each; an entry is made when asked for
// (candidateAt): a decoder needs only the one its index names.
struct CandidateRuns {
  static constexpr int kRuns = 7;
  int length[kRuns];
  int size = 0;
};
constexpr Kind kRunKind[CandidateRuns::kRuns] = {kSameVertex, kParametric, kFine, kGeometric, kFace, kParents, kPrevious};

CandidateRuns candidateRuns(const VertexCandidates& vc, const AttributeLayout& a, uint32_t j) {
  const Parents& p = *vc.p;
  const bool planar = parametric(a), normal = geometric(a) && vc.geometry;
  CandidateRuns r;
  r.length[0] = static_cast<int>(std::min<uint32_t>(j, kMaxTuples));
  r.length[1] = planar ? vc.triangles : 0;
  r.length[2] = planar && vc.geometry ? p.fineCount : 0;
  r.length[3] = normal ? 1 : 0;
  r.length[4] = normal ? vc.faces : 0;
  r.length[5] = vc.tupleCount;
  r.length[6] = (p.count == 0 || p.base) && j == 0 ? 1 : 0;
  for (int len : r.length) r.size += len;
  return r;
}

// Entry i of run `run`.
Candidate candidateAt(const VertexCandidates& vc, int run, int i, uint32_t start, uint32_t j) {
  const uint32_t u = static_cast<uint32_t>(i);
  switch (run) {
    case 0: return {kSameVertex, 1, {start + j - 1 - u, 0, 0}};
    case 1: return {kParametric, 3, {vc.triangle[i][0], vc.triangle[i][1], vc.triangle[i][2]}};
    case 2: return {kFine, 3, {u, 0, 0}};
    case 3: return {kGeometric, 0, {0, 0, 0}};
    case 4: return {kFace, 0, {u, 0, 0}};
    case 5: return {kParents, vc.p->count, {vc.tuples[i].w[0], vc.tuples[i].w[1], vc.tuples[i].w[2]}};
    default: return start > 0 ? Candidate{kPrevious, 1, {start - 1, 0, 0}} : Candidate{kPrevious, 0, {0, 0, 0}};
  }
}

int32_t floorMean(int64_t sum, int n) { return static_cast<int32_t>(sum >= 0 ? sum / n : -((-sum + n - 1) / n)); }

void predict(const AttributeChannels& ac, const WedgeTable& t, VertexCandidates& vc, const VertexGeometry& g,
             const AttributeLayout& a, const Candidate& c, int firstChannel, int32_t* out) {
  if (c.kind == kGeometric || c.kind == kFace) {
    const int64_t* n = c.kind == kGeometric ? g.normal : g.face[c.w[0]];
    octahedralCoordinates(static_cast<double>(n[0]), static_cast<double>(n[1]), static_cast<double>(n[2]), a.desc.bits, &out[0], &out[1]);
    return;
  }
  if (c.kind == kParametric || c.kind == kFine) {
    const uint32_t* w = c.w;
    int64_t s = vc.s, tp = vc.t;
    if (c.kind == kFine) {
      const VertexCandidates::Fine& f = fineTriangle(ac, t, g, vc, static_cast<int>(c.w[0]));
      w = f.w, s = f.s, tp = f.t;
    }
    for (int k = 0; k < a.channels; ++k) {
      const int64_t va = t.value(w[0])[firstChannel + k], vb = t.value(w[1])[firstChannel + k],
                    vcc = t.value(w[2])[firstChannel + k];
      // |s|, |t| <= 2^20 (triangleParameters) and the differences of two int32 below 2^32:
      // the sum stays below 2^54, so 64-bit arithmetic is exact and the spec's clamp to
      // +-2^62 never applies (a 128-bit product is a library call in WebAssembly).
      const int64_t offset = s * (vb - va) + tp * (vcc - va) + (int64_t{1} << (kFraction - 1));
      out[k] = clampToInt32(va + (offset >> kFraction));
    }
    return;
  }
  for (int k = 0; k < a.channels; ++k) {
    int64_t sum = 0;
    for (int i = 0; i < c.n; ++i) sum += t.value(c.w[i])[firstChannel + k];
    out[k] = c.n ? floorMean(sum, c.n) : 0;
  }
}

int32_t wrapSub(int32_t a, int32_t b) { return static_cast<int32_t>(static_cast<uint32_t>(a) - static_cast<uint32_t>(b)); }
int32_t wrapAdd(int32_t a, int32_t b) { return static_cast<int32_t>(static_cast<uint32_t>(a) + static_cast<uint32_t>(b)); }

// A residual may be any int32 (differences wrap modulo 2^32), -2^31 included.
bool decodeResidual(RangeDecoder& rc, SIntModel& m, int32_t* value) {
  if (rc.decode(m.zero)) {
    *value = 0;
    return true;
  }
  const int negative = rc.decodeUnpredictable(m.sign);
  uint32_t mag;
  if (!m.magnitude.decode(rc, &mag) || mag > 0x7FFFFFFFu || (!negative && mag == 0x7FFFFFFFu)) return false;
  const int64_t v = int64_t{mag} + 1;
  *value = static_cast<int32_t>(negative ? -v : v);
  return true;
}

// Truncated unary index among the candidates of `runs`: "not this one" for each place before
// it. The decision at a place has the model of its candidate's kind, one for the first of the
// kind in the list (the first of its run) and one for the others (since version 9; the list's
// make-up varies from vertex to vertex, so a model per place mixed unlike decisions).
static_assert(WedgeModels::kCandidateModels == 2 * kKinds, "two index models per candidate kind");
template <class Coder>
void codeIndex(Coder& rc, BitModel* models, const CandidateRuns& runs, int index) {
  int place = 0;
  for (int run = 0; run < CandidateRuns::kRuns; ++run)
    for (int i = 0; i < runs.length[run]; ++i, ++place) {
      if (place + 1 >= runs.size) return;
      rc.encode(models[2 * kRunKind[run] + (i > 0)], index > place);
      if (index == place) return;
    }
}
// Returns the run and the entry in it.
std::pair<int, int> decodeIndex(RangeDecoder& rc, BitModel* models, const CandidateRuns& runs) {
  int place = 0;
  for (int run = 0; run < CandidateRuns::kRuns; ++run)
    for (int i = 0; i < runs.length[run]; ++i, ++place)
      if (place + 1 >= runs.size || !rc.decode(models[2 * kRunKind[run] + (i > 0)])) return {run, i};
  return {CandidateRuns::kRuns - 1, 0};  // not reached: a list has at least one entry
}

int countContext(const WedgeTable& t, const Parents& p, uint32_t start) {
  uint32_t extra = 0;
  if (p.count > 0) {
    for (int i = 0; i < p.count; ++i) extra += t.count[p.id[i]] - 1;
  } else if (start > 0) {
    extra = t.count[t.owner[start - 1]] - 1;
  }
  return static_cast<int>(std::min<uint32_t>(extra, 2));
}

BitModel* candidateModels(WedgeModels& m, int attribute, uint32_t j) {
  return &m.candidate[(2 * static_cast<size_t>(attribute) + (j > 0)) * WedgeModels::kCandidateModels];
}
SIntModel& residualModel(WedgeModels& m, int channel, Kind kind) { return m.residual[kKinds * static_cast<size_t>(channel) + kind]; }

void startVertex(WedgeTable* t, uint32_t v) {
  if (t->first.size() <= v) t->first.resize(v + 1, 0), t->count.resize(v + 1, 0);
  t->first[v] = t->wedges();
}

}  // namespace

void AttributeChannels::build(const std::vector<AttributeLayout>& l) {
  layouts = l;
  first.clear();
  shift.clear();
  channels = 0;
  for (const AttributeLayout& a : layouts) {
    first.push_back(channels);
    channels += a.channels;
    for (int c = 0; c < a.channels; ++c) shift.push_back(channelShift(a));
  }
  anyParametric = std::any_of(layouts.begin(), layouts.end(), parametric);
}

uint64_t wedgeDistance(const AttributeChannels& ac, const int32_t* a, const int32_t* b) {
  uint64_t d = 0;
  for (int c = 0; c < ac.channels; ++c) {
    const int64_t x = int64_t{a[c]} - b[c];
    d += std::min<uint64_t>(static_cast<uint64_t>(x < 0 ? -x : x) >> ac.shift[c], 1u << 16);
  }
  return d;
}

void cornerWedges(const AttributeChannels& ac, const WedgeTable& t, const uint32_t* v, uint32_t* out) {
  const uint32_t n[3] = {t.count[v[0]], t.count[v[1]], t.count[v[2]]};
  const uint32_t first[3] = {t.first[v[0]], t.first[v[1]], t.first[v[2]]};
  if (n[0] == 1 && n[1] == 1 && n[2] == 1) {
    std::copy(first, first + 3, out);
    return;
  }
  // The combinations (i, j, k) in mixed-radix order, k the fastest digit. Each pair's
  // distance is computed once, not once per combination: d01 when k restarts, d20 on the
  // first pass over k of each i, d12 on the pass with i = 0 (its index j n2 + k is below
  // 64: the try count while i = 0, and n1 n2 < 64 once i > 0).
  auto distance = [&](int a, uint32_t x, int b, uint32_t y) {
    return wedgeDistance(ac, t.value(first[a] + x), t.value(first[b] + y));
  };
  uint64_t d12[kMaxEnumerated], d20[kMaxEnumerated], d01 = 0;
  uint32_t i = 0, j = 0, k = 0, best[3] = {0, 0, 0};
  uint64_t bestDistance = UINT64_MAX;
  for (int tried = 0; tried < kMaxEnumerated; ++tried) {
    if (k == 0) d01 = distance(0, i, 1, j);
    if (j == 0) d20[k] = distance(2, k, 0, i);
    const uint32_t jk = j * n[2] + k;
    if (i == 0) d12[jk] = distance(1, j, 2, k);
    const uint64_t d = d01 + d12[jk] + d20[k];
    if (d < bestDistance) bestDistance = d, best[0] = i, best[1] = j, best[2] = k;
    if (++k == n[2]) {
      k = 0;
      if (++j == n[1]) {
        j = 0;
        if (++i == n[0]) break;
      }
    }
  }
  for (int c = 0; c < 3; ++c) out[c] = first[c] + best[c];
}

void WedgeModels::init(const AttributeChannels& ac) {
  candidate.assign(2 * ac.layouts.size() * kCandidateModels, BitModel());
  residual.assign(kKinds * static_cast<size_t>(ac.channels), SIntModel());
}

void newVertexParents(const std::vector<uint32_t>& coarse, const std::vector<int32_t>& splitEdge,
                      const std::vector<uint32_t>& centreFace, const std::vector<uint32_t>& owner,
                      std::vector<Parents>* out) {
  out->assign(splitEdge.size() + centreFace.size(), Parents());
  Parents* p = out->data();
  auto own = [&owner](uint32_t v) { return owner.empty() ? v : owner[v]; };
  for (int32_t h : splitEdge) {
    const size_t next = static_cast<size_t>(h) - static_cast<size_t>(h) % 3 + (static_cast<size_t>(h) % 3 + 1) % 3;
    p->id[0] = own(coarse[static_cast<size_t>(h)]);
    p->id[1] = own(coarse[next]);
    p->opposite = own(coarse[static_cast<size_t>(h) - static_cast<size_t>(h) % 3 + (static_cast<size_t>(h) % 3 + 2) % 3]);
    (p++)->count = 2;
  }
  for (uint32_t f : centreFace) {
    for (int i = 0; i < 3; ++i) p->id[i] = own(coarse[3 * size_t{f} + i]);
    (p++)->count = 3;
  }
}

void newVertexFineTriangles(const std::vector<uint32_t>& triangles, const std::vector<int32_t>& twin,
                            const NewVertexFaces& faces, const std::vector<uint32_t>& owner, std::vector<Parents>* parents) {
  auto own = [&owner](uint32_t v) { return owner.empty() ? v : owner[v]; };
  for (uint32_t i = 0; i < faces.count; ++i) {
    const uint32_t c = faces.first + i;
    Parents& p = (*parents)[i];
    p.fineCount = 0;
    for (uint32_t k = faces.start[i]; k < faces.start[i + 1] && p.fineCount < Parents::kFineTriangles; ++k) {
      const size_t f = 3 * size_t{faces.faces[k]};
      const size_t r = triangles[f] == c ? 0 : triangles[f + 1] == c ? 1 : 2;
      const size_t ab = f + (r + 1) % 3;  // the half-edge a -> b
      const uint32_t a = triangles[ab], b = triangles[f + (r + 2) % 3];
      if (a >= c || b >= c || twin[ab] < 0) continue;
      const size_t g = static_cast<size_t>(twin[ab]);
      const uint32_t d = triangles[g - g % 3 + (g % 3 + 2) % 3];  // the third corner of the face across
      if (d >= c) continue;
      uint32_t* x = p.fine[p.fineCount++];
      x[0] = own(a), x[1] = own(b), x[2] = own(d);
    }
  }
}

bool wantsFineTriangles(const AttributeChannels& ac) { return ac.anyParametric; }

void baseVertexParents(const std::vector<BaseCorners>& corners, const std::vector<uint32_t>& owner,
                       std::vector<Parents>* out) {
  out->assign(corners.size(), Parents());
  for (size_t v = 0; v < corners.size(); ++v) {
    const BaseCorners& c = corners[v];
    Parents& p = (*out)[v];
    p.base = true;
    if (c.knowA) p.id[p.count++] = owner[c.a];
    if (c.knowB) p.id[p.count++] = owner[c.b];
    p.hasOpposite = c.hasOpposite;
    p.opposite = c.hasOpposite ? owner[c.opposite] : 0;
  }
}

std::vector<uint32_t> finalCorners(const std::vector<uint32_t>& triangles, const std::vector<uint32_t>& owner,
                                   uint32_t extras, const std::vector<uint32_t>& sideTriangles,
                                   const std::vector<uint32_t>* wedgeOf) {
  const uint32_t decoded = static_cast<uint32_t>(owner.size());
  std::vector<uint32_t> sideOwner;  // the side data's numbering -> owner
  if (!sideTriangles.empty()) {
    for (uint32_t v = 0; v < decoded; ++v)
      if (owner[v] == v) sideOwner.push_back(v);
    for (uint32_t e = 0; e < extras; ++e) sideOwner.push_back(decoded + e);
  }
  std::vector<uint32_t> corners(triangles.size() + sideTriangles.size());
  uint32_t* out = corners.data();
  if (wedgeOf) {
    const uint32_t* w = wedgeOf->data();
    for (uint32_t v : triangles) *out++ = w[owner[v]];
    for (uint32_t o : sideTriangles) *out++ = w[sideOwner[o]];
  } else {
    for (uint32_t v : triangles) *out++ = owner[v];
    for (uint32_t o : sideTriangles) *out++ = sideOwner[o];
  }
  return corners;
}

void addCopy(WedgeTable* t, uint32_t v, uint32_t target) {
  startVertex(t, v);
  t->first[v] = t->first[target];
  t->count[v] = 0;
}

bool wantsNormals(const AttributeChannels& ac) {
  for (const AttributeLayout& a : ac.layouts)
    if (geometric(a)) return true;
  return false;
}

void NewVertexFaces::build(const std::vector<uint32_t>& triangles, uint32_t firstNew, uint32_t newCount) {
  first = firstNew;
  count = newCount;
  start.assign(size_t{count} + 1, 0);
  auto isNew = [&](uint32_t v) { return v >= first && v - first < count; };
  for (size_t c = 0; c < triangles.size() - triangles.size() % 3; ++c)
    if (isNew(triangles[c])) ++start[triangles[c] - first + 1];
  for (uint32_t i = 0; i < count; ++i) start[i + 1] += start[i];
  faces.resize(start[count]);
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (size_t c = 0; c < triangles.size() - triangles.size() % 3; ++c)
    if (isNew(triangles[c])) faces[fill[triangles[c] - first]++] = static_cast<uint32_t>(c / 3);
}

void NewVertexFaces::geometry(const std::vector<uint32_t>& triangles, const int32_t* positions, uint32_t i,
                              VertexGeometry* g) const {
  // Whether x0 x1 != y0 y1 exactly. The components are below 2^52, so they convert to double
  // exactly and each product rounds once (relative error below 2^-53): a difference beyond
  // 2^-48 of their size is certain, and only products that close are compared in 128 bits (a
  // library call in WebAssembly).
  auto differ = [](int64_t x0, int64_t x1, int64_t y0, int64_t y1) {
    const double x = static_cast<double>(x0) * static_cast<double>(x1), y = static_cast<double>(y0) * static_cast<double>(y1);
    if (std::fabs(x - y) > 0x1p-48 * (std::fabs(x) + std::fabs(y))) return true;
    return __int128{x0} * x1 != __int128{y0} * y1;
  };
  // Each cross term only when the ones before it are 0: around a vertex of a curved surface
  // the first already differs (a tenth of a level's attribute decoding went here).
  auto parallel = [&differ](const int64_t* a, const int64_t* b) {
    if (differ(a[1], b[2], a[2], b[1]) || differ(a[2], b[0], a[0], b[2]) || differ(a[0], b[1], a[1], b[0])) return false;
    return __int128{a[0]} * b[0] + __int128{a[1]} * b[1] + __int128{a[2]} * b[2] > 0;
  };
  for (uint32_t k = start[i]; k < start[i + 1]; ++k) {
    const uint32_t* v = &triangles[3 * size_t{faces[k]}];
    int64_t e1[3], e2[3];
    for (int ax = 0; ax < 3; ++ax) {
      e1[ax] = int64_t{positions[3 * size_t{v[1]} + ax]} - positions[3 * size_t{v[0]} + ax];
      e2[ax] = int64_t{positions[3 * size_t{v[2]} + ax]} - positions[3 * size_t{v[0]} + ax];
    }
    const int64_t n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    if (n[0] == 0 && n[1] == 0 && n[2] == 0) continue;
    // Wrapping: a hostile stream may fan a million faces of 2^49 each around one vertex.
    for (int ax = 0; ax < 3; ++ax)
      g->normal[ax] = static_cast<int64_t>(static_cast<uint64_t>(g->normal[ax]) + static_cast<uint64_t>(n[ax]));
    bool known = false;
    for (int f = 0; f < g->faces && !known; ++f) known = parallel(g->face[f], n);
    if (!known && g->faces < VertexGeometry::kFaces) std::copy(n, n + 3, g->face[g->faces++]);
  }
}

void newVertexNormals(const std::vector<uint32_t>& triangles, const int32_t* positions, const NewVertexFaces& faces,
                      std::vector<VertexGeometry>* out) {
  out->assign(faces.count, VertexGeometry());
  for (uint32_t i = 0; i < faces.count; ++i) faces.geometry(triangles, positions, i, &(*out)[i]);
}

void encodeVertexWedges(RangeEncoder& rc, WedgeModels& m, const AttributeChannels& ac, WedgeTable* t, uint32_t v,
                        const Parents& p, const VertexGeometry& g, const int32_t* values, uint32_t n) {
  startVertex(t, v);
  const uint32_t start = t->wedges();
  if (ac.channels > 0) m.count[countContext(*t, p, start)].encode(rc, n - 1);
  VertexCandidates vc;
  if (ac.channels > 0) prepare(ac, *t, p, g, &vc);  // without attributes nothing is predicted
  t->count[v] = n;
  for (uint32_t j = 0; j < n; ++j) {
    const int32_t* value = values + size_t{j} * ac.channels;
    for (size_t a = 0; a < ac.layouts.size(); ++a) {
      const CandidateRuns runs = candidateRuns(vc, ac.layouts[a], j);
      BitModel* indexModels = candidateModels(m, static_cast<int>(a), j);
      const int f = ac.first[a], k = ac.layouts[a].channels;
      int best = 0;
      Candidate chosen{};
      uint64_t bestCost = UINT64_MAX;
      int32_t pred[4];
      // The candidate whose index and residuals cost least with the models as they are.
      for (int run = 0, c = 0; run < CandidateRuns::kRuns; ++run)
        for (int e = 0; e < runs.length[run]; ++e, ++c) {
          FrozenCost cost;
          codeIndex(cost, indexModels, runs, c);
          if (cost.total >= bestCost) continue;  // its index alone costs more than the best
          const Candidate cand = candidateAt(vc, run, e, start, j);
          predict(ac, *t, vc, g, ac.layouts[a], cand, f, pred);
          for (int i = 0; i < k && cost.total < bestCost; ++i)
            residualModel(m, f + i, cand.kind).binarise(cost, wrapSub(value[f + i], pred[i]));
          if (cost.total < bestCost) bestCost = cost.total, best = c, chosen = cand;
        }
      codeIndex(rc, indexModels, runs, best);
      predict(ac, *t, vc, g, ac.layouts[a], chosen, f, pred);
      for (int i = 0; i < k; ++i)
        residualModel(m, f + i, chosen.kind).encode(rc, wrapSub(value[f + i], pred[i]));
    }
    t->values.insert(t->values.end(), value, value + ac.channels);
    t->owner.push_back(v);
  }
}

bool decodeVertexWedges(RangeDecoder& rc, WedgeModels& m, const AttributeChannels& ac, WedgeTable* t, uint32_t v,
                        const Parents& p, const VertexGeometry& g, uint64_t maxWedges) {
  startVertex(t, v);
  const uint32_t start = t->wedges();
  uint32_t n = 1;
  if (ac.channels > 0) {
    uint32_t extra;
    if (!m.count[countContext(*t, p, start)].decode(rc, &extra) || extra >= kMaxWedgesPerVertex) return false;
    n = extra + 1;
  }
  if (uint64_t{start} + n > maxWedges) return false;
  VertexCandidates vc;
  if (ac.channels > 0) prepare(ac, *t, p, g, &vc);  // without attributes nothing is predicted
  t->count[v] = n;
  for (uint32_t j = 0; j < n; ++j) {
    const size_t at = t->values.size();
    t->values.resize(at + ac.channels);
    for (size_t a = 0; a < ac.layouts.size(); ++a) {
      const CandidateRuns runs = candidateRuns(vc, ac.layouts[a], j);
      const int f = ac.first[a], k = ac.layouts[a].channels;
      const std::pair<int, int> pick = decodeIndex(rc, candidateModels(m, static_cast<int>(a), j), runs);
      const Candidate chosen = candidateAt(vc, pick.first, pick.second, start, j);
      int32_t pred[4];
      predict(ac, *t, vc, g, ac.layouts[a], chosen, f, pred);
      for (int i = 0; i < k; ++i) {
        int32_t r;
        if (!decodeResidual(rc, residualModel(m, f + i, chosen.kind), &r)) return false;
        const int32_t x = wrapAdd(pred[i], r);
        if (!channelInRange(ac.layouts[a], i, x)) return false;
        t->values[at + f + i] = x;
      }
      if (ac.layouts[a].desc.quantization == AttributeQuantization::kWeights && !weightsInRange(ac.layouts[a], &t->values[at + f]))
        return false;
    }
    t->owner.push_back(v);
  }
  return true;
}

void coarseCornerWedges(const AttributeChannels& ac, const WedgeTable& t, const std::vector<uint32_t>& corners,
                        std::vector<uint32_t>* wedges) {
  wedges->resize(corners.size());
  for (size_t f = 0; f + 2 < corners.size(); f += 3) cornerWedges(ac, t, &corners[f], &(*wedges)[f]);
}

void encodeCornerWedges(RangeEncoder& rc, WedgeModels& m, const AttributeChannels& ac, const WedgeTable& t,
                        const std::vector<uint32_t>& corners, const std::vector<uint32_t>& wedges) {
  for (size_t f = 0; f + 2 < corners.size(); f += 3) {
    uint32_t predicted[3];
    cornerWedges(ac, t, &corners[f], predicted);
    for (int i = 0; i < 3; ++i) {
      const uint32_t n = t.count[corners[f + i]];
      if (n < 2) continue;
      const uint32_t actual = wedges[f + i] - t.first[corners[f + i]], guess = predicted[i] - t.first[corners[f + i]];
      rc.encode(m.cornerPredicted[std::min<uint32_t>(n, 4) - 2], actual != guess);
      if (actual != guess) m.cornerOther.encode(rc, actual < guess ? actual : actual - 1);
    }
  }
}

bool decodeCornerWedges(RangeDecoder& rc, WedgeModels& m, const AttributeChannels& ac, const WedgeTable& t,
                        const std::vector<uint32_t>& corners, std::vector<uint32_t>* wedges) {
  wedges->resize(corners.size());
  for (size_t f = 0; f + 2 < corners.size(); f += 3) {
    uint32_t* out = &(*wedges)[f];
    cornerWedges(ac, t, &corners[f], out);
    for (int i = 0; i < 3; ++i) {
      const uint32_t n = t.count[corners[f + i]];
      if (n < 2 || !rc.decode(m.cornerPredicted[std::min<uint32_t>(n, 4) - 2])) continue;
      uint32_t other;
      if (!m.cornerOther.decode(rc, &other) || other >= n - 1) return false;
      const uint32_t guess = out[i] - t.first[corners[f + i]];
      out[i] = t.first[corners[f + i]] + (other < guess ? other : other + 1);
    }
  }
  return true;
}

}  // namespace wavemesh

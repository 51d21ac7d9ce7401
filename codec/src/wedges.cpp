#include "wedges.h"

#include <algorithm>

#include "bit_length.h"

namespace wavemesh {
namespace {

constexpr int kMaxTuples = 8;       // parent wedge tuples kept as candidates
constexpr int kMaxEnumerated = 64;  // combinations looked at (tuples, corner choices)

enum Kind { kParents = 0, kSameVertex = 1, kPrevious = 2 };

struct Tuple {
  uint32_t w[3];
  uint64_t distance;
};

struct Candidate {
  Kind kind;
  int n;          // wedges averaged (0: the value 0)
  uint32_t w[3];
};

// The parents' wedge tuples, most alike first (stable: mixed-radix order on ties).
int parentTuples(const AttributeChannels& ac, const WedgeTable& t, const Parents& p, Tuple* out) {
  Tuple all[kMaxEnumerated];
  int n = 0;
  uint32_t digit[3] = {0, 0, 0};
  for (;;) {
    Tuple& x = all[n];
    for (int i = 0; i < p.count; ++i) x.w[i] = t.first[p.id[i]] + digit[i];
    x.distance = 0;
    for (int i = 0; i < p.count; ++i)
      for (int k = i + 1; k < p.count; ++k) x.distance += wedgeDistance(ac, t.value(x.w[i]), t.value(x.w[k]));
    if (++n == kMaxEnumerated) break;
    int i = p.count - 1;  // the last parent is the least significant digit
    while (i >= 0 && ++digit[i] == t.count[p.id[i]]) digit[i--] = 0;
    if (i < 0) break;
  }
  std::stable_sort(all, all + n, [](const Tuple& a, const Tuple& b) { return a.distance < b.distance; });
  n = std::min(n, kMaxTuples);
  std::copy(all, all + n, out);
  return n;
}

// Candidates of wedge j of vertex v (its wedges start at `start`): its earlier wedges, the
// latest first, then the parents' tuples, or the previous wedge (or 0) without parents.
int candidates(const Parents& p, const Tuple* tuples, int tupleCount, uint32_t start, uint32_t j, Candidate* out) {
  int n = 0;
  for (uint32_t k = j; k-- > 0 && n < kMaxTuples;) out[n++] = {kSameVertex, 1, {start + k, 0, 0}};
  if (p.count > 0) {
    for (int i = 0; i < tupleCount; ++i) out[n++] = {kParents, p.count, {tuples[i].w[0], tuples[i].w[1], tuples[i].w[2]}};
  } else if (j == 0) {
    out[n++] = start > 0 ? Candidate{kPrevious, 1, {start - 1, 0, 0}} : Candidate{kPrevious, 0, {0, 0, 0}};
  }
  return n;
}

int32_t floorMean(int64_t sum, int n) { return static_cast<int32_t>(sum >= 0 ? sum / n : -((-sum + n - 1) / n)); }

void predict(const WedgeTable& t, const Candidate& c, int firstChannel, int channels, int32_t* out) {
  for (int k = 0; k < channels; ++k) {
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

// Truncated unary index among `n` candidates.
template <class Coder>
void codeIndex(Coder& rc, BitModel* models, int index, int n) {
  for (int i = 0; i + 1 < n; ++i) {
    rc.encode(models[std::min(i, WedgeModels::kCandidateModels - 1)], index > i);
    if (index == i) return;
  }
}
int decodeIndex(RangeDecoder& rc, BitModel* models, int n) {
  int i = 0;
  while (i + 1 < n && rc.decode(models[std::min(i, WedgeModels::kCandidateModels - 1)])) ++i;
  return i;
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

uint64_t residualCost(int32_t r) {
  if (r == 0) return 1;
  const uint32_t mag = r < 0 ? static_cast<uint32_t>(-static_cast<int64_t>(r)) : static_cast<uint32_t>(r);
  return 2 + 2 * static_cast<uint64_t>(bitLength(mag));
}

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
  if (n[0] == 1 && n[1] == 1 && n[2] == 1) {
    for (int i = 0; i < 3; ++i) out[i] = t.first[v[i]];
    return;
  }
  uint32_t digit[3] = {0, 0, 0}, best[3] = {0, 0, 0};
  uint64_t bestDistance = UINT64_MAX;
  for (int tried = 0; tried < kMaxEnumerated; ++tried) {
    uint32_t w[3];
    for (int i = 0; i < 3; ++i) w[i] = t.first[v[i]] + digit[i];
    const uint64_t d = wedgeDistance(ac, t.value(w[0]), t.value(w[1])) + wedgeDistance(ac, t.value(w[1]), t.value(w[2])) +
                       wedgeDistance(ac, t.value(w[2]), t.value(w[0]));
    if (d < bestDistance) bestDistance = d, std::copy(w, w + 3, best);
    int i = 2;
    while (i >= 0 && ++digit[i] == n[i]) digit[i--] = 0;
    if (i < 0) break;
  }
  std::copy(best, best + 3, out);
}

void WedgeModels::init(const AttributeChannels& ac) {
  candidate.assign(2 * ac.layouts.size() * kCandidateModels, BitModel());
  residual.assign(3 * static_cast<size_t>(ac.channels), SIntModel());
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
    (p++)->count = 2;
  }
  for (uint32_t f : centreFace) {
    for (int i = 0; i < 3; ++i) p->id[i] = own(coarse[3 * size_t{f} + i]);
    (p++)->count = 3;
  }
}

void addCopy(WedgeTable* t, uint32_t v, uint32_t target) {
  startVertex(t, v);
  t->first[v] = t->first[target];
  t->count[v] = 0;
}

void encodeVertexWedges(RangeEncoder& rc, WedgeModels& m, const AttributeChannels& ac, WedgeTable* t, uint32_t v,
                        const Parents& p, const int32_t* values, uint32_t n) {
  startVertex(t, v);
  const uint32_t start = t->wedges();
  if (ac.channels > 0) m.count[countContext(*t, p, start)].encode(rc, n - 1);
  Tuple tuples[kMaxTuples];
  const int tupleCount = p.count > 0 ? parentTuples(ac, *t, p, tuples) : 0;
  t->count[v] = n;
  for (uint32_t j = 0; j < n; ++j) {
    Candidate cands[2 * kMaxTuples];
    const int nc = candidates(p, tuples, tupleCount, start, j, cands);
    const int32_t* value = values + size_t{j} * ac.channels;
    for (size_t a = 0; a < ac.layouts.size(); ++a) {
      const int f = ac.first[a], k = ac.layouts[a].channels;
      int best = 0;
      uint64_t bestCost = UINT64_MAX;
      int32_t pred[4];
      for (int c = 0; c < nc; ++c) {
        predict(*t, cands[c], f, k, pred);
        uint64_t cost = static_cast<uint64_t>(c);
        for (int i = 0; i < k; ++i) cost += residualCost(wrapSub(value[f + i], pred[i]));
        if (cost < bestCost) bestCost = cost, best = c;
      }
      codeIndex(rc, candidateModels(m, static_cast<int>(a), j), best, nc);
      predict(*t, cands[best], f, k, pred);
      for (int i = 0; i < k; ++i)
        m.residual[3 * static_cast<size_t>(f + i) + cands[best].kind].encode(rc, wrapSub(value[f + i], pred[i]));
    }
    t->values.insert(t->values.end(), value, value + ac.channels);
    t->owner.push_back(v);
  }
}

bool decodeVertexWedges(RangeDecoder& rc, WedgeModels& m, const AttributeChannels& ac, WedgeTable* t, uint32_t v,
                        const Parents& p, uint64_t maxWedges) {
  startVertex(t, v);
  const uint32_t start = t->wedges();
  uint32_t n = 1;
  if (ac.channels > 0) {
    uint32_t extra;
    if (!m.count[countContext(*t, p, start)].decode(rc, &extra) || extra >= kMaxWedgesPerVertex) return false;
    n = extra + 1;
  }
  if (uint64_t{start} + n > maxWedges) return false;
  Tuple tuples[kMaxTuples];
  const int tupleCount = p.count > 0 ? parentTuples(ac, *t, p, tuples) : 0;
  t->count[v] = n;
  for (uint32_t j = 0; j < n; ++j) {
    Candidate cands[2 * kMaxTuples];
    const int nc = candidates(p, tuples, tupleCount, start, j, cands);
    const size_t at = t->values.size();
    t->values.resize(at + ac.channels);
    for (size_t a = 0; a < ac.layouts.size(); ++a) {
      const int f = ac.first[a], k = ac.layouts[a].channels;
      const int c = decodeIndex(rc, candidateModels(m, static_cast<int>(a), j), nc);
      int32_t pred[4];
      predict(*t, cands[c], f, k, pred);
      for (int i = 0; i < k; ++i) {
        int32_t r;
        if (!decodeResidual(rc, m.residual[3 * static_cast<size_t>(f + i) + cands[c].kind], &r)) return false;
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
      if (!m.cornerOther.decode(rc, &other) || other + 1 >= n) return false;
      const uint32_t guess = out[i] - t.first[corners[f + i]];
      out[i] = t.first[corners[f + i]] + (other < guess ? other : other + 1);
    }
  }
  return true;
}

}  // namespace wavemesh

#include "side_data.h"

#include <algorithm>

#include "entropy.h"
#include "stream_format.h"

namespace wavemesh {
namespace {

struct SideModels {
  UIntModel count;
  UIntModel gap;
  UIntModel distance;
  // Side triangles: the pattern of the repeated corner, the first id as a difference from the
  // previous triangle's, the other id as a difference from the first. (Raw ids cost 3 log2 V
  // bits a triangle; CAD exports have hundreds of degenerate slivers, along strips.)
  BitModel pattern[3];
  SIntModel first;
  SIntModel second;
};

// A side triangle (a, a, b), (a, b, b), (a, b, a) or (a, a, a): pattern 0, 1, 2 or 3.
int sidePattern(const uint32_t* t) {
  if (t[0] == t[1]) return t[1] == t[2] ? 3 : 0;
  return t[1] == t[2] ? 1 : 2;
}

}  // namespace

std::vector<uint8_t> encodeSideData(const SideData& side, int bits) {
  std::vector<uint8_t> out;
  RangeEncoder rc(&out);
  SideModels m;
  m.count.encode(rc, static_cast<uint32_t>(side.mergeCopy.size()));
  uint32_t prev = 0;
  for (size_t i = 0; i < side.mergeCopy.size(); ++i) {
    m.gap.encode(rc, side.mergeCopy[i] - prev);
    m.distance.encode(rc, side.mergeCopy[i] - 1 - side.mergeTarget[i]);
    prev = side.mergeCopy[i] + 1;
  }
  const uint32_t extras = static_cast<uint32_t>(side.extraPositions.size() / 3);
  m.count.encode(rc, extras);
  for (int32_t q : side.extraPositions) rc.encodeRawBits(static_cast<uint32_t>(q), bits);
  m.count.encode(rc, static_cast<uint32_t>(side.sideTriangles.size() / 3));
  uint32_t outputVertices = 0;
  for (uint32_t v : side.sideTriangles) outputVertices = std::max(outputVertices, v + 1);
  m.count.encode(rc, outputVertices);
  int64_t previous = 0;
  for (size_t t = 0; t < side.sideTriangles.size(); t += 3) {
    const uint32_t* tri = &side.sideTriangles[t];
    const int pattern = sidePattern(tri);
    rc.encode(m.pattern[0], pattern >> 1);
    rc.encode(m.pattern[1 + (pattern >> 1)], pattern & 1);
    const uint32_t a = tri[0], b = pattern == 0 ? tri[2] : tri[1];  // b unused for pattern 3
    m.first.encode(rc, static_cast<int32_t>(int64_t{a} - previous));
    if (pattern != 3) m.second.encode(rc, static_cast<int32_t>(int64_t{b} - a));
    previous = a;
  }
  rc.finish();
  return out;
}

bool decodeSideData(const uint8_t* data, size_t size, uint32_t decodedVertices, uint32_t maxTriangles, int bits,
                    SideData* side) {
  RangeDecoder rc(data, size);
  SideModels m;
  *side = SideData();
  const uint64_t maxDecisions = (uint64_t{size} + 16) * 8 * kDecisionsPerBit;
  uint32_t merges;
  if (!m.count.decode(rc, &merges) || merges > decodedVertices || merges > maxDecisions) return false;
  uint32_t prev = 0;
  for (uint32_t i = 0; i < merges; ++i) {
    uint32_t gap, dist;
    if (!m.gap.decode(rc, &gap) || !m.distance.decode(rc, &dist)) return false;
    const uint64_t copy = uint64_t{prev} + gap;
    if (copy >= decodedVertices || dist >= copy) return false;
    const uint32_t target = static_cast<uint32_t>(copy - 1 - dist);
    // Copies are increasing: the target is a copy iff it is among those already read.
    if (std::binary_search(side->mergeCopy.begin(), side->mergeCopy.end(), target)) return false;
    side->mergeCopy.push_back(static_cast<uint32_t>(copy));
    side->mergeTarget.push_back(target);
    prev = static_cast<uint32_t>(copy) + 1;
  }
  uint32_t extras;
  if (!m.count.decode(rc, &extras) || extras > kMaxVertices) return false;
  // Each extra vertex costs 3 * bits raw bits: bound the count by the bytes present.
  if (uint64_t{extras} * 3 * static_cast<uint64_t>(bits) > uint64_t{size} * 8 + 64) return false;
  for (uint64_t i = 0; i < uint64_t{extras} * 3; ++i) side->extraPositions.push_back(static_cast<int32_t>(rc.decodeRawBits(bits)));
  uint32_t triangles, outputVertices;
  if (!m.count.decode(rc, &triangles) || !m.count.decode(rc, &outputVertices)) return false;
  const uint64_t available = uint64_t{decodedVertices} - merges + extras;
  if (outputVertices > available || triangles > maxTriangles) return false;
  // Each side triangle costs at least two modelled decisions.
  if (triangles > 0 && (outputVertices == 0 || uint64_t{triangles} * 2 > maxDecisions)) return false;
  int64_t previous = 0;
  for (uint32_t t = 0; t < triangles; ++t) {
    const int high = rc.decode(m.pattern[0]);
    const int pattern = 2 * high + rc.decode(m.pattern[1 + high]);
    int32_t da, db = 0;
    if (!m.first.decode(rc, &da)) return false;
    if (pattern != 3 && !m.second.decode(rc, &db)) return false;
    const int64_t a = previous + da, b = a + db;
    if (a < 0 || a >= outputVertices || b < 0 || b >= outputVertices) return false;
    const uint32_t ua = static_cast<uint32_t>(a), ub = static_cast<uint32_t>(b);
    const uint32_t tri[4][3] = {{ua, ua, ub}, {ua, ub, ub}, {ua, ub, ua}, {ua, ua, ua}};
    side->sideTriangles.insert(side->sideTriangles.end(), tri[pattern], tri[pattern] + 3);
    previous = a;
  }
  return true;
}

void applySideData(const SideData& side, std::vector<int32_t>* positions, std::vector<uint32_t>* triangles) {
  if (side.mergeCopy.empty() && side.extraPositions.empty() && side.sideTriangles.empty()) return;
  const uint32_t decoded = static_cast<uint32_t>(positions->size() / 3);
  std::vector<uint32_t> remap(decoded);
  std::vector<uint8_t> isCopy(decoded, 0);
  for (uint32_t c : side.mergeCopy) isCopy[c] = 1;
  uint32_t next = 0;
  for (uint32_t v = 0; v < decoded; ++v) {
    if (isCopy[v]) continue;
    remap[v] = next;
    for (int ax = 0; ax < 3; ++ax) (*positions)[3 * next + ax] = (*positions)[3 * v + ax];
    ++next;
  }
  for (size_t i = 0; i < side.mergeCopy.size(); ++i) remap[side.mergeCopy[i]] = remap[side.mergeTarget[i]];
  positions->resize(size_t{next} * 3);
  positions->insert(positions->end(), side.extraPositions.begin(), side.extraPositions.end());
  for (uint32_t& v : *triangles) v = remap[v];
  triangles->insert(triangles->end(), side.sideTriangles.begin(), side.sideTriangles.end());
}

}  // namespace wavemesh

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
};

int bitsFor(uint32_t n) {  // bits to code a value below n
  int b = 0;
  while (b < 32 && (uint64_t{1} << b) < n) ++b;
  return b;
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
  const int idBits = bitsFor(outputVertices);
  for (uint32_t v : side.sideTriangles) rc.encodeRawBits(v, idBits);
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
  const int idBits = bitsFor(outputVertices);
  if (triangles > 0 && (outputVertices == 0 || uint64_t{triangles} * 3 * static_cast<uint64_t>(idBits) > uint64_t{size} * 8 + 64)) return false;
  for (uint64_t i = 0; i < uint64_t{triangles} * 3; ++i) {
    const uint32_t v = rc.decodeRawBits(idBits);
    if (v >= outputVertices) return false;
    side->sideTriangles.push_back(v);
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

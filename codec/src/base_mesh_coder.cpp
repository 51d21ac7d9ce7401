#include "base_mesh_coder.h"

#include "entropy.h"

namespace wavemesh {

namespace {
struct BaseConnectivityModels {
  BitModel isNew[2];  // context: was the previous corner new?
  UIntModel distance;
};
struct BaseGeometryModels {
  SIntModel delta[3];
};
}  // namespace

std::vector<uint8_t> encodeBaseConnectivity(const std::vector<uint32_t>& tris) {
  std::vector<uint8_t> out;
  RangeEncoder rc(&out);
  BaseConnectivityModels m;
  uint32_t nextNew = 0;
  int prevNew = 1;
  for (uint32_t v : tris) {
    const int fresh = v == nextNew;
    rc.encode(m.isNew[prevNew], fresh);
    if (fresh) {
      ++nextNew;
    } else {
      m.distance.encode(rc, nextNew - 1 - v);
    }
    prevNew = fresh;
  }
  rc.finish();
  return out;
}

bool decodeBaseConnectivity(const uint8_t* data, size_t size, uint32_t vertexCount,
                            uint32_t triangleCount, std::vector<uint32_t>* tris) {
  // Every corner costs at least one modelled decision, and a decision at least 1/1000 bit
  // (the models never go beyond 65488/65536): a count the bytes cannot hold is corrupt.
  if (uint64_t{triangleCount} * 3 > (uint64_t{size} + 16) * 8 * kDecisionsPerBit) return false;
  RangeDecoder rc(data, size);
  BaseConnectivityModels m;
  tris->clear();
  tris->reserve(size_t{triangleCount} * 3);
  uint32_t nextNew = 0;
  int prevNew = 1;
  for (size_t i = 0; i < size_t{triangleCount} * 3; ++i) {
    const int fresh = rc.decode(m.isNew[prevNew]);
    uint32_t v;
    if (fresh) {
      if (nextNew >= vertexCount) return false;
      v = nextNew++;
    } else {
      uint32_t d;
      if (!m.distance.decode(rc, &d) || d >= nextNew) return false;
      v = nextNew - 1 - d;
    }
    tris->push_back(v);
    prevNew = fresh;
  }
  return nextNew == vertexCount;
}

std::vector<uint8_t> encodeBaseGeometry(const std::vector<int32_t>& positions) {
  std::vector<uint8_t> out;
  RangeEncoder rc(&out);
  BaseGeometryModels m;
  int32_t prev[3] = {0, 0, 0};
  for (size_t i = 0; i < positions.size(); ++i) {
    const int ax = static_cast<int>(i % 3);
    m.delta[ax].encode(rc, positions[i] - prev[ax]);
    prev[ax] = positions[i];
  }
  rc.finish();
  return out;
}

bool decodeBaseGeometry(const uint8_t* data, size_t size, uint32_t vertexCount, int bits,
                        std::vector<int32_t>* positions) {
  if (uint64_t{vertexCount} * 3 > (uint64_t{size} + 16) * 8 * kDecisionsPerBit) return false;
  RangeDecoder rc(data, size);
  BaseGeometryModels m;
  const int64_t maxq = (int64_t{1} << bits) - 1;
  positions->clear();
  positions->reserve(size_t{vertexCount} * 3);
  int32_t prev[3] = {0, 0, 0};
  for (size_t i = 0; i < size_t{vertexCount} * 3; ++i) {
    const int ax = static_cast<int>(i % 3);
    int32_t d;
    if (!m.delta[ax].decode(rc, &d)) return false;
    const int64_t v = int64_t{prev[ax]} + d;
    if (v < 0 || v > maxq) return false;
    prev[ax] = static_cast<int32_t>(v);
    positions->push_back(prev[ax]);
  }
  return true;
}

}  // namespace wavemesh

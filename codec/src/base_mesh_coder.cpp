#include "base_mesh_coder.h"

#include "edge_map.h"
#include "entropy.h"

namespace wavemesh {

namespace {
struct BaseConnectivityModels {
  BitModel cached;    // 1: the corners use the recent-vertex list (RecentVertices)
  BitModel isNew[3][2];  // context: [corner in its triangle (0 without the list)][was the previous corner new?]
  BitModel hit[3];    // with the list: the vertex is in it
  UIntModel slot[3];  // with the list: its place in it
  UIntModel distance;
};

// The vertices of the last corners, most recent first, each once, at most kSize: a corner
// of a large base mostly repeats a vertex of the last few triangles, which a place in this
// list codes in 2 or 3 bits instead of a distance of log2 V.
class RecentVertices {
 public:
  static constexpr int kSize = 8;
  int find(uint32_t v) const {
    for (int i = 0; i < count_; ++i)
      if (ids_[i] == v) return i;
    return -1;
  }
  int size() const { return count_; }
  uint32_t at(int i) const { return ids_[i]; }
  // v becomes the most recent.
  void use(uint32_t v) {
    int i = find(v);
    if (i < 0) i = count_ < kSize ? count_++ : kSize - 1;
    for (; i > 0; --i) ids_[i] = ids_[i - 1];
    ids_[0] = v;
  }

 private:
  uint32_t ids_[kSize] = {};
  int count_ = 0;
};
struct BaseGeometryModels {
  BitModel raw;        // 1: every coordinate in `bits` raw bits (a small base: models that
                       // have not learned cost more than the bits themselves)
  BitModel predicted;  // 1: from the base triangles (BasePredictions), 0: from the previous vertex
  SIntModel delta[3];
};

// The prediction of every base vertex from the triangle where it first appears, in the
// order the decoder meets them: from the two known corners of that triangle, the
// parallelogram across their edge when an earlier triangle holds the edge (else their
// midpoint); from one known corner, that corner; from none, the previous vertex. A large
// base (a mesh the pyramid could hardly simplify, like many CAD parts) then costs like a
// single-rate mesh instead of like raw coordinates. `decoded` gives the positions known so
// far; call next() once per vertex, in order, each after the previous one is decoded. With
// `fromTriangles` false every prediction is the previous vertex. Encoder and decoder both
// predict through this class.
class BasePredictions {
 public:
  BasePredictions(bool fromTriangles, const std::vector<uint32_t>& tris, uint32_t vertexCount,
                  const std::vector<int32_t>& decoded)
      : pos_(decoded) {
    if (fromTriangles) corners_ = baseCorners(tris, vertexCount);
  }

  // The prediction of vertex `v` (the next new one), 3 coordinates.
  void next(uint32_t v, int64_t* out) const {
    const BaseCorners* c = v < corners_.size() ? &corners_[v] : nullptr;
    if (c && c->knowA && c->knowB) {
      for (int ax = 0; ax < 3; ++ax) {
        const int64_t pa = pos_[3 * size_t{c->a} + ax], pb = pos_[3 * size_t{c->b} + ax];
        out[ax] = c->hasOpposite ? pa + pb - pos_[3 * size_t{c->opposite} + ax] : (pa + pb) >> 1;
      }
    } else if (c && (c->knowA || c->knowB)) {
      const uint32_t k = c->knowA ? c->a : c->b;
      for (int ax = 0; ax < 3; ++ax) out[ax] = pos_[3 * size_t{k} + ax];
    } else {
      for (int ax = 0; ax < 3; ++ax) out[ax] = v == 0 ? 0 : pos_[3 * size_t{v - 1} + ax];
    }
  }

 private:
  const std::vector<int32_t>& pos_;
  std::vector<BaseCorners> corners_;  // empty: every prediction from the previous vertex
};
}  // namespace

std::vector<BaseCorners> baseCorners(const std::vector<uint32_t>& tris, uint32_t vertexCount) {
  std::vector<BaseCorners> out(vertexCount);
  EdgeMap third(tris.size() / 2);  // edge -> the opposite corner of the first triangle holding it
  uint32_t nextNew = 0;
  for (size_t t = 0; t + 2 < tris.size(); t += 3) {
    const uint32_t* f = &tris[t];
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = f[k];
      if (v != nextNew || v >= vertexCount) continue;  // not a first appearance
      ++nextNew;
      BaseCorners& c = out[v];
      c.a = f[(k + 1) % 3], c.b = f[(k + 2) % 3];
      c.knowA = c.a < v, c.knowB = c.b < v;
      if (c.knowA && c.knowB) {
        // The triangles before this one: this one's edges enter the map after it.
        if (const uint32_t* x = third.find(edgeKey(c.a, c.b))) c.hasOpposite = true, c.opposite = *x;
      }
    }
    for (int i = 0; i < 3; ++i) {
      const uint64_t key = edgeKey(f[i], f[(i + 1) % 3]);
      if (!third.contains(key)) third.set(key, f[(i + 2) % 3]);  // the first triangle wins
    }
  }
  return out;
}

namespace {
std::vector<uint8_t> encodeBaseConnectivityAs(bool cached, const std::vector<uint32_t>& tris) {
  std::vector<uint8_t> out;
  RangeEncoder rc(&out);
  BaseConnectivityModels m;
  rc.encode(m.cached, cached);
  RecentVertices recent;
  uint32_t nextNew = 0;
  int prevNew = 1;
  for (size_t c = 0; c < tris.size(); ++c) {
    const uint32_t v = tris[c];
    const int k = cached ? static_cast<int>(c % 3) : 0;
    const int fresh = v == nextNew;
    rc.encode(m.isNew[k][prevNew], fresh);
    if (fresh) {
      ++nextNew;
    } else {
      const int place = cached ? recent.find(v) : -1;
      if (cached) rc.encode(m.hit[k], place >= 0);
      if (place >= 0) {
        m.slot[k].encode(rc, static_cast<uint32_t>(place));
      } else {
        m.distance.encode(rc, nextNew - 1 - v);
      }
    }
    if (cached) recent.use(v);
    prevNew = fresh;
  }
  rc.finish();
  return out;
}
}  // namespace

std::vector<uint8_t> encodeBaseConnectivity(const std::vector<uint32_t>& tris) {
  std::vector<uint8_t> plain = encodeBaseConnectivityAs(false, tris);
  std::vector<uint8_t> cached = encodeBaseConnectivityAs(true, tris);
  return cached.size() < plain.size() ? cached : plain;
}

bool decodeBaseConnectivity(const uint8_t* data, size_t size, uint32_t vertexCount,
                            uint32_t triangleCount, std::vector<uint32_t>* tris) {
  // Every corner costs at least one modelled decision, and a decision at least 1/1000 bit
  // (the models never go beyond 65488/65536): a count the bytes cannot hold is corrupt.
  if (uint64_t{triangleCount} * 3 + 1 > (uint64_t{size} + 16) * 8 * kDecisionsPerBit) return false;
  RangeDecoder rc(data, size);
  BaseConnectivityModels m;
  tris->clear();
  tris->reserve(size_t{triangleCount} * 3);
  const bool cached = rc.decode(m.cached) != 0;
  RecentVertices recent;
  uint32_t nextNew = 0;
  int prevNew = 1;
  for (size_t c = 0; c < size_t{triangleCount} * 3; ++c) {
    const int k = cached ? static_cast<int>(c % 3) : 0;
    const int fresh = rc.decode(m.isNew[k][prevNew]);
    uint32_t v;
    if (fresh) {
      if (nextNew >= vertexCount) return false;
      v = nextNew++;
    } else if (cached && rc.decode(m.hit[k])) {
      uint32_t place;
      if (!m.slot[k].decode(rc, &place) || place >= static_cast<uint32_t>(recent.size())) return false;
      v = recent.at(static_cast<int>(place));
    } else {
      uint32_t d;
      if (!m.distance.decode(rc, &d) || d >= nextNew) return false;
      v = nextNew - 1 - d;
    }
    tris->push_back(v);
    if (cached) recent.use(v);
    prevNew = fresh;
  }
  return nextNew == vertexCount;
}

namespace {
// `predicted` as the BaseGeometryModels flag; `raw` codes every coordinate in `bits` raw bits.
std::vector<uint8_t> encodeBaseGeometryAs(bool raw, bool predicted, const std::vector<int32_t>& positions,
                                          const std::vector<uint32_t>& tris, int bits) {
  std::vector<uint8_t> out;
  RangeEncoder rc(&out);
  BaseGeometryModels m;
  rc.encode(m.raw, raw);
  if (raw) {
    for (int32_t x : positions) rc.encodeRawBits(static_cast<uint32_t>(x), bits);
    rc.finish();
    return out;
  }
  rc.encode(m.predicted, predicted);
  const uint32_t vertices = static_cast<uint32_t>(positions.size() / 3);
  BasePredictions predictions(predicted, tris, vertices, positions);
  for (uint32_t v = 0; v < vertices; ++v) {
    int64_t pred[3];
    predictions.next(v, pred);
    for (int ax = 0; ax < 3; ++ax) m.delta[ax].encode(rc, static_cast<int32_t>(positions[3 * size_t{v} + ax] - pred[ax]));
  }
  rc.finish();
  return out;
}
}  // namespace

std::vector<uint8_t> encodeBaseGeometry(const std::vector<int32_t>& positions, const std::vector<uint32_t>& tris, int bits) {
  // From the previous vertex, from the triangles, raw: the first of the shortest (4.2).
  struct Coding {
    bool raw, predicted;
  };
  std::vector<uint8_t> best;
  for (const Coding c : {Coding{false, false}, Coding{false, true}, Coding{true, false}}) {
    std::vector<uint8_t> bytes = encodeBaseGeometryAs(c.raw, c.predicted, positions, tris, bits);
    if (best.empty() || bytes.size() < best.size()) best.swap(bytes);
  }
  return best;
}

bool decodeBaseGeometry(const uint8_t* data, size_t size, uint32_t vertexCount, int bits,
                        const std::vector<uint32_t>& tris, std::vector<int32_t>* positions) {
  if (uint64_t{vertexCount} * 3 + 2 > (uint64_t{size} + 16) * 8 * kDecisionsPerBit) return false;
  RangeDecoder rc(data, size);
  BaseGeometryModels m;
  const int64_t maxq = (int64_t{1} << bits) - 1;
  positions->clear();
  positions->reserve(size_t{vertexCount} * 3);
  if (rc.decode(m.raw)) {  // each value below 2^bits: on the grid
    for (size_t i = 0; i < size_t{vertexCount} * 3; ++i) positions->push_back(static_cast<int32_t>(rc.decodeRawBits(bits)));
    return true;
  }
  const bool predicted = rc.decode(m.predicted) != 0;
  BasePredictions predictions(predicted, tris, vertexCount, *positions);
  for (uint32_t v = 0; v < vertexCount; ++v) {
    int64_t pred[3];
    predictions.next(v, pred);
    for (int ax = 0; ax < 3; ++ax) {
      int32_t d;
      if (!m.delta[ax].decode(rc, &d)) return false;
      const int64_t x = pred[ax] + d;
      if (x < 0 || x > maxq) return false;
      positions->push_back(static_cast<int32_t>(x));
    }
  }
  return true;
}

}  // namespace wavemesh

// Shared by the libFuzzer targets of this folder: a cursor over the fuzzer's bytes, a
// failure that libFuzzer reports (abort with a message), the repair of a stream's CRC-32C
// checks (so that mutated streams reach the decoding behind them) and checks of decoded
// attributes that lossless_check.h does not make.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "wavemesh/wavemesh.h"

namespace wavemesh_fuzz {

// Reads fixed-size values from the front of the input; past the end every value is 0.
class Bytes {
 public:
  Bytes(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  uint8_t u8() { return pos_ < size_ ? data_[pos_++] : 0; }
  uint16_t u16() { return static_cast<uint16_t>(u8() | u8() << 8); }
  uint32_t u32() { return u16() | static_cast<uint32_t>(u16()) << 16; }
  const uint8_t* rest() const { return data_ + pos_; }
  size_t left() const { return size_ - pos_; }
  void skip(size_t n) { pos_ += n < left() ? n : left(); }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

// A broken promise of the code under test: libFuzzer records the input as a crash.
[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "FINDING: %s\n", what.c_str());
  std::abort();
}

// CRC-32C (Castagnoli, reflected polynomial 0x82F63B78, spec/bitstream.md 2.6), continued
// from `crc` as the codec continues it: crc32c(crc32c(0, a), b) is the CRC of a then b.
inline uint32_t crc32c(uint32_t crc, const uint8_t* data, size_t size) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? (c >> 1) ^ 0x82F63B78u : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (size_t i = 0; i < size; ++i) crc = table[(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

// Rewrites the checks of a (mutated) Wavemesh stream so that they match its bytes: the
// stream id (CRC-32C of every complete chunk without its check), the header check and each
// complete chunk's check (CRC-32C of the stream id and the level, u32 little-endian, then
// the chunk's bytes). Walks the header as spec/bitstream.md 2.2 lays it out, without
// validating anything else; a header it cannot walk (truncated, over-long varint) is left
// as it is. Without this the decoder behind the checks is out of the fuzzer's reach: a
// mutation inside a chunk would almost always be caught by its CRC.
inline void repairChecks(std::vector<uint8_t>* stream) {
  uint8_t* d = stream->data();
  const size_t n = stream->size();
  size_t pos = 0;
  bool ok = true;
  auto need = [&](size_t k) {
    if (!ok || n - pos < k) ok = false;
    return ok;
  };
  auto u8 = [&]() -> uint8_t { return need(1) ? d[pos++] : 0; };
  auto varint = [&]() -> uint64_t {
    uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (!need(1)) return 0;
      const uint8_t b = d[pos++];
      v |= static_cast<uint64_t>(b & 0x7F) << shift;
      if ((b & 0x80) == 0) return v;
    }
    ok = false;
    return 0;
  };
  if (!need(4 + 3 + 16)) return;
  pos += 4 + 3 + 16;  // magic, version, position bits, flags, origin, step
  varint();           // full vertices
  varint();           // full triangles
  const uint64_t levels = varint();
  if (!ok || levels > 64) return;
  std::vector<uint64_t> chunkBytes;
  for (uint64_t k = 0; k < levels && ok; ++k) {
    chunkBytes.push_back(varint());
    varint(), varint(), varint();  // vertices, triangles, output vertices
  }
  const uint64_t attributes = varint();
  if (!ok || attributes > 64) return;
  for (uint64_t a = 0; a < attributes && ok; ++a) {
    varint();  // id
    u8();      // component type
    const int components = u8() & 0x7F;
    const uint8_t quantization = u8();
    u8();  // bits
    if (quantization == 1) pos += need(4 * (std::min(components, 4) + 1)) ? 4 * (std::min(components, 4) + 1) : 0;
  }
  if (!need(8)) return;
  const size_t idAt = pos, headerEnd = pos + 8;
  // The complete chunks.
  std::vector<std::pair<size_t, size_t>> chunks;  // offset, size with the check
  size_t at = headerEnd;
  for (uint64_t bytes : chunkBytes) {
    if (bytes <= 4 || bytes > n - at) break;
    chunks.emplace_back(at, static_cast<size_t>(bytes));
    at += static_cast<size_t>(bytes);
  }
  uint32_t id = 0;
  for (const auto& c : chunks) id = crc32c(id, d + c.first, c.second - 4);
  auto putU32 = [&](size_t p, uint32_t v) {
    for (int i = 0; i < 4; ++i) d[p + i] = static_cast<uint8_t>(v >> (8 * i));
  };
  putU32(idAt, id);
  putU32(idAt + 4, crc32c(0, d, idAt + 4));
  for (size_t k = 0; k < chunks.size(); ++k) {
    uint8_t prefix[8];
    for (int i = 0; i < 4; ++i) {
      prefix[i] = static_cast<uint8_t>(id >> (8 * i));
      prefix[4 + i] = static_cast<uint8_t>(k >> (8 * i));
    }
    putU32(chunks[k].first + chunks[k].second - 4,
           crc32c(crc32c(0, prefix, 8), d + chunks[k].first, chunks[k].second - 4));
  }
}

inline float floatAt(const std::vector<uint8_t>& data, size_t index) {
  float x;
  std::memcpy(&x, data.data() + 4 * index, 4);
  return x;
}

// Empty when every attribute of `decoded` is well formed: a known component type, 1 to 4
// components, a quantization and bits the spec allows for it (spec/bitstream.md 2.2, 8.1),
// ids distinct, one value per vertex, and values the dequantization can give: grid values
// finite, octahedral ones finite unit vectors (and a 4th component of +1 or -1), weights in
// [0, 1] summing to 1 up to float rounding.
inline std::string attributeProblem(const wavemesh::DecodedMesh& decoded) {
  using Q = wavemesh::AttributeQuantization;
  const size_t n = decoded.mesh.vertexCount();
  const auto& attributes = decoded.mesh.attributes;
  for (size_t k = 0; k < attributes.size(); ++k) {
    const wavemesh::VertexAttribute& a = attributes[k];
    const std::string name = "attribute " + std::to_string(k) + " (id " + std::to_string(a.id) + ")";
    const uint16_t t = a.component_type;
    if (t != wavemesh::kInt8 && t != wavemesh::kUint8 && t != wavemesh::kInt16 && t != wavemesh::kUint16 &&
        t != wavemesh::kUint32 && t != wavemesh::kFloat32)
      return name + ": unknown component type " + std::to_string(t);
    if (a.components < 1 || a.components > 4) return name + ": " + std::to_string(a.components) + " components";
    for (size_t o = 0; o < k; ++o)
      if (attributes[o].id == a.id) return name + ": the id of attribute " + std::to_string(o);
    const bool isFloat = t == wavemesh::kFloat32;
    switch (a.quantization) {
      case Q::kExact:
        if (a.bits != 0) return name + ": exact with bits";
        break;
      case Q::kGrid:
        if (!isFloat || a.bits < 1 || a.bits > 24) return name + ": impossible grid record";
        break;
      case Q::kOctahedral:
        if (!isFloat || a.components < 3 || a.bits < 2 || a.bits > 16) return name + ": impossible octahedral record";
        break;
      case Q::kWeights:
        if (!isFloat || a.components < 2 || a.bits < 2 || a.bits > 16) return name + ": impossible weights record";
        break;
      default:
        return name + ": unknown quantization " + std::to_string(static_cast<int>(a.quantization));
    }
    const size_t size = (t == wavemesh::kFloat32 || t == wavemesh::kUint32 ? 4 : t >= wavemesh::kInt16 ? 2 : 1);
    if (a.data.size() != n * a.components * size)
      return name + ": " + std::to_string(a.data.size()) + " bytes for " + std::to_string(n) + " vertices";
    for (size_t v = 0; v < n && a.quantization != Q::kExact; ++v) {
      const std::string where = name + ", vertex " + std::to_string(v);
      if (a.quantization == Q::kGrid) {
        for (int c = 0; c < a.components; ++c)
          if (!std::isfinite(floatAt(a.data, v * a.components + c))) return where + ": a grid value that is not finite";
      } else if (a.quantization == Q::kOctahedral) {
        double len = 0;
        for (int c = 0; c < 3; ++c) {
          const double x = floatAt(a.data, v * a.components + c);
          len += x * x;
        }
        if (!(std::fabs(len - 1) <= 1e-5)) return where + ": a normal of squared length " + std::to_string(len);
        if (a.components == 4) {
          const float w = floatAt(a.data, v * 4 + 3);
          if (w != 1.0f && w != -1.0f) return where + ": a tangent's w of " + std::to_string(w);
        }
      } else {
        double sum = 0;
        for (int c = 0; c < a.components; ++c) {
          const double w = floatAt(a.data, v * a.components + c);
          if (!(w >= 0 && w <= 1)) return where + ": a weight of " + std::to_string(w);
          sum += w;
        }
        if (!(std::fabs(sum - 1) <= 1e-5)) return where + ": weights summing to " + std::to_string(sum);
      }
    }
  }
  return "";
}

// Empty when `coarse` (a level) and `fine` (a finer level of the same stream) agree as
// wavemesh.h promises: vertex i of a level is vertex i of every finer level, its grid and
// float positions and every attribute's bytes; and the same attribute records.
inline std::string prefixProblem(const wavemesh::DecodedMesh& coarse, const wavemesh::DecodedMesh& fine) {
  const size_t n = coarse.mesh.vertexCount();
  if (n > fine.mesh.vertexCount())
    return "level " + std::to_string(coarse.level) + " has " + std::to_string(n) + " vertices, finer level " +
           std::to_string(fine.level) + " " + std::to_string(fine.mesh.vertexCount());
  if (coarse.grid_positions.size() != 3 * n || fine.grid_positions.size() < 3 * n) return "grid positions missing";
  if (n > 0 && (std::memcmp(coarse.grid_positions.data(), fine.grid_positions.data(), 3 * n * sizeof(uint32_t)) != 0 ||
                std::memcmp(coarse.mesh.positions.data(), fine.mesh.positions.data(), 3 * n * sizeof(float)) != 0))
    return "a vertex of level " + std::to_string(coarse.level) + " moves at level " + std::to_string(fine.level);
  if (coarse.mesh.attributes.size() != fine.mesh.attributes.size()) return "levels with different attribute counts";
  for (size_t k = 0; k < coarse.mesh.attributes.size(); ++k) {
    const wavemesh::VertexAttribute &a = coarse.mesh.attributes[k], &b = fine.mesh.attributes[k];
    if (a.id != b.id || a.component_type != b.component_type || a.components != b.components ||
        a.normalized != b.normalized || a.quantization != b.quantization || a.bits != b.bits)
      return "attribute " + std::to_string(k) + " is described differently at two levels";
    if (a.data.size() > b.data.size() || (!a.data.empty() && std::memcmp(a.data.data(), b.data.data(), a.data.size()) != 0))
      return "attribute " + std::to_string(k) + " of a vertex of level " + std::to_string(coarse.level) +
             " changes at level " + std::to_string(fine.level);
  }
  return "";
}

}  // namespace wavemesh_fuzz

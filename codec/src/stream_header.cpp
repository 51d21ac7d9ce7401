#include "stream_header.h"

#include <cmath>
#include <string>

#include "byte_io.h"
#include "crc32c.h"
#include "stream_format.h"

namespace wavemesh {

void writeHeader(const StreamHeader& h, std::vector<uint8_t>* out) {
  const size_t start = out->size();
  ByteWriter w(out);
  for (uint8_t b : kMagic) w.u8(b);
  w.u8(kVersion);
  w.u8(static_cast<uint8_t>(h.grid.bits));
  w.u8(0);  // flags, reserved
  for (float o : h.grid.origin) w.f32(o);
  w.f32(h.grid.step);
  w.varint(h.fullVertices);
  w.varint(h.fullTriangles);
  w.varint(h.levels.size());
  for (const LevelEntry& l : h.levels) {
    w.varint(l.chunkBytes);
    w.varint(l.vertices);
    w.varint(l.triangles);
    w.varint(l.outputVertices);
  }
  writeAttributeLayouts(h.attributes, &w);
  w.u32(h.streamId);
  w.u32(crc32c(0, out->data() + start, out->size() - start));
}

uint32_t chunkCheck(uint32_t streamId, uint32_t level, const uint8_t* data, size_t size) {
  uint8_t prefix[8];
  for (int i = 0; i < 4; ++i) {
    prefix[i] = static_cast<uint8_t>(streamId >> (8 * i));
    prefix[4 + i] = static_cast<uint8_t>(level >> (8 * i));
  }
  return crc32c(crc32c(0, prefix, 8), data, size);
}

bool chunkCheckOk(uint32_t streamId, uint32_t level, const uint8_t* data, size_t size) {
  if (size < kCheckBytes) return false;
  ByteReader r(data + size - kCheckBytes, kCheckBytes);
  return r.u32() == chunkCheck(streamId, level, data, size - kCheckBytes);
}

Status parseHeader(const uint8_t* data, size_t size, StreamHeader* h, size_t* headerBytes) {
  ByteReader r(data, size);
  auto truncated = [&r] {
    return r.malformed() ? Status::Error(StatusCode::kCorrupt, "corrupt header: over-long varint")
                         : Status::Error(StatusCode::kTruncated, "stream ends inside its header");
  };
  auto corrupt = [](const std::string& what) { return Status::Error(StatusCode::kCorrupt, "corrupt header: " + what); };
  for (size_t i = 0; i < 4; ++i) {
    const uint8_t b = r.u8();
    if (!r.ok()) return truncated();
    if (b != kMagic[i]) return Status::Error(StatusCode::kBadHeader, "not a Wavemesh stream (bad magic)");
  }
  const uint8_t version = r.u8();
  if (!r.ok()) return truncated();
  if (version != kVersion)
    return Status::Error(StatusCode::kUnsupportedVersion,
                         "unsupported Wavemesh stream version " + std::to_string(version) + " (this decoder reads version " +
                             std::to_string(kVersion) + ")");
  const int bits = r.u8();
  const uint8_t flags = r.u8();
  for (float& o : h->grid.origin) o = r.f32();
  h->grid.step = r.f32();
  h->grid.bits = bits;
  h->fullVertices = static_cast<uint32_t>(std::min<uint64_t>(r.varint(), UINT32_MAX));
  const uint64_t fullVertices = h->fullVertices;
  const uint64_t fullTriangles = r.varint();
  const uint64_t levelCount = r.varint();
  if (!r.ok()) return truncated();
  if (bits < 8 || bits > 24) return corrupt("position bits " + std::to_string(bits) + " outside 8..24");
  if (flags != 0) return corrupt("unknown flags");
  for (float o : h->grid.origin)
    if (!std::isfinite(o)) return corrupt("grid origin is not finite");
  if (!std::isfinite(h->grid.step) || h->grid.step < 0) return corrupt("grid step is not a finite non-negative number");
  for (float o : h->grid.origin)  // the far corner of the grid must be finite too
    if (!std::isfinite(o + static_cast<float>((1u << bits) - 1) * h->grid.step)) return corrupt("grid extends beyond float range");
  if (fullVertices > kMaxVertices || fullTriangles > kMaxTriangles) return corrupt("mesh larger than the decoder limits");
  if (levelCount < 1 || levelCount > kMaxLevels) return corrupt("level count " + std::to_string(levelCount));
  h->fullTriangles = static_cast<uint32_t>(fullTriangles);
  h->levels.assign(levelCount, LevelEntry());
  for (uint64_t k = 0; k < levelCount; ++k) {
    const uint64_t bytes = r.varint(), v = r.varint(), t = r.varint(), o = r.varint();
    if (!r.ok()) return truncated();
    if (v > kMaxVertices || t > kMaxTriangles || o > kMaxVertices) return corrupt("level larger than the decoder limits");
    if (bytes <= kCheckBytes || bytes > (uint64_t{1} << 40)) return corrupt("level " + std::to_string(k) + " chunk size");
    // A level keeps the wedges of the coarser one (copies have none, so there may be fewer
    // wedges than vertices).
    if (k > 0 && o < h->levels[k - 1].outputVertices)
      return corrupt("level " + std::to_string(k) + " has fewer output vertices than level " + std::to_string(k - 1));
    if (k > 0) {
      const LevelEntry& p = h->levels[k - 1];
      // A refinement splits edges and faces of the coarser level: at most 4 new vertices and
      // 3 new triangles per coarse triangle, and it never removes anything.
      if (v <= p.vertices || t < p.triangles || v - p.vertices > 4ull * p.triangles || t > 4ull * p.triangles)
        return corrupt("level " + std::to_string(k) + " counts do not follow from level " + std::to_string(k - 1));
    }
    h->levels[k] = {bytes, static_cast<uint32_t>(v), static_cast<uint32_t>(t), static_cast<uint32_t>(o)};
  }
  std::string why;
  if (!parseAttributeLayouts(&r, &h->attributes, &why)) return r.ok() ? corrupt(why) : truncated();
  h->streamId = r.u32();
  const size_t checked = r.position();
  const uint32_t check = r.u32();
  if (!r.ok()) return truncated();
  if (check != crc32c(0, data, checked)) return corrupt("the header's check does not match its bytes");
  if (h->fullVertices != h->levels.back().outputVertices) return corrupt("the full mesh's vertices are not its last level's");
  *headerBytes = r.position();
  return Status::Ok();
}

void appendSubStream(uint8_t kind, const std::vector<uint8_t>& payload, std::vector<uint8_t>* chunk) {
  ByteWriter w(chunk);
  w.u8(kind);
  w.varint(payload.size());
  w.bytes(payload);
}

bool splitChunk(const uint8_t* data, size_t size, std::vector<SubStream>* parts) {
  parts->clear();
  ByteReader r(data, size);
  while (r.remaining() > 0) {
    SubStream s;
    s.kind = r.u8();
    const uint64_t len = r.varint();
    if (!r.ok() || len > r.remaining()) return false;
    s.data = r.cursor();
    s.size = static_cast<size_t>(len);
    r.skip(s.size);
    parts->push_back(s);
  }
  return true;
}

const SubStream* findSubStream(const std::vector<SubStream>& parts, uint8_t kind) {
  for (const SubStream& s : parts)
    if (s.kind == kind) return &s;
  return nullptr;
}

}  // namespace wavemesh

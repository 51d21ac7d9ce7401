// The decoder on untrusted bytes: truncations, corruptions, garbage, bad headers, trailing
// bytes; and the encoder on unusable input. Nothing may crash, hang or read out of bounds
// (run under -DWAVEMESH_SANITIZE=ON to have AddressSanitizer watch the reads).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <random>

// The documented stream layout (magic, version, header fields, sub-stream framing).
#include "../codec/src/stream_format.h"
#include "lossless_check.h"
#include "mesh_generators.h"
#include "test_util.h"
#include "wavemesh/wavemesh.h"

namespace {

using namespace wavemesh_test;
using wavemesh::DecodedMesh;
using wavemesh::EncodeOptions;
using wavemesh::Mesh;
using wavemesh::Status;
using wavemesh::StatusCode;
using wavemesh::StreamDecoder;
using wavemesh::StreamInfo;

struct Encoded {
  Mesh mesh;
  int bits = 12;
  std::vector<uint8_t> bytes;
  StreamInfo info;
  std::vector<uint64_t> ends;  // end of each level in bytes
};

Encoded encodeNamed(const std::string& name, int bits = 12) {
  Encoded e;
  e.mesh = standardTestMesh(name);
  e.bits = bits;
  const Status s = encodeAt(e.mesh, bits, &e.bytes, &e.info);
  EXPECT_TRUE(isOk(s)) << "encoding " << name;
  e.ends = levelEnds(e.info);
  return e;
}

// Meshes whose streams are attacked: small (every truncation length is decoded), with
// several levels, a boundary, non-manifold side data.
const std::vector<std::string> kAttackedMeshes = {
    "irregular_200",   "grid_9x7",           "nonmanifold_fin", "duplicate_degenerate_mix",
    "ico_subdiv1",     "several_components", "torus_with_hole", "soup_60"};

// Random numbers independent of the standard library's distributions.
class Rng {
 public:
  explicit Rng(uint32_t seed) : e_(seed) {}
  uint32_t below(uint32_t n) { return static_cast<uint32_t>((uint64_t{e_()} * n) >> 32); }
  uint8_t byte() { return static_cast<uint8_t>(e_() >> 24); }

 private:
  std::mt19937 e_;
};

// A decode of damaged data: it must fail or give a well-formed mesh, quickly.
struct Outcome {
  bool ok = false;
  StatusCode code = StatusCode::kOk;
  std::string problem;  // non-empty: a malformed mesh came back
  double seconds = 0;
};

Outcome decodeDamaged(const std::vector<uint8_t>& bytes, int level = -1) {
  Outcome o;
  DecodedMesh out;
  const auto t0 = std::chrono::steady_clock::now();
  const Status s = decodeExact(bytes.data(), bytes.size(), &out, level);
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  o.ok = s.ok();
  o.code = s.code;
  if (s.ok()) {
    o.problem = structuralProblem(out, 24);
  } else if (s.message.empty()) {
    o.problem = std::string("error ") + codeName(s.code) + " without a message";
  }
  return o;
}

// Feeds `bytes` to a StreamDecoder in pieces of random sizes (each piece in its own
// exact-size buffer); errors must latch, a mesh must be well-formed.
std::string streamDamaged(const std::vector<uint8_t>& bytes, Rng* rng) {
  StreamDecoder decoder;
  bool failed = false;
  StatusCode failure = StatusCode::kOk;
  int levels = 0;
  for (size_t fed = 0; fed < bytes.size();) {
    const size_t n = std::min<size_t>(1 + rng->below(64), bytes.size() - fed);
    std::vector<uint8_t> piece(bytes.begin() + fed, bytes.begin() + fed + n);
    fed += n;
    const Status s = decoder.feed(piece.data(), piece.size());
    if (failed) {
      if (s.code != failure) {
        return std::string("after ") + codeName(failure) + " a later feed returned " +
               codeName(s.code);
      }
      continue;
    }
    if (!s.ok()) {
      failed = true;
      failure = s.code;
      continue;
    }
    if (decoder.levelsDecoded() < levels) return "levelsDecoded() went down";
    levels = decoder.levelsDecoded();
    if (levels > decoder.levelCount()) return "more levels decoded than levelCount()";
  }
  if (!failed && levels > 0) {
    DecodedMesh out;
    const Status s = decoder.currentMesh(&out);
    if (!s.ok()) return "currentMesh failed after " + std::to_string(levels) + " levels";
    const std::string p = structuralProblem(out, 24);
    if (!p.empty()) return p;
  }
  return "";
}

class Attacked : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    e_ = encodeNamed(GetParam());
    ASSERT_FALSE(e_.bytes.empty());
    ASSERT_FALSE(e_.ends.empty());
    ASSERT_EQ(e_.ends.back(), e_.bytes.size());
  }
  Encoded e_;
};

TEST_P(Attacked, EveryTruncationDecodesToItsLastCompleteLevel) {
  const int levelCount = static_cast<int>(e_.ends.size());
  std::vector<DecodedMesh> levels(levelCount);
  for (int k = 0; k < levelCount; ++k) {
    ASSERT_TRUE(isOk(wavemesh::decode(e_.bytes.data(), e_.bytes.size(), &levels[k], k)));
  }
  int failures = 0;
  for (size_t n = 0; n < e_.bytes.size() && failures < 5; ++n) {
    const int complete = completeLevels(e_.ends, n);
    std::vector<uint8_t> prefix(e_.bytes.begin(), e_.bytes.begin() + n);
    DecodedMesh out;
    const Status s = decodeExact(prefix.data(), prefix.size(), &out);
    if (complete == 0) {
      if (s.code != StatusCode::kTruncated) {
        ADD_FAILURE() << "prefix of " << n << " bytes (level 0 ends at " << e_.ends[0]
                      << "): expected kTruncated, got " << describe(s);
        ++failures;
      }
    } else if (!s.ok()) {
      ADD_FAILURE() << "prefix of " << n << " bytes holds " << complete
                    << " complete level(s) but decode failed: " << describe(s);
      ++failures;
    } else if (out.level != complete - 1 || !identicalMismatch(out, levels[complete - 1]).empty()) {
      ADD_FAILURE() << "prefix of " << n << " bytes: expected level " << complete - 1
                    << ", got level " << out.level << " of " << out.level_count << " ("
                    << identicalMismatch(out, levels[complete - 1]) << ")";
      ++failures;
    }

    // readInfo: the levels whose chunks are complete; an error only before the header ends.
    StreamInfo info;
    const Status si = wavemesh::readInfo(prefix.empty() ? nullptr : prefix.data(), n, &info);
    if (complete > 0 && !si.ok()) {
      ADD_FAILURE() << "readInfo of a " << n << "-byte prefix with " << complete
                    << " complete level(s) failed: " << describe(si);
      ++failures;
    } else if (si.ok() && static_cast<int>(info.levels.size()) != complete) {
      ADD_FAILURE() << "readInfo of a " << n << "-byte prefix lists " << info.levels.size()
                    << " level(s), " << complete << " are complete";
      ++failures;
    }

    // The incremental decoder fed the same prefix in one piece.
    StreamDecoder decoder;
    const Status sd = decoder.feed(prefix.empty() ? nullptr : prefix.data(), n);
    if (!sd.ok() || decoder.levelsDecoded() != complete) {
      ADD_FAILURE() << "StreamDecoder fed " << n << " bytes: " << describe(sd) << ", "
                    << decoder.levelsDecoded() << " level(s) decoded, " << complete
                    << " complete";
      ++failures;
    }
  }
}

TEST_P(Attacked, SingleByteCorruptionsNeverCrash) {
  Rng rng(20240601);
  const size_t header = static_cast<size_t>(std::min<uint64_t>(e_.ends[0], e_.bytes.size()));
  size_t accepted = 0, failed = 0;
  double slowest = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<uint8_t> bytes = e_.bytes;
    // Half of the hits in level 0 (header and base mesh), half anywhere.
    const size_t pos = trial % 2 == 0 ? rng.below(static_cast<uint32_t>(header))
                                      : rng.below(static_cast<uint32_t>(bytes.size()));
    uint8_t mask = 0;
    while (mask == 0) mask = rng.byte();
    bytes[pos] ^= mask;
    const Outcome o = decodeDamaged(bytes);
    slowest = std::max(slowest, o.seconds);
    ASSERT_EQ(o.problem, "") << "byte " << pos << " ^= " << int(mask);
    ASSERT_LT(o.seconds, 10.0) << "decode took " << o.seconds << " s, byte " << pos;
    (o.ok ? accepted : failed) += 1;
    if (trial % 3 == 0) {
      const Outcome base = decodeDamaged(bytes, 0);
      ASSERT_EQ(base.problem, "") << "level 0, byte " << pos << " ^= " << int(mask);
    }
    if (trial % 5 == 0) {
      ASSERT_EQ(streamDamaged(bytes, &rng), "") << "StreamDecoder, byte " << pos;
    }
  }
  std::printf("%s: %zu corrupted streams decoded, %zu rejected, slowest %.4f s\n",
              GetParam().c_str(), accepted, failed, slowest);
}

TEST_P(Attacked, GarbageAfterAValidPrefixNeverCrashes) {
  Rng rng(77);
  for (int trial = 0; trial < 600; ++trial) {
    // A valid prefix (from the magic alone to past the base level), then random bytes.
    const size_t keep = std::min<size_t>(e_.bytes.size(),
                                         4 + rng.below(static_cast<uint32_t>(e_.ends[0] + 16)));
    std::vector<uint8_t> bytes(e_.bytes.begin(), e_.bytes.begin() + keep);
    const size_t extra = rng.below(512);
    for (size_t i = 0; i < extra; ++i) bytes.push_back(rng.byte());
    const Outcome o = decodeDamaged(bytes);
    ASSERT_EQ(o.problem, "") << "kept " << keep << " bytes, added " << extra;
    ASSERT_LT(o.seconds, 10.0);
    if (trial % 4 == 0) {
      ASSERT_EQ(streamDamaged(bytes, &rng), "");
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Generated, Attacked, ::testing::ValuesIn(kAttackedMeshes),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

TEST(Robustness, PrefixesEndingAtLevelBoundariesDecodeToThatLevel) {
  for (const char* name : {"irregular_3000", "several_components", "torus_30x17", "ico_subdiv3"}) {
    SCOPED_TRACE(name);
    const Encoded e = encodeNamed(name, 14);
    ASSERT_FALSE(e.ends.empty());
    for (size_t k = 0; k < e.ends.size(); ++k) {
      SCOPED_TRACE("level " + std::to_string(k));
      DecodedMesh expected;
      ASSERT_TRUE(isOk(wavemesh::decode(e.bytes.data(), e.bytes.size(), &expected,
                                        static_cast<int>(k))));
      for (uint64_t end : {e.ends[k], e.ends[k] + 1}) {
        if (end > e.bytes.size() || (end == e.ends[k] + 1 && k + 1 == e.ends.size())) continue;
        DecodedMesh out;
        ASSERT_TRUE(isOk(decodeExact(e.bytes.data(), static_cast<size_t>(end), &out)))
            << "prefix of " << end << " bytes";
        EXPECT_EQ(out.level, static_cast<int>(k));
        EXPECT_TRUE(isIdentical(out, expected));
        EXPECT_EQ(out.mesh.vertexCount(), e.info.levels[k].vertices);
        EXPECT_EQ(out.mesh.triangleCount(), e.info.levels[k].triangles);
      }
      if (k > 0) {  // one byte short of level k: level k - 1
        DecodedMesh out;
        ASSERT_TRUE(isOk(decodeExact(e.bytes.data(), static_cast<size_t>(e.ends[k] - 1), &out)));
        EXPECT_EQ(out.level, static_cast<int>(k) - 1);
      }
    }
  }
}

TEST(Robustness, RandomGarbageNeverCrashes) {
  Rng rng(4242);
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<uint8_t> bytes(rng.below(trial < 200 ? 16 : 2048));
    for (uint8_t& b : bytes) b = rng.byte();
    if (trial % 2 == 1 && bytes.size() >= 5) {
      // Past the magic and version check, into the header fields.
      std::memcpy(bytes.data(), wavemesh::kMagic, 4);
      bytes[4] = wavemesh::kVersion;
    }
    const Outcome o = decodeDamaged(bytes);
    ASSERT_EQ(o.problem, "") << "trial " << trial;
    ASSERT_LT(o.seconds, 10.0);
    StreamInfo info;
    wavemesh::readInfo(bytes.empty() ? nullptr : bytes.data(), bytes.size(), &info);
    if (trial % 3 == 0) {
      ASSERT_EQ(streamDamaged(bytes, &rng), "") << "trial " << trial;
    }
  }
}

TEST(Robustness, EmptyAndNullInput) {
  DecodedMesh out;
  EXPECT_FALSE(wavemesh::decode(nullptr, 0, &out).ok());
  StreamInfo info;
  EXPECT_FALSE(wavemesh::readInfo(nullptr, 0, &info).ok());
  StreamDecoder decoder;
  EXPECT_TRUE(isOk(decoder.feed(nullptr, 0))) << "feeding nothing is not an error";
  EXPECT_EQ(decoder.levelsDecoded(), 0);
  EXPECT_FALSE(decoder.currentMesh(&out).ok());
}

// ------------------------------------------------------------------------------------------
// Header checks, written against the documented layout (codec/src/stream_format.h):
// magic "WMSH", u8 version, u8 position_bits, u8 flags, f32 origin[3], f32 step, varints.

TEST(Header, StreamStartsWithMagicAndVersion) {
  const Encoded e = encodeNamed("irregular_200");
  ASSERT_GE(e.bytes.size(), 6u);
  EXPECT_EQ(0, std::memcmp(e.bytes.data(), wavemesh::kMagic, 4));
  EXPECT_EQ(e.bytes[4], wavemesh::kVersion);
  EXPECT_EQ(e.bytes[5], 12);
  EXPECT_EQ(e.info.version, wavemesh::kVersion);
}

TEST(Header, BadMagicIsBadHeader) {
  const Encoded e = encodeNamed("irregular_200");
  for (size_t i = 0; i < 4; ++i) {
    for (uint8_t x : {uint8_t{0x01}, uint8_t{0x80}, uint8_t{0xFF}}) {
      std::vector<uint8_t> bytes = e.bytes;
      bytes[i] ^= x;
      SCOPED_TRACE("magic byte " + std::to_string(i) + " ^= " + std::to_string(x));
      DecodedMesh out;
      Status s = decodeExact(bytes.data(), bytes.size(), &out);
      EXPECT_EQ(codeName(s.code), std::string("kBadHeader")) << describe(s);
      EXPECT_FALSE(s.message.empty());
      StreamInfo info;
      s = wavemesh::readInfo(bytes.data(), bytes.size(), &info);
      EXPECT_EQ(codeName(s.code), std::string("kBadHeader")) << describe(s);
      StreamDecoder decoder;
      s = decoder.feed(bytes.data(), bytes.size());
      EXPECT_EQ(codeName(s.code), std::string("kBadHeader")) << describe(s);
      s = decoder.feed(e.bytes.data(), 1);
      EXPECT_EQ(codeName(s.code), std::string("kBadHeader")) << "the error must latch";
    }
  }
  // Not even the magic's first bytes match: no need to wait for more.
  const uint8_t notWavemesh[] = {'g', 'l', 'T', 'F', 2, 0, 0, 0};
  DecodedMesh out;
  EXPECT_EQ(codeName(wavemesh::decode(notWavemesh, sizeof notWavemesh, &out).code),
            std::string("kBadHeader"));
}

TEST(Header, OtherVersionIsUnsupported) {
  const Encoded e = encodeNamed("irregular_200");
  for (int version : {0, wavemesh::kVersion - 1, wavemesh::kVersion + 1, 0x7F, 0xFF}) {
    SCOPED_TRACE("version " + std::to_string(version));
    std::vector<uint8_t> bytes = e.bytes;
    bytes[4] = static_cast<uint8_t>(version);
    DecodedMesh out;
    Status s = decodeExact(bytes.data(), bytes.size(), &out);
    EXPECT_EQ(codeName(s.code), std::string("kUnsupportedVersion")) << describe(s);
    EXPECT_FALSE(s.message.empty());
    StreamInfo info;
    s = wavemesh::readInfo(bytes.data(), bytes.size(), &info);
    EXPECT_EQ(codeName(s.code), std::string("kUnsupportedVersion")) << describe(s);
    StreamDecoder decoder;
    s = decoder.feed(bytes.data(), bytes.size());
    EXPECT_EQ(codeName(s.code), std::string("kUnsupportedVersion")) << describe(s);
  }
}

TEST(Header, ImpossiblePositionBitsAreRejected) {
  const Encoded e = encodeNamed("irregular_200");
  for (int bits : {0, 7, 25, 32, 255}) {
    SCOPED_TRACE("position_bits " + std::to_string(bits));
    std::vector<uint8_t> bytes = e.bytes;
    bytes[5] = static_cast<uint8_t>(bits);
    DecodedMesh out;
    const Status s = decodeExact(bytes.data(), bytes.size(), &out);
    EXPECT_FALSE(s.ok());
    EXPECT_NE(s.code, StatusCode::kTruncated) << describe(s);
  }
}

// The header's varints, parsed by the test itself from the documented layout
// (spec/bitstream.md 2.1): the fixed fields, the counts, four varints per level, then the
// attribute records and the stream id (kept as bytes) and the header's CRC-32C.
struct ParsedHeader {
  size_t fixedBytes = 4 + 1 + 1 + 1 + 12 + 4;
  uint64_t fullVertices = 0, fullTriangles = 0;
  std::vector<std::array<uint64_t, 4>> levels;  // chunk bytes, vertices, triangles, output vertices
  std::vector<uint8_t> tail;                    // attribute records and stream id
  size_t headerBytes = 0;
};

bool readVarint(const std::vector<uint8_t>& b, size_t* pos, uint64_t* v) {
  *v = 0;
  for (int shift = 0; shift < 64 && *pos < b.size(); shift += 7) {
    const uint8_t byte = b[(*pos)++];
    *v |= uint64_t{byte & 0x7Fu} << shift;
    if ((byte & 0x80) == 0) return true;
  }
  return false;
}

void writeVarint(uint64_t v, std::vector<uint8_t>* out) {
  while (v >= 0x80) {
    out->push_back(static_cast<uint8_t>(v | 0x80));
    v >>= 7;
  }
  out->push_back(static_cast<uint8_t>(v));
}

// CRC-32C written bit by bit from its definition (reflected polynomial 0x82F63B78), apart
// from the codec's table-driven one.
uint32_t testCrc32c(uint32_t crc, const uint8_t* data, size_t size) {
  crc = ~crc;
  for (size_t i = 0; i < size; ++i) {
    crc ^= data[i];
    for (int k = 0; k < 8; ++k) crc = (crc & 1) ? (crc >> 1) ^ 0x82F63B78u : crc >> 1;
  }
  return ~crc;
}

void writeU32(uint32_t v, std::vector<uint8_t>* out) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<uint8_t>(v >> (8 * i)));
}

bool parseHeader(const std::vector<uint8_t>& b, ParsedHeader* h) {
  size_t pos = h->fixedBytes;
  uint64_t count = 0;
  if (!readVarint(b, &pos, &h->fullVertices) || !readVarint(b, &pos, &h->fullTriangles) ||
      !readVarint(b, &pos, &count) || count > 1000) {
    return false;
  }
  for (uint64_t i = 0; i < count; ++i) {
    std::array<uint64_t, 4> l{};
    for (uint64_t& x : l) {
      if (!readVarint(b, &pos, &x)) return false;
    }
    h->levels.push_back(l);
  }
  // No attributes in the streams these tests edit: a zero count, then the stream id.
  uint64_t attributes = 0;
  const size_t tailStart = pos;
  if (!readVarint(b, &pos, &attributes) || attributes != 0 || pos + 8 > b.size()) return false;
  pos += 4;
  h->tail.assign(b.begin() + tailStart, b.begin() + pos);
  uint32_t check = 0;
  for (int i = 0; i < 4; ++i) check |= uint32_t{b[pos + i]} << (8 * i);
  if (check != testCrc32c(0, b.data(), pos)) return false;
  h->headerBytes = pos + 4;
  return true;
}

std::vector<uint8_t> writeHeader(const std::vector<uint8_t>& original, const ParsedHeader& h) {
  std::vector<uint8_t> out(original.begin(), original.begin() + h.fixedBytes);
  writeVarint(h.fullVertices, &out);
  writeVarint(h.fullTriangles, &out);
  writeVarint(h.levels.size(), &out);
  for (const auto& l : h.levels) {
    for (uint64_t x : l) writeVarint(x, &out);
  }
  out.insert(out.end(), h.tail.begin(), h.tail.end());
  writeU32(testCrc32c(0, out.data(), out.size()), &out);
  return out;
}

// A level's vertex counts (of the connectivity and of the output, equal in these streams)
// changed together.
void addVertices(std::array<uint64_t, 4>* level, int64_t delta) {
  (*level)[1] = static_cast<uint64_t>(static_cast<int64_t>((*level)[1]) + delta);
  (*level)[3] = static_cast<uint64_t>(static_cast<int64_t>((*level)[3]) + delta);
}

class HeaderFields : public ::testing::Test {
 protected:
  void SetUp() override {
    // A regular mesh, so that the stream has refinement levels even with a weak simplifier.
    e_ = encodeNamed("ico_subdiv3");
    ASSERT_TRUE(parseHeader(e_.bytes, &h_)) << "the stream does not follow the documented layout";
    ASSERT_EQ(h_.fullVertices, e_.info.vertices);
    ASSERT_EQ(h_.fullTriangles, e_.info.triangles);
    ASSERT_EQ(h_.levels.size(), e_.info.levels.size());
    for (size_t k = 0; k < h_.levels.size(); ++k) {
      ASSERT_EQ(h_.levels[k][3], e_.info.levels[k].vertices);
      ASSERT_EQ(h_.levels[k][2], e_.info.levels[k].triangles);
    }
    ASSERT_GE(h_.levels.size(), 2u) << "need a stream with refinement levels";
    body_.assign(e_.bytes.begin() + h_.headerBytes, e_.bytes.end());
  }
  // The stream with header `h` and the original chunks.
  std::vector<uint8_t> with(const ParsedHeader& h) const {
    std::vector<uint8_t> out = writeHeader(e_.bytes, h);
    out.insert(out.end(), body_.begin(), body_.end());
    return out;
  }
  Encoded e_;
  ParsedHeader h_;
  std::vector<uint8_t> body_;
};

TEST_F(HeaderFields, RewritingTheSameHeaderChangesNothing) {
  EXPECT_TRUE(with(h_) == e_.bytes);
}

struct HeaderEdit {
  const char* what;
  std::function<void(ParsedHeader*)> apply;
};

TEST_F(HeaderFields, ImpossibleHeadersAreRejectedWithoutHugeAllocations) {
  const std::vector<HeaderEdit> edits = {
      {"no level", [](ParsedHeader* h) { h->levels.clear(); }},
      {"full vertices beyond the limit",
       [](ParsedHeader* h) { h->fullVertices = uint64_t{wavemesh::kMaxVertices} + 1; }},
      {"full triangles beyond the limit",
       [](ParsedHeader* h) { h->fullTriangles = uint64_t{wavemesh::kMaxTriangles} + 1; }},
      {"full vertices 2^40", [](ParsedHeader* h) { h->fullVertices = uint64_t{1} << 40; }},
      {"base level vertices beyond the limit",
       [](ParsedHeader* h) { h->levels[0][1] = h->levels[0][3] = uint64_t{wavemesh::kMaxVertices} + 1; }},
      {"base level triangles 2^33", [](ParsedHeader* h) { h->levels[0][2] = uint64_t{1} << 33; }},
      {"base chunk of 2^62 bytes", [](ParsedHeader* h) { h->levels[0][0] = uint64_t{1} << 62; }},
      {"base chunk of 0 bytes", [](ParsedHeader* h) { h->levels[0][0] = 0; }},
      {"more levels than the limit",
       [](ParsedHeader* h) {
         while (h->levels.size() <= wavemesh::kMaxLevels) h->levels.push_back({5, 1, 1, 1});
       }},
  };
  for (const HeaderEdit& edit : edits) {
    SCOPED_TRACE(edit.what);
    ParsedHeader h = h_;
    edit.apply(&h);
    const std::vector<uint8_t> bytes = with(h);
    const Outcome o = decodeDamaged(bytes);
    EXPECT_EQ(o.problem, "");
    EXPECT_FALSE(o.ok) << "accepted";
    EXPECT_LT(o.seconds, 2.0);
    StreamInfo info;
    wavemesh::readInfo(bytes.data(), bytes.size(), &info);  // must not crash
    Rng rng(1);
    EXPECT_EQ(streamDamaged(bytes, &rng), "");
  }
}

TEST_F(HeaderFields, CountsThatContradictTheChunksAreNotBelieved) {
  // A decoder may or may not notice these; if it accepts the stream, the mesh it returns must
  // have the counts the header claims (else readInfo would describe a different mesh).
  const std::vector<HeaderEdit> edits = {
      {"base level with one more vertex", [](ParsedHeader* h) { addVertices(&h->levels[0], 1); }},
      {"base level with one more triangle", [](ParsedHeader* h) { h->levels[0][2] += 1; }},
      {"base level with one vertex less", [](ParsedHeader* h) { addVertices(&h->levels[0], -1); }},
      {"level 1 with one more vertex", [](ParsedHeader* h) { addVertices(&h->levels[1], 1); }},
      {"last level with one vertex less", [](ParsedHeader* h) { addVertices(&h->levels.back(), -1); }},
      {"base level with one more output vertex", [](ParsedHeader* h) { h->levels[0][3] += 1; }},
      {"last level with one output vertex less", [](ParsedHeader* h) { h->levels.back()[3] -= 1; }},
      {"last level with one triangle more", [](ParsedHeader* h) { h->levels.back()[2] += 1; }},
      {"full vertices one less", [](ParsedHeader* h) { h->fullVertices -= 1; }},
      {"full triangles one more", [](ParsedHeader* h) { h->fullTriangles += 1; }},
      {"level 1 with fewer vertices than the base",
       [](ParsedHeader* h) { addVertices(&h->levels[1], static_cast<int64_t>(h->levels[0][1]) - 1 - static_cast<int64_t>(h->levels[1][1])); }},
  };
  for (const HeaderEdit& edit : edits) {
    SCOPED_TRACE(edit.what);
    ParsedHeader h = h_;
    edit.apply(&h);
    const std::vector<uint8_t> bytes = with(h);
    for (int level = 0; level < static_cast<int>(h.levels.size()); ++level) {
      DecodedMesh out;
      const Status s = decodeExact(bytes.data(), bytes.size(), &out, level);
      if (!s.ok()) continue;
      EXPECT_TRUE(isWellFormed(out));
      EXPECT_EQ(out.mesh.vertexCount(), h.levels[level][3]) << "level " << level << " accepted";
      EXPECT_EQ(out.mesh.triangleCount(), h.levels[level][2]) << "level " << level << " accepted";
      if (level + 1 == static_cast<int>(h.levels.size())) {
        EXPECT_EQ(out.mesh.vertexCount(), h.fullVertices) << "full mesh accepted";
        EXPECT_EQ(out.mesh.triangleCount(), h.fullTriangles) << "full mesh accepted";
      }
    }
    Rng rng(2);
    EXPECT_EQ(streamDamaged(bytes, &rng), "");
  }
}

TEST_F(HeaderFields, UnknownSubStreamsAreSkipped) {
  // stream_format.h: "Unknown kinds are skipped". Append an unknown sub-stream
  // { kind 200, varint 3, 3 bytes } to every chunk, before its check, and fix the chunk
  // sizes, the stream id (CRC-32C of the chunks without their checks) and every check.
  std::vector<std::vector<uint8_t>> chunks;
  ParsedHeader h = h_;
  size_t pos = 0;
  const uint8_t unknown[] = {200, 3, 'x', 'y', 'z'};
  uint32_t streamId = 0;
  for (size_t k = 0; k < h.levels.size(); ++k) {
    // Level 0's byte count in StreamInfo includes the header; the header's chunk_bytes is
    // the chunk alone, its 4-byte check included.
    const size_t n = static_cast<size_t>(h.levels[k][0]);
    ASSERT_LE(pos + n, body_.size());
    ASSERT_GE(n, 4u);
    std::vector<uint8_t> c(body_.begin() + pos, body_.begin() + pos + n - 4);
    c.insert(c.end(), unknown, unknown + sizeof unknown);
    streamId = testCrc32c(streamId, c.data(), c.size());
    chunks.push_back(std::move(c));
    h.levels[k][0] += sizeof unknown;
    pos += n;
  }
  ASSERT_EQ(pos, body_.size()) << "chunk sizes in the header do not add up to the body";
  h.tail.resize(h.tail.size() - 4);
  writeU32(streamId, &h.tail);
  std::vector<uint8_t> bytes = writeHeader(e_.bytes, h);
  for (size_t k = 0; k < chunks.size(); ++k) {
    std::vector<uint8_t> prefix;
    writeU32(streamId, &prefix);
    writeU32(static_cast<uint32_t>(k), &prefix);
    const uint32_t check = testCrc32c(testCrc32c(0, prefix.data(), 8), chunks[k].data(), chunks[k].size());
    bytes.insert(bytes.end(), chunks[k].begin(), chunks[k].end());
    writeU32(check, &bytes);
  }
  DecodedMesh expected, out;
  ASSERT_TRUE(isOk(wavemesh::decode(e_.bytes.data(), e_.bytes.size(), &expected)));
  ASSERT_TRUE(isOk(decodeExact(bytes.data(), bytes.size(), &out)));
  EXPECT_TRUE(isIdentical(out, expected));
}

// ------------------------------------------------------------------------------------------

TEST(Robustness, TrailingBytesAfterACompleteStream) {
  const Encoded e = encodeNamed("torus_12x8");
  for (size_t extra : {size_t{1}, size_t{17}, e.bytes.size()}) {
    SCOPED_TRACE(std::to_string(extra) + " trailing bytes");
    std::vector<uint8_t> bytes = e.bytes;
    for (size_t i = 0; i < extra; ++i) bytes.push_back(e.bytes[i % e.bytes.size()]);
    DecodedMesh out;
    const Status s = decodeExact(bytes.data(), bytes.size(), &out);
    EXPECT_EQ(codeName(s.code), std::string("kTrailingBytes")) << describe(s);
    EXPECT_FALSE(s.message.empty());
  }
  std::vector<uint8_t> bytes = e.bytes;
  bytes.push_back(0);
  DecodedMesh out;
  const Status s = decodeExact(bytes.data(), bytes.size(), &out);
  EXPECT_EQ(codeName(s.code), std::string("kTrailingBytes")) << "a single zero byte";
}

// ------------------------------------------------------------------------------------------
// The encoder on unusable input.

::testing::AssertionResult rejected(const Mesh& mesh, int bits, const char* mustMention = nullptr) {
  EncodeOptions options;
  options.position_bits = bits;
  std::vector<uint8_t> out;
  const Status s = wavemesh::encode(mesh, options, &out);
  if (s.ok()) return ::testing::AssertionFailure() << "accepted (" << out.size() << " bytes)";
  if (s.code != StatusCode::kInvalidArgument) {
    return ::testing::AssertionFailure() << "expected kInvalidArgument, got " << describe(s);
  }
  if (s.message.empty()) return ::testing::AssertionFailure() << "no message";
  if (mustMention) {
    std::string lower = s.message;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    bool found = false;
    for (const char* word = mustMention; *word; word += std::strlen(word) + 1) {
      if (lower.find(word) != std::string::npos) found = true;
    }
    if (!found) return ::testing::AssertionFailure() << "message does not name it: " << s.message;
  }
  return ::testing::AssertionSuccess() << s.message;
}

// Alternatives for `rejected`'s mustMention: NUL-separated, double-NUL-terminated.
const char kMentionsNonFinite[] = "nan\0finite\0inf\0";

TEST(EncodeInput, IndexOutOfRange) {
  Mesh mesh = torus(6, 4);
  mesh.indices[7] = static_cast<uint32_t>(mesh.vertexCount());
  EXPECT_TRUE(rejected(mesh, 12));
  mesh.indices[7] = std::numeric_limits<uint32_t>::max();
  EXPECT_TRUE(rejected(mesh, 12));
}

TEST(EncodeInput, NonFiniteCoordinates) {
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                    -std::numeric_limits<float>::infinity()}) {
    for (size_t at : {size_t{0}, size_t{10}, size_t{3 * 23 + 2}}) {
      SCOPED_TRACE("value " + std::to_string(bad) + " at float " + std::to_string(at));
      Mesh mesh = torus(6, 4);
      mesh.positions[at] = bad;
      EXPECT_TRUE(rejected(mesh, 12, kMentionsNonFinite));
    }
  }
}

TEST(EncodeInput, PositionBitsOutOfRange) {
  const Mesh mesh = torus(6, 4);
  for (int bits : {7, 25, 0, -1, 32}) {
    SCOPED_TRACE("position_bits " + std::to_string(bits));
    EXPECT_TRUE(rejected(mesh, bits));
  }
  for (int bits : {8, 24}) {
    std::vector<uint8_t> out;
    EXPECT_TRUE(isOk(encodeAt(mesh, bits, &out))) << bits << " bits are in range";
  }
}

TEST(EncodeInput, EmptyTriangleList) {
  Mesh mesh = torus(6, 4);
  mesh.indices.clear();
  EXPECT_TRUE(rejected(mesh, 12));
  EXPECT_TRUE(rejected(Mesh{}, 12));
}

TEST(EncodeInput, IndexCountNotAMultipleOfThree) {
  for (int extra : {1, 2}) {
    Mesh mesh = torus(6, 4);
    for (int i = 0; i < extra; ++i) mesh.indices.push_back(0);
    EXPECT_TRUE(rejected(mesh, 12)) << extra << " extra indices";
  }
  Mesh two;
  two.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  two.indices = {0, 1};
  EXPECT_TRUE(rejected(two, 12));
}

TEST(EncodeInput, FailedEncodeLeavesNoStreamThatDecodes) {
  Mesh mesh = torus(6, 4);
  mesh.positions[4] = std::numeric_limits<float>::quiet_NaN();
  std::vector<uint8_t> out;
  EncodeOptions options;
  ASSERT_FALSE(wavemesh::encode(mesh, options, &out).ok());
  DecodedMesh decoded;
  EXPECT_FALSE(wavemesh::decode(out.data(), out.size(), &decoded).ok())
      << "a failed encode left " << out.size() << " decodable bytes";
}

}  // namespace

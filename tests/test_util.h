// Small helpers shared by the codec suites.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "lossless_check.h"
#include "wavemesh/wavemesh.h"

namespace wavemesh_test {

inline const char* codeName(wavemesh::StatusCode code) {
  switch (code) {
    case wavemesh::StatusCode::kOk: return "kOk";
    case wavemesh::StatusCode::kInvalidArgument: return "kInvalidArgument";
    case wavemesh::StatusCode::kBadHeader: return "kBadHeader";
    case wavemesh::StatusCode::kUnsupportedVersion: return "kUnsupportedVersion";
    case wavemesh::StatusCode::kTruncated: return "kTruncated";
    case wavemesh::StatusCode::kCorrupt: return "kCorrupt";
    case wavemesh::StatusCode::kTrailingBytes: return "kTrailingBytes";
    case wavemesh::StatusCode::kTooLarge: return "kTooLarge";
  }
  return "(unknown status code)";
}

// "kCorrupt: message", for failure output.
inline std::string describe(const wavemesh::Status& s) {
  return std::string(codeName(s.code)) + (s.message.empty() ? "" : ": " + s.message);
}

inline ::testing::AssertionResult isOk(const wavemesh::Status& s) {
  if (s.ok()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << describe(s);
}

inline ::testing::AssertionResult isLossless(const wavemesh::Mesh& input,
                                             const wavemesh::DecodedMesh& decoded, int bits) {
  const std::string m = losslessMismatch(input, decoded, bits);
  if (m.empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "not lossless at " << bits << " bits: " << m;
}

inline ::testing::AssertionResult isWellFormed(const wavemesh::DecodedMesh& decoded,
                                               int bits = 24) {
  const std::string m = structuralProblem(decoded, bits);
  if (m.empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "malformed decoded mesh: " << m;
}

inline ::testing::AssertionResult isIdentical(const wavemesh::DecodedMesh& a,
                                              const wavemesh::DecodedMesh& b) {
  const std::string m = identicalMismatch(a, b);
  if (m.empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "decoded meshes differ: " << m;
}

inline wavemesh::Status encodeAt(const wavemesh::Mesh& mesh, int bits,
                                 std::vector<uint8_t>* out,
                                 wavemesh::StreamInfo* info = nullptr) {
  wavemesh::EncodeOptions options;
  options.position_bits = bits;
  return wavemesh::encode(mesh, options, out, info);
}

// Bytes from the start of the stream to the end of each level's chunk (level 0 includes
// the header), from the stream's own per-level byte counts.
inline std::vector<uint64_t> levelEnds(const wavemesh::StreamInfo& info) {
  std::vector<uint64_t> ends;
  uint64_t total = 0;
  for (const wavemesh::LevelInfo& l : info.levels) {
    total += l.bytes;
    ends.push_back(total);
  }
  return ends;
}

// Levels complete in a prefix of `size` bytes.
inline int completeLevels(const std::vector<uint64_t>& ends, uint64_t size) {
  int n = 0;
  while (n < static_cast<int>(ends.size()) && ends[n] <= size) ++n;
  return n;
}

// Decodes from a freshly allocated buffer of exactly `size` bytes, so that AddressSanitizer
// sees any read past the end.
inline wavemesh::Status decodeExact(const uint8_t* data, size_t size,
                                    wavemesh::DecodedMesh* out, int level = -1) {
  std::unique_ptr<uint8_t[]> copy(new uint8_t[size == 0 ? 1 : size]);
  if (size > 0) std::memcpy(copy.get(), data, size);
  // A zero-length buffer is passed as a null pointer: there is nothing to read.
  return wavemesh::decode(size == 0 ? nullptr : copy.get(), size, out, level);
}

}  // namespace wavemesh_test

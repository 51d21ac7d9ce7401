// The stream header and the chunk framing, written by the encoder and parsed by the decoder
// and by readInfo (layout in stream_format.h and spec/bitstream.md).
#pragma once

#include <cstdint>
#include <vector>

#include "attribute_values.h"
#include "quantization.h"
#include "wavemesh/wavemesh.h"

namespace wavemesh {

struct LevelEntry {
  uint64_t chunkBytes = 0;       // the chunk with its check
  uint32_t vertices = 0;         // vertices of the connectivity at this level
  uint32_t triangles = 0;        // decoded triangles at this level
  uint32_t outputVertices = 0;   // vertices of the decoded mesh (wedges) at this level
};

struct StreamHeader {
  Grid grid;
  uint32_t fullVertices = 0;   // after the side data: the lossless output (wedges)
  uint32_t fullTriangles = 0;
  std::vector<LevelEntry> levels;  // level 0 = base
  std::vector<AttributeLayout> attributes;
  uint32_t streamId = 0;       // CRC-32C of all the chunks without their checks (which depend on it)
};

constexpr size_t kCheckBytes = 4;  // the CRC-32C at the end of the header and of each chunk

// Writes the header, its check included.
void writeHeader(const StreamHeader& h, std::vector<uint8_t>* out);

// Parses and validates the header at the start of data[0, size), its check included. On
// success sets *headerBytes. Returns kTruncated when more bytes are needed to finish it.
Status parseHeader(const uint8_t* data, size_t size, StreamHeader* h, size_t* headerBytes);

struct SubStream {
  uint8_t kind = 0;
  const uint8_t* data = nullptr;
  size_t size = 0;
};

// The check that ends chunk `level`: CRC-32C of the stream id and the level (u32 each,
// little-endian) followed by the chunk's bytes before the check.
uint32_t chunkCheck(uint32_t streamId, uint32_t level, const uint8_t* data, size_t size);
// Whether a complete chunk (check included) carries its check.
bool chunkCheckOk(uint32_t streamId, uint32_t level, const uint8_t* data, size_t size);

// Appends a sub-stream { kind, varint size, payload } to a chunk.
void appendSubStream(uint8_t kind, const std::vector<uint8_t>& payload, std::vector<uint8_t>* chunk);
// Splits a complete chunk (without its check) into its sub-streams; fails on a framing error.
bool splitChunk(const uint8_t* data, size_t size, std::vector<SubStream>* parts);
// The sub-stream of `kind` (the first one), or nullptr.
const SubStream* findSubStream(const std::vector<SubStream>& parts, uint8_t kind);

}  // namespace wavemesh

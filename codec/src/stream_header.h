// The stream header and the chunk framing, written by the encoder and parsed by the decoder
// and by readInfo (layout in stream_format.h and spec/bitstream.md).
#pragma once

#include <cstdint>
#include <vector>

#include "quantization.h"
#include "wavemesh/wavemesh.h"

namespace wavemesh {

struct LevelEntry {
  uint64_t chunkBytes = 0;
  uint32_t vertices = 0;   // decoded vertices at this level
  uint32_t triangles = 0;  // decoded triangles at this level
};

struct StreamHeader {
  Grid grid;
  uint32_t fullVertices = 0;   // after the side data: the lossless output
  uint32_t fullTriangles = 0;
  std::vector<LevelEntry> levels;  // level 0 = base
};

void writeHeader(const StreamHeader& h, std::vector<uint8_t>* out);

// Parses and validates the header at the start of data[0, size). On success sets
// *headerBytes. Returns kTruncated when more bytes are needed to finish the header.
Status parseHeader(const uint8_t* data, size_t size, StreamHeader* h, size_t* headerBytes);

struct SubStream {
  uint8_t kind = 0;
  const uint8_t* data = nullptr;
  size_t size = 0;
};

// Appends a sub-stream { kind, varint size, payload } to a chunk.
void appendSubStream(uint8_t kind, const std::vector<uint8_t>& payload, std::vector<uint8_t>* chunk);
// Splits a complete chunk into its sub-streams; fails on a framing error.
bool splitChunk(const uint8_t* data, size_t size, std::vector<SubStream>* parts);
// The sub-stream of `kind` (the first one), or nullptr.
const SubStream* findSubStream(const std::vector<SubStream>& parts, uint8_t kind);

}  // namespace wavemesh

// KHR_draco_mesh_compression streams through libdraco's bare Encoder and Decoder (never its
// glTF I/O, which carries its own tinygltf). No Draco type leaves draco_bridge.cpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "accessor_data.h"

namespace wavemesh {
namespace gltf {
namespace detail {

// An attribute wanted from a decoded stream: its Draco unique id and the accessor format
// its values are converted to. `dense` receives one element per decoded point.
struct DracoOutput {
  uint32_t unique_id = 0;
  ElementFormat format;
  std::vector<uint8_t> dense;
};

// What a primitive's accessors say its stream decodes to (KHR_draco_mesh_compression: the
// decoded point count is the attribute accessors' count, and the index accessor's count is 3
// x the faces); -1: not known (a stream the caller has just written, a primitive without
// indices).
struct DracoExpected {
  int64_t points = -1;
  int64_t indices = -1;
};

// Reads the header and the connectivity counts of a Draco mesh stream, before libdraco sees
// it: the "DRACO" magic, bitstream version 2.2, a triangle mesh, sequential or edgebreaker
// encoding, the metadata it may carry, then the counts of points (sequential) or
// connectivity vertices (edgebreaker) and of faces, checked against `expected` and against
// the stream's bytes. False with `why` naming the first problem.
bool dracoCheckHeader(const uint8_t* data, size_t size, const DracoExpected& expected, std::string* why);

// Decodes a Draco mesh stream: its points, triangles (point ids) and the attributes asked
// for. The header is checked first (dracoCheckHeader), and the decoded counts against
// `expected` after.
bool dracoDecode(const uint8_t* data, size_t size, std::vector<DracoOutput>* attributes, size_t* points,
                 std::vector<uint32_t>* triangles, std::string* why, const DracoExpected& expected = DracoExpected());

// Decodes a stream and drops the result: for timing.
bool dracoDecodeOnly(const uint8_t* data, size_t size, std::string* why);

// An attribute to encode: glTF semantic, dense values, their format.
struct DracoInput {
  std::string semantic;
  const std::vector<uint8_t>* dense = nullptr;
  ElementFormat format;
};

// Draco's quantization bits per kind of attribute (0: that kind unquantized, exact); float
// attributes only, as Draco quantizes.
struct DracoBits {
  int position = 14, normal = 10, texcoord = 12, color = 8, generic = 12;
};

// Encodes `points` points with `attributes` and the triangles, each kind quantized at
// `bits`. `level` is Draco's compression level 0..10. unique_ids[i] is the Draco unique id
// of attributes[i].
bool dracoEncode(size_t points, const std::vector<uint32_t>& triangles, const std::vector<DracoInput>& attributes,
                 const DracoBits& bits, int level, std::vector<uint8_t>* out, std::vector<uint32_t>* unique_ids,
                 std::string* why);

}  // namespace detail
}  // namespace gltf
}  // namespace wavemesh

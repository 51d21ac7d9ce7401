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

// Decodes a Draco mesh stream: its points, triangles (point ids) and the attributes asked for.
bool dracoDecode(const uint8_t* data, size_t size, std::vector<DracoOutput>* attributes, size_t* points,
                 std::vector<uint32_t>* triangles, std::string* why);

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

// Attribute values as the stream codes them: every attribute becomes a few integer
// channels per vertex (spec/bitstream.md 8.1), predicted and range coded like positions.
//
//   kExact, integer types:  one channel per component, the value itself (uint32 values
//                           above 2^31 - 1 wrap to negative channels; arithmetic is modulo 2^32)
//   kExact, float:          one channel per component, the float's bits in an order-keeping
//                           integer (+0 is 0, -0 is -1, larger floats larger integers)
//   kGrid:                  one channel per component, 0 .. 2^bits - 1
//   kOctahedral:            u, v in 0 .. 2^bits - 1, and for 4 components a sign channel
//                           (0: w >= 0, 1: w < 0)
//   kWeights:               components - 1 channels in 0 .. 2^bits - 1; the last weight is
//                           what the others leave of 2^bits - 1
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "byte_io.h"
#include "wavemesh/wavemesh.h"

namespace wavemesh {

// One attribute's description and the parameters of its quantization (the stream header's
// attribute record).
struct AttributeLayout {
  VertexAttribute desc;     // without data
  int channels = 0;
  float origin[4] = {0, 0, 0, 0};  // kGrid
  float step = 0;                  // kGrid
};

// Checks an attribute given to the encoder (type, components, quantization, bits, size).
Status checkAttribute(const VertexAttribute& a, size_t vertexCount);

// The encoder's quantization of attribute `a` (checked): its layout, and `channels` values
// per vertex appended to `out` for every vertex (vertices not flagged in `used` get zeros).
Status quantizeAttribute(const VertexAttribute& a, const std::vector<uint8_t>& used, AttributeLayout* layout,
                         std::vector<int32_t>* out);

// The decoder's values of `count` vertices: channel values at channels[i * stride + offset ..]
// turned back into `layout.desc.component_type` values appended to `out`.
void dequantizeAttribute(const AttributeLayout& layout, const int32_t* channels, size_t count, size_t stride,
                         size_t offset, std::vector<uint8_t>* out);

// Whether a decoded channel value is one the quantization can produce (the decoder's check).
bool channelInRange(const AttributeLayout& layout, int channel, int32_t value);
// A vertex's channels of a kWeights attribute leave a non-negative last weight.
bool weightsInRange(const AttributeLayout& layout, const int32_t* channels);

// Octahedral coordinates (spec 8.1): the vector (any length but 0, which gives +z) projected
// on |x| + |y| + |z| = 1, the lower half folded over the upper, then [-1, 1] mapped to
// 0 .. 2^bits - 1 with rounding, in double arithmetic. The encoder's quantization of normals,
// and both sides' normal prediction from the geometry (wedges.h).
void octahedralCoordinates(double x, double y, double z, int bits, int32_t* u, int32_t* v);

// How far right channel differences are shifted before they are compared across
// attributes (the seams' consistency measure, spec 8.4): about 10 significant bits each.
int channelShift(const AttributeLayout& layout);

// The header's attribute records.
void writeAttributeLayouts(const std::vector<AttributeLayout>& layouts, ByteWriter* w);
// Fails with a message on an impossible record.
bool parseAttributeLayouts(ByteReader* r, std::vector<AttributeLayout>* layouts, std::string* why);

}  // namespace wavemesh

// Accessor data: element formats, reading (strides, sparse parts, normalization) and writing
// the dense, vertex-buffer-aligned arrays this library produces.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "gltf_common.h"

namespace wavemesh {
namespace gltf {
namespace detail {

class Workspace;

constexpr int kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123, kUnsignedInt = 5125,
              kFloat = 5126;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

struct ElementFormat {
  int component_type = 0;
  int component_size = 0;
  int components = 0;       // 1 (SCALAR) .. 16 (MAT4)
  size_t element_size = 0;  // bytes of one element, matrix column padding included
  bool normalized = false;
  bool padded = false;      // a matrix whose columns are padded to 4 bytes
  std::string type;
};

// The format of an accessor; fails (ACCESSOR_INVALID at `pointer`) on a bad type or
// component type.
ElementFormat elementFormat(const Json& accessor, const std::string& pointer);

// The largest accessor without bufferView (all zeros but for its sparse values) that is not
// backed by a compressed stream: 256 MiB.
constexpr uint64_t kMaxZeroAccessorBytes = uint64_t{1} << 28;

// Checks every accessor: format, count, that its elements and sparse parts lie inside their
// buffer views, and that one without bufferView is within kMaxZeroAccessorBytes unless a
// compressed primitive uses it.
void validateAccessors(const Workspace& ws);

// Dense copy of accessor `index`: count * element_size bytes, sparse substitutions applied,
// zeros where there is no bufferView.
std::vector<uint8_t> readElements(const Workspace& ws, size_t index, ElementFormat* format);

// A VEC3 accessor as floats (float, or integer components, normalized or not, as
// KHR_mesh_quantization allows for positions).
std::vector<float> readVec3Floats(const Workspace& ws, size_t index, const std::string& pointer);

// An indices accessor (SCALAR, unsigned byte/short/int) as 32-bit values.
std::vector<uint32_t> readIndexValues(const Workspace& ws, size_t index, const std::string& pointer);

// out[i] = element map[i] of `dense`.
std::vector<uint8_t> gatherElements(const std::vector<uint8_t>& dense, size_t element_size,
                                    const std::vector<uint32_t>& map);

// Sets accessor "min"/"max" from dense data (component values as stored: floats, or the
// integers themselves). Padded matrices get none.
void setMinMax(Json& accessor, const std::vector<uint8_t>& dense, const ElementFormat& format);

// Vertex attribute data for a buffer view: each element padded to a multiple of 4 bytes, as
// glTF requires of vertex attributes. *stride is the padded element size when padding was
// needed, else 0.
std::vector<uint8_t> vertexBufferBytes(const std::vector<uint8_t>& dense, const ElementFormat& format, int* stride);

// The index component type to write for meshes of `vertices` vertices: `preferred` (the
// input's) when every index fits below its maximum value (which glTF reserves), else the
// next wider type.
int indexComponentType(int preferred, size_t vertices);
std::vector<uint8_t> indexBytes(const std::vector<uint32_t>& indices, int component_type);

// Float32 VEC3 data as bytes, and its min/max.
std::vector<uint8_t> floatBytes(const std::vector<float>& values);
void setVec3MinMax(Json& accessor, const std::vector<float>& xyz);

}  // namespace detail
}  // namespace gltf
}  // namespace wavemesh

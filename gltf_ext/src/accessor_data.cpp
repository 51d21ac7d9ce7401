#include "accessor_data.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "workspace.h"

namespace wavemesh {
namespace gltf {
namespace detail {
namespace {

int componentSize(int component_type) {
  switch (component_type) {
    case kByte:
    case kUnsignedByte:
      return 1;
    case kShort:
    case kUnsignedShort:
      return 2;
    case kUnsignedInt:
    case kFloat:
      return 4;
    default:
      return 0;
  }
}

double componentValue(const uint8_t* p, int component_type) {
  switch (component_type) {
    case kByte: {
      int8_t v;
      std::memcpy(&v, p, 1);
      return v;
    }
    case kUnsignedByte:
      return *p;
    case kShort: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case kUnsignedShort: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case kUnsignedInt: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    default: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
}

double normalizedValue(double raw, int component_type) {
  switch (component_type) {
    case kByte:
      return std::max(raw / 127.0, -1.0);
    case kUnsignedByte:
      return raw / 255.0;
    case kShort:
      return std::max(raw / 32767.0, -1.0);
    case kUnsignedShort:
      return raw / 65535.0;
    default:
      return raw;
  }
}

struct Range {
  const std::vector<uint8_t>* bytes = nullptr;
  size_t offset = 0;
  size_t stride = 0;
};

// Where the elements of a dense (non-sparse) accessor lie; checks the range.
Range elementRange(const Workspace& ws, const Json& accessor, const ElementFormat& f, size_t count,
                   const std::string& ptr) {
  Range r;
  const int64_t view = optionalIndex(accessor, "bufferView", ws.viewCount(), ptr, "ACCESSOR_INVALID");
  const uint64_t offset = optionalCount(accessor, "byteOffset", 0, ptr, "ACCESSOR_INVALID");
  if (view < 0) {
    if (accessor.contains("byteOffset") && offset != 0)
      fail("ACCESSOR_INVALID", ptr, "'byteOffset' without a bufferView");
    // All zeros (or compressed data): bounded, since nothing in the file backs the count.
    if (static_cast<uint64_t>(count) * f.element_size > (uint64_t{1} << 31))
      fail("ACCESSOR_INVALID", ptr, "an accessor without bufferView of " + std::to_string(count) + " elements is larger than this library handles");
    return r;
  }
  const Json& viewJson = ws.json()["bufferViews"][static_cast<size_t>(view)];
  const uint64_t stride = optionalCount(viewJson, "byteStride", f.element_size, ptr, "BUFFER_VIEW_INVALID");
  if (stride < f.element_size)
    fail("ACCESSOR_INVALID", ptr, "bufferView " + std::to_string(view) + " has byteStride " + std::to_string(stride) +
                                      ", less than the element size " + std::to_string(f.element_size));
  const std::vector<uint8_t>& bytes = ws.viewBytes(static_cast<size_t>(view));
  if (count == 0) fail("ACCESSOR_INVALID", ptr, "'count' must be positive");
  const uint64_t need = offset + stride * (count - 1) + f.element_size;
  if (count == 0 || need > bytes.size())
    fail("ACCESSOR_INVALID", ptr, std::to_string(count) + " elements from byte " + std::to_string(offset) +
                                      " need " + std::to_string(need) + " bytes, but bufferView " +
                                      std::to_string(view) + " has " + std::to_string(bytes.size()));
  r.bytes = &bytes;
  r.offset = static_cast<size_t>(offset);
  r.stride = static_cast<size_t>(stride);
  return r;
}

struct SparsePart {
  size_t count = 0;
  int index_type = 0;
  const uint8_t* indices = nullptr;
  const uint8_t* values = nullptr;
};

SparsePart sparsePart(const Workspace& ws, const Json& accessor, const ElementFormat& f, size_t count,
                      const std::string& ptr) {
  SparsePart s;
  auto it = accessor.find("sparse");
  if (it == accessor.end()) return s;
  const std::string sp = ptr + "/sparse";
  const Json& sparse = *it;
  if (!sparse.is_object() || !sparse.contains("indices") || !sparse.contains("values") ||
      !sparse["indices"].is_object() || !sparse["values"].is_object())
    fail("ACCESSOR_INVALID", sp, "'sparse' needs 'count', 'indices' and 'values'");
  const uint64_t n = optionalCount(sparse, "count", 0, sp, "ACCESSOR_INVALID");
  if (n == 0 || n > count) fail("ACCESSOR_INVALID", sp, "'count' must be in 1..accessor count");
  const Json& indices = sparse["indices"];
  const Json& values = sparse["values"];
  const int64_t iv = requiredIndex(indices, "bufferView", ws.viewCount(), sp + "/indices", "ACCESSOR_INVALID");
  const int64_t vv = requiredIndex(values, "bufferView", ws.viewCount(), sp + "/values", "ACCESSOR_INVALID");
  const uint64_t io = optionalCount(indices, "byteOffset", 0, sp + "/indices", "ACCESSOR_INVALID");
  const uint64_t vo = optionalCount(values, "byteOffset", 0, sp + "/values", "ACCESSOR_INVALID");
  const int it_type = static_cast<int>(std::min<uint64_t>(integerOr(indices, "componentType", 0), INT32_MAX));
  if (it_type != kUnsignedByte && it_type != kUnsignedShort && it_type != kUnsignedInt)
    fail("ACCESSOR_INVALID", sp + "/indices", "sparse indices must be unsigned byte, short or int");
  const std::vector<uint8_t>& ib = ws.viewBytes(static_cast<size_t>(iv));
  const std::vector<uint8_t>& vb = ws.viewBytes(static_cast<size_t>(vv));
  if (io + n * static_cast<uint64_t>(componentSize(it_type)) > ib.size())
    fail("ACCESSOR_INVALID", sp + "/indices", "sparse indices run past their bufferView");
  if (vo + n * f.element_size > vb.size())
    fail("ACCESSOR_INVALID", sp + "/values", "sparse values run past their bufferView");
  s.count = static_cast<size_t>(n);
  s.index_type = it_type;
  s.indices = ib.data() + io;
  s.values = vb.data() + vo;
  for (size_t k = 0; k < s.count; ++k) {
    const double i = componentValue(s.indices + k * componentSize(it_type), it_type);
    if (i >= static_cast<double>(count))
      fail("ACCESSOR_INVALID", sp + "/indices", "sparse index " + std::to_string(static_cast<uint64_t>(i)) +
                                                    " is not below the accessor count " + std::to_string(count));
  }
  return s;
}

size_t accessorCount(const Json& accessor, const std::string& ptr) {
  const uint64_t count = optionalCount(accessor, "count", 0, ptr, "ACCESSOR_INVALID");
  if (!accessor.contains("count") || count == 0) fail("ACCESSOR_INVALID", ptr, "'count' must be a positive integer");
  if (count > (uint64_t{1} << 32)) fail("ACCESSOR_INVALID", ptr, "'count' is larger than this library handles");
  return static_cast<size_t>(count);
}

}  // namespace

ElementFormat elementFormat(const Json& accessor, const std::string& ptr) {
  if (!accessor.is_object()) fail("ACCESSOR_INVALID", ptr, "an accessor must be an object");
  ElementFormat f;
  f.component_type = static_cast<int>(std::min<uint64_t>(integerOr(accessor, "componentType", 0), INT32_MAX));
  f.component_size = componentSize(f.component_type);
  if (f.component_size == 0)
    fail("ACCESSOR_INVALID", ptr + "/componentType", "unknown componentType " + std::to_string(f.component_type));
  f.type = accessor.value("type", std::string());
  int columns = 1, rows = 1;
  if (f.type == "SCALAR") {
    rows = 1;
  } else if (f.type == "VEC2") {
    rows = 2;
  } else if (f.type == "VEC3") {
    rows = 3;
  } else if (f.type == "VEC4") {
    rows = 4;
  } else if (f.type == "MAT2") {
    rows = columns = 2;
  } else if (f.type == "MAT3") {
    rows = columns = 3;
  } else if (f.type == "MAT4") {
    rows = columns = 4;
  } else {
    fail("ACCESSOR_INVALID", ptr + "/type", "unknown type '" + f.type + "'");
  }
  f.components = rows * columns;
  f.normalized = accessor.value("normalized", false);
  size_t column = static_cast<size_t>(rows * f.component_size);
  if (columns > 1 && column % 4 != 0) {
    column = (column + 3) / 4 * 4;
    f.padded = true;
  }
  f.element_size = column * static_cast<size_t>(columns);
  return f;
}

void validateAccessors(const Workspace& ws) {
  const Json& accessors = arrayOrEmpty(ws.json(), "accessors");
  // Accessors a compressed primitive uses: a stream, not the file, backs their count.
  std::vector<uint8_t> streamBacked(accessors.size(), 0);
  for (const Json& mesh : arrayOrEmpty(ws.json(), "meshes")) {
    if (!mesh.is_object()) continue;
    for (const Json& p : arrayOrEmpty(mesh, "primitives")) {
      if (!p.is_object() || !p.contains("extensions") || !p["extensions"].is_object()) continue;
      if (!p["extensions"].contains(kExtensionName) && !p["extensions"].contains(kDracoExtensionName)) continue;
      auto mark = [&](const Json& index) {
        if (index.is_number_integer() && index.get<int64_t>() >= 0 && static_cast<uint64_t>(index.get<int64_t>()) < accessors.size())
          streamBacked[static_cast<size_t>(index.get<int64_t>())] = 1;
      };
      if (p.contains("indices")) mark(p["indices"]);
      if (p.contains("attributes") && p["attributes"].is_object())
        for (const auto& [name, index] : p["attributes"].items()) mark(index);
    }
  }
  for (size_t i = 0; i < accessors.size(); ++i) {
    const std::string ptr = pointerOf("accessors", i);
    const ElementFormat f = elementFormat(accessors[i], ptr);
    const size_t count = accessorCount(accessors[i], ptr);
    // Without a bufferView an accessor is zeros (plus its sparse values): a few bytes of JSON
    // must not make the library allocate and process gigabytes.
    if (!accessors[i].contains("bufferView") && !streamBacked[i] &&
        static_cast<uint64_t>(count) * f.element_size > kMaxZeroAccessorBytes)
      fail("ACCESSOR_INVALID", ptr, "an accessor without bufferView of " + std::to_string(count) + " elements (" +
                                        std::to_string(static_cast<uint64_t>(count) * f.element_size) +
                                        " bytes) is larger than this library handles (" +
                                        std::to_string(kMaxZeroAccessorBytes >> 20) + " MiB)");
    elementRange(ws, accessors[i], f, count, ptr);
    sparsePart(ws, accessors[i], f, count, ptr);
  }
}

std::vector<uint8_t> readElements(const Workspace& ws, size_t index, ElementFormat* format) {
  const std::string ptr = pointerOf("accessors", index);
  const Json& accessor = ws.json()["accessors"][index];
  const ElementFormat f = elementFormat(accessor, ptr);
  const size_t count = accessorCount(accessor, ptr);
  std::vector<uint8_t> out(count * f.element_size, 0);
  const Range r = elementRange(ws, accessor, f, count, ptr);
  if (r.bytes) {
    for (size_t e = 0; e < count; ++e)
      std::memcpy(&out[e * f.element_size], r.bytes->data() + r.offset + e * r.stride, f.element_size);
  }
  const SparsePart s = sparsePart(ws, accessor, f, count, ptr);
  for (size_t k = 0; k < s.count; ++k) {
    const size_t e = static_cast<size_t>(componentValue(s.indices + k * componentSize(s.index_type), s.index_type));
    std::memcpy(&out[e * f.element_size], s.values + k * f.element_size, f.element_size);
  }
  if (format) *format = f;
  return out;
}

std::vector<float> readVec3Floats(const Workspace& ws, size_t index, const std::string& pointer) {
  ElementFormat f;
  const std::vector<uint8_t> data = readElements(ws, index, &f);
  if (f.type != "VEC3" || f.component_type == kUnsignedInt)
    fail("ACCESSOR_INVALID", pointer, "POSITION must be VEC3 of floats (or of quantized integers)");
  const size_t count = data.size() / f.element_size;
  std::vector<float> out(3 * count);
  for (size_t e = 0; e < count; ++e) {
    for (int c = 0; c < 3; ++c) {
      const double raw = componentValue(&data[e * f.element_size + c * f.component_size], f.component_type);
      out[3 * e + c] = static_cast<float>(f.normalized ? normalizedValue(raw, f.component_type) : raw);
    }
  }
  return out;
}

std::vector<uint32_t> readIndexValues(const Workspace& ws, size_t index, const std::string& pointer) {
  ElementFormat f;
  const std::vector<uint8_t> data = readElements(ws, index, &f);
  if (f.type != "SCALAR" || f.normalized ||
      (f.component_type != kUnsignedByte && f.component_type != kUnsignedShort && f.component_type != kUnsignedInt))
    fail("ACCESSOR_INVALID", pointer, "indices must be SCALAR unsigned byte, short or int, not normalized");
  const size_t count = data.size() / f.element_size;
  std::vector<uint32_t> out(count);
  for (size_t e = 0; e < count; ++e)
    out[e] = static_cast<uint32_t>(componentValue(&data[e * f.element_size], f.component_type));
  return out;
}

std::vector<uint8_t> gatherElements(const std::vector<uint8_t>& dense, size_t element_size,
                                    const std::vector<uint32_t>& map) {
  std::vector<uint8_t> out(map.size() * element_size);
  for (size_t i = 0; i < map.size(); ++i)
    std::memcpy(&out[i * element_size], &dense[static_cast<size_t>(map[i]) * element_size], element_size);
  return out;
}

void setMinMax(Json& accessor, const std::vector<uint8_t>& dense, const ElementFormat& f) {
  if (f.padded || dense.empty()) {
    accessor.erase("min");
    accessor.erase("max");
    return;
  }
  const size_t count = dense.size() / f.element_size;
  std::vector<double> lo(f.components, std::numeric_limits<double>::infinity());
  std::vector<double> hi(f.components, -std::numeric_limits<double>::infinity());
  for (size_t e = 0; e < count; ++e) {
    for (int c = 0; c < f.components; ++c) {
      const double v = componentValue(&dense[e * f.element_size + c * f.component_size], f.component_type);
      if (std::isnan(v)) continue;
      lo[c] = std::min(lo[c], v);
      hi[c] = std::max(hi[c], v);
    }
  }
  Json mn = Json::array(), mx = Json::array();
  for (int c = 0; c < f.components; ++c) {
    if (f.component_type == kFloat) {
      mn.push_back(lo[c]);
      mx.push_back(hi[c]);
    } else {
      mn.push_back(static_cast<int64_t>(lo[c]));
      mx.push_back(static_cast<int64_t>(hi[c]));
    }
  }
  accessor["min"] = std::move(mn);
  accessor["max"] = std::move(mx);
}

std::vector<uint8_t> vertexBufferBytes(const std::vector<uint8_t>& dense, const ElementFormat& f, int* stride) {
  const size_t padded = (f.element_size + 3) / 4 * 4;
  if (padded == f.element_size) {
    *stride = 0;
    return dense;
  }
  *stride = static_cast<int>(padded);
  const size_t count = dense.size() / f.element_size;
  std::vector<uint8_t> out(count * padded, 0);
  for (size_t e = 0; e < count; ++e) std::memcpy(&out[e * padded], &dense[e * f.element_size], f.element_size);
  return out;
}

int indexComponentType(int preferred, size_t vertices) {
  // The largest index is vertices - 1; it must stay below the type's maximum value.
  if (preferred == kUnsignedByte && vertices <= 0xFF) return kUnsignedByte;
  if ((preferred == kUnsignedByte || preferred == kUnsignedShort) && vertices <= 0xFFFF) return kUnsignedShort;
  return kUnsignedInt;
}

std::vector<uint8_t> indexBytes(const std::vector<uint32_t>& indices, int component_type) {
  const int size = componentSize(component_type);
  std::vector<uint8_t> out(indices.size() * static_cast<size_t>(size));
  for (size_t i = 0; i < indices.size(); ++i) {
    const uint32_t v = indices[i];
    if (size == 1) {
      out[i] = static_cast<uint8_t>(v);
    } else if (size == 2) {
      const uint16_t s = static_cast<uint16_t>(v);
      std::memcpy(&out[2 * i], &s, 2);
    } else {
      std::memcpy(&out[4 * i], &v, 4);
    }
  }
  return out;
}

std::vector<uint8_t> floatBytes(const std::vector<float>& values) {
  std::vector<uint8_t> out(values.size() * sizeof(float));
  if (!values.empty()) std::memcpy(out.data(), values.data(), out.size());
  return out;
}

void setVec3MinMax(Json& accessor, const std::vector<float>& xyz) {
  float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (size_t i = 0; i + 2 < xyz.size(); i += 3)
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], xyz[i + c]);
      hi[c] = std::max(hi[c], xyz[i + c]);
    }
  accessor["min"] = Json::array({lo[0], lo[1], lo[2]});
  accessor["max"] = Json::array({hi[0], hi[1], hi[2]});
}

}  // namespace detail
}  // namespace gltf
}  // namespace wavemesh

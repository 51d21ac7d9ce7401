#include "draco_bridge.h"

#include <cmath>
#include <cstring>
#include <string>
#include <memory>

#include "draco/compression/decode.h"
#include "draco/compression/encode.h"
#include "draco/mesh/mesh.h"

namespace wavemesh {
namespace gltf {
namespace detail {
namespace {

template <typename T>
bool convertInto(const draco::PointAttribute& attribute, draco::AttributeValueIndex value, int components,
                 uint8_t* out) {
  T tmp[16];
  if (!attribute.ConvertValue<T>(value, static_cast<int8_t>(components), tmp)) return false;
  std::memcpy(out, tmp, sizeof(T) * static_cast<size_t>(components));
  return true;
}

bool convertElement(const draco::PointAttribute& attribute, draco::AttributeValueIndex value, const ElementFormat& f,
                    uint8_t* out) {
  switch (f.component_type) {
    case kByte:
      return convertInto<int8_t>(attribute, value, f.components, out);
    case kUnsignedByte:
      return convertInto<uint8_t>(attribute, value, f.components, out);
    case kShort:
      return convertInto<int16_t>(attribute, value, f.components, out);
    case kUnsignedShort:
      return convertInto<uint16_t>(attribute, value, f.components, out);
    case kUnsignedInt:
      return convertInto<uint32_t>(attribute, value, f.components, out);
    case kFloat:
      return convertInto<float>(attribute, value, f.components, out);
    default:
      return false;
  }
}

draco::DataType dracoType(int component_type) {
  switch (component_type) {
    case kByte:
      return draco::DT_INT8;
    case kUnsignedByte:
      return draco::DT_UINT8;
    case kShort:
      return draco::DT_INT16;
    case kUnsignedShort:
      return draco::DT_UINT16;
    case kUnsignedInt:
      return draco::DT_UINT32;
    default:
      return draco::DT_FLOAT32;
  }
}

draco::GeometryAttribute::Type dracoSemantic(const std::string& semantic) {
  if (semantic == "POSITION") return draco::GeometryAttribute::POSITION;
  if (semantic == "NORMAL") return draco::GeometryAttribute::NORMAL;
  if (semantic.compare(0, 9, "TEXCOORD_") == 0) return draco::GeometryAttribute::TEX_COORD;
  if (semantic.compare(0, 6, "COLOR_") == 0) return draco::GeometryAttribute::COLOR;
  return draco::GeometryAttribute::GENERIC;
}

// Draco quantizes float attributes in float arithmetic, and libdraco 1.5.5's encoder reads out
// of bounds on a NaN or infinite value, or on a range that overflows a float (found by fuzzing
// the glTF encoder). Such an attribute is refused before Draco sees it: the primitive then
// stays as it came, with the caller's warning.
bool dracoCanTake(const DracoInput& a, size_t points, bool quantized, std::string* why) {
  if (a.format.component_type != 5126) return true;  // FLOAT; integers are taken as they are
  const int n = a.format.components;
  std::vector<float> lo(static_cast<size_t>(n), 0.0f), hi(static_cast<size_t>(n), 0.0f);
  for (size_t p = 0; p < points; ++p)
    for (int c = 0; c < n; ++c) {
      float x;
      std::memcpy(&x, a.dense->data() + p * a.format.element_size + 4 * static_cast<size_t>(c), 4);
      if (!std::isfinite(x)) {
        *why = "attribute " + a.semantic + ", vertex " + std::to_string(p) + ": a value that is not finite, which Draco cannot encode";
        return false;
      }
      if (p == 0 || x < lo[c]) lo[c] = x;
      if (p == 0 || x > hi[c]) hi[c] = x;
    }
  for (int c = 0; c < n && quantized; ++c)
    if (!std::isfinite(hi[c] - lo[c])) {
      *why = "attribute " + a.semantic + ": values spanning more than a float holds, which Draco cannot quantize";
      return false;
    }
  return true;
}

}  // namespace

bool dracoDecode(const uint8_t* data, size_t size, std::vector<DracoOutput>* attributes, size_t* points,
                 std::vector<uint32_t>* triangles, std::string* why) {
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(data), size);
  auto type = draco::Decoder::GetEncodedGeometryType(&buffer);
  if (!type.ok() || type.value() != draco::TRIANGULAR_MESH) {
    *why = type.ok() ? "the Draco stream is not a triangle mesh" : "not a Draco stream: " + type.status().error_msg_string();
    return false;
  }
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) {
    *why = "Draco: " + decoded.status().error_msg_string();
    return false;
  }
  const draco::Mesh& mesh = *decoded.value();
  *points = mesh.num_points();
  triangles->resize(3 * static_cast<size_t>(mesh.num_faces()));
  for (draco::FaceIndex f(0); f < mesh.num_faces(); ++f) {
    const draco::Mesh::Face& face = mesh.face(f);
    for (int k = 0; k < 3; ++k) (*triangles)[3 * f.value() + k] = face[k].value();
  }
  for (DracoOutput& a : *attributes) {
    const draco::PointAttribute* attribute = mesh.GetAttributeByUniqueId(a.unique_id);
    if (!attribute) {
      *why = "the Draco stream has no attribute with id " + std::to_string(a.unique_id);
      return false;
    }
    if (a.format.padded || attribute->num_components() < a.format.components) {
      *why = "Draco attribute " + std::to_string(a.unique_id) + " has " + std::to_string(attribute->num_components()) +
             " components, the accessor needs " + std::to_string(a.format.components);
      return false;
    }
    a.dense.assign(*points * a.format.element_size, 0);
    for (draco::PointIndex p(0); p < mesh.num_points(); ++p) {
      if (!convertElement(*attribute, attribute->mapped_index(p), a.format, &a.dense[p.value() * a.format.element_size])) {
        *why = "Draco attribute " + std::to_string(a.unique_id) + " cannot be converted to the accessor's type";
        return false;
      }
    }
  }
  return true;
}

bool dracoDecodeOnly(const uint8_t* data, size_t size, std::string* why) {
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(data), size);
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) {
    *why = "Draco: " + decoded.status().error_msg_string();
    return false;
  }
  return true;
}

bool dracoEncode(size_t points, const std::vector<uint32_t>& triangles, const std::vector<DracoInput>& attributes,
                 const DracoBits& bits, int level, std::vector<uint8_t>* out, std::vector<uint32_t>* unique_ids,
                 std::string* why) {
  const std::pair<draco::GeometryAttribute::Type, int> kinds[] = {{draco::GeometryAttribute::POSITION, bits.position},
                                                                  {draco::GeometryAttribute::NORMAL, bits.normal},
                                                                  {draco::GeometryAttribute::TEX_COORD, bits.texcoord},
                                                                  {draco::GeometryAttribute::COLOR, bits.color},
                                                                  {draco::GeometryAttribute::GENERIC, bits.generic}};
  draco::Mesh mesh;
  mesh.set_num_points(static_cast<uint32_t>(points));
  unique_ids->clear();
  for (const DracoInput& a : attributes) {
    if (a.format.padded) {
      *why = "Draco cannot store matrix attribute " + a.semantic;
      return false;
    }
    bool quantized = false;
    for (const auto& [kind, b] : kinds) quantized = quantized || (kind == dracoSemantic(a.semantic) && b > 0);
    if (!dracoCanTake(a, points, quantized, why)) return false;
    draco::GeometryAttribute ga;
    ga.Init(dracoSemantic(a.semantic), nullptr, static_cast<int8_t>(a.format.components),
            dracoType(a.format.component_type), a.format.normalized, static_cast<int64_t>(a.format.element_size), 0);
    const int id = mesh.AddAttribute(ga, true, static_cast<uint32_t>(points));
    draco::PointAttribute* attribute = mesh.attribute(id);
    for (size_t p = 0; p < points; ++p)
      attribute->SetAttributeValue(draco::AttributeValueIndex(static_cast<uint32_t>(p)),
                                   a.dense->data() + p * a.format.element_size);
    unique_ids->push_back(attribute->unique_id());
  }
  const size_t faces = triangles.size() / 3;
  mesh.SetNumFaces(faces);
  for (size_t f = 0; f < faces; ++f)
    mesh.SetFace(draco::FaceIndex(static_cast<uint32_t>(f)),
                 {{draco::PointIndex(triangles[3 * f]), draco::PointIndex(triangles[3 * f + 1]),
                   draco::PointIndex(triangles[3 * f + 2])}});
  // As Draco's own glTF and JavaScript encoders do (and so `gltf-transform draco`): equal
  // attribute values and then equal points merged, so that split vertices are not seams.
  if (!mesh.DeduplicateAttributeValues()) {
    *why = "Draco could not deduplicate the attribute values";
    return false;
  }
  mesh.DeduplicatePointIds();
  draco::Encoder encoder;
  for (const auto& [kind, b] : kinds)
    if (b > 0) encoder.SetAttributeQuantization(kind, b);
  encoder.SetSpeedOptions(10 - level, 10 - level);
  draco::EncoderBuffer buffer;
  const draco::Status status = encoder.EncodeMeshToBuffer(mesh, &buffer);
  if (!status.ok()) {
    *why = "Draco: " + status.error_msg_string();
    return false;
  }
  out->assign(buffer.data(), buffer.data() + buffer.size());
  return true;
}

}  // namespace detail
}  // namespace gltf
}  // namespace wavemesh

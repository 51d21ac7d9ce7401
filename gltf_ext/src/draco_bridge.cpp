#include "draco_bridge.h"

#include <cmath>
#include <cstring>
#include <string>
#include <memory>

#include "draco/compression/decode.h"
#include "draco/compression/encode.h"
#include "draco/core/varint_decoding.h"
#include "draco/mesh/mesh.h"
#include "draco/metadata/geometry_metadata.h"
#include "draco/metadata/metadata_decoder.h"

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

// The most faces (or points) a stream may claim per byte of it. Draco codes a regular mesh in
// well under a bit per face (a flat 400 x 400 grid: 318,402 faces in 12,808 bytes, 25 per
// byte), so the bound is far above any real stream and only stops counts that no bytes could
// hold, before libdraco allocates for them (about 40 bytes per face for its corner table).
constexpr uint64_t kMaxCountPerByte = 1024;

}  // namespace

// Field by field as the Draco bitstream specification (version 2.2) lays them out and as
// libdraco 1.5.5 reads them (draco/compression/config/compression_shared.h: DracoHeader).
// Older bitstreams (1.x to 2.1, written by Draco before 1.3) put their counts elsewhere: they
// are left to libdraco unchecked, as before this check (refusing them would break assets that
// decoded); newer ones are refused by name (libdraco 1.5.5 cannot read them either).
bool dracoCheckHeader(const uint8_t* data, size_t size, const DracoExpected& expected, std::string* why) {
  if (size < 11 || std::memcmp(data, "DRACO", 5) != 0) {
    *why = "not a Draco stream: it does not start with the DRACO magic and an 11-byte header";
    return false;
  }
  const int major = data[5], minor = data[6];
  const int type = data[7], method = data[8];
  const unsigned flags = data[9] | static_cast<unsigned>(data[10]) << 8;
  if (major < 2 || (major == 2 && minor < 2)) return true;
  if (major != 2 || minor != 2) {
    *why = "Draco bitstream version " + std::to_string(major) + "." + std::to_string(minor) +
           " is not supported (2.2 is the newest libdraco 1.5.5 reads)";
    return false;
  }
  if (type != draco::TRIANGULAR_MESH) {
    *why = type == draco::POINT_CLOUD ? "the Draco stream is a point cloud, not a triangle mesh"
                                      : "the Draco stream has unknown encoder type " + std::to_string(type);
    return false;
  }
  if (method != draco::MESH_SEQUENTIAL_ENCODING && method != draco::MESH_EDGEBREAKER_ENCODING) {
    *why = "the Draco stream has unknown mesh encoding method " + std::to_string(method);
    return false;
  }
  if ((flags & ~static_cast<unsigned>(METADATA_FLAG_MASK)) != 0) {
    *why = "the Draco header has unknown flags " + std::to_string(flags);
    return false;
  }
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(data), size, DRACO_BITSTREAM_VERSION(major, minor));
  buffer.Advance(11);
  if (flags & METADATA_FLAG_MASK) {
    // Skipped with libdraco's own reader: its entries are bounded by the bytes they take.
    draco::MetadataDecoder metadata;
    draco::GeometryMetadata skipped;
    if (!metadata.DecodeGeometryMetadata(&buffer, &skipped)) {
      *why = "the Draco stream's metadata is truncated or malformed";
      return false;
    }
  }
  uint32_t points = 0, faces = 0;
  const char* pointsName = "points";
  if (method == draco::MESH_SEQUENTIAL_ENCODING) {
    // num_faces, num_points (varints), connectivity_method (0 compressed, 1 uncompressed).
    uint8_t connectivity = 0;
    if (!draco::DecodeVarint(&faces, &buffer) || !draco::DecodeVarint(&points, &buffer) || !buffer.Decode(&connectivity)) {
      *why = "the Draco stream ends inside its connectivity header";
      return false;
    }
    if (connectivity > 1) {
      *why = "the Draco stream has unknown sequential connectivity method " + std::to_string(connectivity);
      return false;
    }
  } else {
    // edgebreaker_traversal_type, num_encoded_vertices, num_faces, num_attribute_data,
    // num_encoded_symbols, num_encoded_split_symbols; the relations between them are the
    // ones libdraco requires (MeshEdgebreakerDecoderImpl::DecodeConnectivity).
    pointsName = "connectivity vertices";
    uint8_t traversal = 0, attributeData = 0;
    uint32_t symbols = 0, splits = 0;
    if (!buffer.Decode(&traversal) || !draco::DecodeVarint(&points, &buffer) || !draco::DecodeVarint(&faces, &buffer) ||
        !buffer.Decode(&attributeData) || !draco::DecodeVarint(&symbols, &buffer) || !draco::DecodeVarint(&splits, &buffer)) {
      *why = "the Draco stream ends inside its connectivity header";
      return false;
    }
    if (traversal > 2) {
      *why = "the Draco stream has unknown edgebreaker traversal type " + std::to_string(traversal);
      return false;
    }
    if (points > 3 * static_cast<uint64_t>(faces) || symbols > faces ||
        faces > static_cast<uint64_t>(symbols) + symbols / 3 || splits > symbols) {
      *why = "the Draco connectivity header is inconsistent (" + std::to_string(points) + " vertices, " +
             std::to_string(faces) + " faces, " + std::to_string(symbols) + " symbols, " + std::to_string(splits) +
             " split symbols)";
      return false;
    }
  }
  const uint64_t bound = kMaxCountPerByte * size;
  if (faces > bound || points > bound || faces > 0xFFFFFFFFu / 3) {
    *why = "the Draco stream claims " + std::to_string(faces) + " faces and " + std::to_string(points) + " " + pointsName +
           " in " + std::to_string(size) + " bytes, more than the bytes can hold";
    return false;
  }
  if (expected.indices >= 0 && static_cast<uint64_t>(expected.indices) != 3 * static_cast<uint64_t>(faces)) {
    *why = "the Draco stream has " + std::to_string(faces) + " faces, the index accessor " +
           std::to_string(expected.indices) + " indices (3 per face expected)";
    return false;
  }
  if (expected.points >= 0) {
    // Sequential streams store the point count itself; edgebreaker ones the connectivity
    // vertices, each of which becomes at least one point (more at attribute seams), and
    // every point is some face corner.
    const uint64_t want = static_cast<uint64_t>(expected.points);
    const bool fits = method == draco::MESH_SEQUENTIAL_ENCODING ? want == points
                                                                : want >= points && want <= 3 * static_cast<uint64_t>(faces);
    if (!fits) {
      *why = "the Draco stream has " + std::to_string(points) + " " + pointsName + " (" + std::to_string(faces) +
             " faces), the attribute accessors " + std::to_string(expected.points) + " elements";
      return false;
    }
  }
  return true;
}

bool dracoDecode(const uint8_t* data, size_t size, std::vector<DracoOutput>* attributes, size_t* points,
                 std::vector<uint32_t>* triangles, std::string* why, const DracoExpected& expected) {
  if (!dracoCheckHeader(data, size, expected, why)) return false;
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
  // The header's counts matched; libdraco's own count of points (seams) must match too.
  if ((expected.points >= 0 && mesh.num_points() != static_cast<uint64_t>(expected.points)) ||
      (expected.indices >= 0 && 3 * static_cast<uint64_t>(mesh.num_faces()) != static_cast<uint64_t>(expected.indices))) {
    *why = "the Draco stream decodes to " + std::to_string(mesh.num_points()) + " points and " +
           std::to_string(mesh.num_faces()) + " faces, the accessors have " + std::to_string(expected.points) +
           " elements and " + std::to_string(expected.indices) + " indices";
    return false;
  }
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
  if (!dracoCheckHeader(data, size, DracoExpected(), why)) return false;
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

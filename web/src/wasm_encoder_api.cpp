// The C ABI of the WebAssembly encoder (dist/wavemesh_encoder.*): wavemesh::encode over a
// mesh that JavaScript fills in pieces. The encoder module also links src/wasm_api.cpp, so
// the same instance decodes (the glTF-Transform extension decodes what it just encoded, as
// gltf-transcode does). Nothing throws (-fno-exceptions); every entry point returns a status
// code, and the message of the last error stays readable until the encoder is freed.
//
//   WmEncoder* e = wm_encoder_new();
//   wm_encoder_set_geometry(e, positions, vertexCount, indices, indexCount);
//   wm_encoder_add_attribute(e, id, componentType, components, normalized, quantization, bits, data, byteLength);
//   wm_encoder_run(e, positionBits, weld);      // then wm_encoder_bytes / wm_encoder_level_*
//   wm_encoder_free(e);
#include <wavemesh/wavemesh.h>

#include <cstdint>
#include <string>
#include <vector>

#include <emscripten/emscripten.h>

namespace {

struct WmEncoder {
  wavemesh::Mesh mesh;
  wavemesh::Status status;
  std::vector<uint8_t> bytes;
  wavemesh::StreamInfo info;
};

int32_t fail(WmEncoder* e, std::string message) {
  e->status = wavemesh::Status::Error(wavemesh::StatusCode::kInvalidArgument, std::move(message));
  return static_cast<int32_t>(e->status.code);
}

bool knownComponentType(uint32_t t) {
  return t == wavemesh::kInt8 || t == wavemesh::kUint8 || t == wavemesh::kInt16 || t == wavemesh::kUint16 ||
         t == wavemesh::kUint32 || t == wavemesh::kFloat32;
}

}  // namespace

extern "C" {

EMSCRIPTEN_KEEPALIVE WmEncoder* wm_encoder_new() { return new WmEncoder; }
EMSCRIPTEN_KEEPALIVE void wm_encoder_free(WmEncoder* e) { delete e; }
EMSCRIPTEN_KEEPALIVE int32_t wm_encoder_status(const WmEncoder* e) { return static_cast<int32_t>(e->status.code); }
EMSCRIPTEN_KEEPALIVE const char* wm_encoder_message(const WmEncoder* e) { return e->status.message.c_str(); }

// Copies `vertexCount` xyz float positions and `indexCount` indices (3 per triangle).
EMSCRIPTEN_KEEPALIVE int32_t wm_encoder_set_geometry(WmEncoder* e, const float* positions, uint32_t vertexCount,
                                                     const uint32_t* indices, uint32_t indexCount) {
  e->status = wavemesh::Status::Ok();
  e->mesh.positions.assign(positions, positions + static_cast<size_t>(vertexCount) * 3);
  e->mesh.indices.assign(indices, indices + indexCount);
  return 0;
}

// Copies one vertex attribute: `byteLength` bytes of tightly packed values. Checks what the
// codec would otherwise read wrongly (the layout); the codec checks the rest (counts, ids,
// bits, values) in wm_encoder_run.
EMSCRIPTEN_KEEPALIVE int32_t wm_encoder_add_attribute(WmEncoder* e, uint32_t id, uint32_t componentType,
                                                      uint32_t components, uint32_t normalized, uint32_t quantization,
                                                      uint32_t bits, const uint8_t* data, uint32_t byteLength) {
  const std::string what = "attribute " + std::to_string(id) + ": ";
  if (!knownComponentType(componentType)) return fail(e, what + "component type " + std::to_string(componentType) + " is not one of glTF's vertex types");
  if (components < 1 || components > 4) return fail(e, what + std::to_string(components) + " components (1 to 4 allowed)");
  if (quantization > 3) return fail(e, what + "quantization " + std::to_string(quantization) + " (0 exact, 1 grid, 2 octahedral, 3 weights)");
  if (bits > 255) return fail(e, what + std::to_string(bits) + " bits");
  wavemesh::VertexAttribute a;
  a.id = id;
  a.component_type = static_cast<uint16_t>(componentType);
  a.components = static_cast<uint8_t>(components);
  a.normalized = normalized != 0;
  a.quantization = static_cast<wavemesh::AttributeQuantization>(quantization);
  a.bits = static_cast<uint8_t>(bits);
  if (byteLength % (a.componentSize() * components) != 0)
    return fail(e, what + std::to_string(byteLength) + " bytes is not a whole number of elements");
  a.data.assign(data, data + byteLength);
  e->mesh.attributes.push_back(std::move(a));
  return 0;
}

// Encodes the mesh given so far. Returns the codec's status code.
EMSCRIPTEN_KEEPALIVE int32_t wm_encoder_run(WmEncoder* e, int32_t positionBits, int32_t weld) {
  if (!e->status.ok()) return static_cast<int32_t>(e->status.code);
  wavemesh::EncodeOptions options;
  options.position_bits = positionBits;
  options.weld = weld != 0;
  e->bytes.clear();
  e->info = wavemesh::StreamInfo();
  e->status = wavemesh::encode(e->mesh, options, &e->bytes, &e->info);
  return static_cast<int32_t>(e->status.code);
}

EMSCRIPTEN_KEEPALIVE const uint8_t* wm_encoder_bytes(const WmEncoder* e) { return e->bytes.data(); }
EMSCRIPTEN_KEEPALIVE uint32_t wm_encoder_byte_length(const WmEncoder* e) { return static_cast<uint32_t>(e->bytes.size()); }
EMSCRIPTEN_KEEPALIVE uint32_t wm_encoder_level_count(const WmEncoder* e) { return static_cast<uint32_t>(e->info.levels.size()); }
EMSCRIPTEN_KEEPALIVE double wm_encoder_level_bytes(const WmEncoder* e, uint32_t k) {
  return k < e->info.levels.size() ? static_cast<double>(e->info.levels[k].bytes) : 0;
}
EMSCRIPTEN_KEEPALIVE uint32_t wm_encoder_level_vertices(const WmEncoder* e, uint32_t k) {
  return k < e->info.levels.size() ? e->info.levels[k].vertices : 0;
}
EMSCRIPTEN_KEEPALIVE uint32_t wm_encoder_level_triangles(const WmEncoder* e, uint32_t k) {
  return k < e->info.levels.size() ? e->info.levels[k].triangles : 0;
}

}  // extern "C"

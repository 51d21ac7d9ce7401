// A thin C ABI over the public API of libwavemesh (codec/include/wavemesh/wavemesh.h), for
// the WebAssembly build of the decoder. Every entry point returns a status code or an object
// that carries one; nothing throws (the module is built with -fno-exceptions) and no call
// keeps a pointer into memory it does not own.
//
// Objects handed to JavaScript:
//   WmMesh     a decoded mesh (or the error that stopped it): wm_decode, wm_decoder_take_mesh
//   WmInfo     the level table of a stream: wm_read_info
//   WmDecoder  an incremental decoder that reports every level it completes, one by one
//
// Vertex attributes (stream version 8) are exported by wm_mesh_attribute_*, from the decoded
// mesh's Mesh::attributes.
#include <wavemesh/wavemesh.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <emscripten/emscripten.h>

namespace {

struct WmMesh {
  wavemesh::Status status;
  wavemesh::DecodedMesh mesh;
};

struct WmInfo {
  wavemesh::Status status;
  wavemesh::StreamInfo info;
};

// StreamDecoder decodes every level a feed completes but shows only the finest; to hand
// each level to the caller, this wrapper feeds the decoder one level chunk at a time (the
// chunk table is in the stream header, read with readInfo) and keeps a snapshot of every
// level until the caller takes it.
struct WmDecoder {
  wavemesh::StreamDecoder decoder;
  std::vector<uint8_t> bytes;  // everything fed so far
  size_t fed = 0;              // bytes of `bytes` handed to `decoder`
  wavemesh::Status status;     // the first error, repeated by every later call
  std::vector<WmMesh*> pending;
  size_t taken = 0;
  uint64_t total = 0;          // stream bytes announced by the header, 0 before it is read
};

int32_t code(const wavemesh::Status& s) { return static_cast<int32_t>(s.code); }

// The attribute export: every attribute of the decoded mesh (Mesh::attributes).
uint32_t attributeCount(const WmMesh* m) { return static_cast<uint32_t>(m->mesh.mesh.attributes.size()); }
const wavemesh::DecodedAttribute* attribute(const WmMesh* m, uint32_t i) {
  return i < m->mesh.mesh.attributes.size() ? &m->mesh.mesh.attributes[i] : nullptr;
}
uint32_t attributeId(const WmMesh* m, uint32_t i) { auto* a = attribute(m, i); return a ? a->id : 0; }
uint32_t attributeComponentType(const WmMesh* m, uint32_t i) { auto* a = attribute(m, i); return a ? a->component_type : 0; }
uint32_t attributeComponents(const WmMesh* m, uint32_t i) { auto* a = attribute(m, i); return a ? a->components : 0; }
uint32_t attributeNormalized(const WmMesh* m, uint32_t i) { auto* a = attribute(m, i); return a && a->normalized ? 1 : 0; }
const uint8_t* attributeData(const WmMesh* m, uint32_t i) { auto* a = attribute(m, i); return a ? a->data.data() : nullptr; }
uint32_t attributeByteLength(const WmMesh* m, uint32_t i) {
  auto* a = attribute(m, i);
  return a ? static_cast<uint32_t>(a->data.size()) : 0;
}

// Feeds the decoder up to the end of every level whose chunk is now complete, snapshotting
// each level, then (once the last level is in) whatever follows it, so that trailing bytes
// are reported as the codec reports them.
void advance(WmDecoder* d) {
  wavemesh::StreamInfo info;
  wavemesh::Status s = wavemesh::readInfo(d->bytes.data(), d->bytes.size(), &info);
  if (!s.ok()) {
    // A stream too short for its header is not an error yet: wait for more bytes.
    if (s.code != wavemesh::StatusCode::kTruncated) d->status = s;
    return;
  }
  d->total = info.bytes;
  uint64_t end = 0;
  for (size_t k = 0; k < info.levels.size(); ++k) {
    end += info.levels[k].bytes;
    if (end <= d->fed || static_cast<int>(k) < d->decoder.levelsDecoded()) continue;
    s = d->decoder.feed(d->bytes.data() + d->fed, static_cast<size_t>(end - d->fed));
    d->fed = static_cast<size_t>(end);
    if (!s.ok()) { d->status = s; return; }
    if (d->decoder.levelsDecoded() != static_cast<int>(k) + 1) {
      d->status = wavemesh::Status::Error(wavemesh::StatusCode::kCorrupt,
                                          "level " + std::to_string(k) + " did not decode from its chunk");
      return;
    }
    WmMesh* m = new WmMesh;
    m->status = d->decoder.currentMesh(&m->mesh);
    d->pending.push_back(m);
  }
  if (d->decoder.complete() && d->fed < d->bytes.size()) {
    s = d->decoder.feed(d->bytes.data() + d->fed, d->bytes.size() - d->fed);
    d->fed = d->bytes.size();
    if (s.ok()) s = wavemesh::Status::Error(wavemesh::StatusCode::kTrailingBytes, "bytes after the last level");
    d->status = s;
  }
}

}  // namespace

extern "C" {

EMSCRIPTEN_KEEPALIVE void* wm_malloc(uint32_t size) { return std::malloc(size ? size : 1); }
EMSCRIPTEN_KEEPALIVE void wm_free(void* p) { std::free(p); }

// ---- one-shot decoding ----

// Decodes `data` up to `level` (negative: the full mesh). Always returns a mesh object;
// check wm_mesh_status.
EMSCRIPTEN_KEEPALIVE WmMesh* wm_decode(const uint8_t* data, uint32_t size, int32_t level) {
  WmMesh* m = new WmMesh;
  m->status = wavemesh::decode(data, size, &m->mesh, level);
  return m;
}

EMSCRIPTEN_KEEPALIVE int32_t wm_mesh_status(const WmMesh* m) { return code(m->status); }
EMSCRIPTEN_KEEPALIVE const char* wm_mesh_message(const WmMesh* m) { return m->status.message.c_str(); }
EMSCRIPTEN_KEEPALIVE int32_t wm_mesh_level(const WmMesh* m) { return m->mesh.level; }
EMSCRIPTEN_KEEPALIVE int32_t wm_mesh_level_count(const WmMesh* m) { return m->mesh.level_count; }
EMSCRIPTEN_KEEPALIVE uint32_t wm_mesh_vertex_count(const WmMesh* m) { return static_cast<uint32_t>(m->mesh.mesh.vertexCount()); }
EMSCRIPTEN_KEEPALIVE uint32_t wm_mesh_triangle_count(const WmMesh* m) { return static_cast<uint32_t>(m->mesh.mesh.triangleCount()); }
EMSCRIPTEN_KEEPALIVE const float* wm_mesh_positions(const WmMesh* m) { return m->mesh.mesh.positions.data(); }
EMSCRIPTEN_KEEPALIVE const uint32_t* wm_mesh_indices(const WmMesh* m) { return m->mesh.mesh.indices.data(); }
EMSCRIPTEN_KEEPALIVE const uint32_t* wm_mesh_grid_positions(const WmMesh* m) { return m->mesh.grid_positions.data(); }
EMSCRIPTEN_KEEPALIVE uint32_t wm_mesh_attribute_count(const WmMesh* m) { return attributeCount(m); }
EMSCRIPTEN_KEEPALIVE uint32_t wm_mesh_attribute_id(const WmMesh* m, uint32_t i) { return attributeId(m, i); }
EMSCRIPTEN_KEEPALIVE uint32_t wm_mesh_attribute_component_type(const WmMesh* m, uint32_t i) { return attributeComponentType(m, i); }
EMSCRIPTEN_KEEPALIVE uint32_t wm_mesh_attribute_components(const WmMesh* m, uint32_t i) { return attributeComponents(m, i); }
EMSCRIPTEN_KEEPALIVE uint32_t wm_mesh_attribute_normalized(const WmMesh* m, uint32_t i) { return attributeNormalized(m, i); }
EMSCRIPTEN_KEEPALIVE const uint8_t* wm_mesh_attribute_data(const WmMesh* m, uint32_t i) { return attributeData(m, i); }
EMSCRIPTEN_KEEPALIVE uint32_t wm_mesh_attribute_byte_length(const WmMesh* m, uint32_t i) { return attributeByteLength(m, i); }
EMSCRIPTEN_KEEPALIVE void wm_mesh_free(WmMesh* m) { delete m; }

// ---- level table ----

EMSCRIPTEN_KEEPALIVE WmInfo* wm_read_info(const uint8_t* data, uint32_t size) {
  WmInfo* i = new WmInfo;
  i->status = wavemesh::readInfo(data, size, &i->info);
  return i;
}
EMSCRIPTEN_KEEPALIVE int32_t wm_info_status(const WmInfo* i) { return code(i->status); }
EMSCRIPTEN_KEEPALIVE const char* wm_info_message(const WmInfo* i) { return i->status.message.c_str(); }
EMSCRIPTEN_KEEPALIVE uint32_t wm_info_version(const WmInfo* i) { return i->info.version; }
EMSCRIPTEN_KEEPALIVE int32_t wm_info_position_bits(const WmInfo* i) { return i->info.position_bits; }
EMSCRIPTEN_KEEPALIVE float wm_info_origin(const WmInfo* i, uint32_t axis) { return axis < 3 ? i->info.origin[axis] : 0.0f; }
EMSCRIPTEN_KEEPALIVE float wm_info_step(const WmInfo* i) { return i->info.step; }
EMSCRIPTEN_KEEPALIVE uint32_t wm_info_vertices(const WmInfo* i) { return i->info.vertices; }
EMSCRIPTEN_KEEPALIVE uint32_t wm_info_triangles(const WmInfo* i) { return i->info.triangles; }
EMSCRIPTEN_KEEPALIVE double wm_info_bytes(const WmInfo* i) { return static_cast<double>(i->info.bytes); }
EMSCRIPTEN_KEEPALIVE uint32_t wm_info_level_count(const WmInfo* i) { return static_cast<uint32_t>(i->info.levels.size()); }
EMSCRIPTEN_KEEPALIVE uint32_t wm_info_level_vertices(const WmInfo* i, uint32_t k) {
  return k < i->info.levels.size() ? i->info.levels[k].vertices : 0;
}
EMSCRIPTEN_KEEPALIVE uint32_t wm_info_level_triangles(const WmInfo* i, uint32_t k) {
  return k < i->info.levels.size() ? i->info.levels[k].triangles : 0;
}
EMSCRIPTEN_KEEPALIVE double wm_info_level_bytes(const WmInfo* i, uint32_t k) {
  return k < i->info.levels.size() ? static_cast<double>(i->info.levels[k].bytes) : 0;
}
EMSCRIPTEN_KEEPALIVE int32_t wm_info_level_regular(const WmInfo* i, uint32_t k) {
  return k < i->info.levels.size() && i->info.levels[k].regular ? 1 : 0;
}
EMSCRIPTEN_KEEPALIVE void wm_info_free(WmInfo* i) { delete i; }

// ---- incremental decoding ----

EMSCRIPTEN_KEEPALIVE WmDecoder* wm_decoder_new() { return new WmDecoder; }

// Appends bytes and decodes the levels they complete. Returns the status (the first error
// again on every call after one).
EMSCRIPTEN_KEEPALIVE int32_t wm_decoder_feed(WmDecoder* d, const uint8_t* data, uint32_t size) {
  if (!d->status.ok()) return code(d->status);
  d->bytes.insert(d->bytes.end(), data, data + size);
  advance(d);
  return code(d->status);
}
EMSCRIPTEN_KEEPALIVE const char* wm_decoder_message(const WmDecoder* d) { return d->status.message.c_str(); }
EMSCRIPTEN_KEEPALIVE int32_t wm_decoder_status(const WmDecoder* d) { return code(d->status); }
EMSCRIPTEN_KEEPALIVE int32_t wm_decoder_levels_decoded(const WmDecoder* d) { return d->decoder.levelsDecoded(); }
EMSCRIPTEN_KEEPALIVE int32_t wm_decoder_level_count(const WmDecoder* d) { return d->decoder.levelCount(); }
EMSCRIPTEN_KEEPALIVE int32_t wm_decoder_complete(const WmDecoder* d) { return d->decoder.complete() ? 1 : 0; }
EMSCRIPTEN_KEEPALIVE double wm_decoder_bytes_received(const WmDecoder* d) { return static_cast<double>(d->bytes.size()); }
EMSCRIPTEN_KEEPALIVE double wm_decoder_stream_bytes(const WmDecoder* d) { return static_cast<double>(d->total); }
// The next level decoded and not yet taken, in order; null when there is none. The caller
// frees it with wm_mesh_free.
EMSCRIPTEN_KEEPALIVE WmMesh* wm_decoder_take_mesh(WmDecoder* d) {
  if (d->taken >= d->pending.size()) return nullptr;
  WmMesh* m = d->pending[d->taken++];
  if (d->taken == d->pending.size()) { d->pending.clear(); d->taken = 0; }
  return m;
}
// The finest level decoded so far (a fresh copy; null before level 0).
EMSCRIPTEN_KEEPALIVE WmMesh* wm_decoder_current_mesh(const WmDecoder* d) {
  if (d->decoder.levelsDecoded() == 0) return nullptr;
  WmMesh* m = new WmMesh;
  m->status = d->decoder.currentMesh(&m->mesh);
  return m;
}
EMSCRIPTEN_KEEPALIVE void wm_decoder_free(WmDecoder* d) {
  for (size_t k = d->taken; k < d->pending.size(); ++k) delete d->pending[k];
  delete d;
}

}  // extern "C"

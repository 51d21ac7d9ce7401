// wavemesh_gltf: the glTF 2.0 extension EXT_wavemesh_compression (spec/EXT_wavemesh_compression/).
//
// Reads .gltf (external .bin files, data URIs) and .glb assets, compresses their triangle
// primitives into progressive Wavemesh streams (or KHR_draco_mesh_compression streams), and
// expands compressed primitives back into plain accessors, at full resolution or at any level
// of the progressive stream. Everything else in the asset is kept as it was.
//
// Why nlohmann::json and not tinygltf (the design notes suggest tinygltf):
//   - a compressed primitive without fallback has POSITION and indices accessors with no
//     bufferView; tinygltf 2.7 rejects that ("invalid bufferView") while parsing, before any
//     extension code could see the primitive, so it cannot load our own output;
//   - tinygltf's Model is a lossy round trip of the JSON: it keeps extensions and extras, but
//     drops unknown properties, rewrites defaults and reorders members, while this library
//     promises that whatever it does not compress stays as written;
//   - libdraco.so embeds and exports its own older tinygltf: a second copy in the same
//     process crashes or binds to the wrong symbols unless it is hidden with care.
// So the asset is the JSON document itself (nlohmann::ordered_json, member order kept) plus
// the bytes of its buffers; this library edits only the objects it must (the compressed
// primitives, their accessors, buffer views and buffers, and extensionsUsed/Required).
// tinygltf is not used at all. Draco is used only through draco::Encoder / draco::Decoder on
// bare streams, never through its glTF I/O.
//
// Errors carry a stable code in the style of glTF-Validator's issue codes ("BUFFER_MISSING",
// "ACCESSOR_INVALID", ...), the JSON pointer of the object concerned, and a message. No
// exception leaves this library (std::bad_alloc aside).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wavemesh/wavemesh.h"

namespace wavemesh {
namespace gltf {

using Json = nlohmann::ordered_json;

// The name of the extension, as it appears in extensionsUsed and on primitives.
constexpr const char* kExtensionName = "EXT_wavemesh_compression";
constexpr const char* kDracoExtensionName = "KHR_draco_mesh_compression";

// A problem found in an asset or met while transforming it.
struct Issue {
  std::string code;     // stable, e.g. "BUFFER_MISSING"; see the list below
  std::string pointer;  // JSON pointer of the object concerned ("/meshes/0/primitives/1"), or ""
  std::string message;  // for people

  std::string text() const { return pointer.empty() ? code + ": " + message : code + " at " + pointer + ": " + message; }
};
// Error codes:
//   IO_ERROR              a file cannot be read or written
//   INVALID_GLB           GLB framing (magic, version, lengths, chunks) is wrong
//   INVALID_JSON          the JSON does not parse, is not a glTF 2.0 document, nests arrays and
//                         objects deeper than kMaxJsonDepth, or has a member of the wrong type
//   BUFFER_MISSING        a buffer's file or data URI cannot be loaded, or is shorter than byteLength
//   URI_OUTSIDE_ASSET     a buffer URI points outside the asset's folder (absolute path, "..",
//                         a symlink leading out, a file: URI), refused unless
//                         ReadOptions::allow_external_uris
//   BUFFER_VIEW_INVALID   a buffer view lies outside its buffer, or refers to no buffer
//   ACCESSOR_INVALID      an accessor's type, count, bufferView or sparse part is impossible
//   PRIMITIVE_INVALID     a primitive's attributes or indices are unusable (index out of range, ...)
//   UNSUPPORTED_FEATURE   valid glTF this library cannot process (e.g. EXT_meshopt_compression)
//   STREAM_INVALID        a compressed stream does not decode
//   INVALID_ARGUMENT      an option is out of range
// Warning codes:
//   PRIMITIVE_NOT_COMPRESSED  a triangle primitive was left as it was (the message says why)
//   LEVEL_CLAMPED             a primitive has fewer levels than asked for

struct Status {
  Issue error;  // code empty: success

  bool ok() const { return error.code.empty(); }
  static Status Ok() { return {}; }
  static Status Error(std::string code, std::string pointer, std::string message) {
    return Status{Issue{std::move(code), std::move(pointer), std::move(message)}};
  }
};

// A glTF asset in memory: the JSON document and the bytes of every buffer.
struct Asset {
  Json json;
  std::vector<std::vector<uint8_t>> buffers;  // buffers[i]: the bytes of json["buffers"][i]
  // Directory against which relative image URIs are resolved ("" = the current directory).
  // writeAsset rewrites relative image URIs when it writes the asset to another directory.
  std::string base_dir;
  // The files the asset was read from (the .gltf / .glb and its external buffers), as
  // canonical paths; readAsset and parseAsset fill it. writeAsset refuses to write over any
  // of them.
  std::vector<std::string> source_files;
};

// The deepest nesting of JSON arrays and objects readAsset / parseAsset accept (INVALID_JSON
// beyond it, checked before the document is built): no glTF needs more, and everything that
// walks the document stays within a bounded stack.
constexpr int kMaxJsonDepth = 256;

struct ReadOptions {
  // By default only buffer URIs that resolve inside the asset's folder (base_dir) are read:
  // relative paths without a ".." leading out and without a symlink leading out, and data
  // URIs. Anything else fails with URI_OUTSIDE_ASSET. True also reads absolute paths, ".."
  // out of the folder, symlinks out of it and file: URIs (file:///path). Other schemes
  // (http:, ...) are never read.
  bool allow_external_uris = false;
};

// Reads a .gltf (JSON, with its external buffers and data URIs) or .glb file, chosen by the
// file's first bytes ("glTF" magic) rather than its name. Images are not read. Checks the
// structure the library relies on: buffers present and long enough, buffer views inside
// their buffers, accessors inside their buffer views. External buffers are confined to the
// file's folder unless `options` lift it (see ReadOptions).
Status readAsset(const std::string& path, Asset* asset, const ReadOptions& options = ReadOptions());

// readAsset from bytes already in memory; external buffers are looked up in (and by default
// confined to) `base_dir`.
Status parseAsset(const uint8_t* data, size_t size, const std::string& base_dir, Asset* asset,
                  const ReadOptions& options = ReadOptions());

// Writes `asset` as .glb or .gltf, chosen by the extension of `path` (any case).
//   .glb:  buffer 0 becomes the BIN chunk; other buffers go to "<stem>.<name>.bin" beside it.
//   .gltf: buffer 0 goes to "<stem>.bin", buffer i > 0 to "<stem>.<name>.bin", where <name>
//          is the buffer's "name" if it is a plain word, else its index.
// Every file is written to a temporary name and renamed once all of them are complete, the
// main file last: on failure nothing is left behind and an existing `path` is untouched.
// Fails (INVALID_ARGUMENT, nothing written) when a file it would write is one of
// asset.source_files, or the same file under another name (symlinks and ".." resolved).
// `written` (may be null) receives the paths written, the main file first.
Status writeAsset(const Asset& asset, const std::string& path, std::vector<std::string>* written = nullptr);

// The asset as GLB bytes (buffer 0 in the BIN chunk; other buffers keep whatever URIs their
// JSON has, which writeAsset would have set). For tests and in-memory pipelines.
Status serializeGlb(const Asset& asset, std::vector<uint8_t>* out);

// A minimal asset holding `mesh` as one triangle primitive (POSITION and indices), one mesh,
// one node and one scene: how a raw mesh file enters the glTF path.
Asset assetFromMesh(const wavemesh::Mesh& mesh);

// ---- Compression -------------------------------------------------------------------------

enum class Codec { kWavemesh, kDraco };

struct EncodeOptions {
  Codec codec = Codec::kWavemesh;
  // Bits per coordinate of each primitive's own quantization grid (Draco's grid over the
  // primitive's bounding box), 8..24.
  int position_bits = 14;
  // Bits of the other float attributes, the defaults of `gltf-transform draco`; 0 keeps that
  // kind of attribute exactly, bit for bit. Integer attributes (JOINTS_n, normalized colours
  // and texture coordinates, ...) are always kept exactly.
  int normal_bits = 10;    // NORMAL and TANGENT, octahedral, 0 or 2..16
  int texcoord_bits = 12;  // TEXCOORD_n, on a grid over their bounding box, 0..24
  int color_bits = 8;      // COLOR_n, 0..24
  int generic_bits = 12;   // WEIGHTS_n (their sum kept, 0 or 2..16), custom attributes and
                           // morph target POSITION displacements, 0..24 (the displacements
                           // of other semantics take their semantic's bits)
  // Keep the uncompressed POSITION and indices in a separate buffer (named "fallback") and
  // list the extension in extensionsUsed only; without it, those accessors have no
  // bufferView and the extension is also in extensionsRequired.
  bool fallback = false;
  // Draco only: compression level 0..10 (speed = 10 - level).
  int draco_level = 7;
  // Wavemesh only: a primitive that comes in with KHR_draco_mesh_compression keeps its Draco
  // stream, exactly as it came, when its Wavemesh stream would be no smaller (a warning
  // PRIMITIVE_NOT_COMPRESSED says so, report action "kept"): a Draco asset never grows. Such
  // a primitive is not progressive. False re-encodes every primitive.
  bool keep_smaller_draco = true;
  // Threads, the caller's included: 0 (the default) is the machine's cores
  // (std::thread::hardware_concurrency), 1 only the caller's thread. The primitives are
  // compressed side by side, each by one thread while there are at least as many
  // primitives as threads (else each gets a share of the threads: wavemesh::EncodeOptions::threads).
  // The asset written is byte for byte the same whatever the count.
  int threads = 0;
  // Called now and then with the fraction done (0..1) of the triangle primitives, each
  // weighted by its index (or, without indices, vertex) count; may be empty. With several
  // threads it is called from any of them, but never by two at once.
  std::function<void(double)> progress;
};

// What happened to one primitive.
struct PrimitiveReport {
  int mesh = 0;
  int primitive = 0;
  // "wavemesh", "draco", "same as /meshes/M/primitives/P" (identical accessors, one stream),
  // "points", "lines" (passed through), "kept" (its input Draco stream, smaller:
  // EncodeOptions::keep_smaller_draco), or "uncompressed" (see the warnings).
  std::string action;
  uint32_t vertices = 0;   // vertices of the compressed mesh (referenced vertices only)
  uint32_t triangles = 0;
  uint64_t bytes = 0;      // compressed stream
  int levels = 0;          // Wavemesh: levels in the stream, base included
};

struct Report {
  std::vector<PrimitiveReport> primitives;
  std::vector<Issue> warnings;
};

// Compresses every triangle primitive (modes 4, 5 and 6; strips and fans become lists) of
// `asset` in place. Primitives already compressed (EXT_wavemesh_compression or
// KHR_draco_mesh_compression) are decoded first and compressed again (but see
// EncodeOptions::keep_smaller_draco).
//
// Wavemesh: the stream holds the triangles and every vertex attribute (POSITION, NORMAL,
// TANGENT, TEXCOORD_n, COLOR_n, JOINTS_n, WEIGHTS_n, custom SCALAR/VECn ones) and every
// morph target, quantized as EncodeOptions says, over the primitive's vertices welded by
// position. The accessors then describe the decoded mesh (one vertex per distinct position
// and attribute values). Vertices no triangle uses are dropped. A primitive with a matrix
// attribute is left uncompressed with a warning.
//
// Draco: every attribute goes into the Draco stream, quantized at the same bits (Draco's
// own quantization). Primitives with morph targets are left uncompressed (warning).
//
// Points and lines pass through. Accessors shared with something that is not compressed the
// same way are copied rather than changed. Buffers are rebuilt: buffer 0 holds all data,
// buffer 1 the fallback data if any.
Status encodeAsset(Asset* asset, const EncodeOptions& options, Report* report = nullptr);

struct DecodeOptions {
  // Level to decode, 0 being the base mesh; negative: the full (lossless) mesh. A primitive
  // with fewer levels is decoded in full (warning LEVEL_CLAMPED).
  int level = -1;
  // Threads decoding primitives side by side, the caller's included: 0 (the default) is the
  // machine's cores, 1 only the caller's thread. The asset is the same whatever the count.
  int threads = 0;
};

// Expands every EXT_wavemesh_compression and KHR_draco_mesh_compression primitive into plain
// accessors (float POSITION with min/max, indices, every attribute and morph target),
// removes the extensions from the primitives and from extensionsUsed/Required, drops
// fallback data, and rebuilds buffers. At a coarse level every attribute and morph target
// is that of the level's vertices, from the stream (vertex i of a level is vertex i of the
// full level, so an attribute kept outside the stream gives its first vertices).
Status decodeAsset(Asset* asset, const DecodeOptions& options = {}, Report* report = nullptr);

// ---- Description -------------------------------------------------------------------------

struct LevelSummary {
  uint64_t byte_length = 0;  // bytes of this level's chunk (level 0: header + base mesh)
  uint32_t vertices = 0;
  uint32_t triangles = 0;
};

struct PrimitiveInfo {
  int mesh = 0;
  int primitive = 0;
  int mode = 4;
  std::string codec;       // "none", "EXT_wavemesh_compression" or "KHR_draco_mesh_compression"
  uint32_t vertices = 0;   // POSITION accessor count
  uint32_t triangles = 0;  // triangles drawn (indices / 3, or from the mode)
  uint64_t bytes = 0;      // compressed: the stream's bufferView; none: POSITION + indices data
  bool fallback = false;   // compressed with uncompressed fallback data
  std::vector<LevelSummary> levels;  // EXT_wavemesh_compression only
};

// One entry per primitive, in mesh order. Fails only on a malformed asset.
Status describeAsset(const Asset& asset, std::vector<PrimitiveInfo>* primitives);

// ---- Comparison --------------------------------------------------------------------------

// One codec's figures on one primitive, or on the whole asset.
struct CodecFigures {
  bool ok = false;
  std::string error;
  uint64_t bytes = 0;      // mesh bytes (see below)
  double decode_ms = 0;    // median CPU time of this thread over repeated full decodes of the stream(s)
  bool compressed = false; // the codec compressed it (Draco leaves morph targets alone)
};

struct PrimitiveComparison {
  int mesh = 0;                     // -1 for the whole asset
  int primitive = 0;
  uint32_t vertices = 0;            // vertices of the uncompressed primitive
  uint32_t triangles = 0;
  uint64_t uncompressed_bytes = 0;  // mesh bytes of the uncompressed asset
  int levels = 0;                   // Wavemesh levels
  CodecFigures wavemesh, draco7, draco10;
};

struct AssetComparison {
  std::vector<PrimitiveComparison> primitives;  // one per distinct triangle primitive
  PrimitiveComparison total;                    // the whole asset: every view once, times summed
};

// Mesh bytes: the bytes of every buffer view a mesh primitive references (attribute, index
// and morph target accessors, and the compression extension's own view), each counted once.
//
// Encodes the asset (compressed primitives decoded first) with Wavemesh and with Draco at
// compression levels 7 and 10 (edgebreaker), every attribute at the quantization of
// `options` (its codec and Draco level are ignored), and measures the mesh bytes of each
// distinct triangle primitive and of the whole asset, and the median full decode time of
// each stream.
Status compareCodecs(const Asset& asset, const EncodeOptions& options, AssetComparison* out);

}  // namespace gltf
}  // namespace wavemesh

// libwavemesh: progressive lossless compression of triangle meshes by subdivision inversion
// (Wavemesh; Valette, Rossignac, Prost, ICIP 2003).
//
// The encoder simplifies a mesh level by level by inverting an irregular 1:4 / 1:3 / 1:2
// subdivision and writes the coarsest (base) mesh followed by one chunk per level. Any
// prefix of whole chunks decodes to the mesh of that level; the full stream decodes to the
// input triangles and the quantized input positions, up to a permutation of vertices and
// triangles (orientation kept).
//
// The decoder is safe on untrusted input: it never reads outside the buffer it is given,
// bounds every allocation by what the remaining bytes can encode and reports bad data with
// a Status, never a crash. The library has no global state and throws no exceptions out of
// its decoder; it depends on nothing but the C++ standard library.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace wavemesh {

// Result of every fallible call. `code` is stable; `message` is for people.
enum class StatusCode {
  kOk = 0,
  kInvalidArgument,     // the caller's mesh or options are unusable (NaN coordinate, bad index, ...)
  kBadHeader,           // not a Wavemesh stream (magic) or an impossible header
  kUnsupportedVersion,  // a Wavemesh stream of a version this library does not know
  kTruncated,           // the stream ends inside a chunk the call needed
  kCorrupt,             // the bytes contradict themselves (counts, indices, lengths)
  kTrailingBytes,       // bytes after the last level
  kTooLarge,            // the levels asked for are larger than the caller's DecodeOptions allow
};

struct Status {
  StatusCode code = StatusCode::kOk;
  std::string message;

  bool ok() const { return code == StatusCode::kOk; }
  static Status Ok() { return {}; }
  static Status Error(StatusCode c, std::string m) { return {c, std::move(m)}; }
};

// How the stream stores an attribute's values (spec/bitstream.md, "Attributes").
enum class AttributeQuantization : uint8_t {
  // Every value exactly: integer components as they are, float components bit for bit.
  kExact = 0,
  // Float components on a grid over the attribute's bounding box, Draco's rule: origin at the
  // minimum, one step for all components = largest extent / (2^bits - 1). Texture
  // coordinates, colours, generic attributes, morph target displacements.
  kGrid = 1,
  // A unit vector (3 float components; a 4th, tangent w, kept as its sign, +1 or -1) in
  // octahedral coordinates of `bits` bits each. Normals and tangents.
  kOctahedral = 2,
  // Float weights on a grid of 2^bits - 1 steps, rounded so that the steps of a vertex sum
  // to exactly 2^bits - 1 (the decoded weights sum to 1 up to float rounding). Skin weights.
  kWeights = 3,
};

// Component types, glTF's numbers.
enum ComponentType : uint16_t {
  kInt8 = 5120,
  kUint8 = 5121,
  kInt16 = 5122,
  kUint16 = 5123,
  kUint32 = 5125,
  kFloat32 = 5126,
};

// One attribute of every vertex, tightly packed: vertexCount * components values of
// `component_type`, little-endian. The decoder gives every attribute back in its component
// type; float attributes stored with a grid, octahedral or weight quantization come back as
// the dequantized floats.
struct VertexAttribute {
  uint32_t id = 0;                      // the caller's name for it, kept in the stream
  uint16_t component_type = kFloat32;   // ComponentType
  uint8_t components = 3;               // 1..4
  bool normalized = false;              // glTF's accessor.normalized, kept in the stream
  AttributeQuantization quantization = AttributeQuantization::kExact;
  uint8_t bits = 0;                     // kGrid: 1..24, kOctahedral: 2..16, kWeights: 2..16
  std::vector<uint8_t> data;

  size_t componentSize() const { return component_type == kFloat32 || component_type == kUint32 ? 4 : component_type >= kInt16 ? 2 : 1; }
  size_t vertexCount() const { return components ? data.size() / (componentSize() * components) : 0; }
};
// What the decoder returns for each attribute (the same record).
using DecodedAttribute = VertexAttribute;

// A triangle mesh: xyz float positions, three vertex indices per triangle and any number of
// vertex attributes. Triangles keep their orientation (the order of their indices up to
// rotation).
struct Mesh {
  std::vector<float> positions;   // 3 per vertex
  std::vector<uint32_t> indices;  // 3 per triangle
  std::vector<VertexAttribute> attributes;  // each with one value per vertex

  size_t vertexCount() const { return positions.size() / 3; }
  size_t triangleCount() const { return indices.size() / 3; }
};

// Encoder settings. Every field has a safe default.
struct EncodeOptions {
  // Bits per coordinate of the quantization grid, 8..24. The grid is Draco's: origin at the
  // bounding-box minimum, one step for all axes = largest extent / (2^bits - 1).
  int position_bits = 14;
  // Upper bound on the number of refinement levels (the pyramid may stop earlier).
  int max_levels = 60;
  // Geometry prediction. kAdaptive (the default) picks, level by level, the cheapest of the
  // codec's predictors; kMidpointOnly predicts every new vertex by the midpoint of its
  // parents (face centres by the centroid), as the published Wavemesh does. It exists to
  // measure what the better predictors bring; its streams decode like any other.
  enum class Prediction { kAdaptive, kMidpointOnly };
  Prediction prediction = Prediction::kAdaptive;
  // How hard the encoder looks for levels that code small: 1 (the default) simplifies every
  // level three ways and keeps the one estimated cheapest, 0 once (faster: 0.55 to 0.7 times
  // the encoding time of 1; streams 1.5 % larger on the corpus at 12 bits, up to 23 % on
  // some meshes, a few up to 3 % smaller). Decoding is as fast either way.
  int effort = 1;
  // Weld vertices whose positions fall on the same grid point before building the levels:
  // the connectivity is that of the surface, and attribute seams (where glTF splits a vertex
  // for its UVs or normals) are coded as which corners around a vertex share a value. The
  // decoded mesh then has one vertex per distinct (position, attributes) pair. Off, every
  // input vertex stays a vertex of its own.
  bool weld = false;
  // Threads the encoder may use, the caller's included: 0 (the default) is the machine's
  // cores (std::thread::hardware_concurrency), 1 only the caller's thread. With effort 1,
  // the second and third ways of simplifying a large level then run beside the first (at most
  // three threads are of use; small levels always take one). On a million-vertex mesh they
  // are about 40 % of the one-thread encoding time, so the ideal is about 0.8 times that time
  // with two threads and 0.6 with three. The stream is byte for byte the same whatever the
  // count. A build without threads (WebAssembly without pthreads, or the CMake option
  // WAVEMESH_THREADS=OFF) always uses one.
  int threads = 0;
  // Called now and then with the fraction of the work done (0..1), always from the thread
  // that called encode; may be empty.
  std::function<void(double)> progress;
};

// Figures of one level of a stream, level 0 being the base mesh.
// The threads a `threads` option (EncodeOptions, and the glTF library's options) stands for
// in this build on this machine: the value itself (at most 1024), the machine's cores for 0
// (1 when the standard library cannot tell), and always 1 in a build without threads.
int resolveThreads(int requested);

struct LevelInfo {
  uint32_t vertices = 0;           // vertices of the mesh at this level (what decode gives)
  uint32_t triangles = 0;          // triangles of the mesh at this level
  uint64_t bytes = 0;              // bytes of this level's chunk (level 0: header + base chunk)
  uint64_t connectivity_bits = 0;  // coded size of the connectivity symbols
  uint64_t geometry_bits = 0;      // coded size of the position residuals
  uint64_t attribute_bits = 0;     // coded size of the attributes and their seams
  bool regular = false;            // an exact 1:4 subdivision, coded with one flag
};

// What a stream holds, readable from its header and level chunks without decoding them.
struct StreamInfo {
  uint32_t version = 0;
  int position_bits = 0;
  float origin[3] = {0, 0, 0};  // grid origin (dequantized x = origin + q * step)
  float step = 0;               // grid step
  uint32_t vertices = 0;        // vertices of the fully decoded mesh
  uint32_t triangles = 0;       // triangles of the fully decoded mesh
  uint64_t bytes = 0;           // whole stream
  std::vector<LevelInfo> levels;
  std::vector<VertexAttribute> attributes;  // what the stream holds (no data)
};

// A decoded mesh ready to render, plus its exact integer grid coordinates.
// Vertex i of a level is vertex i of every finer level: a renderer can append the vertices a
// level adds to its buffers and replace only the indices.
struct DecodedMesh {
  Mesh mesh;                           // dequantized positions, triangle indices, attributes
  std::vector<uint32_t> grid_positions;  // 3 per vertex: the integer grid coordinates
  int level = 0;                       // the level this mesh is (0 = base)
  int level_count = 0;                 // levels in the stream, base included
};

// Encodes `mesh` into `out` (replaced). Any triangle list is accepted: several components,
// boundaries, any genus, non-manifold edges and vertices, degenerate and duplicate triangles.
// Vertices that no triangle references are dropped. Every attribute travels with its vertex,
// level by level (with `weld`, one decoded vertex per distinct position and attribute
// values). Fails on non-finite coordinates, on coordinates so close together that the grid
// step would be a subnormal float (below 2^-126), on an index out of range, on an empty
// triangle list, on options out of range, and on an attribute that is not one value per vertex, has
// an unknown type or quantization, two attributes with one id, or a non-finite value in a
// quantized attribute. `info`, when given, receives the figures of the stream written.
Status encode(const Mesh& mesh, const EncodeOptions& options, std::vector<uint8_t>* out,
              StreamInfo* info = nullptr);

// Reads the header and the chunk table of a stream. A truncated stream gives the levels
// whose chunks are complete; only a stream too short for its header is an error.
Status readInfo(const uint8_t* data, size_t size, StreamInfo* info);

// What a decoder accepts. The limits are checked against the counts in the stream's header
// before anything is allocated for a level: a stream of a few bytes can legitimately
// describe a huge regularly subdivided mesh, so its size alone bounds nothing.
struct DecodeOptions {
  // Level to decode (0 = base mesh; negative or beyond the last level: the full mesh).
  int level = -1;
  // The largest mesh the caller accepts: output vertices and triangles of the last level
  // decoded (the defaults, 2^24 and 2^25, need about 1 GB at most: what a browser tab can
  // afford). A larger level gives kTooLarge.
  uint32_t max_vertices = 1u << 24;
  uint32_t max_triangles = 1u << 25;
};

// Decodes `data` as `options` say (see decode below).
Status decode(const uint8_t* data, size_t size, DecodedMesh* out, const DecodeOptions& options);

// Decodes `data` up to level `level` (0 = base mesh; negative or beyond the last level: the
// full mesh), with the default limits of DecodeOptions. A stream truncated inside a level
// decodes to its last complete level, unless
// no level at all is complete (kTruncated). Only the full mesh is the lossless one: the
// vertex merges and side triangles that restore non-manifold and degenerate parts apply to
// the last level.
Status decode(const uint8_t* data, size_t size, DecodedMesh* out, int level = -1);

// Incremental decoding: feed bytes as they arrive; every level is decoded as soon as its
// chunk is complete.
class StreamDecoder {
 public:
  StreamDecoder();
  // `options.level` is ignored; a level beyond the limits is not decoded: feed returns
  // kTooLarge from then on, and currentMesh keeps giving the last level within them.
  explicit StreamDecoder(const DecodeOptions& options);
  ~StreamDecoder();
  StreamDecoder(const StreamDecoder&) = delete;
  StreamDecoder& operator=(const StreamDecoder&) = delete;

  // Appends bytes and decodes the levels they complete. After an error every later call
  // returns the same error.
  Status feed(const uint8_t* data, size_t size);
  // Levels decoded so far (0 before the base mesh is complete).
  int levelsDecoded() const;
  // Levels in the stream (base included), known once the header is read; 0 before.
  int levelCount() const;
  // True once every level has been decoded.
  bool complete() const;
  // The mesh of the finest level decoded so far. Fails before the base mesh is decoded.
  Status currentMesh(DecodedMesh* out) const;

 private:
  friend Status decode(const uint8_t* data, size_t size, DecodedMesh* out, const DecodeOptions& options);
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace wavemesh

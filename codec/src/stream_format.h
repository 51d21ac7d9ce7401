// The layout of a Wavemesh stream, shared by encoder, decoder and info reader. The
// normative description is spec/bitstream.md; every constant here appears there.
//
//   header:  magic "WMSH", u8 version, u8 position_bits, u8 flags (0),
//            f32 origin[3], f32 step,
//            varint full_vertices, varint full_triangles, varint level_count (base included)
//            level_count x { varint chunk_bytes, varint vertices, varint triangles,
//                            varint output_vertices }
//            attribute records (attribute_values.h), u32 stream_id, u32 CRC-32C of the header
//   chunks:  level_count chunks, chunk 0 = base mesh, chunk k = refinement to level k.
//            A chunk is a sequence of sub-streams { u8 kind, varint bytes, payload }
//            followed by u32 CRC-32C(stream_id, k, the chunk's bytes).
//            Unknown kinds are skipped, so attribute streams can be added to every level
//            without touching the connectivity and geometry sub-streams.
#pragma once

#include <cstdint>

namespace wavemesh {

constexpr uint8_t kMagic[4] = {'W', 'M', 'S', 'H'};
constexpr uint8_t kVersion = 9;

// Sub-stream kinds.
enum SubStreamKind : uint8_t {
  kBaseConnectivity = 1,  // chunk 0: base mesh triangles
  kBaseGeometry = 2,      // chunk 0: base mesh grid positions
  kSideData = 3,          // chunk 0: vertex merges
  kRefinement = 4,        // chunk k: connectivity symbols of the refinement
  kResiduals = 5,         // chunk k: position residuals of the new vertices
  kAttributes = 6,        // chunk k: wedges of the new vertices; last chunk: also the side
                          // data's extra vertices and every corner's wedge
  kSideTriangles = 7,     // last chunk, when there are any: extra vertices, side triangles
};

// Decoder limits: the largest mesh a stream may describe. A legitimate stream of a few
// bytes can describe a huge regularly subdivided mesh, so sizes cannot be bounded by the
// stream length alone.
constexpr uint32_t kMaxVertices = 1u << 26;
constexpr uint32_t kMaxTriangles = 1u << 27;
constexpr uint32_t kMaxLevels = 64;

}  // namespace wavemesh

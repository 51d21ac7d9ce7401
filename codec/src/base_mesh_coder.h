// The base (coarsest) mesh: triangles with vertices numbered by first appearance, each corner
// coded as "the next new vertex" or as a backward distance to an earlier one; positions
// predicted from the triangle where each vertex first appears (or, when that codes smaller,
// from the previous vertex). Any triangle list works, and a large base (a mesh that could
// not be simplified much) stays cheap.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace wavemesh {

// Where each base vertex first appears: the other two corners of that triangle, in order
// (corners k + 1 and k + 2 when the vertex is corner k), which of them are earlier vertices,
// and, when both are, the third corner of the first earlier triangle on their edge. The base
// geometry predicts a vertex from them (4.2), and the attributes take them as its parents
// (8.3). Encoder and decoder both take them from here.
struct BaseCorners {
  uint32_t a = 0, b = 0;
  bool knowA = false, knowB = false;  // a, b below the vertex
  bool hasOpposite = false;           // knowA && knowB and an earlier triangle holds a-b
  uint32_t opposite = 0;
};
// One entry per vertex 0 .. vertexCount - 1 of `tris`, which numbers them by first
// appearance; a vertex no triangle uses (a corrupt stream) gets an entry with nothing known.
std::vector<BaseCorners> baseCorners(const std::vector<uint32_t>& tris, uint32_t vertexCount);

// `tris` must number vertices by first appearance (corner by corner).
std::vector<uint8_t> encodeBaseConnectivity(const std::vector<uint32_t>& tris);
// Fails when the data does not describe `triangleCount` triangles over exactly `vertexCount`
// vertices numbered by first appearance.
bool decodeBaseConnectivity(const uint8_t* data, size_t size, uint32_t vertexCount,
                            uint32_t triangleCount, std::vector<uint32_t>* tris);

// `tris`: the base triangles, as decodeBaseConnectivity gives them; `positions` on a grid of
// `bits` bits. The encoder codes the positions three ways (from the triangles, from the
// previous vertex, raw) and keeps the smallest.
std::vector<uint8_t> encodeBaseGeometry(const std::vector<int32_t>& positions, const std::vector<uint32_t>& tris, int bits);
// Fails when a decoded coordinate falls outside the grid of `bits` bits.
bool decodeBaseGeometry(const uint8_t* data, size_t size, uint32_t vertexCount, int bits,
                        const std::vector<uint32_t>& tris, std::vector<int32_t>* positions);

}  // namespace wavemesh

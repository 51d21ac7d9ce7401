// The decoded vertex order of a Wavemesh stream, in terms of the input vertices.
//
// The codec keeps positions exact on the grid and input triangles exact up to a permutation
// of triangles, a rotation of each triangle and a renumbering of vertices; it keeps distinct
// input vertices distinct (a vertex it splits to make the surface manifold is merged back at
// the last level) and drops unreferenced ones. So every decoded vertex is exactly one input
// vertex, and the map is found by matching each decoded triangle to an input triangle with
// the same grid positions, corner by corner, keeping the map one-to-one. Triangles whose
// match is ambiguous (several input vertices at one grid position: UV seams, duplicates) are
// decided by their neighbours; when nothing decides, any consistent choice is as good,
// since the matched corners have equal positions and their attributes travel with them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace wavemesh {
namespace gltf {
namespace detail {

// Grid coordinates of `positions` (3 floats per vertex) on the codec's grid at `bits`:
// origin at the bounding-box minimum of the vertices flagged in `used`, one step for all
// axes = largest extent / (2^bits - 1). The same arithmetic as the encoder's (Draco's rule).
std::vector<uint32_t> gridPositions(const std::vector<float>& positions, const std::vector<uint8_t>& used, int bits);

// Finds decoded vertex -> input vertex. `input_grid`: 3 per input vertex; `decoded_grid`: 3 per
// decoded vertex. Returns false with `why` set when the meshes do not match.
bool matchDecodedVertices(const std::vector<uint32_t>& input_triangles, const std::vector<uint32_t>& input_grid,
                          const std::vector<uint32_t>& decoded_triangles, const std::vector<uint32_t>& decoded_grid,
                          std::vector<uint32_t>* decoded_to_input, std::string* why);

// The vertices of a coarse level, mapped to the vertices of the full level they become.
// A coarse level's vertices are the first vertices of the decoder's full manifold level, in
// order; the full (output) level drops the copies the encoder made of non-manifold vertices
// (each merged into an earlier vertex at the same position) and appends side vertices. The
// copies are not visible through the public decoder API, so they are recognised by position:
// walking the coarse vertices in order, a vertex whose position is the next output vertex's
// is that vertex, any other is a copy of an earlier one at its position. `ambiguous` counts
// the vertices where both readings were possible (a copy at the position of the next vertex)
// in a walk that met copies at all; those may get the attributes of another vertex at the
// same position. Returns false if the walk fails (a stream this reading does not explain).
bool coarseToFullVertices(const std::vector<uint32_t>& coarse_grid, const std::vector<uint32_t>& full_grid,
                          std::vector<uint32_t>* coarse_to_full, size_t* ambiguous);

}  // namespace detail
}  // namespace gltf
}  // namespace wavemesh

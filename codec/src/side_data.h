// Side data of a stream: what turns the decoded manifold mesh back into the input exactly.
//   - vertex merges: a decoded vertex that is a copy of an earlier one (where the input was
//     cut into a manifold) is replaced by it;
//   - extra vertices: input vertices that only side triangles use, with their positions;
//   - side triangles: input triangles with a repeated vertex, over the output numbering
//     (decoded vertices without the copies, in order, then the extra vertices).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace wavemesh {

struct SideData {
  std::vector<uint32_t> mergeCopy;    // decoded vertex ids, increasing
  std::vector<uint32_t> mergeTarget;  // for each copy: an earlier decoded vertex, not a copy
  std::vector<int32_t> extraPositions;  // 3 per extra vertex, grid coordinates
  std::vector<uint32_t> sideTriangles;  // output vertex ids
};

std::vector<uint8_t> encodeSideData(const SideData& side, int bits);
// `decodedVertices`: vertices of the full decoded level; `maxTriangles`: the side triangles
// the header allows. Checks every id and count before allocating.
bool decodeSideData(const uint8_t* data, size_t size, uint32_t decodedVertices, uint32_t maxTriangles, int bits,
                    SideData* side);

// Applies merges, extra vertices and side triangles to the full level's mesh in place.
void applySideData(const SideData& side, std::vector<int32_t>* positions, std::vector<uint32_t>* triangles);

}  // namespace wavemesh

// The base (coarsest) mesh: triangles with vertices numbered by first appearance, each corner
// coded as "the next new vertex" or as a backward distance to an earlier one; positions as
// per-axis differences from the previous vertex. Any triangle list works, even a large base
// (a mesh that could not be simplified much) stays cheap.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace wavemesh {

// `tris` must number vertices by first appearance (corner by corner).
std::vector<uint8_t> encodeBaseConnectivity(const std::vector<uint32_t>& tris);
// Fails when the data does not describe `triangleCount` triangles over exactly `vertexCount`
// vertices numbered by first appearance.
bool decodeBaseConnectivity(const uint8_t* data, size_t size, uint32_t vertexCount,
                            uint32_t triangleCount, std::vector<uint32_t>* tris);

std::vector<uint8_t> encodeBaseGeometry(const std::vector<int32_t>& positions);
// Fails when a decoded coordinate falls outside the grid of `bits` bits.
bool decodeBaseGeometry(const uint8_t* data, size_t size, uint32_t vertexCount, int bits,
                        std::vector<int32_t>* positions);

}  // namespace wavemesh

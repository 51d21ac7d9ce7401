// Checks of decoded meshes that do not trust the codec's own bookkeeping.
//
// Every check returns an empty string when it passes, else a message describing the first
// difference found, e.g. EXPECT_EQ(losslessMismatch(in, out, 12), "").
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mesh_stats.h"
#include "wavemesh/wavemesh.h"

namespace wavemesh_test {

// Draco's quantization grid of the vertices referenced by triangles, computed in double:
// origin = bounding-box minimum per axis, range = largest extent, step = range / (2^bits - 1)
// (0 when range == 0).
struct Grid {
  int bits = 0;
  double origin[3] = {0, 0, 0};
  double range = 0;
  double step = 0;
};
Grid dracoGrid(const wavemesh::Mesh& mesh, int bits);

// q = floor((x - origin) * ((2^bits - 1) / range) + 0.5) per coordinate (0 if range == 0),
// for every vertex of `mesh` (unreferenced ones included, computed the same way).
std::vector<uint32_t> quantizePositions(const wavemesh::Mesh& mesh, const Grid& grid);

// Empty when `decoded` is the lossless reproduction of `input` at `bits` position bits:
//  - the decoded arrays are consistent (3 grid coordinates and 3 floats per vertex, 3
//    indices per triangle, every index in range, every grid coordinate < 2^bits);
//  - the decoded vertex count is the number of distinct input indices used by triangles;
//  - every decoded position is within half a step (plus 3 float ulps of the coordinates'
//    magnitude, for the float arithmetic of dequantisation) of origin + q * step;
//  - the multiset of input triangles, each as its 3 quantized positions rotated so that the
//    smallest comes first (rotation only: orientation counts), equals that of the decoded
//    triangles taken through DecodedMesh::grid_positions.
std::string losslessMismatch(const wavemesh::Mesh& input, const wavemesh::DecodedMesh& decoded,
                             int bits);

// Empty when the decoded arrays are consistent (as in the first point above) and
// 0 <= level < level_count. For meshes decoded from damaged data or partial streams.
std::string structuralProblem(const wavemesh::DecodedMesh& decoded, int bits = 24);

// Empty when both decoded meshes are identical field by field (positions compared bit
// for bit, attributes byte for byte).
std::string identicalMismatch(const wavemesh::DecodedMesh& a, const wavemesh::DecodedMesh& b);

}  // namespace wavemesh_test

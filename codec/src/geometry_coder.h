// Geometry of a refinement level: each new vertex is predicted from the coarse mesh in
// integers (midpoint of its edge, or the butterfly stencil), and the residual (position -
// prediction) is coded per axis with adaptive models chosen by the length of the split edge.
// Prediction and contexts are shared by encoder and decoder; the arithmetic is exact, so the
// reconstruction is bit-exact on every platform.
#pragma once

#include <cstdint>
#include <vector>

#include "entropy.h"
#include "mesh_topology.h"
#include "refinement.h"

namespace wavemesh {

enum Predictor : int { kMidpoint = 0, kButterfly = 1, kPredictorCount = 2 };

struct GeometryModels {
  static constexpr int kLengthBuckets = 20;
  BitModel predictor[kPredictorCount - 1];
  SIntModel residual[3][kLengthBuckets];
};

// Predictions (3 per new vertex, in new-vertex order) for the vertices `level` adds to the
// coarse mesh, from `positions` (3 per vertex; the coarse ones are read), clamped to the grid.
// Edge vertices use `predictor`; face centres the centroid of their face.
void predictPositions(const std::vector<uint32_t>& coarse, const Topology& topo, const RefinedLevel& level,
                      const std::vector<int32_t>& positions, Predictor predictor, int bits,
                      std::vector<int32_t>* predictions);

// Residual context of each new vertex: the bit length of its coarse edge (for a centre, of
// its face's first edge).
std::vector<uint8_t> lengthBuckets(const std::vector<uint32_t>& coarse, const RefinedLevel& level,
                                   const std::vector<int32_t>& positions);

// Encoder: picks the cheaper predictor, writes it and the residuals of `actual` (3 per new
// vertex, in new-vertex order).
void encodeLevelGeometry(RangeEncoder& rc, GeometryModels& models, const std::vector<uint32_t>& coarse,
                         const Topology& topo, const RefinedLevel& level,
                         const std::vector<int32_t>& positions, const std::vector<int32_t>& actual,
                         int bits);

// Decoder: reads the predictor and residuals and appends the new vertices to `positions`.
// Returns false if a decoded coordinate falls outside the grid (corrupt stream).
bool decodeLevelGeometry(RangeDecoder& rc, GeometryModels& models, const std::vector<uint32_t>& coarse,
                         const Topology& topo, const RefinedLevel& level,
                         std::vector<int32_t>* positions, int bits);

}  // namespace wavemesh

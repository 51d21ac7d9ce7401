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

namespace wavemesh {

enum Predictor : int { kMidpoint = 0, kButterfly = 1, kPredictorCount = 2 };

struct GeometryModels {
  static constexpr int kLengthBuckets = 20;
  BitModel predictor[kPredictorCount - 1];
  SIntModel residual[3][kLengthBuckets];
};

// Predictions (3 per new vertex) for the vertices splitting `splitEdge` of the coarse mesh,
// from `positions` (3 per vertex; the coarse vertices are read), clamped to the grid.
void predictPositions(const std::vector<uint32_t>& coarse, const Topology& topo,
                      const std::vector<int32_t>& splitEdge, const std::vector<int32_t>& positions,
                      Predictor predictor, int bits, std::vector<int32_t>* predictions);

// Context of the residuals of the vertex splitting half-edge h: the bit length of the edge.
int lengthBucket(const std::vector<uint32_t>& coarse, const std::vector<int32_t>& positions, int32_t h);

// Encoder: picks the cheaper predictor, writes it and the residuals of `actual` (3 per new
// vertex, in new-vertex order).
void encodeLevelGeometry(RangeEncoder& rc, GeometryModels& models, const std::vector<uint32_t>& coarse,
                         const Topology& topo, const std::vector<int32_t>& splitEdge,
                         const std::vector<int32_t>& positions, const std::vector<int32_t>& actual,
                         int bits);

// Decoder: reads the predictor and residuals and appends the new vertices to `positions`.
// Returns false if a decoded coordinate falls outside the grid (corrupt stream).
bool decodeLevelGeometry(RangeDecoder& rc, GeometryModels& models, const std::vector<uint32_t>& coarse,
                         const Topology& topo, const std::vector<int32_t>& splitEdge,
                         std::vector<int32_t>* positions, int bits);

}  // namespace wavemesh

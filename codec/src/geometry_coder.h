// Geometry of a refinement level. Each new vertex is predicted in integers, in whole grid
// units or, by a bit per level, in quarter units (kFractionBits), and the residual
// (position - prediction, in those units) is coded per axis with adaptive models.
//
// The prediction of an edge vertex is a coarse stencil, optionally refined by a fine rule and
// a neighbour correction; the encoder chooses the three, and the link of ResidualContext, per
// level and per edge class (smooth, sharp), and signals them. Stencils:
//   midpoint      the middle of the split coarse edge (the reference's lazy wavelet);
//   butterfly     the 8-point butterfly stencil on the coarse mesh (midpoint when a wing is
//                 missing);
//   Hermite       the middle of the cubic between the edge's ends whose end tangents lie in
//                 the tangent planes of the ends (vertex normals of the coarse mesh).
// Fine rules:
//   parallelogram the mean of the fine-mesh parallelograms p + q - r over the fine faces
//                 (m, p, q) around the new vertex m whose p, q and opposite apex r are
//                 already known (coarse vertices, or new vertices decoded before m); the
//                 stencil when there is none;
//   blend         along the surface the centroid of the known fine neighbours, across it the
//                 stencil: the centroid projected onto the tangent plane through the stencil
//                 point (coarse normal of the split edge, integer arithmetic).
// Face centres are predicted by the centroid of their face. The neighbour correction adds
// 1/2 or 1/4 of the mean residual of the new vertices decoded before on the other edges of
// the same coarse faces. spec/compression-choices.md says why, with figures.
//
// Prediction and contexts are shared by encoder and decoder; the arithmetic is exact, so the
// reconstruction is bit-exact on every platform.
#pragma once

#include <cstdint>
#include <vector>

#include "entropy.h"
#include "fine_rings.h"
#include "mesh_topology.h"
#include "refinement.h"

namespace wavemesh {

// Coarse stencils and fine rules, each chosen per level.
enum Stencil : int { kMidpoint = 0, kButterfly = 1, kHermite = 2, kStencilCount = 3 };
enum FineRule : int { kCoarseOnly = 0, kParallelogram = 1, kBlend = 2, kFineRuleCount = 3 };
// Neighbour correction: none, 1/2 or 1/4 of the mean residual of the neighbours.
constexpr int kCorrectionCount = 3;
// Tangent-plane link: the residual across the surface is predicted as 0, 1/2, 3/4 or 1 times
// what keeps the residual vector in the coarse tangent plane (see ResidualContext).
constexpr int kLinkCount = 4;

// A level's predictions are made in whole grid units or, if its flag says so, in quarter
// units (2^-kFractionBits): then the fraction of an exact midpoint or of a stencil is kept,
// and the residual x = 4 v - p of a coordinate v under prediction p has a residue x mod 4
// that the decoder knows, so only values of that residue are coded.
constexpr int kFractionBits = 2;

struct GeometryModels {
  static constexpr int kEdgeClasses = 2;  // smooth, sharp (see ResidualContext)
  // Each level's choice, per edge class: stencil, rule and correction each as nonzero?,
  // then 1 or 2; the link as two bits.
  BitModel stencil[kEdgeClasses][2];
  BitModel rule[kEdgeClasses][2];
  BitModel correction[kEdgeClasses][2];
  BitModel link[kEdgeClasses][2];
  static constexpr int kActivityClasses = 4;
  // [role: normal, tangent, tangent][activity: bit length of the residuals of the same
  // vertex coded before, capped]. (Contexts by edge length, absolute or relative to the
  // level, and by the residuals of neighbouring vertices were measured and cost more than
  // they gave: each splits the few thousand samples of a mesh over more models to learn.)
  SIntModel residual[3][kActivityClasses];
  // Quarter units: the level's flag, and the sign of a value whose residue is 2 or 1 (3
  // mirrored), by role and activity (see geometry_coder.cpp, codeValue).
  BitModel fraction;
  BitModel residueSign[3][kActivityClasses][2];
};

// What both sides know when the geometry of a level is coded.
struct LevelGeometry {
  const std::vector<uint32_t>& coarse;  // coarse triangles
  const Topology& coarseTopo;
  const RefinedLevel& level;            // the refinement (new vertices, their edges)
  const Topology& fineTopo;             // adjacency of level.triangles
  int bits;
};

// How the residual of a new vertex is coded. Each model sees residuals of one role: across
// the surface (the normal-most axis, where the coarse faces' normal n is largest) or along
// it (the other two). The two along-surface residuals are coded first;
// the normal-most one is then predicted from them so that the residual vector lies in the
// coarse tangent plane, r_a = -(n_b r_b + n_c r_c) / n_a, scaled by the level's link, and the
// difference is coded with the sign of n_a, so that "outwards" is one sign everywhere.
struct ResidualContext {
  uint8_t edgeClass;  // 1 (sharp) for an edge on the boundary or whose two coarse faces
                      // meet at more than about 37 degrees, else 0; centres are 0
  uint8_t order[3];  // normal-most axis a, then (a + 1) % 3 and (a + 2) % 3
  bool flip;
  int16_t normal[3];  // n scaled below 2^15, by axis (12 bytes a context: one per new vertex)
};

// What a level uses for the new vertices of one edge class.
struct LevelChoice {
  int stencil = kMidpoint, rule = kCoarseOnly, correction = 0, link = 0;
};

// Whether a level's predictions read the fine mesh (a fine rule in a class present): then
// the decoder needs the level's fine faces before its positions, else it decodes the
// positions first and the faces after, with contexts from them (refinement.h).
bool usesFineMesh(const LevelChoice* choice, const bool* present);

// Encoder: picks the cheapest predictors (or, with `midpointOnly`, the midpoint without
// correction or link), and writes them and the residuals as the level's geometry
// sub-stream into `out`. `positions` holds the coarse vertices followed by the new ones
// (their actual positions). Returns usesFineMesh() of the choices written.
bool encodeLevelGeometry(GeometryModels& models, const LevelGeometry& g, const std::vector<int32_t>& positions,
                         bool midpointOnly, std::vector<uint8_t>* out);

// The start of a level's geometry sub-stream: precision and choices, with what the
// prediction of every new vertex needs from the coarse mesh.
struct LevelGeometryHeader {
  int fraction = 0;
  LevelChoice choice[GeometryModels::kEdgeClasses];
  bool present[GeometryModels::kEdgeClasses] = {};  // classes with new vertices
  std::vector<ResidualContext> contexts;               // per new vertex
  bool usesFineMesh() const { return wavemesh::usesFineMesh(choice, present); }
  // Whether the predictions read the fine mesh's stars (the parallelogram rule).
  bool usesParallelogram() const {
    return (present[0] && choice[0].rule == kParallelogram) || (present[1] && choice[1].rule == kParallelogram);
  }
};

// Decoder, in two steps: the header (which needs only the coarse mesh and the new vertices'
// list, refineVertices), then the positions, appended to `positions` (which need the fine
// faces too if the header usesFineMesh()). False if a decoded coordinate falls outside the
// grid (corrupt stream).
void decodeLevelGeometryHeader(RangeDecoder& rc, GeometryModels& models, const LevelGeometry& g,
                               const std::vector<int32_t>& positions, LevelGeometryHeader* header);
bool decodeLevelGeometryValues(RangeDecoder& rc, GeometryModels& models, const LevelGeometry& g,
                               const LevelGeometryHeader& header, std::vector<int32_t>* positions);

}  // namespace wavemesh

// Attributes over the welded mesh: each vertex of the connectivity has one or more wedges
// (one per distinct attribute value around it; more than one where a UV or normal seam
// passes), and each corner of a triangle uses one wedge of its vertex. A decoded mesh has
// one vertex per wedge. Shared by encoder and decoder (spec/bitstream.md 8):
//
//   - when a vertex appears (base mesh, a refinement level, the side data's extra vertices)
//     its wedge count and every wedge's channel values are coded, each attribute predicted
//     from one candidate: an earlier wedge of the same vertex, the mean of one wedge of
//     each parent (the parents' wedge tuples ordered by how alike they are), the values of a
//     coarse triangle's wedges extended to the new vertex's position (its parameters in
//     the triangle's plane), for normals the normal of the level's faces around the vertex,
//     or for a vertex without parents the previous wedge;
//   - at a coarse level each corner takes the wedge of its vertex that is most alike the
//     wedges of the other two corners (cornerWedges): nothing is coded, and the level is
//     a renderable mesh without cracks (positions are per vertex, not per wedge);
//   - at the last level each corner's wedge is coded, with that choice as the prediction.
#pragma once

#include <cstdint>
#include <vector>

#include "attribute_values.h"
#include "base_mesh_coder.h"
#include "entropy.h"

namespace wavemesh {

// Wedges of a vertex the decoder accepts (a vertex with one wedge per corner of a valence-
// 65535 fan is already far beyond any real mesh).
constexpr uint32_t kMaxWedgesPerVertex = 65535;

struct AttributeChannels {
  std::vector<AttributeLayout> layouts;
  std::vector<int> first;  // per attribute: its first channel
  std::vector<int> shift;  // per channel: channelShift of its attribute
  int channels = 0;
  bool anyParametric = false;  // an attribute predicted in the coarse triangle's plane (wedges.cpp)

  void build(const std::vector<AttributeLayout>& l);
};

// The wedges of the vertices known so far, in the order the vertices appear.
struct WedgeTable {
  int channels = 0;
  std::vector<uint32_t> first;   // per vertex: its first wedge (copies: their target's)
  std::vector<uint32_t> count;   // per vertex: its wedges (copies: 0)
  std::vector<int32_t> values;   // channels per wedge
  std::vector<uint32_t> owner;   // per wedge: its vertex

  uint32_t wedges() const { return static_cast<uint32_t>(owner.size()); }
  const int32_t* value(uint32_t w) const { return values.data() + size_t{w} * channels; }
};

// How unlike two wedges are: the sum over channels of |difference| >> shift, each capped.
uint64_t wedgeDistance(const AttributeChannels& ac, const int32_t* a, const int32_t* b);

// The wedges the three corners of a triangle of vertices v[0..2] take at a coarse level:
// of every combination of one wedge per corner (the first 64 in mixed-radix order, corner 0
// most significant), the one of least summed pairwise distance, the first on ties.
void cornerWedges(const AttributeChannels& ac, const WedgeTable& t, const uint32_t* v, uint32_t* out);

struct WedgeModels {
  static constexpr int kCandidateModels = 14;  // per candidate kind: its first place, the others
  UIntModel count[3];
  std::vector<BitModel> candidate;     // per attribute x (first wedge, later wedge) x kCandidateModels
  std::vector<SIntModel> residual;     // per channel x predictor kind (wedges.cpp, Kind)
  BitModel cornerPredicted[3];
  UIntModel cornerOther;

  void init(const AttributeChannels& ac);
};

// A vertex's parents: 2 (edge child), 3 (face centre), or for a base vertex the earlier
// corners of the triangle where it first appears (0 to 2; baseVertexParents), 0 for extra
// vertices. With 2, also the vertex opposite their edge: for an edge child, in the coarse
// face of the split half-edge; for a base vertex, in the first earlier triangle on that edge,
// if there is one.
struct Parents {
  static constexpr int kFineTriangles = 4;
  uint32_t id[3];
  int count = 0;
  uint32_t opposite = 0;
  bool hasOpposite = true;
  bool base = false;  // a base vertex: also offered the previous wedge (spec 8.6)
  // Since version 9, for a new vertex of a refinement level whose stream has a parametric
  // attribute: up to kFineTriangles triangles (a, b, d) of the level's own mesh next to it,
  // all three decoded before it (newVertexFineTriangles). Coarse triangles span several
  // fine ones, whose attribute maps differ (texture seams, low-poly models): these predict
  // from the vertex's nearest decoded neighbours instead.
  uint32_t fine[kFineTriangles][3];
  int fineCount = 0;
};

// What both sides know of a new vertex beyond its parents when its wedges are coded: the
// grid positions of the level (3 per vertex; null for the extra vertices) and the sum
// of the (b - a) x (c - a) normals of the level's faces around it.
struct VertexGeometry {
  static constexpr int kFaces = 6;
  const int32_t* positions = nullptr;
  uint32_t vertex = 0;
  int64_t normal[3] = {0, 0, 0};
  // The first kFaces pairwise non-parallel face normals around it, in face order (where an
  // attribute is split at a crease, each side's normal is one of its faces').
  int64_t face[kFaces][3] = {};
  int faces = 0;
};

// The faces of `triangles` around each of the vertices first .. first + count - 1, in
// triangle order (a face once per corner at such a vertex), from which geometry() gives the
// VertexGeometry normals of the i-th of them: on demand, instead of a table of every new
// vertex's (about 180 bytes each, most of a level's attribute decoding time to fill).
struct NewVertexFaces {
  uint32_t first = 0, count = 0;
  std::vector<uint32_t> start;  // count + 1 offsets into faces
  std::vector<uint32_t> faces;  // face ids

  void build(const std::vector<uint32_t>& triangles, uint32_t firstNew, uint32_t newCount);
  // Adds the normals of vertex first + i to *g (g->normal and g->face, g->faces from 0).
  void geometry(const std::vector<uint32_t>& triangles, const int32_t* positions, uint32_t i, VertexGeometry* g) const;
};

// The VertexGeometry normals of the vertices of `faces` (built from `triangles`).
void newVertexNormals(const std::vector<uint32_t>& triangles, const int32_t* positions, const NewVertexFaces& faces,
                      std::vector<VertexGeometry>* out);

// The parents of a level's new vertices, numbered as the refinement numbers them (refinement.h:
// edge vertices, then face centres): the ends of the coarse half-edge each splits, or the
// corners of the coarse face it is the centre of, each replaced by its owner (an empty
// `owner`: every vertex its own).
void newVertexParents(const std::vector<uint32_t>& coarse, const std::vector<int32_t>& splitEdge,
                      const std::vector<uint32_t>& centreFace, const std::vector<uint32_t>& owner,
                      std::vector<Parents>* out);

// Fills the fine triangles of (*parents)[i], the parents of new vertex c = faces.first + i
// of a level whose refined mesh is `triangles` with half-edge twins `twin`, `faces` built
// from it (spec 8.3, FineTriangles): for each face around c in face order, rotated to
// (c, a, b), when a < c and b < c and the face across a -> b has its third vertex d < c, the
// triangle (a, b, d), at most Parents::kFineTriangles of them; each id replaced by its owner
// (an empty `owner`: every vertex its own).
void newVertexFineTriangles(const std::vector<uint32_t>& triangles, const std::vector<int32_t>& twin,
                            const NewVertexFaces& faces, const std::vector<uint32_t>& owner, std::vector<Parents>* parents);

// Whether an attribute of the stream is predicted in the plane of a triangle (kGrid,
// kWeights, exact float32): only then are the fine triangles of newVertexFineTriangles read.
bool wantsFineTriangles(const AttributeChannels& ac);

// The parents of the base vertices 0 .. corners.size() - 1 (spec 8.3, BaseParents): the
// earlier corners of the triangle where each first appears and, when both are, the vertex
// opposite their edge, each replaced by its owner (`owner` covers the base vertices).
void baseVertexParents(const std::vector<BaseCorners>& corners, const std::vector<uint32_t>& owner,
                       std::vector<Parents>* out);

// The last level's corner list (spec 8.3, FinalCorners): the corners of the manifold
// triangles through `owner` (decoded vertex -> the vertex owning its wedges), then those of
// the side triangles, whose ids number the vertices that are their own owner, in order, then
// the `extras` extra vertices (decoded ids owner.size() ..). With `wedgeOf`, each corner is
// replaced by (*wedgeOf)[corner]: for a stream without attributes, the wedge of each vertex
// gives the corners' wedges at once.
std::vector<uint32_t> finalCorners(const std::vector<uint32_t>& triangles, const std::vector<uint32_t>& owner,
                                   uint32_t extras, const std::vector<uint32_t>& sideTriangles,
                                   const std::vector<uint32_t>* wedgeOf = nullptr);

// Encoder: appends vertex `v` (its wedges' channels in `values`, `n` wedges) to the table
// and codes it; `previous` is the wedge before it for a vertex without parents (or -1).
void encodeVertexWedges(RangeEncoder& rc, WedgeModels& m, const AttributeChannels& ac, WedgeTable* t, uint32_t v,
                        const Parents& p, const VertexGeometry& g, const int32_t* values, uint32_t n);
// Decoder: the same; false on corrupt data (a count or value out of range).
bool decodeVertexWedges(RangeDecoder& rc, WedgeModels& m, const AttributeChannels& ac, WedgeTable* t, uint32_t v,
                        const Parents& p, const VertexGeometry& g, uint64_t maxWedges);
// Whether the stream's attributes use the geometric normal (an octahedral 3-vector).
bool wantsNormals(const AttributeChannels& ac);
// A vertex that owns no wedges (a copy merged into `target` at the last level).
void addCopy(WedgeTable* t, uint32_t v, uint32_t target);

// The last level's corner wedges: `corners` holds the vertex of each corner (3 per triangle),
// `wedges` the wedge each corner uses (encoder: given; decoder: filled in).
void encodeCornerWedges(RangeEncoder& rc, WedgeModels& m, const AttributeChannels& ac, const WedgeTable& t,
                        const std::vector<uint32_t>& corners, const std::vector<uint32_t>& wedges);
bool decodeCornerWedges(RangeDecoder& rc, WedgeModels& m, const AttributeChannels& ac, const WedgeTable& t,
                        const std::vector<uint32_t>& corners, std::vector<uint32_t>* wedges);
// A coarse level's corner wedges (no symbols).
void coarseCornerWedges(const AttributeChannels& ac, const WedgeTable& t, const std::vector<uint32_t>& corners,
                        std::vector<uint32_t>* wedges);

}  // namespace wavemesh

// The refinement of one level: how a coarse mesh and the level's connectivity symbols give
// the finer mesh. Written once for both sides: the decoder reads each symbol from the
// stream, the encoder answers it from the mesh it knows and writes it. The traversal order,
// the symbol contexts and the numbering of new vertices and triangles are defined here only.
//
// Symbols of a level, in order (spec/bitstream.md, "Refinement"):
//   1. regular flag: 1 if every coarse edge is split (an exact 1:4 subdivision); nothing
//      else is coded for connectivity then.
//   2. otherwise one split bit per coarse edge, edges visited face by face (faces in order,
//      edges v0v1, v1v2, v2v0), each edge at its first visit.
//   3. one centre bit per coarse face without split edge, faces in order: 1 if a new vertex
//      splits the face 1:3 (sub-faces (v0, v1, c), (v1, v2, c), (v2, v0, c)).
//   4. one diagonal bit per coarse face with exactly two split edges, faces in order.
//   5. edge flips: for each face with exactly one split edge (faces in order) that is not yet
//      part of a flip, its two unsplit edges are candidates when the face beyond is unsplit
//      (and has no centre) or has one split edge, and is not part of a flip either. With a candidate, a flip bit;
//      with two and a flip, a side bit (1: the edge v3 v1, 0: the edge v2 v3). A flipped
//      edge (a, b) between fine faces (a, b, p) and (b, a, q) becomes (p, q): the faces
//      become (a, q, p) and (q, b, p).
// Steps 1-3 (refineVertices) give the new vertices; steps 4-5 (refineFaces) the fine faces.
// When the level's geometry predicts from the coarse mesh only, its positions are decoded
// between the two, and steps 4-5 are coded with contexts from the new vertices' positions
// (spec/bitstream.md 2.4 and 6.1); otherwise steps 4-5 come first, with the coarse contexts.
// New vertices are numbered after the coarse ones: edge vertices in the order their edges are
// visited, then face centres in face order.
// Each coarse face is replaced in place by its sub-faces (1, 2, 3 or 4), faces in order.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "entropy.h"
#include "mesh_topology.h"
#include "stream_format.h"

namespace wavemesh {

struct RefinementModels {
  // Split-bit context: (edges of the face known, of which split) x length rank of the edge
  // in its face x its rank in the face across (or a boundary edge) x whether it is at least
  // as long as the level's mean edge (squaredLength, see LevelLengths).
  static constexpr int kSplitContexts = 6 * 3 * 4 * 2;
  BitModel regular;
  BitModel split[kSplitContexts];
  BitModel centre;
  BitModel diagonal[2];  // context: which quad diagonal joins a vertex to the nearer midpoint
  // Flip contexts from each candidate edge's length ranks in its two faces (their sum, 0..4:
  // a quad's longer diagonal is the one flipped) and whether the face beyond is unsplit;
  // with two candidates, (higher sum x 5 + lower sum) x 3 + unsplit faces beyond. The side
  // bit: which candidate has the higher sum.
  BitModel flipOne[10];
  BitModel flipTwo[75];
  BitModel side[3];
  // The same decisions coded after the level's positions (see above), each context split by
  // a ratio of squared lengths of the new vertices' level in kRatioBuckets (ratioBucket):
  // the diagonal's by the two diagonals, near x 6 + bucket; the flip's by the candidate
  // whose new edge is shortest relative to its old one, with one candidate unsplit x 6 +
  // bucket, with two 12 + (unsplit faces beyond) x 6 + bucket; the side's by the two
  // candidates' ratios, side context x 6 + bucket. (Meshes tend to the shorter diagonal: on
  // the corpus these decisions cost a quarter less, 0.75 % of the streams at 12 bits.)
  static constexpr int kRatioBuckets = 6;
  BitModel diagonalByLength[2 * kRatioBuckets];
  BitModel flipByLength[5 * kRatioBuckets];
  BitModel sideByLength[3 * kRatioBuckets];
};

// About where x / y falls among 1/4, 1/2, 1, 2 and 4: 0 if x < floor(y / 4), 1 if
// x < floor(y / 2), 2 if x < y, 3 if x < 2 y, 4 if x < 4 y, else 5; for any x, y < 2^64.
inline int ratioBucket(uint64_t x, uint64_t y) {
  return x < (y >> 2) ? 0 : x < (y >> 1) ? 1 : x < y ? 2 : (x >> 1) < y ? 3 : (x >> 2) < y ? 4 : 5;
}

struct RefinedLevel {
  std::vector<uint32_t> triangles;    // the finer mesh
  Topology topology;                  // its adjacency (derived from the refinement, not
                                      // searched for); rebind .triangles after moving
  std::vector<int32_t> splitEdge;     // per edge vertex: the coarse half-edge it splits
  std::vector<uint32_t> centreFace;   // per centre vertex (numbered after the edge vertices)
  std::vector<int32_t> edgeVertex;    // per coarse half-edge: the vertex splitting it, or -1
  bool regular = false;
};

// Refines `coarse` (with adjacency `topo`, `vertexCount` vertices at `positions` on a
// `bits`-bit grid, which the geometric contexts read). Returns false when the finer mesh
// would exceed the decoder limits (corrupt stream).
//
// Symbols must provide:
//   int regular(BitModel&)                 -- the regular flag
//   int split(BitModel&, uint32_t a, uint32_t b)  -- is coarse edge (a, b) split?
//   void newVertex(uint32_t id, int32_t halfEdge) -- a new edge vertex was numbered
//   int centre(BitModel&, const uint32_t* face)  -- does this unsplit face get a centre?
//   void newCentre(uint32_t id, const uint32_t* face) -- a new centre vertex was numbered
//   int diagonal(BitModel&, uint32_t v1, uint32_t v2, uint32_t m13, uint32_t m23)
//                                          -- 0: quad diagonal v2-m13, 1: v1-m23
//   int flip(BitModel&, const uint32_t* edges, int count) -- is one of the `count`
//                                             candidate edges (2 ids each) flipped?
//   int side(BitModel&, const uint32_t* edges)  -- 1 if the first of the two is the one
// Squared length of the edge from vertex a to vertex b.
inline int64_t squaredLength(const int32_t* pos, uint32_t a, uint32_t b) {
  int64_t s = 0;
  for (int ax = 0; ax < 3; ++ax) {
    const int64_t d = int64_t{pos[3 * a + ax]} - pos[3 * b + ax];
    s += d * d;
  }
  return s;
}

// The edge lengths of a coarse level, for the split contexts.
struct LevelLengths {
  std::vector<uint8_t> rank;  // per half-edge h: how many edges of h's face are strictly
                              // shorter than h's edge (0, 1 or 2)
  // Squared lengths shifted right by max(0, 2 * bits - 30), so that they fit in 32 bits and
  // their sum in 64, per half-edge; `mean` is the floor of their mean. Kept rather than
  // recomputed where they are compared: the positions are read once, in face order.
  std::vector<uint32_t> shifted;
  int64_t mean = 0;
};

// Below 2^(2 bits + 2) each, shifted below 2^32, and summed over fewer than 2^29 half-edges.
inline void levelLengths(const std::vector<uint32_t>& tri, const std::vector<int32_t>& positions, int bits, LevelLengths* out) {
  out->rank.resize(tri.size());
  out->shifted.resize(tri.size());
  const int shift = std::max(0, 2 * bits - 30);
  uint8_t* rank = out->rank.data();
  uint32_t* shifted = out->shifted.data();
  const int32_t* pos = positions.data();
  uint64_t total = 0;
  for (size_t f = 0; f + 2 < tri.size(); f += 3) {
    const uint32_t a = tri[f], b = tri[f + 1], c = tri[f + 2];
    const int64_t l0 = squaredLength(pos, a, b), l1 = squaredLength(pos, b, c), l2 = squaredLength(pos, c, a);
    rank[f] = static_cast<uint8_t>((l1 < l0) + (l2 < l0));
    rank[f + 1] = static_cast<uint8_t>((l2 < l1) + (l0 < l1));
    rank[f + 2] = static_cast<uint8_t>((l0 < l2) + (l1 < l2));
    shifted[f] = static_cast<uint32_t>(l0 >> shift);
    shifted[f + 1] = static_cast<uint32_t>(l1 >> shift);
    shifted[f + 2] = static_cast<uint32_t>(l2 >> shift);
    total += uint64_t{shifted[f]} + shifted[f + 1] + shifted[f + 2];
  }
  out->mean = tri.empty() ? 0 : static_cast<int64_t>(total / tri.size());
}

// What the second phase of a refinement (refineFaces) takes from the first (refineVertices).
struct RefinementProgress {
  LevelLengths lengths;             // of the coarse level (not for a regular level)
  std::vector<int32_t> centre;      // per coarse face: its centre vertex, or -1
  std::vector<uint8_t> splitCount;  // per coarse face: its split edges
  std::vector<uint32_t> oneSplit;   // the faces with one split edge, in order
  size_t fineFaces = 0;
  bool notPaired = false;           // see refineVertices
  uint32_t vertices = 0;            // of the fine level
  int bits = 0;
};

// Steps 1-3 of a refinement: the regular flag, split bits and centre bits; `out` gets the
// new vertices (splitEdge, centreFace, edgeVertex, regular), `progress` what steps 4-5
// need. False when the finer mesh would exceed the decoder limits (corrupt stream).
template <class Symbols>
bool refineVertices(const std::vector<uint32_t>& coarse, const Topology& topo, uint32_t vertexCount,
                    const std::vector<int32_t>& positions, int bits, RefinementModels& models, Symbols& symbols,
                    RefinementProgress* progress, RefinedLevel* out) {
  const size_t halfEdges = coarse.size();
  const int32_t* ctwin = topo.twin.data();
  // mid[h]: the new vertex on half-edge h's edge, or -1.
  out->edgeVertex.assign(halfEdges, -1);
  int32_t* mid = out->edgeVertex.data();
  out->triangles.clear();
  out->centreFace.clear();
  out->regular = symbols.regular(models.regular) != 0;
  const bool regular = out->regular;
  progress->bits = bits;

  uint32_t next = vertexCount;
  LevelLengths& lengths = progress->lengths;
  if (!regular) levelLengths(coarse, positions, bits, &lengths);
  const uint8_t* rank = lengths.rank.data();
  // Locals, so that the compiler need not reload them after every symbol (the coder's stores
  // could alias the vector's fields).
  const uint32_t* shiftedLength = lengths.shifted.data();
  const int64_t meanLength = lengths.mean;
  // Written in place (at most one entry per half-edge), trimmed after the loop: no branch on
  // the split bit, which is as unpredictable as the data.
  out->splitEdge.resize(halfEdges);
  int32_t* splitEdge = out->splitEdge.data();
  size_t edgeVertices = 0;
  // Whether some half-edge's twin is itself or has another twin (only a corrupt base mesh or
  // what the refinement makes of it): then the fine edges across coarse edges are linked in
  // a pass of their own after the sub-faces, as the reference order defines, rather than
  // face by face (equivalent when the twins pair up).
  bool notPaired = false;
  for (size_t f = 0; f < halfEdges; f += 3) {
    // mid of this face's half-edges visited so far: no later visit in the face changes them
    // (a decision writes its own half-edge and its twin, which is not visited yet), and
    // reading them from here keeps the chain from bit to context out of memory.
    int32_t visitedMid[3] = {-1, -1, -1};
#pragma GCC unroll 3
    for (int i = 0; i < 3; ++i) {
      const int32_t h = static_cast<int32_t>(f) + i;
      const int32_t t = ctwin[h];
      notPaired |= (t >= 0) & ((t == h) | (ctwin[t >= 0 ? t : h] != h));
      if (t >= 0 && t < h) {
        mid[h] = visitedMid[i] = mid[t];  // decided when the edge was first visited
        continue;
      }
      int bit = 1;
      if (!regular) {
        // Context: how many edges of this face are already known and how many of those are
        // split, and how long the edge is among the edges of its face and of the face
        // across (the long edges of a coarse face are the ones that were split).
        int decided = 0, known = 0;
        for (int j = 0; j < 3; ++j) {
          if (j == i) continue;
          const int32_t g = static_cast<int32_t>(f) + j;
          const int32_t gt = ctwin[g];
          const bool across = gt >= 0;
          const int visited = (g < h) | (across & (gt < h));  // visited already
          const int split = ((j < i ? visitedMid[j] : mid[g]) >= 0) | (across & (mid[across ? gt : g] >= 0));
          decided += visited;
          known += visited & split;
        }
        const int rankAcross = t < 0 ? 3 : rank[t];
        const int ctx = (((decided * (decided + 1) / 2 + known) * 3 + rank[h]) * 4 + rankAcross) * 2 +
                        (shiftedLength[h] >= meanLength);
        bit = symbols.split(models.split[ctx], coarse[h], coarse[nextHalfEdge(h)]);
      }
      if (bit && next >= kMaxVertices) return false;
      const int32_t m = static_cast<int32_t>(next);
      mid[h] = visitedMid[i] = bit ? m : mid[h];
      if (t >= 0) mid[t] = bit ? m : mid[t];
      splitEdge[edgeVertices] = h;
      edgeVertices += static_cast<size_t>(bit);
      if (bit) symbols.newVertex(next, h);
      next += static_cast<uint32_t>(bit);
    }
  }
  out->splitEdge.resize(edgeVertices);

  // Centre bits, and the number of fine faces each coarse face becomes.
  const size_t faceCount = halfEdges / 3;
  std::vector<int32_t>& centre = progress->centre;
  std::vector<uint8_t>& splitCount = progress->splitCount;
  std::vector<uint32_t>& oneSplit = progress->oneSplit;
  centre.assign(faceCount, -1);
  splitCount.resize(faceCount);
  oneSplit.resize(faceCount);
  size_t oneSplitCount = 0;
  size_t fineFaces = 0;
  for (size_t f = 0; f < faceCount; ++f) {
    const int count = (mid[3 * f] >= 0) + (mid[3 * f + 1] >= 0) + (mid[3 * f + 2] >= 0);
    splitCount[f] = static_cast<uint8_t>(count);
    oneSplit[oneSplitCount] = static_cast<uint32_t>(f);
    oneSplitCount += count == 1;
    if (!regular && count == 0 && symbols.centre(models.centre, &coarse[3 * f])) {
      if (next >= kMaxVertices) return false;
      centre[f] = static_cast<int32_t>(next);
      out->centreFace.push_back(static_cast<uint32_t>(f));
      symbols.newCentre(next, &coarse[3 * f]);
      ++next;
    }
    fineFaces += centre[f] >= 0 ? 3 : count + 1;
  }
  oneSplit.resize(oneSplitCount);
  std::vector<uint32_t>().swap(lengths.shifted);  // only the ranks are read after this
  if (fineFaces > kMaxTriangles) return false;
  progress->fineFaces = fineFaces;
  progress->notPaired = notPaired;
  progress->vertices = next;
  return true;
}

// How much of the fine topology refineFaces makes: the next refinement reads only the twins,
// the parallelogram rule the stars (valence and vertexEdge) too, and after the last level of
// a decode nothing reads either (the twins of the finest level, the largest, were about 5 %
// of the decoder's time, the stars 2 %).
enum class FineAdjacency { kNone, kTwins, kTwinsAndStars };

// Steps 4-5 of a refinement: the diagonal bits as the fine faces are made, their adjacency
// (as much as `adjacency` asks for), and the edge flips. With `finePositions` (the positions
// of the fine level's vertices, new ones included) the decisions take their contexts from
// lengths between them (the ...ByLength models); without, from the coarse lengths only.
// False on a flip of an edge that is not there (corrupt stream).
template <class Symbols>
bool refineFaces(const std::vector<uint32_t>& coarse, const Topology& topo, RefinementModels& models, Symbols& symbols,
                 const RefinementProgress& progress, const int32_t* finePositions, FineAdjacency adjacency,
                 RefinedLevel* out) {
  const bool twins = adjacency != FineAdjacency::kNone;
  const size_t halfEdges = coarse.size();
  const size_t faceCount = halfEdges / 3;
  const int32_t* ctwin = topo.twin.data();
  const int32_t* mid = out->edgeVertex.data();
  const uint8_t* rank = progress.lengths.rank.data();
  const std::vector<int32_t>& centre = progress.centre;
  const std::vector<uint8_t>& splitCount = progress.splitCount;
  const std::vector<uint32_t>& oneSplit = progress.oneSplit;
  const size_t fineFaces = progress.fineFaces;
  const bool notPaired = progress.notPaired;
  const uint32_t next = progress.vertices;
  // Squared lengths between fine vertices, shifted below 2^32 as LevelLengths::shifted.
  const int lengthShift = std::max(0, 2 * progress.bits - 30);
  auto fineLength = [&](uint32_t a, uint32_t b) {
    return static_cast<uint64_t>(squaredLength(finePositions, a, b)) >> lengthShift;
  };

  // The finer mesh and its adjacency, from the structure of each refinement pattern: the
  // sub-faces of a coarse face meet along known edges, and across a coarse edge the fine
  // half-edges running along it (one, or two halves around its new vertex) meet those of the
  // face across. along[2h + part] is the fine half-edge on part 0 (from the start of coarse
  // half-edge h to its new vertex, or to its end) or part 1 (new vertex to end).
  std::vector<uint32_t>& ft = out->triangles;
  std::vector<int32_t>& twin = out->topology.twin;
  ft.resize(3 * fineFaces);
  if (twins)
    twin.assign(3 * fineFaces, -1);
  else
    twin.clear();
  std::vector<int32_t> along(twins ? 2 * halfEdges : 0, -1);
  int32_t unusedAlong[6];  // the sub-faces' writes to `along` land here without twins
  int32_t written = 0;
  auto emit = [&](uint32_t a, uint32_t b, uint32_t c) {
    ft[written] = a;
    ft[written + 1] = b;
    ft[written + 2] = c;
    written += 3;
    return written - 3;  // its first half-edge
  };
  auto link = [&](int32_t a, int32_t b) {
    if (!twins) return;
    twin[a] = b;
    twin[b] = a;
  };
  // The fine half-edges along a coarse edge, lo[part] from its lower half-edge and hi[part]
  // from the other: an unsplit edge's part 0 meets part 0; a split one's part 0 meets the
  // other's part 1, and part 1 the other's part 0.
  auto linkAcross = [&](const int32_t* lo, const int32_t* hi, bool split) {
    if (!split) {
      if (lo[0] >= 0 && hi[0] >= 0) link(lo[0], hi[0]);
    } else {
      if (lo[0] >= 0 && hi[1] >= 0) link(lo[0], hi[1]);
      if (lo[1] >= 0 && hi[0] >= 0) link(lo[1], hi[0]);
    }
  };
  std::vector<uint32_t> firstSub(faceCount);  // first fine face of each coarse face
  for (size_t f = 0; f < halfEdges; f += 3) {
    firstSub[f / 3] = static_cast<uint32_t>(written / 3);
    const uint32_t v[3] = {coarse[f], coarse[f + 1], coarse[f + 2]};
    const int32_t m[3] = {mid[f], mid[f + 1], mid[f + 2]};  // m[i] on edge v[i] v[i+1]
    const int splits = splitCount[f / 3];
    int32_t* al = twins ? &along[2 * f] : unusedAlong;  // al[2i + part]: along coarse edge i of this face
    if (splits == 0 && centre[f / 3] >= 0) {
      const uint32_t c = static_cast<uint32_t>(centre[f / 3]);
      const int32_t s0 = emit(v[0], v[1], c), s1 = emit(v[1], v[2], c), s2 = emit(v[2], v[0], c);
      al[0] = s0, al[2] = s1, al[4] = s2;
      link(s0 + 1, s1 + 2);
      link(s1 + 1, s2 + 2);
      link(s2 + 1, s0 + 2);
    } else if (splits == 0) {
      const int32_t s0 = emit(v[0], v[1], v[2]);
      al[0] = s0, al[2] = s0 + 1, al[4] = s0 + 2;
    } else if (splits == 3) {
      const uint32_t m01 = m[0], m12 = m[1], m20 = m[2];
      const int32_t s0 = emit(v[0], m01, m20), s1 = emit(m01, v[1], m12), s2 = emit(m20, m12, v[2]),
                    s3 = emit(m01, m12, m20);
      al[0] = s0, al[1] = s1, al[2] = s1 + 1, al[3] = s2 + 1, al[4] = s2 + 2, al[5] = s0 + 2;
      link(s0 + 1, s3 + 2);
      link(s1 + 2, s3);
      link(s2, s3 + 1);
    } else if (splits == 1) {
      const int i = m[0] >= 0 ? 0 : m[1] >= 0 ? 1 : 2;  // split edge v1 v2 = v[i] v[i+1]
      const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
      const uint32_t v1 = v[i], v2 = v[i1], v3 = v[i2], mm = m[i];
      const int32_t s0 = emit(v1, mm, v3), s1 = emit(mm, v2, v3);
      al[2 * i] = s0, al[2 * i + 1] = s1, al[2 * i1] = s1 + 1, al[2 * i2] = s0 + 2;
      link(s0 + 1, s1 + 2);
    } else {
      const int i = m[0] < 0 ? 0 : m[1] < 0 ? 1 : 2;  // unsplit edge v1 v2 = v[i] v[i+1]
      const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
      const uint32_t v1 = v[i], v2 = v[i1], v3 = v[i2];
      const uint32_t m13 = m[i2], m23 = m[i1];
      const int32_t s0 = emit(v3, m13, m23);  // v3->m13, m13->m23, m23->v3
      al[2 * i2] = s0, al[2 * i1 + 1] = s0 + 2;
      // Diagonal v2-m13 is the shorter (at the midpoints) exactly when v2v3 is shorter than
      // v3v1, which is when v3v1 has the higher rank in the face (ties give equal ranks).
      const int nearer = rank[f + i2] > rank[f + i1];
      BitModel& diagonalModel =
          finePositions ? models.diagonalByLength[nearer * RefinementModels::kRatioBuckets +
                                                  ratioBucket(fineLength(v1, m23), fineLength(v2, m13))]
                        : models.diagonal[nearer];
      if (symbols.diagonal(diagonalModel, v1, v2, m13, m23) == 0) {
        const int32_t s1 = emit(v1, v2, m13), s2 = emit(m23, m13, v2);
        al[2 * i] = s1, al[2 * i2 + 1] = s1 + 2, al[2 * i1] = s2 + 2;
        link(s0 + 1, s2);
        link(s1 + 1, s2 + 1);
      } else {
        const int32_t s1 = emit(m23, m13, v1), s2 = emit(v2, m23, v1);
        al[2 * i2 + 1] = s1 + 1, al[2 * i1] = s2, al[2 * i] = s2 + 2;
        link(s0 + 1, s1);
        link(s1 + 2, s2 + 1);
      }
    }
    if (notPaired || !twins) continue;
    // Across the face's edges whose twin (the lower half-edge) was emitted before.
    for (int i = 0; i < 3; ++i) {
      const int32_t h = static_cast<int32_t>(f) + i;
      const int32_t t = ctwin[h];
      if (t < 0 || t >= h) continue;
      linkAcross(&along[2 * t], &al[2 * i], mid[t] >= 0);
    }
  }
  // With unpaired twins, the reference order: a pass of its own, from each lower half-edge.
  for (size_t h = 0; h < halfEdges && notPaired && twins; ++h) {
    const int32_t t = topo.twin[h];
    if (t < static_cast<int32_t>(h)) continue;  // boundary, or done from the twin
    linkAcross(&along[2 * h], &along[2 * t], mid[h] >= 0);
  }
  const size_t fineHalfEdges = out->triangles.size();

  // Edge flips.
  std::vector<uint8_t> involved(faceCount, 0);
  for (size_t f = 0; f < faceCount; ++f) involved[f] = centre[f] >= 0;  // a split face never flips
  auto candidate = [&](int32_t h) {  // coarse half-edge h of a 1:2 face: may it flip?
    const int32_t t = topo.twin[h];
    if (t < 0) return false;
    const size_t g = static_cast<size_t>(t) / 3;
    return !involved[g] && splitCount[g] <= 1;
  };
  // The fine face of coarse face g holding the directed edge a -> b.
  auto subFaceWith = [&](size_t g, uint32_t a, uint32_t b) -> int64_t {
    const uint32_t count = splitCount[g] + 1;
    for (uint32_t s = firstSub[g]; s < firstSub[g] + count; ++s)
      for (int k = 0; k < 3; ++k)
        if (out->triangles[3 * s + k] == a && out->triangles[3 * s + (k + 1) % 3] == b) return s;
    return -1;
  };
  // The corner of fine face s two after its first corner equal to `first`: the apex
  // across the edge leaving `first`, as the flip below takes it.
  auto apexAfter = [&](int64_t s, uint32_t first) {
    const uint32_t* t = &out->triangles[3 * s];
    const int k = t[0] == first ? 0 : t[1] == first ? 1 : 2;
    return t[(k + 2) % 3];
  };
  for (size_t k = 0; k < oneSplit.size(); ++k) {
    const size_t f = oneSplit[k];
    if (involved[f]) continue;
    const size_t h0 = 3 * f;
    const int i = mid[h0] >= 0 ? 0 : mid[h0 + 1] >= 0 ? 1 : 2;
    const int32_t left = static_cast<int32_t>(h0 + (i + 2) % 3), right = static_cast<int32_t>(h0 + (i + 1) % 3);
    int32_t cands[2];
    int count = 0;
    if (candidate(left)) cands[count++] = left;
    if (candidate(right)) cands[count++] = right;
    if (count == 0) continue;
    uint32_t edges[4];
    for (int k = 0; k < count; ++k) {
      edges[2 * k] = coarse[cands[k]];
      edges[2 * k + 1] = coarse[nextHalfEdge(cands[k])];
    }
    int rankSum[2], unsplitBeyond[2];
    for (int k = 0; k < count; ++k) {
      const int32_t t = topo.twin[cands[k]];
      rankSum[k] = rank[cands[k]] + rank[t];
      unsplitBeyond[k] = splitCount[static_cast<size_t>(t) / 3] == 0;
    }
    // With positions: per candidate, the squared lengths of its edge (a, b) and of the edge
    // (p, q) between the apices of its two fine faces, which a flip would make.
    uint64_t oldLength[2], newLength[2];
    int bucket = RefinementModels::kRatioBuckets - 1;
    if (finePositions) {
      for (int k = 0; k < count; ++k) {
        const uint32_t a = edges[2 * k], b = edges[2 * k + 1];
        const int64_t f1 = subFaceWith(f, a, b), f2 = subFaceWith(static_cast<size_t>(topo.twin[cands[k]]) / 3, b, a);
        if (f1 < 0 || f2 < 0) return false;
        const uint32_t p = apexAfter(f1, a), q = apexAfter(f2, b);
        oldLength[k] = fineLength(a, b);
        newLength[k] = fineLength(p, q);
        bucket = std::min(bucket, ratioBucket(newLength[k], oldLength[k]));
      }
    }
    constexpr int kBuckets = RefinementModels::kRatioBuckets;
    BitModel& flipModel =
        finePositions ? models.flipByLength[(count == 1 ? unsplitBeyond[0] : 2 + unsplitBeyond[0] + unsplitBeyond[1]) * kBuckets + bucket]
        : count == 1 ? models.flipOne[rankSum[0] * 2 + unsplitBeyond[0]]
                     : models.flipTwo[(std::max(rankSum[0], rankSum[1]) * 5 + std::min(rankSum[0], rankSum[1])) * 3 +
                                      unsplitBeyond[0] + unsplitBeyond[1]];
    if (!symbols.flip(flipModel, edges, count)) continue;
    int32_t chosen = cands[0];
    if (count == 2) {  // (rankSum[1] is only set with two candidates)
      const int sideContext = rankSum[0] > rankSum[1] ? 0 : rankSum[0] == rankSum[1] ? 1 : 2;
      // The candidates' ratios new / old compared by cross products (each factor < 2^32).
      BitModel& sideModel =
          finePositions ? models.sideByLength[sideContext * kBuckets +
                                              ratioBucket(newLength[0] * oldLength[1], newLength[1] * oldLength[0])]
                        : models.side[sideContext];
      if (!symbols.side(sideModel, edges)) chosen = cands[1];
    }
    const size_t g = static_cast<size_t>(topo.twin[chosen]) / 3;
    const uint32_t a = coarse[chosen], b = coarse[nextHalfEdge(chosen)];
    const int64_t f1 = subFaceWith(f, a, b), f2 = subFaceWith(g, b, a);
    if (f1 < 0 || f2 < 0) return false;
    involved[f] = involved[g] = 1;
    uint32_t* t1 = &out->triangles[3 * f1];
    uint32_t* t2 = &out->triangles[3 * f2];
    // t1 = (a, b, p) and t2 = (b, a, q) up to rotation; k1, k2: the corners of a and b.
    const int k1 = t1[0] == a ? 0 : t1[1] == a ? 1 : 2, k2 = t2[0] == b ? 0 : t2[1] == b ? 1 : 2;
    const int32_t e1 = static_cast<int32_t>(3 * f1), e2 = static_cast<int32_t>(3 * f2);
    const int32_t bp = twins ? twin[e1 + (k1 + 1) % 3] : -1, pa = twins ? twin[e1 + (k1 + 2) % 3] : -1;  // outside t1
    const int32_t aq = twins ? twin[e2 + (k2 + 1) % 3] : -1, qb = twins ? twin[e2 + (k2 + 2) % 3] : -1;  // outside t2
    const uint32_t p = t1[(k1 + 2) % 3], q = t2[(k2 + 2) % 3];
    t1[0] = a, t1[1] = q, t1[2] = p;  // a->q, q->p, p->a
    t2[0] = q, t2[1] = b, t2[2] = p;  // q->b, b->p, p->q
    auto relink = [&](int32_t x, int32_t y) {
      if (!twins) return;
      twin[x] = y;
      if (y >= 0) twin[y] = x;
    };
    relink(e1, aq);
    relink(e1 + 2, pa);
    relink(e2, qb);
    relink(e2 + 1, bp);
    relink(e1 + 1, e2 + 2);
  }

  // Valence and one outgoing half-edge per vertex (the boundary one if any, else the first).
  Topology& fine = out->topology;
  fine.triangles = &out->triangles;
  if (adjacency != FineAdjacency::kTwinsAndStars) {
    fine.valence.clear();
    fine.vertexEdge.clear();
    return true;
  }
  fine.valence.assign(next, 0);
  fine.vertexEdge.assign(next, -1);
  uint32_t* valence = fine.valence.data();
  int32_t* vertexEdge = fine.vertexEdge.data();
  const uint32_t* ftri = out->triangles.data();
  const int32_t* ftwin = twin.data();
  // The lowest-numbered half-edge: stored by every half-edge, from the last to the first
  // (no load, no branch); then the highest-numbered boundary one where there is one.
  for (size_t e = fineHalfEdges; e-- > 0;) {
    const uint32_t v = ftri[e];
    ++valence[v];
    vertexEdge[v] = static_cast<int32_t>(e);
  }
  for (size_t e = 0; e < fineHalfEdges; ++e)
    if (ftwin[e] < 0) vertexEdge[ftri[e]] = static_cast<int32_t>(e);
  return true;
}

}  // namespace wavemesh

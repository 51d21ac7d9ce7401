// The encoder: quantize, cut into a manifold, build the pyramid by subdivision inversion
// (fine to coarse), then write it coarse to fine by running the decoder's refinement with
// symbols answered from the pyramid, checking every level against the mesh it must give.
#include <algorithm>
#include <array>
#include <cstring>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "attribute_values.h"
#include "base_mesh_coder.h"
#include "base_traversal.h"
#include "byte_io.h"
#include "crc32c.h"
#include "entropy.h"
#include "geometry_coder.h"
#include "manifold_cut.h"
#include "mesh_topology.h"
#include "quantization.h"
#include "refinement.h"
#include "side_data.h"
#include "simplifier.h"
#include "stream_format.h"
#include "stream_header.h"
#include "threads.h"
#include "wavemesh/wavemesh.h"
#include "wedges.h"

namespace wavemesh {

int resolveThreads(int requested) {
#if WAVEMESH_HAS_THREADS
  if (requested > 0) return std::min(requested, 1024);
  return static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 1024u));
#else
  (void)requested;
  return 1;
#endif
}
namespace {


// One simplification step: `fine` (manifold vertex ids) is refined from the next coarser
// level by splitting edges and faces. Children and centres are in the level's local ids
// (its vertices numbered by first appearance in `fine`, as compact() gives them).
struct PyramidLevel {
  std::vector<uint32_t> fine;      // the level's triangles in its local ids
  std::vector<uint32_t> ids;       // local id -> manifold id
  Topology topology;               // of `fine`, kept from simplification
                                   // (writeLevels takes it; rebind .triangles before use)
  std::vector<uint32_t> children;  // (child, parent, parent) triples
  std::vector<uint32_t> centres;   // (centre, a, b, c) with (a, b, c) the coarse face
};

// Values keyed by vertex pairs (a, b), rows by a: built once per level, each lookup scans
// one short row (a vertex is the end of a few split edges), no hashing.
class PairIndex {
 public:
  void build(uint32_t vertexCount, const std::vector<uint32_t>& a, const std::vector<uint32_t>& b,
             const std::vector<uint32_t>& value) {
    start_.assign(vertexCount + 1, 0);
    for (uint32_t x : a) ++start_[x + 1];
    for (uint32_t v = 0; v < vertexCount; ++v) start_[v + 1] += start_[v];
    other_.resize(a.size());
    value_.resize(a.size());
    std::vector<uint32_t> fill(start_.begin(), start_.end() - 1);
    for (size_t i = 0; i < a.size(); ++i) {
      other_[fill[a[i]]] = b[i];
      value_[fill[a[i]]++] = value[i];
    }
  }
  int64_t find(uint32_t a, uint32_t b) const {
    for (uint32_t i = start_[a]; i < start_[a + 1]; ++i)
      if (other_[i] == b) return value_[i];
    return -1;
  }
  size_t size() const { return other_.size(); }

 private:
  std::vector<uint32_t> start_, other_, value_;
};

// A level worth coding removes enough vertices to pay for its symbols and framing.
bool worthALevel(size_t removed, size_t vertices) { return removed >= 4 && removed * 50 >= vertices; }

// Renumbers the vertices of `tris` compactly (first appearance order). Returns the new ids'
// original ids; `tris` is rewritten in place.
std::vector<uint32_t> compact(std::vector<uint32_t>* tris, std::vector<int32_t>* scratch) {
  std::vector<uint32_t> ids;
  for (uint32_t& v : *tris) {
    int32_t& slot = (*scratch)[v];
    if (slot < 0) {
      slot = static_cast<int32_t>(ids.size());
      ids.push_back(v);
    }
    v = static_cast<uint32_t>(slot);
  }
  for (uint32_t v : ids) (*scratch)[v] = -1;
  return ids;
}

// Undoes compact(): `tris` in the manifold ids `ids` maps its local ids to.
std::vector<uint32_t> toManifoldIds(std::vector<uint32_t> tris, const std::vector<uint32_t>& ids) {
  for (uint32_t& v : tris) v = ids[v];
  return tris;
}

// Answers the refinement's questions from the pyramid and writes them (see refinement.h)
// with a RangeEncoder, or keeps them with a DecisionRecorder.
template <class Coder>
struct EncoderSymbols {
  Coder& rc;
  const std::vector<uint32_t>& coarse;      // decoder numbering
  std::vector<uint32_t>& decToGlobal;       // grows with the new vertices
  const PairIndex& splits;                  // (lower, higher parent) -> child, fine-local ids
  const PairIndex& centres;                 // directed coarse edge -> centre of its face
  const std::vector<uint32_t>& fineIds;     // fine-local -> manifold id
  const Topology& fineTopo;                 // of level.fine, in fine-local ids
  const std::vector<int32_t>& globalToFine;
  bool isRegular;

  uint32_t fineId(uint32_t dec) const { return static_cast<uint32_t>(globalToFine[decToGlobal[dec]]); }
  int regular(BitModel& m) {
    rc.encode(m, isRegular);
    return isRegular;
  }
  int64_t childOf(uint32_t a, uint32_t b) const {
    const uint32_t x = fineId(a), y = fineId(b);
    return splits.find(std::min(x, y), std::max(x, y));
  }
  int split(BitModel& m, uint32_t a, uint32_t b) {
    const int bit = childOf(a, b) >= 0;
    rc.encode(m, bit);
    return bit;
  }
  // A missing child cannot happen (the bit said split); it would make sameMesh fail.
  void newVertex(uint32_t, int32_t h) {
    const int64_t c = childOf(coarse[h], coarse[nextHalfEdge(h)]);
    decToGlobal.push_back(c >= 0 ? fineIds[c] : decToGlobal[coarse[h]]);
  }
  int centre(BitModel& m, const uint32_t* f) {
    const int bit = centres.find(fineId(f[0]), fineId(f[1])) >= 0;
    rc.encode(m, bit);
    return bit;
  }
  void newCentre(uint32_t, const uint32_t* f) {
    const int64_t c = centres.find(fineId(f[0]), fineId(f[1]));
    decToGlobal.push_back(c >= 0 ? fineIds[c] : decToGlobal[f[0]]);
  }
  bool fineEdge(uint32_t decA, uint32_t decB) const {
    return fineTopo.adjacent(fineId(decA), fineId(decB));
  }
  // Asks for the face itself: the edge v2-m13 may exist elsewhere (made by a flip nearby).
  int diagonal(BitModel& m, uint32_t v1, uint32_t v2, uint32_t m13, uint32_t) {
    const int32_t h = fineTopo.find(fineId(v1), fineId(v2));
    const int bit = h >= 0 && (*fineTopo.triangles)[prevHalfEdge(h)] == fineId(m13) ? 0 : 1;
    rc.encode(m, bit);
    return bit;
  }
  // An unsplit coarse edge stays a fine edge unless the refinement flips it.
  int flip(BitModel& m, const uint32_t* edges, int count) {
    int bit = 0;
    for (int k = 0; k < count; ++k) bit |= !fineEdge(edges[2 * k], edges[2 * k + 1]);
    rc.encode(m, bit);
    return bit;
  }
  int side(BitModel& m, const uint32_t* edges) {
    const int bit = !fineEdge(edges[0], edges[1]);
    rc.encode(m, bit);
    return bit;
  }
};

// Keeps the decisions given to it, to be coded later in the same order and with the same
// models (which it leaves as they are).
struct DecisionRecorder {
  std::vector<std::pair<BitModel*, uint8_t>> decisions;
  void encode(BitModel& m, int bit) { decisions.push_back({&m, static_cast<uint8_t>(bit)}); }
  void replay(RangeEncoder* rc) const {
    for (const auto& d : decisions) rc->encode(*d.first, d.second);
  }
};

uint32_t edgeCount(const Topology& topo) {
  uint32_t e = 0;
  for (size_t h = 0; h < topo.twin.size(); ++h) e += topo.twin[h] < 0 || topo.twin[h] > static_cast<int32_t>(h);
  return e;
}

// True if `refined` (decoder ids) is exactly the fine mesh of the level, face for face.
bool sameMesh(const std::vector<uint32_t>& refined, const std::vector<uint32_t>& decToGlobal,
              const std::vector<int32_t>& globalToFine, const std::vector<uint32_t>& fine, const Topology& fineTopo) {
  if (refined.size() != fine.size()) return false;
  std::vector<uint8_t> hit(fine.size() / 3, 0);
  for (size_t f = 0; f < refined.size(); f += 3) {
    uint32_t l[3];
    for (int k = 0; k < 3; ++k) {
      const int32_t id = globalToFine[decToGlobal[refined[f + k]]];
      if (id < 0) return false;
      l[k] = static_cast<uint32_t>(id);
    }
    const int32_t h = fineTopo.find(l[0], l[1]);
    if (h < 0 || fine[prevHalfEdge(h)] != l[2] || hit[h / 3]) return false;
    hit[h / 3] = 1;
  }
  return true;
}

// The triangles in Morton order of their first corner, so that vertices numbered by first
// appearance are close in memory when they are close in space. Only speed depends on it
// (the output is a permutation either way), but at a million vertices it is a factor two.
std::vector<uint32_t> spatiallySorted(const std::vector<uint32_t>& indices, const std::vector<uint32_t>& q, int bits) {
  const size_t count = indices.size() / 3;
  auto spread = [](uint64_t x) {  // 10 bits -> every third bit of 30
    x &= 0x3FF;
    x = (x | (x << 16)) & 0x030000FF;
    x = (x | (x << 8)) & 0x0300F00F;
    x = (x | (x << 4)) & 0x030C30C3;
    x = (x | (x << 2)) & 0x09249249;
    return x;
  };
  const int shift = std::max(0, bits - 10);
  std::vector<uint32_t> code(count);
  for (size_t t = 0; t < count; ++t) {
    const uint32_t v = indices[3 * t];
    code[t] = static_cast<uint32_t>(spread(q[3 * v] >> shift) | spread(q[3 * v + 1] >> shift) << 1 |
                                    spread(q[3 * v + 2] >> shift) << 2);
  }
  // A stable sort by code (ties in triangle order): three counting-sort passes of 10 bits,
  // least significant first; std::sort of (code, index) pairs was 4 % of an encode.
  std::vector<uint32_t> order(count), swapped(count);
  for (size_t t = 0; t < count; ++t) order[t] = static_cast<uint32_t>(t);
  for (int pass = 0; pass < 3; ++pass) {
    const int digitShift = 10 * pass;
    uint32_t start[1025] = {};
    for (size_t t = 0; t < count; ++t) ++start[((code[t] >> digitShift) & 0x3FF) + 1];
    for (int d = 0; d < 1024; ++d) start[d + 1] += start[d];
    for (uint32_t t : order) swapped[start[(code[t] >> digitShift) & 0x3FF]++] = t;
    order.swap(swapped);
  }
  std::vector<uint32_t> out(indices.size());
  for (size_t i = 0; i < count; ++i) {
    const size_t t = order[i];
    for (int k = 0; k < 3; ++k) out[3 * i + k] = indices[3 * t + k];
  }
  return out;
}

struct WrittenLevels {
  std::vector<std::vector<uint8_t>> chunks;  // chunks 1.. of the stream (without their checks)
  std::vector<LevelEntry> entries;           // levels 0.. (chunk 0 bytes filled in later)
  std::vector<uint32_t> baseTriangles;       // decoder numbering
  std::vector<uint32_t> decToGlobal;
  std::vector<std::vector<Parents>> parents;  // per chunk 1..: the new vertices' parents
  std::vector<std::vector<VertexGeometry>> normals;  // per chunk 1..: their face normals, if wanted
  std::vector<uint32_t> finalTriangles;      // the last level, decoder numbering
  std::vector<int32_t> positions;            // grid positions, decoder numbering
  int failedLevel = -1;                      // pyramid index whose check failed, or -1
};

// Writes the pyramid coarse to fine. levels[0] is the finest step; `base` the coarsest mesh.
// `scratch` holds globalCount -1s, and does again on return.
void writeLevels(std::vector<PyramidLevel>& levels, const std::vector<uint32_t>& base,
                 const std::vector<int32_t>& globalPositions, uint32_t globalCount, const EncodeOptions& options,
                 const AttributeChannels& channels, std::vector<int32_t>* scratch, WrittenLevels* w) {
  const bool normals = wantsNormals(channels);
  const int bits = options.position_bits;
  const bool midpointOnly = options.prediction == EncodeOptions::Prediction::kMidpointOnly;
  w->decToGlobal.clear();
  std::vector<uint32_t> current = baseTraversalOrder(base, globalCount);
  w->decToGlobal = compact(&current, scratch);
  w->baseTriangles = current;
  w->entries.push_back({0, static_cast<uint32_t>(w->decToGlobal.size()), static_cast<uint32_t>(current.size() / 3)});

  std::vector<int32_t> pos;
  pos.reserve(3 * size_t{globalCount});
  for (uint32_t g : w->decToGlobal) pos.insert(pos.end(), &globalPositions[3 * g], &globalPositions[3 * g] + 3);
  RefinementModels refinementModels;
  GeometryModels geometryModels;
  std::vector<int32_t> globalToFine(globalCount, -1);
  // The adjacency of the current mesh; each level's refined mesh is built once and becomes
  // the next level's coarse mesh, as in the decoder.
  Topology topo;
  bool ok = topo.build(current, static_cast<uint32_t>(w->decToGlobal.size()));
  for (int i = static_cast<int>(levels.size()) - 1; i >= 0; --i) {
    PyramidLevel& level = levels[i];
    const uint32_t coarseVertices = static_cast<uint32_t>(w->decToGlobal.size());
    // Taken from the level (given back if the level fails: the pyramid ends there).
    std::vector<uint32_t> fineLocal = std::move(level.fine);
    const std::vector<uint32_t> fineIds = std::move(level.ids);
    for (uint32_t k = 0; k < fineIds.size(); ++k) globalToFine[fineIds[k]] = static_cast<int32_t>(k);
    // The pyramid's adjacency of this mesh, in the same numbering (built again only when a
    // failed attempt already used it up).
    Topology fineTopo = std::move(level.topology);
    fineTopo.triangles = &fineLocal;
    if (fineTopo.twin.size() != fineLocal.size()) ok = ok && fineTopo.build(fineLocal, static_cast<uint32_t>(fineIds.size()), false);

    std::vector<uint8_t> conn, geom;
    RefinedLevel refined;
    if (ok) {
      PairIndex splits, centres;
      {
        std::vector<uint32_t> a, b, v;
        for (size_t k = 0; k < level.children.size(); k += 3) {
          a.push_back(std::min(level.children[k + 1], level.children[k + 2]));
          b.push_back(std::max(level.children[k + 1], level.children[k + 2]));
          v.push_back(level.children[k]);
        }
        splits.build(static_cast<uint32_t>(fineIds.size()), a, b, v);
        a.clear(), b.clear(), v.clear();
        for (size_t k = 0; k < level.centres.size(); k += 4)
          for (int i = 0; i < 3; ++i) {
            a.push_back(level.centres[k + 1 + i]);
            b.push_back(level.centres[k + 1 + (i + 1) % 3]);
            v.push_back(level.centres[k]);
          }
        centres.build(static_cast<uint32_t>(fineIds.size()), a, b, v);
      }
      // Steps 1-3 coded; the faces (steps 4-5) made with their decisions kept, for the check
      // and for the geometry, whose choices say whether they are coded before it (the kept
      // decisions) or after it with contexts from its positions (refinement.h: made again).
      RangeEncoder rc(&conn);
      const bool regular = splits.size() == edgeCount(topo) && centres.size() == 0;
      EncoderSymbols<RangeEncoder> symbols{rc, current, w->decToGlobal, splits, centres, fineIds, fineTopo, globalToFine, regular};
      DecisionRecorder recorder;
      EncoderSymbols<DecisionRecorder> kept{recorder, current, w->decToGlobal, splits, centres, fineIds, fineTopo, globalToFine, regular};
      RefinementProgress progress;
      ok = refineVertices(current, topo, coarseVertices, pos, bits, refinementModels, symbols, &progress, &refined);
      ok = ok && refineFaces(current, topo, refinementModels, kept, progress, nullptr, FineAdjacency::kTwinsAndStars,
                             &refined);
      ok = ok && sameMesh(refined.triangles, w->decToGlobal, globalToFine, fineLocal, fineTopo);
      if (ok) {
        for (size_t k = coarseVertices; k < w->decToGlobal.size(); ++k)
          pos.insert(pos.end(), &globalPositions[3 * w->decToGlobal[k]], &globalPositions[3 * w->decToGlobal[k]] + 3);
        const bool facesFirst =
            encodeLevelGeometry(geometryModels, {current, topo, refined, refined.topology, bits}, pos, midpointOnly, &geom);
        if (facesFirst)
          recorder.replay(&rc);
        else
          ok = refineFaces(current, topo, refinementModels, symbols, progress, pos.data(), FineAdjacency::kTwinsAndStars,
                           &refined);
      }
      rc.finish();
    }
    for (uint32_t g : fineIds) globalToFine[g] = -1;
    if (!ok) {
      level.fine = std::move(fineLocal);
      level.ids = fineIds;
      w->failedLevel = i;
      return;
    }
    // Only attributes read the parents (a mesh without them keeps none: 80 bytes a vertex).
    std::vector<Parents> parents;
    if (channels.channels > 0) newVertexParents(current, refined.splitEdge, refined.centreFace, {}, &parents);
    const bool fine = wantsFineTriangles(channels);
    NewVertexFaces faces;
    if (normals || fine) faces.build(refined.triangles, coarseVertices, static_cast<uint32_t>(parents.size()));
    if (fine) newVertexFineTriangles(refined.triangles, refined.topology.twin, faces, {}, &parents);
    std::vector<VertexGeometry> levelNormals;
    if (normals) newVertexNormals(refined.triangles, pos.data(), faces, &levelNormals);
    w->parents.push_back(std::move(parents));
    w->normals.push_back(std::move(levelNormals));
    std::vector<uint8_t> chunk;
    appendSubStream(kRefinement, conn, &chunk);
    appendSubStream(kResiduals, geom, &chunk);
    w->entries.push_back({chunk.size(), static_cast<uint32_t>(w->decToGlobal.size()),
                          static_cast<uint32_t>(refined.triangles.size() / 3)});
    w->chunks.push_back(std::move(chunk));
    current = std::move(refined.triangles);
    topo = std::move(refined.topology);
    topo.triangles = &current;
    if (options.progress) options.progress(0.5 + 0.5 * (levels.size() - i) / levels.size());
  }
  w->finalTriangles = std::move(current);
  w->positions = std::move(pos);
}

// The input as the connectivity sees it: vertices welded (or not), each with its wedges.
struct WeldedInput {
  uint32_t vertexCount = 0;
  std::vector<uint32_t> triangles;          // welded ids
  std::vector<uint32_t> q;                  // 3 per welded vertex, grid coordinates
  std::vector<uint32_t> wedgeOfCorner;      // per input corner: its wedge among its vertex's
  std::vector<std::vector<uint32_t>> reps;  // per welded vertex: an input vertex per wedge
};

// Welds used vertices with equal grid positions (when asked) and finds the distinct
// attribute values (wedges) around each welded vertex. `channels`: C per input vertex.
WeldedInput weldInput(const Mesh& mesh, const std::vector<uint32_t>& q, const std::vector<uint8_t>& used,
                      const std::vector<int32_t>& channels, int C, bool weld) {
  WeldedInput in;
  const size_t n = mesh.vertexCount();
  std::vector<uint32_t> welded(n, UINT32_MAX);
  if (weld) {
    std::unordered_map<uint64_t, std::vector<uint32_t>> byKey;  // hash -> welded ids
    byKey.reserve(n);
    for (size_t v = 0; v < n; ++v) {
      if (!used[v]) continue;
      const uint32_t* p = &q[3 * v];
      const uint64_t key = (uint64_t{p[0]} * 0x9E3779B97F4A7C15ull) ^ (uint64_t{p[1]} * 0xC2B2AE3D27D4EB4Full) ^
                           (uint64_t{p[2]} * 0x165667B19E3779F9ull);
      std::vector<uint32_t>& ids = byKey[key];
      for (uint32_t id : ids)
        if (std::memcmp(&in.q[3 * size_t{id}], p, 12) == 0) welded[v] = id;
      if (welded[v] == UINT32_MAX) {
        welded[v] = in.vertexCount++;
        ids.push_back(welded[v]);
        in.q.insert(in.q.end(), p, p + 3);
      }
    }
  } else {
    in.vertexCount = static_cast<uint32_t>(n);
    in.q = q;
    for (size_t v = 0; v < n; ++v) welded[v] = static_cast<uint32_t>(v);
  }
  // Wedges: the distinct channel tuples of the input vertices of each welded vertex.
  in.reps.assign(in.vertexCount, {});
  std::vector<uint32_t> wedgeOfVertex(n, 0);
  for (size_t v = 0; v < n; ++v) {
    if (!used[v]) continue;
    std::vector<uint32_t>& r = in.reps[welded[v]];
    uint32_t k = 0;
    // data() + offset, not &channels[i], and no memcmp of 0 bytes: without attributes the
    // vector is empty (its data() may be null).
    while (k < r.size() && C > 0 && std::memcmp(channels.data() + size_t{r[k]} * C, channels.data() + v * C, sizeof(int32_t) * C) != 0) ++k;
    if (k == r.size()) r.push_back(static_cast<uint32_t>(v));
    wedgeOfVertex[v] = k;
  }
  in.triangles.resize(mesh.indices.size());
  in.wedgeOfCorner.resize(mesh.indices.size());
  for (size_t i = 0; i < mesh.indices.size(); ++i) {
    in.triangles[i] = welded[mesh.indices[i]];
    in.wedgeOfCorner[i] = wedgeOfVertex[mesh.indices[i]];
  }
  return in;
}

// The wedge each final corner uses, from the input triangle it is: decoded triangles are
// input triangles up to order and rotation. `welded`: per final corner, its welded vertex.
bool matchCornerWedges(const WeldedInput& in, const std::vector<uint32_t>& welded, std::vector<uint32_t>* local) {
  // The rotation that puts the smallest id first (the first of equal ones).
  auto rotation = [](const uint32_t* t) {
    int r = 0;
    for (int k = 1; k < 3; ++k) {
      const uint32_t a[3] = {t[k], t[(k + 1) % 3], t[(k + 2) % 3]}, b[3] = {t[r], t[(r + 1) % 3], t[(r + 2) % 3]};
      if (std::lexicographical_compare(a, a + 3, b, b + 3)) r = k;
    }
    return r;
  };
  // Input triangles sorted by their rotated ids (ties by index), each group of equal ones
  // handed out in index order: the same choice on every platform (a hash map's order of
  // equal keys is its library's).
  struct Entry {
    uint32_t v[3];
    uint32_t t;
    bool operator<(const Entry& o) const {
      return v[0] != o.v[0] ? v[0] < o.v[0] : v[1] != o.v[1] ? v[1] < o.v[1] : v[2] != o.v[2] ? v[2] < o.v[2] : t < o.t;
    }
  };
  auto entryOf = [&rotation](const uint32_t* tri, uint32_t t) {
    const int r = rotation(tri);
    return Entry{{tri[r], tri[(r + 1) % 3], tri[(r + 2) % 3]}, t};
  };
  const size_t count = in.triangles.size() / 3;
  std::vector<Entry> entries(count);
  for (size_t t = 0; t < count; ++t) entries[t] = entryOf(&in.triangles[3 * t], static_cast<uint32_t>(t));
  std::sort(entries.begin(), entries.end());
  std::vector<uint32_t> taken(count, 0);  // per group start: entries handed out
  local->resize(welded.size());
  for (size_t f = 0; f + 2 < welded.size(); f += 3) {
    const uint32_t* d = &welded[f];
    const int rd = rotation(d);
    const Entry want = entryOf(d, 0);
    const size_t lo = static_cast<size_t>(std::lower_bound(entries.begin(), entries.end(), want) - entries.begin());
    const size_t at = lo + (lo < count ? taken[lo] : 0);
    if (at >= count || !std::equal(want.v, want.v + 3, entries[at].v)) return false;
    ++taken[lo];
    const uint32_t t = entries[at].t;
    const int rt = rotation(&in.triangles[3 * size_t{t}]);
    for (int k = 0; k < 3; ++k) (*local)[f + (rd + k) % 3] = in.wedgeOfCorner[3 * size_t{t} + (rt + k) % 3];
  }
  return true;
}

}  // namespace

Status encode(const Mesh& mesh, const EncodeOptions& options, std::vector<uint8_t>* out, StreamInfo* info) {
  if (options.position_bits < 8 || options.position_bits > 24)
    return Status::Error(StatusCode::kInvalidArgument,
                         "position bits must be between 8 and 24, not " + std::to_string(options.position_bits));
  if (options.effort < 0 || options.effort > 1)
    return Status::Error(StatusCode::kInvalidArgument, "effort must be 0 or 1, not " + std::to_string(options.effort));
  if (options.threads < 0)
    return Status::Error(StatusCode::kInvalidArgument, "threads must be 0 (the machine's cores) or more, not " +
                                                           std::to_string(options.threads));
  if (mesh.positions.size() % 3 != 0)
    return Status::Error(StatusCode::kInvalidArgument, "positions must hold 3 floats per vertex");
  if (mesh.indices.size() % 3 != 0)
    return Status::Error(StatusCode::kInvalidArgument, "the index count must be a multiple of 3");
  if (mesh.indices.empty()) return Status::Error(StatusCode::kInvalidArgument, "the mesh has no triangles");
  const size_t inputVertices = mesh.vertexCount();
  if (inputVertices > kMaxVertices || mesh.triangleCount() > kMaxTriangles)
    return Status::Error(StatusCode::kInvalidArgument, "the mesh is larger than the codec's limits");
  if (mesh.attributes.size() > 64) return Status::Error(StatusCode::kInvalidArgument, "more than 64 attributes");
  for (size_t k = 0; k < mesh.attributes.size(); ++k) {
    Status s = checkAttribute(mesh.attributes[k], inputVertices);
    if (!s.ok()) return s;
    for (size_t j = 0; j < k; ++j)
      if (mesh.attributes[j].id == mesh.attributes[k].id)
        return Status::Error(StatusCode::kInvalidArgument, "two attributes with id " + std::to_string(mesh.attributes[k].id));
  }
  // Buffers are freed as soon as they are dead: each encode call faults its peak heap back
  // in after glibc trimmed it, and on a virtual machine a fault costs microseconds.
  Grid grid;
  WeldedInput welded;
  AttributeChannels channels;
  std::vector<int32_t> inputChannels;  // C per input vertex
  {
    std::vector<uint8_t> used(inputVertices, 0);
    for (size_t i = 0; i < mesh.indices.size(); ++i) {
      if (mesh.indices[i] >= inputVertices)
        return Status::Error(StatusCode::kInvalidArgument, "triangle " + std::to_string(i / 3) + " uses vertex " +
                                                               std::to_string(mesh.indices[i]) + " but there are only " +
                                                               std::to_string(inputVertices) + " vertices");
      used[mesh.indices[i]] = 1;
    }
    std::vector<uint32_t> q;
    Status s = quantizePositions(mesh.positions, used, options.position_bits, &grid, &q);
    if (!s.ok()) return s;
    std::vector<AttributeLayout> layouts(mesh.attributes.size());
    std::vector<std::vector<int32_t>> perAttribute(mesh.attributes.size());
    for (size_t a = 0; a < mesh.attributes.size(); ++a) {
      s = quantizeAttribute(mesh.attributes[a], used, &layouts[a], &perAttribute[a]);
      if (!s.ok()) return s;
    }
    channels.build(layouts);
    const int C = channels.channels;
    inputChannels.resize(inputVertices * C);
    for (size_t a = 0; a < layouts.size(); ++a)
      for (size_t v = 0; v < inputVertices; ++v)
        for (int c = 0; c < layouts[a].channels; ++c)
          inputChannels[v * C + channels.first[a] + c] = perAttribute[a][v * layouts[a].channels + c];
    welded = weldInput(mesh, q, used, inputChannels, C, options.weld);
  }
  const int C = channels.channels;
  const uint32_t vertexCount = welded.vertexCount;
  for (const std::vector<uint32_t>& r : welded.reps)
    if (r.size() > kMaxWedgesPerVertex)
      return Status::Error(StatusCode::kInvalidArgument, "a vertex has " + std::to_string(r.size()) +
                                                             " distinct attribute values; the stream allows " +
                                                             std::to_string(kMaxWedgesPerVertex));
  const std::vector<uint32_t>& q = welded.q;

  ManifoldCut cut;
  {
    const std::vector<uint32_t> triangles = spatiallySorted(welded.triangles, q, options.position_bits);
    cut = cutToManifold(triangles.data(), triangles.size() / 3, vertexCount);
  }
  if (cut.vertexCount > kMaxVertices)  // copies made by the cut count against the limit too
    return Status::Error(StatusCode::kInvalidArgument, "the mesh is larger than the codec's limits once made manifold");
  std::vector<int32_t> globalPositions(size_t{cut.vertexCount} * 3);
  for (uint32_t v = 0; v < cut.vertexCount; ++v)
    for (int ax = 0; ax < 3; ++ax) globalPositions[3 * v + ax] = static_cast<int32_t>(q[3 * cut.original[v] + ax]);
  SideData side;
  for (uint32_t o : cut.extraVertices)
    for (int ax = 0; ax < 3; ++ax) side.extraPositions.push_back(static_cast<int32_t>(q[3 * o + ax]));

  // Pyramid, fine to coarse.
  std::vector<PyramidLevel> levels;
  const size_t inputTriangles = cut.triangles.size();
  std::vector<uint32_t> current = std::move(cut.triangles);
  std::vector<int32_t> scratch(cut.vertexCount, -1);
  const int maxLevels = std::clamp(options.max_levels, 0, static_cast<int>(kMaxLevels) - 1);
  const int threads = resolveThreads(options.threads);
  // Below an exact 1:4 level the next one is likely exact too (a subdivision hierarchy): its
  // first way is all that is needed, and ways started beside it would be waited for in vain.
  bool lastExact = false;
  while (static_cast<int>(levels.size()) < maxLevels && !current.empty()) {
    // The level's mesh in its own compact ids (first appearance), as writeLevels numbers it.
    std::vector<uint32_t> local = std::move(current);
    std::vector<uint32_t> ids = compact(&local, &scratch);
    Topology topo;
    if (levels.empty() && cut.hasTopology) {  // the cut built it already (compact() is the identity here)
      topo = std::move(cut.topology);
      topo.triangles = &local;
    } else if (!topo.build(local, static_cast<uint32_t>(ids.size()))) {
      current = toManifoldIds(std::move(local), ids);
      break;
    }
    // The level's positions; the finest level's ids are the manifold ids themselves.
    bool sameIds = ids.size() == cut.vertexCount;
    for (size_t k = 0; k < ids.size() && sameIds; ++k) sameIds = ids[k] == k;
    std::vector<int32_t> localPositions;
    if (!sameIds) {
      localPositions.resize(3 * ids.size());
      for (size_t k = 0; k < ids.size(); ++k)
        for (int ax = 0; ax < 3; ++ax) localPositions[3 * k + ax] = globalPositions[3 * ids[k] + ax];
    }
    SimplifiedLevel simplified;
    simplifyLevel(local, topo, static_cast<uint32_t>(ids.size()),
                  sameIds ? globalPositions.data() : localPositions.data(), options.effort, lastExact ? 1 : threads,
                  &simplified);
    lastExact = simplified.centres.empty() && local.size() == 4 * simplified.coarse.size();
    const size_t removed = simplified.children.size() + simplified.centres.size();
    if (!worthALevel(removed, ids.size())) {
      current = toManifoldIds(std::move(local), ids);
      break;
    }
    PyramidLevel level;
    level.children.reserve(3 * simplified.children.size());
    level.centres.reserve(4 * simplified.centres.size());
    for (size_t k = 0; k < simplified.children.size(); ++k)
      level.children.insert(level.children.end(), {simplified.children[k], simplified.parentA[k], simplified.parentB[k]});
    for (size_t k = 0; k < simplified.centres.size(); ++k) {
      const uint32_t* f = &simplified.centreFaces[3 * k];
      level.centres.insert(level.centres.end(), {simplified.centres[k], f[0], f[1], f[2]});
    }
    current.clear();
    current.reserve(simplified.coarse.size());
    for (uint32_t v : simplified.coarse) current.push_back(ids[v]);
    level.fine = std::move(local);
    level.ids = std::move(ids);
    level.topology = std::move(topo);
    levels.push_back(std::move(level));
    if (options.progress) options.progress(0.5 * (1.0 - static_cast<double>(current.size()) / inputTriangles));
  }

  // Coarse to fine; a level whose refinement does not reproduce its mesh ends the pyramid.
  WrittenLevels written;
  for (;;) {
    written = WrittenLevels();
    writeLevels(levels, current, globalPositions, cut.vertexCount, options, channels, &scratch, &written);
    if (written.failedLevel < 0) break;
    current = toManifoldIds(std::move(levels[written.failedLevel].fine), levels[written.failedLevel].ids);
    levels.resize(written.failedLevel);
  }

  // Side data, in the numbering of the full decoded level (the extra positions are in).
  const uint32_t decoded = static_cast<uint32_t>(written.decToGlobal.size());
  std::vector<int64_t> firstCopy(vertexCount, -1);  // welded vertex -> its first decoded vertex
  std::vector<uint32_t> outputId(vertexCount, 0);
  std::vector<uint32_t> owner(decoded);  // decoded vertex -> the vertex owning its wedges
  uint32_t nextOutput = 0;
  for (uint32_t d = 0; d < decoded; ++d) {
    const uint32_t o = cut.original[written.decToGlobal[d]];
    if (firstCopy[o] < 0) {
      firstCopy[o] = d;
      outputId[o] = nextOutput++;
      owner[d] = d;
    } else {
      side.mergeCopy.push_back(d);
      side.mergeTarget.push_back(static_cast<uint32_t>(firstCopy[o]));
      owner[d] = static_cast<uint32_t>(firstCopy[o]);
    }
  }
  for (uint32_t o : cut.extraVertices) outputId[o] = nextOutput++;
  for (uint32_t o : cut.sideTriangles) side.sideTriangles.push_back(outputId[o]);
  // In order of their first corner's id, so that the side data's differences between
  // consecutive first ids are small (CAD exports have thousands of slivers that weld to
  // degenerate triangles). The order of the side triangles is the encoder's to choose.
  if (side.sideTriangles.size() > 3) {  // (memcpy of an empty vector's null data is undefined)
    std::vector<std::array<uint32_t, 3>> sorted(side.sideTriangles.size() / 3);
    std::memcpy(sorted.data(), side.sideTriangles.data(), side.sideTriangles.size() * sizeof(uint32_t));
    std::stable_sort(sorted.begin(), sorted.end(),
                     [](const std::array<uint32_t, 3>& x, const std::array<uint32_t, 3>& y) { return x[0] < y[0]; });
    std::memcpy(side.sideTriangles.data(), sorted.data(), side.sideTriangles.size() * sizeof(uint32_t));
  }
  auto weldedOf = [&](uint32_t v) { return v < decoded ? cut.original[written.decToGlobal[v]] : cut.extraVertices[v - decoded]; };

  std::vector<int32_t> basePositions;
  for (uint32_t k = 0; k < written.entries[0].vertices; ++k)
    basePositions.insert(basePositions.end(), &globalPositions[3 * written.decToGlobal[k]],
                         &globalPositions[3 * written.decToGlobal[k]] + 3);
  std::vector<uint8_t> chunk0;
  appendSubStream(kBaseConnectivity, encodeBaseConnectivity(written.baseTriangles), &chunk0);
  appendSubStream(kBaseGeometry, encodeBaseGeometry(basePositions, written.baseTriangles, options.position_bits), &chunk0);
  // The merges apply at every level (chunk 0); the extra vertices and side triangles only to
  // the full mesh (the last chunk, only when there are any): a coarse level does not wait for
  // them (spec 5).
  SideData merges, full;
  merges.mergeCopy = side.mergeCopy, merges.mergeTarget = side.mergeTarget;
  full.extraPositions = side.extraPositions, full.sideTriangles = side.sideTriangles;
  appendSubStream(kSideData, encodeSideData(merges, options.position_bits), &chunk0);
  written.chunks.insert(written.chunks.begin(), std::move(chunk0));
  if (!full.extraPositions.empty() || !full.sideTriangles.empty())
    appendSubStream(kSideTriangles, encodeSideData(full, options.position_bits), &written.chunks.back());

  // Attributes, chunk by chunk: the wedges of each level's new vertices (spec 8).
  {
    WedgeModels models;
    models.init(channels);
    WedgeTable table;
    table.channels = C;
    std::vector<int32_t> values;
    auto codeVertex = [&](RangeEncoder& rc, uint32_t v, const Parents& p, const VertexGeometry& g) {
      if (v < decoded && owner[v] != v) return addCopy(&table, v, owner[v]);
      const std::vector<uint32_t>& reps = welded.reps[weldedOf(v)];
      values.clear();
      for (uint32_t r : reps) values.insert(values.end(), inputChannels.data() + size_t{r} * C, inputChannels.data() + size_t{r} * C + C);
      encodeVertexWedges(rc, models, channels, &table, v, p, g, values.data(), static_cast<uint32_t>(reps.size()));
    };
    // The base vertices' parents and normals, as the decoder makes them from chunk 0 (8.3).
    std::vector<Parents> baseParents;
    std::vector<VertexGeometry> baseNormals;
    const uint32_t baseVertices = written.entries[0].vertices;
    if (C > 0) baseVertexParents(baseCorners(written.baseTriangles, baseVertices), owner, &baseParents);
    if (wantsNormals(channels)) {
      NewVertexFaces faces;
      faces.build(written.baseTriangles, 0, baseVertices);
      newVertexNormals(written.baseTriangles, written.positions.data(), faces, &baseNormals);
    }
    const size_t levelCount = written.chunks.size();
    uint32_t next = 0;
    for (size_t k = 0; k < levelCount; ++k) {
      std::vector<uint8_t> bytes;
      RangeEncoder rc(&bytes);
      for (size_t i = 0; next < written.entries[k].vertices; ++next, ++i) {
        Parents p;
        VertexGeometry g;
        if (k > 0 && C > 0) {
          p = written.parents[k - 1][i];
          for (int j = 0; j < p.count; ++j) p.id[j] = owner[p.id[j]];
          p.opposite = owner[p.opposite];
          for (int j = 0; j < p.fineCount; ++j)
            for (uint32_t& x : p.fine[j]) x = owner[x];
          if (!written.normals[k - 1].empty()) g = written.normals[k - 1][i];
        } else {
          if (!baseParents.empty()) p = baseParents[i];
          if (!baseNormals.empty()) g = baseNormals[i];
        }
        g.positions = written.positions.data();
        g.vertex = next;
        codeVertex(rc, next, p, g);
      }
      if (k + 1 == levelCount) {
        for (size_t e = 0; e < cut.extraVertices.size(); ++e)
          codeVertex(rc, decoded + static_cast<uint32_t>(e), Parents(), VertexGeometry());
        const std::vector<uint32_t> corners = finalCorners(written.finalTriangles, owner,
                                                           static_cast<uint32_t>(cut.extraVertices.size()), side.sideTriangles);
        std::vector<uint32_t> weldedCorners, local, wedges;
        for (uint32_t v : corners) weldedCorners.push_back(weldedOf(v));
        if (!matchCornerWedges(welded, weldedCorners, &local))
          return Status::Error(StatusCode::kInvalidArgument, "internal error: the decoded triangles are not the input's");
        wedges.resize(corners.size());
        for (size_t i = 0; i < corners.size(); ++i) wedges[i] = table.first[corners[i]] + local[i];
        encodeCornerWedges(rc, models, channels, table, corners, wedges);
      }
      rc.finish();
      if (C > 0) appendSubStream(kAttributes, bytes, &written.chunks[k]);
      written.entries[k].outputVertices = table.wedges();
    }
  }

  StreamHeader header;
  header.grid = grid;
  header.fullVertices = written.entries.back().outputVertices;
  header.fullTriangles = static_cast<uint32_t>(mesh.triangleCount());
  header.levels = written.entries;
  header.attributes = channels.layouts;
  for (const auto& c : written.chunks) header.streamId = crc32c(header.streamId, c.data(), c.size());
  for (size_t k = 0; k < written.chunks.size(); ++k) {
    std::vector<uint8_t>& c = written.chunks[k];
    const uint32_t check = chunkCheck(header.streamId, static_cast<uint32_t>(k), c.data(), c.size());
    ByteWriter(&c).u32(check);
    header.levels[k].chunkBytes = c.size();
  }

  out->clear();
  writeHeader(header, out);
  for (const auto& c : written.chunks) out->insert(out->end(), c.begin(), c.end());
  if (options.progress) options.progress(1.0);
  if (info) return readInfo(out->data(), out->size(), info);
  return Status::Ok();
}

}  // namespace wavemesh

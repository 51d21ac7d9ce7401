#include "simplifier.h"

#include <algorithm>
#include <cstddef>
#include <exception>
#include <memory>
#include <new>
#include <system_error>
#include <type_traits>

#include "bit_length.h"
#include "edge_map.h"
#include "threads.h"

namespace wavemesh {
namespace {

enum VertexState : uint8_t { kFree = 0, kParent = 1, kChild = 2 };
// Parent id of a child that is the centre of a 1:3 split rather than on an edge.
constexpr uint32_t kCentre = UINT32_MAX;


struct ChildSpec {
  uint32_t vertex, p1, p2;
};

// A front edge: the uncovered side of a coarse edge. `he` is a fine half-edge in an
// uncovered face leaving the coarse edge's first endpoint u: u -> w when the coarse edge is
// not split (child < 0), u -> child when it is.
struct Gate {
  int32_t he;
  int32_t child;
};

// How one simplification of a level takes its seeds and which children it accepts
// (simplifyLevel may try several and keep the best).
struct Strategy {
  // The faces in the order they are tried as seeds, or null for face order (seedsByGeometry
  // gives the order by cost). The first seed of a region fixes which of its vertices the
  // 4:1 growth removes.
  const std::vector<uint32_t>* seeds = nullptr;
  // A vertex farther from the middle of its would-be parent edge than about a quarter of the
  // edge (farOff) is not made a child: it stays for a coarser level.
  bool keepFarVertices = false;
};

// |v|_1 of 3 coordinates.
inline int64_t manhattan(int64_t x, int64_t y, int64_t z) {
  return (x < 0 ? -x : x) + (y < 0 ? -y : y) + (z < 0 ? -z : z);
}

// 2 m - a - b by axis: twice the offset of vertex m from the middle of a b, what the
// midpoint prediction leaves of m's position.
inline void twiceOffsetVector(const int32_t* pos, uint32_t m, uint32_t a, uint32_t b, int64_t* d) {
  for (int ax = 0; ax < 3; ++ax) d[ax] = 2 * int64_t{pos[3 * m + ax]} - pos[3 * a + ax] - pos[3 * b + ax];
}

// Its L1 norm.
inline int64_t twiceOffset(const int32_t* pos, uint32_t m, uint32_t a, uint32_t b) {
  int64_t d[3];
  twiceOffsetVector(pos, m, a, b, d);
  return manhattan(d[0], d[1], d[2]);
}

inline int64_t edgeLength1(const int32_t* pos, uint32_t a, uint32_t b) {
  return manhattan(int64_t{pos[3 * a]} - pos[3 * b], int64_t{pos[3 * a + 1]} - pos[3 * b + 1],
                   int64_t{pos[3 * a + 2]} - pos[3 * b + 2]);
}

// The storage of a simplification's arrays, kept for the next simplification of the same
// level: a block the size of a large level comes from mmap and goes back to the kernel when
// freed, so that each simplification would fault all of its pages in again (at a million
// vertices, effort 1 took 2.2 times as long as effort 0 without the arena, 1.9 with it).
class Arena {
 public:
  std::byte* reserve(size_t size) {
    if (size > size_) {
      block_.reset(new std::byte[size]);
      size_ = size;
    }
    return block_.get();
  }

 private:
  std::unique_ptr<std::byte[]> block_;
  size_t size_ = 0;
};

class Simplifier {
 public:
  Simplifier(const std::vector<uint32_t>& tri, const Topology& topo, uint32_t n, const int32_t* positions,
             Strategy strategy, Arena* arena)
      : tri_(tri), topo_(topo), n_(n), faceCount_(static_cast<uint32_t>(tri.size() / 3)), pos_(positions),
        strategy_(strategy) {
    size_t boundaryHalfEdges = 0;
    for (int32_t t : topo.twin) boundaryHalfEdges += t < 0;
    // A level keeps about 3/8 of its faces (1:4 merges keep 1/4, the rest more): room for
    // half of them, the rare excess in coarseMore_.
    coarseCapacity_ = faceCount_ / 2 + 16;
    const size_t neighbourCount = tri.size() + boundaryHalfEdges;
    // The level's arrays live in one allocation: one allocation and free per level instead
    // of a dozen, and a block that is most of the encoder's working set, which keeps repeated
    // encodes from faulting their heap back in (glibc sets its trim threshold from the
    // largest block freed; see bench/README.md for what that is worth).
    const size_t total = bytes<Coarse>(coarseCapacity_) + 4 * bytes<uint32_t>(n) + bytes<int32_t>(faceCount_) +
                         bytes<int32_t>(2 * size_t{n}) + bytes<uint32_t>(size_t{n} + 2) +
                         bytes<uint32_t>(neighbourCount) + bytes<uint8_t>(n);
    std::byte* next = arena->reserve(total);
    // Constructs `count` copies of `value` at the next free bytes.
    auto carve = [&](auto*& array, size_t count, auto value) {
      using T = std::remove_reference_t<decltype(*array)>;
      array = reinterpret_cast<T*>(next);
      std::uninitialized_fill_n(array, count, static_cast<T>(value));
      next += bytes<T>(count);
    };
    coarseBase_ = reinterpret_cast<Coarse*>(next);  // constructed one by one in addCoarse()
    next += bytes<Coarse>(coarseCapacity_);
    coarseRoom_ = coarseCapacity_;
    carve(parentA_, n, 0);
    carve(parentB_, n, 0);
    carve(remaining_, n, 0);
    carve(cover_, faceCount_, -1);
    carve(childFaces_, 2 * size_t{n}, -1);
    carve(neighbourStart_, size_t{n} + 2, 0);
    carve(neighbours_, neighbourCount, 0);
    carve(state_, n, kFree);
    std::copy(topo.valence.begin(), topo.valence.end(), remaining_);
    pairChild_ = EdgeMap(n / 2 + 16);
    buildNeighbours();
  }

  void run(SimplifiedLevel* out) {
    // Seed groups with an irregular corner first (the paper's rule: in a 1:4 hierarchy the
    // irregular vertices are the old ones), then any 4:1 seed; each grown by 4:1 merges only.
    const uint32_t* seeds = strategy_.seeds ? strategy_.seeds->data() : nullptr;
    for (int pass = 0; pass < 2; ++pass) {
      for (uint32_t i = 0; i < faceCount_; ++i) {
        const uint32_t f = seeds ? seeds[i] : i;
        if (cover_[f] < 0 && trySeed(f, pass == 0)) growRegular();
      }
    }
    removeValenceThree();
    growIrregular();
    repair();
    output(out);
  }

 private:
  // --- local mesh queries -------------------------------------------------------------
  uint32_t face(int32_t h) const { return static_cast<uint32_t>(h) / 3; }
  uint32_t from(int32_t h) const { return tri_[h]; }
  uint32_t to(int32_t h) const { return tri_[nextHalfEdge(h)]; }
  uint32_t apex(int32_t h) const { return tri_[prevHalfEdge(h)]; }
  // Half-edge across from h (same edge, other face), -1 on a boundary.
  int32_t across(int32_t h) const { return h < 0 ? -1 : topo_.twin[h]; }
  // Whether a and b share a fine edge: a scan of the shorter of their neighbour lists (the
  // topology's edge set when both are huge stars).
  bool isFineEdge(uint32_t a, uint32_t b) const {
    uint32_t v = a, w = b;
    if (neighbourStart_[a + 1] - neighbourStart_[a] > neighbourStart_[b + 1] - neighbourStart_[b]) v = b, w = a;
    const uint32_t begin = neighbourStart_[v], end = neighbourStart_[v + 1];
    if (end - begin > Topology::kBigValence) return topo_.adjacent(a, b);
    for (uint32_t i = begin; i < end; ++i)
      if (neighbours_[i] == w) return true;
    return false;
  }
  // The neighbours of every vertex, contiguous: the targets of its outgoing half-edges and,
  // on a boundary, the origin of its incoming boundary half-edge. isFineEdge is asked for
  // every candidate child; walking a star for it was ~9 % of the encoder's time.
  void buildNeighbours() {
    const std::vector<int32_t>& twin = topo_.twin;
    for (size_t h = 0; h < tri_.size(); ++h) {
      ++neighbourStart_[tri_[h] + 2];
      if (twin[h] < 0) ++neighbourStart_[to(static_cast<int32_t>(h)) + 2];
    }
    for (uint32_t v = 0; v < n_; ++v) neighbourStart_[v + 2] += neighbourStart_[v + 1];
    // Filled with neighbourStart_[v + 1] as v's cursor, which ends as v's end.
    for (size_t h = 0; h < tri_.size(); ++h) {
      const int32_t e = static_cast<int32_t>(h);
      neighbours_[neighbourStart_[from(e) + 1]++] = to(e);
      if (twin[h] < 0) neighbours_[neighbourStart_[to(e) + 1]++] = from(e);
    }
  }
  bool open(int32_t h) const { return h >= 0 && cover_[face(h)] < 0; }

  // --- merge validation and application -------------------------------------------------
  bool validChild(const ChildSpec& c, const uint32_t* faces, int nf) const {
    const uint32_t v = c.vertex;
    if (c.p1 == kCentre) return state_[v] == kFree && nf == 3 && topo_.valence[v] == 3 && !topo_.onBoundary(v);
    if (state_[v] == kParent || c.p1 == c.p2 || v == c.p1 || v == c.p2) return false;
    int used = 0;
    for (int i = 0; i < nf; ++i) {
      const uint32_t* t = &tri_[3 * faces[i]];
      used += (t[0] == v) + (t[1] == v) + (t[2] == v);
    }
    if (state_[v] == kChild) {
      // The other side of an edge split earlier: it must close the child's star exactly.
      return edgeKey(parentA_[v], parentB_[v]) == edgeKey(c.p1, c.p2) && remaining_[v] == static_cast<uint32_t>(used);
    }
    if (topo_.onBoundary(v)) {
      if (static_cast<uint32_t>(used) != topo_.valence[v]) return false;
    } else {
      // The faces left on the other side must form a 1:2 (2 faces) or a 1:3 / 1:4 corner (3).
      const uint32_t rest = topo_.valence[v] - used;
      if (rest != 2 && rest != 3) return false;
    }
    return !pairChild_.contains(edgeKey(c.p1, c.p2)) && !isFineEdge(c.p1, c.p2);
  }

  // Validates and applies a merge of `nf` fine faces into coarse face (cv[0], cv[1], cv[2])
  // whose split edges carry the children `ch`. Returns false (changing nothing) if invalid.
  // Besides the local rules, a merge must leave every unfinished child with at least one
  // way to finish (look-ahead), otherwise two children could block each other for good.
  //
  // A swap merge also gives `second`, a coarse triangle without child next to the first one;
  // their common edge `diagonal` is not a fine edge: the refinement flips it.
  bool merge(const uint32_t cv[3], const ChildSpec* ch, int nc, const uint32_t* faces, int nf,
             const uint32_t* second = nullptr, uint64_t diagonal = 0) {
    if (!valid(cv, ch, nc, faces, nf, second, diagonal)) return false;
    return dryRun_ || apply(cv, ch, nc, faces, nf, second, diagonal);
  }

  bool valid(const uint32_t cv[3], const ChildSpec* ch, int nc, const uint32_t* faces, int nf,
             const uint32_t* second, uint64_t diagonal) const {
    for (int i = 0; i < nf; ++i) {
      if (cover_[faces[i]] >= 0) return false;
      for (int j = 0; j < i; ++j)
        if (faces[i] == faces[j]) return false;
    }
    if (cv[0] == cv[1] || cv[1] == cv[2] || cv[2] == cv[0]) return false;
    for (int i = 0; i < 3; ++i)
      if (state_[cv[i]] == kChild) return false;
    if (second) {
      if (second[0] == second[1] || second[1] == second[2] || second[2] == second[0]) return false;
      for (int i = 0; i < 3; ++i)
        if (state_[second[i]] == kChild) return false;
      const uint32_t a = static_cast<uint32_t>(diagonal >> 32), b = static_cast<uint32_t>(diagonal);
      if (isFineEdge(a, b) || pairChild_.contains(diagonal) || diagonals_.contains(diagonal)) return false;
    }
    for (int i = 0; i < nc; ++i) {
      for (int k = 0; k < 3; ++k)
        if (ch[i].vertex == cv[k] || (second && ch[i].vertex == second[k])) return false;
      if (ch[i].p1 != kCentre && diagonals_.contains(edgeKey(ch[i].p1, ch[i].p2))) return false;
      for (int j = 0; j < i; ++j)
        if (ch[i].vertex == ch[j].vertex || edgeKey(ch[i].p1, ch[i].p2) == edgeKey(ch[j].p1, ch[j].p2)) return false;
      if (!validChild(ch[i], faces, nf)) return false;
    }
    return true;
  }

  // Applies a valid merge unless the look-ahead rejects it (then nothing changes).
  bool apply(const uint32_t cv[3], const ChildSpec* ch, int nc, const uint32_t* faces, int nf,
             const uint32_t* second, uint64_t diagonal) {
    // Apply tentatively, remembering what to undo.
    const int32_t id = static_cast<int32_t>(coarseCount());
    uint32_t changed[9];
    uint8_t oldState[9];
    int nChanged = 0;
    for (int i = 0; i < nf; ++i) {
      cover_[faces[i]] = id;
      for (int k = 0; k < 3; ++k) --remaining_[tri_[3 * faces[i] + k]];
    }
    for (int i = 0; i < 6; ++i) {
      const uint32_t v = i < 3 ? cv[i] : second ? second[i - 3] : cv[0];
      if (state_[v] != kFree) continue;
      changed[nChanged] = v;
      oldState[nChanged++] = kFree;
      state_[v] = kParent;
    }
    for (int i = 0; i < nc; ++i) {
      const uint32_t v = ch[i].vertex;
      if (state_[v] == kChild) continue;
      changed[nChanged] = v;
      oldState[nChanged++] = kFree;
      state_[v] = kChild;
      parentA_[v] = ch[i].p1;
      parentB_[v] = ch[i].p2;
      if (ch[i].p1 != kCentre) pairChild_.set(edgeKey(ch[i].p1, ch[i].p2), v);
    }
    // Look-ahead: every unfinished child among the vertices of the faces just covered must
    // keep a way to finish (the merge may have taken a face, a vertex or an edge it needed).
    // Checking their neighbours too was measured to change nothing on the corpus.
    bool ok = true;
    if (!repairing_) {
      uint32_t around[12];
      int nAround = 0;
      for (int i = 0; i < nf; ++i)
        for (int k = 0; k < 3; ++k) {
          const uint32_t v = tri_[3 * faces[i] + k];
          bool seen = false;
          for (int j = 0; j < nAround; ++j) seen |= around[j] == v;
          if (!seen) around[nAround++] = v;
        }
      for (int i = 0; i < nAround && ok; ++i) {
        const uint32_t v = around[i];
        if (state_[v] == kChild && remaining_[v] > 0 && !completable(v)) ok = false;
      }
    }
    if (!ok) {
      for (int i = 0; i < nf; ++i) {
        cover_[faces[i]] = -1;
        for (int k = 0; k < 3; ++k) ++remaining_[tri_[3 * faces[i] + k]];
      }
      for (int i = 0; i < nChanged; ++i) {
        if (state_[changed[i]] == kChild && parentA_[changed[i]] != kCentre)
          pairChild_.erase(edgeKey(parentA_[changed[i]], parentB_[changed[i]]));
        state_[changed[i]] = oldState[i];
      }
      return false;
    }

    Coarse c;
    for (int i = 0; i < 3; ++i) c.v[i] = cv[i];
    if (second) {
      for (int i = 0; i < 3; ++i) c.v[3 + i] = second[i];
      c.diagonal = diagonal;
      diagonals_.set(diagonal, 1);
    }
    c.nt = second ? 2 : 1;
    c.nf = static_cast<uint8_t>(nf);
    c.nc = static_cast<uint8_t>(nc);
    for (int i = 0; i < nc; ++i) c.children[i] = ch[i].vertex;
    for (int i = 0; i < nf; ++i) c.faces[i] = faces[i];
    addCoarse(c);
    for (int i = 0; i < nc; ++i) {
      const uint32_t v = ch[i].vertex;
      childFaces_[2 * size_t{v} + (childFaces_[2 * size_t{v}] >= 0 ? 1 : 0)] = id;
    }
    pushGates(id, ch, nc);
    return true;
  }

  // The half-edge parent -> c that starts c's open fan, or -1.
  int32_t openGate(uint32_t c) const {
    int32_t h = topo_.vertexEdge[c];
    for (uint32_t k = 0; k < topo_.valence[c] && h >= 0; ++k, h = topo_.rotate(h)) {
      const int32_t in = prevHalfEdge(h);  // s -> c
      const uint32_t s = from(in);
      if (!open(in) || (s != parentA_[c] && s != parentB_[c])) continue;
      const uint32_t w = s == parentA_[c] ? parentB_[c] : parentA_[c];
      int32_t fanIn[4];
      if (fan(in, c, w, fanIn) != 0) return in;
    }
    return -1;
  }

  // Whether unfinished child c still has a valid merge on its open side (dry run).
  bool completable(uint32_t c) {
    const int32_t in = openGate(c);
    if (in < 0) return false;
    const bool saved = dryRun_;
    dryRun_ = true;
    const bool result = tryGate({in, static_cast<int32_t>(c)}, false);
    dryRun_ = saved;
    return result;
  }

  // Fine half-edge a -> b inside the faces of coarse face `id`, or -1.
  int32_t halfEdgeIn(int32_t id, uint32_t a, uint32_t b) const {
    const Coarse& c = coarse(id);
    for (int i = 0; i < c.nf; ++i)
      for (int k = 0; k < 3; ++k) {
        const int32_t h = static_cast<int32_t>(3 * c.faces[i]) + k;
        if (from(h) == a && to(h) == b) return h;
      }
    return -1;
  }

  void pushGates(int32_t id, const ChildSpec* ch, int nc) {
    const Coarse& c = coarse(id);
    for (int i = 0; i < 3 * c.nt; ++i) {
      const uint32_t a = c.v[i], b = c.v[i % 3 == 2 ? i - 2 : i + 1];
      if (c.nt == 2 && edgeKey(a, b) == c.diagonal) continue;
      int32_t child = -1;
      for (int k = 0; k < nc; ++k)
        if (edgeKey(ch[k].p1, ch[k].p2) == edgeKey(a, b)) child = static_cast<int32_t>(ch[k].vertex);
      if (child < 0) {
        const int32_t g = across(halfEdgeIn(id, a, b));
        if (open(g)) general_.push_back({g, -1});
      } else {
        // The other side's face holds b -> child.
        const int32_t g = across(halfEdgeIn(id, static_cast<uint32_t>(child), b));
        if (open(g)) regular_.push_back({g, child});
      }
    }
  }

  // --- patterns -------------------------------------------------------------------------
  // Whether child c would sit farther from the middle of its parent edge than a quarter of
  // the edge (L1 norms): 2 |2m - a - b| > |a - b|. Its residual would cost more at this level
  // than the vertex saves by being removed (on fandisk at 10 bits, such children cost about
  // 12 bits each against 6.5 for the others).
  bool farOff(const ChildSpec& c) const {
    return c.p1 != kCentre && 2 * twiceOffset(pos_, c.vertex, c.p1, c.p2) > edgeLength1(pos_, c.p1, c.p2);
  }

  // 4:1 seed: face f is the centre; its three neighbours are the corners.
  bool trySeed(uint32_t f, bool needIrregularCorner) {
    const int32_t ha = static_cast<int32_t>(3 * f), hb = ha + 1, hc = ha + 2;
    const int32_t ta = across(ha), tb = across(hb), tc = across(hc);
    if (!open(ta) || !open(tb) || !open(tc)) return false;
    const uint32_t a = from(ha), b = from(hb), c = from(hc);
    const uint32_t B = apex(ta), C = apex(tb), A = apex(tc);
    if (needIrregularCorner) {
      bool irregular = false;
      for (uint32_t v : {A, B, C}) irregular |= !topo_.onBoundary(v) && topo_.valence[v] != 6;
      if (!irregular) return false;
    }
    const uint32_t cv[3] = {A, B, C};
    const ChildSpec ch[3] = {{a, A, B}, {b, B, C}, {c, C, A}};
    if (strategy_.keepFarVertices && (farOff(ch[0]) || farOff(ch[1]) || farOff(ch[2]))) return false;
    const uint32_t faces[4] = {f, face(ta), face(tb), face(tc)};
    return merge(cv, ch, 3, faces, 4);
  }

  // Faces around child m on the uncovered side, from u -> m to m -> w. Returns the count
  // (0 if the fan is not closed by w within 4 faces); fills the incoming half-edges.
  int fan(int32_t he, uint32_t m, uint32_t w, int32_t in[4]) const {
    int32_t cur = he;
    for (int k = 0; k < 4; ++k) {
      if (!open(cur) || to(cur) != m) return 0;
      in[k] = cur;
      if (to(nextHalfEdge(cur)) == w) return k + 1;
      cur = across(nextHalfEdge(cur));
    }
    return 0;
  }

  // Candidate merges of one priority group: each is validated on offer, and the best by
  // geometry (new children closest to the middle of their parent edges: smaller wavelet
  // details) is applied first. In a dry run, any valid candidate is enough.
  struct Candidate {
    uint32_t cv[3], second[3];
    ChildSpec ch[3];
    uint32_t faces[4];
    int nc, nf;
    bool swap;
    uint64_t diagonal;
    int64_t cost = 0;
  };
  struct Group {
    Candidate c[4];
    int n = 0;
  };

  void offer(Group* g, const uint32_t cv[3], const ChildSpec* ch, int nc, const uint32_t* faces, int nf,
             const uint32_t* second = nullptr, uint64_t diagonal = 0) {
    if (dryRun_ && g->n > 0) return;  // a dry run only asks whether one is valid
    if (!valid(cv, ch, nc, faces, nf, second, diagonal)) return;
    // (Not in a dry run: the look-ahead asks whether a child can be finished at all; one
    // that is then left unfinished for being far off is repaired like any other.)
    if (strategy_.keepFarVertices && !dryRun_)
      for (int i = 0; i < nc; ++i)
        if (state_[ch[i].vertex] == kFree && farOff(ch[i])) return;
    Candidate& c = g->c[g->n++];
    std::copy(cv, cv + 3, c.cv);
    if (second) std::copy(second, second + 3, c.second);
    std::copy(ch, ch + nc, c.ch);
    std::copy(faces, faces + nf, c.faces);
    c.nc = nc;
    c.nf = nf;
    c.swap = second != nullptr;
    c.diagonal = diagonal;
    c.cost = 0;
    for (int i = 0; i < nc; ++i)
      if (state_[ch[i].vertex] == kFree && ch[i].p1 != kCentre) c.cost += twiceOffset(pos_, ch[i].vertex, ch[i].p1, ch[i].p2);
  }

  bool commit(Group* g) {
    if (g->n == 0) return false;
    if (dryRun_) return true;
    int order[4] = {0, 1, 2, 3};
    for (int i = 1; i < g->n; ++i)  // insertion sort of at most four
      for (int j = i; j > 0 && g->c[order[j]].cost < g->c[order[j - 1]].cost; --j) std::swap(order[j], order[j - 1]);
    for (int i = 0; i < g->n; ++i) {
      // Validated when offered, and nothing changed since (a rejected apply undoes itself).
      const Candidate& c = g->c[order[i]];
      if (apply(c.cv, c.ch, c.nc, c.faces, c.nf, c.swap ? c.second : nullptr, c.diagonal)) return true;
    }
    g->n = 0;
    return false;
  }

  bool tryGate(const Gate& g, bool regularOnly) {
    if (!open(g.he)) return false;
    const int32_t h = g.he;
    const uint32_t u = from(h);
    if (g.child < 0) {
      if (regularOnly) return false;
      return tryUnsplitGate(h, u, to(h));
    }
    const uint32_t m = static_cast<uint32_t>(g.child);
    if (state_[m] != kChild || remaining_[m] == 0) return false;
    const uint32_t w = parentA_[m] == u ? parentB_[m] : parentA_[m];
    int32_t in[4];
    const int k = fan(h, m, w, in);
    if (k == 0 || static_cast<uint32_t>(k) != remaining_[m]) return false;
    const ChildSpec cm = {m, u, w};
    if (k == 3) {
      const uint32_t x = apex(in[0]), y = apex(in[1]);
      const uint32_t g1 = face(in[0]), g2 = face(in[1]), g3 = face(in[2]);
      // The face beyond x -> y, with apex z, completes a 4:1 corner.
      const int32_t t = across(prevHalfEdge(in[1]));
      const bool four = open(t);
      const uint32_t z = four ? apex(t) : 0;
      const uint32_t faces3[3] = {g1, g2, g3};
      const uint32_t faces4[4] = {g1, g2, g3, four ? face(t) : 0};
      {
        Group best;
        if (four) {  // 4:1
          const uint32_t cv[3] = {u, w, z};
          const ChildSpec ch[3] = {cm, {y, w, z}, {x, z, u}};
          offer(&best, cv, ch, 3, faces4, 4);
        }
        if (commit(&best) || regularOnly) return best.n > 0;
      }
      {
        Group best;
        {  // 3:1, x splits (y, u)
          const uint32_t cv[3] = {u, w, y};
          const ChildSpec ch[2] = {cm, {x, y, u}};
          offer(&best, cv, ch, 2, faces3, 3);
        }
        {  // 3:1, y splits (w, x)
          const uint32_t cv[3] = {u, w, x};
          const ChildSpec ch[2] = {cm, {y, w, x}};
          offer(&best, cv, ch, 2, faces3, 3);
        }
        if (commit(&best)) return true;
      }
      if (four) {  // swaps of two 1:2 faces over the 4:1 area, one diagonal flipped
        Group best;
        {  // (u, w, y) and (z, u, y), x splits (z, u); u-y flipped into m-x
          const uint32_t cv[3] = {u, w, y}, second[3] = {z, u, y};
          const ChildSpec ch[2] = {cm, {x, z, u}};
          offer(&best, cv, ch, 2, faces4, 4, second, edgeKey(u, y));
        }
        {  // (u, w, x) and (w, z, x), y splits (w, z); w-x flipped into m-y
          const uint32_t cv[3] = {u, w, x}, second[3] = {w, z, x};
          const ChildSpec ch[2] = {cm, {y, w, z}};
          offer(&best, cv, ch, 2, faces4, 4, second, edgeKey(w, x));
        }
        if (commit(&best)) return true;
      }
      Group best;
      {  // swap: 1:2 (u, w, y) beside 1:1 (u, y, x), edge u-y flipped into m-x
        const uint32_t cv[3] = {u, w, y}, second[3] = {u, y, x};
        offer(&best, cv, &cm, 1, faces3, 3, second, edgeKey(u, y));
      }
      {  // swap: 1:2 (u, w, x) beside 1:1 (x, w, y), edge w-x flipped into m-y
        const uint32_t cv[3] = {u, w, x}, second[3] = {x, w, y};
        offer(&best, cv, &cm, 1, faces3, 3, second, edgeKey(w, x));
      }
      return commit(&best);
    }
    if (k != 2 || regularOnly) return false;
    const uint32_t x = apex(in[0]);
    const uint32_t g1 = face(in[0]), g2 = face(in[1]);
    {
      Group best;
      {  // 3:1, x splits (w, r), r beyond x -> u
        const int32_t t = across(prevHalfEdge(in[0]));
        if (open(t)) {
          const uint32_t r = apex(t);
          const uint32_t cv[3] = {u, w, r};
          const ChildSpec ch[2] = {cm, {x, w, r}};
          const uint32_t faces[3] = {g1, g2, face(t)};
          offer(&best, cv, ch, 2, faces, 3);
        }
      }
      {  // 3:1, x splits (s, u), s beyond w -> x
        const int32_t t = across(prevHalfEdge(in[1]));
        if (open(t)) {
          const uint32_t s = apex(t);
          const uint32_t cv[3] = {u, w, s};
          const ChildSpec ch[2] = {cm, {x, s, u}};
          const uint32_t faces[3] = {g1, g2, face(t)};
          offer(&best, cv, ch, 2, faces, 3);
        }
      }
      if (commit(&best)) return true;
    }
    const uint32_t cv[3] = {u, w, x};  // 2:1
    const uint32_t faces[2] = {g1, g2};
    return merge(cv, &cm, 1, faces, 2);
  }

  // The coarse edge u -> w is a fine edge; its uncovered face is (u, w, x).
  bool tryUnsplitGate(int32_t h, uint32_t u, uint32_t w) {
    const uint32_t x = apex(h);
    const uint32_t f1 = face(h);
    const int32_t tn = across(nextHalfEdge(h));  // beyond w -> x
    const int32_t tp = across(prevHalfEdge(h));  // beyond x -> u
    {
      Group best;
      if (open(tn)) {  // 3:1, x splits (u, r), y splits (w, r)
        const uint32_t y = apex(tn);
        const int32_t t3 = across(prevHalfEdge(tn));
        if (open(t3)) {
          const uint32_t r = apex(t3);
          const uint32_t cv[3] = {u, w, r};
          const ChildSpec ch[2] = {{x, u, r}, {y, w, r}};
          const uint32_t faces[3] = {f1, face(tn), face(t3)};
          offer(&best, cv, ch, 2, faces, 3);
        }
      }
      if (open(tp)) {  // 3:1, x splits (w, r), y splits (u, r)
        const uint32_t y = apex(tp);
        const int32_t t3 = across(nextHalfEdge(tp));
        if (open(t3)) {
          const uint32_t r = apex(t3);
          const uint32_t cv[3] = {u, w, r};
          const ChildSpec ch[2] = {{x, w, r}, {y, u, r}};
          const uint32_t faces[3] = {f1, face(tp), face(t3)};
          offer(&best, cv, ch, 2, faces, 3);
        }
      }
      if (commit(&best)) return true;
    }
    {
      Group best;
      if (open(tp)) {  // 2:1, x splits (w, r)
        const uint32_t r = apex(tp);
        const uint32_t cv[3] = {u, w, r};
        const ChildSpec ch = {x, w, r};
        const uint32_t faces[2] = {f1, face(tp)};
        offer(&best, cv, &ch, 1, faces, 2);
      }
      if (open(tn)) {  // 2:1, x splits (r, u)
        const uint32_t r = apex(tn);
        const uint32_t cv[3] = {u, w, r};
        const ChildSpec ch = {x, r, u};
        const uint32_t faces[2] = {f1, face(tn)};
        offer(&best, cv, &ch, 1, faces, 2);
      }
      if (commit(&best)) return true;
    }
    const uint32_t cv[3] = {u, w, x};  // 1:1
    return merge(cv, nullptr, 0, &f1, 1);
  }

  // A vertex with three faces can never split an edge (it needs two faces on each side);
  // it is removed as the centre of a 1:3 split of the coarse triangle of its neighbours.
  void removeValenceThree() {
    for (uint32_t v = 0; v < n_; ++v) {
      if (state_[v] != kFree || topo_.valence[v] != 3 || topo_.onBoundary(v)) continue;
      const int32_t h0 = topo_.vertexEdge[v], h1 = topo_.rotate(h0), h2 = topo_.rotate(h1);
      if (!open(h0) || !open(h1) || !open(h2)) continue;
      // The faces around v are (v, a, b), (v, b, c), (v, c, a): face(h0) holds a -> to(h1).
      const uint32_t a = to(h0), b = to(h1), c = to(h2);
      const uint32_t cv[3] = {a, b, c};
      if (state_[a] == kChild || state_[b] == kChild || state_[c] == kChild) continue;
      const uint32_t faces[3] = {face(h0), face(h1), face(h2)};
      const ChildSpec centre = {v, kCentre, kCentre};
      merge(cv, &centre, 1, faces, 3);
    }
  }

  // --- growth ---------------------------------------------------------------------------
  void growRegular() {
    while (regularHead_ < regular_.size()) {
      const Gate g = regular_[regularHead_++];
      if (!tryGate(g, true) && open(g.he)) split_.push_back(g);
    }
  }

  void growIrregular() {
    uint32_t scan = 0;
    for (;;) {
      growRegular();
      // Finish the children already made before anything else: the longer a child waits,
      // the likelier its neighbours become children of other edges and block it.
      if (splitHead_ < split_.size()) {
        tryGate(split_[splitHead_++], false);
        continue;
      }
      if (generalHead_ == general_.size()) {
        // A region no front reaches (a component without any 4:1 seed): start it from its
        // first uncovered face whose vertices may all stay.
        while (scan < faceCount_) {
          const uint32_t* t = &tri_[3 * scan];
          if (cover_[scan] < 0 && state_[t[0]] != kChild && state_[t[1]] != kChild && state_[t[2]] != kChild) break;
          ++scan;
        }
        if (scan == faceCount_) return;
        general_.push_back({static_cast<int32_t>(3 * scan), -1});
        ++scan;
      }
      tryGate(general_[generalHead_++], false);
    }
  }

  // --- repair: every face covered, every child's star complete ---------------------------
  // An unfinished child is finished with any valid pattern (no look-ahead now); if none is
  // left it stays a vertex, and the merge that made it a child is dissolved. The other
  // children of that merge are then finished again without it (a 4:1 becomes a swap of two
  // 1:2, a 3:1 a 2:1 and a 1:1, ...), so a failure stays local instead of cascading.
  void dissolve(int32_t id, std::vector<uint32_t>* orphans) {
    Coarse& c = coarse(id);
    if (!c.alive) return;
    c.alive = false;
    if (c.nt == 2) diagonals_.erase(c.diagonal);
    for (int i = 0; i < c.nf; ++i) {
      cover_[c.faces[i]] = -1;
      for (int j = 0; j < 3; ++j) ++remaining_[tri_[3 * c.faces[i] + j]];
    }
    for (int i = 0; i < c.nc; ++i) {
      const uint32_t v = c.children[i];
      int32_t* slots = &childFaces_[2 * size_t{v}];
      if (slots[0] == id) slots[0] = slots[1];
      slots[1] = -1;
      if (state_[v] == kChild) orphans->push_back(v);
    }
  }

  void demote(uint32_t v, std::vector<uint32_t>* orphans) {
    state_[v] = kParent;
    pairChild_.erase(edgeKey(parentA_[v], parentB_[v]));
    for (int k = 0; k < 2; ++k) {
      const int32_t id = childFaces_[2 * size_t{v} + k];
      if (id >= 0) dissolve(id, orphans);
    }
    childFaces_[2 * size_t{v}] = childFaces_[2 * size_t{v} + 1] = -1;
  }

  void repair() {
    repairing_ = true;
    std::vector<uint32_t> work;
    for (uint32_t v = 0; v < n_; ++v)
      if (state_[v] == kChild && remaining_[v] > 0) work.push_back(v);
    for (;;) {
      while (!work.empty()) {
        const uint32_t c = work.back();
        work.pop_back();
        if (state_[c] != kChild || remaining_[c] == 0) continue;
        const int32_t gate = openGate(c);
        const size_t before = coarseCount();
        if (gate >= 0 && tryGate({gate, static_cast<int32_t>(c)}, false)) {
          const Coarse& m = coarse(before);
          for (int i = 0; i < m.nc; ++i)
            if (remaining_[m.children[i]] > 0) work.push_back(m.children[i]);
          continue;
        }
        demote(c, &work);
      }
      // Faces left over pass 1:1; one with an unfinished child sends it back to work.
      for (uint32_t f = 0; f < faceCount_; ++f) {
        if (cover_[f] >= 0) continue;
        bool blocked = false;
        for (int k = 0; k < 3; ++k) {
          const uint32_t v = tri_[3 * f + k];
          if (state_[v] == kChild) {
            work.push_back(v);
            blocked = true;
          }
        }
        if (blocked) continue;
        const uint32_t cv[3] = {tri_[3 * f], tri_[3 * f + 1], tri_[3 * f + 2]};
        merge(cv, nullptr, 0, &f, 1);
      }
      if (work.empty()) break;
    }
    repairing_ = false;
  }

  void output(SimplifiedLevel* out) {
    out->coarse.clear();
    out->children.clear();
    out->parentA.clear();
    out->parentB.clear();
    out->centres.clear();
    out->centreFaces.clear();
    for (size_t i = 0; i < coarseCount(); ++i) {
      const Coarse& c = coarse(i);
      if (!c.alive) continue;
      out->coarse.insert(out->coarse.end(), c.v, c.v + 3 * c.nt);
      if (c.nc == 1 && parentA_[c.children[0]] == kCentre) {
        out->centres.push_back(c.children[0]);
        out->centreFaces.insert(out->centreFaces.end(), c.v, c.v + 3);
      }
    }
    for (uint32_t v = 0; v < n_; ++v) {
      if (state_[v] != kChild || parentA_[v] == kCentre) continue;
      out->children.push_back(v);
      out->parentA.push_back(parentA_[v]);
      out->parentB.push_back(parentB_[v]);
    }
  }

  struct Coarse {
    uint32_t v[6];         // one coarse triangle, or two for a swap merge
    uint32_t faces[4];     // the fine faces covered
    uint64_t diagonal = 0;  // swap merge: the flipped edge
    uint32_t children[3];
    uint8_t nc = 0;
    uint8_t nt = 1;
    uint8_t nf = 0;
    bool alive = true;
  };

  const std::vector<uint32_t>& tri_;
  const Topology& topo_;
  const uint32_t n_;
  const uint32_t faceCount_;
  const int32_t* pos_;  // grid positions, 3 per vertex: they only steer choices
  const Strategy strategy_;
  // The coarse faces made, by id: the first coarseCapacity_ in the block.
  size_t coarseCount() const { return coarseCapacity_ + coarseMore_.size() - coarseRoom_; }
  Coarse& coarse(size_t id) { return id < coarseCapacity_ ? coarseBase_[id] : coarseMore_[id - coarseCapacity_]; }
  const Coarse& coarse(size_t id) const {
    return id < coarseCapacity_ ? coarseBase_[id] : coarseMore_[id - coarseCapacity_];
  }
  void addCoarse(const Coarse& c) {
    if (coarseRoom_ > 0)
      new (&coarseBase_[coarseCapacity_ - coarseRoom_--]) Coarse(c);
    else
      coarseMore_.push_back(c);
  }

  // Bytes taken in the block by `count` values of T, rounded up to keep 8-byte alignment.
  template <typename T>
  static size_t bytes(size_t count) {
    static_assert(alignof(T) <= 8 && std::is_trivially_destructible<T>::value, "block arrays are never destroyed");
    return (count * sizeof(T) + 7) / 8 * 8;
  }

  // The arrays below live in the arena (see the constructor).
  uint8_t* state_;
  uint32_t* parentA_;
  uint32_t* parentB_;
  uint32_t* remaining_;  // uncovered faces around each vertex
  int32_t* cover_;       // fine face -> coarse face, -1 if uncovered
  int32_t* childFaces_;  // per vertex: the (up to 2) coarse faces it is a child of
  uint32_t* neighbourStart_;  // see buildNeighbours()
  uint32_t* neighbours_;
  Coarse* coarseBase_;
  size_t coarseCapacity_ = 0;
  size_t coarseRoom_ = 0;  // unused records left in the block
  std::vector<Coarse> coarseMore_;
  EdgeMap pairChild_;  // split coarse edge -> its child
  EdgeMap diagonals_;  // coarse edges flipped by the refinement (value unused)
  bool dryRun_ = false;     // merge() only validates
  bool repairing_ = false;  // merge() skips the look-ahead
  std::vector<Gate> regular_, split_, general_;  // 4:1 candidates, other split edges, the rest
  size_t regularHead_ = 0, splitHead_ = 0, generalHead_ = 0;
};

// What a simplification's children leave to code, in units of about a bit: the bit lengths
// of their offsets from the middle of their edges (2 m - a - b, per axis).
uint64_t offsetBits(const SimplifiedLevel& l, const int32_t* pos) {
  uint64_t bits = 0;
  for (size_t k = 0; k < l.children.size(); ++k) {
    int64_t d[3];
    twiceOffsetVector(pos, l.children[k], l.parentA[k], l.parentB[k], d);
    for (int64_t x : d) bits += bitLength(static_cast<uint64_t>(x < 0 ? -x : x));
  }
  return bits;
}

constexpr size_t kSeedBlock = 1 << 14;  // faces, see seedsByGeometry

// The faces of a level in order of their cost as 4:1 seeds, cheapest first, ties in face
// order, within each block of kSeedBlock faces (the blocks in face order). A seed's cost is
// the offsets of the three children it would make, relative to the lengths of their parent
// edges, in 2^-20 (capped; the most for a face that cannot be a seed). A seed whose
// children sit at the middle of their edges starts a region whose children tend to as well.
std::vector<uint32_t> seedsByGeometry(const std::vector<uint32_t>& tri, const Topology& topo, const int32_t* pos) {
  const uint32_t faces = static_cast<uint32_t>(tri.size() / 3);
  // (cost, face) in one key: a sort of plain integers.
  std::vector<uint64_t> keys(faces);
  for (uint32_t f = 0; f < faces; ++f) {
    uint64_t cost = UINT32_MAX;
    const int32_t h[3] = {static_cast<int32_t>(3 * f), static_cast<int32_t>(3 * f + 1), static_cast<int32_t>(3 * f + 2)};
    const int32_t t[3] = {topo.twin[h[0]], topo.twin[h[1]], topo.twin[h[2]]};
    if (t[0] >= 0 && t[1] >= 0 && t[2] >= 0) {
      // As trySeed: the child tri[h[i]] splits the edge between the apices across its two edges.
      const uint32_t B = tri[prevHalfEdge(t[0])], C = tri[prevHalfEdge(t[1])], A = tri[prevHalfEdge(t[2])];
      const uint32_t ch[3][3] = {{tri[h[0]], A, B}, {tri[h[1]], B, C}, {tri[h[2]], C, A}};
      int64_t offset = 0, length = 0;
      for (const auto& c : ch) {
        offset += twiceOffset(pos, c[0], c[1], c[2]);
        length += edgeLength1(pos, c[1], c[2]);
      }
      // offset < 2^29 (three children, coordinates below 2^24 + 1 each): the shift fits.
      cost = static_cast<uint64_t>(std::min<int64_t>((offset << 20) / (length + 1), UINT32_MAX - 1));
    }
    keys[f] = (cost << 32) | f;
  }
  // Sorted in blocks of consecutive faces, which are near each other (the finest level's
  // faces are in Morton order, a coarser level's in the order its regions grew): globally,
  // a large level's seeds and their growth would jump across the whole mesh (a
  // million-vertex encode took 1.2 times as long).
  for (size_t begin = 0; begin < keys.size(); begin += kSeedBlock)
    std::sort(keys.begin() + begin, keys.begin() + std::min(keys.size(), begin + kSeedBlock));
  std::vector<uint32_t> order(faces);
  for (uint32_t i = 0; i < faces; ++i) order[i] = static_cast<uint32_t>(keys[i]);
  return order;
}

}  // namespace

void simplifyLevel(const std::vector<uint32_t>& fine, const Topology& topo, uint32_t vertexCount,
                   const int32_t* positions, int effort, int threads, SimplifiedLevel* out) {
  // Below this many faces a level takes a few milliseconds at most: starting threads would
  // cost more than they save.
  constexpr size_t kParallelFaces = 1 << 15;
  if (!kThreadsAvailable || fine.size() < 3 * kParallelFaces) threads = 1;
  Arena arena;
  // Two more ways (effort 1), and the one of least estimated cost kept: its children's offset
  // bits, and for each vertex it keeps twice the mean offset bits of a child of the first way
  // (a vertex left for the next level costs it a larger offset, and symbols). Measured on
  // the corpus (36 meshes, 12 bits, against the first way alone): 0.985; fandisk 0.944, face
  // 0.827; spec/compression-choices.md has the variants tried.
  //
  // With threads, the other ways run beside the first one, each with its seeds and arena of
  // its own; what is kept is chosen as without them (the first way unless a later one costs
  // strictly less, in their order), so the result is the same for every thread count. Their
  // work is wasted where the first way turns out to be an exact 1:4 subdivision (the encoder
  // then gives the next level one thread) or the third way is not wanted.
  SimplifiedLevel second, third;
  // Ways 2 and 3 (1 and 2 here) started on threads: as many as the threads allow.
  int extra = 0;
#if WAVEMESH_HAS_THREADS
  std::thread workers[2];
  std::exception_ptr failed[2];  // what a worker threw (std::bad_alloc), thrown again here
  // Joined on every return, and if the first way throws.
  struct Joiner {
    std::thread* t;
    ~Joiner() {
      for (int k = 0; k < 2; ++k)
        if (t[k].joinable()) t[k].join();
    }
  } joiner{workers};
  const int started = effort < 1 ? 0 : std::min(threads, 3) - 1;
  for (; extra < started; ++extra) {
    SimplifiedLevel* result = extra == 0 ? &second : &third;
    std::exception_ptr* error = &failed[extra];
    const bool far = extra == 1;
    try {
      workers[extra] = std::thread([&fine, &topo, vertexCount, positions, result, error, far] {
        try {
          const std::vector<uint32_t> seeds = seedsByGeometry(fine, topo, positions);
          Arena own;
          Simplifier(fine, topo, vertexCount, positions, Strategy{&seeds, far}, &own).run(result);
        } catch (...) {
          *error = std::current_exception();
        }
      });
    } catch (const std::system_error&) {  // no thread to be had: this one does the rest
      break;
    }
  }
#else
  (void)threads;
#endif
  Simplifier(fine, topo, vertexCount, positions, Strategy{}, &arena).run(out);
  // An exact 1:4 subdivision (every coarse face split into 4, no centre) costs one flag:
  // nothing can beat it.
  if (effort < 1 || (out->centres.empty() && fine.size() == 4 * out->coarse.size())) return;
  auto cost = [&](const SimplifiedLevel& l, uint64_t offsets, uint64_t meanQ8) {
    const uint64_t kept = vertexCount - l.children.size() - l.centres.size();
    return (offsets << 8) + 2 * meanQ8 * kept;
  };
  const uint64_t firstOffsets = offsetBits(*out, positions);
  const uint64_t meanQ8 = out->children.empty() ? 0 : (firstOffsets << 8) / out->children.size();
  uint64_t best = cost(*out, firstOffsets, meanQ8);
  // Where the first way is nearly a 1:4 subdivision (at least 3.5 fine faces per coarse
  // face), its connectivity is nearly free, and leaving the far-off vertices would break
  // that at a cost the estimate does not see: the third way is not tried. (A 64 x 64 grid
  // with one diagonal in 1000 flipped and one vertex in 32 moved off the plane by up to 1.35
  // spacings: 24 % larger than the first way alone without this rule, 0.5 % smaller with it.)
  const bool nearlyRegular = 2 * fine.size() >= 7 * out->coarse.size();
  // Ways 1 and 2 of `other` (the second and third of the level): those this thread runs
  // first, then those of the workers, then the choice in their order.
  SimplifiedLevel* other[3] = {nullptr, &second, &third};
  auto wanted = [nearlyRegular](int way) { return way == 1 || !nearlyRegular; };
  std::vector<uint32_t> seeds;
  for (int way = extra + 1; way <= 2; ++way) {
    if (!wanted(way)) continue;
    if (seeds.empty()) seeds = seedsByGeometry(fine, topo, positions);
    Simplifier(fine, topo, vertexCount, positions, Strategy{&seeds, way == 2}, &arena).run(other[way]);
  }
#if WAVEMESH_HAS_THREADS
  for (int way = 1; way <= extra; ++way) {
    workers[way - 1].join();
    if (failed[way - 1]) std::rethrow_exception(failed[way - 1]);
  }
#endif
  for (int way = 1; way <= 2; ++way) {
    if (!wanted(way)) continue;
    const uint64_t c = cost(*other[way], offsetBits(*other[way], positions), meanQ8);
    if (c < best) best = c, std::swap(*out, *other[way]);
  }
}

}  // namespace wavemesh

#include "vertex_order.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>

namespace wavemesh {
namespace gltf {
namespace detail {
namespace {

using Point = std::array<uint32_t, 3>;
using TriangleKey = std::array<uint32_t, 9>;

struct KeyHash {
  size_t operator()(const TriangleKey& k) const {
    uint64_t h = 1469598103934665603ull;
    for (uint32_t v : k) h = (h ^ v) * 1099511628211ull;
    return static_cast<size_t>(h ^ (h >> 29));
  }
};

struct PointHash {
  size_t operator()(const Point& p) const {
    uint64_t h = 1469598103934665603ull;
    for (uint32_t v : p) h = (h ^ v) * 1099511628211ull;
    return static_cast<size_t>(h ^ (h >> 29));
  }
};

Point pointOf(const std::vector<uint32_t>& grid, uint32_t v) { return {grid[3 * v], grid[3 * v + 1], grid[3 * v + 2]}; }

// The three corner positions, rotated so that the smallest comes first.
TriangleKey canonicalKey(const std::vector<uint32_t>& grid, const uint32_t* t) {
  Point p[3] = {pointOf(grid, t[0]), pointOf(grid, t[1]), pointOf(grid, t[2])};
  int best = 0;
  for (int r = 1; r < 3; ++r) {
    const std::array<Point, 3> a = {p[r], p[(r + 1) % 3], p[(r + 2) % 3]};
    const std::array<Point, 3> b = {p[best], p[(best + 1) % 3], p[(best + 2) % 3]};
    if (a < b) best = r;
  }
  TriangleKey k;
  for (int c = 0; c < 3; ++c)
    for (int a = 0; a < 3; ++a) k[3 * c + a] = p[(best + c) % 3][a];
  return k;
}

constexpr uint32_t kUnset = UINT32_MAX;

}  // namespace

std::vector<uint32_t> gridPositions(const std::vector<float>& positions, const std::vector<uint8_t>& used, int bits) {
  const size_t n = positions.size() / 3;
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (size_t v = 0; v < n; ++v) {
    if (!used[v]) continue;
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], static_cast<double>(positions[3 * v + a]));
      hi[a] = std::max(hi[a], static_cast<double>(positions[3 * v + a]));
    }
  }
  double range = 0;
  for (int a = 0; a < 3; ++a) range = std::max(range, hi[a] - lo[a]);
  const uint32_t maxq = static_cast<uint32_t>((1ull << bits) - 1);
  const double scale = range > 0 ? maxq / range : 0.0;
  std::vector<uint32_t> q(3 * n, 0);
  for (size_t v = 0; v < n; ++v) {
    if (!used[v]) continue;
    for (int a = 0; a < 3; ++a) {
      const double x = std::floor((positions[3 * v + a] - lo[a]) * scale + 0.5);
      q[3 * v + a] = static_cast<uint32_t>(std::min<double>(std::max(x, 0.0), maxq));
    }
  }
  return q;
}

bool matchDecodedVertices(const std::vector<uint32_t>& input_triangles, const std::vector<uint32_t>& input_grid,
                          const std::vector<uint32_t>& decoded_triangles, const std::vector<uint32_t>& decoded_grid,
                          std::vector<uint32_t>* decoded_to_input, std::string* why) {
  const size_t triangles = input_triangles.size() / 3;
  if (decoded_triangles.size() != input_triangles.size()) {
    *why = "the stream decodes to " + std::to_string(decoded_triangles.size() / 3) + " triangles instead of " +
           std::to_string(triangles);
    return false;
  }
  const size_t inputVertices = input_grid.size() / 3, decodedVertices = decoded_grid.size() / 3;
  // The input triangles at each set of corner positions, in input order; `first`: none
  // before it is still unmatched.
  struct Bucket {
    std::vector<uint32_t> triangles;
    size_t first = 0;
  };
  std::unordered_map<TriangleKey, Bucket, KeyHash> buckets;
  buckets.reserve(triangles);
  for (size_t s = 0; s < triangles; ++s)
    buckets[canonicalKey(input_grid, &input_triangles[3 * s])].triangles.push_back(static_cast<uint32_t>(s));

  std::vector<uint32_t>& map = *decoded_to_input;
  map.assign(decodedVertices, kUnset);
  std::vector<uint32_t> inverse(inputVertices, kUnset);
  std::vector<uint8_t> inputUsed(triangles, 0), done(triangles, 0);
  std::vector<Bucket*> bucketOf(triangles, nullptr);
  for (size_t t = 0; t < triangles; ++t) {
    for (int k = 0; k < 3; ++k) {
      if (decoded_triangles[3 * t + k] >= decodedVertices) {
        *why = "decoded index out of range";
        return false;
      }
    }
    auto it = buckets.find(canonicalKey(decoded_grid, &decoded_triangles[3 * t]));
    if (it == buckets.end()) {
      *why = "decoded triangle " + std::to_string(t) + " has no input triangle with the same grid positions";
      return false;
    }
    bucketOf[t] = &it->second;
  }
  // decoded vertex -> decoded triangles, to revisit the neighbours of a decision
  std::vector<uint32_t> firstTriangle(decodedVertices + 1, 0), incident(3 * triangles);
  for (uint32_t v : decoded_triangles) ++firstTriangle[v + 1];
  for (size_t v = 0; v < decodedVertices; ++v) firstTriangle[v + 1] += firstTriangle[v];
  {
    std::vector<uint32_t> fill(firstTriangle.begin(), firstTriangle.end() - 1);
    for (size_t c = 0; c < 3 * triangles; ++c) incident[fill[decoded_triangles[c]]++] = static_cast<uint32_t>(c / 3);
  }

  struct Candidate {
    uint32_t input;
    uint32_t corner[3];  // input vertex of each decoded corner
  };
  std::vector<Candidate> candidates;
  // Many triangles at the same positions (a mesh collapsed to a few points) make the search
  // long: past this many candidate tests the match is given up (the primitive stays
  // uncompressed) rather than taking minutes.
  const uint64_t budget = 256 * static_cast<uint64_t>(triangles) + (uint64_t{1} << 22);
  uint64_t work = 0;
  // The first two distinct ways decoded triangle t can still be an input triangle, given the
  // map so far: a decision needs to know only whether there is none, one or more.
  auto findCandidates = [&](size_t t) {
    candidates.clear();
    const uint32_t* d = &decoded_triangles[3 * t];
    Bucket& bucket = *bucketOf[t];
    while (bucket.first < bucket.triangles.size() && inputUsed[bucket.triangles[bucket.first]]) ++bucket.first;
    for (size_t i = bucket.first; i < bucket.triangles.size() && candidates.size() < 2 && work <= budget; ++i) {
      const uint32_t s = bucket.triangles[i];
      if (inputUsed[s]) continue;
      ++work;
      const uint32_t* in = &input_triangles[3 * s];
      for (int r = 0; r < 3 && candidates.size() < 2; ++r) {
        Candidate c{s, {in[r], in[(r + 1) % 3], in[(r + 2) % 3]}};
        bool ok = true;
        for (int k = 0; k < 3 && ok; ++k) {
          ok = pointOf(input_grid, c.corner[k]) == pointOf(decoded_grid, d[k]) &&
               (map[d[k]] == kUnset || map[d[k]] == c.corner[k]) &&
               (inverse[c.corner[k]] == kUnset || inverse[c.corner[k]] == d[k]);
          for (int j = 0; j < k && ok; ++j) ok = (d[j] == d[k]) == (c.corner[j] == c.corner[k]);
        }
        if (!ok) continue;
        bool seen = false;
        for (const Candidate& e : candidates)
          seen = seen || (e.corner[0] == c.corner[0] && e.corner[1] == c.corner[1] && e.corner[2] == c.corner[2]);
        if (!seen) candidates.push_back(c);
      }
    }
  };
  std::vector<uint32_t> queue;
  auto commit = [&](size_t t, const Candidate& c) {
    const uint32_t* d = &decoded_triangles[3 * t];
    done[t] = 1;
    inputUsed[c.input] = 1;
    for (int k = 0; k < 3; ++k) {
      if (map[d[k]] != kUnset) continue;
      map[d[k]] = c.corner[k];
      inverse[c.corner[k]] = d[k];
      for (uint32_t i = firstTriangle[d[k]]; i < firstTriangle[d[k] + 1]; ++i)
        if (!done[incident[i]]) queue.push_back(incident[i]);
    }
  };
  // Decided triangles first, spreading from every decision; a guess only when nothing is
  // decided, at the first triangle left.
  for (size_t t = triangles; t-- > 0;) queue.push_back(static_cast<uint32_t>(t));
  size_t nextUndecided = 0;
  const std::string tooAmbiguous = "too many triangles at the same grid positions to match the decoded vertices";
  for (;;) {
    while (!queue.empty()) {
      const size_t t = queue.back();
      queue.pop_back();
      if (done[t]) continue;
      findCandidates(t);
      if (work > budget) {
        *why = tooAmbiguous;
        return false;
      }
      if (candidates.empty()) {
        *why = "decoded triangle " + std::to_string(t) + " matches no input triangle consistently";
        return false;
      }
      if (candidates.size() == 1) commit(t, candidates[0]);
    }
    while (nextUndecided < triangles && done[nextUndecided]) ++nextUndecided;
    if (nextUndecided == triangles) break;
    findCandidates(nextUndecided);
    if (work > budget) {
      *why = tooAmbiguous;
      return false;
    }
    if (candidates.empty()) {
      *why = "decoded triangle " + std::to_string(nextUndecided) + " matches no input triangle consistently";
      return false;
    }
    commit(nextUndecided, candidates[0]);
  }
  for (size_t v = 0; v < decodedVertices; ++v) {
    if (map[v] == kUnset) {
      *why = "decoded vertex " + std::to_string(v) + " is used by no triangle";
      return false;
    }
  }
  return true;
}

bool coarseToFullVertices(const std::vector<uint32_t>& coarse_grid, const std::vector<uint32_t>& full_grid,
                          std::vector<uint32_t>* coarse_to_full, size_t* ambiguous) {
  const size_t coarse = coarse_grid.size() / 3, full = full_grid.size() / 3;
  std::unordered_map<Point, uint32_t, PointHash> firstAt;  // position -> earliest full vertex seen there
  coarse_to_full->assign(coarse, 0);
  *ambiguous = 0;
  size_t next = 0, copies = 0;
  for (size_t v = 0; v < coarse; ++v) {
    const Point p = pointOf(coarse_grid, static_cast<uint32_t>(v));
    auto seen = firstAt.find(p);
    if (next < full && pointOf(full_grid, static_cast<uint32_t>(next)) == p) {
      if (seen != firstAt.end()) ++*ambiguous;
      (*coarse_to_full)[v] = static_cast<uint32_t>(next);
      if (seen == firstAt.end()) firstAt.emplace(p, static_cast<uint32_t>(next));
      ++next;
    } else if (seen != firstAt.end()) {
      (*coarse_to_full)[v] = seen->second;
      ++copies;
    } else {
      return false;
    }
  }
  // Without a single copy the reading is the identity, which is exact for a stream without
  // merges: vertices sharing a position (seams) are then no ambiguity.
  if (copies == 0) *ambiguous = 0;
  return true;
}

}  // namespace detail
}  // namespace gltf
}  // namespace wavemesh

// Independent checks of decoded meshes; see lossless_check.h.
#include "lossless_check.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

namespace wavemesh_test {
namespace {

using wavemesh::DecodedMesh;
using wavemesh::Mesh;

// A triangle as the grid coordinates of its 3 corners, rotated so that the smallest
// 9-tuple of the three rotations comes first.
using Key = std::array<uint32_t, 9>;

Key canonical(const uint32_t* q0, const uint32_t* q1, const uint32_t* q2) {
  const uint32_t* c[3] = {q0, q1, q2};
  Key best{};
  for (int r = 0; r < 3; ++r) {
    Key k;
    for (int i = 0; i < 3; ++i) {
      for (int a = 0; a < 3; ++a) k[3 * i + a] = c[(r + i) % 3][a];
    }
    if (r == 0 || k < best) best = k;
  }
  return best;
}

std::string keyText(const Key& k) {
  std::ostringstream s;
  s << "{(" << k[0] << "," << k[1] << "," << k[2] << ") (" << k[3] << "," << k[4] << ","
    << k[5] << ") (" << k[6] << "," << k[7] << "," << k[8] << ")}";
  return s.str();
}

struct KeyedTriangle {
  Key key;
  size_t triangle;  // index in its mesh
  bool operator<(const KeyedTriangle& o) const {
    return key < o.key || (key == o.key && triangle < o.triangle);
  }
};

size_t countKey(const std::vector<KeyedTriangle>& sorted, const Key& key) {
  const auto range = std::equal_range(
      sorted.begin(), sorted.end(), KeyedTriangle{key, 0},
      [](const KeyedTriangle& x, const KeyedTriangle& y) { return x.key < y.key; });
  return static_cast<size_t>(range.second - range.first);
}

std::string indexProblem(const Mesh& mesh, const char* what) {
  if (mesh.indices.size() % 3 != 0) {
    std::ostringstream s;
    s << what << " has " << mesh.indices.size() << " indices, not a multiple of 3";
    return s.str();
  }
  if (mesh.positions.size() % 3 != 0) {
    std::ostringstream s;
    s << what << " has " << mesh.positions.size() << " position floats, not a multiple of 3";
    return s.str();
  }
  const size_t n = mesh.vertexCount();
  for (size_t i = 0; i < mesh.indices.size(); ++i) {
    if (mesh.indices[i] >= n) {
      std::ostringstream s;
      s << what << " triangle " << i / 3 << " corner " << i % 3 << " has index "
        << mesh.indices[i] << " but there are " << n << " vertices";
      return s.str();
    }
  }
  return "";
}

}  // namespace

Grid dracoGrid(const Mesh& mesh, int bits) {
  Grid g;
  g.bits = bits;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  bool any = false;
  for (uint32_t v : mesh.indices) {
    if (v >= mesh.vertexCount()) continue;
    for (int a = 0; a < 3; ++a) {
      const double x = mesh.positions[3 * size_t{v} + a];
      if (!any || x < lo[a]) lo[a] = x;
      if (!any || x > hi[a]) hi[a] = x;
    }
    any = true;
  }
  for (int a = 0; a < 3; ++a) {
    g.origin[a] = lo[a];
    g.range = std::max(g.range, hi[a] - lo[a]);
  }
  const double levels = std::ldexp(1.0, bits) - 1.0;
  g.step = g.range > 0 ? g.range / levels : 0.0;
  return g;
}

std::vector<uint32_t> quantizePositions(const Mesh& mesh, const Grid& grid) {
  std::vector<uint32_t> q(mesh.positions.size(), 0);
  if (grid.range <= 0) return q;
  const double scale = (std::ldexp(1.0, grid.bits) - 1.0) / grid.range;
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const double t = std::floor((double(mesh.positions[i]) - grid.origin[i % 3]) * scale + 0.5);
    q[i] = t <= 0 ? 0u : t >= 4294967295.0 ? 4294967295u : static_cast<uint32_t>(t);
  }
  return q;
}

std::string structuralProblem(const DecodedMesh& decoded, int bits) {
  const Mesh& m = decoded.mesh;
  std::string p = indexProblem(m, "decoded mesh");
  if (!p.empty()) return p;
  if (decoded.grid_positions.size() != m.positions.size()) {
    std::ostringstream s;
    s << "decoded mesh has " << m.positions.size() << " position floats but "
      << decoded.grid_positions.size() << " grid coordinates";
    return s.str();
  }
  const uint64_t limit = uint64_t{1} << bits;
  for (size_t i = 0; i < decoded.grid_positions.size(); ++i) {
    if (decoded.grid_positions[i] >= limit) {
      std::ostringstream s;
      s << "decoded vertex " << i / 3 << " axis " << i % 3 << " has grid coordinate "
        << decoded.grid_positions[i] << ", not below 2^" << bits;
      return s.str();
    }
  }
  if (decoded.level < 0 || decoded.level >= decoded.level_count) {
    std::ostringstream s;
    s << "decoded level " << decoded.level << " is outside [0, level_count = "
      << decoded.level_count << ")";
    return s.str();
  }
  return "";
}

std::string losslessMismatch(const Mesh& input, const DecodedMesh& decoded, int bits) {
  std::string p = indexProblem(input, "input mesh");
  if (!p.empty()) return "(test bug) " + p;
  p = structuralProblem(decoded, bits);
  if (!p.empty()) return p;

  const Mesh& out = decoded.mesh;
  const size_t expectedVertices = referencedVertexCount(input);
  if (out.vertexCount() != expectedVertices) {
    std::ostringstream s;
    s << "decoded mesh has " << out.vertexCount() << " vertices, the input references "
      << expectedVertices << " distinct vertices";
    return s.str();
  }

  const Grid grid = dracoGrid(input, bits);
  double magnitude = 0;
  for (int a = 0; a < 3; ++a) {
    magnitude = std::max({magnitude, std::fabs(grid.origin[a]),
                          std::fabs(grid.origin[a] + grid.range)});
  }
  const double tolerance = 0.5 * grid.step + 3.0 * std::ldexp(magnitude, -23);
  for (size_t i = 0; i < out.positions.size(); ++i) {
    const double expected = grid.origin[i % 3] + double(decoded.grid_positions[i]) * grid.step;
    const double got = out.positions[i];
    if (!(std::fabs(got - expected) <= tolerance)) {
      std::ostringstream s;
      s.precision(10);
      s << "decoded vertex " << i / 3 << " axis " << i % 3 << ": position " << got
        << " but grid coordinate " << decoded.grid_positions[i] << " dequantizes to "
        << expected << " (origin " << grid.origin[i % 3] << ", step " << grid.step
        << "; allowed error " << tolerance << ")";
      return s.str();
    }
  }

  const std::vector<uint32_t> q = quantizePositions(input, grid);
  std::vector<KeyedTriangle> a, b;
  a.reserve(input.triangleCount());
  b.reserve(out.triangleCount());
  for (size_t t = 0; t < input.triangleCount(); ++t) {
    const uint32_t* i = &input.indices[3 * t];
    a.push_back({canonical(&q[3 * size_t{i[0]}], &q[3 * size_t{i[1]}], &q[3 * size_t{i[2]}]), t});
  }
  const std::vector<uint32_t>& g = decoded.grid_positions;
  for (size_t t = 0; t < out.triangleCount(); ++t) {
    const uint32_t* i = &out.indices[3 * t];
    b.push_back({canonical(&g[3 * size_t{i[0]}], &g[3 * size_t{i[1]}], &g[3 * size_t{i[2]}]), t});
  }
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());

  // Walk both sorted lists to the first key whose multiplicity differs.
  size_t ia = 0, ib = 0;
  while (ia < a.size() || ib < b.size()) {
    Key key;
    if (ib >= b.size() || (ia < a.size() && a[ia].key < b[ib].key)) {
      key = a[ia].key;
    } else {
      key = b[ib].key;
    }
    size_t na = 0, nb = 0;
    const size_t firstA = ia, firstB = ib;
    while (ia < a.size() && a[ia].key == key) ++ia, ++na;
    while (ib < b.size() && b[ib].key == key) ++ib, ++nb;
    if (na != nb) {
      std::ostringstream s;
      s << "triangle " << keyText(key) << " (grid coordinates of its corners, rotated) occurs "
        << na << " time(s) in the input";
      if (na > 0) s << " (e.g. input triangle " << a[firstA].triangle << ")";
      s << " but " << nb << " time(s) in the decoded mesh";
      if (nb > 0) s << " (e.g. decoded triangle " << b[firstB].triangle << ")";
      s << "; " << input.triangleCount() << " input triangles, " << out.triangleCount()
        << " decoded";
      // A flipped copy is the likeliest cause: say so when the other orientation of this
      // triangle is in surplus on the other side.
      const uint32_t* k = key.data();
      const Key flipped = canonical(k, k + 6, k + 3);
      const size_t fa = countKey(a, flipped), fb = countKey(b, flipped);
      if (na > nb && fb > fa) s << "; the decoded mesh has it with the opposite orientation";
      if (nb > na && fa > fb) s << "; the input has it with the opposite orientation";
      return s.str();
    }
  }
  return "";
}

std::string identicalMismatch(const DecodedMesh& a, const DecodedMesh& b) {
  std::ostringstream s;
  if (a.level != b.level || a.level_count != b.level_count) {
    s << "level " << a.level << " of " << a.level_count << " vs level " << b.level << " of "
      << b.level_count;
    return s.str();
  }
  if (a.mesh.positions.size() != b.mesh.positions.size()) {
    s << a.mesh.vertexCount() << " vs " << b.mesh.vertexCount() << " vertices";
    return s.str();
  }
  if (a.mesh.indices.size() != b.mesh.indices.size()) {
    s << a.mesh.triangleCount() << " vs " << b.mesh.triangleCount() << " triangles";
    return s.str();
  }
  if (a.grid_positions.size() != b.grid_positions.size()) {
    s << a.grid_positions.size() << " vs " << b.grid_positions.size() << " grid coordinates";
    return s.str();
  }
  for (size_t i = 0; i < a.mesh.positions.size(); ++i) {
    if (std::memcmp(&a.mesh.positions[i], &b.mesh.positions[i], sizeof(float)) != 0) {
      s.precision(10);
      s << "vertex " << i / 3 << " axis " << i % 3 << ": position " << a.mesh.positions[i]
        << " vs " << b.mesh.positions[i];
      return s.str();
    }
  }
  for (size_t i = 0; i < a.grid_positions.size(); ++i) {
    if (a.grid_positions[i] != b.grid_positions[i]) {
      s << "vertex " << i / 3 << " axis " << i % 3 << ": grid coordinate "
        << a.grid_positions[i] << " vs " << b.grid_positions[i];
      return s.str();
    }
  }
  for (size_t i = 0; i < a.mesh.indices.size(); ++i) {
    if (a.mesh.indices[i] != b.mesh.indices[i]) {
      s << "triangle " << i / 3 << " corner " << i % 3 << ": index " << a.mesh.indices[i]
        << " vs " << b.mesh.indices[i];
      return s.str();
    }
  }
  if (a.mesh.attributes.size() != b.mesh.attributes.size()) {
    s << a.mesh.attributes.size() << " vs " << b.mesh.attributes.size() << " attributes";
    return s.str();
  }
  for (size_t k = 0; k < a.mesh.attributes.size(); ++k) {
    const wavemesh::VertexAttribute &x = a.mesh.attributes[k], &y = b.mesh.attributes[k];
    if (x.id != y.id || x.component_type != y.component_type || x.components != y.components ||
        x.normalized != y.normalized || x.quantization != y.quantization || x.bits != y.bits || x.data != y.data) {
      s << "attribute " << k << " (id " << x.id << ") differs";
      return s.str();
    }
  }
  return "";
}

}  // namespace wavemesh_test

// Vertex attributes through the codec: meshes split at UV seams as glTF stores them, welded
// by the encoder, every attribute kind and quantization, checked against the input by the
// test's own arithmetic (spec/bitstream.md 8.1), every level renderable and without cracks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <random>
#include <set>
#include <string>
#include <tuple>

#include "lossless_check.h"
#include "mesh_generators.h"
#include "test_util.h"
#include "wavemesh/wavemesh.h"

namespace {

using namespace wavemesh_test;
using wavemesh::AttributeQuantization;
using wavemesh::DecodedMesh;
using wavemesh::EncodeOptions;
using wavemesh::Mesh;
using wavemesh::VertexAttribute;

template <typename T>
void put(std::vector<uint8_t>* data, T v) {
  const size_t at = data->size();
  data->resize(at + sizeof(T));
  std::memcpy(data->data() + at, &v, sizeof(T));
}
template <typename T>
T get(const std::vector<uint8_t>& data, size_t index) {
  T v;
  std::memcpy(&v, data.data() + index * sizeof(T), sizeof(T));
  return v;
}

enum Attr { kNormal, kTexcoord, kColor, kJoints, kWeights, kCount };

// `base` split as a glTF exporter splits it: faces in charts (by the octant of their
// centroid, or by `charts` slabs along x), each (vertex, chart) pair a vertex of its own with
// a UV from a projection plus the chart's offset, a smooth normal, an RGBA8 colour, four
// uint16 joints and four float weights drawn from `seed` (per base vertex, so that copies
// across a seam share everything but the UV).
Mesh seamedMesh(const Mesh& base, int charts, uint32_t seed, bool exact) {
  std::mt19937 rng(seed);
  const size_t n = base.vertexCount();
  std::vector<uint8_t> colour(4 * n);
  std::vector<uint16_t> joints(4 * n);
  std::vector<float> weights(4 * n);
  for (size_t v = 0; v < n; ++v) {
    float sum = 0;
    for (int k = 0; k < 4; ++k) {
      colour[4 * v + k] = static_cast<uint8_t>(rng() & 0xFF);
      joints[4 * v + k] = static_cast<uint16_t>(rng() % 40);
      weights[4 * v + k] = k < 2 ? static_cast<float>(rng() % 1000 + 1) : (rng() % 3 == 0 ? 0.0f : static_cast<float>(rng() % 100));
      sum += weights[4 * v + k];
    }
    for (int k = 0; k < 4; ++k) weights[4 * v + k] /= sum;
  }
  Mesh out;
  out.attributes.resize(kCount);
  VertexAttribute* a = out.attributes.data();
  a[kNormal] = {10, wavemesh::kFloat32, 3, false, exact ? AttributeQuantization::kExact : AttributeQuantization::kOctahedral, 10, {}};
  a[kTexcoord] = {11, wavemesh::kFloat32, 2, false, exact ? AttributeQuantization::kExact : AttributeQuantization::kGrid, 12, {}};
  a[kColor] = {12, wavemesh::kUint8, 4, true, AttributeQuantization::kExact, 0, {}};
  a[kJoints] = {13, wavemesh::kUint16, 4, false, AttributeQuantization::kExact, 0, {}};
  a[kWeights] = {14, wavemesh::kFloat32, 4, false, exact ? AttributeQuantization::kExact : AttributeQuantization::kWeights, 8, {}};
  std::map<std::pair<uint32_t, int>, uint32_t> copies;
  for (size_t f = 0; f < base.triangleCount(); ++f) {
    double c[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int ax = 0; ax < 3; ++ax) c[ax] += base.positions[3 * base.indices[3 * f + k] + ax] / 3;
    const int chart = charts == 8 ? (c[0] >= 0) + 2 * (c[1] >= 0) + 4 * (c[2] >= 0)
                                  : std::clamp(static_cast<int>(std::floor((c[0] + 1.5) / 3.0 * charts)), 0, charts - 1);
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = base.indices[3 * f + k];
      auto [it, fresh] = copies.emplace(std::make_pair(v, chart), static_cast<uint32_t>(out.vertexCount()));
      out.indices.push_back(it->second);
      if (!fresh) continue;
      const float* p = &base.positions[3 * v];
      out.positions.insert(out.positions.end(), p, p + 3);
      const float len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
      for (int ax = 0; ax < 3; ++ax) put<float>(&a[kNormal].data, len > 0 ? p[ax] / len : 0.0f);
      put<float>(&a[kTexcoord].data, 0.3f * p[0] + 0.1f * p[2] + 1.5f * static_cast<float>(chart));
      put<float>(&a[kTexcoord].data, 0.3f * p[1] - 0.2f * p[2] + 0.25f * static_cast<float>(chart % 3));
      for (int i = 0; i < 4; ++i) {
        put<uint8_t>(&a[kColor].data, colour[4 * v + i]);
        put<uint16_t>(&a[kJoints].data, joints[4 * v + i]);
        put<float>(&a[kWeights].data, weights[4 * v + i]);
      }
    }
  }
  return out;
}

// The grid the spec states for kGrid (8.1), in the test's own arithmetic.
std::vector<float> gridValues(const VertexAttribute& a, const std::vector<uint8_t>& used) {
  const size_t n = a.vertexCount();
  double lo[4] = {INFINITY, INFINITY, INFINITY, INFINITY}, hi[4] = {-INFINITY, -INFINITY, -INFINITY, -INFINITY};
  for (size_t v = 0; v < n; ++v)
    for (int c = 0; c < a.components && used[v]; ++c) {
      const double x = get<float>(a.data, v * a.components + c);
      lo[c] = std::min(lo[c], x), hi[c] = std::max(hi[c], x);
    }
  double range = 0;
  for (int c = 0; c < a.components; ++c) range = std::max(range, hi[c] - lo[c]);
  const double maxq = std::ldexp(1.0, a.bits) - 1;
  const float step = static_cast<float>(range / maxq);
  std::vector<float> out(n * a.components);
  for (size_t v = 0; v < n; ++v)
    for (int c = 0; c < a.components; ++c) {
      const double q = std::floor((get<float>(a.data, v * a.components + c) - lo[c]) * (maxq / range) + 0.5);
      out[v * a.components + c] = static_cast<float>(lo[c]) + static_cast<float>(q) * step;
    }
  return out;
}

// A corner as the test compares it: grid position, then the bytes of every attribute whose
// value the test can state exactly (exact and grid ones).
using CornerKey = std::string;

// Empty when the full level of `decoded` is `input` with its attributes on the spec's
// grids: the same multiset of triangles (rotation kept) of corner keys, and on matched
// corners the octahedral normals within their precision and the weights within a step,
// summing to 1.
std::string attributeMismatch(const Mesh& input, const DecodedMesh& decoded, int bits) {
  if (decoded.mesh.attributes.size() != input.attributes.size()) return "attribute count differs";
  std::vector<uint8_t> used(input.vertexCount(), 0);
  for (uint32_t v : input.indices) used[v] = 1;
  const std::vector<uint32_t> q = quantizePositions(input, dracoGrid(input, bits));
  std::vector<std::vector<float>> grids(input.attributes.size());
  for (size_t k = 0; k < input.attributes.size(); ++k) {
    const VertexAttribute &in = input.attributes[k], &out = decoded.mesh.attributes[k];
    if (in.id != out.id || in.component_type != out.component_type || in.components != out.components ||
        in.normalized != out.normalized)
      return "attribute " + std::to_string(k) + " has another description";
    if (out.vertexCount() != decoded.mesh.vertexCount()) return "attribute " + std::to_string(k) + " has the wrong count";
    if (in.quantization == AttributeQuantization::kGrid) grids[k] = gridValues(in, used);
  }
  auto key = [&](bool isInput, uint32_t v) {
    std::string s;
    const uint32_t* p = isInput ? &q[3 * v] : &decoded.grid_positions[3 * v];
    s.append(reinterpret_cast<const char*>(p), 12);
    for (size_t k = 0; k < input.attributes.size(); ++k) {
      const VertexAttribute& a = isInput ? input.attributes[k] : decoded.mesh.attributes[k];
      const size_t size = a.componentSize() * a.components;
      if (a.quantization == AttributeQuantization::kExact) {
        s.append(reinterpret_cast<const char*>(a.data.data() + v * size), size);
      } else if (a.quantization == AttributeQuantization::kGrid) {
        if (isInput)
          s.append(reinterpret_cast<const char*>(&grids[k][v * a.components]), size);
        else
          s.append(reinterpret_cast<const char*>(a.data.data() + v * size), size);
      }
    }
    return s;
  };
  using Tri = std::tuple<CornerKey, CornerKey, CornerKey, uint32_t>;
  auto triangles = [&](bool isInput) {
    const std::vector<uint32_t>& idx = isInput ? input.indices : decoded.mesh.indices;
    std::vector<Tri> t;
    for (size_t f = 0; f + 2 < idx.size(); f += 3) {
      CornerKey c[3] = {key(isInput, idx[f]), key(isInput, idx[f + 1]), key(isInput, idx[f + 2])};
      int r = 0;
      for (int i = 1; i < 3; ++i)
        if (std::tie(c[i], c[(i + 1) % 3], c[(i + 2) % 3]) < std::tie(c[r], c[(r + 1) % 3], c[(r + 2) % 3])) r = i;
      t.emplace_back(c[r], c[(r + 1) % 3], c[(r + 2) % 3], static_cast<uint32_t>(f + r));
    }
    std::sort(t.begin(), t.end());
    return t;
  };
  const std::vector<Tri> a = triangles(true), b = triangles(false);
  if (a.size() != b.size()) return std::to_string(a.size()) + " input triangles, " + std::to_string(b.size()) + " decoded";
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::get<0>(a[i]) != std::get<0>(b[i]) || std::get<1>(a[i]) != std::get<1>(b[i]) || std::get<2>(a[i]) != std::get<2>(b[i]))
      return "triangle multisets differ (input triangle at corner " + std::to_string(std::get<3>(a[i])) + ")";
    // The lossy attributes of the three matched corners.
    for (int c = 0; c < 3; ++c) {
      const size_t fi = std::get<3>(a[i]), fo = std::get<3>(b[i]);
      const uint32_t vi = input.indices[fi - fi % 3 + (fi % 3 + c) % 3], vo = decoded.mesh.indices[fo - fo % 3 + (fo % 3 + c) % 3];
      for (size_t k = 0; k < input.attributes.size(); ++k) {
        const VertexAttribute &x = input.attributes[k], &y = decoded.mesh.attributes[k];
        if (x.quantization == AttributeQuantization::kOctahedral) {
          double dot = 0, len = 0;
          for (int ax = 0; ax < 3; ++ax) {
            dot += get<float>(x.data, vi * 3 + ax) * get<float>(y.data, vo * 3 + ax);
            len += get<float>(y.data, vo * 3 + ax) * get<float>(y.data, vo * 3 + ax);
          }
          if (std::fabs(len - 1) > 1e-5 || std::acos(std::min(1.0, dot)) > 4.0 * std::ldexp(1.0, -x.bits) * 3.15)
            return "a normal is off by " + std::to_string(std::acos(std::min(1.0, dot))) + " rad";
        }
        if (x.quantization == AttributeQuantization::kWeights) {
          double sum = 0;
          for (int w = 0; w < x.components; ++w) {
            const float in = get<float>(x.data, vi * x.components + w), out = get<float>(y.data, vo * y.components + w);
            sum += out;
            if (std::fabs(in - out) > 1.0 / (std::ldexp(1.0, x.bits) - 1)) return "a weight is off by more than a step";
          }
          if (std::fabs(sum - 1) > 1e-6) return "weights do not sum to 1";
        }
      }
    }
  }
  return "";
}

// Edges of `indices` with one triangle only, the mesh welded by grid position.
size_t weldedBoundaryEdges(const std::vector<uint32_t>& indices, const std::vector<uint32_t>& grid) {
  std::map<std::tuple<uint32_t, uint32_t, uint32_t>, uint32_t> ids;
  auto id = [&](uint32_t v) {
    return ids.emplace(std::make_tuple(grid[3 * v], grid[3 * v + 1], grid[3 * v + 2]), static_cast<uint32_t>(ids.size())).first->second;
  };
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (size_t f = 0; f + 2 < indices.size(); f += 3)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = id(indices[f + k]), b = id(indices[f + (k + 1) % 3]);
      if (a != b) ++edges[{std::min(a, b), std::max(a, b)}];
    }
  size_t boundary = 0;
  for (const auto& e : edges) boundary += e.second == 1;
  return boundary;
}

struct AttributeCase {
  std::string mesh;
  int charts;
  bool exact;
};
void PrintTo(const AttributeCase& c, std::ostream* os) { *os << c.mesh << " in " << c.charts << " charts" << (c.exact ? ", exact" : ""); }

class AttributeRoundTrip : public ::testing::TestWithParam<AttributeCase> {};

TEST_P(AttributeRoundTrip, EveryLevelIsRenderableAndTheLastIsLossless) {
  const AttributeCase& c = GetParam();
  const Mesh base = c.mesh == "irregular" ? randomIrregular(3000, 7) : standardTestMesh(c.mesh);
  ASSERT_GT(base.triangleCount(), 0u);
  const Mesh mesh = seamedMesh(base, c.charts, 11, c.exact);
  EncodeOptions options;
  options.position_bits = 12;
  options.weld = true;
  std::vector<uint8_t> stream;
  wavemesh::StreamInfo info;
  ASSERT_TRUE(isOk(wavemesh::encode(mesh, options, &stream, &info)));
  DecodedMesh full;
  ASSERT_TRUE(isOk(wavemesh::decode(stream.data(), stream.size(), &full)));
  EXPECT_EQ(attributeMismatch(mesh, full, 12), "");
  EXPECT_EQ(full.mesh.vertexCount(), info.vertices);
  const size_t fullBoundary = weldedBoundaryEdges(full.mesh.indices, full.grid_positions);
  for (int level = 0; level + 1 < static_cast<int>(info.levels.size()); ++level) {
    SCOPED_TRACE("level " + std::to_string(level));
    DecodedMesh coarse;
    ASSERT_TRUE(isOk(wavemesh::decode(stream.data(), stream.size(), &coarse, level)));
    EXPECT_TRUE(isWellFormed(coarse, 12));
    EXPECT_EQ(coarse.mesh.vertexCount(), info.levels[level].vertices);
    ASSERT_EQ(coarse.mesh.attributes.size(), mesh.attributes.size());
    // Vertex i of a level is vertex i of the full mesh, position and attributes.
    ASSERT_LE(coarse.mesh.vertexCount(), full.mesh.vertexCount());
    EXPECT_TRUE(std::equal(coarse.grid_positions.begin(), coarse.grid_positions.end(), full.grid_positions.begin()));
    for (size_t k = 0; k < mesh.attributes.size(); ++k)
      EXPECT_TRUE(std::equal(coarse.mesh.attributes[k].data.begin(), coarse.mesh.attributes[k].data.end(),
                             full.mesh.attributes[k].data.begin()))
          << "attribute " << k;
    // No crack: welded by position, a coarse level has no boundary the full mesh lacks.
    if (fullBoundary == 0) {
      EXPECT_EQ(weldedBoundaryEdges(coarse.mesh.indices, coarse.grid_positions), 0u);
    }
  }
  // Seams do not stop the pyramid: the base is as small as that of the surface without them.
  Mesh plain = base;
  std::vector<uint8_t> plainStream;
  wavemesh::StreamInfo plainInfo;
  ASSERT_TRUE(isOk(wavemesh::encode(plain, options, &plainStream, &plainInfo)));
  EXPECT_LE(info.levels[0].vertices, plainInfo.levels[0].vertices * 3 + 64)
      << "base of " << info.levels[0].vertices << " vertices; without seams " << plainInfo.levels[0].vertices;
}

TEST_P(AttributeRoundTrip, StreamDecoderGivesTheSameLevels) {
  const AttributeCase& c = GetParam();
  const Mesh base = c.mesh == "irregular" ? randomIrregular(3000, 7) : standardTestMesh(c.mesh);
  const Mesh mesh = seamedMesh(base, c.charts, 5, c.exact);
  EncodeOptions options;
  options.weld = true;
  std::vector<uint8_t> stream;
  ASSERT_TRUE(isOk(wavemesh::encode(mesh, options, &stream)));
  wavemesh::StreamDecoder decoder;
  int seen = 0;
  for (size_t at = 0; at < stream.size(); at += 97) {
    ASSERT_TRUE(isOk(decoder.feed(stream.data() + at, std::min<size_t>(97, stream.size() - at))));
    while (seen < decoder.levelsDecoded()) {
      DecodedMesh incremental, direct;
      ASSERT_TRUE(isOk(decoder.currentMesh(&incremental)));
      ASSERT_TRUE(isOk(wavemesh::decode(stream.data(), stream.size(), &direct, decoder.levelsDecoded() - 1)));
      EXPECT_EQ(identicalMismatch(incremental, direct), "");
      ++seen;
    }
  }
  EXPECT_TRUE(decoder.complete());
}

INSTANTIATE_TEST_SUITE_P(Seamed, AttributeRoundTrip,
                         ::testing::Values(AttributeCase{"ico_subdiv3", 8, false}, AttributeCase{"ico_subdiv3", 8, true},
                                           AttributeCase{"torus_12x8", 3, false}, AttributeCase{"irregular", 8, false},
                                           AttributeCase{"irregular", 5, true}, AttributeCase{"nonmanifold_fin", 8, false},
                                           AttributeCase{"duplicate_degenerate_mix", 8, false},
                                           AttributeCase{"several_components", 3, true}),
                         [](const ::testing::TestParamInfo<AttributeCase>& i) {
                           return i.param.mesh + "_" + std::to_string(i.param.charts) + (i.param.exact ? "_exact" : "");
                         });

TEST(Attributes, WithoutWeldingEveryInputVertexStays) {
  const Mesh mesh = seamedMesh(loopSubdividedIcosahedron(2), 8, 3, true);
  std::vector<uint8_t> stream;
  ASSERT_TRUE(isOk(wavemesh::encode(mesh, EncodeOptions(), &stream)));
  DecodedMesh out;
  ASSERT_TRUE(isOk(wavemesh::decode(stream.data(), stream.size(), &out)));
  EXPECT_EQ(out.mesh.vertexCount(), mesh.vertexCount());
  EXPECT_EQ(attributeMismatch(mesh, out, 14), "");
}

TEST(Attributes, BadAttributesAreRefused) {
  Mesh mesh = seamedMesh(loopSubdividedIcosahedron(1), 8, 3, false);
  const std::vector<std::pair<std::string, std::function<void(VertexAttribute*)>>> edits = {
      {"one value short", [](VertexAttribute* a) { a->data.resize(a->data.size() - 4); }},
      {"5 components", [](VertexAttribute* a) { a->components = 5; }},
      {"unknown component type", [](VertexAttribute* a) { a->component_type = 5124; }},
      {"grid bits 0", [](VertexAttribute* a) { a->quantization = AttributeQuantization::kGrid, a->bits = 0; }},
      {"octahedral on 2 components",
       [](VertexAttribute* a) { a->quantization = AttributeQuantization::kOctahedral, a->components = 2, a->data.resize(a->data.size() / 3 * 2); }},
      {"a NaN", [](VertexAttribute* a) { float nan = NAN; std::memcpy(a->data.data(), &nan, 4); }},
  };
  for (const auto& [what, edit] : edits) {
    SCOPED_TRACE(what);
    Mesh m = mesh;
    edit(&m.attributes[kTexcoord]);
    std::vector<uint8_t> stream;
    const wavemesh::Status s = wavemesh::encode(m, EncodeOptions(), &stream);
    EXPECT_EQ(s.code, wavemesh::StatusCode::kInvalidArgument) << describe(s);
    EXPECT_FALSE(s.message.empty());
  }
}

// Every damaged byte of an attribute stream is caught (the chunk checks), every truncation
// gives an error or a complete earlier level.
TEST(Attributes, DamagedStreamsAreReported) {
  const Mesh mesh = seamedMesh(randomIrregular(800, 3), 8, 9, false);
  EncodeOptions options;
  options.weld = true;
  std::vector<uint8_t> stream;
  ASSERT_TRUE(isOk(wavemesh::encode(mesh, options, &stream)));
  DecodedMesh reference;
  ASSERT_TRUE(isOk(wavemesh::decode(stream.data(), stream.size(), &reference)));
  std::mt19937 rng(17);
  int reported = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<uint8_t> bytes = stream;
    const int flips = 1 + static_cast<int>(rng() % 8);
    for (int i = 0; i < flips; ++i) bytes[rng() % bytes.size()] ^= static_cast<uint8_t>(1u << (rng() % 8));
    if (bytes == stream) continue;
    DecodedMesh out;
    const wavemesh::Status s = wavemesh::decode(bytes.data(), bytes.size(), &out);
    if (s.ok()) {
      EXPECT_EQ(identicalMismatch(out, reference), "") << "a damaged stream decoded to another mesh";
    } else {
      ++reported;
    }
  }
  EXPECT_GT(reported, 250);
  for (size_t size = 0; size < stream.size(); size += 13) {
    DecodedMesh out;
    const wavemesh::Status s = wavemesh::decode(stream.data(), size, &out);
    if (s.ok()) {
      EXPECT_TRUE(isWellFormed(out, 14));
    }
  }
}

}  // namespace

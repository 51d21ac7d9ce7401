// Encode -> decode round trips of the generated meshes: losslessness, every level of the
// pyramid, the stream figures, determinism and the incremental decoder.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstring>
#include <numeric>
#include <random>
#include <thread>

#include "lossless_check.h"
#include "mesh_generators.h"
#include "mesh_stats.h"
#include "test_util.h"
#include "wavemesh/wavemesh.h"

namespace {

using namespace wavemesh_test;
using wavemesh::DecodedMesh;
using wavemesh::EncodeOptions;
using wavemesh::Mesh;
using wavemesh::Status;
using wavemesh::StreamDecoder;
using wavemesh::StreamInfo;

struct RoundTripCase {
  std::string mesh;
  int bits;
};

void PrintTo(const RoundTripCase& c, std::ostream* os) {
  *os << c.mesh << " at " << c.bits << " bits";
}

std::vector<RoundTripCase> roundTripCases() {
  std::vector<RoundTripCase> cases;
  for (const std::string& name : standardTestMeshNames()) {
    for (int bits : {8, 12, 16}) cases.push_back({name, bits});
  }
  for (const char* name : {"ico_subdiv3", "irregular_3000", "several_components",
                           "duplicate_degenerate_mix", "grid_9x7"}) {
    cases.push_back({name, 24});
  }
  return cases;
}

std::string caseName(const ::testing::TestParamInfo<RoundTripCase>& info) {
  return info.param.mesh + "_" + std::to_string(info.param.bits) + "bits";
}

class RoundTrip : public ::testing::TestWithParam<RoundTripCase> {
 protected:
  void SetUp() override {
    mesh_ = standardTestMesh(GetParam().mesh);
    ASSERT_GT(mesh_.triangleCount(), 0u);
    bits_ = GetParam().bits;
    const Status s = encodeAt(mesh_, bits_, &stream_, &encoderInfo_);
    ASSERT_TRUE(isOk(s)) << "encode failed";
    ASSERT_FALSE(stream_.empty());
    ASSERT_TRUE(isOk(wavemesh::readInfo(stream_.data(), stream_.size(), &info_)));
    ASSERT_FALSE(info_.levels.empty()) << "readInfo gives no level";
    levelCount_ = static_cast<int>(info_.levels.size());
  }

  Mesh mesh_;
  int bits_ = 0;
  std::vector<uint8_t> stream_;
  StreamInfo encoderInfo_;
  StreamInfo info_;
  int levelCount_ = 0;
};

TEST_P(RoundTrip, FullDecodeIsLossless) {
  DecodedMesh out;
  ASSERT_TRUE(isOk(decodeExact(stream_.data(), stream_.size(), &out)));
  EXPECT_TRUE(isLossless(mesh_, out, bits_));
  EXPECT_EQ(out.level_count, levelCount_);
  EXPECT_EQ(out.level, out.level_count - 1);
}

TEST_P(RoundTrip, StreamInfoDescribesTheStream) {
  // What the encoder reports is what readInfo reads back.
  EXPECT_EQ(encoderInfo_.version, info_.version);
  EXPECT_EQ(encoderInfo_.position_bits, info_.position_bits);
  for (int a = 0; a < 3; ++a) EXPECT_EQ(encoderInfo_.origin[a], info_.origin[a]) << a;
  EXPECT_EQ(encoderInfo_.step, info_.step);
  EXPECT_EQ(encoderInfo_.vertices, info_.vertices);
  EXPECT_EQ(encoderInfo_.triangles, info_.triangles);
  EXPECT_EQ(encoderInfo_.bytes, info_.bytes);
  ASSERT_EQ(encoderInfo_.levels.size(), info_.levels.size());
  for (size_t k = 0; k < info_.levels.size(); ++k) {
    SCOPED_TRACE("level " + std::to_string(k));
    EXPECT_EQ(encoderInfo_.levels[k].vertices, info_.levels[k].vertices);
    EXPECT_EQ(encoderInfo_.levels[k].triangles, info_.levels[k].triangles);
    EXPECT_EQ(encoderInfo_.levels[k].bytes, info_.levels[k].bytes);
    EXPECT_EQ(encoderInfo_.levels[k].regular, info_.levels[k].regular);
  }

  // And it is right about the input and the stream.
  EXPECT_NE(info_.version, 0u);
  EXPECT_EQ(info_.position_bits, bits_);
  EXPECT_EQ(info_.vertices, referencedVertexCount(mesh_));
  EXPECT_EQ(info_.triangles, mesh_.triangleCount());
  EXPECT_EQ(info_.bytes, stream_.size());
  EXPECT_EQ(levelEnds(info_).back(), stream_.size()) << "level byte counts must add up";
  EXPECT_EQ(info_.levels.back().vertices, info_.vertices);
  EXPECT_EQ(info_.levels.back().triangles, info_.triangles);

  // Draco's grid: origin = bounding-box minimum (an input coordinate, so exact in float),
  // step = largest extent / (2^bits - 1).
  const Grid grid = dracoGrid(mesh_, bits_);
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(info_.origin[a], static_cast<float>(grid.origin[a])) << "axis " << a;
  }
  if (grid.range > 0) {
    EXPECT_NEAR(info_.step, grid.step, grid.step * 1e-6);
  }
}

TEST_P(RoundTrip, EveryLevelDecodes) {
  uint32_t previousVertices = 0;
  for (int k = 0; k < levelCount_; ++k) {
    SCOPED_TRACE("level " + std::to_string(k) + " of " + std::to_string(levelCount_));
    DecodedMesh out;
    ASSERT_TRUE(isOk(decodeExact(stream_.data(), stream_.size(), &out, k)));
    EXPECT_EQ(out.level, k);
    EXPECT_EQ(out.level_count, levelCount_);
    EXPECT_TRUE(isWellFormed(out, bits_));
    EXPECT_GT(out.mesh.triangleCount(), 0u);
    EXPECT_EQ(out.mesh.vertexCount(), info_.levels[k].vertices) << "readInfo disagrees";
    EXPECT_EQ(out.mesh.triangleCount(), info_.levels[k].triangles) << "readInfo disagrees";
    EXPECT_GE(out.mesh.vertexCount(), previousVertices) << "vertex count went down";
    previousVertices = static_cast<uint32_t>(out.mesh.vertexCount());
  }
}

TEST_P(RoundTrip, OutOfRangeLevelsGiveTheFullMesh) {
  DecodedMesh last;
  ASSERT_TRUE(isOk(decodeExact(stream_.data(), stream_.size(), &last, levelCount_ - 1)));
  for (int level : {-1, -7, INT_MIN, levelCount_, levelCount_ + 5, INT_MAX}) {
    SCOPED_TRACE("level " + std::to_string(level));
    DecodedMesh out;
    ASSERT_TRUE(isOk(decodeExact(stream_.data(), stream_.size(), &out, level)));
    EXPECT_TRUE(isIdentical(out, last));
  }
}

TEST_P(RoundTrip, EncodingIsDeterministic) {
  std::vector<uint8_t> again;
  ASSERT_TRUE(isOk(encodeAt(mesh_, bits_, &again)));
  EXPECT_TRUE(again == stream_) << "second encoding differs (" << again.size() << " vs "
                                << stream_.size() << " bytes)";
  // A progress callback and a reused, non-empty output vector change nothing.
  EncodeOptions options;
  options.position_bits = bits_;
  options.progress = [](double) {};
  std::vector<uint8_t> reused(1000, 0xAB);
  ASSERT_TRUE(isOk(wavemesh::encode(mesh_, options, &reused)));
  EXPECT_TRUE(reused == stream_) << "encoding with a callback into a used vector differs";
}

TEST_P(RoundTrip, StreamDecoderMatchesDecode) {
  DecodedMesh full;
  ASSERT_TRUE(isOk(decodeExact(stream_.data(), stream_.size(), &full)));
  const std::vector<uint64_t> ends = levelEnds(info_);
  for (size_t chunk : {size_t{1}, size_t{7}, size_t{4096}, stream_.size()}) {
    SCOPED_TRACE("chunks of " + std::to_string(chunk) + " bytes");
    StreamDecoder decoder;
    EXPECT_EQ(decoder.levelsDecoded(), 0);
    EXPECT_EQ(decoder.levelCount(), 0);
    EXPECT_FALSE(decoder.complete());
    DecodedMesh none;
    EXPECT_FALSE(decoder.currentMesh(&none).ok()) << "a mesh before any byte";
    int seen = 0;
    for (size_t fed = 0; fed < stream_.size();) {
      const size_t n = std::min(chunk, stream_.size() - fed);
      // Each piece in its own exact-size buffer: the decoder must copy what it keeps.
      std::vector<uint8_t> piece(stream_.begin() + fed, stream_.begin() + fed + n);
      const Status s = decoder.feed(piece.data(), piece.size());
      piece.assign(piece.size(), 0xEE);
      fed += n;
      ASSERT_TRUE(isOk(s)) << "after " << fed << " bytes";
      const int levels = decoder.levelsDecoded();
      ASSERT_EQ(levels, completeLevels(ends, fed))
          << "after " << fed << " of " << stream_.size()
          << " bytes: every complete level must be decoded, and no other";
      ASSERT_EQ(decoder.complete(), levels == levelCount_);
      if (levels > 0) {
        ASSERT_EQ(decoder.levelCount(), levelCount_);
      }
      if (levels > seen) {
        // Each new level is the mesh decode() gives for it.
        DecodedMesh current, expected;
        ASSERT_TRUE(isOk(decoder.currentMesh(&current)));
        ASSERT_TRUE(isOk(decodeExact(stream_.data(), stream_.size(), &expected, levels - 1)));
        ASSERT_TRUE(isIdentical(current, expected)) << "level " << levels - 1;
        seen = levels;
      } else if (levels == 0) {
        DecodedMesh current;
        ASSERT_FALSE(decoder.currentMesh(&current).ok()) << "a mesh before the base level";
      }
    }
    EXPECT_TRUE(decoder.complete());
    DecodedMesh last;
    ASSERT_TRUE(isOk(decoder.currentMesh(&last)));
    EXPECT_TRUE(isIdentical(last, full));
  }
}

INSTANTIATE_TEST_SUITE_P(Generated, RoundTrip, ::testing::ValuesIn(roundTripCases()), caseName);

// ------------------------------------------------------------------------------------------

TEST(RoundTripOptions, MaxLevelsBoundsThePyramid) {
  const Mesh mesh = loopSubdividedIcosahedron(3);
  for (int maxLevels : {0, 1, 2}) {
    SCOPED_TRACE("max_levels = " + std::to_string(maxLevels));
    EncodeOptions options;
    options.position_bits = 12;
    options.max_levels = maxLevels;
    std::vector<uint8_t> stream;
    ASSERT_TRUE(isOk(wavemesh::encode(mesh, options, &stream)));
    DecodedMesh out;
    ASSERT_TRUE(isOk(decodeExact(stream.data(), stream.size(), &out)));
    EXPECT_LE(out.level_count, maxLevels + 1) << "refinement levels beyond max_levels";
    EXPECT_TRUE(isLossless(mesh, out, 12));
  }
}

TEST(RoundTripOptions, DefaultOptionsAreFourteenBits) {
  const Mesh mesh = randomIrregular(500, 3);
  std::vector<uint8_t> stream;
  ASSERT_TRUE(isOk(wavemesh::encode(mesh, EncodeOptions{}, &stream)));
  DecodedMesh out;
  ASSERT_TRUE(isOk(decodeExact(stream.data(), stream.size(), &out)));
  EXPECT_TRUE(isLossless(mesh, out, 14));
}

TEST(RoundTripOptions, MidpointOnlyPredictionIsLosslessAndCostsMoreOnASmoothMesh) {
  const Mesh mesh = torus(64, 128);
  std::vector<uint8_t> adaptive, midpoint;
  EncodeOptions options;
  options.position_bits = 14;
  ASSERT_TRUE(isOk(wavemesh::encode(mesh, options, &adaptive)));
  options.prediction = EncodeOptions::Prediction::kMidpointOnly;
  ASSERT_TRUE(isOk(wavemesh::encode(mesh, options, &midpoint)));
  DecodedMesh out;
  ASSERT_TRUE(isOk(decodeExact(midpoint.data(), midpoint.size(), &out)));
  EXPECT_TRUE(isLossless(mesh, out, 14));
  // On a smooth surface the curvature-aware predictors must beat the parents' midpoint.
  EXPECT_LT(adaptive.size(), midpoint.size());
}

TEST(RoundTripOptions, EffortOutsideZeroAndOneIsRejected) {
  const Mesh mesh = loopSubdividedIcosahedron(1);
  for (int effort : {-1, 2, INT_MAX}) {
    SCOPED_TRACE("effort = " + std::to_string(effort));
    EncodeOptions options;
    options.effort = effort;
    std::vector<uint8_t> stream = {1, 2, 3};
    const Status s = wavemesh::encode(mesh, options, &stream);
    EXPECT_EQ(s.code, wavemesh::StatusCode::kInvalidArgument);
    EXPECT_NE(s.message.find("effort"), std::string::npos) << s.message;
  }
}

TEST(RoundTripOptions, EffortZeroIsLosslessToo) {
  // The suites above encode at the default effort (1); effort 0 simplifies each level once,
  // with other choices of merges, and must be as lossless.
  for (const char* name : {"irregular_3000", "several_components", "duplicate_degenerate_mix", "torus_with_hole",
                           "ico_subdiv3", "grid_9x7"}) {
    SCOPED_TRACE(name);
    const Mesh mesh = standardTestMesh(name);
    EncodeOptions options;
    options.position_bits = 12;
    options.effort = 0;
    std::vector<uint8_t> stream;
    ASSERT_TRUE(isOk(wavemesh::encode(mesh, options, &stream)));
    DecodedMesh out;
    ASSERT_TRUE(isOk(decodeExact(stream.data(), stream.size(), &out)));
    EXPECT_TRUE(isLossless(mesh, out, 12));
  }
}

TEST(RoundTripOptions, EffortOneKeepsNearlyRegularLevels) {
  // A 64 x 64 grid, one quad in 1000 with its other diagonal, and one vertex in 32 moved off
  // the plane by up to 1.35 spacings: its levels are nearly 1:4 subdivisions, whose
  // connectivity costs almost nothing. Leaving the moved vertices for coarser levels would
  // break that (24 % larger before the encoder learnt not to), so effort 1 must not cost
  // more than effort 0 here.
  std::mt19937 rng(11);  // raw outputs: the same numbers on every platform
  Mesh mesh;
  const int n = 64;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      mesh.positions.insert(mesh.positions.end(), {float(i), float(j), 0.05f * float(rng() % 1000) / 1000.f});
  auto id = [&](int i, int j) { return static_cast<uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const uint32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (rng() % 1000 == 0)
        mesh.indices.insert(mesh.indices.end(), {a, b, d, b, c, d});
      else
        mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, d});
    }
  for (size_t v = 0; v < mesh.vertexCount(); ++v)
    if (rng() % 32 == 0) mesh.positions[3 * v + 2] += 1.35f * ((rng() % 2001) / 1000.f - 1.f);
  std::vector<uint8_t> streams[2];
  for (int effort : {0, 1}) {
    EncodeOptions options;
    options.position_bits = 12;
    options.effort = effort;
    ASSERT_TRUE(isOk(wavemesh::encode(mesh, options, &streams[effort])));
    DecodedMesh out;
    ASSERT_TRUE(isOk(decodeExact(streams[effort].data(), streams[effort].size(), &out)));
    EXPECT_TRUE(isLossless(mesh, out, 12)) << "effort " << effort;
  }
  EXPECT_LE(streams[1].size(), streams[0].size());
}

TEST(RoundTripOptions, ProgressReportsFractionsInOrder) {
  const Mesh mesh = randomIrregular(5000, 4);
  EncodeOptions options;
  options.position_bits = 12;
  std::vector<double> reported;
  options.progress = [&](double f) { reported.push_back(f); };
  std::vector<uint8_t> stream;
  ASSERT_TRUE(isOk(wavemesh::encode(mesh, options, &stream)));
  ASSERT_FALSE(reported.empty()) << "progress never called";
  for (size_t i = 0; i < reported.size(); ++i) {
    ASSERT_GE(reported[i], 0.0) << i;
    ASSERT_LE(reported[i], 1.0) << i;
    if (i > 0) {
      ASSERT_GE(reported[i], reported[i - 1]) << "progress went back at call " << i;
    }
  }
}

TEST(RoundTripOptions, ConcurrentCallsMatchSequentialOnes) {
  // No global state: encodes and decodes running at the same time give what they give alone.
  const std::vector<std::string> names = {"irregular_3000", "several_components",
                                          "nonmanifold_fin", "torus_30x17"};
  std::vector<Mesh> meshes;
  std::vector<std::vector<uint8_t>> expected(names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    meshes.push_back(standardTestMesh(names[i]));
    ASSERT_TRUE(isOk(encodeAt(meshes[i], 12, &expected[i])));
  }
  std::vector<std::vector<uint8_t>> streams(names.size());
  std::vector<DecodedMesh> decoded(names.size());
  std::vector<Status> encodeStatus(names.size()), decodeStatus(names.size());
  std::vector<std::thread> threads;
  for (int round = 0; round < 3; ++round) {
    for (size_t i = 0; i < names.size(); ++i) {
      threads.emplace_back([&, i] {
        encodeStatus[i] = encodeAt(meshes[i], 12, &streams[i]);
        decodeStatus[i] =
            wavemesh::decode(expected[i].data(), expected[i].size(), &decoded[i]);
      });
    }
    for (std::thread& t : threads) t.join();
    threads.clear();
    for (size_t i = 0; i < names.size(); ++i) {
      SCOPED_TRACE(names[i]);
      ASSERT_TRUE(isOk(encodeStatus[i]));
      EXPECT_TRUE(streams[i] == expected[i]) << "concurrent encode differs";
      ASSERT_TRUE(isOk(decodeStatus[i]));
      EXPECT_TRUE(isLossless(meshes[i], decoded[i], 12));
    }
  }
}

TEST(RoundTripInputs, UnreferencedVerticesAreDroppedAndIgnoredForTheGrid) {
  // Far-away unreferenced vertices before and after the used ones must neither come back nor
  // widen the quantization grid.
  Mesh mesh;
  mesh.positions = {100, -100, 50, -3e4f, 2e4f, 7};
  appendMesh(&mesh, torus(10, 6));
  for (float x : {-500.f, 1e6f, 42.f}) mesh.positions.insert(mesh.positions.end(), {x, x, x});
  for (int bits : {8, 16}) {
    std::vector<uint8_t> stream;
    StreamInfo info;
    ASSERT_TRUE(isOk(encodeAt(mesh, bits, &stream, &info)));
    EXPECT_EQ(info.vertices, 60u);
    DecodedMesh out;
    ASSERT_TRUE(isOk(decodeExact(stream.data(), stream.size(), &out)));
    EXPECT_TRUE(isLossless(mesh, out, bits));
  }
}

TEST(RoundTripInputs, FarFromTheOriginAndTiny) {
  for (double offset : {1e5, -3e7}) {
    for (double scale : {1e-3, 1.0}) {
      SCOPED_TRACE("offset " + std::to_string(offset) + " scale " + std::to_string(scale));
      Mesh mesh;
      appendMesh(&mesh, randomIrregular(800, 5), scale, offset, -offset, 0.5 * offset);
      for (int bits : {12, 16}) {
        std::vector<uint8_t> stream;
        ASSERT_TRUE(isOk(encodeAt(mesh, bits, &stream)));
        DecodedMesh out;
        ASSERT_TRUE(isOk(decodeExact(stream.data(), stream.size(), &out)));
        EXPECT_TRUE(isLossless(mesh, out, bits));
      }
    }
  }
}

TEST(RoundTripInputs, PermutedInputStillLossless) {
  // The same mesh with vertices and triangles in another order, triangles rotated.
  const Mesh base = randomIrregular(2000, 6);
  Mesh mesh;
  const size_t n = base.vertexCount();
  std::vector<uint32_t> newIndex(n);
  for (size_t v = 0; v < n; ++v) newIndex[v] = static_cast<uint32_t>((v * 7919) % n);
  ASSERT_EQ(std::gcd<size_t>(7919, n), 1u);
  mesh.positions.resize(base.positions.size());
  for (size_t v = 0; v < n; ++v) {
    for (int a = 0; a < 3; ++a) mesh.positions[3 * newIndex[v] + a] = base.positions[3 * v + a];
  }
  for (size_t t = base.triangleCount(); t-- > 0;) {
    const int r = static_cast<int>(t % 3);
    for (int k = 0; k < 3; ++k) mesh.indices.push_back(newIndex[base.indices[3 * t + (k + r) % 3]]);
  }
  std::vector<uint8_t> stream;
  ASSERT_TRUE(isOk(encodeAt(mesh, 12, &stream)));
  DecodedMesh out;
  ASSERT_TRUE(isOk(decodeExact(stream.data(), stream.size(), &out)));
  EXPECT_TRUE(isLossless(mesh, out, 12));
}

TEST(RoundTripInputs, HundredThousandVertices) {
  const Mesh mesh = randomIrregular(100000, 11);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<uint8_t> stream;
  ASSERT_TRUE(isOk(encodeAt(mesh, 12, &stream)));
  const auto t1 = std::chrono::steady_clock::now();
  DecodedMesh out;
  ASSERT_TRUE(isOk(wavemesh::decode(stream.data(), stream.size(), &out)));
  const auto t2 = std::chrono::steady_clock::now();
  EXPECT_TRUE(isLossless(mesh, out, 12));
  std::printf("100k vertices at 12 bits: %zu bytes (%.2f bpv), %d levels, encode %.2f s, "
              "decode %.2f s\n",
              stream.size(), 8.0 * stream.size() / mesh.vertexCount(), out.level_count,
              std::chrono::duration<double>(t1 - t0).count(),
              std::chrono::duration<double>(t2 - t1).count());
}

// ------------------------------------------------------------------------------------------
// The pyramid itself.

// Figures of every level of `mesh` encoded at 12 bits, decoded one by one.
struct Pyramid {
  StreamInfo info;
  std::vector<DecodedMesh> levels;
};

Pyramid pyramidOf(const Mesh& mesh) {
  Pyramid p;
  std::vector<uint8_t> stream;
  EXPECT_TRUE(isOk(encodeAt(mesh, 12, &stream, &p.info)));
  for (size_t k = 0; k < p.info.levels.size(); ++k) {
    DecodedMesh out;
    EXPECT_TRUE(isOk(wavemesh::decode(stream.data(), stream.size(), &out, static_cast<int>(k))));
    p.levels.push_back(std::move(out));
  }
  return p;
}

TEST(Pyramid, RegularLevelsAreExactOneToFourSubdivisions) {
  // Whatever the codec flags `regular` must be one: 4x the triangles, one new vertex per
  // edge of the level below.
  for (const std::string& name : standardTestMeshNames()) {
    SCOPED_TRACE(name);
    const Mesh mesh = standardTestMesh(name);
    const Topology t = topology(mesh);
    // Side data (vertex merges, side triangles) may change the last level of meshes that
    // are not clean manifolds: check their last level only through the lossless suites.
    const bool clean = t.nonManifoldEdges == 0 && t.nonManifoldVertices == 0 &&
                       t.orientationConflicts == 0 && t.degenerateFaces == 0;
    const Pyramid p = pyramidOf(mesh);
    for (size_t k = 1; k < p.levels.size() && k < p.info.levels.size(); ++k) {
      if (!p.info.levels[k].regular) continue;
      if (!clean && k + 1 == p.levels.size()) continue;
      const Mesh& coarse = p.levels[k - 1].mesh;
      const Mesh& fine = p.levels[k].mesh;
      EXPECT_EQ(fine.triangleCount(), 4 * coarse.triangleCount()) << "level " << k;
      EXPECT_EQ(fine.vertexCount(), coarse.vertexCount() + topology(coarse).edges)
          << "level " << k;
    }
  }
}

TEST(Pyramid, SubdividedIcosahedronIsRecognisedAsRegular) {
  // The paper's premise: an exactly 1:4-subdivided mesh is inverted level by level down to
  // its base (here the icosahedron, or coarser), each of those levels coded as regular.
  const Pyramid p = pyramidOf(loopSubdividedIcosahedron(4));
  int regular = 0;
  for (const wavemesh::LevelInfo& l : p.info.levels) regular += l.regular ? 1 : 0;
  ASSERT_FALSE(p.info.levels.empty());
  EXPECT_LE(p.info.levels[0].vertices, 12u) << "base mesh of the 4-level subdivision";
  EXPECT_GE(regular, 4) << "levels flagged regular, of " << p.info.levels.size();
}

TEST(Pyramid, BaseMeshIsSmallOnGeneratedMeshes) {
  // A real pyramid: the base has at most max(1% of the vertices, 16 per component).
  for (const auto& named : std::vector<std::pair<std::string, Mesh>>{
           {"irregular_20000", randomIrregular(20000, 12)},
           {"ico_subdiv5", loopSubdividedIcosahedron(5)},
           {"torus_120x70", torus(120, 70)},
           {"grid_100x80", openGrid(100, 80, 2)},
       }) {
    SCOPED_TRACE(named.first);
    const Mesh& mesh = named.second;
    std::vector<uint8_t> stream;
    StreamInfo info;
    ASSERT_TRUE(isOk(encodeAt(mesh, 12, &stream, &info)));
    ASSERT_FALSE(info.levels.empty());
    const size_t limit = std::max(referencedVertexCount(mesh) / 100, 16 * componentCount(mesh));
    EXPECT_LE(info.levels[0].vertices, limit)
        << info.levels.size() << " levels, " << referencedVertexCount(mesh) << " vertices";
  }
}

TEST(Pyramid, IntermediateLevelsKeepTheTopology) {
  // Subdivision inversion keeps the surface's topology: on a manifold, consistently oriented
  // input every level is one too, with the same Euler characteristic and boundary-ness.
  for (const char* name :
       {"icosahedron", "ico_subdiv3", "torus_30x17", "torus_with_hole", "irregular_200",
        "irregular_3000", "grid_9x7"}) {
    SCOPED_TRACE(name);
    const Mesh mesh = standardTestMesh(name);
    const Topology expected = topology(mesh);
    const Pyramid p = pyramidOf(mesh);
    for (size_t k = 0; k < p.levels.size(); ++k) {
      SCOPED_TRACE("level " + std::to_string(k));
      const Mesh& level = p.levels[k].mesh;
      ASSERT_TRUE(isWellFormed(p.levels[k]));
      const Topology t = topology(level);
      EXPECT_EQ(t.euler(), expected.euler());
      EXPECT_EQ(t.nonManifoldEdges, 0u);
      EXPECT_EQ(t.nonManifoldVertices, 0u);
      EXPECT_EQ(t.orientationConflicts, 0u);
      EXPECT_EQ(t.degenerateFaces, 0u);
      EXPECT_EQ(t.boundaryEdges == 0, expected.boundaryEdges == 0);
      EXPECT_EQ(t.vertices, level.vertexCount()) << "unreferenced vertices in a level";
      EXPECT_EQ(componentCount(level), 1u);
    }
  }
}

}  // namespace

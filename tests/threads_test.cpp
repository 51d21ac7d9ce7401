// Threads (EncodeOptions::threads, gltf::EncodeOptions::threads, gltf::DecodeOptions::threads):
// the output is byte for byte the same at every thread count, for streams of generated and
// corpus meshes and for glTF assets encoded and decoded primitive by primitive in parallel,
// and a failure is the same one (the first in primitive order) at every count.
//
// The corpus parts use ../shared/corpus (or $WAVEMESH_CORPUS) and are skipped with a message
// when it is missing, unless WAVEMESH_REQUIRE_CORPUS=1, which makes that a failure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <sys/wait.h>

#include "corpus_location.h"
#include "gltf_test_util.h"
#include "mesh_generators.h"
#include "mesh_io.h"
#include "test_util.h"
#include "wavemesh/gltf.h"
#include "wavemesh/wavemesh.h"

#ifndef WAVEMESH_SAMPLES_DIR
#define WAVEMESH_SAMPLES_DIR "samples"
#endif

namespace {

namespace fs = std::filesystem;
namespace gltf = wavemesh::gltf;
using gltf::Json;
using wavemesh::Mesh;
using namespace wavemesh_test;

constexpr int kThreadCounts[] = {1, 2, 4};

// ---- Where the corpus is --------------------------------------------------------------------


#define REQUIRE_CORPUS_OR_SKIP()                                                              \
  do {                                                                                        \
    std::error_code ec_;                                                                      \
    if (!fs::is_directory(corpusDir(), ec_)) {                                                \
      if (corpusRequired())                                                                   \
        FAIL() << "corpus not found at " << corpusDir() << " and WAVEMESH_REQUIRE_CORPUS=1";  \
      GTEST_SKIP() << "corpus not found at " << corpusDir()                                   \
                   << " (set WAVEMESH_CORPUS to its path); corpus tests skipped";             \
    }                                                                                         \
  } while (0)

std::vector<std::string> corpusAssets() {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(corpusDir() + "/gltf", ec)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".gltf" || ext == ".glb") out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// ---- Streams --------------------------------------------------------------------------------

std::vector<uint8_t> encodeWith(const Mesh& mesh, int threads, bool weld = false, int bits = 12) {
  wavemesh::EncodeOptions o;
  o.position_bits = bits;
  o.threads = threads;
  o.weld = weld;
  std::vector<uint8_t> out;
  const wavemesh::Status s = wavemesh::encode(mesh, o, &out);
  EXPECT_TRUE(isOk(s)) << "threads " << threads;
  return out;
}

// The stream at every thread count (and at the default, 0) is the one-thread stream, and it
// decodes losslessly.
void expectSameStreams(const Mesh& mesh, bool weld = false, int bits = 12) {
  const std::vector<uint8_t> one = encodeWith(mesh, 1, weld, bits);
  ASSERT_FALSE(one.empty());
  for (int threads : kThreadCounts) EXPECT_TRUE(encodeWith(mesh, threads, weld, bits) == one) << "threads " << threads;
  EXPECT_TRUE(encodeWith(mesh, 0, weld, bits) == one) << "threads 0 (the machine's cores)";
  if (!weld) {
    wavemesh::DecodedMesh decoded;
    ASSERT_TRUE(isOk(decodeExact(one.data(), one.size(), &decoded)));
    EXPECT_TRUE(isLossless(mesh, decoded, bits));
  }
}

// Levels of more than 2^15 faces are simplified with threads: these meshes have some.
TEST(Threads, GeneratedMeshesGiveTheSameStreamAtEveryThreadCount) {
  {
    SCOPED_TRACE("randomIrregular(60000)");
    expectSameStreams(randomIrregular(60000, 7));
  }
  {
    SCOPED_TRACE("torus(300, 200)");
    expectSameStreams(torus(300, 200));
  }
  {
    SCOPED_TRACE("openGrid(200, 150)");
    expectSameStreams(openGrid(200, 150, 3));
  }
  {
    SCOPED_TRACE("loopSubdividedIcosahedron(6)");  // exact 1:4 levels
    expectSameStreams(loopSubdividedIcosahedron(6));
  }
  {
    SCOPED_TRACE("several components, 14 bits, welded");
    Mesh mesh = randomIrregular(30000, 11);
    appendMesh(&mesh, torus(120, 160), 0.5);
    expectSameStreams(mesh, true, 14);
  }
}

TEST(Threads, SmallMeshesGiveTheSameStreamAtEveryThreadCount) {
  for (const std::string& name : standardTestMeshNames()) {
    SCOPED_TRACE(name);
    expectSameStreams(standardTestMesh(name));
  }
}

TEST(Threads, AttributesGiveTheSameStreamAtEveryThreadCount) {
  Mesh mesh = randomIrregular(40000, 5);
  const size_t n = mesh.vertexCount();
  wavemesh::VertexAttribute uv;
  uv.id = 1;
  uv.components = 2;
  uv.quantization = wavemesh::AttributeQuantization::kGrid;
  uv.bits = 12;
  std::vector<float> values(2 * n);
  for (size_t v = 0; v < n; ++v) {
    values[2 * v] = std::atan2(mesh.positions[3 * v + 1], mesh.positions[3 * v]);
    values[2 * v + 1] = mesh.positions[3 * v + 2];
  }
  uv.data.resize(values.size() * 4);
  std::memcpy(uv.data.data(), values.data(), uv.data.size());
  mesh.attributes.push_back(uv);
  expectSameStreams(mesh, true, 14);
}

TEST(Threads, ProgressComesFromTheCallersThread) {
  const Mesh mesh = randomIrregular(40000, 3);
  wavemesh::EncodeOptions o;
  o.threads = 4;
  const std::thread::id caller = std::this_thread::get_id();
  bool elsewhere = false;
  double last = -1;
  bool backwards = false;
  o.progress = [&](double f) {
    elsewhere = elsewhere || std::this_thread::get_id() != caller;
    backwards = backwards || f < last;
    last = f;
  };
  std::vector<uint8_t> out;
  ASSERT_TRUE(isOk(wavemesh::encode(mesh, o, &out)));
  EXPECT_FALSE(elsewhere);
  EXPECT_FALSE(backwards);
  EXPECT_EQ(last, 1.0);
}

TEST(Threads, NegativeThreadCountIsRefused) {
  wavemesh::EncodeOptions o;
  o.threads = -1;
  std::vector<uint8_t> out;
  EXPECT_EQ(wavemesh::encode(loopSubdividedIcosahedron(1), o, &out).code, wavemesh::StatusCode::kInvalidArgument);
  gltf::Asset asset = gltf::assetFromMesh(loopSubdividedIcosahedron(1));
  gltf::EncodeOptions eo;
  eo.threads = -1;
  EXPECT_EQ(gltf::encodeAsset(&asset, eo).error.code, "INVALID_ARGUMENT");
  gltf::DecodeOptions d;
  d.threads = -2;
  EXPECT_EQ(gltf::decodeAsset(&asset, d).error.code, "INVALID_ARGUMENT");
}

TEST(Threads, CorpusMeshesGiveTheSameStreamAtEveryThreadCount) {
  REQUIRE_CORPUS_OR_SKIP();
  // Large enough for threads (2^15 faces and more at the finest level), each of another kind:
  // a scan with boundaries, a smooth closed model, a CAD model.
  for (const char* file : {"classic/bun_zipper.ply", "paper/horse.off", "cad/sketched-brunnen.off"}) {
    SCOPED_TRACE(file);
    Mesh mesh;
    std::string error;
    ASSERT_TRUE(meshio::readMesh(corpusDir() + "/" + file, &mesh, &error)) << error;
    expectSameStreams(mesh);
  }
}

// ---- glTF -----------------------------------------------------------------------------------

std::vector<uint8_t> glb(const gltf::Asset& asset) {
  std::vector<uint8_t> out;
  EXPECT_TRUE(gltf::serializeGlb(asset, &out).ok());
  return out;
}

std::string reportText(const gltf::Report& r) {
  std::string s;
  for (const gltf::PrimitiveReport& p : r.primitives)
    s += std::to_string(p.mesh) + "/" + std::to_string(p.primitive) + " " + p.action + " " + std::to_string(p.vertices) +
         " " + std::to_string(p.triangles) + " " + std::to_string(p.bytes) + " " + std::to_string(p.levels) + "\n";
  for (const gltf::Issue& w : r.warnings) s += "warning " + w.text() + "\n";
  return s;
}

struct Encoded {
  gltf::Status status;
  std::vector<uint8_t> bytes;
  std::string report;
};

// `pass` (gltf::encodeAsset or gltf::decodeAsset) on a copy of `input` with `options`: the
// status, the asset as a GLB and the report, for comparing thread counts.
template <typename Options>
Encoded runPass(gltf::Status (*pass)(gltf::Asset*, const Options&, gltf::Report*), const gltf::Asset& input,
                const Options& options) {
  gltf::Asset asset = input;
  gltf::Report report;
  Encoded e;
  e.status = pass(&asset, options, &report);
  if (e.status.ok()) e.bytes = glb(asset);
  e.report = reportText(report);
  return e;
}

Encoded encodeAssetWith(const gltf::Asset& input, int threads, gltf::Codec codec = gltf::Codec::kWavemesh) {
  gltf::EncodeOptions o;
  o.threads = threads;
  o.codec = codec;
  return runPass(&gltf::encodeAsset, input, o);
}

Encoded decodeAssetWith(const gltf::Asset& input, int threads, int level = -1) {
  gltf::DecodeOptions o;
  o.threads = threads;
  o.level = level;
  return runPass(&gltf::decodeAsset, input, o);
}

void expectSame(const Encoded& a, const Encoded& b, int threads) {
  EXPECT_EQ(a.status.error.text(), b.status.error.text()) << "threads " << threads;
  EXPECT_TRUE(a.bytes == b.bytes) << "threads " << threads;
  EXPECT_EQ(a.report, b.report) << "threads " << threads;
}

// One mesh of several triangle primitives, each with POSITION and uint32 indices (and a
// point primitive among them), in one buffer.
gltf::Asset assetFromMeshes(const std::vector<Mesh>& meshes) {
  gltf::Asset asset;
  asset.buffers.emplace_back();
  std::vector<uint8_t>& bin = asset.buffers[0];
  Json accessors = Json::array(), views = Json::array(), primitives = Json::array();
  auto addView = [&](const void* data, size_t size) {
    while (bin.size() % 4) bin.push_back(0);
    views.push_back(Json{{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", size}});
    const uint8_t* p = static_cast<const uint8_t*>(data);
    bin.insert(bin.end(), p, p + size);
    return views.size() - 1;
  };
  for (size_t m = 0; m < meshes.size(); ++m) {
    const Mesh& mesh = meshes[m];
    Json lo = Json::array({1e30, 1e30, 1e30}), hi = Json::array({-1e30, -1e30, -1e30});
    for (size_t v = 0; v < mesh.vertexCount(); ++v)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k].get<double>(), double{mesh.positions[3 * v + k]});
        hi[k] = std::max(hi[k].get<double>(), double{mesh.positions[3 * v + k]});
      }
    const size_t pv = addView(mesh.positions.data(), mesh.positions.size() * 4);
    accessors.push_back(Json{{"bufferView", pv}, {"componentType", 5126}, {"count", mesh.vertexCount()},
                             {"type", "VEC3"}, {"min", lo}, {"max", hi}});
    Json primitive = {{"attributes", {{"POSITION", accessors.size() - 1}}}};
    if (m == 1) {
      primitive["mode"] = 0;  // points pass through
    } else {
      const size_t iv = addView(mesh.indices.data(), mesh.indices.size() * 4);
      accessors.push_back(Json{{"bufferView", iv}, {"componentType", 5125}, {"count", mesh.indices.size()}, {"type", "SCALAR"}});
      primitive["indices"] = accessors.size() - 1;
    }
    primitives.push_back(primitive);
  }
  asset.json = Json{{"asset", {{"version", "2.0"}}},
                    {"buffers", Json::array({Json{{"byteLength", bin.size()}}})},
                    {"bufferViews", views},
                    {"accessors", accessors},
                    {"meshes", Json::array({Json{{"primitives", primitives}}})},
                    {"nodes", Json::array({Json{{"mesh", 0}}})},
                    {"scenes", Json::array({Json{{"nodes", Json::array({0})}}})},
                    {"scene", 0}};
  return asset;
}

std::vector<Mesh> someMeshes() {
  return {randomIrregular(20000, 1), loopSubdividedIcosahedron(2), torus(60, 40), randomIrregular(45000, 2),
          openGrid(30, 20, 5), loopSubdividedIcosahedron(4), severalComponents()};
}

TEST(ThreadsGltf, GeneratedAssetIsTheSameAtEveryThreadCount) {
  const gltf::Asset asset = assetFromMeshes(someMeshes());
  for (gltf::Codec codec : {gltf::Codec::kWavemesh, gltf::Codec::kDraco}) {
    SCOPED_TRACE(codec == gltf::Codec::kWavemesh ? "wavemesh" : "draco");
    const Encoded one = encodeAssetWith(asset, 1, codec);
    ASSERT_TRUE(one.status.ok()) << one.status.error.text();
    for (int threads : kThreadCounts) expectSame(one, encodeAssetWith(asset, threads, codec), threads);
    expectSame(one, encodeAssetWith(asset, 0, codec), 0);

    gltf::Asset encoded;
    ASSERT_TRUE(gltf::parseAsset(one.bytes.data(), one.bytes.size(), "", &encoded).ok());
    for (int level : {-1, 1}) {
      const Encoded plain = decodeAssetWith(encoded, 1, level);
      ASSERT_TRUE(plain.status.ok()) << plain.status.error.text();
      for (int threads : kThreadCounts) expectSame(plain, decodeAssetWith(encoded, threads, level), threads);
    }
  }
}

// One large primitive: the threads go to its encoder.
TEST(ThreadsGltf, OnePrimitiveAssetIsTheSameAtEveryThreadCount) {
  const gltf::Asset asset = gltf::assetFromMesh(randomIrregular(50000, 9));
  const Encoded one = encodeAssetWith(asset, 1);
  ASSERT_TRUE(one.status.ok()) << one.status.error.text();
  for (int threads : kThreadCounts) expectSame(one, encodeAssetWith(asset, threads), threads);
}

TEST(ThreadsGltf, ProgressIsSerializedAndReachesOne) {
  gltf::Asset asset = assetFromMeshes(someMeshes());
  gltf::EncodeOptions o;
  o.threads = 4;
  std::mutex mutex;
  int inside = 0;
  bool overlapped = false, backwards = false;
  double last = -1;
  o.progress = [&](double f) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      overlapped = overlapped || inside > 0;
      ++inside;
    }
    backwards = backwards || f < last;
    last = f;
    std::lock_guard<std::mutex> lock(mutex);
    --inside;
  };
  ASSERT_TRUE(gltf::encodeAsset(&asset, o).ok());
  EXPECT_FALSE(overlapped);
  EXPECT_FALSE(backwards);
  EXPECT_NEAR(last, 1.0, 1e-9);
}

// The failure reported is the first in primitive order, whichever primitive a thread met
// first: the same status (code, pointer, message) and the same partial report at every count.
TEST(ThreadsGltf, TheFirstFailingPrimitiveIsReportedAtEveryThreadCount) {
  const std::vector<Mesh> meshes = someMeshes();
  {
    SCOPED_TRACE("encode: indices out of range in primitives 3 and 5");
    gltf::Asset asset = assetFromMeshes(meshes);
    for (int p : {3, 5}) {
      const size_t indices = asset.json["meshes"][0]["primitives"][p]["indices"].get<size_t>();
      const size_t view = asset.json["accessors"][indices]["bufferView"].get<size_t>();
      const size_t offset = asset.json["bufferViews"][view]["byteOffset"].get<size_t>();
      const uint32_t bad = 1000000u + static_cast<uint32_t>(p);
      std::memcpy(&asset.buffers[0][offset + 4 * 7], &bad, 4);
    }
    const Encoded one = encodeAssetWith(asset, 1);
    ASSERT_FALSE(one.status.ok());
    EXPECT_EQ(one.status.error.code, "PRIMITIVE_INVALID");
    EXPECT_EQ(one.status.error.pointer.compare(0, 22, "/meshes/0/primitives/3"), 0) << one.status.error.text();
    for (int threads : kThreadCounts) expectSame(one, encodeAssetWith(asset, threads), threads);
  }
  {
    SCOPED_TRACE("encode: a primitive the codec refuses (warning), the others compressed");
    std::vector<Mesh> m = meshes;
    m[4].positions[5] = std::numeric_limits<float>::quiet_NaN();
    const gltf::Asset asset = assetFromMeshes(m);
    const Encoded one = encodeAssetWith(asset, 1);
    ASSERT_TRUE(one.status.ok()) << one.status.error.text();
    EXPECT_NE(one.report.find("warning PRIMITIVE_NOT_COMPRESSED at /meshes/0/primitives/4"), std::string::npos) << one.report;
    for (int threads : kThreadCounts) expectSame(one, encodeAssetWith(asset, threads), threads);
  }

  const Encoded good = encodeAssetWith(assetFromMeshes(meshes), 1);
  ASSERT_TRUE(good.status.ok());
  gltf::Asset encoded;
  ASSERT_TRUE(gltf::parseAsset(good.bytes.data(), good.bytes.size(), "", &encoded).ok());
  auto streamOffset = [&](const gltf::Asset& a, int p) {
    const Json& e = a.json["meshes"][0]["primitives"][p]["extensions"][gltf::kExtensionName];
    return a.json["bufferViews"][e["bufferView"].get<size_t>()].value("byteOffset", size_t{0});
  };
  {
    SCOPED_TRACE("decode: corrupt streams in primitives 2 and 6 (found while decoding)");
    gltf::Asset a = encoded;
    for (int p : {2, 6}) a.buffers[0][streamOffset(a, p) + 40] ^= 0x5A;
    const Encoded one = decodeAssetWith(a, 1);
    ASSERT_FALSE(one.status.ok());
    EXPECT_EQ(one.status.error.code, "STREAM_INVALID");
    EXPECT_EQ(one.status.error.pointer, "/meshes/0/primitives/2/extensions/EXT_wavemesh_compression");
    for (int threads : kThreadCounts) expectSame(one, decodeAssetWith(a, threads), threads);
  }
  {
    // Primitive 3's failure shows only once its stream is decoded (an attribute the stream
    // lacks), primitive 5's while reading (a bad magic): primitive 3 is reported.
    SCOPED_TRACE("decode: a failure after decoding before one found while reading");
    gltf::Asset a = encoded;
    a.json["meshes"][0]["primitives"][3]["extensions"][gltf::kExtensionName]["attributes"]["NORMAL"] = 7;
    a.buffers[0][streamOffset(a, 5)] ^= 0xFF;
    const Encoded one = decodeAssetWith(a, 1);
    ASSERT_FALSE(one.status.ok());
    EXPECT_EQ(one.status.error.code, "STREAM_INVALID");
    EXPECT_EQ(one.status.error.pointer.compare(0, 22, "/meshes/0/primitives/3"), 0) << one.status.error.text();
    for (int threads : kThreadCounts) expectSame(one, decodeAssetWith(a, threads), threads);
  }
}

TEST(ThreadsGltf, CorpusAssetsAreTheSameAtOneAndTwoThreads) {
  REQUIRE_CORPUS_OR_SKIP();
  const std::vector<std::string> assets = corpusAssets();
  ASSERT_FALSE(assets.empty()) << "no .gltf/.glb under " << corpusDir() << "/gltf";
  for (const std::string& path : assets) {
    SCOPED_TRACE(path);
    gltf::Asset asset;
    const gltf::Status read = gltf::readAsset(path, &asset);
    ASSERT_TRUE(read.ok()) << read.error.text();
    const Encoded one = encodeAssetWith(asset, 1);
    ASSERT_TRUE(one.status.ok()) << one.status.error.text();
    expectSame(one, encodeAssetWith(asset, 2), 2);

    gltf::Asset encoded;
    ASSERT_TRUE(gltf::parseAsset(one.bytes.data(), one.bytes.size(), "", &encoded).ok());
    const Encoded plain = decodeAssetWith(encoded, 1);
    ASSERT_TRUE(plain.status.ok()) << plain.status.error.text();
    expectSame(plain, decodeAssetWith(encoded, 2), 2);
    // Inputs that are compressed already (Draco) are decoded primitive by primitive too.
    expectSame(decodeAssetWith(asset, 1), decodeAssetWith(asset, 2), 2);
  }
}

// ---- gltf-transcode --threads -----------------------------------------------------------

#ifdef WAVEMESH_TRANSCODE_PATH
std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// gltf-transcode with `args` (output to /dev/null); its exit status, -1 if it did not exit.
int transcode(const std::vector<std::string>& args) {
  std::string cmd = std::string("'") + WAVEMESH_TRANSCODE_PATH + "'";
  for (const std::string& a : args) cmd += " '" + a + "'";
  cmd += " >/dev/null 2>&1 </dev/null";
  const int status = std::system(cmd.c_str());
  return status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(ThreadsTranscode, ThreadsFlagGivesTheSameFiles) {
  TempDir dir("wavemesh-threads");
  ASSERT_FALSE(dir.path().empty());
  const std::string asset = std::string(WAVEMESH_SAMPLES_DIR) + "/gltf/mixed-modes.gltf";
  const std::string mesh = std::string(WAVEMESH_SAMPLES_DIR) + "/bumpy-sphere.obj";
  std::string glb, wmz;
  for (const char* threads : {"1", "2", "0"}) {
    SCOPED_TRACE(threads);
    const std::string out = dir.file(std::string("out-") + threads + ".glb");
    ASSERT_EQ(transcode({"encode", asset, out, "--threads", threads, "--quiet"}), 0);
    if (glb.empty()) glb = readFile(out);
    EXPECT_TRUE(readFile(out) == glb);
    const std::string stream = dir.file(std::string("out-") + threads + ".wmz");
    ASSERT_EQ(transcode({"encode", mesh, stream, "--threads", threads}), 0);
    if (wmz.empty()) wmz = readFile(stream);
    EXPECT_TRUE(readFile(stream) == wmz);
    const std::string plain = dir.file(std::string("plain-") + threads + ".glb");
    ASSERT_EQ(transcode({"decode", out, plain, "--threads", threads}), 0);
    EXPECT_TRUE(readFile(plain) == readFile(dir.file("plain-1.glb")));
  }
  EXPECT_FALSE(glb.empty());
  EXPECT_EQ(transcode({"encode", asset, dir.file("x.glb"), "--threads", "-1"}), 2);
  EXPECT_EQ(transcode({"encode", asset, dir.file("x.glb"), "--threads", "two"}), 2);
  EXPECT_FALSE(fs::exists(dir.file("x.glb")));
  // Batch mode: two jobs (one thread each), the files of the single-file runs.
  ASSERT_EQ(transcode({"encode", asset, mesh, "--out-dir", dir.file("batch"), "--jobs", "2", "--quiet"}), 0);
  EXPECT_TRUE(readFile(dir.file("batch/mixed-modes.gltf")).size() > 0);
  ASSERT_EQ(transcode({"encode", asset, dir.file("single.gltf"), "--threads", "2"}), 0);
  EXPECT_EQ(readFile(dir.file("batch/mixed-modes.bin")), readFile(dir.file("single.bin")));
}
#endif

}  // namespace

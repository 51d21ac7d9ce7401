// wavemesh_gltf on broken and unusual input: every failure is a Status with a stable code,
// nothing crashes, and a failed write leaves no file behind. Assets are built here in
// memory; files go to temporary folders only.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "corpus_location.h"
#include "gltf_test_util.h"
#include "wavemesh/gltf.h"

namespace {

namespace fs = std::filesystem;
namespace gltf = wavemesh::gltf;
using gltf::Json;

using wavemesh_test::TempDir;

// A tetrahedron as one primitive, positions then uint16 indices in one buffer.
gltf::Asset tetrahedron() {
  wavemesh::Mesh mesh;
  mesh.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  mesh.indices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  return gltf::assetFromMesh(mesh);
}

std::string code(const gltf::Status& s) { return s.error.code; }

gltf::Status parseText(const std::string& text, gltf::Asset* asset, const std::string& dir = "") {
  return gltf::parseAsset(reinterpret_cast<const uint8_t*>(text.data()), text.size(), dir, asset);
}

// libdraco 1.5.5's encoder reads out of bounds on a NaN or infinite float, or on a range that
// overflows a float (a finding of fuzz_gltf_encode): with --codec draco such a primitive is
// left as it came, with a warning naming the attribute, and nothing crashes. (POSITION is
// checked before any codec sees it; a colour is not.)
TEST(GltfErrors, DracoIsNotGivenWhatItCannotQuantize) {
  for (int kase = 0; kase < 3; ++kase) {
    SCOPED_TRACE("case " + std::to_string(kase));
    gltf::Asset a = tetrahedron();
    std::vector<float> colour(12, 0.5f);
    if (kase == 0) colour[4] = std::nanf("");
    if (kase == 1) colour[4] = -std::numeric_limits<float>::infinity();
    if (kase == 2) colour[0] = -3e38f, colour[3] = 3e38f;  // a range of 6e38
    std::vector<uint8_t>& buffer = a.buffers[0];
    const size_t offset = buffer.size();
    buffer.resize(offset + 48);
    std::memcpy(buffer.data() + offset, colour.data(), 48);
    a.json["buffers"][0]["byteLength"] = buffer.size();
    a.json["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", 48}});
    a.json["accessors"].push_back({{"bufferView", a.json["bufferViews"].size() - 1}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}});
    a.json["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = a.json["accessors"].size() - 1;
    gltf::EncodeOptions o;
    o.codec = gltf::Codec::kDraco;
    gltf::Report report;
    ASSERT_TRUE(gltf::encodeAsset(&a, o, &report).ok());
    ASSERT_EQ(report.primitives.size(), 1u);
    EXPECT_EQ(report.primitives[0].action, "uncompressed");
    bool warned = false;
    for (const gltf::Issue& w : report.warnings)
      warned = warned || (w.code == "PRIMITIVE_NOT_COMPRESSED" && w.message.find("COLOR_0") != std::string::npos &&
                          w.message.find("Draco cannot") != std::string::npos);
    EXPECT_TRUE(warned) << (report.warnings.empty() ? std::string("no warning") : report.warnings[0].text());
    EXPECT_FALSE(a.json["meshes"][0]["primitives"][0].contains("extensions"));
  }
}

TEST(GltfErrors, BrokenJson) {
  gltf::Asset a;
  gltf::Status s = parseText("{\"asset\": {\"version\": \"2.0\"", &a);
  EXPECT_EQ(code(s), "INVALID_JSON");
  EXPECT_FALSE(s.error.message.empty());
  EXPECT_EQ(code(parseText("[1, 2]", &a)), "INVALID_JSON");
  EXPECT_EQ(code(parseText("{\"asset\": {\"version\": \"1.0\"}}", &a)), "INVALID_JSON");
  EXPECT_EQ(code(parseText("", &a)), "INVALID_JSON");
  EXPECT_TRUE(parseText("{\"asset\": {\"version\": \"2.0\"}}", &a).ok());
}

TEST(GltfErrors, MissingAndShortBuffers) {
  TempDir dir("wavemesh-gltf-err");
  gltf::Asset a;
  gltf::Status s = parseText(R"({"asset":{"version":"2.0"},"buffers":[{"uri":"nowhere.bin","byteLength":4}]})", &a, dir.file(""));
  EXPECT_EQ(code(s), "BUFFER_MISSING");
  EXPECT_NE(s.error.message.find("nowhere.bin"), std::string::npos);
  EXPECT_EQ(s.error.pointer, "/buffers/0");
  s = parseText(R"({"asset":{"version":"2.0"},"buffers":[{"uri":"data:application/octet-stream;base64,AAAA","byteLength":4}]})", &a);
  EXPECT_EQ(code(s), "BUFFER_MISSING");  // 3 bytes
  s = parseText(R"({"asset":{"version":"2.0"},"buffers":[{"uri":"data:application/octet-stream;base64,AAAAAA==","byteLength":4}]})", &a);
  EXPECT_TRUE(s.ok()) << s.error.text();
  s = parseText(R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":4}]})", &a);
  EXPECT_EQ(code(s), "BUFFER_MISSING");
  s = parseText(R"({"asset":{"version":"2.0"},"buffers":[{"uri":"https://example.com/a.bin","byteLength":4}]})", &a);
  EXPECT_EQ(code(s), "BUFFER_MISSING");
}

TEST(GltfErrors, BadBufferViewsAndAccessors) {
  gltf::Asset good = tetrahedron();
  {
    gltf::Asset a = good;
    a.json["bufferViews"][0]["byteLength"] = 4096;
    const gltf::Status s = gltf::encodeAsset(&a, {});
    EXPECT_EQ(code(s), "BUFFER_VIEW_INVALID");
    EXPECT_EQ(s.error.pointer, "/bufferViews/0");
  }
  {
    gltf::Asset a = good;
    a.json["accessors"][0]["count"] = 1000;
    EXPECT_EQ(code(gltf::encodeAsset(&a, {})), "ACCESSOR_INVALID");
  }
  {
    gltf::Asset a = good;
    a.json["accessors"][0]["type"] = "VEC5";
    EXPECT_EQ(code(gltf::encodeAsset(&a, {})), "ACCESSOR_INVALID");
  }
  {
    gltf::Asset a = good;
    a.json["accessors"][1]["bufferView"] = 7;
    EXPECT_EQ(code(gltf::encodeAsset(&a, {})), "ACCESSOR_INVALID");
  }
  {
    gltf::Asset a = good;
    a.json["meshes"][0]["primitives"][0]["indices"] = 9;
    EXPECT_EQ(code(gltf::encodeAsset(&a, {})), "ACCESSOR_INVALID");
  }
  {
    // An index beyond the vertices.
    gltf::Asset a = good;
    const size_t offset = a.json["bufferViews"][1]["byteOffset"].get<size_t>();
    a.buffers[0][offset] = 200;
    const gltf::Status s = gltf::encodeAsset(&a, {});
    EXPECT_EQ(code(s), "PRIMITIVE_INVALID");
    EXPECT_EQ(s.error.pointer, "/meshes/0/primitives/0");
  }
  {
    // A failed encode leaves the asset as it was.
    gltf::Asset a = good;
    a.json["accessors"][0]["count"] = 1000;
    const Json before = a.json;
    EXPECT_FALSE(gltf::encodeAsset(&a, {}).ok());
    EXPECT_EQ(a.json, before);
  }
}

TEST(GltfErrors, Unsupported) {
  gltf::Asset a;
  EXPECT_EQ(code(parseText(R"({"asset":{"version":"2.0"},"extensionsUsed":["EXT_meshopt_compression"],
                                "extensionsRequired":["EXT_meshopt_compression"]})", &a)),
            "UNSUPPORTED_FEATURE");
  gltf::Asset t = tetrahedron();
  gltf::EncodeOptions o;
  o.position_bits = 30;
  EXPECT_EQ(code(gltf::encodeAsset(&t, o)), "INVALID_ARGUMENT");
}

TEST(GltfErrors, GlbFraming) {
  std::vector<uint8_t> glb;
  ASSERT_TRUE(gltf::serializeGlb(tetrahedron(), &glb).ok());
  gltf::Asset a;
  ASSERT_TRUE(gltf::parseAsset(glb.data(), glb.size(), "", &a).ok());
  for (size_t cut : {size_t{4}, size_t{12}, size_t{19}, glb.size() / 2, glb.size() - 1}) {
    SCOPED_TRACE(cut);
    const gltf::Status s = gltf::parseAsset(glb.data(), cut, "", &a);
    EXPECT_EQ(code(s), "INVALID_GLB");
  }
  std::vector<uint8_t> longer = glb;
  longer.push_back(0);
  EXPECT_EQ(code(gltf::parseAsset(longer.data(), longer.size(), "", &a)), "INVALID_GLB");
  std::vector<uint8_t> version = glb;
  version[4] = 1;
  EXPECT_EQ(code(gltf::parseAsset(version.data(), version.size(), "", &a)), "INVALID_GLB");
  // Every truncation and a flipped byte anywhere: a Status, never a crash.
  for (size_t cut = 0; cut < glb.size(); ++cut) gltf::parseAsset(glb.data(), cut, "", &a);
  for (size_t i = 0; i < glb.size(); i += 7) {
    std::vector<uint8_t> bad = glb;
    bad[i] ^= 0x5A;
    if (gltf::parseAsset(bad.data(), bad.size(), "", &a).ok()) {
      gltf::Asset copy = a;
      gltf::encodeAsset(&copy, {});
      gltf::decodeAsset(&a);
    }
  }
}

TEST(GltfErrors, CorruptStream) {
  gltf::Asset a = tetrahedron();
  ASSERT_TRUE(gltf::encodeAsset(&a, {}).ok());
  const Json& e = a.json["meshes"][0]["primitives"][0]["extensions"][gltf::kExtensionName];
  const Json& view = a.json["bufferViews"][e["bufferView"].get<size_t>()];
  const size_t offset = view.value("byteOffset", size_t{0});
  {
    gltf::Asset b = a;
    b.buffers[0][offset] ^= 0xFF;  // magic
    const gltf::Status s = gltf::decodeAsset(&b);
    EXPECT_EQ(code(s), "STREAM_INVALID");
    EXPECT_EQ(s.error.pointer, "/meshes/0/primitives/0/extensions/EXT_wavemesh_compression");
  }
  {
    gltf::Asset b = a;
    b.json["meshes"][0]["primitives"][0]["extensions"][gltf::kExtensionName]["levels"][0]["byteLength"] = 1;
    EXPECT_EQ(code(gltf::decodeAsset(&b)), "STREAM_INVALID");
  }
  {
    gltf::Asset b = a;
    b.json["meshes"][0]["primitives"][0]["extensions"][gltf::kExtensionName]["attributes"]["NORMAL"] = 7;
    EXPECT_EQ(code(gltf::decodeAsset(&b)), "STREAM_INVALID");  // the stream has no attribute 7
  }
  {
    gltf::Asset b = a;
    b.json["meshes"][0]["primitives"][0]["extensions"][gltf::kExtensionName]["attributes"]["POSITION"] = 3;
    EXPECT_EQ(code(gltf::decodeAsset(&b)), "PRIMITIVE_INVALID");
  }
  // Every byte of the stream is under a check (the header's or its chunk's CRC-32C).
  for (size_t i = 0; i < view["byteLength"].get<size_t>(); ++i) {
    gltf::Asset b = a;
    b.buffers[0][offset + i] ^= 0x21;
    EXPECT_EQ(code(gltf::decodeAsset(&b)), "STREAM_INVALID") << "byte " << i;
  }
}

// A KHR_draco_mesh_compression stream's header is read before libdraco sees it: counts that
// disagree with the primitive's accessors, or that no bytes could hold, are refused by name
// and at once. `stream` points at the stream's first byte in buffer 0.
struct DracoAsset {
  gltf::Asset asset;
  size_t stream = 0, bytes = 0;
};

DracoAsset dracoTetrahedron() {
  DracoAsset d;
  d.asset = tetrahedron();
  gltf::EncodeOptions o;
  o.codec = gltf::Codec::kDraco;
  o.keep_smaller_draco = false;
  EXPECT_TRUE(gltf::encodeAsset(&d.asset, o).ok());
  const Json& e = d.asset.json["meshes"][0]["primitives"][0]["extensions"][gltf::kDracoExtensionName];
  const Json& view = d.asset.json["bufferViews"][e["bufferView"].get<size_t>()];
  d.stream = view.value("byteOffset", size_t{0});
  d.bytes = view["byteLength"].get<size_t>();
  return d;
}

// Decodes, expecting STREAM_INVALID with `words` in the message, quickly.
void expectRefused(gltf::Asset a, const std::string& words) {
  const auto start = std::chrono::steady_clock::now();
  const gltf::Status s = gltf::decodeAsset(&a);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(code(s), "STREAM_INVALID") << s.error.text();
  EXPECT_EQ(s.error.pointer, "/meshes/0/primitives/0/extensions/KHR_draco_mesh_compression");
  EXPECT_NE(s.error.message.find(words), std::string::npos) << s.error.text();
  EXPECT_LT(seconds, 2.0);
}

TEST(GltfErrors, DracoHeaderCountsAgainstTheAccessors) {
  DracoAsset d = dracoTetrahedron();
  std::vector<uint8_t>& buffer = d.asset.buffers[0];
  ASSERT_GE(d.bytes, 20u);
  ASSERT_EQ(std::memcmp(&buffer[d.stream], "DRACO", 5), 0);
  ASSERT_EQ(buffer[d.stream + 8], 1);  // edgebreaker: traversal type, then the vertex and face counts
  {
    gltf::Asset ok = d.asset;
    ASSERT_TRUE(gltf::decodeAsset(&ok).ok());
  }
  const size_t vertices = d.stream + 12;
  ASSERT_LT(buffer[vertices], 0x7F);  // a one-byte varint
  {
    gltf::Asset a = d.asset;  // one connectivity vertex more than the accessors' elements
    const size_t position = a.json["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<size_t>();
    a.buffers[0][vertices] = static_cast<uint8_t>(a.json["accessors"][position]["count"].get<int>() + 1);
    expectRefused(a, "the attribute accessors");
  }
  {
    gltf::Asset a = d.asset;  // the index accessor disagrees with the faces
    const size_t indices = a.json["meshes"][0]["primitives"][0]["indices"].get<size_t>();
    a.json["accessors"][indices]["count"] = 9;
    expectRefused(a, "index accessor 9 indices");
  }
  {
    gltf::Asset a = d.asset;  // 2^28 - 1 vertices and faces in a few dozen bytes
    std::vector<uint8_t> stream(buffer.begin() + static_cast<std::ptrdiff_t>(d.stream),
                                buffer.begin() + static_cast<std::ptrdiff_t>(d.stream + d.bytes));
    const uint8_t huge[] = {0xFF, 0xFF, 0xFF, 0x7F};
    stream.erase(stream.begin() + 12, stream.begin() + 14);  // the two one-byte counts
    stream.insert(stream.begin() + 12, std::begin(huge), std::end(huge));
    stream.insert(stream.begin() + 16, std::begin(huge), std::end(huge));
    stream[21] = 0xFF, stream[22] = 0xFF, stream[23] = 0xFF, stream[24] = 0x7F;  // symbols: the same
    std::copy(stream.begin(), stream.begin() + 25, a.buffers[0].begin() + static_cast<std::ptrdiff_t>(d.stream));
    expectRefused(a, "more than the bytes can hold");
  }
  {
    gltf::Asset a = d.asset;
    a.buffers[0][d.stream + 5] = 3;  // version 3.2, newer than libdraco reads (older ones go to it unchecked)
    expectRefused(a, "version 3.2 is not supported");
    gltf::Asset b = d.asset;
    b.buffers[0][d.stream + 7] = 0;  // a point cloud
    expectRefused(b, "point cloud");
    gltf::Asset c = d.asset;
    c.buffers[0][d.stream] = 'd';
    expectRefused(c, "DRACO magic");
  }
  // Every truncation of the header: refused, never a crash.
  for (size_t cut = 1; cut < 24; ++cut) {  // (a bufferView of 0 bytes is refused before)
    gltf::Asset a = d.asset;
    const size_t view = a.json["meshes"][0]["primitives"][0]["extensions"][gltf::kDracoExtensionName]["bufferView"].get<size_t>();
    a.json["bufferViews"][view]["byteLength"] = cut;
    EXPECT_EQ(code(gltf::decodeAsset(&a)), "STREAM_INVALID") << cut;
  }
}

// The corpus's sequential-connectivity stream (Box_Draco.glb: num_faces, num_points as
// varints after the header) claiming more points than its accessors.
TEST(GltfErrors, DracoSequentialPointsAgainstTheAccessors) {
  const std::string path = wavemesh_test::corpusDir() + "/gltf/Box/Box_Draco.glb";
  if (!fs::exists(path)) {
    if (wavemesh_test::corpusRequired()) FAIL() << "corpus asset not found: " << path;
    GTEST_SKIP() << "corpus asset not found: " << path << " (set WAVEMESH_CORPUS to the corpus folder); skipped";
  }
  gltf::Asset a;
  ASSERT_TRUE(gltf::readAsset(path, &a).ok());
  const Json& e = a.json["meshes"][0]["primitives"][0]["extensions"][gltf::kDracoExtensionName];
  const size_t offset = a.json["bufferViews"][e["bufferView"].get<size_t>()].value("byteOffset", size_t{0});
  ASSERT_EQ(a.buffers[0][offset + 8], 0);  // sequential
  ASSERT_EQ(a.buffers[0][offset + 12], 24);
  {
    gltf::Asset ok = a;
    ASSERT_TRUE(gltf::decodeAsset(&ok).ok());
  }
  a.buffers[0][offset + 12] = 100;
  expectRefused(a, "100 points (12 faces), the attribute accessors 24 elements");
}

TEST(GltfErrors, LevelBeyondTheStream) {
  gltf::Asset a = tetrahedron();
  ASSERT_TRUE(gltf::encodeAsset(&a, {}).ok());
  gltf::DecodeOptions o;
  o.level = 50;
  gltf::Report report;
  ASSERT_TRUE(gltf::decodeAsset(&a, o, &report).ok());
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_EQ(report.warnings[0].code, "LEVEL_CLAMPED");
}

TEST(GltfErrors, WritesAreAllOrNothing) {
  TempDir dir("wavemesh-gltf-err");
  gltf::Asset a = tetrahedron();
  ASSERT_TRUE(gltf::encodeAsset(&a, {}).ok());
  // Unknown output extension, missing folder: nothing written.
  EXPECT_EQ(code(gltf::writeAsset(a, dir.file("out.obj"))), "INVALID_ARGUMENT");
  EXPECT_EQ(code(gltf::writeAsset(a, dir.file("missing/out.gltf"))), "IO_ERROR");
  EXPECT_EQ(dir.entries(), 0u);
  // An existing file survives a failed write over it.
  {
    std::ofstream(dir.file("keep.gltf")) << "old";
  }
  gltf::Asset broken = a;
  broken.buffers.clear();  // buffers disagree with the JSON
  EXPECT_FALSE(gltf::writeAsset(broken, dir.file("keep.gltf")).ok());
  std::ifstream in(dir.file("keep.gltf"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "old");
  EXPECT_EQ(dir.entries(), 1u);
  // A good write: .gltf plus its .bin, nothing else.
  std::vector<std::string> written;
  ASSERT_TRUE(gltf::writeAsset(a, dir.file("good.gltf"), &written).ok());
  EXPECT_EQ(written.size(), 2u);
  EXPECT_EQ(dir.entries(), 3u);
}

// A POSITION accessor shared by a triangle primitive and a points primitive: the points
// keep their data; an accessor used by an animation is not touched either.
TEST(GltfErrors, SharedAccessorsKeepTheirOtherUsers) {
  gltf::Asset a = tetrahedron();
  Json& meshes = a.json["meshes"];
  meshes[0]["primitives"].push_back(Json{{"attributes", {{"POSITION", 0}}}, {"mode", 0}});
  gltf::Report report;
  ASSERT_TRUE(gltf::encodeAsset(&a, {}, &report).ok());
  const Json& points = a.json["meshes"][0]["primitives"][1];
  const Json& triangles = a.json["meshes"][0]["primitives"][0];
  EXPECT_TRUE(a.json["accessors"][points["attributes"]["POSITION"].get<size_t>()].contains("bufferView"));
  EXPECT_FALSE(a.json["accessors"][triangles["attributes"]["POSITION"].get<size_t>()].contains("bufferView"));
  gltf::Asset back = a;
  ASSERT_TRUE(gltf::decodeAsset(&back).ok());
  EXPECT_EQ(back.json["accessors"][back.json["meshes"][0]["primitives"][1]["attributes"]["POSITION"].get<size_t>()]["count"], 4);
}

}  // namespace

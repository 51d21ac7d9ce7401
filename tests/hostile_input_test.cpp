// Hostile input (issue 15): documents nested deep enough to overflow a recursive walk, buffer
// URIs leading out of the asset's folder, outputs that would overwrite the input, impossible
// accessor counts, and the findings of the fuzz targets of tests/fuzz/. The library calls are
// checked directly, and gltf-transcode (built beside the tests) for its exit status. Files go
// to temporary folders only.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "gltf_test_util.h"
#include "mesh_io.h"
#include "wavemesh/gltf.h"

namespace {

namespace fs = std::filesystem;
namespace gltf = wavemesh::gltf;
using gltf::Json;
using wavemesh_test::TempDir;

gltf::Status parseText(const std::string& text, gltf::Asset* asset, const std::string& dir = "",
                       const gltf::ReadOptions& options = gltf::ReadOptions()) {
  return gltf::parseAsset(reinterpret_cast<const uint8_t*>(text.data()), text.size(), dir, asset, options);
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A .gltf document whose "extras" hold `depth` arrays inside each other (the root object
// and "extras" make the document depth + 1 deep).
std::string nestedExtras(size_t depth) {
  return "{\"asset\":{\"version\":\"2.0\"},\"extras\":" + std::string(depth, '[') + std::string(depth, ']') + "}";
}

gltf::Asset tetrahedron() {
  wavemesh::Mesh mesh;
  mesh.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  mesh.indices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  return gltf::assetFromMesh(mesh);
}

// Runs gltf-transcode with `args` (a shell fragment, output to `log`); its exit status, or -1.
int runTranscoder(const std::string& args, const std::string& log) {
  const std::string command = std::string("'") + WAVEMESH_TRANSCODE_PATH + "' " + args + " >'" + log + "' 2>&1";
  const int status = std::system(command.c_str());
  if (status == -1 || !WIFEXITED(status)) return -1;  // a crash (SIGSEGV...) is not an exit
  return WEXITSTATUS(status);
}

// ---- Depth --------------------------------------------------------------------------------

TEST(HostileInput, DeeplyNestedExtrasAreRefusedAtParseTime) {
  gltf::Asset a;
  const gltf::Status s = parseText(nestedExtras(200000), &a);
  EXPECT_EQ(s.error.code, "INVALID_JSON");
  EXPECT_NE(s.error.message.find("nesting deeper than " + std::to_string(gltf::kMaxJsonDepth)), std::string::npos)
      << s.error.text();
}

TEST(HostileInput, NestingUpToTheLimitIsAccepted) {
  gltf::Asset a;
  EXPECT_TRUE(parseText(nestedExtras(gltf::kMaxJsonDepth - 1), &a).ok());
  EXPECT_EQ(parseText(nestedExtras(gltf::kMaxJsonDepth), &a).error.code, "INVALID_JSON");
  // Brackets inside strings (escaped quotes included) are not nesting.
  const std::string brackets(100000, '[');
  EXPECT_TRUE(parseText("{\"asset\":{\"version\":\"2.0\"},\"extras\":\"\\\"" + brackets + "\"}", &a).ok());
}

// An asset at the depth limit, with the depth inside an extension object and in an unknown
// member, goes through encodeAsset, writeAsset and back without trouble.
TEST(HostileInput, DeepExtensionsSurviveEncodeAndWrite) {
  TempDir dir("wavemesh-hostile");
  gltf::Asset a = tetrahedron();
  const int depth = (gltf::kMaxJsonDepth - 8) / 2;  // an object and an array per step
  Json deep = Json::object();
  for (int i = 0; i < depth; ++i) deep = Json{{"bufferView", 12345}, {"inner", Json::array({std::move(deep)})}};
  a.json["meshes"][0]["extensions"]["EXT_unknown"] = deep;
  a.json["unknownMember"] = deep;
  std::vector<uint8_t> glb;
  ASSERT_TRUE(gltf::serializeGlb(a, &glb).ok());
  gltf::Asset b;
  const gltf::Status parsed = gltf::parseAsset(glb.data(), glb.size(), "", &b);
  ASSERT_TRUE(parsed.ok()) << parsed.error.text();
  const gltf::Status encoded = gltf::encodeAsset(&b, {});
  ASSERT_TRUE(encoded.ok()) << encoded.error.text();
  ASSERT_TRUE(gltf::writeAsset(b, dir.file("deep.gltf")).ok());
  gltf::Asset c;
  const gltf::Status reread = gltf::readAsset(dir.file("deep.gltf"), &c);
  ASSERT_TRUE(reread.ok()) << reread.error.text();
  EXPECT_EQ(c.json["unknownMember"], a.json["unknownMember"]);
  ASSERT_TRUE(gltf::decodeAsset(&c).ok());
}

TEST(HostileInput, TranscoderRefusesDeepNestingWithExitOne) {
  TempDir dir("wavemesh-hostile");
  writeText(dir.file("deep.gltf"), nestedExtras(200000));
  for (const std::string verb : {"encode", "info", "decode", "compare"}) {
    const std::string out = verb == "encode" || verb == "decode" ? " '" + dir.file("out.glb") + "'" : "";
    EXPECT_EQ(runTranscoder(verb + " '" + dir.file("deep.gltf") + "'" + out, dir.file("log")), 1) << verb;
    EXPECT_NE(readText(dir.file("log")).find("INVALID_JSON"), std::string::npos) << readText(dir.file("log"));
    EXPECT_NE(readText(dir.file("log")).find("nesting deeper than"), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(dir.file("out.glb")));
}

// ---- URIs confined to the asset's folder --------------------------------------------------

// root/asset/t.gltf + t.bin (a tetrahedron), root/outside.bin (a copy of t.bin).
struct Folders {
  TempDir root{"wavemesh-hostile"};
  std::string asset = root.file("asset");
  std::string outside = root.file("outside.bin");
  Json json;

  Folders() {
    fs::create_directory(asset);
    EXPECT_TRUE(gltf::writeAsset(tetrahedron(), asset + "/t.gltf").ok());
    fs::copy_file(asset + "/t.bin", outside);
    json = Json::parse(readText(asset + "/t.gltf"));
  }
  // Writes asset/NAME.gltf with buffer 0's uri set to `uri`; returns its path.
  std::string withUri(const std::string& uri, const std::string& name = "u") {
    Json j = json;
    j["buffers"][0]["uri"] = uri;
    const std::string path = asset + "/" + name + ".gltf";
    writeText(path, j.dump());
    return path;
  }
};

gltf::Status readWith(const std::string& path, bool allow) {
  gltf::Asset a;
  gltf::ReadOptions options;
  options.allow_external_uris = allow;
  return gltf::readAsset(path, &a, options);
}

TEST(HostileInput, UrisLeadingOutOfTheFolderAreRefused) {
  Folders f;
  const std::string passwd = "../../../../../../../../../../etc/passwd";
  const std::string absolute = fs::absolute(f.outside).string();
  struct Case {
    std::string uri;
    bool legitimate;  // reads an existing file when allowed
  };
  const std::vector<Case> cases = {
      {passwd, false},
      {"../outside.bin", true},
      {"%2e%2e/outside.bin", true},
      {"sub/../../outside.bin", true},
      {absolute, true},
      {"file://" + absolute, true},
      {"file://localhost" + absolute, true},
      {"FILE:" + absolute, true},
      {"file:///etc/passwd", false},
  };
  for (const Case& c : cases) {
    const gltf::Status s = readWith(f.withUri(c.uri), false);
    EXPECT_EQ(s.error.code, "URI_OUTSIDE_ASSET") << c.uri << ": " << s.error.text();
    EXPECT_EQ(s.error.pointer, "/buffers/0/uri") << c.uri;
    EXPECT_NE(s.error.message.find("'" + c.uri + "'"), std::string::npos) << s.error.message;
    if (c.legitimate) {
      const gltf::Status allowed = readWith(f.withUri(c.uri), true);
      EXPECT_TRUE(allowed.ok()) << c.uri << ": " << allowed.error.text();
    }
  }
  // Other schemes are never read, allowed or not.
  for (bool allow : {false, true}) {
    EXPECT_EQ(readWith(f.withUri("https://example.com/t.bin"), allow).error.code, "BUFFER_MISSING");
    EXPECT_EQ(readWith(f.withUri("file://example.com" + absolute), allow).error.code,
              allow ? "BUFFER_MISSING" : "URI_OUTSIDE_ASSET");
  }
}

TEST(HostileInput, UrisInsideTheFolderStillWork) {
  Folders f;
  fs::create_directory(f.asset + "/sub");
  fs::copy_file(f.asset + "/t.bin", f.asset + "/sub/x y.bin");
  for (const std::string uri : {"t.bin", "./t.bin", "sub/../t.bin", "sub/x%20y.bin", "sub/./x%20y.bin"}) {
    const gltf::Status s = readWith(f.withUri(uri), false);
    EXPECT_TRUE(s.ok()) << uri << ": " << s.error.text();
  }
  // A symlink that stays inside the folder is fine.
  fs::create_symlink("t.bin", f.asset + "/inside-link.bin");
  EXPECT_TRUE(readWith(f.withUri("inside-link.bin"), false).ok());
  // Data URIs: the tetrahedron's buffer inline.
  std::vector<uint8_t> glb;
  gltf::Asset t = tetrahedron();
  std::string b64;
  {
    static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const std::vector<uint8_t>& d = t.buffers[0];
    for (size_t i = 0; i < d.size(); i += 3) {
      uint32_t v = uint32_t{d[i]} << 16 | (i + 1 < d.size() ? uint32_t{d[i + 1]} << 8 : 0) | (i + 2 < d.size() ? d[i + 2] : 0);
      b64 += k[v >> 18 & 63];
      b64 += k[v >> 12 & 63];
      b64 += i + 1 < d.size() ? k[v >> 6 & 63] : '=';
      b64 += i + 2 < d.size() ? k[v & 63] : '=';
    }
  }
  EXPECT_TRUE(readWith(f.withUri("data:application/octet-stream;base64," + b64), false).ok());
  // The asset read through a symlinked folder: the folder is where the file is.
  fs::create_directory_symlink(f.asset, f.root.file("alias"));
  EXPECT_TRUE(readWith(f.root.file("alias/t.gltf"), false).ok());
}

TEST(HostileInput, SymlinkLeadingOutIsRefused) {
  Folders f;
  fs::create_symlink("../outside.bin", f.asset + "/link.bin");
  fs::create_directory_symlink(f.root.path(), f.asset + "/up");
  for (const std::string uri : {"link.bin", "up/outside.bin"}) {
    const gltf::Status s = readWith(f.withUri(uri), false);
    EXPECT_EQ(s.error.code, "URI_OUTSIDE_ASSET") << uri;
    EXPECT_NE(s.error.message.find("symbolic link"), std::string::npos) << s.error.message;
    EXPECT_TRUE(readWith(f.withUri(uri), true).ok()) << uri;
  }
}

TEST(HostileInput, ParseAssetConfinesToBaseDir) {
  Folders f;
  Json j = f.json;
  j["buffers"][0]["uri"] = "../outside.bin";
  gltf::Asset a;
  EXPECT_EQ(parseText(j.dump(), &a, f.asset).error.code, "URI_OUTSIDE_ASSET");
  gltf::ReadOptions allow;
  allow.allow_external_uris = true;
  EXPECT_TRUE(parseText(j.dump(), &a, f.asset, allow).ok());
  // An empty base_dir is the current directory, and ".." still leaves it.
  EXPECT_EQ(parseText(j.dump(), &a, "").error.code, "URI_OUTSIDE_ASSET");
}

TEST(HostileInput, TranscoderConfinesUrisUnlessAllowed) {
  Folders f;
  const std::string path = f.withUri("../outside.bin");
  const std::string log = f.root.file("log");
  EXPECT_EQ(runTranscoder("info '" + path + "'", log), 1);
  EXPECT_NE(readText(log).find("URI_OUTSIDE_ASSET"), std::string::npos) << readText(log);
  EXPECT_NE(readText(log).find("../outside.bin"), std::string::npos);
  EXPECT_EQ(runTranscoder("encode '" + path + "' '" + f.root.file("o.glb") + "'", log), 1);
  EXPECT_FALSE(fs::exists(f.root.file("o.glb")));
  EXPECT_EQ(runTranscoder("info --allow-external-uris '" + path + "'", log), 0) << readText(log);
  EXPECT_EQ(runTranscoder("encode '" + path + "' '" + f.root.file("o.glb") + "' --allow-external-uris", log), 0) << readText(log);
  EXPECT_TRUE(fs::exists(f.root.file("o.glb")));
  EXPECT_EQ(runTranscoder("decode --allow-external-uris '" + path + "' '" + f.root.file("d.glb") + "'", log), 0) << readText(log);
  EXPECT_EQ(runTranscoder("compare --allow-external-uris '" + path + "'", log), 0) << readText(log);
}

// ---- Outputs over inputs ------------------------------------------------------------------

TEST(HostileInput, WriteAssetRefusesToOverwriteItsSources) {
  Folders f;
  const std::string gltfPath = f.asset + "/t.gltf";
  const std::string before = readText(gltfPath), binBefore = readText(f.asset + "/t.bin");
  gltf::Asset a;
  ASSERT_TRUE(gltf::readAsset(gltfPath, &a).ok());
  ASSERT_EQ(a.source_files.size(), 2u);
  // The same file, under its own name, through "..", through a symlink and a hard link; and
  // another name whose buffer file (t.bin) is the input's buffer.
  fs::create_symlink("t.gltf", f.asset + "/sym.gltf");
  fs::create_hard_link(gltfPath, f.asset + "/hard.gltf");
  fs::create_directory(f.asset + "/sub");
  for (const std::string& out : {gltfPath, f.asset + "/sub/../t.gltf", f.asset + "/sym.gltf", f.asset + "/hard.gltf",
                                 f.asset + "/t.glb" /* no .bin, but t.gltf is not written either: fine */}) {
    const gltf::Status s = gltf::writeAsset(a, out);
    if (out == f.asset + "/t.glb") {
      EXPECT_TRUE(s.ok()) << s.error.text();
      continue;
    }
    EXPECT_EQ(s.error.code, "INVALID_ARGUMENT") << out;
    EXPECT_NE(s.error.message.find("refusing to write"), std::string::npos) << s.error.message;
  }
  // t.gltf -> other.gltf in another folder writes other.bin there: fine; a .gltf named t in
  // another folder: fine; "t.gltf" written as a .gltf beside a renamed asset would write t.bin.
  EXPECT_TRUE(gltf::writeAsset(a, f.root.file("t.gltf")).ok());
  fs::copy_file(gltfPath, f.asset + "/renamed.gltf");
  gltf::Asset r;
  ASSERT_TRUE(gltf::readAsset(f.asset + "/renamed.gltf", &r).ok());
  const gltf::Status clash = gltf::writeAsset(r, f.asset + "/t.gltf");
  EXPECT_EQ(clash.error.code, "INVALID_ARGUMENT");
  EXPECT_NE(clash.error.message.find("t.bin"), std::string::npos) << clash.error.message;
  EXPECT_EQ(readText(gltfPath), before);
  EXPECT_EQ(readText(f.asset + "/t.bin"), binBefore);
  size_t temps = 0;
  for (const auto& e : fs::directory_iterator(f.asset)) temps += e.path().string().find(".tmp-") != std::string::npos;
  EXPECT_EQ(temps, 0u);
}

TEST(HostileInput, TranscoderRefusesOutputOverInput) {
  Folders f;
  const std::string in = f.asset + "/t.gltf";
  const std::string before = readText(in), binBefore = readText(f.asset + "/t.bin");
  const std::string log = f.root.file("log");
  fs::copy_file(in, f.asset + "/renamed.gltf");  // its buffer is t.bin
  fs::create_symlink("t.gltf", f.asset + "/sym.gltf");
  EXPECT_NE(runTranscoder("encode '" + in + "' '" + in + "'", log), 0);
  EXPECT_NE(readText(log).find("refusing to overwrite"), std::string::npos) << readText(log);
  EXPECT_NE(runTranscoder("decode '" + in + "' '" + f.asset + "/sym.gltf'", log), 0);
  EXPECT_EQ(runTranscoder("encode '" + f.asset + "/renamed.gltf' '" + in + "'", log), 1);
  EXPECT_NE(readText(log).find("t.bin"), std::string::npos) << readText(log);
  EXPECT_EQ(readText(in), before);
  EXPECT_EQ(readText(f.asset + "/t.bin"), binBefore);
  // A raw mesh over itself (through a symlink with a mesh extension).
  writeText(f.root.file("m.off"), "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  fs::create_symlink("m.off", f.root.file("m.obj"));
  EXPECT_NE(runTranscoder("decode '" + f.root.file("m.off") + "' '" + f.root.file("m.obj") + "'", log), 0);
  EXPECT_EQ(readText(f.root.file("m.off")), "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
}

// ---- Counts against buffers ---------------------------------------------------------------

TEST(HostileInput, AccessorCountsAreCheckedBeforeAllocating) {
  const gltf::Asset good = tetrahedron();
  for (const uint64_t count : {uint64_t{1} << 31, uint64_t{1} << 32, (uint64_t{1} << 32) + 1, uint64_t{1} << 62}) {
    gltf::Asset a = good;
    a.json["accessors"][0]["count"] = count;
    EXPECT_EQ(gltf::encodeAsset(&a, {}).error.code, "ACCESSOR_INVALID") << count;
    gltf::Asset b = good;  // without a bufferView: nothing backs the count
    b.json["accessors"][1].erase("bufferView");
    b.json["accessors"][1]["count"] = count;
    EXPECT_EQ(gltf::encodeAsset(&b, {}).error.code, "ACCESSOR_INVALID") << count;
    gltf::Asset c = good;
    c.json["bufferViews"][0]["byteLength"] = count;
    EXPECT_EQ(gltf::encodeAsset(&c, {}).error.code, "BUFFER_VIEW_INVALID") << count;
    gltf::Asset d = good;
    d.json["buffers"][0]["byteLength"] = count;
    std::vector<uint8_t> glb;
    ASSERT_TRUE(gltf::serializeGlb(d, &glb).ok());
    gltf::Asset e;
    EXPECT_EQ(gltf::parseAsset(glb.data(), glb.size(), "", &e).error.code, "BUFFER_MISSING") << count;
  }
}

// A 400-byte glTF whose POSITION accessor has no bufferView and 179 million elements (all
// zeros) made encodeAsset allocate and process about 4 GB for a minute. Accessors without
// bufferView are bounded (256 MiB), unless a compressed stream backs them.
TEST(HostileInput, HugeAccessorsWithoutBufferViewAreRefused) {
  gltf::Asset a = tetrahedron();
  a.json["accessors"][0].erase("bufferView");
  a.json["accessors"][0].erase("min");
  a.json["accessors"][0].erase("max");
  a.json["accessors"][0]["count"] = 178956970;
  const gltf::Status s = gltf::encodeAsset(&a, {});
  EXPECT_EQ(s.error.code, "ACCESSOR_INVALID");
  EXPECT_EQ(s.error.pointer, "/accessors/0");
  EXPECT_NE(s.error.message.find("256 MiB"), std::string::npos) << s.error.text();
  // Just under the bound: accepted (all zeros, a degenerate but valid primitive).
  gltf::Asset b = tetrahedron();
  b.json["accessors"][0].erase("bufferView");
  b.json["accessors"][0]["count"] = 4;
  EXPECT_TRUE(gltf::encodeAsset(&b, {}).ok());
  // A compressed primitive's POSITION has no bufferView and the stream's vertex count: not
  // subject to the bound (here the count disagrees with the stream, a different error).
  gltf::Asset c = tetrahedron();
  ASSERT_TRUE(gltf::encodeAsset(&c, {}).ok());
  const size_t position = c.json["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<size_t>();
  c.json["accessors"][position]["count"] = 178956970;
  const gltf::Status d = gltf::decodeAsset(&c);
  EXPECT_FALSE(d.ok());
  EXPECT_EQ(d.error.message.find("MiB"), std::string::npos) << d.error.text();
}

// Found by hand while fuzzing: describeAsset read counts and level figures with
// nlohmann's value<uint32_t>(), which converts a float such as 1e300 out of range (undefined
// behaviour, reported by UBSan), and printed -5 bytes as 18446744073709551611. Integer
// members that are not non-negative integers now count as absent (0).
TEST(HostileInput, FloatCountsAreNotConverted) {
  const std::string text = R"({"asset":{"version":"2.0"},
    "accessors":[{"componentType":5126,"count":1e300,"type":"VEC3"}],
    "meshes":[{"primitives":[{"attributes":{"POSITION":0},"extensions":{"EXT_wavemesh_compression":
      {"bufferView":0,"levels":[{"byteLength":-5,"vertices":1e300,"triangles":-1.5}]}}}]}],
    "bufferViews":[{"buffer":0,"byteLength":1e300}],"buffers":[{"byteLength":4,"uri":"data:,abcd"}]})";
  gltf::Asset a;
  ASSERT_TRUE(parseText(text, &a).ok());
  std::vector<gltf::PrimitiveInfo> info;
  ASSERT_TRUE(gltf::describeAsset(a, &info).ok());
  ASSERT_EQ(info.size(), 1u);
  EXPECT_EQ(info[0].vertices, 0u);
  EXPECT_EQ(info[0].bytes, 0u);
  ASSERT_EQ(info[0].levels.size(), 1u);
  EXPECT_EQ(info[0].levels[0].byte_length, 0u);
  EXPECT_EQ(info[0].levels[0].vertices, 0u);
  EXPECT_EQ(info[0].levels[0].triangles, 0u);
  EXPECT_FALSE(gltf::decodeAsset(&a).ok());
  // componentType as a float: an unknown component type, not a conversion.
  gltf::Asset b = tetrahedron();
  b.json["accessors"][0]["componentType"] = 1e300;
  const gltf::Status s = gltf::encodeAsset(&b, {});
  EXPECT_EQ(s.error.code, "ACCESSOR_INVALID");
  EXPECT_EQ(s.error.pointer, "/accessors/0/componentType");
}

// Found by fuzz_gltf_encode (a slow unit): matching the decoded vertices to the input's took
// time cubic in the number of triangles at the same grid positions: 1000 triangles whose
// 3000 vertices all lie at one point took 8 s, 4000 took 507 s (a 256 KB file). The match now
// looks for two candidates at most and skips matched triangles: 0.05 s for 4000.
TEST(HostileInput, CoincidentTrianglesMatchQuickly) {
  wavemesh::Mesh mesh;
  const uint32_t triangles = 3000;
  mesh.positions.assign(9 * triangles, 0.0f);
  mesh.positions[0] = mesh.positions[1] = mesh.positions[2] = 1.0f;  // a non-zero extent
  for (uint32_t v = 0; v < 3 * triangles; ++v) mesh.indices.push_back(v);
  gltf::Asset a = gltf::assetFromMesh(mesh);
  gltf::Report report;
  const auto start = std::chrono::steady_clock::now();
  const gltf::Status s = gltf::encodeAsset(&a, {}, &report);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(s.ok()) << s.error.text();
  EXPECT_LT(seconds, 10.0);  // about 200 s before the fix
  ASSERT_EQ(report.primitives.size(), 1u);
  EXPECT_EQ(report.primitives[0].action, "wavemesh");
  gltf::Asset b = a;
  ASSERT_TRUE(gltf::decodeAsset(&b).ok());
  EXPECT_EQ(b.json["accessors"].size(), 2u);
}

// A member of the wrong type anywhere is an error Status, not an exception.
TEST(HostileInput, WrongMemberTypesAreErrors) {
  const gltf::Asset good = tetrahedron();
  const std::vector<std::pair<std::string, Json>> edits = {
      {"/accessors/0/componentType", "float"}, {"/accessors/0/type", 3},  {"/accessors/0/normalized", 1},
      {"/buffers/0/name", 7},                  {"/meshes/0/primitives/0/mode", "4"},
      {"/accessors/1/sparse", Json{{"count", 1}, {"indices", {{"bufferView", 0}, {"componentType", "u"}}}, {"values", {{"bufferView", 0}}}}},
  };
  for (const auto& [pointer, value] : edits) {
    gltf::Asset a = good;
    a.json[Json::json_pointer(pointer)] = value;
    gltf::Status s;
    EXPECT_NO_THROW(s = gltf::encodeAsset(&a, {})) << pointer;
    if (pointer != "/buffers/0/name") {  // a buffer's name is not needed
      EXPECT_FALSE(s.ok()) << pointer;
    }
    std::vector<uint8_t> glb;
    EXPECT_NO_THROW((void)gltf::serializeGlb(a, &glb)) << pointer;
    TempDir dir("wavemesh-hostile");
    EXPECT_NO_THROW((void)gltf::writeAsset(a, dir.file("x.gltf"))) << pointer;
    std::vector<gltf::PrimitiveInfo> info;
    EXPECT_NO_THROW((void)gltf::describeAsset(a, &info)) << pointer;
    gltf::Asset b = a;
    EXPECT_NO_THROW((void)gltf::decodeAsset(&b)) << pointer;
  }
}

}  // namespace

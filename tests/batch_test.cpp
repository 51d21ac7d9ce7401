// gltf-transcode's batch mode (transcoder/batch.cpp), run as a program on temporary folders:
// a bad file among good ones, outputs byte-identical to single-file runs, the --json report,
// the folder structure, image files copied beside the outputs; and gltf::EncodeOptions's
// progress callback.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "corpus_location.h"
#include "gltf_test_util.h"
#include "wavemesh/gltf.h"

#ifndef WAVEMESH_TRANSCODE_PATH
#error "WAVEMESH_TRANSCODE_PATH (the gltf-transcode binary) must be defined by tests/CMakeLists.txt"
#endif
#ifndef WAVEMESH_SAMPLES_DIR
#define WAVEMESH_SAMPLES_DIR "samples"
#endif

namespace {

namespace fs = std::filesystem;
namespace gltf = wavemesh::gltf;
using wavemesh_test::TempDir;

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

struct ToolRun {
  int status = -1;  // exit status, -1 if the program did not exit normally
  std::string out, err;
};

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Runs gltf-transcode with `args`; stdout and stderr are captured in files of `scratch`.
ToolRun transcode(const std::vector<std::string>& args, const std::string& scratch) {
  static int counter = 0;
  const std::string base = scratch + "/run" + std::to_string(counter++);
  std::string cmd = quote(WAVEMESH_TRANSCODE_PATH);
  for (const std::string& a : args) cmd += " " + quote(a);
  cmd += " >" + quote(base + ".out") + " 2>" + quote(base + ".err") + " </dev/null";
  const int status = std::system(cmd.c_str());
  ToolRun r;
  r.status = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readText(base + ".out");
  r.err = readText(base + ".err");
  return r;
}

void writeText(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

void copyInto(const fs::path& from, const fs::path& toDir) {
  fs::create_directories(toDir);
  fs::copy_file(from, toDir / from.filename(), fs::copy_options::overwrite_existing);
}

// Every regular file below `dir`, relative to it.
std::set<std::string> filesBelow(const std::string& dir) {
  std::set<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files.insert(fs::path(e.path()).lexically_relative(dir).generic_string());
  return files;
}

// The sample assets and meshes, with one corrupt GLB in a folder of its own.
void makeSampleInputs(const std::string& in) {
  const fs::path samples = WAVEMESH_SAMPLES_DIR;
  for (const char* f : {"uv-sphere.gltf", "uv-sphere.bin", "mixed-modes.gltf", "mixed-modes.bin", "morph-blob.glb"})
    copyInto(samples / "gltf" / f, in);
  for (const char* f : {"bumpy-sphere.obj", "torus-with-boundary.ply"}) copyInto(samples / f, fs::path(in) / "meshes" / "raw");
  const std::string glb = readText((samples / "gltf" / "morph-blob.glb").string());
  writeText(in + "/bad/broken.glb", glb.substr(0, glb.size() / 2));  // truncated: the header says more
}

// A single-file run of `verb` on every file the batch report says it wrote, into `singleDir`
// under the same relative paths (the file names matter: .bin names follow the output's
// stem); expects the same files with the same bytes. For outputs whose relative images the
// batch copied, the single-file run points the image URIs back at the input instead: those
// are compared as assets, image URIs aside, and counted in `*imageAssets`.
void expectSameAsSingleRuns(const gltf::Json& report, const std::string& verb, const std::string& outDir,
                            const std::string& singleDir, const std::vector<std::string>& options,
                            const std::string& scratch, size_t* imageAssets = nullptr) {
  size_t compared = 0;
  for (const auto& f : report["files"]) {
    if (!f["ok"].get<bool>()) continue;
    const std::string output = f["output"].get<std::string>();
    const fs::path relative = fs::path(output).lexically_relative(outDir);
    const std::string single = (fs::path(singleDir) / relative).string();
    fs::create_directories(fs::path(single).parent_path());
    std::vector<std::string> args = {verb, f["input"].get<std::string>(), single};
    args.insert(args.end(), options.begin(), options.end());
    const ToolRun r = transcode(args, scratch);
    ASSERT_EQ(r.status, 0) << "single-file run of " << f["input"] << ": " << r.err;
    for (const auto& w : f["written"]) {
      const std::string batchFile = w.get<std::string>();
      const std::string singleFile = (fs::path(singleDir) / fs::path(batchFile).lexically_relative(outDir)).string();
      ASSERT_TRUE(fs::exists(singleFile)) << singleFile;
      if (readText(batchFile) == readText(singleFile)) continue;
      // Only the image URIs may differ, and only in the main file.
      ASSERT_EQ(batchFile, output) << batchFile << " differs from " << singleFile;
      gltf::Asset a, b;
      ASSERT_TRUE(gltf::readAsset(batchFile, &a).ok());
      ASSERT_TRUE(gltf::readAsset(singleFile, &b).ok());
      ASSERT_TRUE(a.json.contains("images")) << batchFile << " differs from " << singleFile << " and has no images";
      for (gltf::Json* j : {&a.json, &b.json})
        for (auto& image : (*j)["images"]) image.erase("uri");
      EXPECT_EQ(a.json, b.json) << batchFile << " vs " << singleFile;
      EXPECT_EQ(a.buffers, b.buffers) << batchFile << " vs " << singleFile;
      if (imageAssets) ++*imageAssets;
    }
    ++compared;
  }
  EXPECT_GT(compared, 0u);
}

gltf::Json parseReport(const ToolRun& r) {
  gltf::Json report = gltf::Json::parse(r.out, nullptr, false);
  EXPECT_FALSE(report.is_discarded()) << "--json output does not parse:\n" << r.out;
  return report;
}

TEST(Batch, SamplesWithACorruptFile) {
  TempDir tmp("wavemesh-batch");
  ASSERT_FALSE(tmp.path().empty());
  const std::string in = tmp.file("in"), out = tmp.file("out");
  makeSampleInputs(in);

  const ToolRun r = transcode({"encode", in, "--out-dir", out, "--jobs", "2", "--json"}, tmp.path());
  EXPECT_EQ(r.status, 1) << "a failed file gives exit status 1\n" << r.err;
  const gltf::Json report = parseReport(r);
  ASSERT_TRUE(report.contains("totals"));
  EXPECT_EQ(report["totals"]["files"], 6);
  EXPECT_EQ(report["totals"]["succeeded"], 5);
  EXPECT_EQ(report["totals"]["failed"], 1);
  ASSERT_EQ(report["files"].size(), 6u);
  uint64_t bytesIn = 0, bytesOut = 0;
  for (const auto& f : report["files"]) {
    const std::string input = f["input"].get<std::string>();
    const bool bad = input.find("broken.glb") != std::string::npos;
    EXPECT_EQ(f["ok"].get<bool>(), !bad) << input;
    if (bad) {
      EXPECT_NE(f["error"].get<std::string>().find("INVALID_GLB"), std::string::npos) << f["error"];
    } else {
      bytesIn += f["bytes_in"].get<uint64_t>();
      bytesOut += f["bytes_out"].get<uint64_t>();
    }
  }
  EXPECT_EQ(report["totals"]["bytes_in"].get<uint64_t>(), bytesIn);
  EXPECT_EQ(report["totals"]["bytes_out"].get<uint64_t>(), bytesOut);

  // The folder structure is kept, raw meshes become .glb, the bad file left nothing behind
  // (no output, no temporary file).
  const std::set<std::string> expected = {"uv-sphere.gltf", "uv-sphere.bin", "mixed-modes.gltf", "mixed-modes.bin",
                                          "morph-blob.glb", "meshes/raw/bumpy-sphere.glb",
                                          "meshes/raw/torus-with-boundary.glb"};
  EXPECT_EQ(filesBelow(out), expected);

  expectSameAsSingleRuns(report, "encode", out, tmp.file("single"), {}, tmp.path());

  // The same with --jobs 1 and the text report: the same bytes, one line per file, a summary.
  const std::string out1 = tmp.file("out1");
  const ToolRun text = transcode({"encode", in, "--out-dir", out1, "--jobs=1"}, tmp.path());
  EXPECT_EQ(text.status, 1);
  EXPECT_EQ(filesBelow(out1), expected);
  for (const std::string& f : expected) EXPECT_EQ(readText(out + "/" + f), readText(out1 + "/" + f)) << f;
  EXPECT_NE(text.out.find("broken.glb: error: INVALID_GLB"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("6 files: 5 succeeded, 1 failed"), std::string::npos) << text.out;
  EXPECT_EQ(std::count(text.out.begin(), text.out.end(), '\n'), 7) << text.out;
  EXPECT_EQ(text.err, "") << "no progress line when stderr is not a terminal";
}

TEST(Batch, DecodeAndFormat) {
  TempDir tmp("wavemesh-batch");
  ASSERT_FALSE(tmp.path().empty());
  const std::string in = tmp.file("in"), enc = tmp.file("enc"), dec = tmp.file("dec");
  makeSampleInputs(in);
  fs::remove_all(in + "/bad");
  // --format gltf: every output a .gltf with its .bin; options go to every file.
  ToolRun r = transcode({"encode", in, "--out-dir", enc, "--format", "gltf", "--position-bits", "12", "--json"}, tmp.path());
  ASSERT_EQ(r.status, 0) << r.err;
  const gltf::Json encoded = parseReport(r);
  EXPECT_EQ(encoded["totals"]["succeeded"], 5);
  EXPECT_EQ(filesBelow(enc), (std::set<std::string>{"uv-sphere.gltf", "uv-sphere.bin", "mixed-modes.gltf",
                                                    "mixed-modes.bin", "morph-blob.gltf", "morph-blob.bin",
                                                    "meshes/raw/bumpy-sphere.gltf", "meshes/raw/bumpy-sphere.bin",
                                                    "meshes/raw/torus-with-boundary.gltf",
                                                    "meshes/raw/torus-with-boundary.bin"}));
  expectSameAsSingleRuns(encoded, "encode", enc, tmp.file("single-enc"), {"--position-bits", "12"}, tmp.path());

  // Decode the encoded folder (the .bin files are not inputs) to .glb, at level 1.
  r = transcode({"decode", enc, "--out-dir", dec, "--format=glb", "--level", "1", "--json", "--jobs", "3"}, tmp.path());
  ASSERT_EQ(r.status, 0) << r.err;
  const gltf::Json decoded = parseReport(r);
  EXPECT_EQ(decoded["totals"]["files"], 5);
  EXPECT_EQ(decoded["totals"]["failed"], 0);
  EXPECT_EQ(filesBelow(dec), (std::set<std::string>{"uv-sphere.glb", "mixed-modes.glb", "morph-blob.glb",
                                                    "meshes/raw/bumpy-sphere.glb", "meshes/raw/torus-with-boundary.glb"}));
  expectSameAsSingleRuns(decoded, "decode", dec, tmp.file("single-dec"), {"--level", "1"}, tmp.path());
}

TEST(Batch, ImagesAreCopiedBesideGltfOutputs) {
  TempDir tmp("wavemesh-batch");
  ASSERT_FALSE(tmp.path().empty());
  const std::string in = tmp.file("in/asset"), out = tmp.file("out");
  copyInto(fs::path(WAVEMESH_SAMPLES_DIR) / "gltf" / "uv-sphere.bin", in);
  gltf::Json json = gltf::Json::parse(readText(std::string(WAVEMESH_SAMPLES_DIR) + "/gltf/uv-sphere.gltf"));
  json["images"] = gltf::Json::array({gltf::Json{{"uri", "textures/base%20colour.png"}}, gltf::Json{{"uri", "missing.png"}}});
  writeText(in + "/uv-sphere.gltf", json.dump(2));
  const std::string image = "not really a PNG, but bytes to copy";
  writeText(in + "/textures/base colour.png", image);

  const ToolRun r = transcode({"encode", tmp.file("in"), "--out-dir", out, "--json"}, tmp.path());
  ASSERT_EQ(r.status, 0) << r.err;
  const gltf::Json report = parseReport(r);
  ASSERT_EQ(report["files"].size(), 1u);
  const auto& warnings = report["files"][0]["warnings"];
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].get<std::string>().find("missing.png not found"), std::string::npos) << warnings;

  // The image is beside the output at the same relative path, and the URIs are unchanged.
  EXPECT_EQ(readText(out + "/asset/textures/base colour.png"), image);
  gltf::Asset written;
  ASSERT_TRUE(gltf::readAsset(out + "/asset/uv-sphere.gltf", &written).ok());
  EXPECT_EQ(written.json["images"][0]["uri"], "textures/base%20colour.png");
  EXPECT_EQ(written.json["images"][1]["uri"], "missing.png");

  // What writeAsset does on its own (the single-file path): the asset keeps the folder it was
  // read from in base_dir, and a relative image URI is rewritten to lead from the output's
  // folder back to the same image file.
  size_t imageAssets = 0;
  expectSameAsSingleRuns(report, "encode", out, tmp.file("single"), {}, tmp.path(), &imageAssets);
  EXPECT_EQ(imageAssets, 1u);
  gltf::Asset single;
  ASSERT_TRUE(gltf::readAsset(tmp.file("single/asset/uv-sphere.gltf"), &single).ok());
  EXPECT_EQ(single.json["images"][0]["uri"], "../../in/asset/textures/base%20colour.png");
  EXPECT_EQ(single.json["images"][1]["uri"], "../../in/asset/missing.png");

  // A URI leading out of the asset's folder: nothing copied, URIs as the single-file run has them.
  json["images"] = gltf::Json::array({gltf::Json{{"uri", "../shared.png"}}});
  writeText(tmp.file("in2/asset/uv-sphere.gltf"), json.dump(2));
  copyInto(fs::path(WAVEMESH_SAMPLES_DIR) / "gltf" / "uv-sphere.bin", tmp.file("in2/asset"));
  writeText(tmp.file("in2/shared.png"), image);
  const ToolRun r2 = transcode({"encode", tmp.file("in2/asset"), "--out-dir", tmp.file("out2"), "--json"}, tmp.path());
  ASSERT_EQ(r2.status, 0) << r2.err;
  EXPECT_NE(r2.out.find("does not name a file below the asset's folder"), std::string::npos) << r2.out;
  gltf::Asset outside;
  ASSERT_TRUE(gltf::readAsset(tmp.file("out2/uv-sphere.gltf"), &outside).ok());
  EXPECT_EQ(outside.json["images"][0]["uri"], "../in2/shared.png");
}

TEST(Batch, UsageAndInputErrors) {
  TempDir tmp("wavemesh-batch");
  ASSERT_FALSE(tmp.path().empty());
  const std::string out = tmp.file("out");
  const std::string sample = std::string(WAVEMESH_SAMPLES_DIR) + "/gltf/morph-blob.glb";
  EXPECT_EQ(transcode({"encode", sample, "--out-dir", out, "--jobs", "0"}, tmp.path()).status, 2);
  EXPECT_EQ(transcode({"encode", sample, "--out-dir", out, "--format", "obj"}, tmp.path()).status, 2);
  EXPECT_EQ(transcode({"encode", sample, "--out-dir", out, "--level", "1"}, tmp.path()).status, 2);
  EXPECT_EQ(transcode({"encode", sample, "--out-dir", out, "--position-bits", "30"}, tmp.path()).status, 2);
  EXPECT_EQ(transcode({"decode", "--out-dir", out}, tmp.path()).status, 2);
  EXPECT_FALSE(fs::exists(out)) << "usage errors write nothing";

  // A missing input and a file of the wrong kind fail, the good file is still written.
  writeText(tmp.file("notes.txt"), "hello");
  const ToolRun r = transcode({"encode", tmp.file("nothing-here"), tmp.file("notes.txt"), sample, "--out-dir", out, "--json"},
                          tmp.path());
  EXPECT_EQ(r.status, 1);
  const gltf::Json report = parseReport(r);
  EXPECT_EQ(report["totals"]["succeeded"], 1);
  EXPECT_EQ(report["totals"]["failed"], 2);
  EXPECT_EQ(filesBelow(out), (std::set<std::string>{"morph-blob.glb"}));

  // Two inputs with the same output: the second fails, the first is written.
  const ToolRun twice = transcode({"encode", sample, sample, "--out-dir", out, "--json"}, tmp.path());
  EXPECT_EQ(twice.status, 1);
  EXPECT_EQ(parseReport(twice)["totals"]["failed"], 1);

  // The output folder inside the input folder is not walked.
  const std::string in = tmp.file("in");
  copyInto(sample, in);
  for (int k = 0; k < 2; ++k) {
    const ToolRun again = transcode({"encode", in, "--out-dir", in + "/out", "--json"}, tmp.path());
    EXPECT_EQ(again.status, 0) << again.err;
    EXPECT_EQ(parseReport(again)["totals"]["files"], 1);
  }
}

TEST(Batch, CorpusAssetsMatchSingleFileRuns) {
  const std::string corpus = wavemesh_test::corpusDir() + "/gltf";
  std::error_code ec;
  if (!fs::is_directory(corpus, ec)) {
    if (wavemesh_test::corpusRequired()) FAIL() << "corpus not found at " << corpus;
    GTEST_SKIP() << "corpus not found at " << corpus << " (set WAVEMESH_CORPUS); batch corpus test skipped";
  }
  TempDir tmp("wavemesh-batch");
  ASSERT_FALSE(tmp.path().empty());
  const std::string out = tmp.file("out");
  const ToolRun r = transcode({"encode", corpus, "--out-dir", out, "--jobs", "2", "--json"}, tmp.path());
  ASSERT_EQ(r.status, 0) << r.err;
  const gltf::Json report = parseReport(r);
  EXPECT_EQ(report["totals"]["failed"], 0);
  EXPECT_GT(report["totals"]["files"].get<size_t>(), 10u);
  // The outputs of folders with images are complete: every copied image is there.
  for (const auto& f : report["files"]) {
    const fs::path output = f["output"].get<std::string>();
    gltf::Asset a;
    ASSERT_TRUE(gltf::readAsset(output.string(), &a).ok()) << output;
    EXPECT_EQ(fs::path(output).lexically_relative(out), fs::path(f["input"].get<std::string>()).lexically_relative(corpus));
  }
  size_t imageAssets = 0;
  expectSameAsSingleRuns(report, "encode", out, tmp.file("single"), {}, tmp.path(), &imageAssets);
  std::printf("batch corpus test: %zu files, %zu of them with copied images\n", report["files"].size(), imageAssets);
}

// gltf::EncodeOptions::progress: non-decreasing fractions in 0..1, ending at 1.
TEST(GltfEncodeProgress, ReportsFractionsUpToOne) {
  gltf::Asset asset;
  ASSERT_TRUE(gltf::readAsset(std::string(WAVEMESH_SAMPLES_DIR) + "/gltf/mixed-modes.gltf", &asset).ok());
  std::vector<double> seen;
  gltf::EncodeOptions options;
  options.progress = [&](double f) { seen.push_back(f); };
  gltf::Asset copy = asset;
  ASSERT_TRUE(gltf::encodeAsset(&copy, options).ok());
  ASSERT_FALSE(seen.empty());
  for (size_t i = 0; i < seen.size(); ++i) {
    EXPECT_GE(seen[i], 0.0);
    EXPECT_LE(seen[i], 1.0 + 1e-9);
    if (i > 0) {
      EXPECT_GE(seen[i], seen[i - 1] - 1e-12) << "at " << i;
    }
  }
  EXPECT_NEAR(seen.back(), 1.0, 1e-9);
  EXPECT_GT(std::count_if(seen.begin(), seen.end(), [](double f) { return f > 0.01 && f < 0.99; }), 0)
      << "fractions between 0 and 1 while the codec works";
  // The callback does not change the output.
  gltf::Asset plain = asset;
  ASSERT_TRUE(gltf::encodeAsset(&plain, gltf::EncodeOptions()).ok());
  std::vector<uint8_t> a, b;
  ASSERT_TRUE(gltf::serializeGlb(copy, &a).ok());
  ASSERT_TRUE(gltf::serializeGlb(plain, &b).ok());
  EXPECT_EQ(a, b);
}

// An asset built in memory (integer JSON indices, not parsed ones) gets its fractions too.
TEST(GltfEncodeProgress, AssetFromMesh) {
  wavemesh::Mesh mesh;
  const int n = 40;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) mesh.positions.insert(mesh.positions.end(), {float(i), float(j), float((i * 7 + j * 3) % 5)});
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      const uint32_t a = static_cast<uint32_t>(i * n + j);
      mesh.indices.insert(mesh.indices.end(), {a, a + n, a + 1, a + 1, a + n, a + n + 1});
    }
  gltf::Asset asset = gltf::assetFromMesh(mesh);
  std::vector<double> seen;
  gltf::EncodeOptions options;
  options.progress = [&](double f) { seen.push_back(f); };
  ASSERT_TRUE(gltf::encodeAsset(&asset, options).ok());
  ASSERT_GE(seen.size(), 2u);
  EXPECT_GT(seen[seen.size() / 2], 0.01);
  EXPECT_NEAR(seen.back(), 1.0, 1e-9);
}

}  // namespace

// gltf-transcode: converts triangle meshes and glTF assets to and from Wavemesh streams.
//
//   gltf-transcode encode IN OUT [--position-bits N] [attribute bits] [--codec wavemesh|draco] [--fallback] [--replace-draco]
//   gltf-transcode decode IN OUT [--level K]
//   gltf-transcode info IN [--json]
//   gltf-transcode compare IN [--position-bits N] [attribute bits] [--json]
//
// Raw meshes (.obj .off .ply .stl) go to and from bare Wavemesh streams (.wmz); glTF assets
// (.gltf .glb) go through EXT_wavemesh_compression (gltf_ext/), and a raw mesh can also be
// encoded into a glTF asset.
//
// Exit status: 0 on success, 1 on any failure (message on stderr), 2 on a usage error.
//
// Layout: parseCommandLine() is the only place that looks at argv; it fills a Command that
// the verb functions (runEncode, runDecode, runInfo, runCompare) take. Mesh files go through
// loadMesh()/saveMesh() and glTF assets through loadAsset()/saveAsset(), the places that pick
// a file format; each verb branches once on whether its files are glTF.
#include <unistd.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <cctype>
#include <charconv>
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "batch.h"
#include "mesh_io.h"
#include "progress.h"
#include "wavemesh/gltf.h"
#include "wavemesh/wavemesh.h"

namespace {

constexpr const char* kProgram = "gltf-transcode";

constexpr const char* kUsage =
    "usage:\n"
    "  gltf-transcode encode IN OUT [--position-bits N] [attribute bits] [--codec wavemesh|draco] [--fallback] [--replace-draco]\n"
    "                               [--threads N]\n"
    "      Compress a mesh (.obj .off .ply .stl) into a Wavemesh stream (OUT.wmz), or a glTF\n"
    "      asset or a mesh into a glTF asset (OUT.gltf or OUT.glb) whose triangle primitives\n"
    "      use EXT_wavemesh_compression (or KHR_draco_mesh_compression with --codec draco),\n"
    "      every vertex attribute and morph target in the stream.\n"
    "      --position-bits N  bits per coordinate of each primitive's grid, 8..24 (default 14)\n"
    "      attribute bits (glTF output; 0 keeps that kind exactly, bit for bit):\n"
    "      --normal-bits N    NORMAL, TANGENT: octahedral, 0 or 2..16 (default 10)\n"
    "      --texcoord-bits N  TEXCOORD_n, 0..24 (default 12)\n"
    "      --color-bits N     COLOR_n, 0..24 (default 8)\n"
    "      --generic-bits N   WEIGHTS_n, custom attributes, morph target positions, 0..24 (default 12)\n"
    "      --exact-attributes every attribute bit for bit (all four above 0)\n"
    "      --codec C          glTF output: wavemesh (default) or draco\n"
    "      --fallback         glTF output: keep uncompressed POSITION and indices in a separate\n"
    "                         buffer, so that viewers without the extension can load the asset\n"
    "      --replace-draco    glTF output: re-encode a KHR_draco_mesh_compression primitive even\n"
    "                         when its Draco stream is smaller (by default it is kept as it came,\n"
    "                         with a warning, so that a Draco asset never grows)\n"
    "      --threads N        threads, 1..1024, or 0 for the number of cores (the default);\n"
    "                         the output is the same for every N\n"
    "  gltf-transcode decode IN OUT [--level K] [--threads N]\n"
    "      Decompress a stream (.wmz) into a mesh file (.obj .off .ply) or a glTF asset, or a\n"
    "      glTF asset into a plain glTF asset (.gltf .glb).\n"
    "      --level K          level to decode, 0 being the base mesh (default: the full mesh)\n"
    "      --threads N        glTF: primitives decoded side by side, 0 (the default) for the\n"
    "                         number of cores\n"
    "  gltf-transcode info IN [--json]\n"
    "      Show the levels of a stream (.wmz), or the primitives of a glTF asset.\n"
    "      --json             print one JSON object instead of a table\n"
    "  gltf-transcode compare IN [--position-bits N] [attribute bits] [--json]\n"
    "      Mesh bytes (every buffer view a primitive references) and decode times of IN (glTF\n"
    "      or mesh), per triangle primitive and for the whole asset, uncompressed, as Wavemesh\n"
    "      and as Draco cl7 and cl10, every attribute at the same quantization.\n"
    "  gltf-transcode encode|decode IN... --out-dir DIR [--jobs N] [--format glb|gltf] [--json]\n"
    "      Many files or folders at once (see gltf-transcode encode --out-dir D --help); with\n"
    "      more than one job and no --threads, each job uses one thread.\n"
    "  encode and decode take --quiet: no progress line on the terminal.\n"
    "  Every verb reading a glTF asset takes --allow-external-uris: read buffers from absolute\n"
    "      paths, file: URIs and paths leading out of the asset's folder (by default only files\n"
    "      inside that folder and data URIs are read).\n"
    "  gltf-transcode --help\n"
    "\n"
    "Exit status: 0 success, 1 failure, 2 usage error.\n";

// ------------------------------------------------------------------------------------------
// Command line

bool hasExtension(const std::string& path, const char* ext) {
  const size_t n = std::strlen(ext);
  if (path.size() < n) return false;
  for (size_t i = 0; i < n; ++i) {
    if (std::tolower(static_cast<unsigned char>(path[path.size() - n + i])) != ext[i]) return false;
  }
  return true;
}

bool isGltfPath(const std::string& path) { return hasExtension(path, ".gltf") || hasExtension(path, ".glb"); }


enum class Verb { kHelp, kEncode, kDecode, kInfo, kCompare };

struct Command {
  Verb verb = Verb::kHelp;
  std::string input;
  std::string output;
  int position_bits = 14;  // encode, compare
  int level = -1;          // decode: -1 = the full mesh
  bool json = false;       // info, compare
  wavemesh::gltf::Codec codec = wavemesh::gltf::Codec::kWavemesh;  // encode to glTF
  bool codec_given = false;
  bool fallback = false;   // encode to glTF
  bool replace_draco = false;  // encode to glTF: re-encode Draco primitives even when larger
  // encode to glTF, compare: attribute quantization (wavemesh::gltf::EncodeOptions)
  int normal_bits = 10, texcoord_bits = 12, color_bits = 8, generic_bits = 12;
  bool quiet = false;      // encode, decode: no progress line
  int threads = 0;         // encode, decode: 0 = the number of cores
  wavemesh::gltf::ReadOptions read;  // --allow-external-uris
};

// What each verb accepts.
struct OptionSpec {
  const char* name;
  bool takes_value;
};

struct VerbSpec {
  const char* name;
  Verb verb;
  size_t positionals;  // exact number of positional arguments
  std::vector<OptionSpec> options;
};

const std::vector<VerbSpec>& verbSpecs() {
  static const std::vector<VerbSpec> specs = {
      {"encode", Verb::kEncode, 2, {{"--position-bits", true}, {"--codec", true}, {"--fallback", false}, {"--normal-bits", true},
                                    {"--texcoord-bits", true}, {"--color-bits", true}, {"--generic-bits", true},
                                    {"--exact-attributes", false}, {"--quiet", false}, {"--allow-external-uris", false},
                                    {"--threads", true}, {"--replace-draco", false}}},
      {"decode", Verb::kDecode, 2, {{"--level", true}, {"--quiet", false}, {"--allow-external-uris", false}, {"--threads", true}}},
      {"info", Verb::kInfo, 1, {{"--json", false}, {"--allow-external-uris", false}}},
      {"compare", Verb::kCompare, 1, {{"--position-bits", true}, {"--json", false}, {"--normal-bits", true},
                                      {"--texcoord-bits", true}, {"--color-bits", true}, {"--generic-bits", true},
                                      {"--exact-attributes", false}, {"--allow-external-uris", false}}},
  };
  return specs;
}

struct UsageError {
  std::string message;
};

int parseInteger(const std::string& option, const std::string& text, int lo, int hi) {
  int value = 0;
  const char* b = text.data();
  const char* e = b + text.size();
  auto r = std::from_chars(b, e, value, 10);
  if (text.empty() || r.ec != std::errc() || r.ptr != e) {
    throw UsageError{option + ": '" + text + "' is not an integer"};
  }
  if (value < lo || value > hi) {
    std::string range = hi == INT32_MAX ? ">= " + std::to_string(lo)
                                        : std::to_string(lo) + ".." + std::to_string(hi);
    throw UsageError{option + ": " + text + " is out of range (" + range + ")"};
  }
  return value;
}

// The one place that reads argv. Throws UsageError.
Command parseCommandLine(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  Command cmd;
  if (args.empty()) throw UsageError{"no verb given"};
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") return cmd;
  const VerbSpec* spec = nullptr;
  for (const VerbSpec& s : verbSpecs()) {
    if (args[0] == s.name) spec = &s;
  }
  if (!spec) throw UsageError{"unknown verb '" + args[0] + "'"};
  cmd.verb = spec->verb;

  std::vector<std::string> positionals;
  std::vector<std::pair<std::string, std::string>> options;
  bool options_done = false;
  for (size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (options_done || a.size() < 2 || a[0] != '-') {
      positionals.push_back(a);
      continue;
    }
    if (a == "--") {
      options_done = true;
      continue;
    }
    if (a == "--help" || a == "-h") {
      cmd.verb = Verb::kHelp;
      return cmd;
    }
    std::string name = a, value;
    bool has_inline_value = false;
    size_t eq = a.find('=');
    if (a.compare(0, 2, "--") == 0 && eq != std::string::npos) {
      name = a.substr(0, eq);
      value = a.substr(eq + 1);
      has_inline_value = true;
    }
    const OptionSpec* opt = nullptr;
    for (const OptionSpec& o : spec->options) {
      if (name == o.name) opt = &o;
    }
    if (!opt) throw UsageError{"unknown option '" + name + "' for " + spec->name};
    if (opt->takes_value && !has_inline_value) {
      if (i + 1 >= args.size()) throw UsageError{name + " needs a value"};
      value = args[++i];
    } else if (!opt->takes_value && has_inline_value) {
      throw UsageError{name + " takes no value"};
    }
    for (const auto& seen : options) {
      if (seen.first == name) throw UsageError{name + " given twice"};
    }
    options.emplace_back(name, value);
  }
  if (positionals.size() != spec->positionals) {
    throw UsageError{std::string(spec->name) + " takes " + std::to_string(spec->positionals) +
                     (spec->positionals == 1 ? " file" : " files") + ", got " +
                     std::to_string(positionals.size())};
  }
  cmd.input = positionals[0];
  if (positionals.size() > 1) cmd.output = positionals[1];
  const bool gltfOutput = cmd.verb == Verb::kEncode && isGltfPath(cmd.output);
  for (const auto& [name, value] : options) {
    if (name == "--position-bits") cmd.position_bits = parseInteger(name, value, 8, 24);
    if (name == "--level") cmd.level = parseInteger(name, value, 0, INT32_MAX);
    if (name == "--json") cmd.json = true;
    if (name == "--fallback") cmd.fallback = true;
    if (name == "--replace-draco") cmd.replace_draco = true;
    if (name == "--normal-bits") cmd.normal_bits = parseInteger(name, value, 0, 16);
    if (name == "--normal-bits" && cmd.normal_bits == 1) throw UsageError{"--normal-bits: 0 (exact) or 2..16"};
    if (name == "--texcoord-bits") cmd.texcoord_bits = parseInteger(name, value, 0, 24);
    if (name == "--color-bits") cmd.color_bits = parseInteger(name, value, 0, 24);
    if (name == "--generic-bits") cmd.generic_bits = parseInteger(name, value, 0, 24);
    if (name == "--exact-attributes") cmd.normal_bits = cmd.texcoord_bits = cmd.color_bits = cmd.generic_bits = 0;
    if (name == "--quiet") cmd.quiet = true;
    if (name == "--threads") cmd.threads = parseInteger(name, value, 0, 1024);
    if (name == "--allow-external-uris") cmd.read.allow_external_uris = true;
    if (name == "--codec") {
      cmd.codec_given = true;
      if (value == "wavemesh") {
        cmd.codec = wavemesh::gltf::Codec::kWavemesh;
      } else if (value == "draco") {
        cmd.codec = wavemesh::gltf::Codec::kDraco;
      } else {
        throw UsageError{"--codec: '" + value + "' is not a codec (wavemesh or draco)"};
      }
    }
  }
  if ((cmd.codec_given || cmd.fallback || cmd.replace_draco) && !gltfOutput)
    throw UsageError{"--codec, --fallback and --replace-draco apply to glTF output (OUT.gltf or OUT.glb)"};
  // The output must not be the input under any name (the library also refuses a glTF output
  // whose buffer files would overwrite the input's).
  std::error_code ec;
  if (!cmd.output.empty() && std::filesystem::exists(cmd.output, ec) &&
      std::filesystem::equivalent(cmd.input, cmd.output, ec) && !ec)
    throw UsageError{cmd.output + " is the input file " + cmd.input + ": refusing to overwrite it"};
  return cmd;
}

// ------------------------------------------------------------------------------------------
// Failures

struct Failure {
  std::string message;
};

std::string statusText(const wavemesh::Status& s) {
  static const char* const kNames[] = {"ok",        "invalid argument", "bad header",
                                       "unsupported version", "truncated", "corrupt",
                                       "trailing bytes",      "too large"};
  size_t code = static_cast<size_t>(s.code);
  std::string name = code < sizeof kNames / sizeof kNames[0] ? kNames[code] : "error";
  return s.message.empty() ? name : s.message;
}

// ------------------------------------------------------------------------------------------
// Files. loadMesh/saveMesh are where every mesh format is chosen, loadAsset/saveAsset every
// glTF container.

wavemesh::Mesh loadMesh(const std::string& path) {
  wavemesh::Mesh mesh;
  std::string error;
  if (!meshio::readMesh(path, &mesh, &error)) throw Failure{error};
  return mesh;
}

bool canSaveMesh(const std::string& path) { return meshio::canWriteMesh(path); }

void saveMesh(const std::string& path, const wavemesh::Mesh& mesh) {
  std::string error;
  if (!meshio::writeMesh(path, mesh, &error)) throw Failure{error};
}

std::vector<uint8_t> loadBytes(const std::string& path) {
  std::string data, error;
  if (!meshio::readFile(path, &data, &error)) throw Failure{error};
  return std::vector<uint8_t>(data.begin(), data.end());
}

void saveBytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::string error;
  if (!meshio::writeFileAtomic(path, bytes.data(), bytes.size(), &error)) throw Failure{error};
}

namespace gltf = wavemesh::gltf;

// A glTF asset, or a raw mesh file as a one-primitive asset.
gltf::Asset loadAsset(const std::string& path, const gltf::ReadOptions& options) {
  if (!isGltfPath(path)) {
    if (!meshio::canReadMesh(path))
      throw Failure{path + ": not a glTF asset (.gltf .glb) nor a mesh file (.obj .off .ply .stl)"};
    wavemesh::Mesh mesh = loadMesh(path);
    if (mesh.indices.empty()) throw Failure{path + ": the mesh has no triangles"};
    return gltf::assetFromMesh(mesh);
  }
  gltf::Asset asset;
  gltf::Status s = gltf::readAsset(path, &asset, options);
  if (!s.ok()) throw Failure{s.error.text()};
  return asset;
}

std::vector<std::string> saveAsset(const std::string& path, const gltf::Asset& asset) {
  std::vector<std::string> written;
  gltf::Status s = gltf::writeAsset(asset, path, &written);
  if (!s.ok()) throw Failure{s.error.text()};
  return written;
}

void printWarnings(const std::vector<gltf::Issue>& warnings) {
  for (const gltf::Issue& w : warnings) std::fprintf(stderr, "%s: warning: %s\n", kProgram, w.text().c_str());
}

uint64_t fileBytes(const std::vector<std::string>& files) {
  uint64_t total = 0;
  for (const std::string& f : files) {
    std::string data, error;
    if (meshio::readFile(f, &data, &error)) total += data.size();
  }
  return total;
}

// The files an asset was read from: the asset itself and its external buffers.
std::vector<std::string> assetFiles(const std::string& path, const gltf::Asset& asset) {
  std::vector<std::string> files = {path};
  if (!asset.json.contains("buffers")) return files;
  std::string dir = path;
  const size_t slash = dir.find_last_of('/');
  dir = slash == std::string::npos ? std::string() : dir.substr(0, slash + 1);
  for (const auto& b : asset.json["buffers"]) {
    if (!b.contains("uri") || !b["uri"].is_string()) continue;
    const std::string uri = b["uri"].get<std::string>();
    if (uri.compare(0, 5, "data:") != 0 && uri.find(':') == std::string::npos) files.push_back(dir + uri);
  }
  return files;
}

double bitsPerVertex(uint64_t bytes, uint64_t vertices) {
  return vertices ? 8.0 * static_cast<double>(bytes) / static_cast<double>(vertices) : 0.0;
}

using transcode::ProgressLine;

// ------------------------------------------------------------------------------------------
// Verbs

std::string pointerText(int mesh, int primitive) {
  return "/meshes/" + std::to_string(mesh) + "/primitives/" + std::to_string(primitive);
}

void setAttributeBits(const Command& cmd, gltf::EncodeOptions* options) {
  options->normal_bits = cmd.normal_bits;
  options->texcoord_bits = cmd.texcoord_bits;
  options->color_bits = cmd.color_bits;
  options->generic_bits = cmd.generic_bits;
}

// What encoding or decoding one glTF asset (or a mesh into one) did: the single-file verbs
// print it, batch mode (batch.cpp) reports it.
struct AssetRun {
  gltf::Report report;
  uint64_t input_bytes = 0;
  std::vector<std::string> written;
};

// Writes the asset; in batch mode (`images` set), with its relative images copied beside it.
std::vector<std::string> saveAssetFile(const std::string& path, gltf::Asset* asset, batch::ImageCopier* images,
                                       std::vector<std::string>* warnings) {
  if (!images) return saveAsset(path, *asset);
  const batch::ImageCopier::Plan plan = images->prepare(asset, path);
  if (!plan.warning.empty()) warnings->push_back(plan.warning);
  const std::vector<std::string> written = saveAsset(path, *asset);
  std::string error;
  if (!images->commit(plan, &error)) {
    for (const std::string& f : written) std::remove(f.c_str());
    throw Failure{error};
  }
  return written;
}

// The encode of a glTF output: reads cmd.input, encodes, writes cmd.output. Throws Failure.
AssetRun encodeGltfFile(const Command& cmd, const std::function<void(double)>& progress, batch::ImageCopier* images,
                        std::vector<std::string>* warnings) {
  AssetRun run;
  gltf::Asset asset = loadAsset(cmd.input, cmd.read);
  run.input_bytes = fileBytes(isGltfPath(cmd.input) ? assetFiles(cmd.input, asset) : std::vector<std::string>{cmd.input});
  gltf::EncodeOptions options;
  options.codec = cmd.codec;
  options.position_bits = cmd.position_bits;
  options.fallback = cmd.fallback;
  options.keep_smaller_draco = !cmd.replace_draco;
  options.threads = cmd.threads;
  setAttributeBits(cmd, &options);
  options.progress = progress;
  gltf::Status status = gltf::encodeAsset(&asset, options, &run.report);
  if (!status.ok()) throw Failure{"cannot encode " + cmd.input + ": " + status.error.text()};
  run.written = saveAssetFile(cmd.output, &asset, images, warnings);
  return run;
}

int runEncodeGltf(const Command& cmd) {
  ProgressLine progressLine("encoding", !cmd.quiet);
  std::vector<std::string> unused;
  AssetRun run = encodeGltfFile(cmd, progressLine.callback(), nullptr, &unused);
  progressLine.clear();
  const gltf::Report& report = run.report;
  const uint64_t inputBytes = run.input_bytes;
  const std::vector<std::string>& written = run.written;
  printWarnings(report.warnings);
  size_t compressed = 0;
  for (const gltf::PrimitiveReport& r : report.primitives)
    compressed += r.action == "wavemesh" || r.action == "draco" || r.action.compare(0, 7, "same as") == 0;
  std::printf("%s -> %s: %zu primitives, %zu compressed; %" PRIu64 " -> %" PRIu64 " bytes\n", cmd.input.c_str(),
              cmd.output.c_str(), report.primitives.size(), compressed, inputBytes, fileBytes(written));
  for (const gltf::PrimitiveReport& r : report.primitives) {
    std::printf("  %-26s %-12s", pointerText(r.mesh, r.primitive).c_str(), r.action.c_str());
    if (r.action == "wavemesh" || r.action == "draco") {
      std::printf(" %8" PRIu32 " vertices %8" PRIu32 " triangles %9" PRIu64 " bytes %7.3f bpv", r.vertices, r.triangles,
                  r.bytes, bitsPerVertex(r.bytes, r.vertices));
      if (r.levels > 0) std::printf(" %3d levels", r.levels);
    }
    std::printf("\n");
  }
  for (size_t i = 1; i < written.size(); ++i) std::printf("  also wrote %s\n", written[i].c_str());
  return 0;
}

int runEncode(const Command& cmd) {
  if (isGltfPath(cmd.output)) return runEncodeGltf(cmd);
  if (isGltfPath(cmd.input))
    throw Failure{cmd.input + ": a glTF asset is encoded into a .gltf or .glb file, not " + cmd.output};
  wavemesh::Mesh mesh = loadMesh(cmd.input);
  wavemesh::EncodeOptions options;
  options.position_bits = cmd.position_bits;
  options.threads = cmd.threads;
  ProgressLine progress("encoding", !cmd.quiet);
  options.progress = progress.callback();
  std::vector<uint8_t> stream;
  wavemesh::StreamInfo info;
  wavemesh::Status status = wavemesh::encode(mesh, options, &stream, &info);
  progress.clear();
  if (!status.ok()) throw Failure{"cannot encode " + cmd.input + ": " + statusText(status)};
  saveBytes(cmd.output, stream);
  std::printf("%s -> %s: %" PRIu32 " vertices, %" PRIu32 " triangles, %zu levels, %zu bytes, "
              "%.3f bpv\n",
              cmd.input.c_str(), cmd.output.c_str(), info.vertices, info.triangles,
              info.levels.size(), stream.size(), bitsPerVertex(stream.size(), info.vertices));
  return 0;
}

// The decode of a glTF input: reads cmd.input, decodes, writes cmd.output. Throws Failure.
AssetRun decodeGltfFile(const Command& cmd, batch::ImageCopier* images, std::vector<std::string>* warnings) {
  if (!isGltfPath(cmd.output)) throw Failure{cmd.output + ": a glTF asset decodes into a .gltf or .glb file"};
  AssetRun run;
  gltf::Asset asset = loadAsset(cmd.input, cmd.read);
  run.input_bytes = fileBytes(assetFiles(cmd.input, asset));
  gltf::DecodeOptions options;
  options.level = cmd.level;
  options.threads = cmd.threads;
  gltf::Status status = gltf::decodeAsset(&asset, options, &run.report);
  if (!status.ok()) throw Failure{"cannot decode " + cmd.input + ": " + status.error.text()};
  run.written = saveAssetFile(cmd.output, &asset, images, warnings);
  return run;
}

int runDecodeGltf(const Command& cmd) {
  std::vector<std::string> unused;
  AssetRun run = decodeGltfFile(cmd, nullptr, &unused);
  const gltf::Report& report = run.report;
  printWarnings(report.warnings);
  size_t decoded = 0;
  for (const gltf::PrimitiveReport& r : report.primitives) decoded += r.action != "uncompressed";
  std::printf("%s -> %s: %zu primitives, %zu decoded\n", cmd.input.c_str(), cmd.output.c_str(), report.primitives.size(), decoded);
  for (const gltf::PrimitiveReport& r : report.primitives) {
    if (r.action == "uncompressed") continue;
    std::printf("  %-26s %-9s %8" PRIu32 " vertices %8" PRIu32 " triangles", pointerText(r.mesh, r.primitive).c_str(),
                r.action.c_str(), r.vertices, r.triangles);
    if (r.levels > 0) {
      const int level = cmd.level < 0 || cmd.level >= r.levels ? r.levels - 1 : cmd.level;
      std::printf("  level %d (levels 0..%d)", level, r.levels - 1);
    }
    std::printf("\n");
  }
  return 0;
}

int runDecode(const Command& cmd) {
  if (isGltfPath(cmd.input)) return runDecodeGltf(cmd);
  if (!canSaveMesh(cmd.output) && !isGltfPath(cmd.output)) {
    throw Failure{cmd.output + ": cannot write this format (expected .obj, .off, .ply, .gltf or .glb)"};
  }
  std::vector<uint8_t> stream = loadBytes(cmd.input);
  wavemesh::DecodedMesh decoded;
  wavemesh::Status status = wavemesh::decode(stream.data(), stream.size(), &decoded, cmd.level);
  if (!status.ok()) throw Failure{"cannot decode " + cmd.input + ": " + statusText(status)};
  if (cmd.level >= decoded.level_count) {
    throw Failure{cmd.input + ": level " + std::to_string(cmd.level) + " requested but the stream has " +
                  std::to_string(decoded.level_count) + " levels (0.." +
                  std::to_string(decoded.level_count - 1) + ")"};
  }
  const int wanted = cmd.level >= 0 ? cmd.level : decoded.level_count - 1;
  if (decoded.level != wanted) {
    std::fprintf(stderr, "%s: warning: %s is truncated: decoded level %d instead of %d\n",
                 kProgram, cmd.input.c_str(), decoded.level, wanted);
  }
  if (isGltfPath(cmd.output)) {
    saveAsset(cmd.output, gltf::assetFromMesh(decoded.mesh));  // a bare stream into a plain glTF asset
  } else {
    saveMesh(cmd.output, decoded.mesh);
  }
  std::printf("%s -> %s: level %d (stream levels 0..%d), %zu vertices, %zu triangles\n",
              cmd.input.c_str(),
              cmd.output.c_str(), decoded.level, decoded.level_count - 1,
              decoded.mesh.vertexCount(), decoded.mesh.triangleCount());
  return 0;
}

void printInfoText(const std::string& path, const wavemesh::StreamInfo& info, size_t file_size) {
  std::printf("%s: Wavemesh stream version %" PRIu32 ", %d-bit positions, step %.9g, origin (%.9g, %.9g, %.9g)\n",
              path.c_str(), info.version, info.position_bits, info.step, info.origin[0],
              info.origin[1], info.origin[2]);
  std::printf("%5s %10s %10s %10s %12s %12s %8s %s\n", "level", "vertices", "triangles", "bytes",
              "conn bits", "geom bits", "bpv", "");
  uint64_t cumulative = 0;
  for (size_t i = 0; i < info.levels.size(); ++i) {
    const wavemesh::LevelInfo& l = info.levels[i];
    cumulative += l.bytes;
    std::printf("%5zu %10" PRIu32 " %10" PRIu32 " %10" PRIu64 " %12" PRIu64 " %12" PRIu64 " %8.3f %s\n",
                i, l.vertices, l.triangles, l.bytes, l.connectivity_bits, l.geometry_bits,
                bitsPerVertex(cumulative, l.vertices), l.regular ? "regular" : "");
  }
  std::printf("total: %" PRIu32 " vertices, %" PRIu32 " triangles, %zu levels, %" PRIu64
              " bytes, %.3f bpv\n",
              info.vertices, info.triangles, info.levels.size(), info.bytes,
              bitsPerVertex(info.bytes, info.vertices));
  if (file_size < info.bytes) {
    std::printf("truncated: the file has %zu of the stream's %" PRIu64
                " bytes; the levels above are the complete ones\n",
                file_size, info.bytes);
  }
}

void printInfoJson(const wavemesh::StreamInfo& info) {
  std::string out = "{";
  out += "\"vertices\":" + std::to_string(info.vertices);
  out += ",\"triangles\":" + std::to_string(info.triangles);
  out += ",\"bytes\":" + std::to_string(info.bytes);
  out += ",\"position_bits\":" + std::to_string(info.position_bits);
  char bpv[32];
  std::snprintf(bpv, sizeof bpv, "%.6f", bitsPerVertex(info.bytes, info.vertices));
  out += ",\"bpv\":";
  out += bpv;
  out += ",\"levels\":[";
  for (size_t i = 0; i < info.levels.size(); ++i) {
    const wavemesh::LevelInfo& l = info.levels[i];
    if (i) out += ",";
    out += "{\"vertices\":" + std::to_string(l.vertices);
    out += ",\"triangles\":" + std::to_string(l.triangles);
    out += ",\"bytes\":" + std::to_string(l.bytes);
    out += ",\"connectivity_bits\":" + std::to_string(l.connectivity_bits);
    out += ",\"geometry_bits\":" + std::to_string(l.geometry_bits);
    out += std::string(",\"regular\":") + (l.regular ? "true" : "false") + "}";
  }
  out += "]}\n";
  std::fputs(out.c_str(), stdout);
}

std::string joined(const gltf::Json& root, const char* key) {
  std::string out;
  if (!root.contains(key) || !root[key].is_array()) return "none";
  for (const auto& e : root[key]) {
    if (!out.empty()) out += ", ";
    out += e.is_string() ? e.get<std::string>() : e.dump();
  }
  return out.empty() ? "none" : out;
}

int runInfoGltf(const Command& cmd) {
  gltf::Asset asset = loadAsset(cmd.input, cmd.read);
  std::vector<gltf::PrimitiveInfo> primitives;
  gltf::Status status = gltf::describeAsset(asset, &primitives);
  if (!status.ok()) throw Failure{"cannot read " + cmd.input + ": " + status.error.text()};
  if (cmd.json) {
    gltf::Json out = {{"file", cmd.input}};
    out["extensionsUsed"] = asset.json.value("extensionsUsed", gltf::Json::array());
    out["extensionsRequired"] = asset.json.value("extensionsRequired", gltf::Json::array());
    out["primitives"] = gltf::Json::array();
    for (const gltf::PrimitiveInfo& p : primitives) {
      gltf::Json j = {{"mesh", p.mesh},         {"primitive", p.primitive}, {"mode", p.mode},   {"codec", p.codec},
                      {"vertices", p.vertices}, {"triangles", p.triangles}, {"bytes", p.bytes}, {"fallback", p.fallback}};
      j["levels"] = gltf::Json::array();
      for (const gltf::LevelSummary& l : p.levels)
        j["levels"].push_back({{"byteLength", l.byte_length}, {"vertices", l.vertices}, {"triangles", l.triangles}});
      out["primitives"].push_back(std::move(j));
    }
    std::printf("%s\n", out.dump().c_str());
    return 0;
  }
  std::printf("%s: glTF %s, %zu primitives; extensionsUsed: %s; extensionsRequired: %s\n", cmd.input.c_str(),
              asset.json["asset"].value("version", std::string("?")).c_str(), primitives.size(),
              joined(asset.json, "extensionsUsed").c_str(), joined(asset.json, "extensionsRequired").c_str());
  std::printf("%-26s %4s %-26s %9s %10s %10s %6s %8s\n", "primitive", "mode", "codec", "vertices", "triangles", "bytes",
              "levels", "bpv");
  for (const gltf::PrimitiveInfo& p : primitives) {
    std::printf("%-26s %4d %-26s %9" PRIu32 " %10" PRIu32 " %10" PRIu64 " %6zu %8.3f%s\n", pointerText(p.mesh, p.primitive).c_str(),
                p.mode, p.codec.c_str(), p.vertices, p.triangles, p.bytes, p.levels.size(),
                p.codec == "none" ? 0.0 : bitsPerVertex(p.bytes, p.vertices), p.fallback ? "  (fallback)" : "");
    uint64_t cumulative = 0;
    for (size_t k = 0; k < p.levels.size(); ++k) {
      cumulative += p.levels[k].byte_length;
      std::printf("    level %2zu: %9" PRIu32 " vertices %10" PRIu32 " triangles %9" PRIu64 " bytes (bytes 0..%" PRIu64 ")\n", k,
                  p.levels[k].vertices, p.levels[k].triangles, p.levels[k].byte_length, cumulative);
    }
  }
  return 0;
}

int runInfo(const Command& cmd) {
  if (isGltfPath(cmd.input)) return runInfoGltf(cmd);
  std::vector<uint8_t> stream = loadBytes(cmd.input);
  wavemesh::StreamInfo info;
  wavemesh::Status status = wavemesh::readInfo(stream.data(), stream.size(), &info);
  if (!status.ok()) throw Failure{"cannot read " + cmd.input + ": " + statusText(status)};
  if (cmd.json) {
    printInfoJson(info);
  } else {
    printInfoText(cmd.input, info, stream.size());
  }
  return 0;
}

int runCompare(const Command& cmd) {
  gltf::Asset asset = loadAsset(cmd.input, cmd.read);
  gltf::EncodeOptions options;
  options.position_bits = cmd.position_bits;
  setAttributeBits(cmd, &options);
  gltf::AssetComparison comparison;
  gltf::Status status = gltf::compareCodecs(asset, options, &comparison);
  if (!status.ok()) throw Failure{"cannot compare " + cmd.input + ": " + status.error.text()};
  const std::vector<gltf::PrimitiveComparison>& rows = comparison.primitives;
  const gltf::PrimitiveComparison& total = comparison.total;
  auto ratio = [](const gltf::CodecFigures& a, const gltf::CodecFigures& b, bool time) {
    const double x = time ? a.decode_ms : static_cast<double>(a.bytes), y = time ? b.decode_ms : static_cast<double>(b.bytes);
    return a.ok && b.ok && y > 0 ? x / y : 0.0;
  };
  if (cmd.json) {
    auto figures = [](const gltf::CodecFigures& f, uint32_t vertices) {
      gltf::Json j = {{"ok", f.ok},
                      {"compressed", f.compressed},
                      {"bytes", f.bytes},
                      {"bpv", bitsPerVertex(f.bytes, vertices)},
                      {"decode_ms", f.decode_ms}};
      if (!f.error.empty()) j["error"] = f.error;
      return j;
    };
    auto row = [&](const gltf::PrimitiveComparison& r) {
      gltf::Json j = {{"vertices", r.vertices}, {"triangles", r.triangles}, {"uncompressed_bytes", r.uncompressed_bytes}};
      if (r.mesh >= 0) {
        j["mesh"] = r.mesh;
        j["primitive"] = r.primitive;
        j["levels"] = r.levels;
      }
      j["wavemesh"] = figures(r.wavemesh, r.vertices);
      j["draco_cl7"] = figures(r.draco7, r.vertices);
      j["draco_cl10"] = figures(r.draco10, r.vertices);
      j["bytes_vs_draco_cl10"] = ratio(r.wavemesh, r.draco10, false);
      j["decode_vs_draco_cl10"] = ratio(r.wavemesh, r.draco10, true);
      return j;
    };
    gltf::Json out = {{"file", cmd.input},
                      {"position_bits", cmd.position_bits},
                      {"normal_bits", cmd.normal_bits},
                      {"texcoord_bits", cmd.texcoord_bits},
                      {"color_bits", cmd.color_bits},
                      {"generic_bits", cmd.generic_bits}};
    out["primitives"] = gltf::Json::array();
    for (const gltf::PrimitiveComparison& r : rows) out["primitives"].push_back(row(r));
    out["total"] = row(total);
    std::printf("%s\n", out.dump().c_str());
    return 0;
  }
  std::printf("%s: mesh bytes (every buffer view a primitive references) at %d-bit positions, normals %d, texcoords %d,\n"
              "colours %d, generic %d bits (0: exact); decode = median CPU time of a full decode of the stream in ms\n",
              cmd.input.c_str(), cmd.position_bits, cmd.normal_bits, cmd.texcoord_bits, cmd.color_bits, cmd.generic_bits);
  std::printf("%-26s %8s %9s %12s | %9s %7s | %9s %7s | %10s %7s | %6s %6s\n", "primitive", "vertices", "triangles",
              "uncompressed", "wavemesh", "decode", "draco cl7", "decode", "draco cl10", "decode", "bytes", "decode");
  auto print = [&](const std::string& name, const gltf::PrimitiveComparison& r) {
    std::printf("%-26s %8" PRIu32 " %9" PRIu32 " %12" PRIu64, name.c_str(), r.vertices, r.triangles, r.uncompressed_bytes);
    for (const gltf::CodecFigures* f : {&r.wavemesh, &r.draco7, &r.draco10}) {
      const int width = f == &r.draco10 ? 10 : 9;
      if (f->ok) {
        std::printf(" | %*" PRIu64 "%s %7.3f", width, f->bytes, f->compressed ? "" : "*", f->decode_ms);
      } else {
        std::printf(" | %*s %7s", width, "failed", "-");
      }
    }
    std::printf(" | %6.3f %6.3f\n", ratio(r.wavemesh, r.draco10, false), ratio(r.wavemesh, r.draco10, true));
  };
  for (const gltf::PrimitiveComparison& r : rows) print(pointerText(r.mesh, r.primitive), r);
  print("total", total);
  std::printf("(bytes, decode: Wavemesh / Draco cl10; * = left uncompressed by that codec)\n");
  for (const gltf::PrimitiveComparison& r : rows) {
    for (const auto& [name, f] : {std::pair<const char*, const gltf::CodecFigures*>{"wavemesh", &r.wavemesh},
                                  {"draco cl7", &r.draco7}, {"draco cl10", &r.draco10}}) {
      if (!f->ok) std::fprintf(stderr, "%s: %s %s failed: %s\n", kProgram, pointerText(r.mesh, r.primitive).c_str(), name, f->error.c_str());
    }
  }
  return 0;
}

int run(const Command& cmd) {
  switch (cmd.verb) {
    case Verb::kHelp:
      std::fputs(kUsage, stdout);
      return 0;
    case Verb::kEncode:
      return runEncode(cmd);
    case Verb::kDecode:
      return runDecode(cmd);
    case Verb::kInfo:
      return runInfo(cmd);
    case Verb::kCompare:
      return runCompare(cmd);
  }
  return 1;
}

// ------------------------------------------------------------------------------------------
// Batch mode (batch.cpp): every file goes through parseCommandLine and encodeGltfFile or
// decodeGltfFile, as a single-file run of "VERB IN OUT OPTIONS..." would.

Command parseArgs(const std::vector<std::string>& args) {
  std::vector<std::string> all = {kProgram};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  return parseCommandLine(static_cast<int>(argv.size()), argv.data());
}

batch::Hooks batchHooks() {
  batch::Hooks hooks;
  hooks.option_arity = [](const std::string& verb, const std::string& name) {
    for (const VerbSpec& s : verbSpecs()) {
      if (verb != s.name) continue;
      for (const OptionSpec& o : s.options)
        if (name == o.name) return o.takes_value ? 1 : 0;
    }
    return -1;
  };
  hooks.check = [](const std::vector<std::string>& args) {
    try {
      parseArgs(args);
    } catch (const UsageError& e) {
      return e.message;
    }
    return std::string();
  };
  hooks.process = [](const std::vector<std::string>& args, batch::ImageCopier* images) {
    batch::FileResult r;
    try {
      const Command cmd = parseArgs(args);
      AssetRun run = cmd.verb == Verb::kEncode ? encodeGltfFile(cmd, {}, images, &r.warnings) : decodeGltfFile(cmd, images, &r.warnings);
      for (const gltf::Issue& w : run.report.warnings) r.warnings.push_back(w.text());
      r.ok = true;
      r.bytes_in = run.input_bytes;
      r.bytes_out = fileBytes(run.written);
      r.written = run.written;
    } catch (const UsageError& e) {
      r.error = e.message;
    } catch (const Failure& e) {
      r.error = e.message;
    }
    return r;
  };
  return hooks;
}

}  // namespace

int main(int argc, char** argv) {
#ifdef __GLIBC__
  // The codec frees and allocates level-sized buffers level after level. With glibc's
  // defaults the freed memory goes back to the kernel (heap trimming, and mmap for large
  // blocks) and is faulted in again at the next level: keeping it makes an encode of a
  // 35k-vertex mesh about 12 % faster. A one-shot process loses nothing by keeping it.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
  if (batch::isBatchCommand(argc, argv)) return batch::runBatch(argc, argv, batchHooks());
  Command cmd;
  try {
    cmd = parseCommandLine(argc, argv);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: %s\n%s", kProgram, e.message.c_str(), kUsage);
    return 2;
  }
  try {
    int rc = run(cmd);
    if (std::fflush(stdout) != 0) {
      std::fprintf(stderr, "%s: error: cannot write to standard output\n", kProgram);
      return 1;
    }
    return rc;
  } catch (const Failure& e) {
    std::fprintf(stderr, "%s: error: %s\n", kProgram, e.message.c_str());
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "%s: error: out of memory\n", kProgram);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", kProgram, e.what());
  }
  return 1;
}

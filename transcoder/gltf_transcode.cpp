// gltf-transcode: converts triangle meshes to and from Wavemesh streams.
//
//   gltf-transcode encode IN OUT.wmz [--position-bits N]
//   gltf-transcode decode IN.wmz OUT [--level K]
//   gltf-transcode info IN.wmz [--json]
//
// Exit status: 0 on success, 1 on any failure (message on stderr), 2 on a usage error.
//
// Layout: parseCommandLine() is the only place that looks at argv; it fills a Command that
// the verb functions (runEncode, runDecode, runInfo) take. Mesh files go through
// loadMesh()/saveMesh(), the single place that picks a file format, so new formats (glTF)
// plug in there without touching the verbs.
#include <unistd.h>

#include <charconv>
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "mesh_io.h"
#include "wavemesh/wavemesh.h"

namespace {

constexpr const char* kProgram = "gltf-transcode";

constexpr const char* kUsage =
    "usage:\n"
    "  gltf-transcode encode IN OUT.wmz [--position-bits N]\n"
    "      Compress a mesh (.obj .off .ply .stl) into a Wavemesh stream.\n"
    "      --position-bits N  bits per coordinate of the quantization grid, 8..24 (default 14)\n"
    "  gltf-transcode decode IN.wmz OUT [--level K]\n"
    "      Decompress a stream into a mesh file (.obj .off .ply).\n"
    "      --level K          level to decode, 0 being the base mesh (default: the full mesh)\n"
    "  gltf-transcode info IN.wmz [--json]\n"
    "      Show the levels of a stream.\n"
    "      --json             print one JSON object instead of a table\n"
    "  gltf-transcode --help\n"
    "\n"
    "Exit status: 0 success, 1 failure, 2 usage error.\n";

// ------------------------------------------------------------------------------------------
// Command line

enum class Verb { kHelp, kEncode, kDecode, kInfo };

struct Command {
  Verb verb = Verb::kHelp;
  std::string input;
  std::string output;
  int position_bits = 14;  // encode
  int level = -1;          // decode: -1 = the full mesh
  bool json = false;       // info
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
      {"encode", Verb::kEncode, 2, {{"--position-bits", true}}},
      {"decode", Verb::kDecode, 2, {{"--level", true}}},
      {"info", Verb::kInfo, 1, {{"--json", false}}},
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
  for (const auto& [name, value] : options) {
    if (name == "--position-bits") cmd.position_bits = parseInteger(name, value, 8, 24);
    if (name == "--level") cmd.level = parseInteger(name, value, 0, INT32_MAX);
    if (name == "--json") cmd.json = true;
  }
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
                                       "trailing bytes"};
  size_t code = static_cast<size_t>(s.code);
  std::string name = code < sizeof kNames / sizeof kNames[0] ? kNames[code] : "error";
  return s.message.empty() ? name : s.message;
}

// ------------------------------------------------------------------------------------------
// Files. loadMesh/saveMesh are where every mesh format is chosen (glTF will join here).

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

double bitsPerVertex(uint64_t bytes, uint64_t vertices) {
  return vertices ? 8.0 * static_cast<double>(bytes) / static_cast<double>(vertices) : 0.0;
}

// "\rencoding 42%" on stderr while a terminal is watching; cleared when done.
class ProgressLine {
 public:
  ProgressLine() : enabled_(::isatty(2) == 1) {}
  ~ProgressLine() { clear(); }
  std::function<void(double)> callback() {
    if (!enabled_) return {};
    return [this](double fraction) {
      int percent = static_cast<int>(fraction * 100.0);
      if (percent < 0) percent = 0;
      if (percent > 100) percent = 100;
      if (percent == last_) return;
      last_ = percent;
      std::fprintf(stderr, "\rencoding %d%%", percent);
      std::fflush(stderr);
      shown_ = true;
    };
  }
  void clear() {
    if (!shown_) return;
    std::fprintf(stderr, "\r%*s\r", 16, "");
    std::fflush(stderr);
    shown_ = false;
  }

 private:
  bool enabled_;
  bool shown_ = false;
  int last_ = -1;
};

// ------------------------------------------------------------------------------------------
// Verbs

int runEncode(const Command& cmd) {
  wavemesh::Mesh mesh = loadMesh(cmd.input);
  wavemesh::EncodeOptions options;
  options.position_bits = cmd.position_bits;
  ProgressLine progress;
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

int runDecode(const Command& cmd) {
  if (!canSaveMesh(cmd.output)) {
    throw Failure{cmd.output + ": cannot write this format (expected .obj, .off or .ply)"};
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
  saveMesh(cmd.output, decoded.mesh);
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

int runInfo(const Command& cmd) {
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
  }
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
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

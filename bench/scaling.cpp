#include "scaling.h"

#include <fcntl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include "bench_options.h"
#include "input_mesh.h"
#include "grid_lossless_check.h"
#include "measure.h"
#include "sphere_mesh.h"
#include "text_format.h"
#include "wavemesh/wavemesh.h"

namespace wmbench {

namespace fs = std::filesystem;

const char* const kScalingChildFlag = "--internal-scaling-child";

namespace {

// A "VmXXX:  N kB" line of /proc/self/status, in bytes; 0 when unavailable.
uint64_t procStatusBytes(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const size_t key_len = std::strlen(key);
  while (std::getline(in, line)) {
    if (line.compare(0, key_len, key) == 0 && line.size() > key_len && line[key_len] == ':') {
      return std::strtoull(line.c_str() + key_len + 1, nullptr, 10) * 1024;
    }
  }
  return 0;
}

// The generated mesh goes to the child through a temporary file in this raw format (magic,
// the two array sizes, the arrays), which the child reads back exactly, much faster than a
// text mesh format would.
constexpr char kMeshFileMagic[8] = {'W', 'M', 'B', 'M', 'E', 'S', 'H', '1'};

bool writeRawMesh(const std::string& path, const wavemesh::Mesh& mesh) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  const uint64_t counts[2] = {mesh.positions.size(), mesh.indices.size()};
  out.write(kMeshFileMagic, sizeof kMeshFileMagic);
  out.write(reinterpret_cast<const char*>(counts), sizeof counts);
  out.write(reinterpret_cast<const char*>(mesh.positions.data()),
            static_cast<std::streamsize>(mesh.positions.size() * sizeof(float)));
  out.write(reinterpret_cast<const char*>(mesh.indices.data()),
            static_cast<std::streamsize>(mesh.indices.size() * sizeof(uint32_t)));
  out.close();
  return static_cast<bool>(out);
}

bool readRawMesh(const std::string& path, wavemesh::Mesh* mesh) {
  std::ifstream in(path, std::ios::binary);
  char magic[sizeof kMeshFileMagic];
  uint64_t counts[2];
  if (!in.read(magic, sizeof magic) || std::memcmp(magic, kMeshFileMagic, sizeof magic) != 0 ||
      !in.read(reinterpret_cast<char*>(counts), sizeof counts)) {
    return false;
  }
  mesh->positions.resize(counts[0]);
  mesh->indices.resize(counts[1]);
  in.read(reinterpret_cast<char*>(mesh->positions.data()),
          static_cast<std::streamsize>(counts[0] * sizeof(float)));
  in.read(reinterpret_cast<char*>(mesh->indices.data()),
          static_cast<std::streamsize>(counts[1] * sizeof(uint32_t)));
  return static_cast<bool>(in);
}

// In the child: encodes once, decodes once, checks, and prints one line of key=value figures
// to stdout ("ok ..." or "error MESSAGE").
int runScalingChild(const std::string& mesh_file, int bits, int effort) {
  wavemesh::Mesh mesh;
  if (!readRawMesh(mesh_file, &mesh)) {
    std::printf("error cannot read %s\n", mesh_file.c_str());
    return 1;
  }
  const wavemesh::EncodeOptions options = benchEncodeOptions(bits, effort);
  std::vector<uint8_t> stream;
  wavemesh::StreamInfo info;

  const uint64_t hwm_before = procStatusBytes("VmHWM");
  const Clock::time_point encode_start = Clock::now();
  const wavemesh::Status encoded = wavemesh::encode(mesh, options, &stream, &info);
  const double encode_ms = msSince(encode_start);
  const uint64_t hwm_after = procStatusBytes("VmHWM");
  if (!encoded.ok()) {
    std::printf("error wavemesh encode: %s\n", encoded.message.c_str());
    return 1;
  }

  wavemesh::DecodedMesh decoded;
  const Clock::time_point decode_start = Clock::now();
  const wavemesh::Status status = wavemesh::decode(stream.data(), stream.size(), &decoded);
  const double decode_ms = msSince(decode_start);
  if (!status.ok()) {
    std::printf("error wavemesh decode: %s\n", status.message.c_str());
    return 1;
  }
  const CompactMesh input = compact(mesh);
  std::string why;
  const bool lossless = checkLossless(input, bits, decoded, &why);
  if (!lossless) std::fprintf(stderr, "wavemesh-bench: generated mesh not lossless: %s\n", why.c_str());
  std::printf("ok vertices=%zu triangles=%zu levels=%zu bytes=%zu encode_ms=%.6f decode_ms=%.6f "
              "hwm_before=%llu hwm_after=%llu lossless=%d\n",
              input.vertexCount(), input.triangleCount(), info.levels.size(), stream.size(),
              encode_ms, decode_ms, static_cast<unsigned long long>(hwm_before),
              static_cast<unsigned long long>(hwm_after), lossless ? 1 : 0);
  return 0;
}

std::string selfExecutable() {
  std::vector<char> buf(4096);
  const ssize_t n = readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n <= 0) return {};
  return std::string(buf.data(), static_cast<size_t>(n));
}

// Runs the child mode in a new process and returns what it printed on stdout.
bool runChild(const std::string& exe, const std::string& mesh_file, int bits, int effort, std::string* output,
              std::string* error) {
  int fds[2];
  if (pipe(fds) != 0) {
    *error = std::string("pipe: ") + std::strerror(errno);
    return false;
  }
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) {
    *error = std::string("fork: ") + std::strerror(errno);
    close(fds[0]);
    close(fds[1]);
    return false;
  }
  if (pid == 0) {
    dup2(fds[1], STDOUT_FILENO);
    close(fds[0]);
    close(fds[1]);
    const std::string bits_arg = std::to_string(bits), effort_arg = std::to_string(effort);
    execl(exe.c_str(), exe.c_str(), kScalingChildFlag, mesh_file.c_str(), bits_arg.c_str(),
          effort_arg.c_str(), static_cast<char*>(nullptr));
    std::fprintf(stderr, "wavemesh-bench: exec %s: %s\n", exe.c_str(), std::strerror(errno));
    _exit(127);
  }
  close(fds[1]);
  char buf[4096];
  ssize_t n;
  while ((n = read(fds[0], buf, sizeof buf)) != 0) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    output->append(buf, static_cast<size_t>(n));
  }
  close(fds[0]);
  int wstatus = 0;
  while (waitpid(pid, &wstatus, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(wstatus) || WEXITSTATUS(wstatus) != 0) {
    *error = WIFSIGNALED(wstatus) ? format("child killed by signal %d", WTERMSIG(wstatus))
                                  : format("child exited with status %d", WEXITSTATUS(wstatus));
    if (output->compare(0, 6, "error ") == 0) {
      *error += ": " + output->substr(6, output->find('\n') - 6);
    }
    return false;
  }
  return true;
}

// Writes the generated mesh to a temporary file for the child; empty on failure (`error` set).
std::string writeMeshForChild(const std::string& name, uint32_t vertices, uint64_t seed,
                              std::string* error) {
  wmbench::SphereMeshStats stats;
  const Clock::time_point start = Clock::now();
  const wavemesh::Mesh mesh = generateSphereMesh(vertices, seed, &stats);
  progress(format("%s: %u vertices, %u triangles, valence %u..%u, %llu flips, %.0f ms",
                  name.c_str(), stats.vertices, stats.triangles, stats.min_valence,
                  stats.max_valence, static_cast<unsigned long long>(stats.flips),
                  msSince(start)));
  std::error_code ec;
  fs::path dir = fs::temp_directory_path(ec);
  if (ec) dir = "/tmp";
  std::string tmpl = (dir / "wavemesh-bench-XXXXXX").string();
  const int fd = mkstemp(tmpl.data());
  if (fd < 0) {
    *error = std::string("mkstemp: ") + std::strerror(errno);
    return {};
  }
  close(fd);
  if (!writeRawMesh(tmpl, mesh)) {
    *error = "cannot write " + tmpl;
    std::remove(tmpl.c_str());
    return {};
  }
  return tmpl;
}

// Reads the child's "ok key=value ..." line into `row`.
void parseChildOutput(const std::string& output, ScalingRow* row) {
  std::istringstream in(output);
  std::string word;
  in >> word;
  if (word != "ok") {
    row->error = "unexpected child output: " + output;
    return;
  }
  while (in >> word) {
    const size_t eq = word.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = word.substr(0, eq);
    const char* value = word.c_str() + eq + 1;
    if (key == "vertices") row->vertices = std::strtoull(value, nullptr, 10);
    if (key == "triangles") row->triangles = std::strtoull(value, nullptr, 10);
    if (key == "levels") row->levels = std::atoi(value);
    if (key == "bytes") row->bytes = std::strtoull(value, nullptr, 10);
    if (key == "encode_ms") row->encode_ms = std::strtod(value, nullptr);
    if (key == "decode_ms") row->decode_ms = std::strtod(value, nullptr);
    if (key == "hwm_before") row->hwm_before = std::strtoull(value, nullptr, 10);
    if (key == "hwm_after") row->hwm_after = std::strtoull(value, nullptr, 10);
    if (key == "lossless") row->lossless = std::atoi(value) == 1;
  }
  if (row->vertices == 0) {
    row->error = "child reported no vertices";
    return;
  }
  const double v = static_cast<double>(row->vertices);
  row->bpv = 8.0 * static_cast<double>(row->bytes) / v;
  row->encode_us_per_vertex = row->encode_ms * 1000.0 / v;
  if (row->hwm_before > 0 && row->hwm_after >= row->hwm_before) {
    row->encode_peak_bytes_per_vertex = static_cast<double>(row->hwm_after - row->hwm_before) / v;
  }
  row->ok = true;
  if (!row->lossless) row->error = "not lossless";
}

ScalingRow scalingCase(const std::string& name, uint32_t vertices, uint64_t seed, int bits, int effort,
                       const std::string& exe) {
  ScalingRow row;
  row.name = name;
  row.target_vertices = vertices;
  progress(format("generating %s (%u vertices)", name.c_str(), vertices));
  const std::string mesh_file = writeMeshForChild(name, vertices, seed, &row.error);
  if (mesh_file.empty()) return row;
  progress(format("%s: encoding and decoding in a child process", name.c_str()));
  std::string output, error;
  const bool ran = runChild(exe, mesh_file, bits, effort, &output, &error);
  std::remove(mesh_file.c_str());
  if (!ran) {
    row.error = error;
    return row;
  }
  parseChildOutput(output, &row);
  return row;
}

}  // namespace

int scalingChildMain(int argc, char** argv) {
  int bits = 0, effort = 0;
  if (argc != 5 || !parseInt(argv[3], 8, 24, &bits) || !parseInt(argv[4], 0, 1, &effort)) {
    std::fprintf(stderr, "wavemesh-bench: bad %s arguments\n", kScalingChildFlag);
    return 2;
  }
  return runScalingChild(argv[2], bits, effort);
}

std::vector<ScalingRow> runScalingTest(int bits, int effort) {
  std::vector<ScalingRow> rows;
  const std::string exe = selfExecutable();
  // The 1M case first; each case runs in a fresh process anyway.
  const std::pair<const char*, uint32_t> cases[] = {{"sphere-1m", 1000000}, {"sphere-50k", 50000}};
  for (const auto& c : cases) {
    if (exe.empty()) {
      ScalingRow row;
      row.name = c.first;
      row.target_vertices = c.second;
      row.error = "cannot find the bench executable (/proc/self/exe)";
      rows.push_back(row);
    } else {
      rows.push_back(scalingCase(c.first, c.second, 20030914, bits, effort, exe));
    }
    if (!rows.back().error.empty()) progress(rows.back().name + ": " + rows.back().error);
  }
  return rows;
}

double scalingRatio(const std::vector<ScalingRow>& rows) {
  const ScalingRow* small = nullptr;
  const ScalingRow* large = nullptr;
  for (const ScalingRow& r : rows) {
    if (!r.ok) continue;
    if (!small || r.vertices < small->vertices) small = &r;
    if (!large || r.vertices > large->vertices) large = &r;
  }
  if (!small || !large || small == large) return kNaN;
  return ratio(large->encode_us_per_vertex, small->encode_us_per_vertex);
}

}  // namespace wmbench

// wavemesh-bench: compares Wavemesh with Draco (compression levels 7 and 10) on the same
// meshes, in one process, at the same number of quantization bits, and checks that Wavemesh
// is lossless on the quantization grid. With --generated-1m it also measures how encoding
// time and memory scale from 50k to 1M vertices on generated meshes.
//
//   wavemesh-bench [--bits N[,N...]] [--runs R] [--json OUT.json] [--markdown OUT.md]
//                  [--rate-distortion DIR] [--generated-1m] FILES...
//
// With several bit depths every mesh is benchmarked at each, and a summary table of the size
// ratios Wavemesh / Draco cl10 across bit depths follows the per-bit-depth tables. With
// --rate-distortion, every level of the stream (default and midpoint-only prediction) and
// Draco cl10's decoded mesh are measured against the original (symmetric RMS and Hausdorff
// distances, mesh_distance.h) and tabulated against the bytes received, with an SVG plot per
// mesh and bit depth in DIR.
//
// Tables go to stdout, progress to stderr. Exit status: 0 when every mesh was read, encoded
// and decoded losslessly; 1 otherwise; 2 on a usage error.
#include <fcntl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "draco/compression/decode.h"
#include "draco/compression/encode.h"
#include "draco/mesh/mesh.h"
#include "mesh_distance.h"
#include "mesh_io.h"
#include "sphere_mesh.h"
#include "wavemesh/wavemesh.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kChildFlag = "--internal-scaling-child";

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double ratio(double a, double b) {
  return (std::isfinite(a) && std::isfinite(b) && b > 0) ? a / b : kNaN;
}

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
  char buf[512];
  va_list args, again;
  va_start(args, fmt);
  va_copy(again, args);
  const int n = std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  std::string out;
  if (n >= 0 && static_cast<size_t>(n) < sizeof buf) {
    out.assign(buf, static_cast<size_t>(n));
  } else if (n >= 0) {  // longer than the buffer: format again at full length
    out.resize(static_cast<size_t>(n) + 1);
    std::vsnprintf(&out[0], out.size(), fmt, again);
    out.resize(static_cast<size_t>(n));
  }
  va_end(again);
  return out;
}

// Fixed-point with `digits` decimals, "-" for a missing figure.
std::string fixed(double x, int digits) {
  if (!std::isfinite(x)) return "-";
  return format("%.*f", digits, x);
}

// Milliseconds with about three significant digits.
std::string millis(double ms) {
  if (!std::isfinite(ms)) return "-";
  return fixed(ms, ms < 10 ? 3 : ms < 1000 ? 2 : 1);
}

void progress(const std::string& message) { std::fprintf(stderr, "wavemesh-bench: %s\n", message.c_str()); }

// ---------------------------------------------------------------------------------------------
// Peak memory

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

// ---------------------------------------------------------------------------------------------
// Input meshes

// The triangles of a mesh over its referenced vertices only, renumbered in file order.
struct CompactMesh {
  std::vector<float> positions;   // 3 per vertex
  std::vector<uint32_t> indices;  // 3 per triangle
  size_t vertexCount() const { return positions.size() / 3; }
  size_t triangleCount() const { return indices.size() / 3; }
};

CompactMesh compact(const wavemesh::Mesh& mesh) {
  const uint32_t kUnused = std::numeric_limits<uint32_t>::max();
  std::vector<uint32_t> remap(mesh.vertexCount(), kUnused);
  CompactMesh out;
  out.indices.reserve(mesh.indices.size());
  uint32_t next = 0;
  for (uint32_t v : mesh.indices) {
    if (remap[v] == kUnused) {
      remap[v] = next++;
      out.positions.insert(out.positions.end(), mesh.positions.begin() + 3 * size_t{v},
                           mesh.positions.begin() + 3 * size_t{v} + 3);
    }
    out.indices.push_back(remap[v]);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Lossless check, independent of the codec's own bookkeeping

// Quantizes on Draco's grid: origin at the bounding-box minimum, one scale for all axes
// from the largest extent, q = floor((x - min) * ((2^bits - 1) / range) + 0.5).
std::vector<uint32_t> quantize(const CompactMesh& mesh, int bits) {
  const size_t n = mesh.vertexCount();
  std::vector<uint32_t> q(3 * n, 0);
  if (n == 0) return q;
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a) lo[a] = hi[a] = mesh.positions[a];
  for (size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      const double x = mesh.positions[3 * i + a];
      lo[a] = std::min(lo[a], x);
      hi[a] = std::max(hi[a], x);
    }
  }
  const double range = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  if (!(range > 0)) return q;
  const double scale = static_cast<double>((uint64_t{1} << bits) - 1) / range;
  for (size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      const double x = mesh.positions[3 * i + a];
      q[3 * i + a] = static_cast<uint32_t>(std::floor((x - lo[a]) * scale + 0.5));
    }
  }
  return q;
}

using TriangleKey = std::array<uint32_t, 9>;

// The triangle as its three grid positions, rotated to the lexicographically smallest of its
// three rotations (orientation kept).
TriangleKey triangleKey(const uint32_t* grid, uint32_t a, uint32_t b, uint32_t c) {
  const uint32_t corners[3] = {a, b, c};
  TriangleKey best{};
  for (int r = 0; r < 3; ++r) {
    TriangleKey key;
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = corners[(r + k) % 3];
      for (int axis = 0; axis < 3; ++axis) key[3 * k + axis] = grid[3 * size_t{v} + axis];
    }
    if (r == 0 || key < best) best = key;
  }
  return best;
}

// Whether `decoded` holds the input's triangles on the grid, as a multiset, and as many
// vertices as the input references. `why` receives the first difference found.
bool checkLossless(const CompactMesh& input, int bits, const wavemesh::DecodedMesh& decoded,
                   std::string* why) {
  const size_t dv = decoded.mesh.vertexCount();
  if (decoded.grid_positions.size() != 3 * dv) {
    *why = format("decoded mesh has %zu grid coordinates for %zu vertices",
                  decoded.grid_positions.size(), dv);
    return false;
  }
  if (dv != input.vertexCount()) {
    *why = format("decoded %zu vertices, input references %zu", dv, input.vertexCount());
    return false;
  }
  if (decoded.mesh.triangleCount() != input.triangleCount() ||
      decoded.mesh.indices.size() % 3 != 0) {
    *why = format("decoded %zu triangles, input has %zu", decoded.mesh.triangleCount(),
                  input.triangleCount());
    return false;
  }
  for (uint32_t v : decoded.mesh.indices) {
    if (v >= dv) {
      *why = format("decoded index %u out of range (%zu vertices)", v, dv);
      return false;
    }
  }
  const std::vector<uint32_t> grid = quantize(input, bits);
  const size_t t = input.triangleCount();
  std::vector<TriangleKey> expected(t), got(t);
  for (size_t i = 0; i < t; ++i) {
    const uint32_t* in = &input.indices[3 * i];
    const uint32_t* out = &decoded.mesh.indices[3 * i];
    expected[i] = triangleKey(grid.data(), in[0], in[1], in[2]);
    got[i] = triangleKey(decoded.grid_positions.data(), out[0], out[1], out[2]);
  }
  std::sort(expected.begin(), expected.end());
  std::sort(got.begin(), got.end());
  const auto mismatch = std::mismatch(expected.begin(), expected.end(), got.begin());
  if (mismatch.first != expected.end()) {
    const TriangleKey& e = *mismatch.first;
    *why = format("triangle multisets differ (first: expected (%u %u %u)(%u %u %u)(%u %u %u))",
                  e[0], e[1], e[2], e[3], e[4], e[5], e[6], e[7], e[8]);
    return false;
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// Draco

std::unique_ptr<draco::Mesh> toDraco(const CompactMesh& mesh) {
  auto out = std::make_unique<draco::Mesh>();
  const size_t n = mesh.vertexCount();
  out->set_num_points(static_cast<uint32_t>(n));
  draco::GeometryAttribute position;
  position.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false,
                sizeof(float) * 3, 0);
  const int id = out->AddAttribute(position, true, static_cast<uint32_t>(n));
  draco::PointAttribute* attribute = out->attribute(id);
  for (size_t i = 0; i < n; ++i) {
    attribute->SetAttributeValue(draco::AttributeValueIndex(static_cast<uint32_t>(i)),
                                 &mesh.positions[3 * i]);
  }
  const size_t t = mesh.triangleCount();
  out->SetNumFaces(t);
  for (size_t i = 0; i < t; ++i) {
    const uint32_t* f = &mesh.indices[3 * i];
    out->SetFace(draco::FaceIndex(static_cast<uint32_t>(i)),
                 {{draco::PointIndex(f[0]), draco::PointIndex(f[1]), draco::PointIndex(f[2])}});
  }
  return out;
}

struct DracoFigures {
  bool ok = false;
  std::string error;
  uint64_t bytes = 0;
  double bpv = kNaN;
  double encode_ms = kNaN;
  double decode_ms = kNaN;
  uint64_t decoded_faces = 0;
};

DracoFigures runDraco(const draco::Mesh& mesh, size_t vertices, int bits, int level, int runs) {
  DracoFigures f;
  std::vector<char> stream;
  std::vector<double> times;
  for (int r = 0; r < runs; ++r) {
    draco::Encoder encoder;
    encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, bits);
    encoder.SetSpeedOptions(10 - level, 10 - level);
    draco::EncoderBuffer buffer;
    const Clock::time_point start = Clock::now();
    const draco::Status status = encoder.EncodeMeshToBuffer(mesh, &buffer);
    times.push_back(msSince(start));
    if (!status.ok()) {
      f.error = "draco encode: " + status.error_msg_string();
      return f;
    }
    if (r + 1 == runs) stream.assign(buffer.data(), buffer.data() + buffer.size());
  }
  f.encode_ms = median(times);
  f.bytes = stream.size();
  f.bpv = vertices ? 8.0 * static_cast<double>(f.bytes) / static_cast<double>(vertices) : kNaN;
  times.clear();
  for (int r = 0; r < runs; ++r) {
    draco::DecoderBuffer buffer;
    buffer.Init(stream.data(), stream.size());
    draco::Decoder decoder;
    const Clock::time_point start = Clock::now();
    auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
    times.push_back(msSince(start));
    if (!decoded.ok()) {
      f.error = "draco decode: " + decoded.status().error_msg_string();
      return f;
    }
    f.decoded_faces = decoded.value()->num_faces();
  }
  f.decode_ms = median(times);
  f.ok = true;
  return f;
}

// ---------------------------------------------------------------------------------------------
// One corpus mesh

struct MeshRow {
  std::string name;
  std::string path;
  bool read_ok = false;
  std::string error;  // first failure (read, encode, decode, lossless), empty when all is well
  uint64_t vertices = 0;
  uint64_t triangles = 0;

  bool wm_ok = false;  // encoded and decoded
  int levels = 0;
  uint64_t base_vertices = 0;
  uint64_t wm_bytes = 0;
  double wm_bpv = kNaN, conn_bpv = kNaN, geom_bpv = kNaN;
  double wm_encode_ms = kNaN, wm_decode_ms = kNaN;
  bool lossless = false;

  DracoFigures cl7, cl10;
  double size_ratio = kNaN, encode_ratio = kNaN, decode_ratio = kNaN;
};

void fail(MeshRow* row, const std::string& message) {
  if (row->error.empty()) row->error = message;
  progress(row->name + ": " + message);
}

// A mesh file as read, once for all the bit depths of a run.
struct InputMesh {
  std::string path;
  std::string name;  // file name
  bool ok = false;
  std::string error;    // why it could not be read
  wavemesh::Mesh mesh;  // as read
  CompactMesh input;    // its referenced vertices and triangles
};

InputMesh readInput(const std::string& path) {
  InputMesh in;
  in.path = path;
  in.name = fs::path(path).filename().string();
  progress("reading " + path);
  std::string error;
  if (!meshio::readMesh(path, &in.mesh, &error)) {
    in.error = "read: " + error;
    progress(in.name + ": " + in.error);
    return in;
  }
  in.ok = true;
  in.input = compact(in.mesh);
  progress(format("%s: %zu vertices, %zu triangles", in.name.c_str(), in.input.vertexCount(),
                  in.input.triangleCount()));
  return in;
}

MeshRow benchMesh(const InputMesh& in, int bits, int runs, int effort) {
  MeshRow row;
  row.path = in.path;
  row.name = in.name;
  if (!in.ok) {
    row.error = in.error;
    return row;
  }
  row.read_ok = true;
  const wavemesh::Mesh& mesh = in.mesh;
  const CompactMesh& input = in.input;
  row.vertices = input.vertexCount();
  row.triangles = input.triangleCount();
  const double v = static_cast<double>(row.vertices);
  progress(format("%s: %d bits", row.name.c_str(), bits));

  // Wavemesh.
  wavemesh::EncodeOptions options;
  options.position_bits = bits;
  options.effort = effort;
  std::vector<uint8_t> stream;
  wavemesh::StreamInfo info;
  std::vector<double> times;
  bool encoded = true;
  for (int r = 0; r < runs && encoded; ++r) {
    std::vector<uint8_t> out;
    wavemesh::StreamInfo run_info;
    const Clock::time_point start = Clock::now();
    const wavemesh::Status status = wavemesh::encode(mesh, options, &out, &run_info);
    times.push_back(msSince(start));
    if (!status.ok()) {
      fail(&row, "wavemesh encode: " + status.message);
      encoded = false;
    } else if (r + 1 == runs) {
      stream = std::move(out);
      info = std::move(run_info);
    }
  }
  if (encoded) {
    row.wm_encode_ms = median(times);
    row.levels = static_cast<int>(info.levels.size());
    row.base_vertices = info.levels.empty() ? 0 : info.levels[0].vertices;
    row.wm_bytes = info.bytes;
    uint64_t conn_bits = 0, geom_bits = 0;
    for (const wavemesh::LevelInfo& level : info.levels) {
      conn_bits += level.connectivity_bits;
      geom_bits += level.geometry_bits;
    }
    if (v > 0) {
      row.wm_bpv = 8.0 * static_cast<double>(row.wm_bytes) / v;
      row.conn_bpv = static_cast<double>(conn_bits) / v;
      row.geom_bpv = static_cast<double>(geom_bits) / v;
    }
    if (info.bytes != stream.size()) {
      progress(format("%s: warning: StreamInfo.bytes = %llu but the stream has %zu bytes",
                      row.name.c_str(), static_cast<unsigned long long>(info.bytes),
                      stream.size()));
    }

    times.clear();
    wavemesh::DecodedMesh decoded;
    bool ok = true;
    for (int r = 0; r < runs && ok; ++r) {
      wavemesh::DecodedMesh out;
      const Clock::time_point start = Clock::now();
      const wavemesh::Status status = wavemesh::decode(stream.data(), stream.size(), &out);
      times.push_back(msSince(start));
      if (!status.ok()) {
        fail(&row, "wavemesh decode: " + status.message);
        ok = false;
      } else if (r + 1 == runs) {
        decoded = std::move(out);
      }
    }
    if (ok) {
      row.wm_ok = true;
      row.wm_decode_ms = median(times);
      std::string why;
      row.lossless = checkLossless(input, bits, decoded, &why);
      if (!row.lossless) fail(&row, "not lossless: " + why);
    }
  }

  // Draco (which crashes on non-finite coordinates: those meshes are skipped).
  const bool finite = std::all_of(input.positions.begin(), input.positions.end(),
                                  [](float x) { return std::isfinite(x); });
  const std::unique_ptr<draco::Mesh> draco_mesh = finite ? toDraco(input) : nullptr;
  for (int level : {7, 10}) {
    progress(format("%s: draco cl%d", row.name.c_str(), level));
    DracoFigures f;
    if (!draco_mesh) {
      f.error = "draco skipped: non-finite coordinates";
    } else {
      f = runDraco(*draco_mesh, row.vertices, bits, level, runs);
    }
    if (!f.ok) {
      progress(row.name + ": " + f.error);
    } else if (f.decoded_faces != row.triangles) {
      progress(format("%s: note: draco cl%d decodes %llu of the %llu triangles", row.name.c_str(),
                      level, static_cast<unsigned long long>(f.decoded_faces),
                      static_cast<unsigned long long>(row.triangles)));
    }
    (level == 7 ? row.cl7 : row.cl10) = std::move(f);
  }
  if (row.wm_ok && row.cl10.ok) {
    row.size_ratio = ratio(static_cast<double>(row.wm_bytes), static_cast<double>(row.cl10.bytes));
    row.encode_ratio = ratio(row.wm_encode_ms, row.cl10.encode_ms);
    row.decode_ratio = ratio(row.wm_decode_ms, row.cl10.decode_ms);
  }
  return row;
}

// ---------------------------------------------------------------------------------------------
// Rate-distortion: every level of a stream against the original surface

// One point of a rate-distortion curve. Distances are symmetric (see mesh_distance.h) and
// divided by the bounding-box diagonal of the original's referenced vertices.
struct RdPoint {
  int level = 0;
  uint64_t vertices = 0;
  uint64_t triangles = 0;
  uint64_t bytes = 0;  // received: header + base + the chunks of the levels up to this one
  double bpv = kNaN;   // 8 * bytes / input vertices
  double rms = kNaN;
  double hausdorff = kNaN;
  double rms_to_original = kNaN, max_to_original = kNaN;      // samples of the level mesh
  double rms_from_original = kNaN, max_from_original = kNaN;  // samples of the original
};

struct RdCurve {
  bool ok = false;
  std::string error;
  std::vector<RdPoint> points;  // by level, bytes increasing
};

struct RdResult {
  std::string name;
  std::string path;
  int bits = 0;
  uint64_t vertices = 0;  // referenced vertices of the input
  double diagonal = kNaN;
  RdCurve adaptive, midpoint;
  bool draco_ok = false;
  std::string draco_error;
  RdPoint draco;  // level unused
  // The midpoint curve's RMS at each adaptive level's bytes (NaN: before its first point).
  std::vector<double> midpoint_at_adaptive;
  size_t checked = 0;
  std::vector<int> equal_levels, above_levels;  // adaptive levels level with / above midpoint
  bool same_pyramid = false;  // the same vertex and triangle counts at every level
  size_t meshes_measured = 0;  // distinct level meshes measured (Draco's not counted)
  size_t meshes_reused = 0;    // level meshes equal to one measured before, distances reused
  double seconds = kNaN;
  std::string svg_path;  // written plot, empty if none
};

void measureDistance(const std::vector<float>& positions, const std::vector<uint32_t>& indices,
                     const wmbench::Surface& original, RdPoint* p) {
  const wmbench::Surface level(positions, indices);
  const wmbench::MeshDistance d = wmbench::meshDistance(level, original);
  const double diagonal = original.boundingBoxDiagonal();
  const double scale = diagonal > 0 ? 1.0 / diagonal : kNaN;
  p->rms = d.rms * scale;
  p->hausdorff = d.hausdorff * scale;
  p->rms_to_original = d.a_to_b.rms * scale;
  p->max_to_original = d.a_to_b.max * scale;
  p->rms_from_original = d.b_to_a.rms * scale;
  p->max_from_original = d.b_to_a.max * scale;
}

// Level meshes already measured against the original, to measure each distinct one once: the
// two predictors usually give the same pyramid, whose level meshes are then equal (same
// positions, same triangles in the same order) and so are their distances.
class DistanceCache {
 public:
  explicit DistanceCache(const wmbench::Surface& original) : original_(original) {}

  void measure(const wavemesh::Mesh& mesh, RdPoint* p) {
    const uint64_t h = hash(mesh);
    for (const Entry& e : entries_) {
      if (e.hash == h && e.mesh.positions == mesh.positions && e.mesh.indices == mesh.indices) {
        copyDistances(e.point, p);
        ++reused_;
        return;
      }
    }
    measureDistance(mesh.positions, mesh.indices, original_, p);
    entries_.push_back({h, mesh, *p});
  }
  size_t measured() const { return entries_.size(); }
  size_t reused() const { return reused_; }

 private:
  struct Entry {
    uint64_t hash;
    wavemesh::Mesh mesh;
    RdPoint point;
  };
  static uint64_t hash(const wavemesh::Mesh& mesh) {  // FNV-1a over the bytes
    uint64_t h = 14695981039346656037ull;
    auto add = [&h](const void* data, size_t size) {
      const unsigned char* b = static_cast<const unsigned char*>(data);
      for (size_t i = 0; i < size; ++i) h = (h ^ b[i]) * 1099511628211ull;
    };
    add(mesh.positions.data(), mesh.positions.size() * sizeof(float));
    add(mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t));
    return h;
  }
  static void copyDistances(const RdPoint& from, RdPoint* to) {
    to->rms = from.rms;
    to->hausdorff = from.hausdorff;
    to->rms_to_original = from.rms_to_original;
    to->max_to_original = from.max_to_original;
    to->rms_from_original = from.rms_from_original;
    to->max_from_original = from.max_from_original;
  }

  const wmbench::Surface& original_;
  std::vector<Entry> entries_;
  size_t reused_ = 0;
};

// Encodes with `prediction` and measures the mesh of every level against the original.
RdCurve rdCurve(const InputMesh& in, int bits, int effort, wavemesh::EncodeOptions::Prediction prediction,
                DistanceCache* cache) {
  RdCurve curve;
  wavemesh::EncodeOptions options;
  options.position_bits = bits;
  options.effort = effort;
  options.prediction = prediction;
  std::vector<uint8_t> stream;
  wavemesh::StreamInfo info;
  const wavemesh::Status status = wavemesh::encode(in.mesh, options, &stream, &info);
  if (!status.ok()) {
    curve.error = "wavemesh encode: " + status.message;
    return curve;
  }
  const double v = static_cast<double>(in.input.vertexCount());
  uint64_t received = 0;
  for (size_t k = 0; k < info.levels.size(); ++k) {
    received += info.levels[k].bytes;
    wavemesh::DecodedMesh out;
    const wavemesh::Status decoded =
        wavemesh::decode(stream.data(), stream.size(), &out, static_cast<int>(k));
    if (!decoded.ok()) {
      curve.error = format("wavemesh decode of level %zu: %s", k, decoded.message.c_str());
      return curve;
    }
    RdPoint p;
    p.level = static_cast<int>(k);
    p.vertices = out.mesh.vertexCount();
    p.triangles = out.mesh.triangleCount();
    p.bytes = received;
    p.bpv = v > 0 ? 8.0 * static_cast<double>(received) / v : kNaN;
    cache->measure(out.mesh, &p);
    curve.points.push_back(p);
  }
  if (received != stream.size()) {
    progress(format("%s: warning: the level chunks add up to %llu bytes, the stream has %zu",
                    in.name.c_str(), static_cast<unsigned long long>(received), stream.size()));
  }
  curve.ok = !curve.points.empty();
  if (!curve.ok) curve.error = "no level";
  return curve;
}

// The RMS of `curve` at `bytes`: linear in bytes and in log RMS between the two points that
// bracket it (linear in RMS if one is 0); the last point's beyond the end, where that stream
// is complete; NaN before the first point, where that stream has decoded nothing yet.
double rmsAtBytes(const std::vector<RdPoint>& curve, double bytes) {
  if (curve.empty() || bytes < static_cast<double>(curve.front().bytes)) return kNaN;
  if (bytes >= static_cast<double>(curve.back().bytes)) return curve.back().rms;
  for (size_t i = 0; i + 1 < curve.size(); ++i) {
    const double b0 = static_cast<double>(curve[i].bytes);
    const double b1 = static_cast<double>(curve[i + 1].bytes);
    if (bytes > b1) continue;
    const double t = b1 > b0 ? (bytes - b0) / (b1 - b0) : 1.0;
    const double r0 = curve[i].rms, r1 = curve[i + 1].rms;
    if (r0 > 0 && r1 > 0) return std::exp((1 - t) * std::log(r0) + t * std::log(r1));
    return (1 - t) * r0 + t * r1;
  }
  return curve.back().rms;
}

RdResult rateDistortion(const InputMesh& in, int bits, int effort, const wmbench::Surface& original) {
  const Clock::time_point start = Clock::now();
  RdResult r;
  r.name = in.name;
  r.path = in.path;
  r.bits = bits;
  r.vertices = in.input.vertexCount();
  r.diagonal = original.boundingBoxDiagonal();
  progress(format("%s: rate-distortion at %d bits, adaptive prediction", in.name.c_str(), bits));
  DistanceCache cache(original);
  r.adaptive = rdCurve(in, bits, effort, wavemesh::EncodeOptions::Prediction::kAdaptive, &cache);
  if (!r.adaptive.ok) progress(in.name + ": " + r.adaptive.error);
  progress(format("%s: rate-distortion at %d bits, midpoint-only prediction", in.name.c_str(), bits));
  r.midpoint = rdCurve(in, bits, effort, wavemesh::EncodeOptions::Prediction::kMidpointOnly, &cache);
  r.meshes_measured = cache.measured();
  r.meshes_reused = cache.reused();
  if (!r.midpoint.ok) progress(in.name + ": " + r.midpoint.error);

  // Draco cl10: one point, its decoded mesh against the original.
  const bool finite = std::all_of(in.input.positions.begin(), in.input.positions.end(),
                                  [](float x) { return std::isfinite(x); });
  if (!finite) {
    r.draco_error = "draco skipped: non-finite coordinates";
  } else {
    progress(format("%s: rate-distortion at %d bits, draco cl10", in.name.c_str(), bits));
    const std::unique_ptr<draco::Mesh> mesh = toDraco(in.input);
    draco::Encoder encoder;
    encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, bits);
    encoder.SetSpeedOptions(0, 0);
    draco::EncoderBuffer buffer;
    const draco::Status status = encoder.EncodeMeshToBuffer(*mesh, &buffer);
    if (!status.ok()) {
      r.draco_error = "draco encode: " + status.error_msg_string();
    } else {
      draco::DecoderBuffer input;
      input.Init(buffer.data(), buffer.size());
      draco::Decoder decoder;
      auto decoded = decoder.DecodeMeshFromBuffer(&input);
      const draco::PointAttribute* position =
          decoded.ok() ? decoded.value()->GetNamedAttribute(draco::GeometryAttribute::POSITION)
                       : nullptr;
      if (!decoded.ok()) {
        r.draco_error = "draco decode: " + decoded.status().error_msg_string();
      } else if (!position) {
        r.draco_error = "draco decode: no position attribute";
      } else {
        const draco::Mesh& out = *decoded.value();
        std::vector<float> positions(3 * size_t{out.num_points()});
        for (uint32_t i = 0; i < out.num_points(); ++i) {
          position->ConvertValue<float, 3>(position->mapped_index(draco::PointIndex(i)),
                                           &positions[3 * size_t{i}]);
        }
        std::vector<uint32_t> indices;
        indices.reserve(3 * size_t{out.num_faces()});
        for (uint32_t f = 0; f < out.num_faces(); ++f) {
          const draco::Mesh::Face& face = out.face(draco::FaceIndex(f));
          for (int k = 0; k < 3; ++k) indices.push_back(face[k].value());
        }
        r.draco.vertices = out.num_points();
        r.draco.triangles = out.num_faces();
        r.draco.bytes = buffer.size();
        r.draco.bpv = r.vertices ? 8.0 * static_cast<double>(buffer.size()) /
                                       static_cast<double>(r.vertices)
                                 : kNaN;
        measureDistance(positions, indices, original, &r.draco);
        r.draco_ok = true;
      }
    }
  }
  if (!r.draco_ok) progress(in.name + ": " + r.draco_error);

  // Adaptive against midpoint at the same bytes received.
  if (r.adaptive.ok && r.midpoint.ok) {
    const std::vector<RdPoint>& a = r.adaptive.points;
    const std::vector<RdPoint>& m = r.midpoint.points;
    r.same_pyramid = a.size() == m.size();
    for (size_t k = 0; k < a.size() && r.same_pyramid; ++k) {
      r.same_pyramid = a[k].vertices == m[k].vertices && a[k].triangles == m[k].triangles;
    }
    for (const RdPoint& p : a) {
      const double mid = rmsAtBytes(m, static_cast<double>(p.bytes));
      r.midpoint_at_adaptive.push_back(mid);
      if (!std::isfinite(mid) || !std::isfinite(p.rms)) continue;
      ++r.checked;
      const double tolerance = 1e-9 * std::max(mid, p.rms);
      if (std::fabs(p.rms - mid) <= tolerance) {
        r.equal_levels.push_back(p.level);
      } else if (p.rms > mid) {
        r.above_levels.push_back(p.level);
      }
    }
  }
  r.seconds = msSince(start) / 1000.0;
  progress(format("%s: rate-distortion at %d bits done in %.1f s", in.name.c_str(), bits, r.seconds));
  return r;
}

// ---------------------------------------------------------------------------------------------
// Scaling test on generated meshes

struct ScalingRow {
  std::string name;
  uint32_t target_vertices = 0;
  bool ok = false;
  std::string error;
  uint64_t vertices = 0;
  uint64_t triangles = 0;
  int levels = 0;
  uint64_t bytes = 0;
  double bpv = kNaN;
  double encode_ms = kNaN;
  double encode_us_per_vertex = kNaN;
  double decode_ms = kNaN;
  uint64_t hwm_before = 0;  // child's peak RSS just before the encode, bytes
  uint64_t hwm_after = 0;   // child's peak RSS just after the encode, bytes
  double encode_peak_bytes_per_vertex = kNaN;
  bool lossless = false;
};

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

// Hidden mode: `wavemesh-bench --internal-scaling-child MESHFILE BITS`. A fresh process (the
// bench re-executed), so that its peak RSS before the encode is the mesh and nothing else.
// Encodes once, decodes once, checks, and prints one line of key=value figures to stdout.
int runScalingChild(const std::string& mesh_file, int bits, int effort) {
  wavemesh::Mesh mesh;
  if (!readRawMesh(mesh_file, &mesh)) {
    std::printf("error cannot read %s\n", mesh_file.c_str());
    return 1;
  }
  wavemesh::EncodeOptions options;
  options.position_bits = bits;
  options.effort = effort;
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
    execl(exe.c_str(), exe.c_str(), kChildFlag, mesh_file.c_str(), bits_arg.c_str(), effort_arg.c_str(),
          static_cast<char*>(nullptr));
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

ScalingRow scalingCase(const std::string& name, uint32_t vertices, uint64_t seed, int bits, int effort,
                       const std::string& exe) {
  ScalingRow row;
  row.name = name;
  row.target_vertices = vertices;
  progress(format("generating %s (%u vertices)", name.c_str(), vertices));
  std::string mesh_file;
  {
    wmbench::SphereMeshStats stats;
    const Clock::time_point start = Clock::now();
    const wavemesh::Mesh mesh = wmbench::generateSphereMesh(vertices, seed, &stats);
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
      row.error = std::string("mkstemp: ") + std::strerror(errno);
      return row;
    }
    close(fd);
    mesh_file = tmpl;
    if (!writeRawMesh(mesh_file, mesh)) {
      row.error = "cannot write " + mesh_file;
      std::remove(mesh_file.c_str());
      return row;
    }
  }
  progress(format("%s: encoding and decoding in a child process", name.c_str()));
  std::string output, error;
  const bool ran = runChild(exe, mesh_file, bits, effort, &output, &error);
  std::remove(mesh_file.c_str());
  if (!ran) {
    row.error = error;
    return row;
  }
  std::istringstream in(output);
  std::string word;
  in >> word;
  if (word != "ok") {
    row.error = "unexpected child output: " + output;
    return row;
  }
  while (in >> word) {
    const size_t eq = word.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = word.substr(0, eq);
    const char* value = word.c_str() + eq + 1;
    if (key == "vertices") row.vertices = std::strtoull(value, nullptr, 10);
    if (key == "triangles") row.triangles = std::strtoull(value, nullptr, 10);
    if (key == "levels") row.levels = std::atoi(value);
    if (key == "bytes") row.bytes = std::strtoull(value, nullptr, 10);
    if (key == "encode_ms") row.encode_ms = std::strtod(value, nullptr);
    if (key == "decode_ms") row.decode_ms = std::strtod(value, nullptr);
    if (key == "hwm_before") row.hwm_before = std::strtoull(value, nullptr, 10);
    if (key == "hwm_after") row.hwm_after = std::strtoull(value, nullptr, 10);
    if (key == "lossless") row.lossless = std::atoi(value) == 1;
  }
  if (row.vertices == 0) {
    row.error = "child reported no vertices";
    return row;
  }
  const double v = static_cast<double>(row.vertices);
  row.bpv = 8.0 * static_cast<double>(row.bytes) / v;
  row.encode_us_per_vertex = row.encode_ms * 1000.0 / v;
  if (row.hwm_before > 0 && row.hwm_after >= row.hwm_before) {
    row.encode_peak_bytes_per_vertex = static_cast<double>(row.hwm_after - row.hwm_before) / v;
  }
  row.ok = true;
  if (!row.lossless) row.error = "not lossless";
  return row;
}

// ---------------------------------------------------------------------------------------------
// Reports

std::string markdownTable(const std::vector<std::string>& header,
                          const std::vector<std::vector<std::string>>& rows,
                          const std::vector<bool>& right_align) {
  std::vector<size_t> width(header.size());
  for (size_t c = 0; c < header.size(); ++c) {
    width[c] = std::max<size_t>(header[c].size(), 3);
    for (const auto& row : rows) width[c] = std::max(width[c], row[c].size());
  }
  auto line = [&](const std::vector<std::string>& cells) {
    std::string s = "|";
    for (size_t c = 0; c < cells.size(); ++c) {
      const std::string pad(width[c] - cells[c].size(), ' ');
      s += " " + (right_align[c] ? pad + cells[c] : cells[c] + pad) + " |";
    }
    return s + "\n";
  };
  std::string out = line(header);
  out += "|";
  for (size_t c = 0; c < header.size(); ++c) {
    out += right_align[c] ? " " + std::string(width[c] - 1, '-') + ": |"
                          : " " + std::string(width[c], '-') + " |";
  }
  out += "\n";
  for (const auto& row : rows) out += line(row);
  return out;
}

struct Summary {
  size_t meshes = 0;
  double size_ratio = kNaN, encode_ratio = kNaN, decode_ratio = kNaN;
};

double geomean(const std::vector<double>& values) {
  double sum = 0;
  size_t n = 0;
  for (double x : values) {
    if (std::isfinite(x) && x > 0) {
      sum += std::log(x);
      ++n;
    }
  }
  return n ? std::exp(sum / static_cast<double>(n)) : kNaN;
}

Summary summarize(const std::vector<MeshRow>& rows) {
  std::vector<double> size, enc, dec;
  Summary s;
  for (const MeshRow& r : rows) {
    if (!(std::isfinite(r.size_ratio) && std::isfinite(r.encode_ratio) &&
          std::isfinite(r.decode_ratio))) {
      continue;
    }
    ++s.meshes;
    size.push_back(r.size_ratio);
    enc.push_back(r.encode_ratio);
    dec.push_back(r.decode_ratio);
  }
  s.size_ratio = geomean(size);
  s.encode_ratio = geomean(enc);
  s.decode_ratio = geomean(dec);
  return s;
}

std::string integer(uint64_t x) { return std::to_string(x); }

std::string meshReport(const std::vector<MeshRow>& rows, const Summary& summary, int bits, int runs, int effort) {
  const std::vector<std::string> header = {
      "mesh", "V", "levels", "base V", "WM bytes", "WM bpv", "conn bpv", "geom bpv", "cl7 bpv",
      "cl10 bpv", "WM/cl10 size", "WM enc ms", "cl10 enc ms", "enc ratio", "WM dec ms",
      "cl10 dec ms", "dec ratio", "lossless"};
  std::vector<bool> right(header.size(), true);
  right[0] = false;
  right.back() = false;
  std::vector<std::vector<std::string>> cells;
  for (const MeshRow& r : rows) {
    const bool wm = r.wm_ok || r.wm_bytes > 0;
    cells.push_back({r.name,
                     r.read_ok ? integer(r.vertices) : "-",
                     wm ? std::to_string(r.levels) : "-",
                     wm ? integer(r.base_vertices) : "-",
                     wm ? integer(r.wm_bytes) : "-",
                     fixed(r.wm_bpv, 3),
                     fixed(r.conn_bpv, 3),
                     fixed(r.geom_bpv, 3),
                     fixed(r.cl7.bpv, 3),
                     fixed(r.cl10.bpv, 3),
                     fixed(r.size_ratio, 3),
                     millis(r.wm_encode_ms),
                     millis(r.cl10.encode_ms),
                     fixed(r.encode_ratio, 2),
                     millis(r.wm_decode_ms),
                     millis(r.cl10.decode_ms),
                     fixed(r.decode_ratio, 2),
                     !r.read_ok ? "-" : r.lossless ? "ok" : "FAIL"});
  }
  std::string out =
      format("Wavemesh vs Draco, %d-bit positions, median of %d runs, Wavemesh effort %d\n\n", bits, runs, effort);
  out += markdownTable(header, cells, right);
  out += format(
      "\nGeometric means over %zu meshes: WM/cl10 size %s, WM/cl10 encode time %s, "
      "WM/cl10 decode time %s\n",
      summary.meshes, fixed(summary.size_ratio, 3).c_str(), fixed(summary.encode_ratio, 2).c_str(),
      fixed(summary.decode_ratio, 2).c_str());
  return out;
}

// The results of one bit depth.
struct BitsRun {
  int bits = 0;
  std::vector<MeshRow> rows;  // one per input file, in input order
  Summary summary;
};

// Wavemesh / Draco cl10 sizes of one bit depth over the meshes where both could be measured.
constexpr double kRatioThreshold = 1.20;

struct RatioSummary {
  size_t meshes = 0;  // meshes with a ratio
  double geomean = kNaN;
  double max = kNaN;
  std::string max_mesh;
  size_t above = 0;  // meshes whose ratio is above kRatioThreshold
};

RatioSummary ratioSummary(const std::vector<MeshRow>& rows) {
  RatioSummary s;
  std::vector<double> ratios;
  for (const MeshRow& r : rows) {
    if (!std::isfinite(r.size_ratio)) continue;
    ratios.push_back(r.size_ratio);
    ++s.meshes;
    if (!(r.size_ratio <= s.max)) {
      s.max = r.size_ratio;
      s.max_mesh = r.name;
    }
    if (r.size_ratio > kRatioThreshold) ++s.above;
  }
  s.geomean = geomean(ratios);
  return s;
}

// One row per mesh, one column per bit depth: Wavemesh bytes / Draco cl10 bytes.
std::string ratioSummaryReport(const std::vector<BitsRun>& runs) {
  std::vector<std::string> header = {"mesh"};
  for (const BitsRun& run : runs) header.push_back(format("%d bits", run.bits));
  std::vector<bool> right(header.size(), true);
  right[0] = false;
  std::vector<std::vector<std::string>> cells;
  const size_t meshes = runs.empty() ? 0 : runs[0].rows.size();
  for (size_t m = 0; m < meshes; ++m) {
    std::vector<std::string> row = {runs[0].rows[m].name};
    for (const BitsRun& run : runs) row.push_back(fixed(run.rows[m].size_ratio, 3));
    cells.push_back(row);
  }
  std::vector<std::string> mean = {"geometric mean"}, max = {"max"},
                           above = {format("above %.2f", kRatioThreshold)};
  for (const BitsRun& run : runs) {
    const RatioSummary s = ratioSummary(run.rows);
    mean.push_back(fixed(s.geomean, 3));
    max.push_back(s.meshes ? fixed(s.max, 3) + " (" + s.max_mesh + ")" : "-");
    above.push_back(format("%zu of %zu", s.above, s.meshes));
  }
  cells.push_back(mean);
  cells.push_back(max);
  cells.push_back(above);
  std::string out = "Size ratio Wavemesh / Draco cl10 (below 1: Wavemesh is smaller)\n\n";
  out += markdownTable(header, cells, right);
  return out;
}

// A distance as a fraction of the diagonal, three significant digits.
std::string distance(double x) {
  if (!std::isfinite(x)) return "-";
  return format("%.3e", x);
}

std::string levelList(const std::vector<int>& levels) {
  std::string out;
  for (int l : levels) out += (out.empty() ? "" : ", ") + std::to_string(l);
  return out;
}

// The line that answers "is the adaptive curve below the midpoint one?".
std::string rdVerdict(const RdResult& r) {
  if (!r.adaptive.ok || !r.midpoint.ok) {
    return "adaptive below midpoint at every level: n/a (a curve is missing)\n";
  }
  std::string out = format("adaptive below midpoint at every level: %s (%zu levels checked",
                           r.checked > 0 && r.above_levels.empty() ? "yes" : "no", r.checked);
  if (!r.equal_levels.empty()) {
    out += std::string("; equal at level") + (r.equal_levels.size() > 1 ? "s " : " ") +
           levelList(r.equal_levels);
  }
  if (!r.above_levels.empty()) {
    out += std::string("; above at level") + (r.above_levels.size() > 1 ? "s " : " ") +
           levelList(r.above_levels);
  }
  const size_t unchecked = r.adaptive.points.size() - r.checked;
  if (unchecked > 0) {
    out += format("; %zu level%s not checked: no midpoint figure at %s bytes", unchecked,
                  unchecked > 1 ? "s" : "", unchecked > 1 ? "their" : "its");
  }
  return out + ")\n";
}

std::string rdReport(const RdResult& r) {
  std::string out = "Rate-distortion of " + r.name +
                    format(", %d-bit positions: bytes received against the symmetric RMS and "
                           "Hausdorff distances to the original, as fractions of its "
                           "bounding-box diagonal (%.6g)",
                           r.bits, r.diagonal) +
                    "; left the default (adaptive) prediction, \"mid\" the midpoint-only one\n\n";
  const std::vector<std::string> header = {"level", "V", "bytes", "bpv", "RMS", "Hausdorff",
                                           "mid V", "mid bytes", "mid bpv", "mid RMS",
                                           "mid Hausdorff", "mid RMS at these bytes"};
  const std::vector<bool> right(header.size(), true);
  std::vector<std::vector<std::string>> cells;
  const size_t levels = std::max(r.adaptive.points.size(), r.midpoint.points.size());
  for (size_t k = 0; k < levels; ++k) {
    std::vector<std::string> row = {std::to_string(k)};
    for (const RdCurve* c : {&r.adaptive, &r.midpoint}) {
      if (k < c->points.size()) {
        const RdPoint& p = c->points[k];
        row.insert(row.end(), {integer(p.vertices), integer(p.bytes), fixed(p.bpv, 3),
                               distance(p.rms), distance(p.hausdorff)});
      } else {
        row.insert(row.end(), {"-", "-", "-", "-", "-"});
      }
    }
    row.push_back(k < r.midpoint_at_adaptive.size() ? distance(r.midpoint_at_adaptive[k]) : "-");
    cells.push_back(row);
  }
  out += markdownTable(header, cells, right);
  out += "\n";
  if (!r.adaptive.ok) out += "adaptive: " + r.adaptive.error + "\n";
  if (!r.midpoint.ok) out += "midpoint: " + r.midpoint.error + "\n";
  if (r.draco_ok) {
    out += format("Draco cl10: V %llu, %llu bytes, %.3f bpv, RMS %s, Hausdorff %s\n",
                  static_cast<unsigned long long>(r.draco.vertices),
                  static_cast<unsigned long long>(r.draco.bytes), r.draco.bpv,
                  distance(r.draco.rms).c_str(), distance(r.draco.hausdorff).c_str());
  } else {
    out += "Draco cl10: " + r.draco_error + "\n";
  }
  out += rdVerdict(r);
  if (r.adaptive.ok && r.midpoint.ok) {
    out += format("same pyramid (vertex and triangle counts of every level): %s\n",
                  r.same_pyramid ? "yes" : "no");
  }
  out += format("measured in %.1f s (%zu distinct level meshes", r.seconds, r.meshes_measured);
  if (r.meshes_reused > 0) {
    out += format("; %zu midpoint level%s equal to the adaptive one, not measured twice",
                  r.meshes_reused, r.meshes_reused > 1 ? "s" : "");
  }
  out += ")";
  if (!r.svg_path.empty()) out += "; plot: " + r.svg_path;
  return out + "\n";
}

std::string xmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// A step of 1, 2 or 5 times a power of ten, near `rough`.
double niceStep(double rough) {
  if (!(rough > 0)) return 1;
  const double p = std::pow(10.0, std::floor(std::log10(rough)));
  const double f = rough / p;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * p;
}

// The RMS distance against bits per input vertex, log RMS, like Fig. 3 of the Wavemesh paper:
// one polyline with a marker per level for each predictor, and Draco cl10's single point.
std::string rdSvg(const RdResult& r) {
  const double width = 760, height = 500;
  const double left = 88, right = 24, top = 58, bottom = 64;
  const double px0 = left, px1 = width - right, py0 = top, py1 = height - bottom;

  // Ranges over everything plotted (RMS must be positive on a log axis).
  double xmax = 0, ymin = kNaN, ymax = kNaN;
  auto include = [&](const RdPoint& p) {
    if (!std::isfinite(p.bpv) || !(p.rms > 0) || !std::isfinite(p.rms)) return;
    xmax = std::max(xmax, p.bpv);
    ymin = std::isfinite(ymin) ? std::min(ymin, p.rms) : p.rms;
    ymax = std::isfinite(ymax) ? std::max(ymax, p.rms) : p.rms;
  };
  for (const RdPoint& p : r.adaptive.points) include(p);
  for (const RdPoint& p : r.midpoint.points) include(p);
  if (r.draco_ok) include(r.draco);
  if (!std::isfinite(ymin)) ymin = ymax = 1e-3;
  const double xstep = niceStep(std::max(xmax, 1e-9) / 8);
  const double xtop = std::max(xstep, std::ceil(xmax * 1.02 / xstep) * xstep);
  int dlo = static_cast<int>(std::floor(std::log10(ymin)));
  int dhi = static_cast<int>(std::ceil(std::log10(ymax)));
  if (dhi <= dlo) dhi = dlo + 1;
  auto X = [&](double bpv) { return px0 + (px1 - px0) * bpv / xtop; };
  auto Y = [&](double rms) {
    return py1 - (py1 - py0) * (std::log10(rms) - dlo) / static_cast<double>(dhi - dlo);
  };

  std::string s;
  s += format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
              "viewBox=\"0 0 %.0f %.0f\" font-family=\"Helvetica, Arial, sans-serif\">\n",
              width, height, width, height);
  s += format("<rect width=\"%.0f\" height=\"%.0f\" fill=\"white\"/>\n", width, height);
  s += format("<text x=\"%.1f\" y=\"24\" font-size=\"17\" text-anchor=\"middle\">", width / 2) +
       xmlEscape(r.name) + format(", %d-bit positions: RMS distance against rate</text>\n", r.bits);
  s += format("<text x=\"%.1f\" y=\"43\" font-size=\"12\" fill=\"#555\" text-anchor=\"middle\">"
              "symmetric surface distance to the original, one marker per level received</text>\n",
              width / 2);

  // Grid and ticks.
  s += "<g stroke=\"#e4e4e4\" stroke-width=\"1\">\n";
  for (int d = dlo; d < dhi; ++d) {
    for (int m = 2; m <= 9; ++m) {
      const double y = Y(m * std::pow(10.0, d));
      s += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#f2f2f2\"/>\n",
                  px0, y, px1, y);
    }
  }
  for (int d = dlo; d <= dhi; ++d) {
    const double y = Y(std::pow(10.0, d));
    s += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\"/>\n", px0, y, px1, y);
  }
  for (double x = 0; x <= xtop + xstep * 1e-6; x += xstep) {
    s += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\"/>\n", X(x), py0, X(x), py1);
  }
  s += "</g>\n";
  s += format("<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" "
              "stroke=\"#333\"/>\n",
              px0, py0, px1 - px0, py1 - py0);
  s += "<g font-size=\"12\" fill=\"#222\">\n";
  for (double x = 0; x <= xtop + xstep * 1e-6; x += xstep) {
    s += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#333\"/>\n", X(x),
                py1, X(x), py1 + 5);
    s += format("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%g</text>\n", X(x), py1 + 19,
                std::round(x / xstep) * xstep);
  }
  for (int d = dlo; d <= dhi; ++d) {
    const double y = Y(std::pow(10.0, d));
    s += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#333\"/>\n", px0 - 5,
                y, px0, y);
    s += format("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">10<tspan dy=\"-6\" "
                "font-size=\"9\">%d</tspan></text>\n",
                px0 - 8, y + 4, d);
    if (d < dhi) {
      for (int m = 2; m <= 9; ++m) {
        const double ym = Y(m * std::pow(10.0, d));
        s += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#333\"/>\n",
                    px0 - 3, ym, px0, ym);
      }
    }
  }
  s += "</g>\n";
  s += format("<text x=\"%.1f\" y=\"%.1f\" font-size=\"13\" text-anchor=\"middle\">bits per input "
              "vertex received (8 &#215; bytes / %llu vertices)</text>\n",
              (px0 + px1) / 2, height - 18, static_cast<unsigned long long>(r.vertices));
  s += format("<text transform=\"translate(22 %.1f) rotate(-90)\" font-size=\"13\" "
              "text-anchor=\"middle\">RMS distance / bounding-box diagonal</text>\n",
              (py0 + py1) / 2);

  // Curves.
  auto tooltip = [&](const char* what, const RdPoint& p) {
    return format("<title>%s level %d: %llu vertices, %llu bytes, %.3f bpv, RMS %s, Hausdorff "
                  "%s</title>",
                  what, p.level, static_cast<unsigned long long>(p.vertices),
                  static_cast<unsigned long long>(p.bytes), p.bpv, distance(p.rms).c_str(),
                  distance(p.hausdorff).c_str());
  };
  struct Style {
    const RdCurve* curve;
    const char* name;
    const char* colour;
    bool square;
  };
  const Style styles[] = {{&r.midpoint, "midpoint-only", "#e07b00", true},
                          {&r.adaptive, "adaptive", "#1f5fae", false}};
  for (const Style& st : styles) {
    std::string points;
    std::string markers;
    for (const RdPoint& p : st.curve->points) {
      if (!std::isfinite(p.bpv) || !(p.rms > 0) || !std::isfinite(p.rms)) continue;
      const double x = X(p.bpv), y = Y(p.rms);
      points += format("%s%.2f,%.2f", points.empty() ? "" : " ", x, y);
      if (st.square) {
        markers += format("<rect x=\"%.2f\" y=\"%.2f\" width=\"7\" height=\"7\">%s</rect>\n",
                          x - 3.5, y - 3.5, tooltip(st.name, p).c_str());
      } else {
        markers += format("<circle cx=\"%.2f\" cy=\"%.2f\" r=\"3.8\">%s</circle>\n", x, y,
                          tooltip(st.name, p).c_str());
      }
    }
    if (points.empty()) continue;
    // (Concatenated: format() is for short strings.)
    s += std::string("<polyline fill=\"none\" stroke=\"") + st.colour +
         "\" stroke-width=\"1.8\" points=\"" + points + "\"/>\n";
    s += std::string("<g fill=\"") + st.colour + "\" stroke=\"white\" stroke-width=\"0.8\">\n" +
         markers + "</g>\n";
  }
  const char* draco_colour = "#c0262d";
  auto diamond = [](double x, double y, double h) {
    return format("M %.2f %.2f L %.2f %.2f L %.2f %.2f L %.2f %.2f Z", x, y - h, x + h, y, x,
                  y + h, x - h, y);
  };
  if (r.draco_ok && r.draco.rms > 0 && std::isfinite(r.draco.rms)) {
    const double x = X(r.draco.bpv), y = Y(r.draco.rms);
    s += format("<path d=\"%s\" fill=\"%s\" stroke=\"white\" stroke-width=\"0.8\"><title>Draco "
                "cl10: %llu bytes, %.3f bpv, RMS %s, Hausdorff %s</title></path>\n",
                diamond(x, y, 6.5).c_str(), draco_colour,
                static_cast<unsigned long long>(r.draco.bytes), r.draco.bpv,
                distance(r.draco.rms).c_str(), distance(r.draco.hausdorff).c_str());
    // Below the marker (the curves come down from the upper left), unless that is off the plot.
    s += format("<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\" fill=\"%s\" text-anchor=\"middle\">"
                "Draco cl10</text>\n",
                x, y + 21 <= py1 - 3 ? y + 21 : y - 11, draco_colour);
  }

  // Legend, top right inside the plot.
  const double lx = px1 - 252, ly = py0 + 12;
  s += format("<g font-size=\"12\" fill=\"#222\">\n<rect x=\"%.1f\" y=\"%.1f\" width=\"240\" "
              "height=\"68\" fill=\"white\" fill-opacity=\"0.9\" stroke=\"#bbb\"/>\n",
              lx, ly);
  s += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" "
              "stroke-width=\"1.8\"/><circle cx=\"%.1f\" cy=\"%.1f\" r=\"3.8\" fill=\"%s\"/>"
              "<text x=\"%.1f\" y=\"%.1f\">adaptive prediction (default)</text>\n",
              lx + 10, ly + 16, lx + 34, ly + 16, styles[1].colour, lx + 22, ly + 16,
              styles[1].colour, lx + 42, ly + 20);
  s += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" "
              "stroke-width=\"1.8\"/><rect x=\"%.1f\" y=\"%.1f\" width=\"7\" height=\"7\" "
              "fill=\"%s\"/><text x=\"%.1f\" y=\"%.1f\">midpoint-only prediction</text>\n",
              lx + 10, ly + 34, lx + 34, ly + 34, styles[0].colour, lx + 18.5, ly + 30.5,
              styles[0].colour, lx + 42, ly + 38);
  s += format("<path d=\"%s\" fill=\"%s\"/><text x=\"%.1f\" y=\"%.1f\">Draco cl10 (full mesh)"
              "</text>\n</g>\n",
              diamond(lx + 22, ly + 52, 6).c_str(), draco_colour, lx + 42, ly + 56);
  s += "</svg>\n";
  return s;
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

std::string scalingReport(const std::vector<ScalingRow>& rows, int bits, int effort) {
  const std::vector<std::string> header = {"mesh", "V", "levels", "WM bytes", "WM bpv",
                                           "enc ms", "enc us/V", "dec ms", "enc peak B/V",
                                           "lossless"};
  std::vector<bool> right(header.size(), true);
  right[0] = false;
  right.back() = false;
  std::vector<std::vector<std::string>> cells;
  for (const ScalingRow& r : rows) {
    cells.push_back({r.name, r.ok ? integer(r.vertices) : "-", r.ok ? std::to_string(r.levels) : "-",
                     r.ok ? integer(r.bytes) : "-", fixed(r.bpv, 3), millis(r.encode_ms),
                     fixed(r.encode_us_per_vertex, 3), millis(r.decode_ms),
                     fixed(r.encode_peak_bytes_per_vertex, 0),
                     !r.ok ? "-" : r.lossless ? "ok" : "FAIL"});
  }
  std::string out = format(
      "Scaling on generated closed meshes, %d-bit positions, one run each in a fresh process, Wavemesh "
      "effort %d\n\n",
      bits, effort);
  out += markdownTable(header, cells, right);
  out += format("\nEncode time per vertex, 1M / 50k: %s (1.00 = linear)\n",
                fixed(scalingRatio(rows), 2).c_str());
  return out;
}

// A small JSON writer: commas and indentation handled here, values escaped.
class JsonWriter {
 public:
  void beginObject() { open('{'); }
  void endObject() { close('}'); }
  void beginArray() { open('['); }
  void endArray() { close(']'); }
  void key(const std::string& k) {
    separate();
    string(k);
    out_ += ": ";
    after_key_ = true;
  }
  void value(const std::string& s) {
    separate();
    string(s);
  }
  void value(const char* s) { value(std::string(s)); }
  void value(bool b) {
    separate();
    out_ += b ? "true" : "false";
  }
  void value(uint64_t x) {
    separate();
    out_ += std::to_string(x);
  }
  void value(int x) {
    separate();
    out_ += std::to_string(x);
  }
  void value(double x) {
    separate();
    out_ += std::isfinite(x) ? format("%.9g", x) : "null";
  }
  void null() {
    separate();
    out_ += "null";
  }
  template <typename T>
  void field(const std::string& k, const T& v) {
    key(k);
    value(v);
  }
  const std::string& str() const { return out_; }

 private:
  void open(char c) {
    separate();
    out_ += c;
    first_.push_back(true);
  }
  void close(char c) {
    const bool empty = first_.back();
    first_.pop_back();
    if (!empty) newline();
    out_ += c;
  }
  void separate() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (first_.empty()) return;
    if (!first_.back()) out_ += ",";
    first_.back() = false;
    newline();
  }
  void newline() {
    out_ += "\n";
    out_.append(2 * first_.size(), ' ');
  }
  void string(const std::string& s) {
    out_ += '"';
    for (unsigned char c : s) {
      switch (c) {
        case '"': out_ += "\\\""; break;
        case '\\': out_ += "\\\\"; break;
        case '\n': out_ += "\\n"; break;
        case '\r': out_ += "\\r"; break;
        case '\t': out_ += "\\t"; break;
        default:
          if (c < 0x20) {
            out_ += format("\\u%04x", c);
          } else {
            out_ += static_cast<char>(c);
          }
      }
    }
    out_ += '"';
  }

  std::string out_;
  std::vector<bool> first_;
  bool after_key_ = false;
};

void jsonDraco(JsonWriter* j, const char* name, const DracoFigures& f) {
  j->key(name);
  j->beginObject();
  j->field("ok", f.ok);
  if (f.ok) {
    j->field("bytes", f.bytes);
    j->field("bpv", f.bpv);
    j->field("encode_ms", f.encode_ms);
    j->field("decode_ms", f.decode_ms);
    j->field("decoded_triangles", f.decoded_faces);
  } else {
    j->field("error", f.error);
  }
  j->endObject();
}

void jsonMeshes(JsonWriter* j, const std::vector<MeshRow>& rows) {
  j->key("meshes");
  j->beginArray();
  for (const MeshRow& r : rows) {
    j->beginObject();
    j->field("mesh", r.name);
    j->field("path", r.path);
    if (r.error.empty()) {
      j->key("error");
      j->null();
    } else {
      j->field("error", r.error);
    }
    if (r.read_ok) {
      j->field("vertices", r.vertices);
      j->field("triangles", r.triangles);
      j->key("wavemesh");
      j->beginObject();
      j->field("ok", r.wm_ok);
      j->field("levels", r.levels);
      j->field("base_vertices", r.base_vertices);
      j->field("bytes", r.wm_bytes);
      j->field("bpv", r.wm_bpv);
      j->field("connectivity_bpv", r.conn_bpv);
      j->field("geometry_bpv", r.geom_bpv);
      j->field("encode_ms", r.wm_encode_ms);
      j->field("decode_ms", r.wm_decode_ms);
      j->field("lossless", r.lossless);
      j->endObject();
      jsonDraco(j, "draco_cl7", r.cl7);
      jsonDraco(j, "draco_cl10", r.cl10);
      j->key("ratios_vs_cl10");
      j->beginObject();
      j->field("size", r.size_ratio);
      j->field("encode_time", r.encode_ratio);
      j->field("decode_time", r.decode_ratio);
      j->endObject();
    }
    j->endObject();
  }
  j->endArray();
}

void jsonSummary(JsonWriter* j, const Summary& summary) {
  j->key("summary");
  j->beginObject();
  j->field("meshes", static_cast<uint64_t>(summary.meshes));
  j->field("geomean_size_ratio", summary.size_ratio);
  j->field("geomean_encode_time_ratio", summary.encode_ratio);
  j->field("geomean_decode_time_ratio", summary.decode_ratio);
  j->endObject();
}

void jsonRdPoint(JsonWriter* j, const RdPoint& p, bool with_level) {
  j->beginObject();
  if (with_level) j->field("level", p.level);
  j->field("vertices", p.vertices);
  j->field("triangles", p.triangles);
  j->field("bytes", p.bytes);
  j->field("bpv", p.bpv);
  j->field("rms", p.rms);
  j->field("hausdorff", p.hausdorff);
  j->field("rms_to_original", p.rms_to_original);
  j->field("max_to_original", p.max_to_original);
  j->field("rms_from_original", p.rms_from_original);
  j->field("max_from_original", p.max_from_original);
  j->endObject();
}

void jsonRdCurve(JsonWriter* j, const char* name, const RdCurve& c) {
  j->key(name);
  j->beginObject();
  j->field("ok", c.ok);
  if (!c.error.empty()) j->field("error", c.error);
  j->key("levels");
  j->beginArray();
  for (const RdPoint& p : c.points) jsonRdPoint(j, p, true);
  j->endArray();
  j->endObject();
}

void jsonRateDistortion(JsonWriter* j, const std::vector<RdResult>& results) {
  j->key("rate_distortion");
  j->beginArray();
  for (const RdResult& r : results) {
    j->beginObject();
    j->field("mesh", r.name);
    j->field("path", r.path);
    j->field("position_bits", r.bits);
    j->field("vertices", r.vertices);
    j->field("bbox_diagonal", r.diagonal);
    jsonRdCurve(j, "adaptive", r.adaptive);
    jsonRdCurve(j, "midpoint", r.midpoint);
    j->key("draco_cl10");
    if (r.draco_ok) {
      jsonRdPoint(j, r.draco, false);
    } else {
      j->beginObject();
      j->field("error", r.draco_error);
      j->endObject();
    }
    j->key("midpoint_rms_at_adaptive_bytes");
    j->beginArray();
    for (double x : r.midpoint_at_adaptive) j->value(x);
    j->endArray();
    j->field("levels_checked", static_cast<uint64_t>(r.checked));
    j->key("levels_equal");
    j->beginArray();
    for (int l : r.equal_levels) j->value(l);
    j->endArray();
    j->key("levels_above");
    j->beginArray();
    for (int l : r.above_levels) j->value(l);
    j->endArray();
    j->field("adaptive_below_midpoint", r.checked > 0 && r.above_levels.empty());
    j->field("same_pyramid", r.same_pyramid);
    j->field("level_meshes_measured", static_cast<uint64_t>(r.meshes_measured));
    j->field("level_meshes_reused", static_cast<uint64_t>(r.meshes_reused));
    j->field("seconds", r.seconds);
    if (r.svg_path.empty()) {
      j->key("svg");
      j->null();
    } else {
      j->field("svg", r.svg_path);
    }
    j->endObject();
  }
  j->endArray();
}

// Top level: "position_bits", "meshes" and "summary" are those of the first bit depth of the
// run (the whole document when a single one was asked for, as before --bits took a list);
// "by_bits" holds every bit depth, and "size_ratios" the summary table across them.
std::string jsonReport(const std::vector<BitsRun>& runs, const std::vector<RdResult>& rd,
                       bool with_rd, const std::vector<ScalingRow>& scaling, bool with_scaling,
                       int runs_per_codec, int effort) {
  JsonWriter j;
  j.beginObject();
  j.field("tool", "wavemesh-bench");
  j.field("position_bits", runs[0].bits);
  j.field("runs", runs_per_codec);
  j.field("effort", effort);
  jsonMeshes(&j, runs[0].rows);
  jsonSummary(&j, runs[0].summary);
  j.key("position_bits_list");
  j.beginArray();
  for (const BitsRun& run : runs) j.value(run.bits);
  j.endArray();
  j.key("by_bits");
  j.beginArray();
  for (const BitsRun& run : runs) {
    j.beginObject();
    j.field("position_bits", run.bits);
    jsonMeshes(&j, run.rows);
    jsonSummary(&j, run.summary);
    j.endObject();
  }
  j.endArray();
  j.key("size_ratios");
  j.beginObject();
  j.field("threshold", kRatioThreshold);
  j.key("meshes");
  j.beginArray();
  for (size_t m = 0; m < runs[0].rows.size(); ++m) {
    j.beginObject();
    j.field("mesh", runs[0].rows[m].name);
    j.key("wm_over_cl10");
    j.beginArray();
    for (const BitsRun& run : runs) j.value(run.rows[m].size_ratio);
    j.endArray();
    j.endObject();
  }
  j.endArray();
  j.key("by_bits");
  j.beginArray();
  for (const BitsRun& run : runs) {
    const RatioSummary r = ratioSummary(run.rows);
    j.beginObject();
    j.field("position_bits", run.bits);
    j.field("meshes", static_cast<uint64_t>(r.meshes));
    j.field("geomean", r.geomean);
    j.field("max", r.max);
    if (r.meshes) {
      j.field("max_mesh", r.max_mesh);
    } else {
      j.key("max_mesh");
      j.null();
    }
    j.field("above_threshold", static_cast<uint64_t>(r.above));
    j.endObject();
  }
  j.endArray();
  j.endObject();
  if (with_rd) jsonRateDistortion(&j, rd);
  if (with_scaling) {
    j.key("scaling");
    j.beginObject();
    j.key("meshes");
    j.beginArray();
    for (const ScalingRow& r : scaling) {
      j.beginObject();
      j.field("mesh", r.name);
      j.field("target_vertices", static_cast<uint64_t>(r.target_vertices));
      if (r.error.empty()) {
        j.key("error");
        j.null();
      } else {
        j.field("error", r.error);
      }
      if (r.ok) {
        j.field("vertices", r.vertices);
        j.field("triangles", r.triangles);
        j.field("levels", r.levels);
        j.field("bytes", r.bytes);
        j.field("bpv", r.bpv);
        j.field("encode_ms", r.encode_ms);
        j.field("encode_us_per_vertex", r.encode_us_per_vertex);
        j.field("decode_ms", r.decode_ms);
        j.field("peak_rss_before_encode_bytes", r.hwm_before);
        j.field("peak_rss_after_encode_bytes", r.hwm_after);
        j.field("encode_peak_bytes_per_vertex", r.encode_peak_bytes_per_vertex);
        j.field("lossless", r.lossless);
      }
      j.endObject();
    }
    j.endArray();
    j.field("encode_time_per_vertex_ratio_1m_to_50k", scalingRatio(scaling));
    j.endObject();
  }
  j.endObject();
  return j.str() + "\n";
}

bool writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) {
    progress("cannot write " + path);
    return false;
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// Command line

struct Options {
  std::vector<int> bits = {12};  // in the order given, no repeats
  int runs = 5;
  int effort = 1;  // EncodeOptions::effort of the Wavemesh encodes
  std::string json;
  std::string markdown;
  bool generated = false;
  std::string rate_distortion;  // directory of the SVG plots; empty: no rate-distortion
  std::vector<std::string> inputs;
};

void usage(FILE* to) {
  std::fprintf(to,
               "usage: wavemesh-bench [--bits N[,N...]] [--runs R] [--effort E] [--json OUT.json]\n"
               "                      [--markdown OUT.md] [--rate-distortion DIR] [--generated-1m] FILES...\n"
               "  FILES         .obj .off .ply .stl meshes; a directory stands for its mesh files\n"
               "  --bits N,...  quantization bits per coordinate, 8..24, or a comma-separated list\n"
               "                of them, each benchmarked in turn (default 12)\n"
               "  --runs R      encodes and decodes per codec and mesh; medians reported (default 5)\n"
               "  --effort E    Wavemesh encoder effort, 0 or 1 (EncodeOptions::effort, default 1)\n"
               "  --json F      also write the results as JSON to F\n"
               "  --markdown F  also write the tables to F\n"
               "  --rate-distortion DIR  also measure every level's distance to the original,\n"
               "                for both predictors and Draco cl10; tables, and DIR/<mesh>-rd.svg\n"
               "  --generated-1m  scaling test on generated meshes of 50k and 1M vertices\n");
}

bool parseInt(const char* s, int lo, int hi, int* out) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s, &end, 10);
  if (errno != 0 || end == s || *end != '\0' || v < lo || v > hi) return false;
  *out = static_cast<int>(v);
  return true;
}

// "12" or "10,12,14": integers in lo..hi, no repeats.
bool parseIntList(const std::string& s, int lo, int hi, std::vector<int>* out) {
  std::vector<int> values;
  size_t begin = 0;
  while (true) {
    const size_t comma = s.find(',', begin);
    const std::string item = s.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin);
    int v = 0;
    if (!parseInt(item.c_str(), lo, hi, &v)) return false;
    if (std::find(values.begin(), values.end(), v) != values.end()) return false;
    values.push_back(v);
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  *out = std::move(values);
  return true;
}

bool isMeshFile(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl";
}

std::vector<std::string> expandInputs(const std::vector<std::string>& inputs) {
  std::vector<std::string> files;
  for (const std::string& input : inputs) {
    std::error_code ec;
    if (!fs::is_directory(input, ec)) {
      files.push_back(input);
      continue;
    }
    std::vector<std::string> found;
    for (const fs::directory_entry& entry : fs::directory_iterator(input, ec)) {
      std::error_code entry_ec;
      if (entry.is_regular_file(entry_ec) && isMeshFile(entry.path())) {
        found.push_back(entry.path().string());
      }
    }
    if (ec) progress("cannot list " + input + ": " + ec.message());
    if (found.empty()) progress("no mesh files in " + input);
    std::sort(found.begin(), found.end());
    files.insert(files.end(), found.begin(), found.end());
  }
  return files;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], kChildFlag) == 0) {
    int bits = 0, effort = 0;
    if (argc != 5 || !parseInt(argv[3], 8, 24, &bits) || !parseInt(argv[4], 0, 1, &effort)) {
      std::fprintf(stderr, "wavemesh-bench: bad %s arguments\n", kChildFlag);
      return 2;
    }
    return runScalingChild(argv[2], bits, effort);
  }

  Options opt;
  bool options_done = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto needValue = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "wavemesh-bench: %s needs a value\n", name);
        std::exit(2);
      }
      return argv[++i];
    };
    if (options_done || arg.empty() || arg[0] != '-' || arg == "-") {
      opt.inputs.push_back(arg);
    } else if (arg == "--") {
      options_done = true;
    } else if (arg == "--bits") {
      if (!parseIntList(needValue("--bits"), 8, 24, &opt.bits)) {
        std::fprintf(stderr,
                     "wavemesh-bench: --bits must be an integer in 8..24 or a comma-separated "
                     "list of them without repeats\n");
        return 2;
      }
    } else if (arg == "--runs") {
      if (!parseInt(needValue("--runs"), 1, 1000000, &opt.runs)) {
        std::fprintf(stderr, "wavemesh-bench: --runs must be a positive integer\n");
        return 2;
      }
    } else if (arg == "--effort") {
      if (!parseInt(needValue("--effort"), 0, 1, &opt.effort)) {
        std::fprintf(stderr, "wavemesh-bench: --effort must be 0 or 1\n");
        return 2;
      }
    } else if (arg == "--json") {
      opt.json = needValue("--json");
    } else if (arg == "--markdown") {
      opt.markdown = needValue("--markdown");
    } else if (arg == "--rate-distortion") {
      opt.rate_distortion = needValue("--rate-distortion");
    } else if (arg == "--generated-1m") {
      opt.generated = true;
    } else if (arg == "--help" || arg == "-h") {
      usage(stdout);
      return 0;
    } else {
      std::fprintf(stderr, "wavemesh-bench: unknown option %s\n", arg.c_str());
      usage(stderr);
      return 2;
    }
  }
  if (opt.inputs.empty() && !opt.generated) {
    usage(stderr);
    return 2;
  }

  bool all_ok = true;
  const std::vector<std::string> files = expandInputs(opt.inputs);
  if (!opt.inputs.empty() && files.empty()) all_ok = false;
  std::vector<BitsRun> runs(opt.bits.size());
  for (size_t b = 0; b < runs.size(); ++b) runs[b].bits = opt.bits[b];
  const bool with_rd = !opt.rate_distortion.empty();
  if (with_rd) {
    std::error_code ec;
    fs::create_directories(opt.rate_distortion, ec);
    if (ec) {
      std::fprintf(stderr, "wavemesh-bench: cannot create %s: %s\n", opt.rate_distortion.c_str(),
                   ec.message().c_str());
      return 1;
    }
  }
  std::vector<RdResult> rd;
  std::vector<std::string> plot_names;
  for (size_t i = 0; i < files.size(); ++i) {
    progress(format("[%zu/%zu] %s", i + 1, files.size(), files[i].c_str()));
    const InputMesh input = readInput(files[i]);
    for (BitsRun& run : runs) {
      run.rows.push_back(benchMesh(input, run.bits, opt.runs, opt.effort));
      if (!run.rows.back().error.empty()) all_ok = false;
    }
    if (!with_rd || !input.ok) continue;
    // The plot's file name: the mesh file's stem, or its name, or name-index, whichever is
    // not taken yet by an earlier input.
    const fs::path path(files[i]);
    std::string plot = path.stem().string();
    auto taken = [&](const std::string& n) {
      return std::find(plot_names.begin(), plot_names.end(), n) != plot_names.end();
    };
    if (taken(plot)) plot = path.filename().string();
    if (taken(plot)) plot += format("-%zu", i + 1);
    plot_names.push_back(plot);
    const wmbench::Surface original(input.mesh.positions, input.mesh.indices);
    for (const BitsRun& run : runs) {
      RdResult r = rateDistortion(input, run.bits, opt.effort, original);
      const std::string file =
          plot + (runs.size() > 1 ? format("-%dbit", run.bits) : std::string()) + "-rd.svg";
      const std::string svg_path = (fs::path(opt.rate_distortion) / file).string();
      if (writeFile(svg_path, rdSvg(r))) {
        r.svg_path = svg_path;
      } else {
        all_ok = false;
      }
      if (!r.adaptive.ok || !r.midpoint.ok || !r.draco_ok) all_ok = false;
      rd.push_back(std::move(r));
    }
  }
  std::string report;
  if (!files.empty()) {
    for (BitsRun& run : runs) {
      run.summary = summarize(run.rows);
      report += (report.empty() ? "" : "\n") + meshReport(run.rows, run.summary, run.bits, opt.runs, opt.effort);
    }
    report += "\n" + ratioSummaryReport(runs);
  }
  for (const RdResult& r : rd) report += "\n" + rdReport(r);
  if (!report.empty()) {
    std::fputs(report.c_str(), stdout);
    std::fflush(stdout);
  }

  std::vector<ScalingRow> scaling;
  if (opt.generated) {
    const std::string exe = selfExecutable();
    // The 1M case first; each case runs in a fresh process anyway.
    const std::pair<const char*, uint32_t> cases[] = {{"sphere-1m", 1000000}, {"sphere-50k", 50000}};
    for (const auto& c : cases) {
      if (exe.empty()) {
        ScalingRow row;
        row.name = c.first;
        row.target_vertices = c.second;
        row.error = "cannot find the bench executable (/proc/self/exe)";
        scaling.push_back(row);
      } else {
        scaling.push_back(scalingCase(c.first, c.second, 20030914, opt.bits[0], opt.effort, exe));
      }
      if (!scaling.back().error.empty()) {
        progress(scaling.back().name + ": " + scaling.back().error);
        all_ok = false;
      }
    }
    const std::string table = scalingReport(scaling, opt.bits[0], opt.effort);
    std::fputs((report.empty() ? "" : "\n"), stdout);
    std::fputs(table.c_str(), stdout);
    report += (report.empty() ? "" : "\n") + table;
  }

  if (!opt.markdown.empty() && !writeFile(opt.markdown, report)) all_ok = false;
  if (!opt.json.empty() &&
      !writeFile(opt.json, jsonReport(runs, rd, !opt.rate_distortion.empty(), scaling,
                                      opt.generated, opt.runs, opt.effort))) {
    all_ok = false;
  }
  return all_ok ? 0 : 1;
}

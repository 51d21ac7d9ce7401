#include "measure.h"

#include <memory>
#include <utility>
#include <vector>

#include "grid_lossless_check.h"
#include "text_format.h"
#include "wavemesh/wavemesh.h"

namespace wmbench {

wavemesh::EncodeOptions benchEncodeOptions(int bits, int effort) {
  wavemesh::EncodeOptions options;
  options.threads = 1;
  options.position_bits = bits;
  options.effort = effort;
  return options;
}

namespace {

// Keeps the first failure as the row's error, and reports every one.
void fail(MeshRow* row, const std::string& message) {
  if (row->error.empty()) row->error = message;
  progress(row->name + ": " + message);
}

// Encodes and decodes `runs` times, keeping the last stream and decoded mesh for the figures
// and the lossless check.
void benchWavemesh(const InputMesh& in, int bits, int runs, int effort, MeshRow* row) {
  const double v = static_cast<double>(row->vertices);
  const wavemesh::EncodeOptions options = benchEncodeOptions(bits, effort);
  std::vector<uint8_t> stream;
  wavemesh::StreamInfo info;
  std::vector<double> times;
  for (int r = 0; r < runs; ++r) {
    std::vector<uint8_t> out;
    wavemesh::StreamInfo run_info;
    const Clock::time_point start = Clock::now();
    const wavemesh::Status status = wavemesh::encode(in.mesh, options, &out, &run_info);
    times.push_back(msSince(start));
    if (!status.ok()) {
      fail(row, "wavemesh encode: " + status.message);
      return;
    }
    if (r + 1 == runs) {
      stream = std::move(out);
      info = std::move(run_info);
    }
  }
  row->wm_encode_ms = median(times);
  row->levels = static_cast<int>(info.levels.size());
  row->base_vertices = info.levels.empty() ? 0 : info.levels[0].vertices;
  row->wm_bytes = info.bytes;
  uint64_t conn_bits = 0, geom_bits = 0;
  for (const wavemesh::LevelInfo& level : info.levels) {
    conn_bits += level.connectivity_bits;
    geom_bits += level.geometry_bits;
  }
  if (v > 0) {
    row->wm_bpv = 8.0 * static_cast<double>(row->wm_bytes) / v;
    row->conn_bpv = static_cast<double>(conn_bits) / v;
    row->geom_bpv = static_cast<double>(geom_bits) / v;
  }
  if (info.bytes != stream.size()) {
    progress(format("%s: warning: StreamInfo.bytes = %llu but the stream has %zu bytes",
                    row->name.c_str(), static_cast<unsigned long long>(info.bytes),
                    stream.size()));
  }

  times.clear();
  wavemesh::DecodedMesh decoded;
  for (int r = 0; r < runs; ++r) {
    wavemesh::DecodedMesh out;
    const Clock::time_point start = Clock::now();
    const wavemesh::Status status = wavemesh::decode(stream.data(), stream.size(), &out);
    times.push_back(msSince(start));
    if (!status.ok()) {
      fail(row, "wavemesh decode: " + status.message);
      return;
    }
    if (r + 1 == runs) decoded = std::move(out);
  }
  row->wm_ok = true;
  row->wm_decode_ms = median(times);
  std::string why;
  row->lossless = checkLossless(in.input, bits, decoded, &why);
  if (!row->lossless) fail(row, "not lossless: " + why);
}

}  // namespace

MeshRow benchMesh(const InputMesh& in, int bits, int runs, int effort) {
  MeshRow row;
  row.path = in.path;
  row.name = in.name;
  if (!in.ok) {
    row.error = in.error;
    return row;
  }
  row.read_ok = true;
  row.vertices = in.input.vertexCount();
  row.triangles = in.input.triangleCount();
  progress(format("%s: %d bits", row.name.c_str(), bits));

  benchWavemesh(in, bits, runs, effort, &row);

  const std::unique_ptr<draco::Mesh> draco_mesh =
      dracoCanEncode(in.input) ? toDraco(in.input) : nullptr;
  for (int level : {7, 10}) {
    progress(format("%s: draco cl%d", row.name.c_str(), level));
    DracoFigures f;
    if (!draco_mesh) {
      f.error = kDracoSkipped;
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

}  // namespace wmbench

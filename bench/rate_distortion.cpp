#include "rate_distortion.h"

#include <algorithm>
#include <cmath>

#include "draco_codec.h"
#include "measure.h"
#include "text_format.h"
#include "wavemesh/wavemesh.h"

namespace wmbench {

namespace {

void measureDistance(const std::vector<float>& positions, const std::vector<uint32_t>& indices,
                     const Surface& original, RdPoint* p) {
  const Surface level(positions, indices);
  const MeshDistance d = meshDistance(level, original);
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
  explicit DistanceCache(const Surface& original) : original_(original) {}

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

  const Surface& original_;
  std::vector<Entry> entries_;
  size_t reused_ = 0;
};

// Encodes with `prediction` and measures the mesh of every level against the original.
RdCurve rdCurve(const InputMesh& in, int bits, int effort, wavemesh::EncodeOptions::Prediction prediction,
                DistanceCache* cache) {
  RdCurve curve;
  wavemesh::EncodeOptions options = benchEncodeOptions(bits, effort);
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

// Draco cl10: one point, its decoded mesh against the original.
void dracoPoint(const InputMesh& in, int bits, const Surface& original, RdResult* r) {
  if (!dracoCanEncode(in.input)) {
    r->draco_error = kDracoSkipped;
    return;
  }
  progress(format("%s: rate-distortion at %d bits, draco cl10", in.name.c_str(), bits));
  const DracoRoundTrip d = dracoRoundTrip(in.input, bits, 10);
  if (!d.ok) {
    r->draco_error = d.error;
    return;
  }
  r->draco.vertices = d.positions.size() / 3;
  r->draco.triangles = d.indices.size() / 3;
  r->draco.bytes = d.bytes;
  r->draco.bpv = r->vertices ? 8.0 * static_cast<double>(d.bytes) / static_cast<double>(r->vertices)
                             : kNaN;
  measureDistance(d.positions, d.indices, original, &r->draco);
  r->draco_ok = true;
}

// Adaptive against midpoint at the same bytes received.
void compareCurves(RdResult* r) {
  const std::vector<RdPoint>& a = r->adaptive.points;
  const std::vector<RdPoint>& m = r->midpoint.points;
  r->same_pyramid = a.size() == m.size();
  for (size_t k = 0; k < a.size() && r->same_pyramid; ++k) {
    r->same_pyramid = a[k].vertices == m[k].vertices && a[k].triangles == m[k].triangles;
  }
  for (const RdPoint& p : a) {
    const double mid = rmsAtBytes(m, static_cast<double>(p.bytes));
    r->midpoint_at_adaptive.push_back(mid);
    if (!std::isfinite(mid) || !std::isfinite(p.rms)) continue;
    ++r->checked;
    const double tolerance = 1e-9 * std::max(mid, p.rms);
    if (std::fabs(p.rms - mid) <= tolerance) {
      r->equal_levels.push_back(p.level);
    } else if (p.rms > mid) {
      r->above_levels.push_back(p.level);
    }
  }
}

}  // namespace

RdResult rateDistortion(const InputMesh& in, int bits, int effort, const Surface& original) {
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

  dracoPoint(in, bits, original, &r);
  if (!r.draco_ok) progress(in.name + ": " + r.draco_error);

  if (r.adaptive.ok && r.midpoint.ok) compareCurves(&r);
  r.seconds = msSince(start) / 1000.0;
  progress(format("%s: rate-distortion at %d bits done in %.1f s", in.name.c_str(), bits, r.seconds));
  return r;
}

}  // namespace wmbench

// The JSON document of --json, built with nlohmann::ordered_json so that the keys come out in
// the order written here (the order bench/README.md describes them in, and the one earlier
// versions of the bench wrote). A figure that could not be measured (NaN) is null.
#include <cmath>
#include <cstdint>

#include <nlohmann/json.hpp>

#include "report.h"

namespace wmbench {

namespace {

using Json = nlohmann::ordered_json;

Json number(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

Json stringOrNull(const std::string& s) { return s.empty() ? Json(nullptr) : Json(s); }

Json dracoJson(const DracoFigures& f) {
  Json j;
  j["ok"] = f.ok;
  if (f.ok) {
    j["bytes"] = f.bytes;
    j["bpv"] = number(f.bpv);
    j["encode_ms"] = number(f.encode_ms);
    j["decode_ms"] = number(f.decode_ms);
    j["decoded_triangles"] = f.decoded_faces;
  } else {
    j["error"] = f.error;
  }
  return j;
}

Json meshesJson(const std::vector<MeshRow>& rows) {
  Json meshes = Json::array();
  for (const MeshRow& r : rows) {
    Json j;
    j["mesh"] = r.name;
    j["path"] = r.path;
    j["error"] = stringOrNull(r.error);
    if (r.read_ok) {
      j["vertices"] = r.vertices;
      j["triangles"] = r.triangles;
      Json& wm = j["wavemesh"];
      wm["ok"] = r.wm_ok;
      wm["levels"] = r.levels;
      wm["base_vertices"] = r.base_vertices;
      wm["bytes"] = r.wm_bytes;
      wm["bpv"] = number(r.wm_bpv);
      wm["connectivity_bpv"] = number(r.conn_bpv);
      wm["geometry_bpv"] = number(r.geom_bpv);
      wm["encode_ms"] = number(r.wm_encode_ms);
      wm["decode_ms"] = number(r.wm_decode_ms);
      wm["lossless"] = r.lossless;
      j["draco_cl7"] = dracoJson(r.cl7);
      j["draco_cl10"] = dracoJson(r.cl10);
      Json& ratios = j["ratios_vs_cl10"];
      ratios["size"] = number(r.size_ratio);
      ratios["encode_time"] = number(r.encode_ratio);
      ratios["decode_time"] = number(r.decode_ratio);
    }
    meshes.push_back(std::move(j));
  }
  return meshes;
}

Json summaryJson(const Summary& summary) {
  Json j;
  j["meshes"] = static_cast<uint64_t>(summary.meshes);
  j["geomean_size_ratio"] = number(summary.size_ratio);
  j["geomean_encode_time_ratio"] = number(summary.encode_ratio);
  j["geomean_decode_time_ratio"] = number(summary.decode_ratio);
  return j;
}

// The summary table across bit depths (ratioSummaryReport's, in markdown).
Json sizeRatiosJson(const std::vector<BitsRun>& runs) {
  Json j;
  j["threshold"] = kRatioThreshold;
  Json& meshes = j["meshes"] = Json::array();
  for (size_t m = 0; m < runs[0].rows.size(); ++m) {
    Json ratios = Json::array();
    for (const BitsRun& run : runs) ratios.push_back(number(run.rows[m].size_ratio));
    meshes.push_back({{"mesh", runs[0].rows[m].name}, {"wm_over_cl10", std::move(ratios)}});
  }
  Json& by_bits = j["by_bits"] = Json::array();
  for (const BitsRun& run : runs) {
    const RatioSummary r = ratioSummary(run.rows);
    Json b;
    b["position_bits"] = run.bits;
    b["meshes"] = static_cast<uint64_t>(r.meshes);
    b["geomean"] = number(r.geomean);
    b["max"] = number(r.max);
    b["max_mesh"] = r.meshes ? Json(r.max_mesh) : Json(nullptr);
    b["above_threshold"] = static_cast<uint64_t>(r.above);
    by_bits.push_back(std::move(b));
  }
  return j;
}

Json rdPointJson(const RdPoint& p, bool with_level) {
  Json j;
  if (with_level) j["level"] = p.level;
  j["vertices"] = p.vertices;
  j["triangles"] = p.triangles;
  j["bytes"] = p.bytes;
  j["bpv"] = number(p.bpv);
  j["rms"] = number(p.rms);
  j["hausdorff"] = number(p.hausdorff);
  j["rms_to_original"] = number(p.rms_to_original);
  j["max_to_original"] = number(p.max_to_original);
  j["rms_from_original"] = number(p.rms_from_original);
  j["max_from_original"] = number(p.max_from_original);
  return j;
}

Json rdCurveJson(const RdCurve& c) {
  Json j;
  j["ok"] = c.ok;
  if (!c.error.empty()) j["error"] = c.error;
  Json& levels = j["levels"] = Json::array();
  for (const RdPoint& p : c.points) levels.push_back(rdPointJson(p, true));
  return j;
}

Json rateDistortionJson(const std::vector<RdResult>& results) {
  Json all = Json::array();
  for (const RdResult& r : results) {
    Json j;
    j["mesh"] = r.name;
    j["path"] = r.path;
    j["position_bits"] = r.bits;
    j["vertices"] = r.vertices;
    j["bbox_diagonal"] = number(r.diagonal);
    j["adaptive"] = rdCurveJson(r.adaptive);
    j["midpoint"] = rdCurveJson(r.midpoint);
    j["draco_cl10"] = r.draco_ok ? rdPointJson(r.draco, false) : Json{{"error", r.draco_error}};
    Json& at = j["midpoint_rms_at_adaptive_bytes"] = Json::array();
    for (double x : r.midpoint_at_adaptive) at.push_back(number(x));
    j["levels_checked"] = static_cast<uint64_t>(r.checked);
    j["levels_equal"] = r.equal_levels;
    j["levels_above"] = r.above_levels;
    j["adaptive_below_midpoint"] = r.checked > 0 && r.above_levels.empty();
    j["same_pyramid"] = r.same_pyramid;
    j["level_meshes_measured"] = static_cast<uint64_t>(r.meshes_measured);
    j["level_meshes_reused"] = static_cast<uint64_t>(r.meshes_reused);
    j["seconds"] = number(r.seconds);
    j["svg"] = stringOrNull(r.svg_path);
    all.push_back(std::move(j));
  }
  return all;
}

Json scalingJson(const std::vector<ScalingRow>& rows) {
  Json j;
  Json& meshes = j["meshes"] = Json::array();
  for (const ScalingRow& r : rows) {
    Json m;
    m["mesh"] = r.name;
    m["target_vertices"] = static_cast<uint64_t>(r.target_vertices);
    m["error"] = stringOrNull(r.error);
    if (r.ok) {
      m["vertices"] = r.vertices;
      m["triangles"] = r.triangles;
      m["levels"] = r.levels;
      m["bytes"] = r.bytes;
      m["bpv"] = number(r.bpv);
      m["encode_ms"] = number(r.encode_ms);
      m["encode_us_per_vertex"] = number(r.encode_us_per_vertex);
      m["decode_ms"] = number(r.decode_ms);
      m["peak_rss_before_encode_bytes"] = r.hwm_before;
      m["peak_rss_after_encode_bytes"] = r.hwm_after;
      m["encode_peak_bytes_per_vertex"] = number(r.encode_peak_bytes_per_vertex);
      m["lossless"] = r.lossless;
    }
    meshes.push_back(std::move(m));
  }
  j["encode_time_per_vertex_ratio_1m_to_50k"] = number(scalingRatio(rows));
  return j;
}

}  // namespace

// Top level: "position_bits", "meshes" and "summary" are those of the first bit depth of the
// run (the whole document when a single one was asked for, as before --bits took a list);
// "by_bits" holds every bit depth, and "size_ratios" the summary table across them.
std::string jsonReport(const std::vector<BitsRun>& runs, const std::vector<RdResult>& rd,
                       bool with_rd, const std::vector<ScalingRow>& scaling, bool with_scaling,
                       int runs_per_codec, int effort) {
  Json j;
  j["tool"] = "wavemesh-bench";
  j["position_bits"] = runs[0].bits;
  j["runs"] = runs_per_codec;
  j["effort"] = effort;
  j["meshes"] = meshesJson(runs[0].rows);
  j["summary"] = summaryJson(runs[0].summary);
  Json& bits = j["position_bits_list"] = Json::array();
  for (const BitsRun& run : runs) bits.push_back(run.bits);
  Json& by_bits = j["by_bits"] = Json::array();
  for (const BitsRun& run : runs) {
    by_bits.push_back({{"position_bits", run.bits},
                       {"meshes", meshesJson(run.rows)},
                       {"summary", summaryJson(run.summary)}});
  }
  j["size_ratios"] = sizeRatiosJson(runs);
  if (with_rd) j["rate_distortion"] = rateDistortionJson(rd);
  if (with_scaling) j["scaling"] = scalingJson(scaling);
  // Paths and error messages are bytes from the file system and the codecs: invalid UTF-8 is
  // replaced (U+FFFD) rather than thrown on, so that the document is always written.
  return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

}  // namespace wmbench

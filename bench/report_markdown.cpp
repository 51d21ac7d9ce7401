#include <algorithm>
#include <cstddef>

#include "report.h"
#include "text_format.h"

namespace wmbench {

namespace {

// A GitHub-flavoured markdown table, columns padded to their widest cell so that it reads as
// a table on a terminal too; `right_align` per column (numbers right, names left).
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

}  // namespace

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

}  // namespace wmbench

// wavemesh-bench: compares Wavemesh with Draco (compression levels 7 and 10) on the same
// meshes, in one process, at the same number of quantization bits, and checks that Wavemesh
// is lossless on the quantization grid. With --generated-1m it also measures how encoding
// time and memory scale from 50k to 1M vertices on generated meshes.
//
//   wavemesh-bench [--bits N[,N...]] [--runs R] [--effort E] [--json OUT.json]
//                  [--markdown OUT.md] [--rate-distortion DIR] [--generated-1m] FILES...
//
// With several bit depths every mesh is benchmarked at each, and a summary table of the size
// ratios Wavemesh / Draco cl10 across bit depths follows the per-bit-depth tables. With
// --rate-distortion, every level of the stream (default and midpoint-only prediction) and
// Draco cl10's decoded mesh are measured against the original (rate_distortion.h) and
// tabulated against the bytes received, with an SVG plot per mesh and bit depth in DIR.
//
// Tables go to stdout, progress to stderr. Exit status: 0 when every mesh was read, encoded
// and decoded losslessly; 1 otherwise; 2 on a usage error.
//
// This file only runs the parts in order: bench_options (command line), input_mesh (files),
// measure (the codecs), rate_distortion, scaling, summary, and the report_* writers.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "bench_options.h"
#include "input_mesh.h"
#include "measure.h"
#include "mesh_distance.h"
#include "rate_distortion.h"
#include "report.h"
#include "scaling.h"
#include "summary.h"
#include "text_format.h"

namespace {

namespace fs = std::filesystem;
using namespace wmbench;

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

// The plot's file name for input `index` (from 0): the mesh file's stem, or its name, or
// name-index, whichever is not taken yet by an earlier input, so that two inputs never write
// the same plot.
std::string plotName(const std::string& file, size_t index, std::vector<std::string>* taken_names) {
  const fs::path path(file);
  std::string plot = path.stem().string();
  auto taken = [&](const std::string& n) {
    return std::find(taken_names->begin(), taken_names->end(), n) != taken_names->end();
  };
  if (taken(plot)) plot = path.filename().string();
  if (taken(plot)) plot += format("-%zu", index + 1);
  taken_names->push_back(plot);
  return plot;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], kScalingChildFlag) == 0) return scalingChildMain(argc, argv);

  Options opt;
  const int status = parseOptions(argc, argv, &opt);
  if (status >= 0) return status;

  bool all_ok = true;
  const std::vector<std::string> files = meshFiles(opt.inputs);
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

  // Each file is read once and measured at every bit depth before the next is read.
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
    const std::string plot = plotName(files[i], i, &plot_names);
    const Surface original(input.mesh.positions, input.mesh.indices);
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

  // The tables are printed once everything is measured, so that progress lines on stderr do
  // not interleave with them on a terminal.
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
    scaling = runScalingTest(opt.bits[0], opt.effort);
    for (const ScalingRow& row : scaling) {
      if (!row.error.empty()) all_ok = false;
    }
    const std::string table = scalingReport(scaling, opt.bits[0], opt.effort);
    std::fputs((report.empty() ? "" : "\n"), stdout);
    std::fputs(table.c_str(), stdout);
    report += (report.empty() ? "" : "\n") + table;
  }

  if (!opt.markdown.empty() && !writeFile(opt.markdown, report)) all_ok = false;
  if (!opt.json.empty() &&
      !writeFile(opt.json, jsonReport(runs, rd, with_rd, scaling, opt.generated, opt.runs, opt.effort))) {
    all_ok = false;
  }
  return all_ok ? 0 : 1;
}

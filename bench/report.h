// The bench's three outputs of the same results: markdown tables (stdout, and --markdown),
// one JSON document (--json) and an SVG plot per rate-distortion result. Each is written by
// its own file (report_markdown.cpp, report_json.cpp, report_svg.cpp); none of them measures
// anything, so the outputs always agree with each other.
#pragma once

#include <string>
#include <vector>

#include "rate_distortion.h"
#include "scaling.h"
#include "summary.h"

namespace wmbench {

// report_markdown.cpp

// The table of one bit depth, with its heading and the geometric means below it.
std::string meshReport(const std::vector<MeshRow>& rows, const Summary& summary, int bits, int runs,
                       int effort);

// One row per mesh, one column per bit depth: Wavemesh bytes / Draco cl10 bytes.
std::string ratioSummaryReport(const std::vector<BitsRun>& runs);

// The table of one mesh and bit depth, with Draco cl10's point and the verdict below it.
std::string rdReport(const RdResult& r);

std::string scalingReport(const std::vector<ScalingRow>& rows, int bits, int effort);

// report_json.cpp

// The whole run as one JSON document (bench/README.md describes its keys), newline-terminated.
// `runs` holds at least one bit depth.
std::string jsonReport(const std::vector<BitsRun>& runs, const std::vector<RdResult>& rd,
                       bool with_rd, const std::vector<ScalingRow>& scaling, bool with_scaling,
                       int runs_per_codec, int effort);

// report_svg.cpp

// The RMS distance against bits per input vertex received, like Fig. 3 of the Wavemesh paper.
std::string rdSvg(const RdResult& r);

}  // namespace wmbench

#include "bench_options.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <utility>

namespace wmbench {

namespace {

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

}  // namespace

bool parseInt(const char* s, int lo, int hi, int* out) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s, &end, 10);
  if (errno != 0 || end == s || *end != '\0' || v < lo || v > hi) return false;
  *out = static_cast<int>(v);
  return true;
}

int parseOptions(int argc, char** argv, Options* opt) {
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
      opt->inputs.push_back(arg);
    } else if (arg == "--") {
      options_done = true;
    } else if (arg == "--bits") {
      if (!parseIntList(needValue("--bits"), 8, 24, &opt->bits)) {
        std::fprintf(stderr,
                     "wavemesh-bench: --bits must be an integer in 8..24 or a comma-separated "
                     "list of them without repeats\n");
        return 2;
      }
    } else if (arg == "--runs") {
      if (!parseInt(needValue("--runs"), 1, 1000000, &opt->runs)) {
        std::fprintf(stderr, "wavemesh-bench: --runs must be a positive integer\n");
        return 2;
      }
    } else if (arg == "--effort") {
      if (!parseInt(needValue("--effort"), 0, 1, &opt->effort)) {
        std::fprintf(stderr, "wavemesh-bench: --effort must be 0 or 1\n");
        return 2;
      }
    } else if (arg == "--json") {
      opt->json = needValue("--json");
    } else if (arg == "--markdown") {
      opt->markdown = needValue("--markdown");
    } else if (arg == "--rate-distortion") {
      opt->rate_distortion = needValue("--rate-distortion");
    } else if (arg == "--generated-1m") {
      opt->generated = true;
    } else if (arg == "--help" || arg == "-h") {
      usage(stdout);
      return 0;
    } else {
      std::fprintf(stderr, "wavemesh-bench: unknown option %s\n", arg.c_str());
      usage(stderr);
      return 2;
    }
  }
  if (opt->inputs.empty() && !opt->generated) {
    usage(stderr);
    return 2;
  }
  return -1;
}

}  // namespace wmbench

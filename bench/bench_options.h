// The command line of wavemesh-bench (bench/README.md lists the options). Usage errors exit
// with status 2, so that scripts can tell them from a failed measurement (status 1).
#pragma once

#include <string>
#include <vector>

namespace wmbench {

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

// Parses argv into `options`. Returns -1 to go on, or the status to exit with: 0 after
// --help, 2 on a usage error (the message and the usage already printed on stderr).
int parseOptions(int argc, char** argv, Options* options);

// A decimal integer in lo..hi, the whole string.
bool parseInt(const char* s, int lo, int hi, int* out);

}  // namespace wmbench

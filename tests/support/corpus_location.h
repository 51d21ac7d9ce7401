// Where the shared corpus is, for every suite that reads it: $WAVEMESH_CORPUS, else the
// build's WAVEMESH_CORPUS_DIR (../shared/corpus beside the checkout). Suites skip with a
// message when it is absent, unless WAVEMESH_REQUIRE_CORPUS=1 (CI) makes that a failure.
#pragma once

#include <cstdlib>
#include <string>

#ifndef WAVEMESH_CORPUS_DIR
#define WAVEMESH_CORPUS_DIR "../shared/corpus"
#endif

namespace wavemesh_test {

inline std::string corpusDir() {
  const char* env = std::getenv("WAVEMESH_CORPUS");
  return env != nullptr && *env != '\0' ? env : WAVEMESH_CORPUS_DIR;
}

inline bool corpusRequired() {
  const char* env = std::getenv("WAVEMESH_REQUIRE_CORPUS");
  return env != nullptr && std::string(env) == "1";
}

}  // namespace wavemesh_test

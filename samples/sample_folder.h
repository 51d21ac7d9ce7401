// Shared by the sample writers (wavemesh-make-samples, wavemesh-make-gltf-samples): the one
// FOLDER argument, created when missing.
#pragma once

#include <cstdio>
#include <filesystem>
#include <system_error>

namespace wavemesh_samples {

// Reads `tool FOLDER` and creates FOLDER (with its parents) if needed. Returns 0 with
// *folder set, or prints why and returns the exit status: 2 for a wrong command line, 1 when
// the folder cannot be created.
inline int prepareOutputFolder(int argc, char** argv, const char* tool, std::filesystem::path* folder) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s FOLDER\n", argc > 0 ? argv[0] : tool);
    return 2;
  }
  *folder = argv[1];
  std::error_code ec;
  std::filesystem::create_directories(*folder, ec);
  if (ec) {
    std::fprintf(stderr, "cannot create %s: %s\n", folder->string().c_str(), ec.message().c_str());
    return 1;
  }
  return 0;
}

}  // namespace wavemesh_samples

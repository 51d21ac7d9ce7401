// Batch mode of gltf-transcode:
//
//   gltf-transcode encode IN... --out-dir DIR [--jobs N] [--format glb|gltf] [--json] [--quiet] [encode options]
//   gltf-transcode decode IN... --out-dir DIR [--jobs N] [--format glb|gltf] [--json] [--quiet] [decode options]
//
// Every IN is a file or a folder (walked recursively for .gltf and .glb, and for encode also
// .obj .off .ply .stl). Each file is processed by the single-file command (the Hooks below,
// given by gltf_transcode.cpp), on a pool of N threads, into DIR under the same relative path
// (relative to the folder given; a file given directly goes to DIR itself).
#pragma once

#include <cstdint>
#include <functional>
#include <mutex>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "wavemesh/gltf.h"

namespace batch {

// Copies the relative image files of assets beside their outputs, so that an output folder
// of .gltf files (or .glb files with external images) is complete; shared by every file of a
// batch so that an image used by several assets is copied once.
class ImageCopier {
 public:
  // Before writeAsset: if every relative image URI of `asset` stays below the asset's folder,
  // plans the copies of the image files beside `output` (at the same relative path) and sets
  // asset->base_dir to the output's folder, so that writeAsset keeps the URIs as they are;
  // an image file that is missing is not copied (warning). If a URI leads outside the asset's
  // folder ("../x.png"), changes nothing: writeAsset then points every URI back at the
  // input's images, and `warning` says so.
  struct Plan {
    std::vector<std::pair<std::string, std::string>> copies;  // source, destination
    std::string warning;
  };
  Plan prepare(wavemesh::gltf::Asset* asset, const std::string& output) const;
  // After writeAsset succeeded: copies the planned files (each to a temporary name, then
  // renamed), skipping those this batch already copied. Returns false with `error`.
  bool commit(const Plan& plan, std::string* error);

 private:
  std::mutex mutex_;
  std::set<std::string> done_;
};

// What one file gave.
struct FileResult {
  bool ok = false;
  std::string error;
  uint64_t bytes_in = 0;   // the input and its external buffers
  uint64_t bytes_out = 0;  // every file written (the output and its .bin files), images aside
  std::vector<std::string> written;
  std::vector<std::string> warnings;
};

struct Hooks {
  // -1: `name` is not an option of `verb`; 0: a flag; 1: it takes a value.
  std::function<int(const std::string& verb, const std::string& name)> option_arity;
  // Parses {verb, IN, OUT, options...} as the single-file command would; "" when fine, else
  // the usage error.
  std::function<std::string(const std::vector<std::string>& args)> check;
  // Runs {verb, IN, OUT, options...} as the single-file command does, without printing.
  std::function<FileResult(const std::vector<std::string>& args, ImageCopier* images)> process;
};

// Whether argv (after the program name) is a batch command: encode or decode with --out-dir.
bool isBatchCommand(int argc, char** argv);

// Runs a batch command; returns the exit status (0: every file succeeded, 1: some failed or
// nothing to do, 2: usage error).
int runBatch(int argc, char** argv, const Hooks& hooks);

}  // namespace batch

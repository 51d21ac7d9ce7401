// The editing state of an asset: the JSON plus the bytes of every buffer view, so that
// primitives can be rewritten view by view and the buffers laid out again at the end.
//
// Indices of accessors and buffer views are references all over the JSON. The workspace
// knows where glTF 2.0 puts them (and where the extensions it knows put them; in any other
// extension, a member named "bufferView" is taken as a buffer view reference). finish()
// removes only the accessors and buffer views that were referenced when the workspace was
// made and are not any more (the data a rewrite replaced), renumbers what is left and
// updates every reference; objects nobody referenced in the input are kept as they were.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <vector>

#include "gltf_common.h"

namespace wavemesh {
namespace gltf {
namespace detail {

// Calls `visit` on every JSON integer that refers to an accessor (mesh attributes, indices
// and morph targets, animation samplers, skins, EXT_mesh_gpu_instancing).
void forEachAccessorReference(Json& root, const std::function<void(Json&)>& visit);
// Same for buffer views (accessors and their sparse parts, images, EXT_structural_metadata
// property tables, and "bufferView" members inside any extension object).
void forEachBufferViewReference(Json& root, const std::function<void(Json&)>& visit);

class Workspace {
 public:
  // Validates the buffer views against the buffers and copies their bytes.
  explicit Workspace(Asset* asset);

  Json& json() { return asset_->json; }
  const Json& json() const { return asset_->json; }
  const std::string& baseDir() const { return asset_->base_dir; }

  size_t viewCount() const { return views_.size(); }
  const std::vector<uint8_t>& viewBytes(size_t view) const { return views_[view]; }

  // Appends a buffer view holding `bytes`, in the main buffer or in the fallback buffer.
  // `target` (34962 / 34963) and `byte_stride` are written when non-zero.
  int addView(std::vector<uint8_t> bytes, int target, int byte_stride, bool fallback);
  // Appends an accessor; returns its index.
  int addAccessor(Json accessor);

  // Removes what the edits orphaned, renumbers, and writes the buffers back into the asset:
  // buffer 0 holds every non-fallback view, the next buffer (named "fallback") the others.
  void finish();

 private:
  Asset* asset_;
  std::deque<std::vector<uint8_t>> views_;  // a deque: references stay valid as views are added
  std::vector<uint8_t> fallback_;           // per view
  std::vector<uint8_t> residue_;            // per view: original byteOffset % 4, kept for alignment
  std::vector<uint8_t> accessorUsedBefore_;
  std::vector<uint8_t> viewUsedBefore_;
  Json mainBufferTemplate_;                 // buffer 0's members other than uri/byteLength
};

}  // namespace detail
}  // namespace gltf
}  // namespace wavemesh

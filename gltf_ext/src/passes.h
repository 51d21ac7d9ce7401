// The passes behind the public entry points, throwing GltfError; each works on the asset in
// place (the entry points give them a copy, so that a failure leaves the caller's asset as
// it was).
#pragma once

#include <algorithm>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "gltf_common.h"

namespace wavemesh {
namespace gltf {
namespace detail {

void decodeInPlace(Asset* asset, const DecodeOptions& options, Report* report);
void encodeInPlace(Asset* asset, const EncodeOptions& options, Report* report);

// Primitive groups both passes leave exactly as they are, by the JSON pointer of the group's
// first primitive, each with the warning the encoder gives for it: the KHR_draco_mesh_
// compression primitives encodeInPlace keeps (EncodeOptions::keep_smaller_draco).
using KeptPrimitives = std::map<std::string, std::string>;
void decodeInPlace(Asset* asset, const DecodeOptions& options, Report* report, const KeptPrimitives& keep);

// What a public entry point does around its pass: clears `report` (or uses a local one when
// it is null), runs `pass` on a copy of *asset and keeps the copy only when the pass succeeds.
template <typename Options>
Status runOnCopy(void (*pass)(Asset*, const Options&, Report*), Asset* asset, const Options& options, Report* report) {
  Report local;
  Report* r = report ? report : &local;
  *r = Report();
  Asset work = *asset;
  Status s = guarded([&] { pass(&work, options, r); });
  if (s.ok()) *asset = std::move(work);
  return s;
}

// The message of a codec Status, for an issue or a warning.
inline std::string statusText(const wavemesh::Status& s) { return s.message.empty() ? "codec error" : s.message; }

// Puts the per-primitive rows of a report in (mesh, primitive) order.
inline void sortByPrimitive(std::vector<PrimitiveReport>* primitives) {
  std::sort(primitives->begin(), primitives->end(), [](const PrimitiveReport& a, const PrimitiveReport& b) {
    return a.mesh != b.mesh ? a.mesh < b.mesh : a.primitive < b.primitive;
  });
}

}  // namespace detail
}  // namespace gltf
}  // namespace wavemesh

// The passes behind the public entry points, throwing GltfError; each works on the asset in
// place (the entry points give them a copy, so that a failure leaves the caller's asset as
// it was).
#pragma once

#include "gltf_common.h"

namespace wavemesh {
namespace gltf {
namespace detail {

void decodeInPlace(Asset* asset, const DecodeOptions& options, Report* report);
void encodeInPlace(Asset* asset, const EncodeOptions& options, Report* report);

}  // namespace detail
}  // namespace gltf
}  // namespace wavemesh

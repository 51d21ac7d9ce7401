// The glTF / GLB reader and everything that only reads or expands an asset: parseAsset on
// arbitrary bytes (external files looked up in a folder that does not exist), then
// describeAsset, serializeGlb (and parsing that again) and decodeAsset. Every call must
// return a Status; nothing may throw or crash.
#include <cstdint>
#include <vector>

#include "fuzz_util.h"
#include "wavemesh/gltf.h"

namespace gltf = wavemesh::gltf;
using wavemesh_fuzz::finding;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  gltf::Asset asset;
  if (!gltf::parseAsset(data, size, "/nonexistent/wavemesh-fuzz", &asset).ok()) return 0;
  std::vector<gltf::PrimitiveInfo> info;
  (void)gltf::describeAsset(asset, &info);
  std::vector<uint8_t> glb;
  if (gltf::serializeGlb(asset, &glb).ok()) {
    gltf::Asset again;
    const gltf::Status s = gltf::parseAsset(glb.data(), glb.size(), "/nonexistent/wavemesh-fuzz", &again);
    // Buffers after the first keep their URIs (data URIs included), so the GLB of an asset
    // that parsed parses too, unless a buffer was larger than its byteLength.
    if (!s.ok() && s.error.code == "INVALID_GLB") finding("serializeGlb wrote a GLB its reader refuses: " + s.error.text());
  }
  gltf::DecodeOptions options;
  options.level = size % 3 == 0 ? 0 : -1;
  (void)gltf::decodeAsset(&asset, options);
  return 0;
}

// The glTF encoder path: the first byte picks the options (codec, fallback, position bits),
// the rest is parsed with parseAsset; whatever parses goes through encodeAsset, and an
// encoded asset through serializeGlb, parseAsset and decodeAsset again. Every call must
// return a Status, and the encoder's own output must read back and decode.
#include <cstdint>
#include <vector>

#include "fuzz_util.h"
#include "wavemesh/gltf.h"

namespace gltf = wavemesh::gltf;
using wavemesh_fuzz::finding;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const uint8_t flags = data[0];
  gltf::Asset asset;
  if (!gltf::parseAsset(data + 1, size - 1, "/nonexistent/wavemesh-fuzz", &asset).ok()) return 0;
  gltf::EncodeOptions options;
  options.codec = flags & 1 ? gltf::Codec::kDraco : gltf::Codec::kWavemesh;
  options.fallback = (flags & 2) != 0;
  options.position_bits = 8 + (flags >> 2) % 17;
  if (!gltf::encodeAsset(&asset, options).ok()) return 0;
  std::vector<uint8_t> glb;
  const gltf::Status written = gltf::serializeGlb(asset, &glb);
  if (!written.ok()) return 0;  // e.g. a buffer after the first without a usable URI
  gltf::Asset again;
  const gltf::Status reread = gltf::parseAsset(glb.data(), glb.size(), "/nonexistent/wavemesh-fuzz", &again);
  if (!reread.ok() && asset.buffers.size() <= 1) finding("the encoder's output does not read back: " + reread.error.text());
  if (!reread.ok()) return 0;
  const gltf::Status decoded = gltf::decodeAsset(&again);
  if (!decoded.ok()) finding("the encoder's output does not decode: " + decoded.error.text());
  return 0;
}

// wavemesh::StreamDecoder fed in pieces: the first byte gives how many cuts (0..15), the next
// two bytes per cut where (as a fraction of the stream); the rest is the stream. Every call
// must return a Status; the mesh available after each piece must be consistent; once the
// decoder is complete, its mesh must be the one wavemesh::decode gives for the whole stream.
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_util.h"
#include "lossless_check.h"
#include "wavemesh/wavemesh.h"

using wavemesh_fuzz::Bytes;
using wavemesh_fuzz::finding;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Bytes in(data, size);
  const int cutCount = in.u8() % 16;
  std::vector<uint16_t> fractions;
  for (int i = 0; i < cutCount; ++i) fractions.push_back(in.u16());
  const uint8_t* stream = in.rest();
  const size_t length = in.left();
  std::vector<size_t> cuts = {0, length};
  for (uint16_t f : fractions) cuts.push_back(static_cast<size_t>(static_cast<uint64_t>(f) * length / 65535));
  std::sort(cuts.begin(), cuts.end());

  wavemesh::StreamDecoder decoder;
  int decodedBefore = 0;
  bool failed = false;
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    const wavemesh::Status s = decoder.feed(stream + cuts[i], cuts[i + 1] - cuts[i]);
    if (!s.ok()) {
      failed = true;
      break;
    }
    if (decoder.levelsDecoded() < decodedBefore) finding("levelsDecoded went down");
    decodedBefore = decoder.levelsDecoded();
    if (decoder.levelsDecoded() > 0) {
      wavemesh::DecodedMesh mesh;
      const wavemesh::Status m = decoder.currentMesh(&mesh);
      if (!m.ok()) finding("currentMesh failed after a level was decoded: " + m.message);
      const std::string problem = wavemesh_test::structuralProblem(mesh);
      if (!problem.empty()) finding("StreamDecoder gave an inconsistent mesh: " + problem);
    }
  }
  if (!failed && decoder.complete()) {
    wavemesh::DecodedMesh incremental, whole;
    if (!decoder.currentMesh(&incremental).ok()) finding("complete decoder without a mesh");
    const wavemesh::Status s = wavemesh::decode(stream, length, &whole);
    if (s.ok() && whole.level == whole.level_count - 1) {
      const std::string diff = wavemesh_test::identicalMismatch(incremental, whole);
      if (!diff.empty()) finding("StreamDecoder and decode disagree: " + diff);
    }
  }
  return 0;
}

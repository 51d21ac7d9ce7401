// wavemesh::StreamDecoder fed in pieces: the first byte gives how many cuts (bits 0-3,
// 0..15) and whether the stream's CRC-32C checks are kept as they are (bit 4 set) or
// rewritten to match the bytes first (clear, the seeds; fuzz_util.h), the next two bytes per
// cut where (as a fraction of the stream); the rest is the stream. Every call must return a
// Status; the mesh available after each piece must be consistent (attributes included) and
// begin with the vertices of the one before; once the decoder is complete, its mesh must be
// the one wavemesh::decode gives for the whole stream.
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
  const uint8_t first = in.u8();
  const int cutCount = first % 16;
  const bool keepChecks = first & 16;
  std::vector<uint16_t> fractions;
  for (int i = 0; i < cutCount; ++i) fractions.push_back(in.u16());
  std::vector<uint8_t> bytes(in.rest(), in.rest() + in.left());
  if (!keepChecks) wavemesh_fuzz::repairChecks(&bytes);
  const uint8_t* stream = bytes.data();
  const size_t length = bytes.size();
  std::vector<size_t> cuts = {0, length};
  for (uint16_t f : fractions) cuts.push_back(static_cast<size_t>(static_cast<uint64_t>(f) * length / 65535));
  std::sort(cuts.begin(), cuts.end());

  wavemesh::StreamDecoder decoder;
  int decodedBefore = 0;
  bool failed = false;
  wavemesh::DecodedMesh previous;
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    const wavemesh::Status s = decoder.feed(stream + cuts[i], cuts[i + 1] - cuts[i]);
    if (!s.ok()) {
      failed = true;
      if (decoder.feed(stream, 0).code != s.code) finding("an error did not latch");
      break;
    }
    if (decoder.levelsDecoded() < decodedBefore) finding("levelsDecoded went down");
    if (decoder.levelCount() > 0 && decoder.levelsDecoded() > decoder.levelCount())
      finding("more levels decoded than the stream has");
    if (decoder.levelsDecoded() > decodedBefore) {
      wavemesh::DecodedMesh mesh;
      const wavemesh::Status m = decoder.currentMesh(&mesh);
      if (!m.ok()) finding("currentMesh failed after a level was decoded: " + m.message);
      std::string problem = wavemesh_test::structuralProblem(mesh);
      if (problem.empty()) problem = wavemesh_fuzz::attributeProblem(mesh);
      if (!problem.empty()) finding("StreamDecoder gave an inconsistent mesh: " + problem);
      if (mesh.level != decoder.levelsDecoded() - 1) finding("currentMesh is not the last level decoded");
      if (decodedBefore > 0) {
        problem = wavemesh_fuzz::prefixProblem(previous, mesh);
        if (!problem.empty()) finding("StreamDecoder: " + problem);
      }
      previous = std::move(mesh);
    }
    decodedBefore = decoder.levelsDecoded();
  }
  if (!failed && decoder.complete()) {
    wavemesh::DecodedMesh incremental, whole;
    if (!decoder.currentMesh(&incremental).ok()) finding("complete decoder without a mesh");
    const wavemesh::Status s = wavemesh::decode(stream, length, &whole);
    if (!s.ok() && s.code != wavemesh::StatusCode::kTrailingBytes)
      finding("StreamDecoder completed the stream but decode failed: " + s.message);
    if (s.ok() && whole.level == whole.level_count - 1) {
      const std::string diff = wavemesh_test::identicalMismatch(incremental, whole);
      if (!diff.empty()) finding("StreamDecoder and decode disagree: " + diff);
    }
  }
  return 0;
}

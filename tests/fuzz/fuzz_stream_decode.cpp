// The stream decoder through the public API only: wavemesh::readInfo and wavemesh::decode
// on arbitrary bytes, at the full level and at a level the first byte picks. Whatever they
// return must be consistent: every index below the vertex count, three coordinates per
// vertex, the level within the level count, every attribute well formed and sized to the
// level's vertices, readInfo agreeing with what decodes, and the coarse level's vertices
// the first vertices of the full mesh.
//
// First byte: bits 0-2 the level (value - 1; -1: full), bit 3 set: the stream's CRC-32C
// checks are kept as they are; clear (the seeds): they are rewritten to match the bytes
// first (fuzz_util.h), so that mutations reach the decoding behind them.
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_util.h"
#include "lossless_check.h"
#include "wavemesh/wavemesh.h"

using wavemesh_fuzz::finding;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const int level = static_cast<int>(data[0] % 8) - 1;  // -1: full
  const bool keepChecks = data[0] & 8;
  std::vector<uint8_t> bytes(data + 1, data + size);
  if (!keepChecks) wavemesh_fuzz::repairChecks(&bytes);
  const uint8_t* stream = bytes.data();
  const size_t length = bytes.size();
  wavemesh::StreamInfo info;
  const wavemesh::Status infoStatus = wavemesh::readInfo(stream, length, &info);
  wavemesh::DecodedMesh full;
  const wavemesh::Status fullStatus = wavemesh::decode(stream, length, &full);
  if (fullStatus.ok()) {
    std::string problem = wavemesh_test::structuralProblem(full);
    if (problem.empty()) problem = wavemesh_fuzz::attributeProblem(full);
    if (!problem.empty()) finding("decode (full) gave an inconsistent mesh: " + problem);
    if (!infoStatus.ok()) finding("decode succeeded but readInfo failed: " + infoStatus.message);
    // A stream truncated inside a level decodes to its last complete level.
    if (full.level == full.level_count - 1) {
      if (full.mesh.vertexCount() != info.vertices || full.mesh.triangleCount() != info.triangles)
        finding("decode (full) and readInfo disagree on the counts");
      if (info.levels.size() != static_cast<size_t>(full.level_count)) finding("readInfo lists another number of levels");
    } else if (info.levels.size() <= static_cast<size_t>(full.level) ||
               info.levels[full.level].vertices != full.mesh.vertexCount()) {
      finding("decode (full) of a truncated stream and readInfo disagree on its last complete level");
    }
    if (info.attributes.size() != full.mesh.attributes.size()) finding("readInfo lists other attributes");
  }
  wavemesh::DecodedMesh partial;
  if (wavemesh::decode(stream, length, &partial, level).ok()) {
    std::string problem = wavemesh_test::structuralProblem(partial);
    if (problem.empty()) problem = wavemesh_fuzz::attributeProblem(partial);
    if (!problem.empty()) finding("decode (level " + std::to_string(level) + ") gave an inconsistent mesh: " + problem);
    if (infoStatus.ok() && partial.level < static_cast<int>(info.levels.size()) &&
        partial.mesh.vertexCount() != info.levels[partial.level].vertices)
      finding("decode (level " + std::to_string(partial.level) + ") and readInfo disagree on its vertices");
    if (fullStatus.ok()) {
      problem = wavemesh_fuzz::prefixProblem(partial, full);
      if (!problem.empty()) finding(problem);
    }
  }
  return 0;
}

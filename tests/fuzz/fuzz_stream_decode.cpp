// The stream decoder through the public API only: wavemesh::readInfo and wavemesh::decode
// on arbitrary bytes, at the full level and at a level the first byte picks. Whatever they
// return must be consistent: every index below the vertex count, three coordinates per
// vertex, the level within the level count, and readInfo agreeing with what decodes.
#include <cstdint>
#include <string>

#include "fuzz_util.h"
#include "lossless_check.h"
#include "wavemesh/wavemesh.h"

using wavemesh_fuzz::finding;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const int level = static_cast<int>(data[0] % 8) - 1;  // -1: full
  data += 1;
  size -= 1;
  wavemesh::StreamInfo info;
  const wavemesh::Status infoStatus = wavemesh::readInfo(data, size, &info);
  wavemesh::DecodedMesh full;
  const wavemesh::Status fullStatus = wavemesh::decode(data, size, &full);
  if (fullStatus.ok()) {
    const std::string problem = wavemesh_test::structuralProblem(full);
    if (!problem.empty()) finding("decode (full) gave an inconsistent mesh: " + problem);
    if (!infoStatus.ok()) finding("decode succeeded but readInfo failed: " + infoStatus.message);
  }
  wavemesh::DecodedMesh partial;
  if (wavemesh::decode(data, size, &partial, level).ok()) {
    const std::string problem = wavemesh_test::structuralProblem(partial);
    if (!problem.empty()) finding("decode (level " + std::to_string(level) + ") gave an inconsistent mesh: " + problem);
  }
  return 0;
}

// The bench's own lossless check of a decoded Wavemesh stream. It does not rely on the
// codec's bookkeeping: the input is quantized here on Draco's grid (origin at the
// bounding-box minimum, one scale for all axes from the largest extent), and the decoded
// triangles, as grid positions, must be the input's as a multiset, each up to rotation with
// its orientation kept. So a codec bug in quantization, ordering or orientation shows up here.
#pragma once

#include <string>

#include "input_mesh.h"
#include "wavemesh/wavemesh.h"

namespace wmbench {

// Whether `decoded` holds the input's triangles on the `bits`-bit grid and as many vertices
// as the input references. `why` receives the first difference found.
bool checkLossless(const CompactMesh& input, int bits, const wavemesh::DecodedMesh& decoded,
                   std::string* why);

}  // namespace wmbench

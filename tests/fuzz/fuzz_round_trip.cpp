// Lossless round trip of any small triangle list with up to three vertex attributes: the
// fuzzer's bytes become a mesh (degenerate, duplicate and non-manifold triangles included),
// which is encoded (welded or not) and decoded; the full decode must be the lossless
// reproduction of the input: every input triangle, as the grid positions of its corners and
// each corner's attribute values quantized as spec/bitstream.md 8.1 (and the reference
// encoder's rule in its note) says, exact ones bit for bit, occurs as often among the
// decoded triangles (matched through positions and triangles, not through the codec's
// numbering); without welding also tests/support/lossless_check.h's check. Every coarser
// level must be consistent, its attributes sized to its vertices, and its vertices the
// first vertices of the full mesh.
//
// Bytes: [bits-8 (mod 17)] [flags] [vertex count - 1] then per vertex 3 x int16 (flags bit 0
// clear: coordinate = value / 16) or 3 x float32 bit patterns (bit 0 set; non-finite ones
// become 0), then per attribute (flags bits 3-4: 0 to 3 of them) [kind] [param] and its
// values, vertex by vertex (see readAttribute), then 3 bytes per triangle (indices mod the
// vertex count), at most 300.
// Flags: bit 1 effort 1 (else 0), bit 2 midpoint prediction, bit 5 weld, bit 6 the float
// values of the quantized attributes as raw bit patterns (non-finite ones included: encode
// may refuse them), bit 7 every attribute with id 7 (two or more: encode must refuse).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "fuzz_util.h"
#include "lossless_check.h"
#include "wavemesh/wavemesh.h"

using wavemesh::AttributeQuantization;
using wavemesh::VertexAttribute;
using wavemesh_fuzz::Bytes;
using wavemesh_fuzz::finding;
using wavemesh_fuzz::floatAt;

namespace {

void putFloat(std::vector<uint8_t>* out, float x) {
  uint8_t b[4];
  std::memcpy(b, &x, 4);
  out->insert(out->end(), b, b + 4);
}
float bitsToFloat(uint32_t u) {
  float x;
  std::memcpy(&x, &u, 4);
  return x;
}

// One attribute from [kind] [param] and its values (n components per vertex):
//   kind % 9 = 0..5: kExact float32 (u32 bit patterns), uint8, uint16, int8, int16, uint32
//                    (little-endian values), n = 1 + param % 4, normalized = param bit 7,
//                    bits = param (ignored by the codec: the stream says 0);
//   6: kGrid float32, n = 1 + param % 4, bits = 1 + (param / 4) % 24, values int16 / 64;
//   7: kOctahedral, n = 3 + param % 2, bits = 2 + (param / 2) % 15, values 3 x int8 (the
//      vector normalized in float; (0, 0, 0) stays) and for n = 4 a byte whose bit 0 gives
//      w = -1 (set) or +1;
//   8: kWeights, n = 2 + param % 3, bits = 2 + (param / 4) % 15, values uint8 / 255 (any
//      sum, 0 included).
// With `raw`, the float values of kinds 6 to 8 are u32 bit patterns instead.
VertexAttribute readAttribute(Bytes* in, size_t vertices, uint32_t id, bool raw) {
  const uint8_t kind = in->u8() % 9, param = in->u8();
  VertexAttribute a;
  a.id = id;
  if (kind <= 5) {
    static const uint16_t types[6] = {wavemesh::kFloat32, wavemesh::kUint8, wavemesh::kUint16,
                                      wavemesh::kInt8,    wavemesh::kInt16, wavemesh::kUint32};
    a.component_type = types[kind];
    a.components = static_cast<uint8_t>(1 + param % 4);
    a.normalized = param & 0x80;
    a.quantization = AttributeQuantization::kExact;
    a.bits = param;
    const size_t bytes = vertices * a.components * a.componentSize();
    for (size_t i = 0; i < bytes; ++i) a.data.push_back(in->u8());
    return a;
  }
  a.component_type = wavemesh::kFloat32;
  auto value = [&](float cooked) { putFloat(&a.data, raw ? bitsToFloat(in->u32()) : cooked); };
  if (kind == 6) {
    a.components = static_cast<uint8_t>(1 + param % 4);
    a.quantization = AttributeQuantization::kGrid;
    a.bits = static_cast<uint8_t>(1 + (param / 4) % 24);
    for (size_t i = 0; i < vertices * a.components; ++i)
      value(raw ? 0.0f : static_cast<float>(static_cast<int16_t>(in->u16())) / 64.0f);
  } else if (kind == 7) {
    a.components = static_cast<uint8_t>(3 + param % 2);
    a.quantization = AttributeQuantization::kOctahedral;
    a.bits = static_cast<uint8_t>(2 + (param / 2) % 15);
    for (size_t v = 0; v < vertices; ++v) {
      float n[3] = {0, 0, 0};
      if (!raw) {
        for (float& x : n) x = static_cast<float>(static_cast<int8_t>(in->u8()));
        const float len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (len > 0)
          for (float& x : n) x /= len;
      }
      for (float x : n) value(x);
      if (a.components == 4) value(raw ? 0.0f : (in->u8() & 1) ? -1.0f : 1.0f);
    }
  } else {
    a.components = static_cast<uint8_t>(2 + param % 3);
    a.quantization = AttributeQuantization::kWeights;
    a.bits = static_cast<uint8_t>(2 + (param / 4) % 15);
    for (size_t i = 0; i < vertices * a.components; ++i) value(raw ? 0.0f : static_cast<float>(in->u8()) / 255.0f);
  }
  return a;
}

// spec/bitstream.md 8.6 Octahedral (the encoder's quantization of normals, 8.1's note), in
// double precision.
void octahedral(double x, double y, double z, int bits, int64_t* u, int64_t* v) {
  const double l = std::fabs(x) + std::fabs(y) + std::fabs(z);
  if (!(l > 0) || !std::isfinite(l)) {
    x = 0, y = 0, z = 1;
  } else {
    x = x / l, y = y / l, z = z / l;
  }
  if (z < 0) {
    const double fx = (1 - std::fabs(y)) * (x < 0 ? -1.0 : 1.0);
    const double fy = (1 - std::fabs(x)) * (y < 0 ? -1.0 : 1.0);
    x = fx, y = fy;
  }
  const double maxq = std::ldexp(1.0, bits) - 1;
  *u = static_cast<int64_t>(std::min(std::max(std::floor((x * 0.5 + 0.5) * maxq + 0.5), 0.0), maxq));
  *v = static_cast<int64_t>(std::min(std::max(std::floor((y * 0.5 + 0.5) * maxq + 0.5), 0.0), maxq));
}

// spec/bitstream.md 8.1 OctDecode, binary32, one rounded operation per statement.
void octDecode(int64_t u, int64_t v, int bits, float out[3]) {
  const float m = static_cast<float>((int64_t{1} << bits) - 1);
  float x = static_cast<float>(u) / m;
  x = x * 2.0f;
  x = x - 1.0f;
  float y = static_cast<float>(v) / m;
  y = y * 2.0f;
  y = y - 1.0f;
  float z = 1.0f - std::fabs(x);
  z = z - std::fabs(y);
  if (z < 0.0f) {
    float x1 = 1.0f - std::fabs(y);
    x1 = x1 * (x < 0.0f ? -1.0f : 1.0f);
    float y1 = 1.0f - std::fabs(x);
    y1 = y1 * (y < 0.0f ? -1.0f : 1.0f);
    x = x1, y = y1;
  }
  float xx = x * x, yy = y * y, zz = z * z;
  float s = xx + yy;
  s = s + zz;
  const float len = std::sqrt(s);
  out[0] = x / len, out[1] = y / len, out[2] = z / len;
}

// What the decoder must give for every vertex of attribute `a` (8.1): bytes per vertex.
// `gridVariant` picks one of the two readings of the grid rule's "(x - origin) * maxq / e":
// 0 multiplies first, 1 divides maxq by e first.
std::vector<std::string> expectedValues(const VertexAttribute& a, const std::vector<uint8_t>& used, int gridVariant) {
  const size_t n = used.size(), size = a.componentSize() * a.components;
  std::vector<std::string> out(n);
  if (a.quantization == AttributeQuantization::kExact) {
    for (size_t v = 0; v < n; ++v) out[v].assign(reinterpret_cast<const char*>(a.data.data() + v * size), size);
    return out;
  }
  const int64_t maxq = (int64_t{1} << a.bits) - 1;
  std::vector<uint8_t> bytes;
  if (a.quantization == AttributeQuantization::kGrid) {
    double lo[4] = {0, 0, 0, 0}, hi[4] = {0, 0, 0, 0};
    bool any = false;
    for (size_t v = 0; v < n; ++v) {
      if (!used[v]) continue;
      for (int c = 0; c < a.components; ++c) {
        const double x = floatAt(a.data, v * a.components + c);
        lo[c] = any ? std::min(lo[c], x) : x;
        hi[c] = any ? std::max(hi[c], x) : x;
      }
      any = true;
    }
    double e = 0;
    for (int c = 0; c < a.components; ++c) e = std::max(e, hi[c] - lo[c]);
    const float step = static_cast<float>(e > 0 ? e / static_cast<double>(maxq) : 0.0);
    for (size_t v = 0; v < n; ++v) {
      bytes.clear();
      for (int c = 0; c < a.components; ++c) {
        const double x = floatAt(a.data, v * a.components + c);
        double q = 0;
        if (e > 0) {
          q = gridVariant == 0 ? std::floor((x - lo[c]) * static_cast<double>(maxq) / e + 0.5)
                               : std::floor((x - lo[c]) * (static_cast<double>(maxq) / e) + 0.5);
          q = std::min(std::max(q, 0.0), static_cast<double>(maxq));
        }
        const float product = static_cast<float>(q) * step;
        putFloat(&bytes, static_cast<float>(lo[c]) + product);
      }
      out[v].assign(bytes.begin(), bytes.end());
    }
    return out;
  }
  for (size_t v = 0; v < n; ++v) {
    bytes.clear();
    if (a.quantization == AttributeQuantization::kOctahedral) {
      int64_t u, w;
      octahedral(floatAt(a.data, v * a.components), floatAt(a.data, v * a.components + 1),
                 floatAt(a.data, v * a.components + 2), a.bits, &u, &w);
      float unit[3];
      octDecode(u, w, a.bits, unit);
      for (float x : unit) putFloat(&bytes, x);
      if (a.components == 4) putFloat(&bytes, floatAt(a.data, v * 4 + 3) < 0 ? -1.0f : 1.0f);
    } else {  // kWeights: negatives to 0, normalized, floor steps, then largest remainders
      double w[4] = {0, 0, 0, 0}, sum = 0;
      for (int c = 0; c < a.components; ++c) {
        w[c] = std::max(0.0, static_cast<double>(floatAt(a.data, v * a.components + c)));
        sum += w[c];
      }
      int64_t steps[4] = {0, 0, 0, 0}, total = 0;
      if (!(sum > 0)) {
        steps[0] = maxq;
      } else {
        for (int c = 0; c < a.components; ++c) total += steps[c] = static_cast<int64_t>(std::floor(w[c] / sum * maxq));
        for (; total < maxq; ++total) {
          int best = 0;
          for (int c = 1; c < a.components; ++c)
            if (w[c] / sum * maxq - steps[c] > w[best] / sum * maxq - steps[best]) best = c;
          ++steps[best];
        }
      }
      int64_t rest = maxq;
      for (int c = 0; c + 1 < a.components; ++c) rest -= steps[c];
      steps[a.components - 1] = rest;
      for (int c = 0; c < a.components; ++c) putFloat(&bytes, static_cast<float>(steps[c]) / static_cast<float>(maxq));
    }
    out[v].assign(bytes.begin(), bytes.end());
  }
  return out;
}

using Triangle = std::tuple<std::string, std::string, std::string>;

// The triangles of `indices`, each corner as `key(vertex)`, rotated so that the smallest
// rotation comes first, sorted.
template <typename Key>
std::vector<Triangle> keyedTriangles(const std::vector<uint32_t>& indices, Key key) {
  std::vector<Triangle> out;
  for (size_t f = 0; f + 2 < indices.size(); f += 3) {
    const std::string c[3] = {key(indices[f]), key(indices[f + 1]), key(indices[f + 2])};
    Triangle best;
    for (int r = 0; r < 3; ++r) {
      Triangle t(c[r], c[(r + 1) % 3], c[(r + 2) % 3]);
      if (r == 0 || t < best) best = t;
    }
    out.push_back(std::move(best));
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Empty when the decoded full mesh holds the input's triangles with their corners' grid
// positions and expected attribute values; `distinct` receives the number of distinct
// (position, values) pairs among the used input vertices.
std::string cornerMismatch(const wavemesh::Mesh& mesh, const wavemesh::DecodedMesh& decoded, int bits, int gridVariant,
                           size_t* distinct) {
  std::vector<uint8_t> used(mesh.vertexCount(), 0);
  for (uint32_t v : mesh.indices) used[v] = 1;
  const std::vector<uint32_t> q = wavemesh_test::quantizePositions(mesh, wavemesh_test::dracoGrid(mesh, bits));
  std::vector<std::vector<std::string>> expected;
  for (const VertexAttribute& a : mesh.attributes) expected.push_back(expectedValues(a, used, gridVariant));
  auto inputKey = [&](uint32_t v) {
    std::string s(reinterpret_cast<const char*>(&q[3 * size_t{v}]), 12);
    for (const auto& e : expected) s += e[v];
    return s;
  };
  auto decodedKey = [&](uint32_t v) {
    std::string s(reinterpret_cast<const char*>(&decoded.grid_positions[3 * size_t{v}]), 12);
    for (const VertexAttribute& a : decoded.mesh.attributes) {
      const size_t size = a.componentSize() * a.components;
      s.append(reinterpret_cast<const char*>(a.data.data() + v * size), size);
    }
    return s;
  };
  std::set<std::string> keys;
  for (size_t v = 0; v < mesh.vertexCount(); ++v)
    if (used[v]) keys.insert(inputKey(static_cast<uint32_t>(v)));
  *distinct = keys.size();
  const std::vector<Triangle> a = keyedTriangles(mesh.indices, inputKey);
  const std::vector<Triangle> b = keyedTriangles(decoded.mesh.indices, decodedKey);
  if (a.size() != b.size()) return std::to_string(a.size()) + " input triangles, " + std::to_string(b.size()) + " decoded";
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i] != b[i])
      return "the triangles differ (position and attribute values of their corners), from the " + std::to_string(i) +
             "th in sorted order";
  return "";
}

// Whether a used vertex has a non-finite value in a quantized attribute, and whether a kGrid
// attribute's grid reaches beyond float range (origin + (2^bits - 1) * step not finite, the
// step being the float of the largest extent / (2^bits - 1)): what encode refuses.
void refusals(const wavemesh::Mesh& mesh, bool* nonFinite, bool* gridOverflow) {
  std::vector<uint8_t> used(mesh.vertexCount(), 0);
  for (uint32_t v : mesh.indices) used[v] = 1;
  for (const VertexAttribute& a : mesh.attributes) {
    if (a.quantization == AttributeQuantization::kExact) continue;
    double lo[4] = {INFINITY, INFINITY, INFINITY, INFINITY}, hi[4] = {-INFINITY, -INFINITY, -INFINITY, -INFINITY};
    bool finite = true;
    for (size_t v = 0; v < used.size(); ++v)
      for (int c = 0; c < a.components && used[v]; ++c) {
        const double x = floatAt(a.data, v * a.components + c);
        finite &= std::isfinite(x);
        lo[c] = std::min(lo[c], x), hi[c] = std::max(hi[c], x);
      }
    *nonFinite |= !finite;
    if (a.quantization != AttributeQuantization::kGrid || !finite) continue;
    double e = 0;
    for (int c = 0; c < a.components; ++c) e = std::max(e, hi[c] - lo[c]);
    const double maxq = std::ldexp(1.0, a.bits) - 1;
    const float step = static_cast<float>(e / maxq);
    for (int c = 0; c < a.components; ++c) {
      const float product = static_cast<float>(maxq) * step;
      *gridOverflow |= !std::isfinite(static_cast<float>(lo[c]) + product);
    }
  }
}

std::string levelProblem(const wavemesh::DecodedMesh& m, int bits) {
  std::string problem = wavemesh_test::structuralProblem(m, bits);
  if (problem.empty()) problem = wavemesh_fuzz::attributeProblem(m);
  return problem;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Bytes in(data, size);
  const int bits = 8 + in.u8() % 17;
  const uint8_t flags = in.u8();
  const bool rawFloats = flags & 1;
  const int attributeCount = (flags >> 3) & 3;
  const bool weld = flags & 32, rawAttributes = flags & 64, sameIds = flags & 128;
  const size_t vertices = size_t{in.u8()} + 1;
  wavemesh::Mesh mesh;
  for (size_t v = 0; v < 3 * vertices; ++v) {
    float x;
    if (rawFloats) {
      x = bitsToFloat(in.u32());
      if (!std::isfinite(x)) x = 0;
    } else {
      x = static_cast<float>(static_cast<int16_t>(in.u16())) / 16.0f;
    }
    mesh.positions.push_back(x);
  }
  for (int k = 0; k < attributeCount; ++k)
    mesh.attributes.push_back(readAttribute(&in, vertices, sameIds ? 7 : 100 + k, rawAttributes));
  while (in.left() >= 3 && mesh.triangleCount() < 300)
    for (int c = 0; c < 3; ++c) mesh.indices.push_back(in.u8() % vertices);
  if (mesh.indices.empty()) return 0;

  wavemesh::EncodeOptions options;
  options.position_bits = bits;
  options.effort = (flags >> 1) & 1;
  options.prediction = flags & 4 ? wavemesh::EncodeOptions::Prediction::kMidpointOnly
                                 : wavemesh::EncodeOptions::Prediction::kAdaptive;
  options.weld = weld;
  std::vector<uint8_t> stream;
  wavemesh::StreamInfo info;
  const wavemesh::Status encoded = wavemesh::encode(mesh, options, &stream, &info);
  const bool duplicateIds = sameIds && attributeCount >= 2;
  bool nonFinite = false, gridOverflow = false;
  if (rawAttributes) refusals(mesh, &nonFinite, &gridOverflow);
  if (encoded.ok() && duplicateIds) finding("encode accepted two attributes with one id");
  if (encoded.ok() && nonFinite) finding("encode accepted a non-finite value of a quantized attribute");
  if (!encoded.ok()) {
    if (encoded.code != wavemesh::StatusCode::kInvalidArgument || encoded.message.empty())
      finding("encode failed without kInvalidArgument and a message: " + encoded.message);
    // Small finite coordinates and values are always encodable; huge coordinates may
    // overflow the grid's range, and so may huge values of a kGrid attribute; non-finite
    // quantized values are refused.
    if (!rawFloats && !duplicateIds && !nonFinite && !gridOverflow) finding("encode failed: " + encoded.message);
    return 0;
  }
  wavemesh::DecodedMesh decoded;
  const wavemesh::Status s = wavemesh::decode(stream.data(), stream.size(), &decoded);
  if (!s.ok()) finding("decode of the encoder's stream failed: " + s.message);
  std::string problem = levelProblem(decoded, bits);
  if (!problem.empty()) finding("the full mesh is inconsistent: " + problem);
  if (decoded.mesh.vertexCount() != info.vertices || decoded.mesh.triangleCount() != info.triangles)
    finding("the full mesh does not have the counts encode reported");
  if (decoded.mesh.attributes.size() != mesh.attributes.size()) finding("attributes lost");
  for (size_t k = 0; k < mesh.attributes.size(); ++k) {
    const VertexAttribute &x = mesh.attributes[k], &y = decoded.mesh.attributes[k];
    const int bitsOut = x.quantization == AttributeQuantization::kExact ? 0 : x.bits;
    if (x.id != y.id || x.component_type != y.component_type || x.components != y.components ||
        x.normalized != y.normalized || x.quantization != y.quantization || y.bits != bitsOut)
      finding("attribute " + std::to_string(k) + " comes back with another description");
  }
  if (!weld) {
    const std::string mismatch = wavemesh_test::losslessMismatch(mesh, decoded, bits);
    if (!mismatch.empty()) finding("not lossless: " + mismatch);
  }
  size_t distinct = 0;
  std::string mismatch = cornerMismatch(mesh, decoded, bits, 0, &distinct);
  if (!mismatch.empty()) mismatch = cornerMismatch(mesh, decoded, bits, 1, &distinct);
  if (!mismatch.empty()) finding("not lossless (attributes): " + mismatch);
  if (weld) {
    // One vertex per distinct (position, attribute values); values that dequantize alike
    // from distinct grid points may stay apart.
    bool allExact = true;
    for (const VertexAttribute& a : mesh.attributes) allExact &= a.quantization == AttributeQuantization::kExact;
    const size_t n = decoded.mesh.vertexCount();
    if (allExact ? n != distinct : n < distinct || n > wavemesh_test::referencedVertexCount(mesh))
      finding("welded: " + std::to_string(n) + " vertices for " + std::to_string(distinct) +
              " distinct positions and values");
  }
  for (int level = 0; level + 1 < decoded.level_count; ++level) {
    wavemesh::DecodedMesh coarse;
    const wavemesh::Status c = wavemesh::decode(stream.data(), stream.size(), &coarse, level);
    if (!c.ok()) finding("decode at level " + std::to_string(level) + " failed: " + c.message);
    if (coarse.level != level) finding("decode at level " + std::to_string(level) + " gave another level");
    problem = levelProblem(coarse, bits);
    if (problem.empty()) problem = wavemesh_fuzz::prefixProblem(coarse, decoded);
    if (!problem.empty()) finding("level " + std::to_string(level) + " inconsistent: " + problem);
    if (coarse.mesh.vertexCount() != info.levels[level].vertices) finding("level " + std::to_string(level) + " vertex count");
  }
  return 0;
}

#include "attribute_values.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

namespace wavemesh {
namespace {

using Q = AttributeQuantization;

bool knownType(uint16_t t) {
  return t == kInt8 || t == kUint8 || t == kInt16 || t == kUint16 || t == kUint32 || t == kFloat32;
}

int channelCount(const VertexAttribute& a) {
  switch (a.quantization) {
    case Q::kOctahedral: return a.components == 4 ? 3 : 2;
    case Q::kWeights: return a.components - 1;
    default: return a.components;
  }
}

// Reads component c of vertex v as the type's value (floats as floats, integers as int64).
double readFloat(const VertexAttribute& a, size_t v, int c) {
  float x;
  std::memcpy(&x, &a.data[(v * a.components + c) * 4], 4);
  return x;
}
int64_t readInt(const VertexAttribute& a, size_t v, int c) {
  const uint8_t* p = &a.data[(v * a.components + c) * a.componentSize()];
  switch (a.component_type) {
    case kInt8: return static_cast<int8_t>(p[0]);
    case kUint8: return p[0];
    case kInt16: return static_cast<int16_t>(p[0] | p[1] << 8);
    case kUint16: return static_cast<uint16_t>(p[0] | p[1] << 8);
    default: return static_cast<int64_t>(uint32_t{p[0]} | uint32_t{p[1]} << 8 | uint32_t{p[2]} << 16 | uint32_t{p[3]} << 24);
  }
}

// Order-keeping integer of a float's bits, and back.
int32_t orderedBits(uint32_t u) { return (u & 0x80000000u) ? static_cast<int32_t>(~(u & 0x7FFFFFFFu)) : static_cast<int32_t>(u); }
uint32_t floatBits(int32_t i) { return i < 0 ? (~static_cast<uint32_t>(i) & 0x7FFFFFFFu) | 0x80000000u : static_cast<uint32_t>(i); }

// Little-endian writes at a cursor into room made beforehand (one resize per attribute, not
// a push_back per byte: that was a twentieth of a textured asset's decoding).
void putValue(uint16_t type, int64_t v, uint8_t** at) {
  const size_t size = type == kUint32 || type == kFloat32 ? 4 : type >= kInt16 ? 2 : 1;
  for (size_t i = 0; i < size; ++i) (*at)[i] = static_cast<uint8_t>(static_cast<uint64_t>(v) >> (8 * i));
  *at += size;
}
void putFloat(float x, uint8_t** at) {
  uint32_t u;
  std::memcpy(&u, &x, 4);
  putValue(kUint32, u, at);
}

}  // namespace

void octahedralCoordinates(double x, double y, double z, int bits, int32_t* u, int32_t* v) {
  const double n = std::fabs(x) + std::fabs(y) + std::fabs(z);
  if (!(n > 0) || !std::isfinite(n)) {
    x = 0, y = 0, z = 1;
  } else {
    x /= n, y /= n, z /= n;
  }
  if (z < 0) {
    const double fx = (1 - std::fabs(y)) * (x < 0 ? -1 : 1);
    const double fy = (1 - std::fabs(x)) * (y < 0 ? -1 : 1);
    x = fx, y = fy;
  }
  const double maxq = static_cast<double>((1u << bits) - 1);
  *u = static_cast<int32_t>(std::clamp(std::floor((x * 0.5 + 0.5) * maxq + 0.5), 0.0, maxq));
  *v = static_cast<int32_t>(std::clamp(std::floor((y * 0.5 + 0.5) * maxq + 0.5), 0.0, maxq));
}

namespace {

// The decoder's unit vector of (u, v), in float32 arithmetic as spec 8.1 writes it.
void octDecode(int32_t u, int32_t v, int bits, float out[3]) {
  const float maxq = static_cast<float>((1u << bits) - 1);
  float x = static_cast<float>(u) / maxq * 2.0f - 1.0f;
  float y = static_cast<float>(v) / maxq * 2.0f - 1.0f;
  const float z = 1.0f - std::fabs(x) - std::fabs(y);
  if (z < 0.0f) {
    const float fx = (1.0f - std::fabs(y)) * (x < 0.0f ? -1.0f : 1.0f);
    const float fy = (1.0f - std::fabs(x)) * (y < 0.0f ? -1.0f : 1.0f);
    x = fx, y = fy;
  }
  const float len = std::sqrt(x * x + y * y + z * z);
  out[0] = x / len, out[1] = y / len, out[2] = z / len;
}

}  // namespace

Status checkAttribute(const VertexAttribute& a, size_t vertexCount) {
  auto bad = [&](const std::string& what) {
    return Status::Error(StatusCode::kInvalidArgument, "attribute " + std::to_string(a.id) + ": " + what);
  };
  if (!knownType(a.component_type)) return bad("unknown component type " + std::to_string(a.component_type));
  if (a.components < 1 || a.components > 4) return bad("components must be 1..4");
  if (a.data.size() != vertexCount * a.components * a.componentSize())
    return bad("holds " + std::to_string(a.data.size()) + " bytes, not one value per vertex (" +
               std::to_string(vertexCount) + " vertices)");
  const bool isFloat = a.component_type == kFloat32;
  switch (a.quantization) {
    case Q::kExact: break;  // bits ignored (0 in the stream)
    case Q::kGrid:
      if (!isFloat) return bad("grid quantization needs float components");
      if (a.bits < 1 || a.bits > 24) return bad("grid bits must be 1..24");
      break;
    case Q::kOctahedral:
      if (!isFloat || (a.components != 3 && a.components != 4)) return bad("octahedral quantization needs 3 or 4 floats");
      if (a.bits < 2 || a.bits > 16) return bad("octahedral bits must be 2..16");
      break;
    case Q::kWeights:
      if (!isFloat || a.components < 2) return bad("weight quantization needs 2..4 floats");
      if (a.bits < 2 || a.bits > 16) return bad("weight bits must be 2..16");
      break;
    default: return bad("unknown quantization");
  }
  return Status::Ok();
}

Status quantizeAttribute(const VertexAttribute& a, const std::vector<uint8_t>& used, AttributeLayout* layout,
                         std::vector<int32_t>* out) {
  const size_t n = used.size();
  Status s = checkAttribute(a, n);
  if (!s.ok()) return s;
  layout->desc = a;
  layout->desc.data.clear();
  if (a.quantization == Q::kExact) layout->desc.bits = 0;
  layout->channels = channelCount(a);
  const int k = layout->channels;
  const size_t base = out->size();
  out->assign(base + n * k, 0);
  int32_t* q = out->data() + base;
  if (a.quantization == Q::kExact) {
    for (size_t v = 0; v < n; ++v) {
      if (!used[v]) continue;
      for (int c = 0; c < a.components; ++c) {
        if (a.component_type == kFloat32) {
          uint32_t u;
          std::memcpy(&u, &a.data[(v * a.components + c) * 4], 4);
          q[v * k + c] = orderedBits(u);
        } else {
          q[v * k + c] = static_cast<int32_t>(static_cast<uint32_t>(readInt(a, v, c)));
        }
      }
    }
    return Status::Ok();
  }
  for (size_t v = 0; v < n; ++v) {
    if (!used[v]) continue;
    for (int c = 0; c < a.components; ++c)
      if (!std::isfinite(readFloat(a, v, c)))
        return Status::Error(StatusCode::kInvalidArgument, "attribute " + std::to_string(a.id) + ", vertex " +
                                                               std::to_string(v) + ": a value that is not finite");
  }
  const int64_t maxq = (int64_t{1} << a.bits) - 1;
  if (a.quantization == Q::kGrid) {
    double lo[4] = {INFINITY, INFINITY, INFINITY, INFINITY}, hi[4] = {-INFINITY, -INFINITY, -INFINITY, -INFINITY};
    for (size_t v = 0; v < n; ++v)
      if (used[v])
        for (int c = 0; c < a.components; ++c) lo[c] = std::min(lo[c], readFloat(a, v, c)), hi[c] = std::max(hi[c], readFloat(a, v, c));
    double range = 0;
    for (int c = 0; c < a.components; ++c) range = std::isfinite(lo[c]) ? std::max(range, hi[c] - lo[c]) : range;
    const double scale = range > 0 ? maxq / range : 0.0;
    for (int c = 0; c < a.components; ++c) layout->origin[c] = static_cast<float>(std::isfinite(lo[c]) ? lo[c] : 0.0);
    layout->step = static_cast<float>(range > 0 ? range / maxq : 0.0);
    for (int c = 0; c < a.components; ++c)
      if (!std::isfinite(layout->origin[c] + static_cast<float>(maxq) * layout->step))
        return Status::Error(StatusCode::kInvalidArgument, "attribute " + std::to_string(a.id) + ": values too large");
    for (size_t v = 0; v < n; ++v)
      if (used[v])
        for (int c = 0; c < a.components; ++c) {
          const double x = std::floor((readFloat(a, v, c) - lo[c]) * scale + 0.5);
          q[v * k + c] = static_cast<int32_t>(std::clamp(x, 0.0, static_cast<double>(maxq)));
        }
    return Status::Ok();
  }
  if (a.quantization == Q::kOctahedral) {
    for (size_t v = 0; v < n; ++v) {
      if (!used[v]) continue;
      octahedralCoordinates(readFloat(a, v, 0), readFloat(a, v, 1), readFloat(a, v, 2), a.bits, &q[v * k], &q[v * k + 1]);
      if (a.components == 4) q[v * k + 2] = readFloat(a, v, 3) < 0 ? 1 : 0;
    }
    return Status::Ok();
  }
  // kWeights: largest-remainder rounding of the normalised weights to maxq steps.
  for (size_t v = 0; v < n; ++v) {
    if (!used[v]) continue;
    double w[4] = {0, 0, 0, 0}, sum = 0;
    for (int c = 0; c < a.components; ++c) sum += w[c] = std::max(0.0, readFloat(a, v, c));
    int64_t steps[4] = {0, 0, 0, 0}, total = 0;
    if (!(sum > 0)) {
      steps[0] = maxq, total = maxq;
    } else {
      for (int c = 0; c < a.components; ++c) total += steps[c] = static_cast<int64_t>(std::floor(w[c] / sum * maxq));
      while (total < maxq) {  // at most components - 1 rounds: give a step to the largest remainder
        int best = 0;
        double bestRest = -1;
        for (int c = 0; c < a.components; ++c) {
          const double rest = w[c] / sum * maxq - steps[c];
          if (rest > bestRest) best = c, bestRest = rest;
        }
        ++steps[best], ++total;
      }
    }
    for (int c = 0; c + 1 < a.components; ++c) q[v * k + c] = static_cast<int32_t>(steps[c]);
  }
  return Status::Ok();
}

void dequantizeAttribute(const AttributeLayout& layout, const int32_t* channels, size_t count, size_t stride,
                         size_t offset, std::vector<uint8_t>* out) {
  const VertexAttribute& a = layout.desc;
  const size_t before = out->size();
  out->resize(before + count * a.components * a.componentSize());
  uint8_t* at = out->data() + before;
  const float maxq = static_cast<float>((uint32_t{1} << (a.bits & 31)) - 1);  // bits <= 24 (checked)
  for (size_t i = 0; i < count; ++i) {
    const int32_t* q = channels + i * stride + offset;
    switch (a.quantization) {
      case Q::kExact:
        for (int c = 0; c < a.components; ++c)
          putValue(a.component_type, a.component_type == kFloat32 ? floatBits(q[c]) : static_cast<uint32_t>(q[c]), &at);
        break;
      case Q::kGrid:
        for (int c = 0; c < a.components; ++c) putFloat(layout.origin[c] + static_cast<float>(q[c]) * layout.step, &at);
        break;
      case Q::kOctahedral: {
        float n[3];
        octDecode(q[0], q[1], a.bits, n);
        for (float x : n) putFloat(x, &at);
        if (a.components == 4) putFloat(q[2] ? -1.0f : 1.0f, &at);
        break;
      }
      case Q::kWeights: {
        int64_t rest = (int64_t{1} << a.bits) - 1;
        for (int c = 0; c + 1 < a.components; ++c) {
          putFloat(static_cast<float>(q[c]) / maxq, &at);
          rest -= q[c];
        }
        putFloat(static_cast<float>(rest) / maxq, &at);
        break;
      }
    }
  }
}

bool channelInRange(const AttributeLayout& layout, int channel, int32_t value) {
  const VertexAttribute& a = layout.desc;
  switch (a.quantization) {
    case Q::kExact:
      switch (a.component_type) {
        case kInt8: return value >= -128 && value <= 127;
        case kUint8: return value >= 0 && value <= 255;
        case kInt16: return value >= -32768 && value <= 32767;
        case kUint16: return value >= 0 && value <= 65535;
        default: return true;
      }
    case Q::kOctahedral:
      if (channel == 2) return value == 0 || value == 1;
      return value >= 0 && value <= static_cast<int32_t>((1u << a.bits) - 1);
    default: return value >= 0 && value <= static_cast<int32_t>((1u << a.bits) - 1);
  }
}

bool weightsInRange(const AttributeLayout& layout, const int32_t* channels) {
  int64_t sum = 0;
  for (int c = 0; c < layout.channels; ++c) sum += channels[c];
  return sum <= (int64_t{1} << layout.desc.bits) - 1;
}

int channelShift(const AttributeLayout& layout) {
  const VertexAttribute& a = layout.desc;
  if (a.quantization != Q::kExact) return std::max(0, a.bits - 10);
  switch (a.component_type) {
    case kFloat32: return 13;  // 10 bits of mantissa
    case kUint32: return 22;
    case kInt16:
    case kUint16: return 6;
    default: return 0;
  }
}

void writeAttributeLayouts(const std::vector<AttributeLayout>& layouts, ByteWriter* w) {
  w->varint(layouts.size());
  for (const AttributeLayout& l : layouts) {
    const VertexAttribute& a = l.desc;
    w->varint(a.id);
    w->u8(static_cast<uint8_t>(a.component_type - kInt8));
    w->u8(static_cast<uint8_t>(a.components | (a.normalized ? 0x80 : 0)));
    w->u8(static_cast<uint8_t>(a.quantization));
    w->u8(a.bits);
    if (a.quantization == Q::kGrid) {
      for (int c = 0; c < a.components; ++c) w->f32(l.origin[c]);
      w->f32(l.step);
    }
  }
}

bool parseAttributeLayouts(ByteReader* r, std::vector<AttributeLayout>* layouts, std::string* why) {
  constexpr uint64_t kMaxAttributes = 64;
  const uint64_t count = r->varint();
  if (!r->ok()) return false;
  if (count > kMaxAttributes) {
    *why = "more than 64 attributes";
    return false;
  }
  layouts->assign(count, AttributeLayout());
  for (AttributeLayout& l : *layouts) {
    VertexAttribute& a = l.desc;
    const uint64_t id = r->varint();
    a.component_type = static_cast<uint16_t>(kInt8 + r->u8());
    const uint8_t components = r->u8();
    a.components = components & 0x7F;
    a.normalized = (components & 0x80) != 0;
    a.quantization = static_cast<Q>(r->u8());
    a.bits = r->u8();
    if (!r->ok()) return false;
    a.id = static_cast<uint32_t>(std::min<uint64_t>(id, UINT32_MAX));
    if (id > UINT32_MAX) {
      *why = "attribute id beyond 32 bits";
      return false;
    }
    if (a.quantization == Q::kGrid) {
      for (int c = 0; c < std::min<int>(a.components, 4); ++c) l.origin[c] = r->f32();
      l.step = r->f32();
      if (!r->ok()) return false;
    }
    Status s = checkAttribute(a, 0);
    if (!s.ok()) {
      *why = s.message;
      return false;
    }
    if (a.quantization == Q::kExact && a.bits != 0) {
      *why = "an exact attribute with bits";
      return false;
    }
    for (const AttributeLayout* o = layouts->data(); o != &l; ++o)
      if (o->desc.id == a.id) {
        *why = "two attributes with id " + std::to_string(a.id);
        return false;
      }
    if (a.quantization == Q::kGrid) {
      const float far = static_cast<float>((uint32_t{1} << a.bits) - 1);
      for (int c = 0; c < a.components; ++c)
        if (!std::isfinite(l.origin[c]) || !std::isfinite(l.origin[c] + far * l.step)) {
          *why = "attribute grid is not finite";
          return false;
        }
      if (!(l.step >= 0)) {
        *why = "attribute grid step is negative";
        return false;
      }
    }
    l.channels = channelCount(a);
  }
  return true;
}

}  // namespace wavemesh

// EXT_wavemesh_compression round trips (wavemesh_gltf): every glTF asset of the shared
// corpus (../shared/corpus/gltf, or $WAVEMESH_CORPUS/gltf) and the project's samples
// (samples/gltf), encoded with and without fallback, written to disk as .gltf and .glb, read
// back and decoded. decode(encode(x)) must have x's triangles (multisets of
// rotation-canonical triples of corners: the position quantized on the primitive's own
// grid, plus every other attribute and morph target value exactly), positions within half a
// grid step, and the rest of the asset unchanged. x is the input with KHR_draco primitives
// decoded. A missing corpus skips those tests, unless WAVEMESH_REQUIRE_CORPUS=1.
//
// Accessors are read here by code of this file, not by the library's, so that a reader bug
// cannot hide itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "corpus_location.h"
#include "gltf_test_util.h"
#include "wavemesh/gltf.h"
#include "wavemesh/wavemesh.h"

#ifndef WAVEMESH_SAMPLES_DIR
#define WAVEMESH_SAMPLES_DIR "samples"
#endif

namespace {

namespace fs = std::filesystem;
namespace gltf = wavemesh::gltf;
using gltf::Json;

constexpr int kBits = 14;

// ---- Where the assets are ----------------------------------------------------------------

std::string corpusGltfDir() { return wavemesh_test::corpusDir() + "/gltf"; }

#define REQUIRE_GLTF_CORPUS_OR_SKIP()                                                              \
  do {                                                                                            \
    if (!fs::is_directory(corpusGltfDir())) {                                                     \
      if (wavemesh_test::corpusRequired()) FAIL() << "glTF corpus not found at " << corpusGltfDir()              \
                                   << " and WAVEMESH_REQUIRE_CORPUS=1";                           \
      GTEST_SKIP() << "glTF corpus not found at " << corpusGltfDir()                              \
                   << " (set WAVEMESH_CORPUS to the corpus folder); glTF corpus tests skipped";   \
    }                                                                                             \
  } while (0)

std::vector<std::string> assetsIn(const std::string& dir, bool recursive) {
  std::vector<std::string> out;
  std::error_code ec;
  auto add = [&](const fs::path& p) {
    const std::string ext = p.extension().string();
    if (ext == ".gltf" || ext == ".glb") out.push_back(p.string());
  };
  if (recursive) {
    for (const auto& e : fs::recursive_directory_iterator(dir, ec)) add(e.path());
  } else {
    for (const auto& e : fs::directory_iterator(dir, ec)) add(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

using wavemesh_test::TempDir;

// ---- Reading accessors (independently of the library) ------------------------------------

struct Elements {
  int component_type = 0;
  std::string type;
  bool normalized = false;
  size_t element_size = 0;
  size_t count = 0;
  std::vector<uint8_t> bytes;  // dense
  const uint8_t* element(size_t i) const { return &bytes[i * element_size]; }
};

int componentBytes(int t) { return t == 5120 || t == 5121 ? 1 : t == 5122 || t == 5123 ? 2 : 4; }

Elements readAccessor(const gltf::Asset& asset, size_t index) {
  const Json& a = asset.json["accessors"][index];
  Elements e;
  e.component_type = a["componentType"].get<int>();
  e.type = a["type"].get<std::string>();
  e.normalized = a.value("normalized", false);
  e.count = a["count"].get<size_t>();
  const std::map<std::string, std::pair<int, int>> shapes = {{"SCALAR", {1, 1}}, {"VEC2", {1, 2}}, {"VEC3", {1, 3}},
                                                             {"VEC4", {1, 4}},   {"MAT2", {2, 2}}, {"MAT3", {3, 3}},
                                                             {"MAT4", {4, 4}}};
  const auto [columns, rows] = shapes.at(e.type);
  size_t column = static_cast<size_t>(rows * componentBytes(e.component_type));
  if (columns > 1) column = (column + 3) / 4 * 4;
  e.element_size = column * static_cast<size_t>(columns);
  e.bytes.assign(e.count * e.element_size, 0);
  auto viewData = [&](size_t v, size_t offset) {
    const Json& view = asset.json["bufferViews"][v];
    return asset.buffers.at(view["buffer"].get<size_t>()).data() + view.value("byteOffset", size_t{0}) + offset;
  };
  if (a.contains("bufferView")) {
    const size_t v = a["bufferView"].get<size_t>();
    const size_t stride = asset.json["bufferViews"][v].value("byteStride", e.element_size);
    const uint8_t* base = viewData(v, a.value("byteOffset", size_t{0}));
    for (size_t i = 0; i < e.count; ++i) std::memcpy(&e.bytes[i * e.element_size], base + i * stride, e.element_size);
  }
  if (a.contains("sparse")) {
    const Json& s = a["sparse"];
    const size_t n = s["count"].get<size_t>();
    const int it = s["indices"]["componentType"].get<int>();
    const uint8_t* indices = viewData(s["indices"]["bufferView"].get<size_t>(), s["indices"].value("byteOffset", size_t{0}));
    const uint8_t* values = viewData(s["values"]["bufferView"].get<size_t>(), s["values"].value("byteOffset", size_t{0}));
    for (size_t k = 0; k < n; ++k) {
      uint32_t i = 0;
      std::memcpy(&i, indices + k * componentBytes(it), static_cast<size_t>(componentBytes(it)));
      std::memcpy(&e.bytes[i * e.element_size], values + k * e.element_size, e.element_size);
    }
  }
  return e;
}

double componentAsDouble(const uint8_t* p, int t) {
  switch (t) {
    case 5120: return static_cast<int8_t>(*p);
    case 5121: return *p;
    case 5122: { int16_t v; std::memcpy(&v, p, 2); return v; }
    case 5123: { uint16_t v; std::memcpy(&v, p, 2); return v; }
    case 5125: { uint32_t v; std::memcpy(&v, p, 4); return v; }
    default: { float v; std::memcpy(&v, p, 4); return v; }
  }
}

std::vector<double> positionsOf(const Elements& e) {
  std::vector<double> out(3 * e.count);
  const double scale = !e.normalized ? 1.0
                       : e.component_type == 5120 ? 127.0
                       : e.component_type == 5121 ? 255.0
                       : e.component_type == 5122 ? 32767.0
                                                  : 65535.0;
  for (size_t i = 0; i < e.count; ++i)
    for (int c = 0; c < 3; ++c)
      out[3 * i + c] = std::max(componentAsDouble(e.element(i) + c * componentBytes(e.component_type), e.component_type) / scale, -1e300);
  return out;
}

std::vector<uint32_t> indexValues(const gltf::Asset& asset, const Json& primitive, size_t vertices) {
  std::vector<uint32_t> v;
  if (primitive.contains("indices")) {
    const Elements e = readAccessor(asset, primitive["indices"].get<size_t>());
    for (size_t i = 0; i < e.count; ++i) v.push_back(static_cast<uint32_t>(componentAsDouble(e.element(i), e.component_type)));
  } else {
    for (size_t i = 0; i < vertices; ++i) v.push_back(static_cast<uint32_t>(i));
  }
  return v;
}

// Triangles of a mode 4/5/6 primitive, as glTF 2.0 defines strips and fans.
std::vector<uint32_t> trianglesOf(const std::vector<uint32_t>& v, int mode) {
  if (mode == 4) return v;
  std::vector<uint32_t> out;
  for (size_t i = 0; i + 2 < v.size(); ++i) {
    if (mode == 5) {
      out.insert(out.end(), {v[i], v[i + 1 + i % 2], v[i + 2 - i % 2]});
    } else {
      out.insert(out.end(), {v[i + 1], v[i + 2], v[0]});
    }
  }
  return out;
}

// ---- Comparing two assets ---------------------------------------------------------------

struct Grid {
  double lo[3] = {0, 0, 0};
  double scale = 0, step = 0, extent = 0;
  uint32_t maxq = 0;
  uint32_t q(double x, int a) const {
    const double v = std::floor((x - lo[a]) * scale + 0.5);
    return static_cast<uint32_t>(std::min<double>(std::max(v, 0.0), maxq));
  }
};

// Draco's grid over the vertices the triangles use (the codec's rule).
Grid gridOf(const std::vector<double>& xyz, const std::vector<uint32_t>& triangles, int bits) {
  Grid g;
  double hi[3];
  for (int a = 0; a < 3; ++a) g.lo[a] = INFINITY, hi[a] = -INFINITY;
  for (uint32_t v : triangles)
    for (int a = 0; a < 3; ++a) {
      g.lo[a] = std::min(g.lo[a], static_cast<double>(static_cast<float>(xyz[3 * v + a])));
      hi[a] = std::max(hi[a], static_cast<double>(static_cast<float>(xyz[3 * v + a])));
    }
  for (int a = 0; a < 3; ++a) g.extent = std::max(g.extent, hi[a] - g.lo[a]);
  g.maxq = static_cast<uint32_t>((1ull << bits) - 1);
  g.scale = g.extent > 0 ? g.maxq / g.extent : 0.0;
  g.step = g.extent > 0 ? g.extent / g.maxq : 0.0;
  return g;
}

std::string pointerOf(size_t m, size_t p) { return "/meshes/" + std::to_string(m) + "/primitives/" + std::to_string(p); }

// The per-vertex accessors of a primitive other than POSITION, in a fixed order, with a label.
std::vector<std::pair<std::string, size_t>> vertexAccessors(const Json& primitive) {
  std::vector<std::pair<std::string, size_t>> out;
  for (auto& [semantic, index] : primitive["attributes"].items())
    if (semantic != "POSITION") out.push_back({semantic, index.get<size_t>()});
  if (primitive.contains("targets"))
    for (size_t t = 0; t < primitive["targets"].size(); ++t)
      for (auto& [semantic, index] : primitive["targets"][t].items())
        out.push_back({"target" + std::to_string(t) + "/" + semantic, index.get<size_t>()});
  std::sort(out.begin(), out.end());
  return out;
}

using Corner = std::vector<uint8_t>;  // grid position bytes then attribute bytes
using TriangleKey = std::array<Corner, 3>;

// The sorted multiset of rotation-canonical triangles of corners. Positions on `grid` (given:
// the reference's grid is used for both assets; left out unless `with_positions`);
// `position_error` receives the largest distance of a position from its grid point.
std::vector<TriangleKey> cornerTriangles(const gltf::Asset& asset, const Json& primitive, const Grid& grid,
                                         bool with_positions, double* position_error) {
  const Elements pe = readAccessor(asset, primitive["attributes"]["POSITION"].get<size_t>());
  const std::vector<double> xyz = positionsOf(pe);
  const std::vector<uint32_t> triangles = trianglesOf(indexValues(asset, primitive, pe.count), primitive.value("mode", 4));
  std::vector<Elements> attributes;
  for (const auto& [label, index] : vertexAccessors(primitive)) attributes.push_back(readAccessor(asset, index));
  *position_error = 0;
  auto corner = [&](uint32_t v) {
    Corner c;
    for (int a = 0; a < 3; ++a) {
      const uint32_t q = grid.q(xyz[3 * v + a], a);
      *position_error = std::max(*position_error, std::fabs(xyz[3 * v + a] - (grid.lo[a] + q * grid.step)));
      const uint8_t* b = reinterpret_cast<const uint8_t*>(&q);
      if (with_positions) c.insert(c.end(), b, b + 4);
    }
    for (const Elements& e : attributes) c.insert(c.end(), e.element(v), e.element(v) + e.element_size);
    return c;
  };
  std::vector<TriangleKey> out;
  auto point = [&](uint32_t v) {
    return std::array<uint32_t, 3>{grid.q(xyz[3 * v], 0), grid.q(xyz[3 * v + 1], 1), grid.q(xyz[3 * v + 2], 2)};
  };
  for (size_t t = 0; t + 2 < triangles.size(); t += 3) {
    // Without positions (Draco), triangles degenerate on the grid are left out: Draco drops them.
    const uint32_t* f = &triangles[t];
    if (!with_positions && (point(f[0]) == point(f[1]) || point(f[1]) == point(f[2]) || point(f[2]) == point(f[0])))
      continue;
    TriangleKey k = {corner(triangles[t]), corner(triangles[t + 1]), corner(triangles[t + 2])};
    TriangleKey best = k;
    for (int r = 1; r < 3; ++r) {
      TriangleKey rotated = {k[r], k[(r + 1) % 3], k[(r + 2) % 3]};
      if (rotated < best) best = rotated;
    }
    out.push_back(best);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string hex(const std::vector<uint8_t>& bytes) {
  // FNV-1a digest: enough to compare data in the JSON comparison below.
  uint64_t h = 1469598103934665603ull;
  for (uint8_t b : bytes) h = (h ^ b) * 1099511628211ull;
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

std::string accessorDigest(const gltf::Asset& asset, size_t index) {
  const Elements e = readAccessor(asset, index);
  const Json& a = asset.json["accessors"][index];
  return "accessor " + e.type + " " + std::to_string(e.component_type) + (e.normalized ? " normalized " : " ") +
         std::to_string(e.count) + " " + hex(e.bytes) + " min " + a.value("min", Json()).dump() + " max " +
         a.value("max", Json()).dump();
}

// The asset's JSON with every accessor, buffer view and buffer reference replaced by what it
// holds, the compressed primitives' geometry set aside (compared separately), images
// resolved to absolute paths: what must be unchanged by a round trip.
Json comparable(const gltf::Asset& asset) {
  Json j = asset.json;
  j.erase("accessors");
  j.erase("bufferViews");
  j.erase("buffers");
  for (const char* key : {"extensionsUsed", "extensionsRequired"}) {
    if (!j.contains(key)) continue;
    Json kept = Json::array();
    for (const Json& e : j[key])
      if (e != gltf::kExtensionName && e != gltf::kDracoExtensionName) kept.push_back(e);
    if (kept.empty()) {
      j.erase(key);
    } else {
      j[key] = kept;
    }
  }
  if (j.contains("meshes")) {
    for (Json& mesh : j["meshes"]) {
      for (Json& p : mesh["primitives"]) {
        const int mode = p.value("mode", 4);
        p.erase("attributes");
        p.erase("indices");
        p.erase("targets");
        p["mode"] = mode >= 4 ? Json("triangles") : Json(mode);
        if (p.contains("extensions")) {
          p["extensions"].erase(gltf::kExtensionName);
          p["extensions"].erase(gltf::kDracoExtensionName);
          if (p["extensions"].empty()) p.erase("extensions");
        }
      }
    }
  }
  if (j.contains("animations"))
    for (Json& animation : j["animations"])
      for (Json& sampler : animation["samplers"])
        for (const char* key : {"input", "output"}) sampler[key] = accessorDigest(asset, sampler[key].get<size_t>());
  if (j.contains("skins"))
    for (Json& skin : j["skins"])
      if (skin.contains("inverseBindMatrices"))
        skin["inverseBindMatrices"] = accessorDigest(asset, skin["inverseBindMatrices"].get<size_t>());
  if (j.contains("images")) {
    for (Json& image : j["images"]) {
      if (image.contains("uri") && image["uri"].get<std::string>().compare(0, 5, "data:") != 0) {
        std::string uri = image["uri"].get<std::string>();
        std::string decoded;
        for (size_t i = 0; i < uri.size(); ++i) {
          if (uri[i] == '%' && i + 2 < uri.size()) {
            decoded.push_back(static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16)));
            i += 2;
          } else {
            decoded.push_back(uri[i]);
          }
        }
        image["uri"] = fs::weakly_canonical(fs::absolute(fs::path(asset.base_dir.empty() ? "." : asset.base_dir) / decoded)).string();
      }
      if (image.contains("bufferView")) {
        const Json& view = asset.json["bufferViews"][image["bufferView"].get<size_t>()];
        const uint8_t* b = asset.buffers[view["buffer"].get<size_t>()].data() + view.value("byteOffset", size_t{0});
        image["bufferView"] = hex(std::vector<uint8_t>(b, b + view["byteLength"].get<size_t>()));
      }
    }
  }
  return j;
}

enum class Positions {
  kOnGrid,    // decoded positions are grid points, up to float rounding
  kHalfStep,  // within half a grid step of one (positions that were decoded once, re-encoded)
  kDraco,     // Draco's own quantizer: positions left out of the triangle keys, bounds within a step
};

// "" when `got` is `want` after a lossless round trip; else the first difference.
std::string roundTripMismatch(const gltf::Asset& want, const gltf::Asset& got, Positions positions = Positions::kOnGrid) {
  const std::string a = comparable(want).dump(1), b = comparable(got).dump(1);
  if (a != b) {
    size_t i = 0;
    while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
    const size_t from = i > 200 ? i - 200 : 0;
    return "the asset outside the primitives differs near:\n--- want\n" + a.substr(from, 400) + "\n--- got\n" + b.substr(from, 400);
  }
  const Json& wm = want.json.value("meshes", Json::array());
  const Json& gm = got.json.value("meshes", Json::array());
  for (size_t m = 0; m < wm.size(); ++m) {
    for (size_t p = 0; p < wm[m]["primitives"].size(); ++p) {
      const Json& wp = wm[m]["primitives"][p];
      const Json& gp = gm[m]["primitives"][p];
      const std::string ptr = pointerOf(m, p);
      if (gp.contains("extensions") && (gp["extensions"].contains(gltf::kExtensionName) || gp["extensions"].contains(gltf::kDracoExtensionName)))
        return ptr + " is still compressed";
      // Same attribute semantics, same formats.
      std::vector<std::string> ws, gs;
      for (auto& [s, i] : wp["attributes"].items()) ws.push_back(s);
      for (auto& [s, i] : gp["attributes"].items()) gs.push_back(s);
      std::sort(ws.begin(), ws.end());
      std::sort(gs.begin(), gs.end());
      if (ws != gs) return ptr + ": attribute semantics differ";
      const auto wa = vertexAccessors(wp), ga = vertexAccessors(gp);
      if (wa.size() != ga.size()) return ptr + ": morph targets differ";
      for (size_t k = 0; k < wa.size(); ++k) {
        const Json& x = want.json["accessors"][wa[k].second];
        const Json& y = got.json["accessors"][ga[k].second];
        if (wa[k].first != ga[k].first || x["componentType"] != y["componentType"] || x["type"] != y["type"] ||
            x.value("normalized", false) != y.value("normalized", false))
          return ptr + ": accessor format of " + wa[k].first + " differs";
      }
      const int mode = wp.value("mode", 4);
      if (mode < 4) {
        // Points and lines pass through: the same data.
        for (const auto& [semantic, index] : wp["attributes"].items())
          if (accessorDigest(want, index.get<size_t>()) != accessorDigest(got, gp["attributes"][semantic].get<size_t>()))
            return ptr + ": " + semantic + " of a points/lines primitive changed";
        if (wp.contains("indices") != gp.contains("indices")) return ptr + ": indices added or removed";
        if (wp.contains("indices") &&
            accessorDigest(want, wp["indices"].get<size_t>()) != accessorDigest(got, gp["indices"].get<size_t>()))
          return ptr + ": indices of a points/lines primitive changed";
        continue;
      }
      const Elements pw = readAccessor(want, wp["attributes"]["POSITION"].get<size_t>());
      const std::vector<uint32_t> triangles = trianglesOf(indexValues(want, wp, pw.count), mode);
      if (triangles.empty()) continue;
      const Grid grid = gridOf(positionsOf(pw), triangles, kBits);
      double we = 0, ge = 0;
      const bool withPositions = positions != Positions::kDraco;
      const std::vector<TriangleKey> wt = cornerTriangles(want, wp, grid, withPositions, &we);
      const std::vector<TriangleKey> gt = cornerTriangles(got, gp, grid, withPositions, &ge);
      if (wt.size() != gt.size())
        return ptr + ": " + std::to_string(gt.size()) + " triangles instead of " + std::to_string(wt.size());
      if (wt != gt) {
        size_t i = 0;
        while (wt[i] == gt[i]) ++i;
        return ptr + ": the triangles (grid positions and attributes per corner) differ, first at sorted triangle " + std::to_string(i);
      }
      if (positions == Positions::kDraco) {
        const Json& wa = want.json["accessors"][wp["attributes"]["POSITION"].get<size_t>()];
        const Json& ga = got.json["accessors"][gp["attributes"]["POSITION"].get<size_t>()];
        for (const char* bound : {"min", "max"})
          for (int a = 0; a < 3; ++a)
            if (std::fabs(wa[bound][a].get<double>() - ga[bound][a].get<double>()) > 1.01 * grid.step + 1e-6 * grid.extent)
              return ptr + ": POSITION " + bound + " moved by more than a grid step";
        continue;
      }
      // Decoded positions are grid points (up to float rounding), so within half a step of
      // the input's positions, which round to the same grid points.
      double magnitude = 0;
      for (int a = 0; a < 3; ++a) magnitude = std::max({magnitude, std::fabs(grid.lo[a]), std::fabs(grid.lo[a] + grid.extent)});
      const double rounding = 4 * 1.1920929e-7 * magnitude + 1e-30;
      if (ge > (positions == Positions::kHalfStep ? 0.5 * grid.step : 1e-3 * grid.step) + rounding)
        return ptr + ": a decoded position is " + std::to_string(ge) + " away from its grid point (step " + std::to_string(grid.step) + ")";
    }
  }
  return "";
}

gltf::Asset readOrDie(const std::string& path) {
  gltf::Asset a;
  const gltf::Status s = gltf::readAsset(path, &a);
  EXPECT_TRUE(s.ok()) << s.error.text();
  return a;
}

gltf::Asset decoded(gltf::Asset a, int level = -1) {
  gltf::DecodeOptions o;
  o.level = level;
  const gltf::Status s = gltf::decodeAsset(&a, o);
  EXPECT_TRUE(s.ok()) << s.error.text();
  return a;
}

size_t compressedPrimitives(const gltf::Asset& a, const char* extension) {
  size_t n = 0;
  for (const Json& mesh : a.json.value("meshes", Json::array()))
    for (const Json& p : mesh["primitives"]) n += p.contains("extensions") && p["extensions"].contains(extension);
  return n;
}

// Every attribute kept exactly (bits 0), so that round trips compare bit for bit.
gltf::EncodeOptions exactOptions() {
  gltf::EncodeOptions o;
  o.position_bits = kBits;
  o.normal_bits = o.texcoord_bits = o.color_bits = o.generic_bits = 0;
  return o;
}

bool listed(const gltf::Asset& a, const char* key, const char* name) {
  if (!a.json.contains(key)) return false;
  for (const Json& e : a.json[key])
    if (e == name) return true;
  return false;
}

// Encodes `path`, writes the result as .glb and .gltf, reads both back, and checks that
// decoding gives the input (with KHR_draco primitives decoded) back.
void checkRoundTrip(const std::string& path, bool fallback) {
  SCOPED_TRACE(path + (fallback ? " with fallback" : " without fallback"));
  const gltf::Asset input = readOrDie(path);
  const gltf::Asset reference = decoded(input);
  gltf::Asset encoded = input;
  gltf::EncodeOptions options = exactOptions();
  options.fallback = fallback;
  options.keep_smaller_draco = false;  // every primitive through Wavemesh (DracoInputNeverGrows checks the keeping)
  gltf::Report report;
  gltf::Status s = gltf::encodeAsset(&encoded, options, &report);
  ASSERT_TRUE(s.ok()) << s.error.text();
  for (const gltf::Issue& w : report.warnings) ADD_FAILURE() << "warning: " << w.text();

  // Every triangle primitive compressed; the extension listed as it should be.
  size_t triangles = 0;
  for (const Json& mesh : input.json.value("meshes", Json::array()))
    for (const Json& p : mesh["primitives"]) triangles += p.value("mode", 4) >= 4;
  EXPECT_EQ(compressedPrimitives(encoded, gltf::kExtensionName), triangles);
  EXPECT_EQ(compressedPrimitives(encoded, gltf::kDracoExtensionName), 0u);
  if (triangles > 0) {
    EXPECT_TRUE(listed(encoded, "extensionsUsed", gltf::kExtensionName));
    EXPECT_EQ(listed(encoded, "extensionsRequired", gltf::kExtensionName), !fallback);
  }
  for (const Json& mesh : encoded.json.value("meshes", Json::array())) {
    for (const Json& p : mesh["primitives"]) {
      if (!p.contains("extensions") || !p["extensions"].contains(gltf::kExtensionName)) continue;
      const Json& e = p["extensions"][gltf::kExtensionName];
      const Json& position = encoded.json["accessors"][p["attributes"]["POSITION"].get<size_t>()];
      const Json& indices = encoded.json["accessors"][p["indices"].get<size_t>()];
      EXPECT_EQ(position.contains("bufferView"), fallback);
      EXPECT_EQ(indices.contains("bufferView"), fallback);
      EXPECT_TRUE(position.contains("min") && position.contains("max"));
      // The level index adds up to the stream, its last level is the full mesh.
      uint64_t bytes = 0;
      for (const Json& l : e["levels"]) bytes += l["byteLength"].get<uint64_t>();
      EXPECT_EQ(bytes, encoded.json["bufferViews"][e["bufferView"].get<size_t>()]["byteLength"].get<uint64_t>());
      EXPECT_EQ(e["levels"].back()["vertices"], position["count"]);
      EXPECT_EQ(e["levels"].back()["triangles"].get<uint64_t>() * 3, indices["count"].get<uint64_t>());
    }
  }

  TempDir dir;
  ASSERT_FALSE(dir.path().empty());
  for (const char* ext : {".glb", ".gltf"}) {
    SCOPED_TRACE(ext);
    const std::string out = dir.path() + "/encoded" + ext;
    std::vector<std::string> written;
    s = gltf::writeAsset(encoded, out, &written);
    ASSERT_TRUE(s.ok()) << s.error.text();
    EXPECT_EQ(written.size(), size_t{1} + (fallback && triangles > 0) + (std::string(ext) == ".gltf"));
    const gltf::Asset back = readOrDie(out);
    EXPECT_EQ(roundTripMismatch(reference, decoded(back)), "");
    if (fallback) {
      // A viewer that ignores the extension sees the same mesh in the fallback data.
      gltf::Asset plain = back;
      for (Json& mesh : plain.json["meshes"])
        for (Json& p : mesh["primitives"])
          if (p.contains("extensions")) {
            p["extensions"].erase(gltf::kExtensionName);
            if (p["extensions"].empty()) p.erase("extensions");
          }
      EXPECT_EQ(roundTripMismatch(reference, plain), "");
    }
  }
}

// ---- Corpus ------------------------------------------------------------------------------

TEST(GltfCorpus, RoundTripWithoutFallback) {
  REQUIRE_GLTF_CORPUS_OR_SKIP();
  const std::vector<std::string> assets = assetsIn(corpusGltfDir(), true);
  ASSERT_FALSE(assets.empty()) << "no .gltf/.glb under " << corpusGltfDir();
  for (const std::string& path : assets) checkRoundTrip(path, false);
}

TEST(GltfCorpus, RoundTripWithFallback) {
  REQUIRE_GLTF_CORPUS_OR_SKIP();
  for (const std::string& path : assetsIn(corpusGltfDir(), true)) checkRoundTrip(path, true);
}

// ---- The default quantization, checked by this file's own arithmetic -------------------

// How spec/EXT_wavemesh_compression ("Quantization") stores an attribute at the default bits:
// 'e' exactly, 'g' on a grid of `bits`, 'o' octahedral, 'w' as weights.
std::pair<char, int> quantizationOf(const std::string& semantic, bool target, const Elements& e, size_t weightSets) {
  if (e.component_type != 5126) return {'e', 0};
  auto starts = [&](const char* prefix) { return semantic.rfind(prefix, 0) == 0; };
  if (target) {
    if (semantic == "NORMAL" || semantic == "TANGENT") return {'g', 10};
    if (starts("TEXCOORD_")) return {'g', 12};
    if (starts("COLOR_")) return {'g', 8};
    return {'g', 12};
  }
  if ((semantic == "NORMAL" && e.type == "VEC3") || (semantic == "TANGENT" && e.type == "VEC4")) return {'o', 10};
  if (starts("TEXCOORD_")) return {'g', 12};
  if (starts("COLOR_")) return {'g', 8};
  if (starts("WEIGHTS_") && weightSets == 1 && e.type != "SCALAR") return {'w', 12};
  return {'g', 12};
}

// The decoded values of a grid attribute (spec 8.1): origin at the minimum over the vertices
// the triangles use, one step = largest extent / (2^bits - 1), float32 dequantization.
std::vector<float> gridExpected(const Elements& e, const std::vector<uint32_t>& triangles, int bits) {
  const int n = static_cast<int>(e.element_size / 4);
  std::vector<double> lo(n, INFINITY), hi(n, -INFINITY);
  auto at = [&](size_t v, int c) { float x; std::memcpy(&x, e.element(v) + 4 * c, 4); return static_cast<double>(x); };
  for (uint32_t v : triangles)
    for (int c = 0; c < n; ++c) lo[c] = std::min(lo[c], at(v, c)), hi[c] = std::max(hi[c], at(v, c));
  double range = 0;
  for (int c = 0; c < n; ++c) range = std::max(range, hi[c] - lo[c]);
  const double maxq = std::ldexp(1.0, bits) - 1;
  const float step = static_cast<float>(range > 0 ? range / maxq : 0.0);
  std::vector<float> out(e.count * n, 0.0f);
  for (size_t v = 0; v < e.count; ++v)
    for (int c = 0; c < n; ++c) {
      if (!std::isfinite(lo[c])) continue;
      const double q = range > 0 ? std::min(maxq, std::max(0.0, std::floor((at(v, c) - lo[c]) * (maxq / range) + 0.5))) : 0.0;
      out[v * n + c] = static_cast<float>(lo[c]) + static_cast<float>(q) * step;
    }
  return out;
}

// The decoded value of an octahedral attribute (spec 8.1): the vector's octahedral
// coordinates at `bits` (double arithmetic), turned back into a unit vector in float32
// arithmetic; a 4th component (tangent w) becomes its sign, +1 or -1.
std::vector<float> octahedralExpected(const Elements& e, int bits) {
  const int n = static_cast<int>(e.element_size / 4);
  std::vector<float> out(e.count * n, 0.0f);
  const double maxq = std::ldexp(1.0, bits) - 1;
  for (size_t v = 0; v < e.count; ++v) {
    float in[4];
    std::memcpy(in, e.element(v), 4 * n);
    double x = in[0], y = in[1], z = in[2];
    const double l = std::fabs(x) + std::fabs(y) + std::fabs(z);
    if (!(l > 0) || !std::isfinite(l)) {
      x = 0, y = 0, z = 1;
    } else {
      x /= l, y /= l, z /= l;
    }
    if (z < 0) {
      const double fx = (1 - std::fabs(y)) * (x < 0 ? -1 : 1), fy = (1 - std::fabs(x)) * (y < 0 ? -1 : 1);
      x = fx, y = fy;
    }
    const double u = std::min(maxq, std::max(0.0, std::floor((x * 0.5 + 0.5) * maxq + 0.5)));
    const double w = std::min(maxq, std::max(0.0, std::floor((y * 0.5 + 0.5) * maxq + 0.5)));
    const float m = static_cast<float>(maxq);
    float a = static_cast<float>(u) / m * 2.0f - 1.0f, b = static_cast<float>(w) / m * 2.0f - 1.0f;
    const float c = 1.0f - std::fabs(a) - std::fabs(b);
    if (c < 0.0f) {
      const float fa = (1.0f - std::fabs(b)) * (a < 0.0f ? -1.0f : 1.0f), fb = (1.0f - std::fabs(a)) * (b < 0.0f ? -1.0f : 1.0f);
      a = fa, b = fb;
    }
    const float len = std::sqrt(a * a + b * b + c * c);
    out[v * n] = a / len, out[v * n + 1] = b / len, out[v * n + 2] = c / len;
    if (n == 4) out[v * n + 3] = in[3] < 0 ? -1.0f : 1.0f;
  }
  return out;
}

// "" when `got` (decoded from the default encoding of `want`) has, per primitive, `want`'s
// triangles with every corner's position on the grid and every attribute as the spec's
// quantization gives it: exact, grid and octahedral attributes bit for bit, weights within
// a step and summing to 1.
std::string quantizedMismatch(const gltf::Asset& want, const gltf::Asset& got) {
  const Json& wm = want.json.value("meshes", Json::array());
  for (size_t m = 0; m < wm.size(); ++m)
    for (size_t pi = 0; pi < wm[m]["primitives"].size(); ++pi) {
      const Json& wp = wm[m]["primitives"][pi];
      const Json& gp = got.json["meshes"][m]["primitives"][pi];
      if (wp.value("mode", 4) < 4) continue;
      const std::string ptr = pointerOf(m, pi);
      const Elements pw = readAccessor(want, wp["attributes"]["POSITION"].get<size_t>());
      const Elements pg = readAccessor(got, gp["attributes"]["POSITION"].get<size_t>());
      const std::vector<uint32_t> wt = trianglesOf(indexValues(want, wp, pw.count), wp.value("mode", 4));
      const std::vector<uint32_t> gt = trianglesOf(indexValues(got, gp, pg.count), 4);
      if (wt.empty()) continue;
      const Grid grid = gridOf(positionsOf(pw), wt, kBits);
      const std::vector<double> wxyz = positionsOf(pw), gxyz = positionsOf(pg);
      size_t weightSets = 0;
      for (auto& [s, i] : wp["attributes"].items()) weightSets += s.rfind("WEIGHTS_", 0) == 0;
      struct Attr {
        std::string label;
        char kind;
        int bits;
        Elements in, out;
        std::vector<float> grid;
      };
      std::vector<Attr> attrs;
      const auto wa = vertexAccessors(wp), ga = vertexAccessors(gp);
      for (size_t k = 0; k < wa.size(); ++k) {
        Attr a{wa[k].first, 'e', 0, readAccessor(want, wa[k].second), readAccessor(got, ga[k].second), {}};
        const bool target = a.label.rfind("target", 0) == 0;
        const std::string semantic = target ? a.label.substr(a.label.find('/') + 1) : a.label;
        std::tie(a.kind, a.bits) = quantizationOf(semantic, target, a.in, weightSets);
        if (a.kind == 'g') a.grid = gridExpected(a.in, wt, a.bits);
        if (a.kind == 'o') a.grid = octahedralExpected(a.in, a.bits);
        attrs.push_back(std::move(a));
      }
      auto key = [&](bool input, uint32_t v) {
        std::vector<uint8_t> c;
        const std::vector<double>& xyz = input ? wxyz : gxyz;
        for (int ax = 0; ax < 3; ++ax) {
          const uint32_t q = grid.q(xyz[3 * v + ax], ax);
          c.insert(c.end(), reinterpret_cast<const uint8_t*>(&q), reinterpret_cast<const uint8_t*>(&q) + 4);
        }
        for (const Attr& a : attrs) {
          if (a.kind == 'e') {
            const Elements& e = input ? a.in : a.out;
            c.insert(c.end(), e.element(v), e.element(v) + e.element_size);
          } else if (a.kind == 'g' || a.kind == 'o') {
            const uint8_t* b = input ? reinterpret_cast<const uint8_t*>(&a.grid[v * (a.in.element_size / 4)]) : a.out.element(v);
            c.insert(c.end(), b, b + a.in.element_size);
          }
        }
        return c;
      };
      using Tri = std::pair<std::array<std::vector<uint8_t>, 3>, std::array<uint32_t, 3>>;
      auto sorted = [&](bool input, const std::vector<uint32_t>& t) {
        std::vector<Tri> out;
        for (size_t f = 0; f + 2 < t.size(); f += 3) {
          Tri x{{key(input, t[f]), key(input, t[f + 1]), key(input, t[f + 2])}, {t[f], t[f + 1], t[f + 2]}};
          Tri best = x;
          for (int r = 1; r < 3; ++r) {
            Tri y{{x.first[r], x.first[(r + 1) % 3], x.first[(r + 2) % 3]}, {x.second[r], x.second[(r + 1) % 3], x.second[(r + 2) % 3]}};
            if (y.first < best.first) best = y;
          }
          out.push_back(best);
        }
        std::sort(out.begin(), out.end(), [](const Tri& a, const Tri& b) { return a.first < b.first; });
        return out;
      };
      const std::vector<Tri> a = sorted(true, wt), b = sorted(false, gt);
      if (a.size() != b.size()) return ptr + ": " + std::to_string(b.size()) + " triangles instead of " + std::to_string(a.size());
      for (size_t i = 0; i < a.size(); ++i) {
        if (a[i].first != b[i].first) return ptr + ": the triangles (grid positions, exact, grid and octahedral attributes) differ";
        for (int c = 0; c < 3; ++c)
          for (const Attr& at : attrs) {
            const uint32_t vi = a[i].second[c], vo = b[i].second[c];
            auto f = [](const Elements& e, uint32_t v, int k) { float x; std::memcpy(&x, e.element(v) + 4 * k, 4); return static_cast<double>(x); };
            if (at.kind == 'w') {
              double sum = 0, insum = 0;
              const int n = static_cast<int>(at.in.element_size / 4);
              for (int k = 0; k < n; ++k) insum += std::max(0.0, f(at.in, vi, k));
              for (int k = 0; k < n; ++k) {
                sum += f(at.out, vo, k);
                if (insum > 0 && std::fabs(std::max(0.0, f(at.in, vi, k)) / insum - f(at.out, vo, k)) > 1.0 / (std::ldexp(1.0, at.bits) - 1))
                  return ptr + ": " + at.label + " is off by more than a step";
              }
              if (std::fabs(sum - 1) > 1e-6) return ptr + ": " + at.label + " does not sum to 1";
            }
          }
      }
    }
  return "";
}

TEST(GltfCorpus, DefaultQuantizationIsTheSpecsGrid) {
  REQUIRE_GLTF_CORPUS_OR_SKIP();
  for (const std::string& path : assetsIn(corpusGltfDir(), true)) {
    SCOPED_TRACE(path);
    const gltf::Asset input = decoded(readOrDie(path));
    gltf::Asset encoded = input;
    ASSERT_TRUE(gltf::encodeAsset(&encoded, {}).ok());
    EXPECT_EQ(quantizedMismatch(input, decoded(encoded)), "");
  }
}

// Encoding twice gives the same bytes; encoding an encoded asset again gives it back.
TEST(GltfCorpus, EncodingIsDeterministicAndIdempotent) {
  REQUIRE_GLTF_CORPUS_OR_SKIP();
  for (const std::string& path : assetsIn(corpusGltfDir(), true)) {
    SCOPED_TRACE(path);
    gltf::Asset a = readOrDie(path), b = a;
    ASSERT_TRUE(gltf::encodeAsset(&a, {}).ok());
    ASSERT_TRUE(gltf::encodeAsset(&b, {}).ok());
    std::vector<uint8_t> ga, gb;
    ASSERT_TRUE(gltf::serializeGlb(a, &ga).ok());
    ASSERT_TRUE(gltf::serializeGlb(b, &gb).ok());
    EXPECT_TRUE(ga == gb);
    // Exact attributes: re-encoding a decoded asset gives it back.
    gltf::Asset exact = readOrDie(path);
    ASSERT_TRUE(gltf::encodeAsset(&exact, exactOptions()).ok());
    gltf::Asset again = exact;
    ASSERT_TRUE(gltf::encodeAsset(&again, exactOptions()).ok());
    EXPECT_EQ(roundTripMismatch(decoded(exact), decoded(again), Positions::kHalfStep), "");
  }
}

// The grid positions of the boundary vertices of `m` welded by position: ends of edges that
// one triangle only has (degenerate edges left out).
std::set<std::array<uint32_t, 3>> weldedBoundaryVertices(const wavemesh::DecodedMesh& m) {
  std::map<std::array<uint32_t, 3>, uint32_t> ids;
  std::vector<std::array<uint32_t, 3>> points;
  auto id = [&](uint32_t v) {
    const std::array<uint32_t, 3> p = {m.grid_positions[3 * v], m.grid_positions[3 * v + 1], m.grid_positions[3 * v + 2]};
    auto [it, fresh] = ids.emplace(p, static_cast<uint32_t>(points.size()));
    if (fresh) points.push_back(p);
    return it->second;
  };
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (size_t f = 0; f + 2 < m.mesh.indices.size(); f += 3)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = id(m.mesh.indices[f + k]), b = id(m.mesh.indices[f + (k + 1) % 3]);
      if (a != b) ++edges[{std::min(a, b), std::max(a, b)}];
    }
  std::set<std::array<uint32_t, 3>> out;
  for (const auto& [e, n] : edges)
    if (n == 1) out.insert(points[e.first]), out.insert(points[e.second]);
  return out;
}

// Each level's prefix of the stream, as a client fetching by byte ranges would get it,
// decodes to the counts of the level index; a coarse level decodes to a consistent asset.
TEST(GltfCorpus, LevelsByByteRanges) {
  REQUIRE_GLTF_CORPUS_OR_SKIP();
  for (const std::string& path : assetsIn(corpusGltfDir(), true)) {
    SCOPED_TRACE(path);
    gltf::Asset encoded = readOrDie(path);
    ASSERT_TRUE(gltf::encodeAsset(&encoded, {}).ok());
    int maxLevels = 0;
    for (const Json& mesh : encoded.json.value("meshes", Json::array())) {
      for (const Json& p : mesh["primitives"]) {
        if (!p.contains("extensions") || !p["extensions"].contains(gltf::kExtensionName)) continue;  // kept Draco ones
        const Json& e = p["extensions"][gltf::kExtensionName];
        const Json& view = encoded.json["bufferViews"][e["bufferView"].get<size_t>()];
        const uint8_t* stream = encoded.buffers[view["buffer"].get<size_t>()].data() + view.value("byteOffset", size_t{0});
        wavemesh::StreamDecoder decoder;
        size_t offset = 0;
        maxLevels = std::max(maxLevels, static_cast<int>(e["levels"].size()));
        std::vector<wavemesh::DecodedMesh> levels;
        for (size_t k = 0; k < e["levels"].size(); ++k) {
          const size_t length = e["levels"][k]["byteLength"].get<size_t>();
          ASSERT_TRUE(decoder.feed(stream + offset, length).ok());
          offset += length;
          ASSERT_EQ(decoder.levelsDecoded(), static_cast<int>(k + 1));
          levels.emplace_back();
          ASSERT_TRUE(decoder.currentMesh(&levels.back()).ok());
          EXPECT_EQ(levels.back().mesh.vertexCount(), e["levels"][k]["vertices"].get<size_t>());
          EXPECT_EQ(levels.back().mesh.triangleCount(), e["levels"][k]["triangles"].get<size_t>());
        }
        EXPECT_TRUE(decoder.complete());
        // No cracks: welded by position, a level's boundary lies on the full mesh's boundary
        // (every boundary vertex of a level is a boundary vertex of the full mesh).
        const std::set<std::array<uint32_t, 3>> fullBoundary = weldedBoundaryVertices(levels.back());
        for (size_t k = 0; k + 1 < levels.size(); ++k)
          for (const auto& v : weldedBoundaryVertices(levels[k]))
            ASSERT_TRUE(fullBoundary.count(v)) << "level " << k << " has a boundary vertex the full mesh has not";
      }
    }
    for (int level : {0, maxLevels / 2}) {
      SCOPED_TRACE("level " + std::to_string(level));
      gltf::Asset coarse = encoded;
      gltf::Report report;
      gltf::DecodeOptions o;
      o.level = level;
      ASSERT_TRUE(gltf::decodeAsset(&coarse, o, &report).ok());
      for (const Json& mesh : coarse.json.value("meshes", Json::array())) {
        for (const Json& p : mesh["primitives"]) {
          const size_t n = coarse.json["accessors"][p["attributes"]["POSITION"].get<size_t>()]["count"].get<size_t>();
          for (const auto& [label, index] : vertexAccessors(p))
            EXPECT_EQ(coarse.json["accessors"][index]["count"].get<size_t>(), n) << label;
          for (uint32_t v : indexValues(coarse, p, n)) ASSERT_LT(v, n);
        }
      }
      // Everything but the geometry is as it was.
      EXPECT_EQ(comparable(coarse).dump(), comparable(decoded(encoded)).dump());
    }
  }
}

// --codec draco: a KHR_draco_mesh_compression asset that decodes to the input's attributes.
TEST(GltfCorpus, DracoCodec) {
  REQUIRE_GLTF_CORPUS_OR_SKIP();
  for (const std::string& path : assetsIn(corpusGltfDir(), true)) {
    SCOPED_TRACE(path);
    const gltf::Asset input = readOrDie(path);
    gltf::Asset encoded = input;
    gltf::EncodeOptions o = exactOptions();
    o.codec = gltf::Codec::kDraco;
    gltf::Report report;
    ASSERT_TRUE(gltf::encodeAsset(&encoded, o, &report).ok());
    size_t morphed = 0;
    for (const Json& mesh : input.json.value("meshes", Json::array()))
      for (const Json& p : mesh["primitives"]) morphed += p.contains("targets");
    EXPECT_EQ(report.warnings.size(), morphed);  // primitives with morph targets stay as they are
    EXPECT_EQ(compressedPrimitives(encoded, gltf::kExtensionName), 0u);
    std::vector<uint8_t> glb;
    ASSERT_TRUE(gltf::serializeGlb(encoded, &glb).ok());
    gltf::Asset back;
    ASSERT_TRUE(gltf::parseAsset(glb.data(), glb.size(), encoded.base_dir, &back).ok());
    const gltf::Asset got = decoded(back);
    // Every attribute exact per corner (Draco's quantizer rounds positions its own way, a
    // grid step apart from ours at times), the rest of the asset unchanged.
    EXPECT_EQ(roundTripMismatch(decoded(input), got, Positions::kDraco), "");
  }
}

// The bytes of the primitive's compressed stream (`extension`'s buffer view), empty if none.
std::vector<uint8_t> streamOf(const gltf::Asset& a, const Json& p, const char* extension) {
  if (!p.contains("extensions") || !p["extensions"].contains(extension)) return {};
  const Json& view = a.json["bufferViews"][p["extensions"][extension]["bufferView"].get<size_t>()];
  const std::vector<uint8_t>& buffer = a.buffers[view["buffer"].get<size_t>()];
  const size_t offset = view.value("byteOffset", size_t{0});
  return std::vector<uint8_t>(buffer.begin() + offset, buffer.begin() + offset + view["byteLength"].get<size_t>());
}

// A Draco asset never comes out larger: each KHR_draco_mesh_compression primitive becomes a
// smaller Wavemesh stream, or is kept with its Draco stream byte for byte (a warning says
// so); with keep_smaller_draco false every one is re-encoded. On the corpus's Draco assets
// and on corpus assets first compressed with --codec draco.
TEST(GltfCorpus, DracoInputNeverGrows) {
  REQUIRE_GLTF_CORPUS_OR_SKIP();
  std::vector<gltf::Asset> inputs;
  for (const std::string& path : assetsIn(corpusGltfDir(), true)) {
    const std::string name = fs::path(path).parent_path().filename().string();
    gltf::Asset a = readOrDie(path);
    if (name.find("Draco") != std::string::npos) inputs.push_back(a);
    if (name == "Duck" || name == "CesiumMilkTruck" || name == "BoomBoxWithAxes") {
      gltf::EncodeOptions o;
      o.codec = gltf::Codec::kDraco;
      ASSERT_TRUE(gltf::encodeAsset(&a, o).ok());
      inputs.push_back(a);
    }
  }
  ASSERT_GE(inputs.size(), 5u);
  size_t kept = 0, replaced = 0;
  for (const gltf::Asset& input : inputs) {
    gltf::Asset out = input;
    gltf::Report report;
    ASSERT_TRUE(gltf::encodeAsset(&out, {}, &report).ok());
    uint64_t before = 0, after = 0;
    for (size_t m = 0; m < input.json["meshes"].size(); ++m)
      for (size_t k = 0; k < input.json["meshes"][m]["primitives"].size(); ++k) {
        SCOPED_TRACE("/meshes/" + std::to_string(m) + "/primitives/" + std::to_string(k));
        const Json& in = input.json["meshes"][m]["primitives"][k];
        const Json& got = out.json["meshes"][m]["primitives"][k];
        const uint64_t draco = streamOf(input, in, gltf::kDracoExtensionName).size();
        if (draco == 0) continue;
        before += draco;
        if (got["extensions"].contains(gltf::kDracoExtensionName)) {
          ++kept;
          EXPECT_EQ(streamOf(out, got, gltf::kDracoExtensionName), streamOf(input, in, gltf::kDracoExtensionName));
          after += draco;
        } else {
          ++replaced;
          const uint64_t wavemesh = streamOf(out, got, gltf::kExtensionName).size();
          EXPECT_LT(wavemesh, draco);
          after += wavemesh;
        }
      }
    EXPECT_LE(after, before);
    for (const gltf::PrimitiveReport& r : report.primitives) {
      if (r.action != "kept") continue;
      const std::string pointer = "/meshes/" + std::to_string(r.mesh) + "/primitives/" + std::to_string(r.primitive);
      EXPECT_TRUE(std::any_of(report.warnings.begin(), report.warnings.end(), [&](const gltf::Issue& w) {
        return w.code == "PRIMITIVE_NOT_COMPRESSED" && w.pointer == pointer;
      })) << pointer;
    }
    EXPECT_TRUE(gltf::decodeAsset(&out).ok());
    // Re-encoding every primitive on request.
    gltf::Asset forced = input;
    gltf::EncodeOptions o;
    o.keep_smaller_draco = false;
    gltf::Report forcedReport;
    ASSERT_TRUE(gltf::encodeAsset(&forced, o, &forcedReport).ok());
    EXPECT_EQ(compressedPrimitives(forced, gltf::kDracoExtensionName), 0u);
  }
  EXPECT_GT(kept, 0u);  // the corpus has Draco primitives that Wavemesh does not beat...
  EXPECT_GT(replaced, 0u);  // ...and ones it does
}

// ---- Samples (no corpus needed) --------------------------------------------------------

std::vector<std::string> sampleAssets() { return assetsIn(std::string(WAVEMESH_SAMPLES_DIR) + "/gltf", false); }

TEST(GltfSamples, RoundTrips) {
  const std::vector<std::string> samples = sampleAssets();
  ASSERT_EQ(samples.size(), 3u) << "expected the three assets of samples/gltf";
  for (const std::string& path : samples) {
    checkRoundTrip(path, false);
    checkRoundTrip(path, true);
  }
}

// mixed-modes.gltf: strips and fans become lists, points and lines pass through, the
// points primitive keeps the POSITION accessor it shares with the fan, and the ribbon drawn
// by two meshes is compressed once.
TEST(GltfSamples, MixedModes) {
  gltf::Asset a = readOrDie(std::string(WAVEMESH_SAMPLES_DIR) + "/gltf/mixed-modes.gltf");
  gltf::Report report;
  ASSERT_TRUE(gltf::encodeAsset(&a, {}, &report).ok());
  ASSERT_EQ(report.primitives.size(), 5u);
  EXPECT_EQ(report.primitives[0].action, "wavemesh");
  EXPECT_EQ(report.primitives[1].action, "wavemesh");
  EXPECT_EQ(report.primitives[2].action, "points");
  EXPECT_EQ(report.primitives[3].action, "lines");
  EXPECT_EQ(report.primitives[4].action, "same as /meshes/0/primitives/0");
  const Json& meshes = a.json["meshes"];
  EXPECT_EQ(meshes[0]["primitives"][0]["mode"], 4);
  EXPECT_EQ(meshes[0]["primitives"][1]["mode"], 4);
  EXPECT_EQ(meshes[0]["primitives"][2]["mode"], 0);
  EXPECT_EQ(meshes[0]["primitives"][0]["extensions"], meshes[1]["primitives"][0]["extensions"]);
  EXPECT_EQ(meshes[0]["primitives"][0]["attributes"], meshes[1]["primitives"][0]["attributes"]);
  EXPECT_NE(meshes[0]["primitives"][0]["material"], meshes[1]["primitives"][0]["material"]);
  // The points keep real data; the fan's compressed POSITION is another accessor.
  const size_t points = meshes[0]["primitives"][2]["attributes"]["POSITION"].get<size_t>();
  const size_t fan = meshes[0]["primitives"][1]["attributes"]["POSITION"].get<size_t>();
  EXPECT_NE(points, fan);
  EXPECT_TRUE(a.json["accessors"][points].contains("bufferView"));
  EXPECT_EQ(a.json["accessors"][points]["count"], 34);
  // The fan has no indices in the input: it gets an indices accessor.
  EXPECT_TRUE(meshes[0]["primitives"][1].contains("indices"));
}

// A raw mesh becomes a one-primitive asset that round-trips.
TEST(GltfSamples, AssetFromMesh) {
  wavemesh::Mesh mesh;
  const int n = 12;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      mesh.positions.insert(mesh.positions.end(), {static_cast<float>(i), static_cast<float>(j), static_cast<float>(std::sin(i * 0.5) * std::cos(j * 0.5))});
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const uint32_t a = static_cast<uint32_t>(i * (n + 1) + j), b = a + 1, c = a + n + 1, d = c + 1;
      mesh.indices.insert(mesh.indices.end(), {a, c, b, b, c, d});
    }
  const gltf::Asset input = gltf::assetFromMesh(mesh);
  gltf::Asset encoded = input;
  ASSERT_TRUE(gltf::encodeAsset(&encoded, {}).ok());
  EXPECT_EQ(roundTripMismatch(input, decoded(encoded)), "");
}

}  // namespace

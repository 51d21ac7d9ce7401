// describeAsset (what each primitive is and how it is stored) and compareCodecs (the same
// geometry through Wavemesh and Draco, sizes and decode times).
#include <algorithm>
#include <chrono>
#include <ctime>

#include "accessor_data.h"
#include "draco_bridge.h"
#include "passes.h"
#include "primitive_data.h"
#include "workspace.h"

namespace wavemesh {
namespace gltf {
namespace detail {
namespace {

uint64_t accessorBytes(const Json& accessors, const Json& index, const std::string& ptr) {
  if (!index.is_number_integer() || index.get<int64_t>() < 0 || static_cast<size_t>(index.get<int64_t>()) >= accessors.size())
    fail("PRIMITIVE_INVALID", ptr, "not an accessor index");
  const Json& a = accessors[index.get<size_t>()];
  if (!a.contains("bufferView")) return 0;
  return integerOr(a, "count", 0) * elementFormat(a, ptr).element_size;
}

uint64_t trianglesDrawn(int mode, uint64_t count) {
  if (mode == kModeTriangles) return count / 3;
  if (mode == kModeStrip || mode == kModeFan) return count >= 3 ? count - 2 : 0;
  return 0;
}

// The calling thread's CPU time in milliseconds (user and system): other processes on a
// shared machine barely move it, and each timed decode runs on this thread alone. The wall
// clock where the system has no per-thread CPU clock.
double threadMs() {
#ifdef CLOCK_THREAD_CPUTIME_ID
  timespec t;
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t) == 0) return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
#endif
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Median time of `run` in milliseconds: at least 3 runs, more while under ~100 ms in total.
template <typename F>
double medianMs(F&& run) {
  std::vector<double> times;
  double total = 0;
  while (times.size() < 3 || (total < 100.0 && times.size() < 201)) {
    const double start = threadMs();
    run();
    const double ms = threadMs() - start;
    times.push_back(ms);
    total += ms;
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

}  // namespace

void describeInto(const Asset& asset, std::vector<PrimitiveInfo>* out) {
  const Json& root = asset.json;
  const Json& accessors = arrayOrEmpty(root, "accessors");
  const Json& views = arrayOrEmpty(root, "bufferViews");
  out->clear();
  for (const PrimitiveRef& ref : listPrimitives(root)) {
    const Json& p = primitiveJson(root, ref);
    PrimitiveInfo info;
    info.mesh = static_cast<int>(ref.mesh);
    info.primitive = static_cast<int>(ref.primitive);
    info.mode = primitiveMode(p, ref.pointer);
    info.codec = "none";
    const Json* position = p["attributes"].contains("POSITION") ? &p["attributes"]["POSITION"] : nullptr;
    if (position) {
      const int64_t a = optionalIndex(p["attributes"], "POSITION", accessors.size(), ref.pointer + "/attributes", "PRIMITIVE_INVALID");
      info.vertices = integerOr32(accessors[static_cast<size_t>(a)], "count", 0);
      info.bytes = accessorBytes(accessors, *position, ref.pointer + "/attributes/POSITION");
    }
    if (p.contains("indices")) {
      const int64_t a = optionalIndex(p, "indices", accessors.size(), ref.pointer, "PRIMITIVE_INVALID");
      info.triangles = static_cast<uint32_t>(trianglesDrawn(info.mode, integerOr(accessors[static_cast<size_t>(a)], "count", 0)));
      info.bytes += accessorBytes(accessors, p["indices"], ref.pointer + "/indices");
    } else {
      info.triangles = static_cast<uint32_t>(trianglesDrawn(info.mode, info.vertices));
    }
    const Json* extensions = p.contains("extensions") && p["extensions"].is_object() ? &p["extensions"] : nullptr;
    for (const char* name : {kExtensionName, kDracoExtensionName}) {
      if (!extensions || !extensions->contains(name)) continue;
      const Json& e = (*extensions)[name];
      const std::string ptr = ref.pointer + "/extensions/" + name;
      if (!e.is_object()) fail("PRIMITIVE_INVALID", ptr, "the extension must be an object");
      const int64_t view = requiredIndex(e, "bufferView", views.size(), ptr, "PRIMITIVE_INVALID");
      info.codec = name;
      info.bytes = integerOr(views[static_cast<size_t>(view)], "byteLength", 0);
      info.fallback = position && accessors[position->get<size_t>()].contains("bufferView");
      if (e.contains("levels") && e["levels"].is_array()) {
        for (const Json& l : e["levels"]) {
          if (!l.is_object()) continue;
          info.levels.push_back({integerOr(l, "byteLength", 0), integerOr32(l, "vertices", 0), integerOr32(l, "triangles", 0)});
        }
        if (!info.levels.empty()) info.triangles = info.levels.back().triangles;
      }
    }
    out->push_back(std::move(info));
  }
}

namespace {

// The bytes of every buffer view the primitives reference, each once (mesh bytes).
uint64_t meshBytes(const Json& root, const std::vector<PrimitiveRef>& refs) {
  const Json& accessors = arrayOrEmpty(root, "accessors");
  const Json& views = arrayOrEmpty(root, "bufferViews");
  std::vector<uint8_t> seen(views.size(), 0);
  uint64_t total = 0;
  auto view = [&](const Json& index) {
    if (!index.is_number_integer() || index.get<int64_t>() < 0 || static_cast<size_t>(index.get<int64_t>()) >= views.size()) return;
    const size_t v = index.get<size_t>();
    if (!seen[v]) total += views[v].value("byteLength", uint64_t{0});
    seen[v] = 1;
  };
  auto accessor = [&](const Json& index) {
    if (!index.is_number_integer() || index.get<int64_t>() < 0 || static_cast<size_t>(index.get<int64_t>()) >= accessors.size()) return;
    const Json& a = accessors[index.get<size_t>()];
    if (a.contains("bufferView")) view(a["bufferView"]);
    if (a.contains("sparse") && a["sparse"].is_object()) {
      const Json& sp = a["sparse"];
      if (sp.contains("indices") && sp["indices"].is_object() && sp["indices"].contains("bufferView")) view(sp["indices"]["bufferView"]);
      if (sp.contains("values") && sp["values"].is_object() && sp["values"].contains("bufferView")) view(sp["values"]["bufferView"]);
    }
  };
  for (const PrimitiveRef& ref : refs) {
    const Json& p = primitiveJson(root, ref);
    for (auto& [semantic, index] : p["attributes"].items()) accessor(index);
    if (p.contains("indices")) accessor(p["indices"]);
    if (p.contains("targets") && p["targets"].is_array())
      for (const Json& t : p["targets"])
        if (t.is_object())
          for (auto& [semantic, index] : t.items()) accessor(index);
    if (p.contains("extensions") && p["extensions"].is_object())
      for (const char* name : {kExtensionName, kDracoExtensionName})
        if (p["extensions"].contains(name) && p["extensions"][name].is_object() && p["extensions"][name].contains("bufferView"))
          view(p["extensions"][name]["bufferView"]);
  }
  return total;
}

// The bytes of the compressed stream of a primitive (nullptr if it has none), and which.
const char* streamOf(const Asset& a, const PrimitiveRef& ref, std::vector<uint8_t>* bytes) {
  const Json& p = primitiveJson(a.json, ref);
  if (!p.contains("extensions") || !p["extensions"].is_object()) return nullptr;
  for (const char* name : {kExtensionName, kDracoExtensionName}) {
    if (!p["extensions"].contains(name)) continue;
    const Json& view = a.json["bufferViews"][p["extensions"][name]["bufferView"].get<size_t>()];
    const std::vector<uint8_t>& buffer = a.buffers[view.value("buffer", size_t{0})];
    const size_t offset = view.value("byteOffset", size_t{0});
    bytes->assign(buffer.begin() + static_cast<std::ptrdiff_t>(offset),
                  buffer.begin() + static_cast<std::ptrdiff_t>(offset + view["byteLength"].get<size_t>()));
    return name;
  }
  return nullptr;
}

}  // namespace

void compareInto(const Asset& asset, const EncodeOptions& options, AssetComparison* out) {
  Asset plain = asset;
  Report report;
  DecodeOptions decodeOptions;
  decodeOptions.threads = options.threads;
  decodeInPlace(&plain, decodeOptions, &report);
  *out = AssetComparison();
  const std::vector<PrimitiveRef> all = listPrimitives(plain.json);
  std::vector<PrimitiveRef> firsts;
  {
    Workspace ws(&plain);
    for (const std::vector<PrimitiveRef>& group : groupPrimitives(ws.json())) {
      const PrimitiveRef& ref = group[0];
      const Json& p = primitiveJson(ws.json(), ref);
      const int mode = primitiveMode(p, ref.pointer);
      if (mode < kModeTriangles || !p["attributes"].contains("POSITION")) continue;
      PrimitiveComparison row;
      row.mesh = static_cast<int>(ref.mesh);
      row.primitive = static_cast<int>(ref.primitive);
      const size_t pa = p["attributes"]["POSITION"].get<size_t>();
      row.vertices = ws.json()["accessors"][pa].value("count", uint32_t{0});
      row.triangles = static_cast<uint32_t>(triangleList(ws, p, mode, row.vertices, ref.pointer).size() / 3);
      row.uncompressed_bytes = meshBytes(plain.json, {ref});
      out->primitives.push_back(row);
      firsts.push_back(ref);
    }
  }
  out->total.mesh = -1;
  out->total.uncompressed_bytes = meshBytes(plain.json, all);
  for (const PrimitiveComparison& r : out->primitives) out->total.vertices += r.vertices, out->total.triangles += r.triangles;

  struct Variant {
    Codec codec;
    int level;
    CodecFigures PrimitiveComparison::*field;
  };
  for (const Variant& v : {Variant{Codec::kWavemesh, 0, &PrimitiveComparison::wavemesh},
                           Variant{Codec::kDraco, 7, &PrimitiveComparison::draco7},
                           Variant{Codec::kDraco, 10, &PrimitiveComparison::draco10}}) {
    EncodeOptions o = options;
    o.codec = v.codec;
    o.draco_level = v.level;
    o.fallback = false;
    Asset encoded = plain;
    const Status s = encodeAsset(&encoded, o, nullptr);
    CodecFigures& total = out->total.*v.field;
    if (!s.ok()) {
      total.error = s.error.text();
      for (PrimitiveComparison& r : out->primitives) (r.*v.field).error = total.error;
      continue;
    }
    total.ok = true;
    total.bytes = meshBytes(encoded.json, listPrimitives(encoded.json));
    for (size_t i = 0; i < firsts.size(); ++i) {
      CodecFigures& f = out->primitives[i].*v.field;
      f.ok = true;
      f.bytes = meshBytes(encoded.json, {firsts[i]});
      std::vector<uint8_t> stream;
      const char* kind = streamOf(encoded, firsts[i], &stream);
      if (!kind) continue;
      f.compressed = true;
      if (std::string(kind) == kExtensionName) {
        wavemesh::StreamInfo info;
        if (wavemesh::readInfo(stream.data(), stream.size(), &info).ok()) out->primitives[i].levels = static_cast<int>(info.levels.size());
        f.decode_ms = medianMs([&] {
          wavemesh::DecodedMesh decoded;
          if (!wavemesh::decode(stream.data(), stream.size(), &decoded).ok()) f.ok = false, f.error = "the stream does not decode";
        });
      } else {
        f.decode_ms = medianMs([&] {
          if (!dracoDecodeOnly(stream.data(), stream.size(), &f.error)) f.ok = false;
        });
      }
      total.decode_ms += f.decode_ms;
      total.compressed = total.compressed || f.compressed;
      total.ok = total.ok && f.ok;
    }
  }
}

}  // namespace detail

Status describeAsset(const Asset& asset, std::vector<PrimitiveInfo>* primitives) {
  return detail::guarded([&] { detail::describeInto(asset, primitives); });
}

Status compareCodecs(const Asset& asset, const EncodeOptions& options, AssetComparison* out) {
  return detail::guarded([&] { detail::compareInto(asset, options, out); });
}

}  // namespace gltf
}  // namespace wavemesh

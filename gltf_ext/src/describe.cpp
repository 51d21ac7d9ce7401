// describeAsset (what each primitive is and how it is stored) and compareCodecs (the same
// geometry through Wavemesh and Draco, sizes and decode times).
#include <algorithm>
#include <chrono>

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

// Median time of `run` in milliseconds: at least 3 runs, more while under ~100 ms in total.
template <typename F>
double medianMs(F&& run) {
  using Clock = std::chrono::steady_clock;
  std::vector<double> times;
  double total = 0;
  while (times.size() < 3 || (total < 100.0 && times.size() < 201)) {
    const Clock::time_point start = Clock::now();
    run();
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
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

void compareInto(const Asset& asset, int bits, std::vector<PrimitiveComparison>* rows) {
  Asset work = asset;
  Report report;
  decodeInPlace(&work, DecodeOptions{}, &report);
  Workspace ws(&work);
  rows->clear();
  for (const std::vector<PrimitiveRef>& group : groupPrimitives(ws.json())) {
    const PrimitiveRef& ref = group[0];
    const Json& p = primitiveJson(ws.json(), ref);
    const int mode = primitiveMode(p, ref.pointer);
    if (mode < kModeTriangles || !p["attributes"].contains("POSITION")) continue;
    const size_t pa = p["attributes"]["POSITION"].get<size_t>();
    const std::vector<float> positions = readVec3Floats(ws, pa, pointerOf("accessors", pa));
    std::vector<uint32_t> triangles = triangleList(ws, p, mode, positions.size() / 3, ref.pointer);
    if (triangles.empty()) continue;
    // Referenced vertices only, in order of first use: both codecs see the same mesh.
    wavemesh::Mesh mesh;
    std::vector<int64_t> id(positions.size() / 3, -1);
    for (uint32_t& v : triangles) {
      if (id[v] < 0) {
        id[v] = static_cast<int64_t>(mesh.positions.size() / 3);
        mesh.positions.insert(mesh.positions.end(), &positions[3 * v], &positions[3 * v] + 3);
      }
      v = static_cast<uint32_t>(id[v]);
    }
    mesh.indices = std::move(triangles);
    PrimitiveComparison row;
    row.mesh = static_cast<int>(ref.mesh);
    row.primitive = static_cast<int>(ref.primitive);
    row.vertices = static_cast<uint32_t>(mesh.vertexCount());
    row.triangles = static_cast<uint32_t>(mesh.triangleCount());
    row.uncompressed_bytes = 12 * uint64_t{row.vertices} + 3 * uint64_t{row.triangles} * (row.vertices <= 0xFFFF ? 2 : 4);

    wavemesh::EncodeOptions eo;
    eo.position_bits = bits;
    std::vector<uint8_t> stream;
    wavemesh::StreamInfo info;
    wavemesh::Status s = wavemesh::encode(mesh, eo, &stream, &info);
    if (s.ok()) {
      row.wavemesh.ok = true;
      row.wavemesh.bytes = stream.size();
      row.levels = static_cast<int>(info.levels.size());
      row.wavemesh.decode_ms = medianMs([&] {
        wavemesh::DecodedMesh decoded;
        if (!wavemesh::decode(stream.data(), stream.size(), &decoded).ok()) row.wavemesh.ok = false;
      });
      if (!row.wavemesh.ok) row.wavemesh.error = "the stream does not decode";
    } else {
      row.wavemesh.error = s.message;
    }
    const std::vector<uint8_t> xyz = floatBytes(mesh.positions);
    const std::vector<DracoInput> inputs = {{"POSITION", &xyz, floatVec3Format()}};
    for (int level : {7, 10}) {
      CodecFigures& f = level == 7 ? row.draco7 : row.draco10;
      std::vector<uint8_t> draco;
      std::vector<uint32_t> ids;
      if (!dracoEncode(mesh.vertexCount(), mesh.indices, inputs, bits, level, &draco, &ids, &f.error)) continue;
      f.ok = true;
      f.bytes = draco.size();
      f.decode_ms = medianMs([&] {
        if (!dracoDecodeOnly(draco.data(), draco.size(), &f.error)) f.ok = false;
      });
    }
    rows->push_back(std::move(row));
  }
}

}  // namespace detail

Status describeAsset(const Asset& asset, std::vector<PrimitiveInfo>* primitives) {
  return detail::guarded([&] { detail::describeInto(asset, primitives); });
}

Status compareCodecs(const Asset& asset, int position_bits, std::vector<PrimitiveComparison>* rows) {
  if (position_bits < 8 || position_bits > 24)
    return Status::Error("INVALID_ARGUMENT", "", "position bits must be in 8..24, not " + std::to_string(position_bits));
  return detail::guarded([&] { detail::compareInto(asset, position_bits, rows); });
}

}  // namespace gltf
}  // namespace wavemesh

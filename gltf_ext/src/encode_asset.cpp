// The encode pass: every triangle primitive group compressed once, with Wavemesh (positions
// and triangles in the stream, other attributes reordered to the decoded vertex order) or
// with Draco (every attribute in the stream).
#include <algorithm>
#include <cmath>
#include <string>

#include "accessor_data.h"
#include "draco_bridge.h"
#include "passes.h"
#include "primitive_data.h"
#include "vertex_order.h"
#include "workspace.h"

namespace wavemesh {
namespace gltf {
namespace detail {
namespace {

using Storage = AccessorEditor::Storage;

class Encoder {
 public:
  Encoder(Workspace& ws, const EncodeOptions& options, Report* report)
      : ws_(ws), options_(options), report_(report), uses_(ws.json()) {}

  // Returns whether any primitive was compressed.
  bool run() {
    bool any = false;
    for (const std::vector<PrimitiveRef>& group : groupPrimitives(ws_.json())) {
      const PrimitiveRef& first = group[0];
      const int mode = primitiveMode(primitiveJson(ws_.json(), first), first.pointer);
      PrimitiveReport r;
      r.mesh = static_cast<int>(first.mesh);
      r.primitive = static_cast<int>(first.primitive);
      if (mode < kModeTriangles) {
        r.action = mode == kModePoints ? "points" : "lines";
      } else {
        std::string why;
        const bool done = options_.codec == Codec::kWavemesh ? encodeWavemesh(group, &r, &why) : encodeDraco(group, &r, &why);
        if (done) {
          any = true;
        } else {
          r.action = "uncompressed";
          warn("PRIMITIVE_NOT_COMPRESSED", first.pointer, why);
        }
      }
      for (size_t k = 0; k < group.size(); ++k) {
        PrimitiveReport copy = r;
        copy.mesh = static_cast<int>(group[k].mesh);
        copy.primitive = static_cast<int>(group[k].primitive);
        if (k > 0 && r.action != "uncompressed" && mode >= kModeTriangles) copy.action = "same as " + first.pointer;
        report_->primitives.push_back(copy);
      }
    }
    sortByPrimitive(&report_->primitives);
    return any;
  }

 private:
  void warn(const char* code, const std::string& pointer, const std::string& message) {
    report_->warnings.push_back(Issue{code, pointer, message});
  }

  // The geometry every codec starts from; false (with `why`) when the primitive cannot be
  // compressed but the asset is fine.
  bool readGeometry(const PrimitiveRef& ref, std::vector<float>* positions, std::vector<uint32_t>* triangles,
                    size_t* positionAccessor, std::string* why) {
    const Json& p = primitiveJson(ws_.json(), ref);
    if (!p["attributes"].contains("POSITION")) {
      *why = "no POSITION attribute";
      return false;
    }
    *positionAccessor = static_cast<size_t>(
        optionalIndex(p["attributes"], "POSITION", arrayOrEmpty(ws_.json(), "accessors").size(), ref.pointer + "/attributes", "PRIMITIVE_INVALID"));
    *positions = readVec3Floats(ws_, *positionAccessor, pointerOf("accessors", *positionAccessor));
    const size_t n = positions->size() / 3;
    checkVertexCounts(ws_.json(), p, n, ref.pointer);
    *triangles = triangleList(ws_, p, primitiveMode(p, ref.pointer), n, ref.pointer);
    if (triangles->empty()) {
      *why = "no triangles";
      return false;
    }
    return true;
  }

  // Writes the new accessor indices, mode and extension into every primitive of the group.
  void apply(const std::vector<PrimitiveRef>& group, const Json& attributes, const Json& targets, size_t indices,
             const char* extension, Json extensionObject) {
    for (const PrimitiveRef& ref : group) {
      Json& p = primitiveJson(ws_.json(), ref);
      p["attributes"] = attributes;
      if (!targets.is_null()) p["targets"] = targets;
      p["indices"] = indices;
      if (p.contains("mode")) p["mode"] = kModeTriangles;
      if (!p.contains("extensions") || !p["extensions"].is_object()) p["extensions"] = Json::object();
      p["extensions"][extension] = extensionObject;
    }
  }

  bool encodeWavemesh(const std::vector<PrimitiveRef>& group, PrimitiveReport* r, std::string* why) {
    const PrimitiveRef& ref = group[0];
    std::vector<float> positions;
    std::vector<uint32_t> triangles;
    size_t positionAccessor = 0;
    if (!readGeometry(ref, &positions, &triangles, &positionAccessor, why)) return false;
    wavemesh::Mesh mesh;
    mesh.positions = positions;
    mesh.indices = triangles;
    wavemesh::EncodeOptions eo;
    eo.position_bits = options_.position_bits;
    std::vector<uint8_t> stream;
    wavemesh::StreamInfo info;
    wavemesh::Status s = wavemesh::encode(mesh, eo, &stream, &info);
    if (!s.ok()) {
      *why = "the codec cannot encode it: " + statusText(s);
      return false;
    }
    wavemesh::DecodedMesh decoded;
    s = wavemesh::decode(stream.data(), stream.size(), &decoded);
    if (!s.ok()) {
      *why = "the stream just written does not decode (codec bug): " + statusText(s);
      return false;
    }
    std::vector<uint8_t> used(positions.size() / 3, 0);
    for (uint32_t v : triangles) used[v] = 1;
    const std::vector<uint32_t> grid = gridPositions(positions, used, options_.position_bits);
    std::vector<uint32_t> order;  // decoded vertex -> input vertex
    if (!matchDecodedVertices(triangles, grid, decoded.mesh.indices, decoded.grid_positions, &order, why)) {
      *why = "the decoded vertices cannot be matched to the input's: " + *why;
      return false;
    }

    const Json& p = primitiveJson(ws_.json(), ref);
    AccessorEditor editor(ws_, uses_, group);
    Json attributes = Json::object();
    for (auto& [semantic, index] : p["attributes"].items()) {
      if (semantic == "POSITION") continue;
      attributes[semantic] = editor.gatherVertexAttribute(index.get<size_t>(), order);
    }
    Json targets;
    if (p.contains("targets")) {
      targets = Json::array();
      for (const Json& target : p["targets"]) {
        Json t = Json::object();
        for (auto& [semantic, index] : target.items()) t[semantic] = editor.gatherVertexAttribute(index.get<size_t>(), order);
        targets.push_back(std::move(t));
      }
    }
    const Storage storage = options_.fallback ? Storage::kFallback : Storage::kNone;
    const size_t position = editor.own(positionAccessor, "POSITION");
    editor.setData(position, floatBytes(decoded.mesh.positions), floatVec3Format(), storage, kArrayBuffer, true);
    Json reordered = Json::object();  // the attributes in their original order
    for (auto& [semantic, index] : p["attributes"].items())
      reordered[semantic] = semantic == "POSITION" ? Json(position) : attributes[semantic];

    const size_t indices = editor.writeIndices(decoded.mesh.indices, decoded.mesh.vertexCount(), storage);
    Json levels = Json::array();
    for (const wavemesh::LevelInfo& l : info.levels)
      levels.push_back(Json{{"byteLength", l.bytes}, {"vertices", l.vertices}, {"triangles", l.triangles}});
    Json extension = {{"bufferView", ws_.addView(std::move(stream), 0, 0, false)},
                      {"attributes", {{"POSITION", 0}}},
                      {"levels", std::move(levels)}};
    r->action = "wavemesh";
    r->vertices = info.vertices;
    r->triangles = info.triangles;
    r->bytes = info.bytes;
    r->levels = static_cast<int>(info.levels.size());
    apply(group, reordered, targets, indices, kExtensionName, std::move(extension));
    return true;
  }

  bool encodeDraco(const std::vector<PrimitiveRef>& group, PrimitiveReport* r, std::string* why) {
    const PrimitiveRef& ref = group[0];
    const Json& p = primitiveJson(ws_.json(), ref);
    if (p.contains("targets")) {
      *why = "KHR_draco_mesh_compression cannot hold morph targets";
      return false;
    }
    std::vector<float> positions;
    std::vector<uint32_t> triangles;
    size_t positionAccessor = 0;
    if (!readGeometry(ref, &positions, &triangles, &positionAccessor, why)) return false;
    for (float x : positions) {
      if (!std::isfinite(x)) {
        *why = "POSITION has a coordinate that is not finite";
        return false;
      }
    }
    const size_t n = positions.size() / 3;
    std::vector<std::string> semantics;
    std::vector<std::vector<uint8_t>> values;
    std::vector<ElementFormat> formats;
    for (auto& [semantic, index] : p["attributes"].items()) {
      semantics.push_back(semantic);
      if (semantic == "POSITION") {
        values.push_back(floatBytes(positions));
        formats.push_back(floatVec3Format());
      } else {
        ElementFormat f;
        values.push_back(readElements(ws_, index.get<size_t>(), &f));
        formats.push_back(f);
      }
    }
    std::vector<DracoInput> inputs;
    for (size_t i = 0; i < semantics.size(); ++i) inputs.push_back({semantics[i], &values[i], formats[i]});
    std::vector<uint8_t> stream;
    std::vector<uint32_t> ids;
    if (!dracoEncode(n, triangles, inputs, options_.position_bits, options_.draco_level, &stream, &ids, why)) return false;
    std::vector<DracoOutput> outputs;
    for (size_t i = 0; i < semantics.size(); ++i) outputs.push_back({ids[i], formats[i], {}});
    size_t points = 0;
    std::vector<uint32_t> faces;
    if (!dracoDecode(stream.data(), stream.size(), &outputs, &points, &faces, why)) {
      *why = "the Draco stream just written does not decode: " + *why;
      return false;
    }
    AccessorEditor editor(ws_, uses_, group);
    const Storage storage = options_.fallback ? Storage::kFallback : Storage::kNone;
    Json attributes = Json::object(), map = Json::object();
    for (size_t i = 0; i < semantics.size(); ++i) {
      const size_t original = p["attributes"][semantics[i]].get<size_t>();
      const size_t index = editor.own(original, semantics[i]);
      editor.setData(index, outputs[i].dense, formats[i], storage, kArrayBuffer, semantics[i] == "POSITION");
      attributes[semantics[i]] = index;
      map[semantics[i]] = ids[i];
    }
    const size_t indices = editor.writeIndices(faces, points, storage);
    r->action = "draco";
    r->vertices = static_cast<uint32_t>(points);
    r->triangles = static_cast<uint32_t>(faces.size() / 3);
    r->bytes = stream.size();
    Json extension = {{"bufferView", ws_.addView(std::move(stream), 0, 0, false)}, {"attributes", std::move(map)}};
    apply(group, attributes, Json(), indices, kDracoExtensionName, std::move(extension));
    return true;
  }

  Workspace& ws_;
  const EncodeOptions& options_;
  Report* report_;
  AccessorUses uses_;
};

}  // namespace

void encodeInPlace(Asset* asset, const EncodeOptions& options, Report* report) {
  decodeInPlace(asset, DecodeOptions{}, report);
  report->primitives.clear();
  Workspace ws(asset);
  Encoder encoder(ws, options, report);
  const bool any = encoder.run();
  ws.finish();
  const char* name = options.codec == Codec::kWavemesh ? kExtensionName : kDracoExtensionName;
  if (any) {
    setExtensionListed(asset->json, "extensionsUsed", name, true);
    if (!options.fallback) setExtensionListed(asset->json, "extensionsRequired", name, true);
  }
}

}  // namespace detail

Status encodeAsset(Asset* asset, const EncodeOptions& options, Report* report) {
  if (options.position_bits < 8 || options.position_bits > 24)
    return Status::Error("INVALID_ARGUMENT", "", "position bits must be in 8..24, not " + std::to_string(options.position_bits));
  if (options.draco_level < 0 || options.draco_level > 10)
    return Status::Error("INVALID_ARGUMENT", "", "the Draco level must be in 0..10");
  return detail::runOnCopy(&detail::encodeInPlace, asset, options, report);
}

}  // namespace gltf
}  // namespace wavemesh

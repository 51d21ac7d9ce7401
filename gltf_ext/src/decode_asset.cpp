// The decode pass: EXT_wavemesh_compression (at full resolution or at a coarse level) and
// KHR_draco_mesh_compression primitives expanded into plain accessors.
#include <algorithm>
#include <map>
#include <string>

#include "accessor_data.h"
#include "draco_bridge.h"
#include "passes.h"
#include "primitive_data.h"
#include "workspace.h"

namespace wavemesh {
namespace gltf {
namespace detail {
namespace {

using Storage = AccessorEditor::Storage;

bool hasExtension(const Json& p, const char* name) {
  return p.contains("extensions") && p["extensions"].is_object() && p["extensions"].contains(name);
}

class Decoder {
 public:
  Decoder(Workspace& ws, const DecodeOptions& options, Report* report)
      : ws_(ws), options_(options), report_(report), uses_(ws.json()) {}

  void run() {
    for (const std::vector<PrimitiveRef>& group : groupPrimitives(ws_.json())) {
      const Json& p = primitiveJson(ws_.json(), group[0]);
      const bool wavemesh = hasExtension(p, kExtensionName), draco = hasExtension(p, kDracoExtensionName);
      if (wavemesh && draco)
        fail("UNSUPPORTED_FEATURE", group[0].pointer, "a primitive with both EXT_wavemesh_compression and KHR_draco_mesh_compression");
      PrimitiveReport r;
      r.action = "uncompressed";
      if (wavemesh) decodeWavemesh(group, &r);
      if (draco) decodeDraco(group, &r);
      for (const PrimitiveRef& ref : group) {
        r.mesh = static_cast<int>(ref.mesh);
        r.primitive = static_cast<int>(ref.primitive);
        report_->primitives.push_back(r);
      }
    }
    sortByPrimitive(&report_->primitives);
  }

 private:
  const Json& extensionOf(const PrimitiveRef& ref, const char* name, const std::string& ptr, size_t* view) {
    const Json& e = primitiveJson(ws_.json(), ref)["extensions"][name];
    if (!e.is_object()) fail("PRIMITIVE_INVALID", ptr, "the extension must be an object");
    *view = static_cast<size_t>(requiredIndex(e, "bufferView", ws_.viewCount(), ptr, "PRIMITIVE_INVALID"));
    if (!e.contains("attributes") || !e["attributes"].is_object())
      fail("PRIMITIVE_INVALID", ptr, "'attributes' must be an object");
    return e;
  }

  size_t positionAccessor(const PrimitiveRef& ref) {
    const Json& p = primitiveJson(ws_.json(), ref);
    if (!p["attributes"].contains("POSITION")) fail("PRIMITIVE_INVALID", ref.pointer, "a compressed primitive needs POSITION");
    return static_cast<size_t>(optionalIndex(p["attributes"], "POSITION", arrayOrEmpty(ws_.json(), "accessors").size(),
                                             ref.pointer + "/attributes", "PRIMITIVE_INVALID"));
  }

  void finishPrimitive(const std::vector<PrimitiveRef>& group, const Json& attributes, const Json& targets, size_t indices,
                       const char* extension) {
    for (const PrimitiveRef& ref : group) {
      Json& p = primitiveJson(ws_.json(), ref);
      p["attributes"] = attributes;
      if (!targets.is_null()) p["targets"] = targets;
      p["indices"] = indices;
      if (p.contains("mode")) p["mode"] = kModeTriangles;
      p["extensions"].erase(extension);
      if (p["extensions"].empty()) p.erase("extensions");
    }
  }

  // The stream id of every semantic the extension maps (`map`: its "attributes" object, or
  // one of its "targets"), checked against the stream's attributes.
  std::map<std::string, const wavemesh::VertexAttribute*> streamAttributes(const Json& map, const std::string& ptr,
                                                                           const wavemesh::DecodedMesh& mesh, bool target) {
    std::map<std::string, const wavemesh::VertexAttribute*> out;
    if (!map.is_object()) fail("PRIMITIVE_INVALID", ptr, "must be an object of stream ids");
    for (auto& [semantic, id] : map.items()) {
      if (!id.is_number_integer() || id.get<int64_t>() < 0)
        fail("PRIMITIVE_INVALID", ptr + "/" + semantic, "a stream id must be a non-negative integer");
      const int64_t value = id.get<int64_t>();
      if (!target && semantic == "POSITION") {
        if (value != 0) fail("PRIMITIVE_INVALID", ptr + "/POSITION", "POSITION must be stream id 0");
        continue;
      }
      const wavemesh::VertexAttribute* found = nullptr;
      for (const wavemesh::VertexAttribute& a : mesh.mesh.attributes)
        if (a.id == value) found = &a;
      if (!found) fail("STREAM_INVALID", ptr + "/" + semantic, "the stream has no attribute " + std::to_string(value));
      out[semantic] = found;
    }
    return out;
  }

  // An accessor's format for a stream attribute, which must agree with the accessor's.
  ElementFormat formatOf(const wavemesh::VertexAttribute& a, size_t accessor, const std::string& ptr) {
    ElementFormat f = elementFormat(ws_.json()["accessors"][accessor], pointerOf("accessors", accessor));
    if (f.component_type != a.component_type || f.components != a.components || f.normalized != a.normalized)
      fail("STREAM_INVALID", ptr, "the stream attribute " + std::to_string(a.id) + " does not have the accessor's type");
    return f;
  }

  void decodeWavemesh(const std::vector<PrimitiveRef>& group, PrimitiveReport* r) {
    const PrimitiveRef& ref = group[0];
    const std::string ptr = ref.pointer + "/extensions/" + kExtensionName;
    size_t view = 0;
    const Json& e = extensionOf(ref, kExtensionName, ptr, &view);
    const std::vector<uint8_t>& stream = ws_.viewBytes(view);
    wavemesh::StreamInfo info;
    wavemesh::Status s = wavemesh::readInfo(stream.data(), stream.size(), &info);
    if (!s.ok()) fail("STREAM_INVALID", ptr, "not a Wavemesh stream: " + statusText(s));
    if (e.contains("levels")) {
      uint64_t sum = 0;
      if (!e["levels"].is_array()) fail("PRIMITIVE_INVALID", ptr + "/levels", "'levels' must be an array");
      for (const Json& l : e["levels"]) sum += integerOr(l, "byteLength", 0);
      if (e["levels"].size() != info.levels.size() || sum != stream.size())
        fail("STREAM_INVALID", ptr + "/levels", "the level index does not match the stream (" +
                                                    std::to_string(e["levels"].size()) + " levels, " + std::to_string(sum) +
                                                    " bytes; the stream has " + std::to_string(info.levels.size()) +
                                                    " levels, " + std::to_string(stream.size()) + " bytes)");
    }
    const int last = static_cast<int>(info.levels.size()) - 1;
    int level = last;
    if (options_.level >= 0) {
      level = std::min(options_.level, last);
      if (options_.level > last)
        report_->warnings.push_back(Issue{"LEVEL_CLAMPED", ref.pointer,
                                          "has levels 0.." + std::to_string(last) + "; decoded in full"});
    }
    wavemesh::DecodedMesh mesh;
    s = wavemesh::decode(stream.data(), stream.size(), &mesh, level);
    if (!s.ok()) fail("STREAM_INVALID", ptr, "level " + std::to_string(level) + " does not decode: " + statusText(s));
    const size_t position = positionAccessor(ref);
    const Json& p = primitiveJson(ws_.json(), ref);
    checkVertexCounts(ws_.json(), p, info.vertices, ref.pointer);

    const auto inStream = streamAttributes(e["attributes"], ptr + "/attributes", mesh, false);
    const Json noTargets = Json::array();
    const Json& targetMaps = e.contains("targets") ? e["targets"] : noTargets;
    if (!targetMaps.is_array() || (targetMaps.size() > 0 && (!p.contains("targets") || p["targets"].size() != targetMaps.size())))
      fail("PRIMITIVE_INVALID", ptr + "/targets", "must be an array with one object per morph target of the primitive");
    // An attribute outside the stream is in the full level's vertex order; a level's vertices
    // are the first ones of the full level.
    std::vector<uint32_t> prefix(mesh.mesh.vertexCount());
    for (uint32_t i = 0; i < prefix.size(); ++i) prefix[i] = i;
    const bool coarse = level < last;

    AccessorEditor editor(ws_, uses_, group);
    auto expand = [&](const std::map<std::string, const wavemesh::VertexAttribute*>& mapped, const std::string& semantic,
                      const Json& index, const std::string& where, bool bounds) -> Json {
      auto it = mapped.find(semantic);
      if (it == mapped.end()) return coarse ? Json(editor.gatherVertexAttribute(index.get<size_t>(), prefix)) : index;
      const size_t accessor = index.get<size_t>();
      const ElementFormat f = formatOf(*it->second, accessor, where);
      const size_t out = editor.own(accessor, semantic);
      editor.setData(out, it->second->data, f, Storage::kMain, kArrayBuffer, bounds);
      return out;
    };
    Json attributes = Json::object();
    for (auto& [semantic, index] : p["attributes"].items()) {
      if (semantic == "POSITION") continue;
      attributes[semantic] = expand(inStream, semantic, index, ref.pointer + "/attributes/" + semantic, false);
    }
    Json targets;
    if (p.contains("targets")) {
      targets = Json::array();
      for (size_t t = 0; t < p["targets"].size(); ++t) {
        const auto mapped = t < targetMaps.size() ? streamAttributes(targetMaps[t], ptr + "/targets/" + std::to_string(t), mesh, true)
                                                  : std::map<std::string, const wavemesh::VertexAttribute*>();
        Json out = Json::object();
        for (auto& [semantic, index] : p["targets"][t].items())
          out[semantic] = expand(mapped, semantic, index, ref.pointer + "/targets/" + std::to_string(t), semantic == "POSITION");
        targets.push_back(std::move(out));
      }
    }
    const size_t newPosition = editor.own(position, "POSITION");
    editor.setData(newPosition, floatBytes(mesh.mesh.positions), floatVec3Format(), Storage::kMain, kArrayBuffer, true);
    Json ordered = Json::object();  // the attributes in their original order
    for (auto& [semantic, index] : p["attributes"].items())
      ordered[semantic] = semantic == "POSITION" ? Json(newPosition) : attributes[semantic];
    const size_t indices = editor.writeIndices(mesh.mesh.indices, mesh.mesh.vertexCount(), Storage::kMain);
    r->action = "wavemesh";
    r->vertices = static_cast<uint32_t>(mesh.mesh.vertexCount());
    r->triangles = static_cast<uint32_t>(mesh.mesh.triangleCount());
    r->bytes = stream.size();
    r->levels = last + 1;
    finishPrimitive(group, ordered, targets, indices, kExtensionName);
  }

  void decodeDraco(const std::vector<PrimitiveRef>& group, PrimitiveReport* r) {
    const PrimitiveRef& ref = group[0];
    const std::string ptr = ref.pointer + "/extensions/" + kDracoExtensionName;
    size_t view = 0;
    const Json& e = extensionOf(ref, kDracoExtensionName, ptr, &view);
    const Json& p = primitiveJson(ws_.json(), ref);
    std::vector<std::string> semantics;
    std::vector<DracoOutput> outputs;
    for (auto& [semantic, index] : p["attributes"].items()) {
      if (!e["attributes"].contains(semantic)) continue;
      const Json& id = e["attributes"][semantic];
      if (!id.is_number_integer() || id.get<int64_t>() < 0)
        fail("PRIMITIVE_INVALID", ptr + "/attributes/" + semantic, "a Draco attribute id must be a non-negative integer");
      if (!index.is_number_integer() || index.get<int64_t>() < 0 ||
          static_cast<size_t>(index.get<int64_t>()) >= arrayOrEmpty(ws_.json(), "accessors").size())
        fail("PRIMITIVE_INVALID", ref.pointer + "/attributes/" + semantic, "not an accessor index");
      const size_t a = index.get<size_t>();
      semantics.push_back(semantic);
      outputs.push_back({static_cast<uint32_t>(id.get<int64_t>()),
                         elementFormat(ws_.json()["accessors"][a], pointerOf("accessors", a)), {}});
    }
    const std::vector<uint8_t>& stream = ws_.viewBytes(view);
    size_t points = 0;
    std::vector<uint32_t> faces;
    std::string why;
    if (!dracoDecode(stream.data(), stream.size(), &outputs, &points, &faces, &why)) fail("STREAM_INVALID", ptr, why);
    AccessorEditor editor(ws_, uses_, group);
    Json attributes = p["attributes"];
    for (size_t i = 0; i < semantics.size(); ++i) {
      const size_t index = editor.own(p["attributes"][semantics[i]].get<size_t>(), semantics[i]);
      editor.setData(index, outputs[i].dense, outputs[i].format, Storage::kMain, kArrayBuffer, semantics[i] == "POSITION");
      attributes[semantics[i]] = index;
    }
    const size_t indices = editor.writeIndices(faces, points, Storage::kMain);
    r->action = "draco";
    r->vertices = static_cast<uint32_t>(points);
    r->triangles = static_cast<uint32_t>(faces.size() / 3);
    r->bytes = stream.size();
    finishPrimitive(group, attributes, Json(), indices, kDracoExtensionName);
  }

  Workspace& ws_;
  const DecodeOptions& options_;
  Report* report_;
  AccessorUses uses_;
};

}  // namespace

void decodeInPlace(Asset* asset, const DecodeOptions& options, Report* report) {
  bool compressed = false;
  for (const PrimitiveRef& ref : listPrimitives(asset->json)) {
    const Json& p = primitiveJson(asset->json, ref);
    compressed = compressed || hasExtension(p, kExtensionName) || hasExtension(p, kDracoExtensionName);
  }
  if (!compressed) {  // nothing to do: the asset stays exactly as it is
    Workspace check(asset);
    for (const PrimitiveRef& ref : listPrimitives(asset->json)) {
      PrimitiveReport r;
      r.mesh = static_cast<int>(ref.mesh);
      r.primitive = static_cast<int>(ref.primitive);
      r.action = "uncompressed";
      report->primitives.push_back(r);
    }
    return;
  }
  Workspace ws(asset);
  Decoder decoder(ws, options, report);
  decoder.run();
  ws.finish();
  for (const char* name : {kExtensionName, kDracoExtensionName}) {
    bool used = false;
    for (const PrimitiveRef& ref : listPrimitives(asset->json))
      used = used || hasExtension(primitiveJson(asset->json, ref), name);
    if (!used) {
      setExtensionListed(asset->json, "extensionsUsed", name, false);
      setExtensionListed(asset->json, "extensionsRequired", name, false);
    }
  }
}

}  // namespace detail

Status decodeAsset(Asset* asset, const DecodeOptions& options, Report* report) {
  return detail::runOnCopy(&detail::decodeInPlace, asset, options, report);
}

}  // namespace gltf
}  // namespace wavemesh

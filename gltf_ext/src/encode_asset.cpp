// The encode pass: every triangle primitive group compressed once, with Wavemesh (positions
// and triangles in the stream, other attributes reordered to the decoded vertex order) or
// with Draco (every attribute in the stream).
#include <algorithm>
#include <cmath>
#include <cstring>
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

class Encoder {
 public:
  Encoder(Workspace& ws, const EncodeOptions& options, Report* report)
      : ws_(ws), options_(options), report_(report), uses_(ws.json()) {}

  // Returns whether any primitive was compressed.
  bool run() {
    bool any = false;
    const std::vector<std::vector<PrimitiveRef>> groups = groupPrimitives(ws_.json());
    std::vector<double> weights;  // for options_.progress: the work of each group
    double total = 0;
    for (const std::vector<PrimitiveRef>& group : groups) {
      const Json& p = primitiveJson(ws_.json(), group[0]);
      weights.push_back(primitiveMode(p, group[0].pointer) >= kModeTriangles ? std::max(primitiveWeight(p), 1.0) : 0.0);
      total += weights.back();
    }
    for (size_t g = 0; g < groups.size(); ++g) {
      const std::vector<PrimitiveRef>& group = groups[g];
      progressWeight_ = total > 0 ? weights[g] / total : 0.0;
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
      progressDone_ += progressWeight_;
      if (options_.progress) options_.progress(progressDone_);
    }
    sortByPrimitive(&report_->primitives);
    return any;
  }

 private:
  // The count of the primitive's indices accessor, else of its POSITION accessor; 0 if unknown.
  // (The work of a group; a triangle group counts at least 1 so that the fractions reach 1.)
  double primitiveWeight(const Json& p) const {
    const Json& accessors = arrayOrEmpty(ws_.json(), "accessors");
    auto count = [&](const Json& index) {
      if (!index.is_number_integer() || index.get<int64_t>() < 0 || index.get<uint64_t>() >= accessors.size()) return 0.0;
      const Json& a = accessors[index.get<size_t>()];
      return a.is_object() && a.contains("count") && a["count"].is_number() ? a["count"].get<double>() : 0.0;
    };
    if (p.contains("indices")) return count(p["indices"]);
    if (p.contains("attributes") && p["attributes"].is_object() && p["attributes"].contains("POSITION"))
      return count(p["attributes"]["POSITION"]);
    return 0.0;
  }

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
    const Json& p = primitiveJson(ws_.json(), ref);
    wavemesh::Mesh mesh;
    mesh.positions = positions;
    mesh.indices = triangles;
    // Every other attribute and morph target becomes a stream attribute (ids from 1; an
    // accessor used twice is coded once). The formats are kept for the accessors written back.
    std::map<size_t, uint32_t> idOfAccessor;
    std::vector<ElementFormat> formats;
    size_t weightSets = 0;
    for (auto& [semantic, index] : p["attributes"].items()) weightSets += semantic.compare(0, 8, "WEIGHTS_") == 0;
    auto add = [&](const std::string& semantic, size_t accessor, bool target) -> bool {
      if (idOfAccessor.count(accessor)) return true;
      ElementFormat f;
      std::vector<uint8_t> dense = readElements(ws_, accessor, &f);
      if (f.components > 4 || f.padded) {
        *why = semantic + " is a " + f.type + " accessor; the stream holds SCALAR and VEC2..4 attributes";
        return false;
      }
      wavemesh::VertexAttribute a;
      a.id = static_cast<uint32_t>(mesh.attributes.size() + 1);
      a.component_type = static_cast<uint16_t>(f.component_type);
      a.components = static_cast<uint8_t>(f.components);
      a.normalized = f.normalized;
      chooseQuantization(semantic, target, f, weightSets, &a);
      a.data = std::move(dense);
      idOfAccessor[accessor] = a.id;
      formats.push_back(f);
      mesh.attributes.push_back(std::move(a));
      return true;
    };
    for (auto& [semantic, index] : p["attributes"].items())
      if (semantic != "POSITION" && !add(semantic, index.get<size_t>(), false)) return false;
    if (p.contains("targets"))
      for (const Json& target : p["targets"])
        for (auto& [semantic, index] : target.items())
          if (!add(semantic, index.get<size_t>(), true)) return false;

    wavemesh::EncodeOptions eo;
    eo.position_bits = options_.position_bits;
    eo.weld = true;
    if (options_.progress)
      eo.progress = [this](double f) { options_.progress(progressDone_ + progressWeight_ * std::min(std::max(f, 0.0), 1.0)); };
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

    // The accessors describe the decoded mesh: with fallback they hold it, else they have
    // no bufferView (count, type, component type and bounds only).
    AccessorEditor editor(ws_, uses_, group);
    const Storage storage = options_.fallback ? Storage::kFallback : Storage::kNone;
    std::map<uint32_t, size_t> written;  // stream id -> accessor written
    auto writeAttribute = [&](size_t accessor, const std::string& semantic, bool bounds) {
      const uint32_t id = idOfAccessor.at(accessor);
      auto done = written.find(id);
      if (done != written.end()) return done->second;
      const size_t index = editor.own(accessor, semantic);
      editor.setData(index, decoded.mesh.attributes[id - 1].data, formats[id - 1], storage, kArrayBuffer, bounds);
      written[id] = index;
      return index;
    };
    Json attributes = Json::object(), map = Json::object();
    for (auto& [semantic, index] : p["attributes"].items()) {
      if (semantic == "POSITION") {
        const size_t position = editor.own(positionAccessor, "POSITION");
        editor.setData(position, floatBytes(decoded.mesh.positions), floatVec3Format(), storage, kArrayBuffer, true);
        attributes[semantic] = position;
        map[semantic] = 0;
      } else {
        attributes[semantic] = writeAttribute(index.get<size_t>(), semantic, false);
        map[semantic] = idOfAccessor.at(index.get<size_t>());
      }
    }
    Json targets, targetMap;
    if (p.contains("targets")) {
      targets = Json::array();
      targetMap = Json::array();
      for (const Json& target : p["targets"]) {
        Json t = Json::object(), m = Json::object();
        for (auto& [semantic, index] : target.items()) {
          t[semantic] = writeAttribute(index.get<size_t>(), "", semantic == "POSITION");
          m[semantic] = idOfAccessor.at(index.get<size_t>());
        }
        targets.push_back(std::move(t));
        targetMap.push_back(std::move(m));
      }
    }
    const size_t indices = editor.writeIndices(decoded.mesh.indices, decoded.mesh.vertexCount(), storage);
    Json levels = Json::array();
    for (const wavemesh::LevelInfo& l : info.levels)
      levels.push_back(Json{{"byteLength", l.bytes}, {"vertices", l.vertices}, {"triangles", l.triangles}});
    Json extension = {{"bufferView", ws_.addView(std::move(stream), 0, 0, false)}, {"attributes", std::move(map)}};
    if (!targetMap.is_null()) extension["targets"] = std::move(targetMap);
    extension["levels"] = std::move(levels);
    r->action = "wavemesh";
    r->vertices = info.vertices;
    r->triangles = info.triangles;
    r->bytes = info.bytes;
    r->levels = static_cast<int>(info.levels.size());
    apply(group, attributes, targets, indices, kExtensionName, std::move(extension));
    return true;
  }

  // How the stream stores one glTF attribute (spec/EXT_wavemesh_compression, "Quantization"):
  // integers exactly; float normals and tangents in octahedral coordinates, skin weights on
  // a grid that keeps their sum, everything else (morph target displacements included) on a
  // grid over its bounding box, at the options' bits for the semantic (0: exactly; morph
  // target POSITION displacements take generic_bits).
  void chooseQuantization(const std::string& semantic, bool target, const ElementFormat& f, size_t weightSets,
                          wavemesh::VertexAttribute* a) const {
    using Q = wavemesh::AttributeQuantization;
    a->quantization = Q::kExact;
    a->bits = 0;
    if (f.component_type != kFloat) return;
    auto starts = [&semantic](const char* prefix) { return semantic.compare(0, std::strlen(prefix), prefix) == 0; };
    int bits = options_.generic_bits;
    Q q = Q::kGrid;
    if (target) {  // displacements, on a grid of their own
      bits = semantic == "NORMAL" || semantic == "TANGENT" ? options_.normal_bits
             : starts("TEXCOORD_")                         ? options_.texcoord_bits
             : starts("COLOR_")                            ? options_.color_bits
                                                           : options_.generic_bits;
    } else if ((semantic == "NORMAL" && f.components == 3) || (semantic == "TANGENT" && f.components == 4)) {
      bits = options_.normal_bits, q = Q::kOctahedral;
    } else if (starts("TEXCOORD_")) {
      bits = options_.texcoord_bits;
    } else if (starts("COLOR_")) {
      bits = options_.color_bits;
    } else if (starts("WEIGHTS_") && weightSets == 1 && f.components >= 2) {
      bits = std::min(options_.generic_bits, 16), q = Q::kWeights;
    }
    if (bits <= 0) return;
    if (q != Q::kGrid) bits = std::max(bits, 2);
    a->quantization = q;
    a->bits = static_cast<uint8_t>(bits);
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
    const DracoBits bits{options_.position_bits, options_.normal_bits, options_.texcoord_bits, options_.color_bits,
                         options_.generic_bits};
    if (!dracoEncode(n, triangles, inputs, bits, options_.draco_level, &stream, &ids, why)) return false;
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
  double progressDone_ = 0;    // fraction of the work in the groups already done
  double progressWeight_ = 0;  // fraction of the work in the current group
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
  if (options.normal_bits < 0 || options.normal_bits > 16 || options.normal_bits == 1)
    return Status::Error("INVALID_ARGUMENT", "", "normal bits must be 0 (exact) or 2..16, not " + std::to_string(options.normal_bits));
  for (const auto& [name, bits] : {std::pair<const char*, int>{"texcoord", options.texcoord_bits},
                                   {"color", options.color_bits}, {"generic", options.generic_bits}})
    if (bits < 0 || bits > 24)
      return Status::Error("INVALID_ARGUMENT", "", std::string(name) + " bits must be 0 (exact) or 1..24, not " + std::to_string(bits));
  return detail::runOnCopy(&detail::encodeInPlace, asset, options, report);
}

}  // namespace gltf
}  // namespace wavemesh

// The decode pass: EXT_wavemesh_compression (at full resolution or at a coarse level) and
// KHR_draco_mesh_compression primitives expanded into plain accessors.
#include <algorithm>
#include <exception>
#include <map>
#include <string>

#include "accessor_data.h"
#include "draco_bridge.h"
#include "parallel.h"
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

// What one group of primitives needs and gives; the decode pass runs in three steps as the
// encode pass does (encode_asset.cpp): the streams are found and checked in group order on
// the caller's thread, decoded side by side, and written back in group order on the
// caller's thread, a failure thrown again when the writing reaches its group.
struct Job {
  bool wavemesh = false, draco = false;
  std::exception_ptr error;            // thrown while reading or decoding; thrown again in order
  std::vector<Issue> warnings;         // pushed when the writing reaches the group
  const std::vector<uint8_t>* stream = nullptr;
  std::string pointer;                 // of the extension
  // Wavemesh
  wavemesh::StreamInfo info;
  int level = 0;
  wavemesh::DecodedMesh mesh;
  // Draco
  std::vector<std::string> semantics;
  std::vector<DracoOutput> outputs;
  DracoExpected expected;  // the accessors' counts, checked against the stream's
  size_t points = 0;
  std::vector<uint32_t> faces;
};

class Decoder {
 public:
  Decoder(Workspace& ws, const DecodeOptions& options, Report* report, const KeptPrimitives& keep)
      : ws_(ws), options_(options), report_(report), keep_(keep), uses_(ws.json()) {}

  void run() {
    const std::vector<std::vector<PrimitiveRef>> groups = groupPrimitives(ws_.json());
    std::vector<Job> jobs(groups.size());
    // 1. The streams, up to the first group that fails.
    size_t reached = groups.size();
    std::vector<size_t> decoded;  // the groups to decode
    for (size_t g = 0; g < groups.size() && reached == groups.size(); ++g) {
      Job& job = jobs[g];
      if (keep_.count(groups[g][0].pointer)) continue;  // left compressed, as it is
      try {
        const Json& p = primitiveJson(ws_.json(), groups[g][0]);
        job.wavemesh = hasExtension(p, kExtensionName);
        job.draco = hasExtension(p, kDracoExtensionName);
        if (job.wavemesh && job.draco)
          fail("UNSUPPORTED_FEATURE", groups[g][0].pointer, "a primitive with both EXT_wavemesh_compression and KHR_draco_mesh_compression");
        if (job.wavemesh) readWavemesh(groups[g], &job);
        if (job.draco) readDraco(groups[g], &job);
      } catch (...) {
        job.error = std::current_exception();
        reached = g + 1;
      }
      if (!job.error && (job.wavemesh || job.draco)) decoded.push_back(g);
    }
    // 2. The decoding, the largest streams first.
    std::stable_sort(decoded.begin(), decoded.end(),
                     [&](size_t a, size_t b) { return jobs[a].stream->size() > jobs[b].stream->size(); });
    runJobs(decoded, resolveThreads(options_.threads), [&](size_t g) {
      try {
        if (jobs[g].wavemesh) decodeWavemesh(&jobs[g]);
        if (jobs[g].draco) decodeDraco(&jobs[g]);
      } catch (...) {
        jobs[g].error = std::current_exception();
      }
    });
    // 3. The accessors, in group order.
    for (size_t g = 0; g < reached; ++g) {
      const std::vector<PrimitiveRef>& group = groups[g];
      Job& job = jobs[g];
      report_->warnings.insert(report_->warnings.end(), job.warnings.begin(), job.warnings.end());
      if (job.error) std::rethrow_exception(job.error);
      PrimitiveReport r;
      r.action = "uncompressed";
      if (job.wavemesh) writeWavemesh(group, &job, &r);
      if (job.draco) writeDraco(group, &job, &r);
      job = Job();  // its memory back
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

  // Wavemesh, step 1: the stream and its level index, and the level to decode.
  void readWavemesh(const std::vector<PrimitiveRef>& group, Job* job) {
    const PrimitiveRef& ref = group[0];
    const std::string ptr = ref.pointer + "/extensions/" + kExtensionName;
    job->pointer = ptr;
    size_t view = 0;
    const Json& e = extensionOf(ref, kExtensionName, ptr, &view);
    const std::vector<uint8_t>& stream = ws_.viewBytes(view);
    job->stream = &stream;
    wavemesh::StreamInfo& info = job->info;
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
    job->level = last;
    if (options_.level >= 0) {
      job->level = std::min(options_.level, last);
      if (options_.level > last)
        job->warnings.push_back(Issue{"LEVEL_CLAMPED", ref.pointer, "has levels 0.." + std::to_string(last) + "; decoded in full"});
    }
  }

  // Wavemesh, step 2 (on any thread).
  static void decodeWavemesh(Job* job) {
    const wavemesh::Status s = wavemesh::decode(job->stream->data(), job->stream->size(), &job->mesh, job->level);
    if (!s.ok()) fail("STREAM_INVALID", job->pointer, "level " + std::to_string(job->level) + " does not decode: " + statusText(s));
  }

  // Wavemesh, step 3.
  void writeWavemesh(const std::vector<PrimitiveRef>& group, Job* job, PrimitiveReport* r) {
    const PrimitiveRef& ref = group[0];
    const std::string& ptr = job->pointer;
    const Json& e = primitiveJson(ws_.json(), ref)["extensions"][kExtensionName];
    const wavemesh::StreamInfo& info = job->info;
    const int last = static_cast<int>(info.levels.size()) - 1;
    const int level = job->level;
    const wavemesh::DecodedMesh& mesh = job->mesh;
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
    r->bytes = job->stream->size();
    r->levels = last + 1;
    finishPrimitive(group, ordered, targets, indices, kExtensionName);
  }

  // Draco, step 1: the attributes the stream holds and their formats.
  void readDraco(const std::vector<PrimitiveRef>& group, Job* job) {
    const PrimitiveRef& ref = group[0];
    const std::string ptr = ref.pointer + "/extensions/" + kDracoExtensionName;
    job->pointer = ptr;
    size_t view = 0;
    const Json& e = extensionOf(ref, kDracoExtensionName, ptr, &view);
    const Json& p = primitiveJson(ws_.json(), ref);
    for (auto& [semantic, index] : p["attributes"].items()) {
      if (!e["attributes"].contains(semantic)) continue;
      const Json& id = e["attributes"][semantic];
      if (!id.is_number_integer() || id.get<int64_t>() < 0)
        fail("PRIMITIVE_INVALID", ptr + "/attributes/" + semantic, "a Draco attribute id must be a non-negative integer");
      if (!index.is_number_integer() || index.get<int64_t>() < 0 ||
          static_cast<size_t>(index.get<int64_t>()) >= arrayOrEmpty(ws_.json(), "accessors").size())
        fail("PRIMITIVE_INVALID", ref.pointer + "/attributes/" + semantic, "not an accessor index");
      const size_t a = index.get<size_t>();
      job->semantics.push_back(semantic);
      job->outputs.push_back({static_cast<uint32_t>(id.get<int64_t>()),
                              elementFormat(ws_.json()["accessors"][a], pointerOf("accessors", a)), {}});
    }
    // The counts the stream must decode to (the extension's spec: the accessors' counts), so
    // that a stream claiming other counts is refused from its header, before libdraco
    // allocates for them.
    if (p["attributes"].contains("POSITION")) {
      const uint64_t points = integerOr(ws_.json()["accessors"][positionAccessor(ref)], "count", 0);
      checkVertexCounts(ws_.json(), p, points, ref.pointer);
      job->expected.points = static_cast<int64_t>(std::min<uint64_t>(points, INT64_MAX));
    }
    if (p.contains("indices")) {
      const size_t indices = static_cast<size_t>(optionalIndex(p, "indices", arrayOrEmpty(ws_.json(), "accessors").size(),
                                                               ref.pointer, "PRIMITIVE_INVALID"));
      job->expected.indices = static_cast<int64_t>(std::min<uint64_t>(integerOr(ws_.json()["accessors"][indices], "count", 0), INT64_MAX));
    }
    job->stream = &ws_.viewBytes(view);
  }

  // Draco, step 2 (on any thread).
  static void decodeDraco(Job* job) {
    std::string why;
    if (!dracoDecode(job->stream->data(), job->stream->size(), &job->outputs, &job->points, &job->faces, &why, job->expected))
      fail("STREAM_INVALID", job->pointer, why);
  }

  // Draco, step 3.
  void writeDraco(const std::vector<PrimitiveRef>& group, Job* job, PrimitiveReport* r) {
    const Json& p = primitiveJson(ws_.json(), group[0]);
    const std::vector<std::string>& semantics = job->semantics;
    const std::vector<DracoOutput>& outputs = job->outputs;
    AccessorEditor editor(ws_, uses_, group);
    Json attributes = p["attributes"];
    for (size_t i = 0; i < semantics.size(); ++i) {
      const size_t index = editor.own(p["attributes"][semantics[i]].get<size_t>(), semantics[i]);
      editor.setData(index, outputs[i].dense, outputs[i].format, Storage::kMain, kArrayBuffer, semantics[i] == "POSITION");
      attributes[semantics[i]] = index;
    }
    const size_t indices = editor.writeIndices(job->faces, job->points, Storage::kMain);
    r->action = "draco";
    r->vertices = static_cast<uint32_t>(job->points);
    r->triangles = static_cast<uint32_t>(job->faces.size() / 3);
    r->bytes = job->stream->size();
    finishPrimitive(group, attributes, Json(), indices, kDracoExtensionName);
  }

  Workspace& ws_;
  const DecodeOptions& options_;
  Report* report_;
  const KeptPrimitives& keep_;
  AccessorUses uses_;
};

}  // namespace

void decodeInPlace(Asset* asset, const DecodeOptions& options, Report* report) {
  decodeInPlace(asset, options, report, KeptPrimitives());
}

void decodeInPlace(Asset* asset, const DecodeOptions& options, Report* report, const KeptPrimitives& keep) {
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
  Decoder decoder(ws, options, report, keep);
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
  if (options.threads < 0)
    return Status::Error("INVALID_ARGUMENT", "", "threads must be 0 (the machine's cores) or more, not " + std::to_string(options.threads));
  return detail::runOnCopy(&detail::decodeInPlace, asset, options, report);
}

}  // namespace gltf
}  // namespace wavemesh

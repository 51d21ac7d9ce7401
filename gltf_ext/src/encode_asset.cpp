// The encode pass: every triangle primitive group compressed once, with Wavemesh (positions
// and triangles in the stream, other attributes reordered to the decoded vertex order) or
// with Draco (every attribute in the stream).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <map>
#include <mutex>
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

// What one group of primitives needs and gives. The encode pass runs in three steps: every
// group's input is read from the asset (in group order, on the caller's thread: reading
// edits nothing), the codec runs on the groups side by side (each writes only its own job),
// then every group's output is written into the asset in group order, on the caller's
// thread (accessors and buffer views are created there, in the same order as with one
// thread). Whatever a group throws is kept with it and thrown again when the writing reaches
// it, so the failure reported is the first in group order, as when groups ran one by one.
struct Job {
  int mode = kModeTriangles;
  std::exception_ptr error;   // thrown while reading or coding; thrown again in order
  bool ready = false;         // read and coded; false: left uncompressed because of `why`
  std::string why;
  // Wavemesh and Draco input
  std::vector<float> positions;
  std::vector<uint32_t> triangles;
  size_t positionAccessor = 0;
  std::map<size_t, uint32_t> idOfAccessor;  // Wavemesh: accessor -> stream id
  std::vector<ElementFormat> formats;       // Wavemesh: per stream id - 1; Draco: per semantic
  wavemesh::Mesh mesh;                      // Wavemesh
  std::vector<std::string> semantics;       // Draco: the attributes in the primitive's order
  std::vector<std::vector<uint8_t>> values; // Draco: their dense values
  // Output
  std::vector<uint8_t> stream;
  wavemesh::StreamInfo info;
  wavemesh::DecodedMesh decoded;            // Wavemesh
  std::vector<uint32_t> ids;                // Draco: attribute ids in the stream
  std::vector<DracoOutput> outputs;         // Draco
  size_t points = 0;
  std::vector<uint32_t> faces;
};

class Encoder {
 public:
  Encoder(Workspace& ws, const EncodeOptions& options, Report* report, const KeptPrimitives& keep)
      : ws_(ws), options_(options), report_(report), keep_(keep), uses_(ws.json()) {}

  // Returns whether any primitive was compressed.
  bool run() {
    bool any = false;
    const std::vector<std::vector<PrimitiveRef>> groups = groupPrimitives(ws_.json());
    std::vector<Job> jobs(groups.size());
    weights_.assign(groups.size(), 0.0);
    double total = 0;
    for (size_t g = 0; g < groups.size(); ++g) {
      const Json& p = primitiveJson(ws_.json(), groups[g][0]);
      jobs[g].mode = primitiveMode(p, groups[g][0].pointer);
      weights_[g] = jobs[g].mode >= kModeTriangles ? std::max(primitiveWeight(p), 1.0) : 0.0;
      total += weights_[g];
    }
    for (double& w : weights_) w = total > 0 ? w / total : 0.0;

    // 1. Input, in group order, up to the first group that fails (the later ones are never
    // reached, as with one thread).
    size_t reached = groups.size();
    std::vector<size_t> coded;  // the groups the codec runs on
    for (size_t g = 0; g < groups.size() && reached == groups.size(); ++g) {
      Job& job = jobs[g];
      if (job.mode < kModeTriangles || keep_.count(groups[g][0].pointer)) continue;
      try {
        job.ready = options_.codec == Codec::kWavemesh ? readWavemesh(groups[g], &job) : readDraco(groups[g], &job);
      } catch (...) {
        job.error = std::current_exception();
        reached = g + 1;
      }
      if (job.ready) coded.push_back(g);
    }

    // 2. The codec, biggest groups first. With more threads than groups, each group's codec
    // gets a share of the rest (the Wavemesh encoder runs its three ways side by side).
    const int threads = resolveThreads(options_.threads);
    const int workers = static_cast<int>(std::min<size_t>(static_cast<size_t>(threads), std::max<size_t>(coded.size(), 1)));
    const int inner = std::max(1, threads / workers);
    std::stable_sort(coded.begin(), coded.end(), [&](size_t a, size_t b) { return weights_[a] > weights_[b]; });
    progressDone_.assign(jobs.size(), 1.0);  // a group left as it is counts as done
    for (size_t g : coded) progressDone_[g] = 0.0;
    runJobs(coded, workers, [&](size_t g) {
      Job& job = jobs[g];
      try {
        job.ready = options_.codec == Codec::kWavemesh ? codeWavemesh(g, inner, &job) : codeDraco(&job);
      } catch (...) {
        job.error = std::current_exception();
      }
      reportProgress(g, 1.0);
    });

    // 3. Output, in group order.
    for (size_t g = 0; g < reached; ++g) {
      const std::vector<PrimitiveRef>& group = groups[g];
      Job& job = jobs[g];
      if (job.error) std::rethrow_exception(job.error);
      const PrimitiveRef& first = group[0];
      PrimitiveReport r;
      r.mesh = static_cast<int>(first.mesh);
      r.primitive = static_cast<int>(first.primitive);
      const auto kept = keep_.find(first.pointer);
      if (job.mode < kModeTriangles) {
        r.action = job.mode == kModePoints ? "points" : "lines";
      } else if (kept != keep_.end()) {
        r.action = "kept";
        warn("PRIMITIVE_NOT_COMPRESSED", first.pointer, kept->second);
      } else if (job.ready) {
        if (options_.codec == Codec::kWavemesh) {
          writeWavemesh(group, &job, &r);
        } else {
          writeDraco(group, &job, &r);
        }
        any = true;
      } else {
        r.action = "uncompressed";
        warn("PRIMITIVE_NOT_COMPRESSED", first.pointer, job.why);
      }
      const int mode = job.mode;
      job = Job();  // its memory back
      for (size_t k = 0; k < group.size(); ++k) {
        PrimitiveReport copy = r;
        copy.mesh = static_cast<int>(group[k].mesh);
        copy.primitive = static_cast<int>(group[k].primitive);
        if (k > 0 && r.action != "uncompressed" && r.action != "kept" && mode >= kModeTriangles)
          copy.action = "same as " + first.pointer;
        report_->primitives.push_back(copy);
      }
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


  // Group g is `fraction` done: options_.progress gets the fraction of the whole work, one
  // call at a time (from whichever thread codes the group), never going back.
  void reportProgress(size_t g, double fraction) {
    if (!options_.progress) return;
    std::lock_guard<std::mutex> lock(progressMutex_);
    progressDone_[g] = std::max(progressDone_[g], std::min(std::max(fraction, 0.0), 1.0));
    double done = 0;
    for (size_t k = 0; k < weights_.size(); ++k) done += weights_[k] * progressDone_[k];
    options_.progress(done);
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

  // Wavemesh, step 1: the mesh and its attributes (every other attribute and morph target
  // becomes a stream attribute, ids from 1; an accessor used twice is coded once; the
  // formats are kept for the accessors written back).
  bool readWavemesh(const std::vector<PrimitiveRef>& group, Job* job) {
    const PrimitiveRef& ref = group[0];
    if (!readGeometry(ref, &job->positions, &job->triangles, &job->positionAccessor, &job->why)) return false;
    const Json& p = primitiveJson(ws_.json(), ref);
    wavemesh::Mesh& mesh = job->mesh;
    mesh.positions = std::move(job->positions);
    mesh.indices = std::move(job->triangles);
    std::map<size_t, uint32_t>& idOfAccessor = job->idOfAccessor;
    std::vector<ElementFormat>& formats = job->formats;
    size_t weightSets = 0;
    for (auto& [semantic, index] : p["attributes"].items()) weightSets += semantic.compare(0, 8, "WEIGHTS_") == 0;
    auto add = [&](const std::string& semantic, size_t accessor, bool target) -> bool {
      if (idOfAccessor.count(accessor)) return true;
      ElementFormat f;
      std::vector<uint8_t> dense = readElements(ws_, accessor, &f);
      if (f.components > 4 || f.padded) {
        job->why = semantic + " is a " + f.type + " accessor; the stream holds SCALAR and VEC2..4 attributes";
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
    return true;
  }

  // Wavemesh, step 2 (on any thread, `threads` of its own): the stream, and the mesh it
  // decodes to.
  bool codeWavemesh(size_t g, int threads, Job* job) {
    wavemesh::EncodeOptions eo;
    eo.position_bits = options_.position_bits;
    eo.weld = true;
    eo.threads = threads;
    if (options_.progress) eo.progress = [this, g](double f) { reportProgress(g, f); };
    wavemesh::Status s = wavemesh::encode(job->mesh, eo, &job->stream, &job->info);
    job->mesh = wavemesh::Mesh();
    if (!s.ok()) {
      job->why = "the codec cannot encode it: " + statusText(s);
      return false;
    }
    s = wavemesh::decode(job->stream.data(), job->stream.size(), &job->decoded);
    if (!s.ok()) {
      job->why = "the stream just written does not decode (codec bug): " + statusText(s);
      return false;
    }
    return true;
  }

  // Wavemesh, step 3: the accessors describe the decoded mesh: with fallback they hold it,
  // else they have no bufferView (count, type, component type and bounds only).
  void writeWavemesh(const std::vector<PrimitiveRef>& group, Job* job, PrimitiveReport* r) {
    const PrimitiveRef& ref = group[0];
    const Json& p = primitiveJson(ws_.json(), ref);
    const std::map<size_t, uint32_t>& idOfAccessor = job->idOfAccessor;
    const std::vector<ElementFormat>& formats = job->formats;
    const wavemesh::DecodedMesh& decoded = job->decoded;
    const wavemesh::StreamInfo& info = job->info;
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
        const size_t position = editor.own(job->positionAccessor, "POSITION");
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
    Json extension = {{"bufferView", ws_.addView(std::move(job->stream), 0, 0, false)}, {"attributes", std::move(map)}};
    if (!targetMap.is_null()) extension["targets"] = std::move(targetMap);
    extension["levels"] = std::move(levels);
    r->action = "wavemesh";
    r->vertices = info.vertices;
    r->triangles = info.triangles;
    r->bytes = info.bytes;
    r->levels = static_cast<int>(info.levels.size());
    apply(group, attributes, targets, indices, kExtensionName, std::move(extension));
  }

  // Draco, step 1: positions, triangles and every attribute in the primitive's order.
  bool readDraco(const std::vector<PrimitiveRef>& group, Job* job) {
    const PrimitiveRef& ref = group[0];
    const Json& p = primitiveJson(ws_.json(), ref);
    if (p.contains("targets")) {
      job->why = "KHR_draco_mesh_compression cannot hold morph targets";
      return false;
    }
    if (!readGeometry(ref, &job->positions, &job->triangles, &job->positionAccessor, &job->why)) return false;
    for (float x : job->positions) {
      if (!std::isfinite(x)) {
        job->why = "POSITION has a coordinate that is not finite";
        return false;
      }
    }
    for (auto& [semantic, index] : p["attributes"].items()) {
      job->semantics.push_back(semantic);
      if (semantic == "POSITION") {
        job->values.push_back(floatBytes(job->positions));
        job->formats.push_back(floatVec3Format());
      } else {
        ElementFormat f;
        job->values.push_back(readElements(ws_, index.get<size_t>(), &f));
        job->formats.push_back(f);
      }
    }
    return true;
  }

  // Draco, step 2 (on any thread): the stream, and what it decodes to.
  bool codeDraco(Job* job) {
    const size_t n = job->positions.size() / 3;
    std::vector<DracoInput> inputs;
    for (size_t i = 0; i < job->semantics.size(); ++i) inputs.push_back({job->semantics[i], &job->values[i], job->formats[i]});
    const DracoBits bits{options_.position_bits, options_.normal_bits, options_.texcoord_bits, options_.color_bits,
                         options_.generic_bits};
    if (!dracoEncode(n, job->triangles, inputs, bits, options_.draco_level, &job->stream, &job->ids, &job->why)) return false;
    job->values.clear();
    for (size_t i = 0; i < job->semantics.size(); ++i) job->outputs.push_back({job->ids[i], job->formats[i], {}});
    if (!dracoDecode(job->stream.data(), job->stream.size(), &job->outputs, &job->points, &job->faces, &job->why)) {
      job->why = "the Draco stream just written does not decode: " + job->why;
      return false;
    }
    return true;
  }

  // Draco, step 3.
  void writeDraco(const std::vector<PrimitiveRef>& group, Job* job, PrimitiveReport* r) {
    const Json& p = primitiveJson(ws_.json(), group[0]);
    AccessorEditor editor(ws_, uses_, group);
    const Storage storage = options_.fallback ? Storage::kFallback : Storage::kNone;
    Json attributes = Json::object(), map = Json::object();
    for (size_t i = 0; i < job->semantics.size(); ++i) {
      const std::string& semantic = job->semantics[i];
      const size_t original = p["attributes"][semantic].get<size_t>();
      const size_t index = editor.own(original, semantic);
      editor.setData(index, job->outputs[i].dense, job->formats[i], storage, kArrayBuffer, semantic == "POSITION");
      attributes[semantic] = index;
      map[semantic] = job->ids[i];
    }
    const size_t indices = editor.writeIndices(job->faces, job->points, storage);
    r->action = "draco";
    r->vertices = static_cast<uint32_t>(job->points);
    r->triangles = static_cast<uint32_t>(job->faces.size() / 3);
    r->bytes = job->stream.size();
    Json extension = {{"bufferView", ws_.addView(std::move(job->stream), 0, 0, false)}, {"attributes", std::move(map)}};
    apply(group, attributes, Json(), indices, kDracoExtensionName, std::move(extension));
  }

  Workspace& ws_;
  const EncodeOptions& options_;
  Report* report_;
  const KeptPrimitives& keep_;
  AccessorUses uses_;
  // Progress: each group's share of the work, and the fraction of it done.
  std::vector<double> weights_, progressDone_;
  std::mutex progressMutex_;
};

// The bytes of the KHR_draco_mesh_compression stream of every primitive that has one, by
// the primitive's JSON pointer.
std::map<std::string, uint64_t> dracoStreamBytes(const Json& json) {
  std::map<std::string, uint64_t> out;
  const Json& views = arrayOrEmpty(json, "bufferViews");
  for (const PrimitiveRef& ref : listPrimitives(json)) {
    const Json& p = primitiveJson(json, ref);
    if (!p.contains("extensions") || !p["extensions"].is_object() || !p["extensions"].contains(kDracoExtensionName)) continue;
    const Json& e = p["extensions"][kDracoExtensionName];
    auto count = [](const Json& j, const char* key) {  // a non-negative integer member, else -1
      return j.is_object() && j.contains(key) && j[key].is_number_integer() && j[key].get<int64_t>() >= 0 ? j[key].get<int64_t>() : -1;
    };
    const int64_t view = count(e, "bufferView");
    if (view >= 0 && static_cast<uint64_t>(view) < views.size() && count(views[view], "byteLength") >= 0)
      out[ref.pointer] = static_cast<uint64_t>(count(views[view], "byteLength"));
  }
  return out;
}

void encodeOnce(Asset* asset, const EncodeOptions& options, Report* report, const KeptPrimitives& keep) {
  DecodeOptions decodeOptions;
  decodeOptions.threads = options.threads;
  decodeInPlace(asset, decodeOptions, report, keep);
  report->primitives.clear();
  Workspace ws(asset);
  Encoder encoder(ws, options, report, keep);
  const bool any = encoder.run();
  ws.finish();
  const char* name = options.codec == Codec::kWavemesh ? kExtensionName : kDracoExtensionName;
  if (any) {
    setExtensionListed(asset->json, "extensionsUsed", name, true);
    if (!options.fallback) setExtensionListed(asset->json, "extensionsRequired", name, true);
  }
}

}  // namespace

// With keep_smaller_draco, a primitive that came in as KHR_draco_mesh_compression and whose
// Wavemesh stream is no smaller than its Draco stream is kept as it came: the asset is
// encoded once, and again from the input with those primitives left alone. So a Draco asset
// never comes out larger than it went in; the primitives kept are not progressive.
void encodeInPlace(Asset* asset, const EncodeOptions& options, Report* report) {
  const std::map<std::string, uint64_t> draco =
      options.codec == Codec::kWavemesh && options.keep_smaller_draco ? dracoStreamBytes(asset->json) : std::map<std::string, uint64_t>();
  if (draco.empty()) return encodeOnce(asset, options, report, KeptPrimitives());
  const Asset input = *asset;
  encodeOnce(asset, options, report, KeptPrimitives());
  KeptPrimitives keep;
  for (const PrimitiveReport& r : report->primitives) {
    const std::string pointer = "/meshes/" + std::to_string(r.mesh) + "/primitives/" + std::to_string(r.primitive);
    const auto d = draco.find(pointer);
    if (r.action == "wavemesh" && d != draco.end() && r.bytes >= d->second)
      keep[pointer] = "kept as it came, with KHR_draco_mesh_compression: its Draco stream is " + std::to_string(d->second) +
                      " bytes, the Wavemesh stream would be " + std::to_string(r.bytes) + " (not progressive; --replace-draco re-encodes it)";
  }
  if (keep.empty()) return;
  *asset = input;
  *report = Report();
  encodeOnce(asset, options, report, keep);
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
  if (options.threads < 0)
    return Status::Error("INVALID_ARGUMENT", "", "threads must be 0 (the machine's cores) or more, not " + std::to_string(options.threads));
  return detail::runOnCopy(&detail::encodeInPlace, asset, options, report);
}

}  // namespace gltf
}  // namespace wavemesh

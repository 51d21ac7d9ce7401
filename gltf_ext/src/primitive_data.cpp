#include "primitive_data.h"

#include <algorithm>
#include <numeric>

namespace wavemesh {
namespace gltf {
namespace detail {

std::vector<PrimitiveRef> listPrimitives(const Json& root) {
  std::vector<PrimitiveRef> out;
  const Json& meshes = arrayOrEmpty(root, "meshes");
  for (size_t m = 0; m < meshes.size(); ++m) {
    const std::string mp = pointerOf("meshes", m);
    if (!meshes[m].is_object() || !meshes[m].contains("primitives") || !meshes[m]["primitives"].is_array())
      fail("PRIMITIVE_INVALID", mp, "a mesh needs a 'primitives' array");
    const Json& primitives = meshes[m]["primitives"];
    for (size_t p = 0; p < primitives.size(); ++p) {
      const std::string ptr = primitivePointer(m, p);
      if (!primitives[p].is_object() || !primitives[p].contains("attributes") || !primitives[p]["attributes"].is_object())
        fail("PRIMITIVE_INVALID", ptr, "a primitive needs an 'attributes' object");
      out.push_back({m, p, ptr});
    }
  }
  return out;
}

int primitiveMode(const Json& primitive, const std::string& pointer) {
  auto it = primitive.find("mode");
  if (it == primitive.end()) return kModeTriangles;
  if (!it->is_number_integer() || it->get<int64_t>() < 0 || it->get<int64_t>() > 6)
    fail("PRIMITIVE_INVALID", pointer + "/mode", "'mode' must be an integer in 0..6");
  return static_cast<int>(it->get<int64_t>());
}

std::vector<std::vector<PrimitiveRef>> groupPrimitives(const Json& root) {
  std::vector<std::vector<PrimitiveRef>> groups;
  std::map<std::string, size_t> byKey;
  for (const PrimitiveRef& ref : listPrimitives(root)) {
    const Json& p = primitiveJson(root, ref);
    Json key = Json::object();
    key["attributes"] = p["attributes"];
    key["indices"] = p.contains("indices") ? p["indices"] : Json();
    key["mode"] = primitiveMode(p, ref.pointer);
    key["targets"] = p.contains("targets") ? p["targets"] : Json();
    for (const char* ext : {kExtensionName, kDracoExtensionName}) {
      if (p.contains("extensions") && p["extensions"].is_object() && p["extensions"].contains(ext))
        key[ext] = p["extensions"][ext];
    }
    const std::string text = key.dump();
    auto it = byKey.find(text);
    if (it == byKey.end()) {
      byKey.emplace(text, groups.size());
      groups.push_back({ref});
    } else {
      groups[it->second].push_back(ref);
    }
  }
  return groups;
}

std::vector<uint32_t> triangleList(const Workspace& ws, const Json& primitive, int mode, size_t vertices,
                                   const std::string& pointer) {
  std::vector<uint32_t> v;
  const size_t accessorCount = arrayOrEmpty(ws.json(), "accessors").size();
  const int64_t indices = optionalIndex(primitive, "indices", accessorCount, pointer, "PRIMITIVE_INVALID");
  if (indices >= 0) {
    v = readIndexValues(ws, static_cast<size_t>(indices), pointerOf("accessors", static_cast<size_t>(indices)));
  } else {
    v.resize(vertices);
    std::iota(v.begin(), v.end(), 0u);
  }
  for (size_t i = 0; i < v.size(); ++i) {
    if (v[i] >= vertices)
      fail("PRIMITIVE_INVALID", pointer, "index " + std::to_string(i) + " is " + std::to_string(v[i]) +
                                             ", but POSITION has " + std::to_string(vertices) + " vertices");
  }
  std::vector<uint32_t> out;
  if (mode == kModeTriangles) {
    if (v.size() % 3 != 0)
      fail("PRIMITIVE_INVALID", pointer, std::to_string(v.size()) + " indices do not make whole triangles");
    return v;
  }
  if (v.size() < 3) return out;
  out.reserve(3 * (v.size() - 2));
  for (size_t i = 0; i + 2 < v.size(); ++i) {
    if (mode == kModeStrip) {
      // p_i = {v_i, v_(i + 1 + i%2), v_(i + 2 - i%2)}
      out.insert(out.end(), {v[i], v[i + 1 + i % 2], v[i + 2 - i % 2]});
    } else {
      // p_i = {v_(i+1), v_(i+2), v_0}
      out.insert(out.end(), {v[i + 1], v[i + 2], v[0]});
    }
  }
  return out;
}

void checkVertexCounts(const Json& root, const Json& primitive, size_t vertices, const std::string& pointer) {
  const Json& accessors = arrayOrEmpty(root, "accessors");
  auto check = [&](const Json& map, const std::string& where) {
    for (auto& [semantic, index] : map.items()) {
      if (!index.is_number_integer() || index.get<int64_t>() < 0 || static_cast<size_t>(index.get<int64_t>()) >= accessors.size())
        fail("PRIMITIVE_INVALID", where + "/" + semantic, "not an accessor index");
      const Json& a = accessors[static_cast<size_t>(index.get<int64_t>())];
      const uint64_t count = integerOr(a, "count", 0);
      if (count != vertices)
        fail("PRIMITIVE_INVALID", where + "/" + semantic,
             "has " + std::to_string(count) + " elements, POSITION has " + std::to_string(vertices));
    }
  };
  check(primitive["attributes"], pointer + "/attributes");
  if (primitive.contains("targets")) {
    if (!primitive["targets"].is_array()) fail("PRIMITIVE_INVALID", pointer + "/targets", "'targets' must be an array");
    for (size_t t = 0; t < primitive["targets"].size(); ++t) {
      if (!primitive["targets"][t].is_object())
        fail("PRIMITIVE_INVALID", pointer + "/targets/" + std::to_string(t), "a morph target must be an object");
      check(primitive["targets"][t], pointer + "/targets/" + std::to_string(t));
    }
  }
}

AccessorUses::AccessorUses(Json& root) : root_(root) {
  total_.assign(arrayOrEmpty(root, "accessors").size(), 0);
  forEachAccessorReference(root, [&](Json& ref) {
    const int64_t i = ref.get<int64_t>();
    if (i >= 0 && static_cast<size_t>(i) < total_.size()) ++total_[static_cast<size_t>(i)];
  });
}

bool AccessorUses::exclusive(size_t accessor, const std::vector<PrimitiveRef>& group, const std::string& role) const {
  if (accessor >= total_.size()) return true;  // made by this pass
  int inGroup = 0;
  for (const PrimitiveRef& ref : group) {
    const Json& p = primitiveJson(root_, ref);
    for (auto& [semantic, index] : p["attributes"].items())
      if (index == accessor && (role.empty() || role == semantic)) ++inGroup;
    if (p.contains("indices") && p["indices"] == accessor && role == "indices") ++inGroup;
    if (p.contains("targets") && role.empty())
      for (const Json& target : p["targets"])
        for (auto& [semantic, index] : target.items())
          if (index == accessor) ++inGroup;
  }
  return inGroup == total_[accessor];
}

size_t AccessorEditor::own(size_t accessor, const std::string& role) {
  if (uses_.exclusive(accessor, group_, role)) return accessor;
  Json copy = ws_.json()["accessors"][accessor];
  return static_cast<size_t>(ws_.addAccessor(std::move(copy)));
}

size_t AccessorEditor::gatherVertexAttribute(size_t accessor, const std::vector<uint32_t>& map) {
  auto done = gathered_.find(accessor);
  if (done != gathered_.end()) return done->second;
  ElementFormat f;
  const std::vector<uint8_t> dense = readElements(ws_, accessor, &f);
  const std::vector<uint8_t> out = gatherElements(dense, f.element_size, map);
  const size_t index = own(accessor, "");
  setData(index, out, f, Storage::kMain, kArrayBuffer, false);
  gathered_.emplace(accessor, index);
  return index;
}

void AccessorEditor::setData(size_t index, const std::vector<uint8_t>& values, const ElementFormat& format,
                             Storage storage, int target, bool always_bounds) {
  Json& a = ws_.json()["accessors"][index];
  const bool hadBounds = a.contains("min") || a.contains("max");
  a.erase("byteOffset");
  a.erase("sparse");
  a["componentType"] = format.component_type;
  a["type"] = format.type;
  if (format.normalized) {
    a["normalized"] = true;
  } else {
    a.erase("normalized");
  }
  a["count"] = values.size() / format.element_size;
  if (storage == Storage::kNone) {
    a.erase("bufferView");
  } else {
    int stride = 0;
    std::vector<uint8_t> bytes = target == kArrayBuffer ? vertexBufferBytes(values, format, &stride) : values;
    a["bufferView"] = ws_.addView(std::move(bytes), target, stride, storage == Storage::kFallback);
  }
  if (always_bounds || hadBounds) {
    setMinMax(a, values, format);
  } else {
    a.erase("min");
    a.erase("max");
  }
}

size_t AccessorEditor::writeIndices(const std::vector<uint32_t>& values, size_t vertices, Storage storage) {
  const Json& p = primitiveJson(ws_.json(), group_[0]);
  size_t index;
  int preferred = kUnsignedShort;
  if (p.contains("indices")) {
    const size_t original = p["indices"].get<size_t>();
    preferred = static_cast<int>(std::min<uint64_t>(integerOr(ws_.json()["accessors"][original], "componentType", kUnsignedShort), INT32_MAX));
    index = own(original, "indices");
  } else {
    index = static_cast<size_t>(ws_.addAccessor(Json::object()));
  }
  const int type = indexComponentType(preferred, vertices);
  setData(index, indexBytes(values, type), indexFormat(type), storage, kElementArrayBuffer, false);
  return index;
}

ElementFormat floatVec3Format() {
  ElementFormat f;
  f.component_type = kFloat;
  f.component_size = 4;
  f.components = 3;
  f.element_size = 12;
  f.type = "VEC3";
  return f;
}

ElementFormat indexFormat(int component_type) {
  ElementFormat f;
  f.component_type = component_type;
  f.component_size = component_type == kUnsignedByte ? 1 : component_type == kUnsignedShort ? 2 : 4;
  f.components = 1;
  f.element_size = static_cast<size_t>(f.component_size);
  f.type = "SCALAR";
  return f;
}

}  // namespace detail
}  // namespace gltf
}  // namespace wavemesh

#include "workspace.h"

#include <algorithm>

#include "accessor_data.h"

namespace wavemesh {
namespace gltf {
namespace detail {
namespace {

void visitIfIndex(Json& value, const std::function<void(Json&)>& visit) {
  if (value.is_number_integer()) visit(value);
}

void visitMember(Json& object, const char* key, const std::function<void(Json&)>& visit) {
  if (!object.is_object()) return;
  auto it = object.find(key);
  if (it != object.end()) visitIfIndex(*it, visit);
}

void visitObjectValues(Json& object, const std::function<void(Json&)>& visit) {
  if (!object.is_object()) return;
  for (auto& [key, value] : object.items()) visitIfIndex(value, visit);
}

Json* arrayMember(Json& root, const char* key) {
  if (!root.is_object()) return nullptr;
  auto it = root.find(key);
  return it != root.end() && it->is_array() ? &*it : nullptr;
}

Json* objectMember(Json& root, const char* key) {
  if (!root.is_object()) return nullptr;
  auto it = root.find(key);
  return it != root.end() && it->is_object() ? &*it : nullptr;
}

// Every member named "bufferView" inside an extension object, at any depth; outside
// extensions only "extensions" objects are looked for. "extras" are user data and left
// alone; EXT_structural_metadata is handled explicitly. A walk with its own stack: the
// parser bounds the depth of the document, but no walk here recurses on it.
void visitExtensionBufferViews(Json& root, const std::function<void(Json&)>& visit) {
  struct Item {
    Json* node;
    bool inExtension;
  };
  std::vector<Item> stack = {{&root, false}};
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    Json& node = *item.node;
    if (node.is_array()) {
      for (auto it = node.rbegin(); it != node.rend(); ++it) stack.push_back({&*it, item.inExtension});
      continue;
    }
    if (!node.is_object()) continue;
    std::vector<Item> children;
    for (auto& [key, value] : node.items()) {
      if (key == "extras") continue;
      if (item.inExtension) {
        if (key == "bufferView") {
          visitIfIndex(value, visit);
        } else {
          children.push_back({&value, true});
        }
      } else if (key == "extensions" && value.is_object()) {
        for (auto& [name, extension] : value.items())
          if (name != "EXT_structural_metadata") children.push_back({&extension, true});
      } else {
        children.push_back({&value, false});
      }
    }
    stack.insert(stack.end(), children.rbegin(), children.rend());
  }
}

size_t alignUp(size_t n, size_t a) { return (n + a - 1) / a * a; }

}  // namespace

void setExtensionListed(Json& root, const char* key, const std::string& name, bool present) {
  auto it = root.find(key);
  if (present) {
    if (it == root.end() || !it->is_array()) {
      root[key] = Json::array({name});
      return;
    }
    for (const Json& e : *it)
      if (e == name) return;
    it->push_back(name);
    return;
  }
  if (it == root.end() || !it->is_array()) return;
  Json kept = Json::array();
  for (const Json& e : *it)
    if (e != name) kept.push_back(e);
  if (kept.empty()) {
    root.erase(key);
  } else {
    *it = std::move(kept);
  }
}

void forEachAccessorReference(Json& root, const std::function<void(Json&)>& visit) {
  if (Json* meshes = arrayMember(root, "meshes")) {
    for (Json& mesh : *meshes) {
      Json* primitives = arrayMember(mesh, "primitives");
      if (!primitives) continue;
      for (Json& primitive : *primitives) {
        if (Json* attributes = objectMember(primitive, "attributes")) visitObjectValues(*attributes, visit);
        visitMember(primitive, "indices", visit);
        if (Json* targets = arrayMember(primitive, "targets"))
          for (Json& target : *targets) visitObjectValues(target, visit);
      }
    }
  }
  if (Json* animations = arrayMember(root, "animations")) {
    for (Json& animation : *animations) {
      Json* samplers = arrayMember(animation, "samplers");
      if (!samplers) continue;
      for (Json& sampler : *samplers) {
        visitMember(sampler, "input", visit);
        visitMember(sampler, "output", visit);
      }
    }
  }
  if (Json* skins = arrayMember(root, "skins"))
    for (Json& skin : *skins) visitMember(skin, "inverseBindMatrices", visit);
  if (Json* nodes = arrayMember(root, "nodes")) {
    for (Json& node : *nodes) {
      Json* extensions = objectMember(node, "extensions");
      Json* instancing = extensions ? objectMember(*extensions, "EXT_mesh_gpu_instancing") : nullptr;
      Json* attributes = instancing ? objectMember(*instancing, "attributes") : nullptr;
      if (attributes) visitObjectValues(*attributes, visit);
    }
  }
}

void forEachBufferViewReference(Json& root, const std::function<void(Json&)>& visit) {
  if (Json* accessors = arrayMember(root, "accessors")) {
    for (Json& accessor : *accessors) {
      visitMember(accessor, "bufferView", visit);
      if (Json* sparse = objectMember(accessor, "sparse")) {
        if (Json* indices = objectMember(*sparse, "indices")) visitMember(*indices, "bufferView", visit);
        if (Json* values = objectMember(*sparse, "values")) visitMember(*values, "bufferView", visit);
      }
    }
  }
  if (Json* images = arrayMember(root, "images"))
    for (Json& image : *images) visitMember(image, "bufferView", visit);
  Json* extensions = objectMember(root, "extensions");
  Json* metadata = extensions ? objectMember(*extensions, "EXT_structural_metadata") : nullptr;
  Json* tables = metadata ? arrayMember(*metadata, "propertyTables") : nullptr;
  if (tables) {
    for (Json& table : *tables) {
      Json* properties = objectMember(table, "properties");
      if (!properties) continue;
      for (auto& [name, property] : properties->items()) {
        visitMember(property, "values", visit);
        visitMember(property, "arrayOffsets", visit);
        visitMember(property, "stringOffsets", visit);
      }
    }
  }
  visitExtensionBufferViews(root, visit);
}

Workspace::Workspace(Asset* asset) : asset_(asset) {
  Json& root = asset_->json;
  const Json& buffers = arrayOrEmpty(root, "buffers");
  if (buffers.size() != asset_->buffers.size())
    fail("BUFFER_MISSING", "/buffers", "the asset has " + std::to_string(buffers.size()) + " buffers but " +
                                           std::to_string(asset_->buffers.size()) + " were loaded");
  if (!buffers.empty() && buffers[0].is_object()) {
    for (auto& [key, value] : buffers[0].items())
      if (key == "name" || key == "extras") mainBufferTemplate_[key] = value;
  }
  const Json& views = arrayOrEmpty(root, "bufferViews");
  for (size_t i = 0; i < views.size(); ++i) {
    const std::string ptr = pointerOf("bufferViews", i);
    const Json& view = views[i];
    if (!view.is_object()) fail("BUFFER_VIEW_INVALID", ptr, "a buffer view must be an object");
    const int64_t buffer = requiredIndex(view, "buffer", buffers.size(), ptr, "BUFFER_VIEW_INVALID");
    const uint64_t offset = optionalCount(view, "byteOffset", 0, ptr, "BUFFER_VIEW_INVALID");
    const uint64_t length = optionalCount(view, "byteLength", 0, ptr, "BUFFER_VIEW_INVALID");
    if (!view.contains("byteLength") || length == 0)
      fail("BUFFER_VIEW_INVALID", ptr, "'byteLength' must be a positive integer");
    const std::vector<uint8_t>& data = asset_->buffers[static_cast<size_t>(buffer)];
    if (offset > data.size() || length > data.size() - offset)
      fail("BUFFER_VIEW_INVALID", ptr,
           "bytes " + std::to_string(offset) + ".." + std::to_string(offset + length) + " lie outside buffer " +
               std::to_string(buffer) + " (" + std::to_string(data.size()) + " bytes)");
    if (view.contains("byteStride")) {
      const uint64_t stride = optionalCount(view, "byteStride", 0, ptr, "BUFFER_VIEW_INVALID");
      if (stride < 4 || stride > 252 || stride % 4 != 0)
        fail("BUFFER_VIEW_INVALID", ptr + "/byteStride", "'byteStride' must be a multiple of 4 in 4..252");
    }
    views_.emplace_back(data.begin() + static_cast<std::ptrdiff_t>(offset),
                        data.begin() + static_cast<std::ptrdiff_t>(offset + length));
    fallback_.push_back(0);
    residue_.push_back(static_cast<uint8_t>(offset % 4));
  }
  validateAccessors(*this);

  // Every core reference in range (extension "bufferView" members out of range are left as
  // they are: they may not be buffer views at all).
  const size_t accessorCount = arrayOrEmpty(root, "accessors").size();
  accessorUsedBefore_.assign(accessorCount, 0);
  forEachAccessorReference(root, [&](Json& ref) {
    const int64_t i = ref.get<int64_t>();
    if (i < 0 || static_cast<size_t>(i) >= accessorCount)
      fail("ACCESSOR_INVALID", "", "reference to accessor " + std::to_string(i) + ", but there are only " +
                                       std::to_string(accessorCount));
    accessorUsedBefore_[static_cast<size_t>(i)] = 1;
  });
  viewUsedBefore_.assign(views_.size(), 0);
  forEachBufferViewReference(root, [&](Json& ref) {
    const int64_t i = ref.get<int64_t>();
    if (i >= 0 && static_cast<size_t>(i) < views_.size()) viewUsedBefore_[static_cast<size_t>(i)] = 1;
  });
}

int Workspace::addView(std::vector<uint8_t> bytes, int target, int byte_stride, bool fallback) {
  Json& root = asset_->json;
  if (!root.contains("bufferViews")) root["bufferViews"] = Json::array();
  Json view = Json::object();
  view["buffer"] = 0;
  view["byteLength"] = bytes.size();
  if (byte_stride > 0) view["byteStride"] = byte_stride;
  if (target > 0) view["target"] = target;
  root["bufferViews"].push_back(std::move(view));
  views_.push_back(std::move(bytes));
  fallback_.push_back(fallback ? 1 : 0);
  residue_.push_back(0);
  return static_cast<int>(views_.size() - 1);
}

int Workspace::addAccessor(Json accessor) {
  Json& root = asset_->json;
  if (!root.contains("accessors")) root["accessors"] = Json::array();
  root["accessors"].push_back(std::move(accessor));
  return static_cast<int>(root["accessors"].size() - 1);
}

void Workspace::finish() {
  Json& root = asset_->json;

  // 1. Accessors the edits orphaned.
  if (root.contains("accessors")) {
    Json& accessors = root["accessors"];
    const size_t count = accessors.is_array() ? accessors.size() : 0;
    std::vector<uint8_t> usedNow(count, 0);
    forEachAccessorReference(root, [&](Json& ref) {
      const int64_t i = ref.get<int64_t>();
      if (i >= 0 && static_cast<size_t>(i) < count) usedNow[static_cast<size_t>(i)] = 1;
    });
    std::vector<int64_t> remap(count, -1);
    Json kept = Json::array();
    for (size_t i = 0; i < count; ++i) {
      const bool before = i < accessorUsedBefore_.size() && accessorUsedBefore_[i];
      if (before && !usedNow[i]) continue;
      remap[i] = static_cast<int64_t>(kept.size());
      kept.push_back(std::move(accessors[i]));
    }
    if (count > 0) {
      if (kept.empty()) {
        root.erase("accessors");
      } else {
        root["accessors"] = std::move(kept);
      }
      forEachAccessorReference(root, [&](Json& ref) { ref = remap[static_cast<size_t>(ref.get<int64_t>())]; });
    }
  }

  // 2. Buffer views the edits orphaned.
  std::vector<size_t> order;  // surviving views, old indices
  {
    const size_t count = views_.size();
    std::vector<uint8_t> usedNow(count, 0);
    forEachBufferViewReference(root, [&](Json& ref) {
      const int64_t i = ref.get<int64_t>();
      if (i >= 0 && static_cast<size_t>(i) < count) usedNow[static_cast<size_t>(i)] = 1;
    });
    std::vector<int64_t> remap(count, -1);
    Json kept = Json::array();
    Json views = root.contains("bufferViews") ? std::move(root["bufferViews"]) : Json::array();
    for (size_t i = 0; i < count; ++i) {
      const bool before = i < viewUsedBefore_.size() && viewUsedBefore_[i];
      if (before && !usedNow[i]) continue;
      remap[i] = static_cast<int64_t>(kept.size());
      kept.push_back(std::move(views[i]));
      order.push_back(i);
    }
    if (kept.empty()) {
      root.erase("bufferViews");
    } else {
      root["bufferViews"] = std::move(kept);
    }
    forEachBufferViewReference(root, [&](Json& ref) {
      const int64_t i = ref.get<int64_t>();
      if (i >= 0 && static_cast<size_t>(i) < count) ref = remap[static_cast<size_t>(i)];
    });
  }

  // 3. Lay the views out: buffer 0 the main data, then the fallback buffer.
  std::vector<uint8_t> main, fallback;
  std::vector<std::pair<int, size_t>> placed(order.size());  // (which buffer, offset)
  for (size_t k = 0; k < order.size(); ++k) {
    const size_t i = order[k];
    std::vector<uint8_t>& out = fallback_[i] ? fallback : main;
    const size_t offset = alignUp(out.size(), 4) + residue_[i];
    out.resize(offset, 0);
    out.insert(out.end(), views_[i].begin(), views_[i].end());
    placed[k] = {fallback_[i] ? 1 : 0, offset};
  }
  const int mainIndex = main.empty() ? -1 : 0;
  const int fallbackIndex = fallback.empty() ? -1 : (main.empty() ? 0 : 1);
  for (size_t k = 0; k < order.size(); ++k) {
    Json& view = root["bufferViews"][k];
    view["buffer"] = placed[k].first ? fallbackIndex : mainIndex;
    view["byteLength"] = views_[order[k]].size();
    if (placed[k].second > 0) {
      view["byteOffset"] = placed[k].second;
    } else {
      view.erase("byteOffset");
    }
  }
  Json buffers = Json::array();
  asset_->buffers.clear();
  if (!main.empty()) {
    Json b = mainBufferTemplate_.is_object() ? mainBufferTemplate_ : Json::object();
    b["byteLength"] = main.size();
    buffers.push_back(std::move(b));
    asset_->buffers.push_back(std::move(main));
  }
  if (!fallback.empty()) {
    buffers.push_back(Json{{"name", "fallback"}, {"byteLength", fallback.size()}});
    asset_->buffers.push_back(std::move(fallback));
  }
  if (buffers.empty()) {
    root.erase("buffers");
  } else {
    root["buffers"] = std::move(buffers);
  }
  views_.clear();
}

}  // namespace detail
}  // namespace gltf
}  // namespace wavemesh

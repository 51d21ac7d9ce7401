// Primitives as the passes see them: listing, grouping primitives that draw the same
// geometry (so that it is compressed once), triangle lists from modes 4/5/6, and the
// accessor bookkeeping that decides whether an accessor may be rewritten in place.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "accessor_data.h"
#include "workspace.h"

namespace wavemesh {
namespace gltf {
namespace detail {

struct PrimitiveRef {
  size_t mesh = 0;
  size_t primitive = 0;
  std::string pointer;
};

constexpr int kModePoints = 0, kModeTriangles = 4, kModeStrip = 5, kModeFan = 6;

// Every primitive, in mesh order; checks that each is an object with an "attributes" object.
std::vector<PrimitiveRef> listPrimitives(const Json& root);

inline Json& primitiveJson(Json& root, const PrimitiveRef& p) { return root["meshes"][p.mesh]["primitives"][p.primitive]; }
inline const Json& primitiveJson(const Json& root, const PrimitiveRef& p) {
  return root["meshes"][p.mesh]["primitives"][p.primitive];
}

// The primitive's mode (default 4); fails outside 0..6.
int primitiveMode(const Json& primitive, const std::string& pointer);

// Primitives with identical geometry (attributes, indices, mode, targets, compression
// extensions; materials may differ), in order of first appearance.
std::vector<std::vector<PrimitiveRef>> groupPrimitives(const Json& root);

// The triangles a primitive of mode 4, 5 or 6 draws, from its indices or 0..vertices-1,
// strips and fans turned into lists as glTF 2.0 defines them. Fails if an index is not below
// `vertices`.
std::vector<uint32_t> triangleList(const Workspace& ws, const Json& primitive, int mode, size_t vertices,
                                   const std::string& pointer);

// Checks that every attribute and morph target accessor of the primitive has `vertices`
// elements.
void checkVertexCounts(const Json& root, const Json& primitive, size_t vertices, const std::string& pointer);

// Who uses which accessor, counted once when a pass starts.
class AccessorUses {
 public:
  explicit AccessorUses(Json& root);
  // Whether every use of `accessor` in the asset is by a primitive of `group` in the role
  // `role` ("POSITION", "indices", ...; "" = any vertex attribute or morph target role).
  bool exclusive(size_t accessor, const std::vector<PrimitiveRef>& group, const std::string& role) const;

 private:
  std::vector<int> total_;
  const Json& root_;
};

// Rewrites accessors of one group of primitives. An accessor that only this group uses
// (in the role concerned) is changed in place; any other is copied into a new accessor,
// leaving the original to its other users.
class AccessorEditor {
 public:
  AccessorEditor(Workspace& ws, const AccessorUses& uses, const std::vector<PrimitiveRef>& group)
      : ws_(ws), uses_(uses), group_(group) {}

  // The accessor to write for `accessor` in `role`: the same index, or a fresh copy.
  size_t own(size_t accessor, const std::string& role);
  // A vertex attribute rewritten as out[i] = in[map[i]] (dense, in a new buffer view);
  // the same accessor rewritten twice in one group is rewritten once.
  size_t gatherVertexAttribute(size_t accessor, const std::vector<uint32_t>& map);
  enum class Storage { kNone, kMain, kFallback };
  // Replaces accessor `index`'s data with `values` (dense elements of `format`): stored in a
  // new buffer view of the main or fallback buffer, or not stored at all (the accessor then
  // has no bufferView, as compressed data). Sets count and format; min/max are recomputed
  // from `values` where the accessor had them, and always when `always_bounds` (POSITION).
  void setData(size_t index, const std::vector<uint8_t>& values, const ElementFormat& format, Storage storage,
               int target, bool always_bounds);
  // Writes `values` as the indices of the group's primitives (their indices accessor, or a
  // new one when they had none), in the input's component type when every index fits.
  size_t writeIndices(const std::vector<uint32_t>& values, size_t vertices, Storage storage);

 private:
  Workspace& ws_;
  const AccessorUses& uses_;
  const std::vector<PrimitiveRef>& group_;
  std::map<size_t, size_t> gathered_;
};

// A float32 VEC3 format, for POSITION written by this library.
ElementFormat floatVec3Format();
ElementFormat indexFormat(int component_type);

}  // namespace detail
}  // namespace gltf
}  // namespace wavemesh

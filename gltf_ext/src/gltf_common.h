// Shared by the files of wavemesh_gltf: the internal error (thrown inside the library,
// turned into a Status at every public entry point) and checked JSON access.
#pragma once

#include <cstdint>
#include <string>

#include "wavemesh/gltf.h"

namespace wavemesh {
namespace gltf {
namespace detail {

struct GltfError {
  Issue issue;
};

[[noreturn]] inline void fail(std::string code, std::string pointer, std::string message) {
  throw GltfError{Issue{std::move(code), std::move(pointer), std::move(message)}};
}

// Runs `body`, turning a GltfError into an error Status. A nlohmann::json exception (a
// member of an unexpected type that some access did not check first) becomes INVALID_JSON
// rather than leaving the library.
template <typename F>
Status guarded(F&& body) {
  try {
    body();
  } catch (const GltfError& e) {
    return Status{e.issue};
  } catch (const nlohmann::json::exception& e) {
    return Status::Error("INVALID_JSON", "", std::string("a member has an unexpected type or value: ") + e.what());
  }
  return Status::Ok();
}

inline std::string pointerOf(const std::string& array, size_t index) { return "/" + array + "/" + std::to_string(index); }
inline std::string primitivePointer(size_t mesh, size_t primitive) {
  return "/meshes/" + std::to_string(mesh) + "/primitives/" + std::to_string(primitive);
}

// An optional non-negative integer member; -1 when absent. Fails (`code`) when present but not
// an integer in [0, limit).
inline int64_t optionalIndex(const Json& object, const char* key, size_t limit, const std::string& pointer,
                             const char* code) {
  auto it = object.find(key);
  if (it == object.end()) return -1;
  if (!it->is_number_integer() || it->get<int64_t>() < 0 || static_cast<uint64_t>(it->get<int64_t>()) >= limit)
    fail(code, pointer + "/" + key, "'" + std::string(key) + "' must be an index below " + std::to_string(limit));
  return it->get<int64_t>();
}

inline int64_t requiredIndex(const Json& object, const char* key, size_t limit, const std::string& pointer,
                             const char* code) {
  if (!object.contains(key)) fail(code, pointer, "'" + std::string(key) + "' is missing");
  return optionalIndex(object, key, limit, pointer, code);
}

// An optional non-negative integer member (a byte count or offset); `fallback` when absent.
inline uint64_t optionalCount(const Json& object, const char* key, uint64_t fallback, const std::string& pointer,
                              const char* code) {
  auto it = object.find(key);
  if (it == object.end()) return fallback;
  if (!it->is_number_integer() || it->get<int64_t>() < 0)
    fail(code, pointer + "/" + key, "'" + std::string(key) + "' must be a non-negative integer");
  return static_cast<uint64_t>(it->get<int64_t>());
}

// A member as a non-negative integer; `fallback` when absent or anything else (a float, a
// negative number, a string). For figures that are reported or compared, not relied on. It
// never converts a float out of the target's range (undefined behaviour, as nlohmann's
// value() does for {"count": 1e300}).
inline uint64_t integerOr(const Json& object, const char* key, uint64_t fallback) {
  if (!object.is_object()) return fallback;
  auto it = object.find(key);
  if (it == object.end() || !it->is_number_integer()) return fallback;
  if (it->is_number_unsigned()) return it->get<uint64_t>();
  const int64_t v = it->get<int64_t>();
  return v < 0 ? fallback : static_cast<uint64_t>(v);
}
inline uint32_t integerOr32(const Json& object, const char* key, uint32_t fallback) {
  const uint64_t v = integerOr(object, key, fallback);
  return v > UINT32_MAX ? UINT32_MAX : static_cast<uint32_t>(v);
}

inline const Json& arrayOrEmpty(const Json& root, const char* key) {
  static const Json kEmpty = Json::array();
  auto it = root.find(key);
  return it != root.end() && it->is_array() ? *it : kEmpty;
}

// Adds `name` to the string array root[key] if missing; removes it if `present` is false
// (and the array when it becomes empty).
void setExtensionListed(Json& root, const char* key, const std::string& name, bool present);

}  // namespace detail
}  // namespace gltf
}  // namespace wavemesh

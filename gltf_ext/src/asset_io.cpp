// Reading and writing .gltf / .glb: GLB framing, data URIs, external buffers, image URIs
// made relative to the output, and all-or-nothing writes.
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include "accessor_data.h"
#include "gltf_common.h"

namespace wavemesh {
namespace gltf {
namespace detail {
namespace {

namespace fs = std::filesystem;

constexpr uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534A;
constexpr uint32_t kChunkBin = 0x004E4942;

uint32_t readU32(const uint8_t* p) { return uint32_t{p[0]} | uint32_t{p[1]} << 8 | uint32_t{p[2]} << 16 | uint32_t{p[3]} << 24; }
void appendU32(std::vector<uint8_t>* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<uint8_t>(v >> (8 * i)));
}

bool readWholeFile(const std::string& path, std::vector<uint8_t>* data, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = "cannot open " + path + ": " + std::strerror(errno);
    return false;
  }
  data->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (in.bad()) {
    *error = "cannot read " + path;
    return false;
  }
  return true;
}

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string percentDecode(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && hexValue(s[i + 1]) >= 0 && hexValue(s[i + 2]) >= 0) {
      out.push_back(static_cast<char>(hexValue(s[i + 1]) * 16 + hexValue(s[i + 2])));
      i += 2;
    } else {
      out.push_back(s[i]);
    }
  }
  return out;
}

std::string percentEncodePath(const std::string& s) {
  static const char* kHex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : s) {
    if (std::isalnum(c) || c == '/' || c == '.' || c == '-' || c == '_' || c == '~') {
      out.push_back(static_cast<char>(c));
    } else {
      out.push_back('%');
      out.push_back(kHex[c >> 4]);
      out.push_back(kHex[c & 15]);
    }
  }
  return out;
}

bool base64Decode(const std::string& in, size_t from, std::vector<uint8_t>* out) {
  out->clear();
  uint32_t acc = 0;
  int bits = 0;
  for (size_t i = from; i < in.size(); ++i) {
    const char c = in[i];
    int v;
    if (c >= 'A' && c <= 'Z') {
      v = c - 'A';
    } else if (c >= 'a' && c <= 'z') {
      v = c - 'a' + 26;
    } else if (c >= '0' && c <= '9') {
      v = c - '0' + 52;
    } else if (c == '+' || c == '-') {
      v = 62;
    } else if (c == '/' || c == '_') {
      v = 63;
    } else if (c == '=') {
      break;
    } else if (c == '\r' || c == '\n' || c == ' ') {
      continue;
    } else {
      return false;
    }
    acc = acc << 6 | static_cast<uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out->push_back(static_cast<uint8_t>(acc >> bits));
    }
  }
  return true;
}

// Whether `uri` has a scheme ("http:", "file:", ...): not a relative file reference.
bool hasScheme(const std::string& uri) {
  for (size_t i = 0; i < uri.size(); ++i) {
    const char c = uri[i];
    if (c == ':') return i > 1;  // "C:" drive letters are paths
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '+' && c != '-' && c != '.') return false;
  }
  return false;
}

// Reads at most `limit` bytes of the regular file `path` (a buffer never needs more than its
// byteLength: a huge file, or a device, costs no more than that).
bool readFilePrefix(const fs::path& path, uint64_t limit, std::vector<uint8_t>* data, std::string* error) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) {
    *error = "cannot open " + path.string() + ": " + (ec ? ec.message() : std::string("no such file"));
    return false;
  }
  if (!fs::is_regular_file(st)) {
    *error = "cannot read " + path.string() + ": not a regular file";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = "cannot open " + path.string() + ": " + std::strerror(errno);
    return false;
  }
  const uintmax_t size = fs::file_size(path, ec);
  const uint64_t want = ec ? 0 : std::min<uint64_t>(size, limit);
  data->resize(static_cast<size_t>(want));
  in.read(reinterpret_cast<char*>(data->data()), static_cast<std::streamsize>(want));
  data->resize(static_cast<size_t>(in.gcount()));
  if (in.bad()) {
    *error = "cannot read " + path.string();
    return false;
  }
  return true;
}

// Whether the arrays and objects of the JSON text nest deeper than `limit`: a scan of the
// bytes (skipping strings) before the parser builds anything, since copying, comparing and
// printing a nlohmann::json recurse on its depth.
bool nestsDeeperThan(const uint8_t* p, size_t n, int limit) {
  int depth = 0;
  bool inString = false;
  for (size_t i = 0; i < n; ++i) {
    const uint8_t c = p[i];
    if (inString) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        inString = false;
      }
    } else if (c == '"') {
      inString = true;
    } else if (c == '[' || c == '{') {
      if (++depth > limit) return true;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return false;
}

// Whether the absolute, normal `path` is `dir` or lies below it.
bool isInside(const fs::path& path, const fs::path& dir) {
  const fs::path relative = path.lexically_relative(dir);
  return !relative.empty() && *relative.begin() != "..";
}

fs::path canonicalPath(const fs::path& path) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec);
  if (ec) return path.lexically_normal();
  const fs::path canonical = fs::weakly_canonical(absolute, ec);
  return ec ? absolute.lexically_normal() : canonical;
}

[[noreturn]] void outside(const std::string& uri, const std::string& ptr, const std::string& why) {
  fail("URI_OUTSIDE_ASSET", ptr + "/uri",
       "'" + uri + "' is not read: " + why + " (external URIs are refused unless allowed: ReadOptions::allow_external_uris, "
       "gltf-transcode --allow-external-uris)");
}

// Loads a buffer's bytes (at most `limit`) from its data URI or file; `source` receives the
// canonical path of the file read (empty for a data URI).
std::vector<uint8_t> loadUri(const std::string& uri, const std::string& base_dir, const std::string& ptr,
                             const ReadOptions& options, uint64_t limit, std::string* source) {
  std::vector<uint8_t> data;
  source->clear();
  if (uri.compare(0, 5, "data:") == 0) {
    const size_t comma = uri.find(',');
    if (comma == std::string::npos) fail("BUFFER_MISSING", ptr, "malformed data URI (no ',')");
    const std::string header = uri.substr(5, comma - 5);
    if (header.size() >= 7 && header.compare(header.size() - 7, 7, ";base64") == 0) {
      if (!base64Decode(uri, comma + 1, &data)) fail("BUFFER_MISSING", ptr, "data URI is not valid base64");
    } else {
      const std::string text = percentDecode(uri.substr(comma + 1));
      data.assign(text.begin(), text.end());
    }
    return data;
  }
  std::string decoded;
  bool fileScheme = false;
  if (hasScheme(uri)) {
    std::string scheme = uri.substr(0, uri.find(':'));
    for (char& c : scheme) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (scheme != "file")
      fail("BUFFER_MISSING", ptr, "cannot load '" + uri + "': only file paths and data URIs are read");
    if (!options.allow_external_uris) outside(uri, ptr, "a file: URI");
    // file:///path, file://localhost/path or file:/path.
    std::string rest = uri.substr(5);
    if (rest.compare(0, 2, "//") == 0) {
      const size_t slash = rest.find('/', 2);
      const std::string host = rest.substr(2, slash == std::string::npos ? std::string::npos : slash - 2);
      if (!host.empty() && host != "localhost")
        fail("BUFFER_MISSING", ptr, "cannot load '" + uri + "': file: URIs on another host are not read");
      rest = slash == std::string::npos ? std::string() : rest.substr(slash);
    }
    decoded = percentDecode(rest);
    if (decoded.empty() || decoded[0] != '/') fail("BUFFER_MISSING", ptr, "cannot load '" + uri + "': not an absolute file: URI");
    fileScheme = true;
  } else {
    decoded = percentDecode(uri);
  }
  if (decoded.find('\0') != std::string::npos) fail("BUFFER_MISSING", ptr, "cannot load '" + uri + "': the path holds a NUL byte");
  const fs::path folder = base_dir.empty() ? fs::path(".") : fs::path(base_dir);
  const fs::path file = fileScheme ? fs::path(decoded) : folder / decoded;
  const fs::path target = canonicalPath(file);
  if (!options.allow_external_uris) {
    if (!decoded.empty() && decoded[0] == '/') outside(uri, ptr, "an absolute path");
    const fs::path root = canonicalPath(folder);
    if (!isInside(target, root)) {
      const bool lexicallyOut = !isInside((root / fs::path(decoded)).lexically_normal(), root);
      outside(uri, ptr, std::string(lexicallyOut ? "it leads out of" : "a symbolic link leads out of") + " the asset's folder " +
                            root.string() + " (to " + target.string() + ")");
    }
  }
  std::string error;
  if (!readFilePrefix(target, limit, &data, &error)) fail("BUFFER_MISSING", ptr, "'" + uri + "': " + error);
  *source = target.string();
  return data;
}

void parseInto(const uint8_t* data, size_t size, const std::string& base_dir, const ReadOptions& options, Asset* asset) {
  const uint8_t* jsonBegin = data;
  size_t jsonSize = size;
  const uint8_t* bin = nullptr;
  size_t binSize = 0;
  bool glb = false;
  if (size >= 4 && readU32(data) == kGlbMagic) {
    glb = true;
    if (size < 20) fail("INVALID_GLB", "", "file too short for a GLB header and a JSON chunk");
    const uint32_t version = readU32(data + 4), length = readU32(data + 8);
    if (version != 2) fail("INVALID_GLB", "", "GLB version " + std::to_string(version) + " (only 2 is supported)");
    if (length > size) fail("INVALID_GLB", "", "GLB header says " + std::to_string(length) + " bytes, the file has " + std::to_string(size));
    if (length < size) fail("INVALID_GLB", "", std::to_string(size - length) + " bytes after the end of the GLB");
    size_t offset = 12;
    bool first = true;
    while (offset < length) {
      if (length - offset < 8) fail("INVALID_GLB", "", "truncated chunk header at byte " + std::to_string(offset));
      const uint32_t chunkLength = readU32(data + offset), chunkType = readU32(data + offset + 4);
      offset += 8;
      if (chunkLength > length - offset)
        fail("INVALID_GLB", "", "chunk at byte " + std::to_string(offset - 8) + " runs past the end of the file");
      if (first) {
        if (chunkType != kChunkJson) fail("INVALID_GLB", "", "the first chunk is not JSON");
        jsonBegin = data + offset;
        jsonSize = chunkLength;
      } else if (chunkType == kChunkBin && !bin) {
        bin = data + offset;
        binSize = chunkLength;
      }
      first = false;
      offset += chunkLength;
    }
    if (first) fail("INVALID_GLB", "", "no JSON chunk");
  }
  if (jsonSize >= 3 && jsonBegin[0] == 0xEF && jsonBegin[1] == 0xBB && jsonBegin[2] == 0xBF) {
    jsonBegin += 3;
    jsonSize -= 3;
  }
  if (nestsDeeperThan(jsonBegin, jsonSize, kMaxJsonDepth))
    fail("INVALID_JSON", "", "nesting deeper than " + std::to_string(kMaxJsonDepth) + " (arrays and objects inside each other)");
  Json root;
  try {
    root = Json::parse(jsonBegin, jsonBegin + jsonSize);
  } catch (const nlohmann::json::exception& e) {
    fail("INVALID_JSON", "", e.what());
  }
  if (!root.is_object()) fail("INVALID_JSON", "", "the document is not a JSON object");
  auto assetIt = root.find("asset");
  if (assetIt == root.end() || !assetIt->is_object() || !assetIt->contains("version") ||
      !(*assetIt)["version"].is_string() || (*assetIt)["version"].get<std::string>().compare(0, 2, "2.") != 0)
    fail("INVALID_JSON", "/asset", "not a glTF 2.0 asset (asset.version must be \"2.x\")");
  for (const char* key : {"extensionsUsed", "extensionsRequired"}) {
    for (const Json& name : arrayOrEmpty(root, key)) {
      if (name == "EXT_meshopt_compression" || name == "KHR_meshopt_compression")
        fail("UNSUPPORTED_FEATURE", std::string("/") + key,
             name.get<std::string>() + " is not supported: decompress the asset first (gltfpack -noq, gltf-transform)");
    }
  }

  asset->buffers.clear();
  std::vector<std::string> sources;
  const Json& buffers = arrayOrEmpty(root, "buffers");
  for (size_t i = 0; i < buffers.size(); ++i) {
    const std::string ptr = pointerOf("buffers", i);
    const Json& buffer = buffers[i];
    if (!buffer.is_object()) fail("BUFFER_MISSING", ptr, "a buffer must be an object");
    const uint64_t length = optionalCount(buffer, "byteLength", 0, ptr, "BUFFER_MISSING");
    if (!buffer.contains("byteLength") || length == 0) fail("BUFFER_MISSING", ptr, "'byteLength' must be a positive integer");
    std::vector<uint8_t> bytes;
    auto uri = buffer.find("uri");
    if (uri == buffer.end()) {
      if (!(glb && i == 0 && bin)) fail("BUFFER_MISSING", ptr, glb && i == 0 ? "the GLB has no BIN chunk" : "buffer without 'uri'");
      bytes.assign(bin, bin + binSize);
    } else {
      if (!uri->is_string()) fail("BUFFER_MISSING", ptr + "/uri", "'uri' must be a string");
      std::string source;
      bytes = loadUri(uri->get<std::string>(), base_dir, ptr, options, length, &source);
      if (!source.empty()) sources.push_back(std::move(source));
    }
    if (bytes.size() < length)
      fail("BUFFER_MISSING", ptr, "has " + std::to_string(bytes.size()) + " bytes, byteLength says " + std::to_string(length));
    bytes.resize(static_cast<size_t>(length));
    asset->buffers.push_back(std::move(bytes));
  }
  asset->json = std::move(root);
  asset->base_dir = base_dir;
  asset->source_files = std::move(sources);
}

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::string bufferFileName(const Json& buffers, size_t i, const std::string& stem) {
  if (i == 0) return stem + ".bin";
  std::string name;
  if (buffers[i].is_object() && buffers[i].contains("name") && buffers[i]["name"].is_string())
    name = buffers[i]["name"].get<std::string>();
  bool plain = !name.empty() && name.size() <= 64;
  for (char c : name) plain = plain && (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_');
  return stem + "." + (plain ? name : std::to_string(i)) + ".bin";
}

// Relative image URIs, resolved against `from`, made relative to `to`.
void rebaseImageUris(Json& root, const std::string& from, const std::string& to) {
  auto images = root.find("images");
  if (images == root.end() || !images->is_array()) return;
  std::error_code ec;
  const fs::path fromDir = fs::weakly_canonical(fs::absolute(from.empty() ? "." : from, ec), ec);
  const fs::path toDir = fs::weakly_canonical(fs::absolute(to.empty() ? "." : to, ec), ec);
  if (fromDir == toDir) return;
  for (Json& image : *images) {
    if (!image.is_object() || !image.contains("uri") || !image["uri"].is_string()) continue;
    const std::string uri = image["uri"].get<std::string>();
    if (uri.compare(0, 5, "data:") == 0 || hasScheme(uri) || uri.empty() || uri[0] == '/') continue;
    const fs::path target = (fromDir / percentDecode(uri)).lexically_normal();
    const fs::path relative = target.lexically_relative(toDir);
    if (relative.empty()) continue;
    image["uri"] = percentEncodePath(relative.generic_string());
  }
}

void glbBytes(const Json& root, const std::vector<uint8_t>* bin, std::vector<uint8_t>* out) {
  std::string text = root.dump();
  while (text.size() % 4) text.push_back(' ');
  size_t binPadded = bin ? (bin->size() + 3) / 4 * 4 : 0;
  const uint64_t total = 12 + 8 + text.size() + (bin ? 8 + binPadded : 0);
  if (total > 0xFFFFFFFFull) fail("UNSUPPORTED_FEATURE", "", "the asset is larger than a GLB can hold (4 GiB)");
  out->clear();
  out->reserve(static_cast<size_t>(total));
  appendU32(out, kGlbMagic);
  appendU32(out, 2);
  appendU32(out, static_cast<uint32_t>(total));
  appendU32(out, static_cast<uint32_t>(text.size()));
  appendU32(out, kChunkJson);
  out->insert(out->end(), text.begin(), text.end());
  if (bin) {
    appendU32(out, static_cast<uint32_t>(binPadded));
    appendU32(out, kChunkBin);
    out->insert(out->end(), bin->begin(), bin->end());
    out->resize(out->size() + (binPadded - bin->size()), 0);
  }
}

// Whether `a` and `b` name the same file: equal once symlinks and ".." are resolved, or
// (both existing) the same inode under two names.
bool sameFile(const std::string& a, const std::string& b) {
  if (canonicalPath(a) == canonicalPath(b)) return true;
  std::error_code ec;
  return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec) && !ec;
}

struct PendingFile {
  std::string path;
  std::string temp;
};

// Writes `bytes` to a fresh temporary file beside `path`.
std::string writeTemp(const std::string& path, const uint8_t* bytes, size_t size) {
  std::string pattern = path + ".tmp-XXXXXX";
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) fail("IO_ERROR", "", "cannot create a temporary file beside " + path + ": " + std::strerror(errno));
  const std::string temp(name.data());
  size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, bytes + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(temp.c_str());
      fail("IO_ERROR", "", "cannot write " + path + ": " + why);
    }
    done += static_cast<size_t>(n);
  }
  if (::fchmod(fd, 0644) != 0 || ::close(fd) != 0) {
    ::unlink(temp.c_str());
    fail("IO_ERROR", "", "cannot write " + path + ": " + std::strerror(errno));
  }
  return temp;
}

}  // namespace
}  // namespace detail

using namespace detail;

Status parseAsset(const uint8_t* data, size_t size, const std::string& base_dir, Asset* asset,
                  const ReadOptions& options) {
  return guarded([&] { parseInto(data, size, base_dir, options, asset); });
}

Status readAsset(const std::string& path, Asset* asset, const ReadOptions& options) {
  std::vector<uint8_t> bytes;
  std::string error;
  if (!readWholeFile(path, &bytes, &error)) return Status::Error("IO_ERROR", "", error);
  const std::string dir = fs::path(path).parent_path().string();
  Status s = parseAsset(bytes.data(), bytes.size(), dir, asset, options);
  if (!s.ok()) {
    s.error.message = path + ": " + s.error.message;
    return s;
  }
  asset->source_files.insert(asset->source_files.begin(), canonicalPath(path).string());
  return s;
}

Status serializeGlb(const Asset& asset, std::vector<uint8_t>* out) {
  return guarded([&] {
    Json root = asset.json;
    const std::vector<uint8_t>* bin = nullptr;
    if (root.contains("buffers") && root["buffers"].is_array() && !root["buffers"].empty() && !asset.buffers.empty()) {
      root["buffers"][0].erase("uri");
      bin = &asset.buffers[0];
    }
    glbBytes(root, bin, out);
  });
}

Status writeAsset(const Asset& asset, const std::string& path, std::vector<std::string>* written) {
  std::vector<PendingFile> pending;
  Status s = guarded([&] {
    const std::string ext = lowerExtension(path);
    if (ext != ".glb" && ext != ".gltf")
      fail("INVALID_ARGUMENT", "", path + ": the output must be a .gltf or .glb file");
    const fs::path out(path);
    const std::string dir = out.parent_path().string();
    const std::string stem = out.stem().string();
    Json root = asset.json;
    rebaseImageUris(root, asset.base_dir, dir);
    const bool glb = ext == ".glb";
    const std::vector<uint8_t>* bin = nullptr;
    // Refuse to write over the files the asset came from, before writing anything.
    {
      std::vector<std::string> targets = {path};
      if (root.contains("buffers") && root["buffers"].is_array())
        for (size_t i = glb ? 1 : 0; i < root["buffers"].size(); ++i)
          targets.push_back((out.parent_path() / bufferFileName(root["buffers"], i, stem)).string());
      for (const std::string& target : targets)
        for (const std::string& source : asset.source_files)
          if (sameFile(target, source))
            fail("INVALID_ARGUMENT", "", "refusing to write " + target + ": it is " + source +
                                             ", a file the asset was read from (write to another name or folder)");
    }
    if (root.contains("buffers") && root["buffers"].is_array()) {
      Json& buffers = root["buffers"];
      if (buffers.size() != asset.buffers.size()) fail("BUFFER_MISSING", "/buffers", "buffers and their bytes disagree");
      for (size_t i = 0; i < buffers.size(); ++i) {
        if (glb && i == 0) {
          buffers[0].erase("uri");
          bin = &asset.buffers[0];
          continue;
        }
        const std::string file = bufferFileName(buffers, i, stem);
        buffers[i]["uri"] = percentEncodePath(file);
        const std::string filePath = (out.parent_path() / file).string();
        pending.push_back({filePath, writeTemp(filePath, asset.buffers[i].data(), asset.buffers[i].size())});
      }
    }
    std::vector<uint8_t> main;
    if (glb) {
      glbBytes(root, bin, &main);
    } else {
      const std::string text = root.dump(2) + "\n";
      main.assign(text.begin(), text.end());
    }
    pending.insert(pending.begin(), PendingFile{path, writeTemp(path, main.data(), main.size())});
    // Side files first, the main file last: a reader never sees a main file without its data.
    for (size_t i = pending.size(); i-- > 0;) {
      if (std::rename(pending[i].temp.c_str(), pending[i].path.c_str()) != 0)
        fail("IO_ERROR", "", "cannot rename " + pending[i].temp + " to " + pending[i].path + ": " + std::strerror(errno));
      pending[i].temp.clear();
    }
    if (written) {
      written->clear();
      for (const PendingFile& f : pending) written->push_back(f.path);
    }
  });
  for (const PendingFile& f : pending)
    if (!f.temp.empty()) ::unlink(f.temp.c_str());
  return s;
}

Asset assetFromMesh(const wavemesh::Mesh& mesh) {
  Asset asset;
  const size_t n = mesh.vertexCount();
  const int indexType = indexComponentType(kUnsignedShort, n);
  std::vector<uint8_t> positions = floatBytes(mesh.positions);
  std::vector<uint8_t> indices = indexBytes(mesh.indices, indexType);
  std::vector<uint8_t> data = positions;
  while (data.size() % 4) data.push_back(0);
  const size_t indexOffset = data.size();
  data.insert(data.end(), indices.begin(), indices.end());

  Json position = {{"bufferView", 0}, {"componentType", kFloat}, {"count", n}, {"type", "VEC3"}};
  setVec3MinMax(position, mesh.positions);
  Json root = {
      {"asset", {{"version", "2.0"}, {"generator", "gltf-transcode (Wavemesh)"}}},
      {"scene", 0},
      {"scenes", Json::array({Json{{"nodes", Json::array({0})}}})},
      {"nodes", Json::array({Json{{"mesh", 0}}})},
      {"meshes", Json::array({Json{{"primitives", Json::array({Json{{"attributes", {{"POSITION", 0}}}, {"indices", 1}, {"mode", 4}}})}}})},
      {"accessors", Json::array({position, Json{{"bufferView", 1}, {"componentType", indexType}, {"count", mesh.indices.size()}, {"type", "SCALAR"}}})},
      {"bufferViews", Json::array({Json{{"buffer", 0}, {"byteLength", positions.size()}, {"target", kArrayBuffer}},
                                   Json{{"buffer", 0}, {"byteOffset", indexOffset}, {"byteLength", indices.size()}, {"target", kElementArrayBuffer}}})},
      {"buffers", Json::array({Json{{"byteLength", data.size()}}})},
  };
  asset.json = std::move(root);
  asset.buffers.push_back(std::move(data));
  return asset;
}

}  // namespace gltf
}  // namespace wavemesh

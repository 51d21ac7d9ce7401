// wavemesh-make-fuzz-seeds CORPUS OUT: writes the seed inputs of every fuzz target into
// OUT/<target>/ (never into CORPUS), derived from the shared corpus: small meshes as they are
// (with the mesh target's format byte in front) and rewritten as OBJ, ASCII and binary PLY,
// ASCII and binary STL; their Wavemesh streams; the small glTF assets as GLB, as .gltf with
// data URIs, and encoded with EXT_wavemesh_compression (with and without fallback) and
// KHR_draco_mesh_compression; and the round-trip target's byte form of the smallest meshes.
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "mesh_io.h"
#include "wavemesh/gltf.h"
#include "wavemesh/wavemesh.h"

namespace fs = std::filesystem;
namespace gltf = wavemesh::gltf;

namespace {

std::string outDir;
int written = 0;

void save(const std::string& target, const std::string& name, const std::vector<uint8_t>& prefix, const void* data,
          size_t size, size_t limit) {
  if (prefix.size() + size > limit) return;
  fs::create_directories(outDir + "/" + target);
  std::ofstream out(outDir + "/" + target + "/" + name, std::ios::binary);
  out.write(reinterpret_cast<const char*>(prefix.data()), static_cast<std::streamsize>(prefix.size()));
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  ++written;
}
void save(const std::string& target, const std::string& name, const std::vector<uint8_t>& prefix,
          const std::string& bytes, size_t limit) {
  save(target, name, prefix, bytes.data(), bytes.size(), limit);
}
void save(const std::string& target, const std::string& name, const std::vector<uint8_t>& prefix,
          const std::vector<uint8_t>& bytes, size_t limit) {
  save(target, name, prefix, bytes.data(), bytes.size(), limit);
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void appendFloat(std::string* out, float f) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", f);
  *out += b;
}
void appendLE(std::string* out, const void* p, size_t n) { out->append(static_cast<const char*>(p), n); }

std::string asciiStl(const wavemesh::Mesh& m) {
  std::string s = "solid seed\n";
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    s += "facet normal 0 0 0\nouter loop\n";
    for (int c = 0; c < 3; ++c) {
      s += "vertex";
      for (int k = 0; k < 3; ++k) {
        s += ' ';
        appendFloat(&s, m.positions[3 * m.indices[3 * t + c] + k]);
      }
      s += '\n';
    }
    s += "endloop\nendfacet\n";
  }
  return s + "endsolid seed\n";
}

std::string binaryStl(const wavemesh::Mesh& m) {
  std::string s(80, ' ');
  const uint32_t n = static_cast<uint32_t>(m.triangleCount());
  appendLE(&s, &n, 4);
  for (size_t t = 0; t < n; ++t) {
    const float normal[3] = {0, 0, 0};
    appendLE(&s, normal, 12);
    for (int c = 0; c < 3; ++c) appendLE(&s, &m.positions[3 * m.indices[3 * t + c]], 12);
    s += std::string(2, '\0');
  }
  return s;
}

std::string asciiPly(const wavemesh::Mesh& m) {
  std::string s = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(m.vertexCount()) +
                  "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                  std::to_string(m.triangleCount()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (size_t v = 0; v < m.vertexCount(); ++v) {
    for (int k = 0; k < 3; ++k) {
      appendFloat(&s, m.positions[3 * v + k]);
      s += k < 2 ? ' ' : '\n';
    }
  }
  for (size_t t = 0; t < m.triangleCount(); ++t)
    s += "3 " + std::to_string(m.indices[3 * t]) + " " + std::to_string(m.indices[3 * t + 1]) + " " +
         std::to_string(m.indices[3 * t + 2]) + "\n";
  return s;
}

std::string base64(const std::vector<uint8_t>& d) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string s;
  for (size_t i = 0; i < d.size(); i += 3) {
    const uint32_t v = uint32_t{d[i]} << 16 | (i + 1 < d.size() ? uint32_t{d[i + 1]} << 8 : 0) |
                       (i + 2 < d.size() ? uint32_t{d[i + 2]} : 0);
    s += k[v >> 18 & 63];
    s += k[v >> 12 & 63];
    s += i + 1 < d.size() ? k[v >> 6 & 63] : '=';
    s += i + 2 < d.size() ? k[v & 63] : '=';
  }
  return s;
}

// The round-trip target's bytes for `m` (see fuzz_round_trip.cpp), or empty if too large.
std::vector<uint8_t> roundTripBytes(const wavemesh::Mesh& m) {
  if (m.vertexCount() == 0 || m.vertexCount() > 256 || m.triangleCount() > 300) return {};
  float lo = INFINITY, hi = -INFINITY;
  for (float x : m.positions) {
    if (!std::isfinite(x)) return {};
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  const double scale = hi > lo ? 60000.0 / (hi - lo) : 1.0;
  std::vector<uint8_t> b = {4, 0, static_cast<uint8_t>(m.vertexCount() - 1)};
  for (float x : m.positions) {
    const int v = static_cast<int>(std::lround((x - lo) * scale)) - 30000;
    b.push_back(static_cast<uint8_t>(v & 255));
    b.push_back(static_cast<uint8_t>((v >> 8) & 255));
  }
  for (uint32_t i : m.indices) b.push_back(static_cast<uint8_t>(i));
  return b;
}

void meshSeeds(const fs::path& file) {
  const std::string name = file.stem().string();
  const std::string ext = file.extension().string();
  const std::string raw = readFile(file);
  const uint8_t format = ext == ".obj" ? 0 : ext == ".off" ? 1 : ext == ".ply" ? 2 : 3;
  save("fuzz_mesh_read", name + ext, {format}, raw, 64 << 10);
  wavemesh::Mesh mesh;
  std::string error;
  if (!meshio::readMesh(file.string(), &mesh, &error) || mesh.triangleCount() == 0 || mesh.triangleCount() > 20000) return;
  if (mesh.triangleCount() <= 3000) {
    save("fuzz_mesh_read", name + ".ascii.stl", {3}, asciiStl(mesh), 64 << 10);
    save("fuzz_mesh_read", name + ".binary.stl", {3}, binaryStl(mesh), 64 << 10);
    save("fuzz_mesh_read", name + ".ascii.ply", {2}, asciiPly(mesh), 64 << 10);
    const std::string tmp = outDir + "/tmp-" + name;
    for (const char* e : {".ply", ".obj"}) {
      if (meshio::writeMesh(tmp + e, mesh, &error)) save("fuzz_mesh_read", name + ".w" + e, {uint8_t(e[1] == 'p' ? 2 : 0)}, readFile(tmp + e), 64 << 10);
      fs::remove(tmp + e);
    }
  }
  wavemesh::EncodeOptions options;
  options.position_bits = 12;
  options.effort = 0;
  std::vector<uint8_t> stream;
  if (wavemesh::encode(mesh, options, &stream).ok()) {
    save("fuzz_stream_decode", name + ".wmz", {0}, stream, 8 << 10);
    save("fuzz_stream_decode", name + ".l1.wmz", {2}, stream, 8 << 10);
    save("fuzz_stream_decoder", name + ".wmz", {0}, stream, 8 << 10);
    save("fuzz_stream_decoder", name + ".cut.wmz", {2, 0x00, 0x40, 0x00, 0xA0}, stream, 8 << 10);
  }
  const std::vector<uint8_t> rt = roundTripBytes(mesh);
  if (!rt.empty()) save("fuzz_round_trip", name, {}, rt, 64 << 10);
  if (mesh.triangleCount() <= 2000) {
    std::vector<uint8_t> glb;
    if (gltf::serializeGlb(gltf::assetFromMesh(mesh), &glb).ok()) {
      save("fuzz_gltf_read", name + ".glb", {}, glb, 64 << 10);
      save("fuzz_gltf_encode", name + ".glb", {0x38}, glb, 64 << 10);
    }
  }
}

void assetSeeds(const fs::path& file) {
  const std::string name = file.parent_path().filename().string() + "-" + file.stem().string() + file.extension().string();
  gltf::Asset asset;
  if (!gltf::readAsset(file.string(), &asset).ok()) return;
  size_t bytes = 0;
  for (const auto& b : asset.buffers) bytes += b.size();
  if (bytes > (256 << 10)) return;
  std::vector<uint8_t> glb;
  if (!gltf::serializeGlb(asset, &glb).ok()) return;
  save("fuzz_gltf_read", name + ".glb", {}, glb, 64 << 10);
  save("fuzz_gltf_encode", name + ".glb", {0x38}, glb, 64 << 10);
  save("fuzz_gltf_encode", name + ".draco.glb", {0x39}, glb, 64 << 10);
  if (asset.buffers.size() == 1) {
    gltf::Json j = asset.json;
    j["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(asset.buffers[0]);
    save("fuzz_gltf_read", name + ".data.gltf", {}, j.dump(1), 64 << 10);
    save("fuzz_gltf_encode", name + ".data.gltf", {0x3A}, j.dump(), 64 << 10);
  }
  for (int variant = 0; variant < 3; ++variant) {
    gltf::Asset copy = asset;
    gltf::EncodeOptions options;
    options.fallback = variant == 1;
    options.codec = variant == 2 ? gltf::Codec::kDraco : gltf::Codec::kWavemesh;
    options.position_bits = 12;
    if (!gltf::encodeAsset(&copy, options).ok() || copy.buffers.size() > 1) continue;
    std::vector<uint8_t> encoded;
    if (gltf::serializeGlb(copy, &encoded).ok()) {
      save("fuzz_gltf_read", name + ".enc" + std::to_string(variant) + ".glb", {}, encoded, 64 << 10);
      save("fuzz_gltf_encode", name + ".enc" + std::to_string(variant) + ".glb", {0x38}, encoded, 64 << 10);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: wavemesh-make-fuzz-seeds CORPUS OUT\n");
    return 2;
  }
  const fs::path corpus = argv[1];
  outDir = argv[2];
  fs::create_directories(outDir);
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(corpus)) {
    if (e.is_regular_file()) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    const std::string ext = f.extension().string();
    std::error_code ec;
    const auto size = fs::file_size(f, ec);
    if (ec) continue;
    if ((ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl") && size < (2u << 20)) meshSeeds(f);
    if ((ext == ".gltf" || ext == ".glb") && size < (1u << 20)) assetSeeds(f);
    if (ext == ".drc" && size < (64u << 10)) {
      // Draco streams are not Wavemesh streams: the decoder's refusal paths.
      save("fuzz_stream_decode", f.filename().string(), {0}, readFile(f), 64 << 10);
    }
  }
  std::printf("wavemesh-make-fuzz-seeds: %d seed files in %s\n", written, outDir.c_str());
  return written > 0 ? 0 : 1;
}

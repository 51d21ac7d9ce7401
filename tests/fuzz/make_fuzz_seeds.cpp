// wavemesh-make-fuzz-seeds CORPUS OUT: writes the seed inputs of every fuzz target into
// OUT/<target>/ (never into CORPUS), derived from the shared corpus: small meshes as they are
// (with the mesh target's format byte in front) and rewritten as OBJ, ASCII and binary PLY,
// ASCII and binary STL; their Wavemesh streams; the small glTF assets as GLB, as .gltf with
// data URIs, and encoded with EXT_wavemesh_compression (with and without fallback) and
// KHR_draco_mesh_compression; the Wavemesh stream of every primitive of those assets (their
// vertex attributes quantized as the transcoder does by default, and exactly), and of a few
// small generated meshes with seams and every attribute kind; and the round-trip target's
// byte form of the smallest meshes, without and with attributes.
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

#include "mesh_generators.h"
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
// With `attributes`, three attributes derived from the positions follow them (flags: three
// attributes, welded): a kGrid texture coordinate, a kOctahedral normal and kWeights.
std::vector<uint8_t> roundTripBytes(const wavemesh::Mesh& m, bool attributes = false) {
  if (m.vertexCount() == 0 || m.vertexCount() > 256 || m.triangleCount() > 300) return {};
  float lo = INFINITY, hi = -INFINITY;
  for (float x : m.positions) {
    if (!std::isfinite(x)) return {};
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  const double scale = hi > lo ? 60000.0 / (hi - lo) : 1.0;
  std::vector<uint8_t> b = {4, static_cast<uint8_t>(attributes ? 0x38 : 0), static_cast<uint8_t>(m.vertexCount() - 1)};
  std::vector<int> q;
  for (float x : m.positions) {
    const int v = static_cast<int>(std::lround((x - lo) * scale)) - 30000;
    q.push_back(v);
    b.push_back(static_cast<uint8_t>(v & 255));
    b.push_back(static_cast<uint8_t>((v >> 8) & 255));
  }
  if (attributes) {
    const size_t n = m.vertexCount();
    b.insert(b.end(), {6, 1 + 4 * 11});  // kGrid, 2 components, 12 bits
    for (size_t v = 0; v < n; ++v)
      for (int c = 0; c < 2; ++c) {
        const int uv = q[3 * v + c] / 4;
        b.push_back(static_cast<uint8_t>(uv & 255));
        b.push_back(static_cast<uint8_t>((uv >> 8) & 255));
      }
    b.insert(b.end(), {7, 2 * 8});  // kOctahedral, 3 components, 10 bits
    for (size_t v = 0; v < n; ++v)
      for (int c = 0; c < 3; ++c) b.push_back(static_cast<uint8_t>(q[3 * v + c] / 256));
    b.insert(b.end(), {8, 2 + 4 * 6});  // kWeights, 4 components, 8 bits
    for (size_t v = 0; v < n; ++v)
      for (int c = 0; c < 4; ++c) b.push_back(static_cast<uint8_t>(c < 3 ? q[3 * v + c] >> 3 : v));
  }
  for (uint32_t i : m.indices) b.push_back(static_cast<uint8_t>(i));
  return b;
}

template <typename T>
void put(std::vector<uint8_t>* data, T v) {
  const size_t at = data->size();
  data->resize(at + sizeof(T));
  std::memcpy(data->data() + at, &v, sizeof(T));
}

// `base` cut as a glTF exporter cuts a mesh at its UV seams: each triangle belongs to the
// chart of the quadrant of its centroid (x and y signs), and each (vertex, chart) pair is a
// vertex of its own. Every vertex gets every attribute kind: the chart's texture
// coordinates (kGrid, 12 bits), a smooth normal (kOctahedral, 10 bits; `crease`: the
// chart's direction instead, so normals split with the UVs), a tangent with the chart's
// handedness (kOctahedral, 4 components, 8 bits), an RGBA8 colour and four uint16 joints
// (exact), four weights (kWeights, 8 bits) and a float of its own (exact), the last four
// per base vertex so that they agree across a seam.
wavemesh::Mesh withEveryAttribute(const wavemesh::Mesh& base, bool crease) {
  wavemesh::Mesh out;
  using Q = wavemesh::AttributeQuantization;
  out.attributes = {
      {1, wavemesh::kFloat32, 2, false, Q::kGrid, 12, {}},     {2, wavemesh::kFloat32, 3, false, Q::kOctahedral, 10, {}},
      {3, wavemesh::kFloat32, 4, false, Q::kOctahedral, 8, {}}, {4, wavemesh::kUint8, 4, true, Q::kExact, 0, {}},
      {5, wavemesh::kUint16, 4, false, Q::kExact, 0, {}},       {6, wavemesh::kFloat32, 4, false, Q::kWeights, 8, {}},
      {7, wavemesh::kFloat32, 1, false, Q::kExact, 0, {}},
  };
  std::vector<int> vertexOf(base.vertexCount() * 4, -1);
  for (size_t f = 0; f < base.triangleCount(); ++f) {
    float c[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int ax = 0; ax < 3; ++ax) c[ax] += base.positions[3 * base.indices[3 * f + k] + ax];
    const int chart = (c[0] >= 0) + 2 * (c[1] >= 0);
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = base.indices[3 * f + k];
      int& id = vertexOf[4 * v + chart];
      if (id < 0) {
        id = static_cast<int>(out.vertexCount());
        const float* p = &base.positions[3 * v];
        out.positions.insert(out.positions.end(), p, p + 3);
        const uint32_t h = (v + 1) * 2654435761u;
        const float len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        put<float>(&out.attributes[0].data, 0.5f * p[0] + static_cast<float>(chart));
        put<float>(&out.attributes[0].data, 0.5f * p[1] - 0.25f * p[2]);
        for (int ax = 0; ax < 3; ++ax) {
          const float smooth = len > 0 ? p[ax] / len : 0.0f;
          const float creased = ax == 0 ? (chart & 1 ? 0.8f : -0.8f) : ax == 1 ? (chart & 2 ? 0.6f : -0.6f) : 0.0f;
          put<float>(&out.attributes[1].data, crease ? creased : smooth);
        }
        for (float t : {-p[1], p[0], 0.0f, chart & 1 ? -1.0f : 1.0f}) put<float>(&out.attributes[2].data, t);
        float weights[4], sum = 0;
        for (int i = 0; i < 4; ++i) {
          put<uint8_t>(&out.attributes[3].data, static_cast<uint8_t>(h >> (8 * i)));
          put<uint16_t>(&out.attributes[4].data, static_cast<uint16_t>((h >> (4 * i)) % 24));
          sum += weights[i] = i == 3 ? 0.0f : static_cast<float>((h >> (5 * i)) % 97 + 1);
        }
        for (float w : weights) put<float>(&out.attributes[5].data, w / sum);
        put<float>(&out.attributes[6].data, p[0] * p[1] - p[2]);
      }
      out.indices.push_back(static_cast<uint32_t>(id));
    }
  }
  return out;
}

void streamSeeds(const std::string& name, const std::vector<uint8_t>& stream, size_t limit) {
  save("fuzz_stream_decode", name + ".wmz", {0}, stream, limit);
  save("fuzz_stream_decode", name + ".l1.wmz", {2}, stream, limit);
  save("fuzz_stream_decoder", name + ".wmz", {0}, stream, limit);
  save("fuzz_stream_decoder", name + ".cut.wmz", {2, 0x00, 0x40, 0x00, 0xA0}, stream, limit);
}

// Streams of small generated meshes with seams and every attribute kind, welded or not.
void generatedSeeds() {
  struct Case {
    const char* name;
    wavemesh::Mesh base;
    bool crease, weld;
  };
  const Case cases[] = {
      {"ico1-attributes", wavemesh_test::loopSubdividedIcosahedron(1), false, true},
      {"ico1-attributes-crease", wavemesh_test::loopSubdividedIcosahedron(1), true, true},
      {"ico1-attributes-unwelded", wavemesh_test::loopSubdividedIcosahedron(1), false, false},
      {"ico2-attributes", wavemesh_test::loopSubdividedIcosahedron(2), false, true},
      {"torus-attributes", wavemesh_test::torus(8, 6), true, true},
      {"grid-attributes", wavemesh_test::openGrid(6, 5, 3), false, true},
      {"fin-attributes", wavemesh_test::nonManifoldFin(), false, true},
      {"mix-attributes", wavemesh_test::duplicateDegenerateMix(), true, true},
  };
  for (const Case& c : cases) {
    wavemesh::Mesh mesh = withEveryAttribute(c.base, c.crease);
    if (std::string(c.name) == "grid-attributes")  // a plane: centre it so that the quadrants cut it
      for (size_t i = 0; i < mesh.positions.size(); ++i) mesh.positions[i] -= i % 3 == 0 ? 3.0f : i % 3 == 1 ? 2.5f : 0.0f;
    wavemesh::EncodeOptions options;
    options.position_bits = 12;
    options.weld = c.weld;
    std::vector<uint8_t> stream;
    if (wavemesh::encode(mesh, options, &stream).ok()) streamSeeds(c.name, stream, 8 << 10);
    const std::vector<uint8_t> rt = roundTripBytes(c.base, true);
    if (!rt.empty()) save("fuzz_round_trip", c.name, {}, rt, 64 << 10);
  }
}

// The EXT_wavemesh_compression stream of every primitive of an encoded asset (each
// bufferView once), as stream seeds.
void primitiveStreamSeeds(const std::string& name, const gltf::Asset& encoded, size_t limit) {
  const gltf::Json& json = encoded.json;
  if (!json.contains("meshes") || !json.contains("bufferViews")) return;
  std::vector<size_t> seen;
  for (size_t m = 0; m < json["meshes"].size(); ++m) {
    const gltf::Json& primitives = json["meshes"][m].value("primitives", gltf::Json::array());
    for (size_t p = 0; p < primitives.size(); ++p) {
      const gltf::Json& prim = primitives[p];
      if (!prim.contains("extensions") || !prim["extensions"].contains("EXT_wavemesh_compression")) continue;
      const size_t view = prim["extensions"]["EXT_wavemesh_compression"]["bufferView"].get<size_t>();
      if (view >= json["bufferViews"].size()) continue;
      if (std::find(seen.begin(), seen.end(), view) != seen.end()) continue;
      seen.push_back(view);
      const gltf::Json& v = json["bufferViews"][view];
      const size_t buffer = v.value("buffer", size_t{0}), offset = v.value("byteOffset", size_t{0});
      const size_t length = v["byteLength"].get<size_t>();
      if (buffer >= encoded.buffers.size() || offset + length > encoded.buffers[buffer].size()) continue;
      const std::vector<uint8_t> stream(encoded.buffers[buffer].begin() + static_cast<std::ptrdiff_t>(offset),
                                        encoded.buffers[buffer].begin() + static_cast<std::ptrdiff_t>(offset + length));
      streamSeeds(name + ".m" + std::to_string(m) + "p" + std::to_string(p), stream, limit);
    }
  }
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
  if (wavemesh::encode(mesh, options, &stream).ok()) streamSeeds(name, stream, 8 << 10);
  const std::vector<uint8_t> rt = roundTripBytes(mesh);
  if (!rt.empty()) save("fuzz_round_trip", name, {}, rt, 64 << 10);
  const std::vector<uint8_t> rta = roundTripBytes(mesh, true);
  if (!rta.empty()) save("fuzz_round_trip", name + ".attributes", {}, rta, 64 << 10);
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
  for (int variant = 0; variant < 4; ++variant) {
    gltf::Asset copy = asset;
    gltf::EncodeOptions options;
    options.fallback = variant == 1;
    options.codec = variant == 2 ? gltf::Codec::kDraco : gltf::Codec::kWavemesh;
    options.position_bits = 12;
    if (variant == 3) options.normal_bits = options.texcoord_bits = options.color_bits = options.generic_bits = 0;
    if (!gltf::encodeAsset(&copy, options).ok()) continue;
    // The primitives' streams: attributes quantized (variant 0) and exact (variant 3).
    if (variant == 0) primitiveStreamSeeds(name + ".q", copy, 8 << 10);
    if (variant == 3) primitiveStreamSeeds(name + ".x", copy, 8 << 10);
    if (variant == 3 || copy.buffers.size() > 1) continue;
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
  generatedSeeds();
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

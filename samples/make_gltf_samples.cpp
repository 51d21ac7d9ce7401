// wavemesh-make-gltf-samples FOLDER: writes the glTF sample assets of samples/gltf/README.md
// into FOLDER. Every asset is computed here from closed formulas (no randomness), so running
// it again rewrites the same bytes. The assets are plain glTF 2.0 (nothing compressed): the
// inputs of `gltf-transcode encode`.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "sample_folder.h"
#include "wavemesh/gltf.h"

namespace {

using wavemesh::gltf::Json;
constexpr double kPi = 3.14159265358979323846;
constexpr int kUnsignedByte = 5121, kUnsignedShort = 5123, kFloat = 5126;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

// Accumulates buffer views and accessors over one buffer.
class Builder {
 public:
  Builder() {
    root_ = {{"asset", {{"version", "2.0"}, {"generator", "wavemesh-make-gltf-samples"}}}};
    root_["accessors"] = Json::array();
    root_["bufferViews"] = Json::array();
  }
  Json& root() { return root_; }

  int view(const void* data, size_t bytes, int target, int stride = 0) {
    while (bin_.size() % 4) bin_.push_back(0);
    Json v = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", bytes}};
    if (stride) v["byteStride"] = stride;
    if (target) v["target"] = target;
    const uint8_t* p = static_cast<const uint8_t*>(data);
    bin_.insert(bin_.end(), p, p + bytes);
    root_["bufferViews"].push_back(v);
    return static_cast<int>(root_["bufferViews"].size() - 1);
  }

  int accessor(Json a) {
    root_["accessors"].push_back(std::move(a));
    return static_cast<int>(root_["accessors"].size() - 1);
  }

  // Float data, `components` per element; bounds when asked (POSITION, animation inputs).
  int floats(const std::vector<float>& v, int components, bool bounds, int target) {
    const char* types[] = {"", "SCALAR", "VEC2", "VEC3", "VEC4"};
    Json a = {{"bufferView", view(v.data(), v.size() * 4, target)}, {"componentType", kFloat},
              {"count", v.size() / components}, {"type", types[components]}};
    if (bounds) {
      Json lo = Json::array(), hi = Json::array();
      for (int c = 0; c < components; ++c) {
        float mn = INFINITY, mx = -INFINITY;
        for (size_t i = c; i < v.size(); i += components) {
          mn = std::min(mn, v[i]);
          mx = std::max(mx, v[i]);
        }
        lo.push_back(mn);
        hi.push_back(mx);
      }
      a["min"] = lo;
      a["max"] = hi;
    }
    return accessor(a);
  }

  int indices(const std::vector<uint16_t>& v) {
    return accessor({{"bufferView", view(v.data(), v.size() * 2, kElementArrayBuffer)},
                     {"componentType", kUnsignedShort}, {"count", v.size()}, {"type", "SCALAR"}});
  }

  wavemesh::gltf::Asset finish() {
    while (bin_.size() % 4) bin_.push_back(0);
    root_["buffers"] = Json::array({Json{{"byteLength", bin_.size()}}});
    wavemesh::gltf::Asset asset;
    asset.json = root_;
    asset.buffers.push_back(bin_);
    return asset;
  }

 private:
  Json root_;
  std::vector<uint8_t> bin_;
};

void singleNodeScene(Json& root, int meshes) {
  root["scene"] = 0;
  Json nodes = Json::array(), list = Json::array();
  for (int m = 0; m < meshes; ++m) {
    Json n = {{"mesh", m}};
    if (meshes > 1) n["translation"] = Json::array({2.5 * m, 0.0, 0.0});
    nodes.push_back(n);
    list.push_back(m);
  }
  root["nodes"] = nodes;
  root["scenes"] = Json::array({Json{{"nodes", list}}});
}

Json material(const char* name, double r, double g, double b) {
  return {{"name", name}, {"pbrMetallicRoughness", {{"baseColorFactor", {r, g, b, 1.0}}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.6}}}};
}

// A UV sphere: a seam column (u = 0 and u = 1 are distinct vertices at one position) and one
// pole vertex per column, as exporters write them. NORMAL, TEXCOORD_0, uint16 indices.
wavemesh::gltf::Asset uvSphere() {
  const int columns = 48, rows = 24;
  std::vector<float> position, normal, uv;
  for (int r = 0; r <= rows; ++r) {
    const double v = static_cast<double>(r) / rows, theta = v * kPi;
    for (int c = 0; c <= columns; ++c) {
      const double u = static_cast<double>(c) / columns, phi = u * 2 * kPi;
      const double x = std::sin(theta) * std::cos(phi), y = std::cos(theta), z = -std::sin(theta) * std::sin(phi);
      // A gentle bump pattern so that the geometry is not a perfect sphere.
      const double radius = 1.0 + 0.04 * std::sin(5 * phi) * std::sin(3 * theta);
      position.insert(position.end(), {static_cast<float>(radius * x), static_cast<float>(radius * y), static_cast<float>(radius * z)});
      normal.insert(normal.end(), {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)});
      uv.insert(uv.end(), {static_cast<float>(u), static_cast<float>(v)});
    }
  }
  std::vector<uint16_t> index;
  auto id = [&](int r, int c) { return static_cast<uint16_t>(r * (columns + 1) + c); };
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < columns; ++c) {
      if (r > 0) index.insert(index.end(), {id(r, c), id(r + 1, c), id(r, c + 1)});
      if (r + 1 < rows) index.insert(index.end(), {id(r, c + 1), id(r + 1, c), id(r + 1, c + 1)});
    }
  }
  Builder b;
  Json& root = b.root();
  const int p = b.floats(position, 3, true, kArrayBuffer);
  const int n = b.floats(normal, 3, false, kArrayBuffer);
  const int t = b.floats(uv, 2, false, kArrayBuffer);
  const int i = b.indices(index);
  root["meshes"] = Json::array({Json{{"name", "uv-sphere"},
                                     {"primitives", Json::array({Json{{"attributes", {{"POSITION", p}, {"NORMAL", n}, {"TEXCOORD_0", t}}},
                                                                      {"indices", i}, {"material", 0}}})}}});
  root["materials"] = Json::array({material("clay", 0.8, 0.55, 0.4)});
  singleNodeScene(root, 1);
  return b.finish();
}

// A subdivided octahedron pushed to a sphere, with a morph target (POSITION and NORMAL
// displacements into a star shape), an animation of its weight, normalized uint8 COLOR_0
// and a custom float attribute: the attributes a transcoder must carry exactly.
wavemesh::gltf::Asset morphBlob() {
  // Octahedron faces subdivided into n x n triangles on each face.
  const int n = 12;
  const int corners[8][3][3] = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}},    {{0, 1, 0}, {-1, 0, 0}, {0, 0, 1}},
                                {{-1, 0, 0}, {0, -1, 0}, {0, 0, 1}},  {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
                                {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}},   {{-1, 0, 0}, {0, 1, 0}, {0, 0, -1}},
                                {{0, -1, 0}, {-1, 0, 0}, {0, 0, -1}}, {{1, 0, 0}, {0, -1, 0}, {0, 0, -1}}};
  std::vector<float> position, normal, dp, dn, temperature;
  std::vector<uint8_t> color;
  std::vector<uint16_t> index;
  // Vertices shared between faces are welded through a lookup on their lattice coordinates.
  std::vector<std::array<int, 3>> keys;
  auto vertex = [&](const int (*c)[3], int i, int j) {
    std::array<int, 3> k;
    for (int a = 0; a < 3; ++a) k[a] = c[0][a] * (n - i - j) + c[1][a] * i + c[2][a] * j;
    for (size_t v = 0; v < keys.size(); ++v)
      if (keys[v] == k) return static_cast<uint16_t>(v);
    keys.push_back(k);
    double x = k[0], y = k[1], z = k[2];
    const double len = std::sqrt(x * x + y * y + z * z);
    x /= len, y /= len, z /= len;
    position.insert(position.end(), {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)});
    normal.insert(normal.end(), {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)});
    const double spike = 0.35 * std::pow(std::max({std::fabs(x), std::fabs(y), std::fabs(z)}), 8.0);
    dp.insert(dp.end(), {static_cast<float>(spike * x), static_cast<float>(spike * y), static_cast<float>(spike * z)});
    dn.insert(dn.end(), {0.0f, 0.0f, 0.0f});
    color.insert(color.end(), {static_cast<uint8_t>(127.5 + 127.5 * x), static_cast<uint8_t>(127.5 + 127.5 * y),
                               static_cast<uint8_t>(127.5 + 127.5 * z), 255});
    temperature.push_back(static_cast<float>(20.0 + 15.0 * y));
    return static_cast<uint16_t>(keys.size() - 1);
  };
  for (const auto& c : corners) {
    for (int i = 0; i < n; ++i) {
      for (int j = 0; i + j < n; ++j) {
        index.insert(index.end(), {vertex(c, i, j), vertex(c, i + 1, j), vertex(c, i, j + 1)});
        if (i + j + 1 < n) index.insert(index.end(), {vertex(c, i + 1, j), vertex(c, i + 1, j + 1), vertex(c, i, j + 1)});
      }
    }
  }
  Builder b;
  Json& root = b.root();
  const int p = b.floats(position, 3, true, kArrayBuffer);
  const int nn = b.floats(normal, 3, false, kArrayBuffer);
  const int col = b.accessor({{"bufferView", b.view(color.data(), color.size(), kArrayBuffer)}, {"componentType", kUnsignedByte},
                              {"normalized", true}, {"count", color.size() / 4}, {"type", "VEC4"}});
  const int temp = b.floats(temperature, 1, false, kArrayBuffer);
  const int tp = b.floats(dp, 3, true, kArrayBuffer);
  const int tn = b.floats(dn, 3, false, kArrayBuffer);
  const int i = b.indices(index);
  const std::vector<float> times = {0.0f, 1.0f, 2.0f}, weights = {0.0f, 1.0f, 0.0f};
  const int in = b.floats(times, 1, true, 0);
  const int out = b.floats(weights, 1, false, 0);
  root["meshes"] = Json::array({Json{
      {"name", "morph-blob"},
      {"weights", {0.0}},
      {"extras", {{"targetNames", {"star"}}}},
      {"primitives", Json::array({Json{{"attributes", {{"POSITION", p}, {"NORMAL", nn}, {"COLOR_0", col}, {"_TEMPERATURE", temp}}},
                                       {"targets", Json::array({Json{{"POSITION", tp}, {"NORMAL", tn}}})},
                                       {"indices", i},
                                       {"material", 0}}})}}});
  root["materials"] = Json::array({material("vertex colours", 1.0, 1.0, 1.0)});
  root["animations"] = Json::array({Json{{"name", "breathe"},
                                         {"samplers", Json::array({Json{{"input", in}, {"output", out}, {"interpolation", "LINEAR"}}})},
                                         {"channels", Json::array({Json{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}})}}});
  singleNodeScene(root, 1);
  return b.finish();
}

// Every primitive mode in one asset: a triangle strip (a ribbon, indexed), a fan (a disk,
// no indices) whose POSITION accessor is shared with a points primitive, a line loop, and a
// second mesh that draws the ribbon again with another material (identical accessors).
wavemesh::gltf::Asset mixedModes() {
  Builder b;
  Json& root = b.root();
  // Ribbon: a twisted strip of 2 x 41 vertices.
  std::vector<float> ribbon;
  std::vector<uint16_t> strip;
  for (int k = 0; k <= 40; ++k) {
    const double s = k / 40.0, a = s * kPi;
    for (int side = 0; side < 2; ++side) {
      const double w = side ? 0.25 : -0.25;
      ribbon.insert(ribbon.end(), {static_cast<float>(s * 3 - 1.5), static_cast<float>(w * std::cos(a)),
                                   static_cast<float>(w * std::sin(a) + 0.2 * std::sin(4 * a))});
      strip.push_back(static_cast<uint16_t>(2 * k + side));
    }
  }
  // Disk: centre then 33 rim vertices (the last closes the fan at the first's position).
  std::vector<float> disk = {0.0f, 0.0f, 0.0f};
  for (int k = 0; k <= 32; ++k) {
    const double a = 2 * kPi * (k % 32) / 32.0, r = 0.8 + 0.1 * std::cos(6 * a);
    disk.insert(disk.end(), {static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a)), 0.0f});
  }
  std::vector<float> loop;
  for (int k = 0; k < 32; ++k) {
    const double a = 2 * kPi * k / 32.0;
    loop.insert(loop.end(), {static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)), 0.3f});
  }
  const int rp = b.floats(ribbon, 3, true, kArrayBuffer);
  const int ri = b.indices(strip);
  const int dp = b.floats(disk, 3, true, kArrayBuffer);
  const int lp = b.floats(loop, 3, true, kArrayBuffer);
  root["meshes"] = Json::array({
      Json{{"name", "modes"},
           {"primitives", Json::array({Json{{"attributes", {{"POSITION", rp}}}, {"indices", ri}, {"mode", 5}, {"material", 0}},
                                       Json{{"attributes", {{"POSITION", dp}}}, {"mode", 6}, {"material", 1}},
                                       Json{{"attributes", {{"POSITION", dp}}}, {"mode", 0}, {"material", 0}},
                                       Json{{"attributes", {{"POSITION", lp}}}, {"mode", 2}, {"material", 1}}})}},
      Json{{"name", "ribbon again"},
           {"primitives", Json::array({Json{{"attributes", {{"POSITION", rp}}}, {"indices", ri}, {"mode", 5}, {"material", 1}}})}},
  });
  root["materials"] = Json::array({material("red", 0.8, 0.1, 0.1), material("blue", 0.1, 0.2, 0.8)});
  root["extras"] = {{"note", "generated by wavemesh-make-gltf-samples"}};
  singleNodeScene(root, 2);
  return b.finish();
}

struct Sample {
  const char* file;
  wavemesh::gltf::Asset (*make)();
};

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path folder;
  const int rc = wavemesh_samples::prepareOutputFolder(argc, argv, "wavemesh-make-gltf-samples", &folder);
  if (rc != 0) return rc;
  const Sample samples[] = {{"uv-sphere.gltf", uvSphere}, {"morph-blob.glb", morphBlob}, {"mixed-modes.gltf", mixedModes}};
  int failures = 0;
  for (const Sample& s : samples) {
    wavemesh::gltf::Asset asset = s.make();
    asset.base_dir = folder.string();
    std::vector<std::string> written;
    const wavemesh::gltf::Status status = wavemesh::gltf::writeAsset(asset, (folder / s.file).string(), &written);
    if (!status.ok()) {
      std::fprintf(stderr, "%s: %s\n", s.file, status.error.text().c_str());
      ++failures;
      continue;
    }
    for (const std::string& w : written) std::printf("%s\n", w.c_str());
  }
  return failures == 0 ? 0 : 1;
}

// Tests of transcoder/mesh_io: every reader (OBJ, OFF, PLY ascii / binary both endians, STL
// binary / ascii), the writers' bit-exact round trips, and every error path. Files are
// written only under a fresh directory in std::filesystem::temp_directory_path().
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "mesh_io.h"
#include "wavemesh/wavemesh.h"

namespace {

namespace fs = std::filesystem;
using wavemesh::Mesh;

bool hostIsLittleEndian() {
  const uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

uint32_t floatBits(float f) {
  uint32_t b;
  std::memcpy(&b, &f, 4);
  return b;
}

float bitsFloat(uint32_t b) {
  float f;
  std::memcpy(&f, &b, 4);
  return f;
}

// Appends scalars in a chosen byte order, to build binary PLY and STL files by hand.
struct ByteWriter {
  bool big = false;
  std::string bytes;

  template <typename T>
  void put(T v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (big == hostIsLittleEndian()) std::reverse(b, b + sizeof(T));
    bytes.append(reinterpret_cast<const char*>(b), sizeof(T));
  }
  // A value written as the PLY type `type`.
  void putAs(const std::string& type, double v) {
    if (type == "char" || type == "int8") put(static_cast<int8_t>(v));
    else if (type == "uchar" || type == "uint8") put(static_cast<uint8_t>(v));
    else if (type == "short" || type == "int16") put(static_cast<int16_t>(v));
    else if (type == "ushort" || type == "uint16") put(static_cast<uint16_t>(v));
    else if (type == "int" || type == "int32") put(static_cast<int32_t>(v));
    else if (type == "uint" || type == "uint32") put(static_cast<uint32_t>(v));
    else if (type == "float" || type == "float32") put(static_cast<float>(v));
    else if (type == "double" || type == "float64") put(v);
    else ADD_FAILURE() << "bad type " << type;
  }
};

const std::vector<std::string>& allPlyTypes() {
  static const std::vector<std::string> types = {
      "char",  "uchar", "short", "ushort", "int",   "uint",   "float",   "double",
      "int8",  "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
  return types;
}

bool plyTypeIsSigned(const std::string& t) {
  return t == "char" || t == "int8" || t == "short" || t == "int16" || t == "int" ||
         t == "int32" || t == "float" || t == "float32" || t == "double" || t == "float64";
}

class MeshIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static int counter = 0;
    std::random_device rd;
    dir_ = fs::temp_directory_path() /
           ("mesh_io_test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-" +
            std::to_string(rd()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  std::string write(const std::string& name, const std::string& contents) const {
    std::string p = path(name);
    std::ofstream f(p, std::ios::binary);
    f.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    EXPECT_TRUE(f.good()) << p;
    return p;
  }

  // Reads a file that must load; reports the error otherwise.
  Mesh mustRead(const std::string& p, meshio::ReadReport* report = nullptr) const {
    Mesh mesh;
    std::string error;
    meshio::ReadReport local;
    bool ok = meshio::readMesh(p, &mesh, &error, report ? report : &local);
    EXPECT_TRUE(ok) << error;
    return mesh;
  }

  // Reads a file that must fail: returns the message, which must name the file.
  std::string mustFail(const std::string& p) const {
    Mesh mesh;
    mesh.positions = {1, 2, 3};
    mesh.indices = {0, 0, 0};
    std::string error;
    bool ok = meshio::readMesh(p, &mesh, &error);
    EXPECT_FALSE(ok) << p << " loaded with " << mesh.vertexCount() << " vertices";
    EXPECT_NE(error.find(p), std::string::npos) << "message does not name the file: " << error;
    EXPECT_TRUE(mesh.positions.empty() && mesh.indices.empty()) << "mesh not cleared on failure";
    return error;
  }

  std::vector<std::string> listDir() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path dir_;
};

void expectPositions(const Mesh& m, const std::vector<float>& expected) {
  ASSERT_EQ(m.positions.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(floatBits(m.positions[i]), floatBits(expected[i]))
        << "coordinate " << i << ": " << m.positions[i] << " vs " << expected[i];
  }
}

void expectIndices(const Mesh& m, const std::vector<uint32_t>& expected) {
  EXPECT_EQ(m.indices, expected);
}

::testing::AssertionResult contains(const std::string& haystack, const std::string& needle) {
  if (haystack.find(needle) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << haystack << "' does not contain '" << needle << "'";
}

// ==========================================================================================
// OBJ

TEST_F(MeshIoTest, ObjAllFaceSyntaxesAndIgnoredLines) {
  std::string p = write("a.obj",
                        "# a comment\r\n"
                        "mtllib a.mtl\r\n"
                        "o object\r\n"
                        "g group\r\n"
                        "v 0 0 0\r\n"
                        "v 1.5 -2 3e2 1.0\r\n"  // optional w
                        "v +0.25 .5 -7\r\n"
                        "v 4 5 6\r\n"
                        "vt 0.5 0.5\r\n"
                        "vn 0 0 1\r\n"
                        "s off\r\n"
                        "usemtl red\r\n"
                        "\r\n"
                        "f 1 2 3\r\n"
                        "f 1/1 2/1 4/1\r\n"
                        "f 2//1 3//1 4//1 # trailing comment\r\n"
                        "f 4/1/1 3/1/1 1/1/1\r\n"
                        "l 1 2\r\n");
  meshio::ReadReport report;
  Mesh m = mustRead(p, &report);
  expectPositions(m, {0, 0, 0, 1.5f, -2, 300, 0.25f, 0.5f, -7, 4, 5, 6});
  expectIndices(m, {0, 1, 2, 0, 1, 3, 1, 2, 3, 3, 2, 0});
  EXPECT_EQ(report.format, "OBJ");
  EXPECT_EQ(report.faces, 4u);
  EXPECT_EQ(report.polygons, 0u);
}

TEST_F(MeshIoTest, ObjNegativeIndicesAreRelativeToVerticesSoFar) {
  std::string p = write("neg.obj",
                        "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                        "f -3 -2 -1\n"
                        "v 1 1 0\n"
                        "f -1/-1/-1 -2//-2 -4\n"
                        "f 4 -2 1\n");
  Mesh m = mustRead(p);
  EXPECT_EQ(m.vertexCount(), 4u);
  expectIndices(m, {0, 1, 2, 3, 2, 0, 3, 2, 0});
}

TEST_F(MeshIoTest, ObjPolygonsAreFannedKeepingOrientation) {
  std::string p = write("poly.obj",
                        "v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\n"
                        "f 1 2 3 4 5\n"
                        "f 5/1 4/1 3/1 2/1\n");
  meshio::ReadReport report;
  Mesh m = mustRead(p, &report);
  expectIndices(m, {0, 1, 2, 0, 2, 3, 0, 3, 4, 4, 3, 2, 4, 2, 1});
  EXPECT_EQ(report.faces, 2u);
  EXPECT_EQ(report.polygons, 2u);
}

TEST_F(MeshIoTest, ObjVertexColoursAndForwardReferencesAreAccepted) {
  std::string p = write("fwd.obj",
                        "f 1 2 3\n"
                        "v 0 0 0 1 0 0\n"
                        "v 1 0 0 0 1 0\n"
                        "v 0 1 0 0 0 1\n");
  Mesh m = mustRead(p);
  EXPECT_EQ(m.vertexCount(), 3u);
  expectIndices(m, {0, 1, 2});
}

TEST_F(MeshIoTest, ObjOldMacLineEndings) {
  Mesh m = mustRead(write("mac.obj", "v 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 3\r"));
  EXPECT_EQ(m.vertexCount(), 3u);
  expectIndices(m, {0, 1, 2});
}

TEST_F(MeshIoTest, ObjNoTrailingNewline) {
  Mesh m = mustRead(write("nonl.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3"));
  expectIndices(m, {0, 1, 2});
}

TEST_F(MeshIoTest, ObjErrorsNameTheLine) {
  const std::string verts = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";  // lines 1-3
  struct Case {
    std::string body;
    std::string line;
    std::string words;
  };
  const std::vector<Case> cases = {
      {"f 1 2\n", ":4:", "at least 3"},
      {"f 1\n", ":4:", "at least 3"},
      {"f\n", ":4:", "at least 3"},
      {"f 1 2 0\n", ":4:", "index 0"},
      {"f 1 2 4\n", ":4:", "out of range"},
      {"f 1 2 3\nf 1 2 99\nf 1 2 3\n", ":5:", "out of range"},
      {"f -4 -1 -2\n", ":4:", "out of range"},
      {"f 1 2 3x\n", ":4:", "malformed"},
      {"f 1 2 3.0\n", ":4:", "malformed"},
      {"f 1 2/x 3\n", ":4:", "malformed"},
      {"f 1 2/1/1/1 3\n", ":4:", "malformed"},
      {"f 1 2 99999999999999999999999\n", ":4:", "malformed"},
      {"v 1 2 x\n", ":4:", "malformed number"},
      {"v 1 2\n", ":4:", "3 coordinates"},
      {"v 1 2 3 w\n", ":4:", "malformed number"},
      {"v 1..0 2 3\n", ":4:", "malformed number"},
      {"v 1 2 --3\n", ":4:", "malformed number"},
      {"v 1 2 +-3\n", ":4:", "malformed number"},
      {"v 0x10 2 3\n", ":4:", "malformed number"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].body);
    std::string p = write("bad" + std::to_string(i) + ".obj", verts + cases[i].body);
    std::string e = mustFail(p);
    EXPECT_TRUE(contains(e, p + cases[i].line));
    EXPECT_TRUE(contains(e, cases[i].words));
  }
}

// ==========================================================================================
// OFF

TEST_F(MeshIoTest, OffPolygonsCommentsAndColours) {
  std::string p = write("poly.off",
                        "OFF\n"
                        "# made by hand\n"
                        "\n"
                        "6 3 0   # counts\n"
                        "0 0 0\n"
                        "1 0 0\n"
                        "1 1 0\n"
                        "0 1 0\n"
                        "2 0 0 # a comment after a vertex\n"
                        "2.5 1e-3 -0\n"
                        "4 0 1 2 3\n"
                        "3 1 4 2 255 0 0\n"  // with a colour
                        "5 0 1 4 5 3\n");
  meshio::ReadReport report;
  Mesh m = mustRead(p, &report);
  expectPositions(m, {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, 0, 0, 2.5f, 1e-3f, -0.0f});
  expectIndices(m, {0, 1, 2, 0, 2, 3, 1, 4, 2, 0, 1, 4, 0, 4, 5, 0, 5, 3});
  EXPECT_EQ(report.format, "OFF");
  EXPECT_EQ(report.faces, 3u);
  EXPECT_EQ(report.polygons, 2u);
}

TEST_F(MeshIoTest, OffHeaderVariants) {
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  struct Case {
    std::string name, text;
  };
  const std::vector<Case> cases = {
      {"noheader.off", "3 1 0\n" + body},
      {"noedges.off", "OFF\n3 1\n" + body},
      {"sameline.off", "OFF 3 1 0\n" + body},
      {"crlf.off", "OFF\r\n3 1 0\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n3 0 1 2\r\n"},
      {"coff.off", "COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2\n"},
      {"noff.off", "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n"},
      {"stcnoff.off", "STCNOFF\n3 1 0\n0 0 0 0 0 1 1 1 1 1 0 0\n1 0 0 0 0 1 1 1 1 1 0 0\n"
                      "0 1 0 0 0 1 1 1 1 1 0 0\n3 0 1 2\n"},
      {"4off.off", "4OFF\n3 1 0\n0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2\n"},
      {"ndim.off", "nOFF\n3\n3 1 0\n" + body},
      {"comment-first.off", "# leading comment\nOFF\n3 1 0\n" + body},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    Mesh m = mustRead(write(c.name, c.text));
    expectPositions(m, {0, 0, 0, 1, 0, 0, 0, 1, 0});
    expectIndices(m, {0, 1, 2});
  }
}

TEST_F(MeshIoTest, OffOneVertexNoFaces) {
  Mesh m = mustRead(write("empty.off", "OFF\n1 0 0\n0 0 0\n"));
  EXPECT_EQ(m.vertexCount(), 1u);
  EXPECT_EQ(m.triangleCount(), 0u);
}

TEST_F(MeshIoTest, OffNanAndInfinityLoad) {
  // The reader keeps what the file says; rejecting non-finite values is the codec's job.
  Mesh m = mustRead(write("nan.off", "OFF\n3 1 0\nnan 0 0\n1 inf 0\n0 1 -inf\n3 0 1 2\n"));
  ASSERT_EQ(m.vertexCount(), 3u);
  EXPECT_TRUE(std::isnan(m.positions[0]));
  EXPECT_EQ(m.positions[4], std::numeric_limits<float>::infinity());
  EXPECT_EQ(m.positions[8], -std::numeric_limits<float>::infinity());
}

TEST_F(MeshIoTest, OffNumbersBeyondFloatRangeRoundLikeStrtof) {
  Mesh m = mustRead(write("range.off", "OFF\n3 1 0\n1e39 -1e39 1e-50\n1e-40 0 0\n0 1 0\n3 0 1 2\n"));
  ASSERT_EQ(m.vertexCount(), 3u);
  EXPECT_EQ(m.positions[0], std::numeric_limits<float>::infinity());
  EXPECT_EQ(m.positions[1], -std::numeric_limits<float>::infinity());
  EXPECT_EQ(m.positions[2], 0.0f);
  EXPECT_EQ(m.positions[3], std::strtof("1e-40", nullptr));  // a subnormal
  EXPECT_GT(m.positions[3], 0.0f);
}

TEST_F(MeshIoTest, OffErrorsNameTheLine) {
  struct Case {
    std::string text;
    std::string line;
    std::string words;
  };
  const std::vector<Case> cases = {
      {"", "", "empty"},
      {"OFF\n", "", "no vertex/face counts"},
      {"OFF\n3\n", ":2:", "missing face count"},
      {"OFF\nx 1 0\n", ":2:", "malformed vertex count"},
      {"OFF\n-3 1 0\n", ":2:", "malformed vertex count"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n", ":4:", "2 of 3 vertices"},
      {"OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", ":6:", "1 of 2 faces"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", ":6:", "out of range"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", ":6:", "out of range"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", ":6:", "at least 3"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n", ":6:", "3 of its 4"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2.5\n", ":6:", "malformed vertex index"},
      {"OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n", ":4:", "malformed number"},
      {"OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n", ":4:", "3 coordinates"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\nthree 0 1 2\n", ":6:", "malformed face size"},
      {"XOFF\n3 1 0\n", ":1:", "unknown OFF header"},
      {"PLY\n3 1 0\n", ":1:", "expected an OFF header"},
      {"OFF BINARY\n3 1 0\n", ":1:", "binary OFF"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].text);
    std::string p = write("bad" + std::to_string(i) + ".off", cases[i].text);
    std::string e = mustFail(p);
    if (!cases[i].line.empty()) {
      EXPECT_TRUE(contains(e, p + cases[i].line));
    }
    EXPECT_TRUE(contains(e, cases[i].words));
  }
}

// ==========================================================================================
// PLY

// A PLY with unused elements and properties (scalars and lists) all around the ones we read.
std::string plyWithExtras(const std::string& format) {
  const bool ascii = format == "ascii";
  ByteWriter w;
  w.big = format == "binary_big_endian";
  std::string header =
      "ply\n"
      "format " + format + " 1.0\n"
      "comment extras everywhere\n"
      "obj_info nothing\n"
      "element material 2\n"
      "property uchar red\n"
      "property list uchar float coeffs\n"
      "property double weight\n"
      "element vertex 4\n"
      "property float nx\n"
      "property float x\n"
      "property list ushort int neighbours\n"
      "property float y\n"
      "property float z\n"
      "property uchar confidence\n"
      "element face 2\n"
      "property uchar flags\n"
      "property list uchar int vertex_indices\n"
      "property list uchar float texcoord\n"
      "element edge 1\n"
      "property int vertex1\n"
      "property int vertex2\n"
      "end_header\n";
  std::ostringstream text;
  // materials
  if (ascii) {
    text << "1 2 0.5 0.25 7\n"
         << "2 0 8\n";
  } else {
    w.put<uint8_t>(1); w.put<uint8_t>(2); w.put<float>(0.5f); w.put<float>(0.25f); w.put<double>(7);
    w.put<uint8_t>(2); w.put<uint8_t>(0); w.put<double>(8);
  }
  const float xyz[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0.5f}, {0, 1, -0.125f}};
  for (int v = 0; v < 4; ++v) {
    if (ascii) {
      text << "9 " << xyz[v][0] << " 2 " << v << " " << v + 1 << " " << xyz[v][1] << " "
           << xyz[v][2] << " 200\n";
    } else {
      w.put<float>(9);
      w.put<float>(xyz[v][0]);
      w.put<uint16_t>(2); w.put<int32_t>(v); w.put<int32_t>(v + 1);
      w.put<float>(xyz[v][1]);
      w.put<float>(xyz[v][2]);
      w.put<uint8_t>(200);
    }
  }
  // a quad and a triangle
  if (ascii) {
    text << "0 4 0 1 2 3 2 0.5 0.5\n"
         << "1 3 1 3 2 0\n"
         << "0 1\n";
  } else {
    w.put<uint8_t>(0); w.put<uint8_t>(4);
    for (int i : {0, 1, 2, 3}) w.put<int32_t>(i);
    w.put<uint8_t>(2); w.put<float>(0.5f); w.put<float>(0.5f);
    w.put<uint8_t>(1); w.put<uint8_t>(3);
    for (int i : {1, 3, 2}) w.put<int32_t>(i);
    w.put<uint8_t>(0);
    w.put<int32_t>(0); w.put<int32_t>(1);
  }
  return header + (ascii ? text.str() : w.bytes);
}

TEST_F(MeshIoTest, PlyAllFormatsSkipUnusedElementsAndProperties) {
  for (std::string format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    SCOPED_TRACE(format);
    meshio::ReadReport report;
    Mesh m = mustRead(write(format + ".ply", plyWithExtras(format)), &report);
    expectPositions(m, {0, 0, 0, 1, 0, 0, 1, 1, 0.5f, 0, 1, -0.125f});
    expectIndices(m, {0, 1, 2, 0, 2, 3, 1, 3, 2});
    EXPECT_EQ(report.format, "PLY " + format);
    EXPECT_EQ(report.faces, 2u);
    EXPECT_EQ(report.polygons, 1u);
  }
}

TEST_F(MeshIoTest, PlyCrlfHeaderAndVertexIndexName) {
  std::string text =
      "ply\r\nformat ascii 1.0\r\nelement vertex 3\r\nproperty float x\r\nproperty float y\r\n"
      "property float z\r\nelement face 1\r\nproperty list uchar uint vertex_index\r\n"
      "end_header\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n3 2 1 0\r\n";
  Mesh m = mustRead(write("crlf.ply", text));
  expectIndices(m, {2, 1, 0});

  ByteWriter w;
  std::string header =
      "ply\r\nformat binary_little_endian 1.0\r\nelement vertex 3\r\nproperty float x\r\n"
      "property float y\r\nproperty float z\r\nelement face 1\r\n"
      "property list uchar int vertex_index\r\nend_header\r\n";
  for (float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) w.put(f);
  w.put<uint8_t>(3);
  for (int32_t i : {0, 2, 1}) w.put(i);
  Mesh b = mustRead(write("crlf-bin.ply", header + w.bytes));
  expectPositions(b, {0, 0, 0, 1, 0, 0, 0, 1, 0});
  expectIndices(b, {0, 2, 1});
}

// Builds a one-quad PLY with x y z of `coord_type` and the face list of the given types.
std::string plyTyped(const std::string& format, const std::string& coord_type,
                     const std::string& count_type, const std::string& index_type,
                     const std::vector<double>& coords) {
  const bool ascii = format == "ascii";
  std::string out = "ply\nformat " + format + " 1.0\nelement vertex 4\n";
  for (const char* axis : {"x", "y", "z"}) out += "property " + coord_type + " " + axis + "\n";
  out += "element face 1\nproperty list " + count_type + " " + index_type +
         " vertex_indices\nend_header\n";
  ByteWriter w;
  w.big = format == "binary_big_endian";
  std::ostringstream text;
  text.precision(17);
  for (double c : coords) {
    if (ascii) {
      text << c << " ";
    } else {
      w.putAs(coord_type, c);
    }
  }
  if (ascii) {
    text << "\n4 3 2 1 0\n";
  } else {
    w.putAs(count_type, 4);
    for (int i : {3, 2, 1, 0}) w.putAs(index_type, i);
  }
  return out + (ascii ? text.str() : w.bytes);
}

TEST_F(MeshIoTest, PlyEveryScalarTypeForCoordinates) {
  int n = 0;
  for (std::string format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    for (const std::string& type : allPlyTypes()) {
      SCOPED_TRACE(format + " " + type);
      std::vector<double> coords = {0, 1, 2, 3, 4, 5, 100, 127, 6, 7, 8, 9};
      if (plyTypeIsSigned(type)) coords[8] = -6;
      if (type == "float" || type == "float32" || type == "double" || type == "float64") {
        coords[9] = 0.1;  // float: 0.1f; double: the double nearest 0.1, then to float
      }
      Mesh m = mustRead(write("t" + std::to_string(n++) + ".ply",
                              plyTyped(format, type, "uchar", "int", coords)));
      std::vector<float> expected;
      for (double c : coords) expected.push_back(static_cast<float>(c));
      expectPositions(m, expected);
      expectIndices(m, {3, 2, 1, 3, 1, 0});
    }
  }
}

TEST_F(MeshIoTest, PlyEveryListCountAndIndexType) {
  int n = 0;
  for (std::string format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    for (const std::string& count_type : allPlyTypes()) {
      for (const std::string& index_type : allPlyTypes()) {
        SCOPED_TRACE(format + " list " + count_type + " " + index_type);
        Mesh m = mustRead(write("l" + std::to_string(n++) + ".ply",
                                plyTyped(format, "float", count_type, index_type,
                                         {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0})));
        expectIndices(m, {3, 2, 1, 3, 1, 0});
      }
    }
  }
}

TEST_F(MeshIoTest, PlyFloatCoordinatesAreBitExact) {
  const std::vector<uint32_t> bits = {0x00000000u, 0x80000000u, 0x00000001u, 0x007fffffu,
                                      0x00800000u, 0x7f7fffffu, 0xff7fffffu, 0x3dcccccdu,
                                      0x7f800000u, 0xff800000u, 0x12345678u, 0x9abcdef0u};
  for (std::string format : {"binary_little_endian", "binary_big_endian"}) {
    SCOPED_TRACE(format);
    ByteWriter w;
    w.big = format == "binary_big_endian";
    for (uint32_t b : bits) w.put(bitsFloat(b));
    w.put<uint8_t>(3);
    for (int32_t i : {0, 1, 2}) w.put(i);
    std::string header = "ply\nformat " + format +
                         " 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                         "property float z\nelement face 1\nproperty list uchar int "
                         "vertex_indices\nend_header\n";
    Mesh m = mustRead(write(format + ".ply", header + w.bytes));
    ASSERT_EQ(m.positions.size(), bits.size());
    for (size_t i = 0; i < bits.size(); ++i) EXPECT_EQ(floatBits(m.positions[i]), bits[i]) << i;
  }
}

TEST_F(MeshIoTest, PlyFaceBeforeVertexAndNoFaceElement) {
  std::string text =
      "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
      "3 0 1 2\n0 0 0\n1 0 0\n0 1 0\n";
  Mesh m = mustRead(write("facefirst.ply", text));
  EXPECT_EQ(m.vertexCount(), 3u);
  expectIndices(m, {0, 1, 2});

  std::string cloud =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n1 2 3\n4 5 6\n";
  Mesh c = mustRead(write("cloud.ply", cloud));
  expectPositions(c, {1, 2, 3, 4, 5, 6});
  EXPECT_EQ(c.triangleCount(), 0u);
}

TEST_F(MeshIoTest, PlyTruncatedBinaryFailsAtEveryLength) {
  for (std::string format : {"binary_little_endian", "binary_big_endian"}) {
    const std::string full = plyWithExtras(format);
    const size_t header = full.find("end_header\n") + 11;
    for (size_t len = 0; len < full.size(); ++len) {
      SCOPED_TRACE(format + " cut at " + std::to_string(len));
      std::string e = mustFail(write("cut.ply", full.substr(0, len)));
      if (len >= header) {
        EXPECT_TRUE(contains(e, "binary data ends inside"));
      }
    }
    // Trailing bytes after the last element are tolerated.
    mustRead(write("long.ply", full + "xyz"));
  }
}

TEST_F(MeshIoTest, PlyErrors) {
  const std::string vhead =
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string fhead = "element face 1\nproperty list uchar int vertex_indices\n";
  const std::string verts = "0 0 0\n1 0 0\n0 1 0\n";
  struct Case {
    std::string text;
    std::string words;
  };
  const std::vector<Case> cases = {
      {"", "not a PLY file"},
      {"plyx\n", "not a PLY file"},
      {"OFF\n3 1 0\n", "not a PLY file"},
      {"ply\nformat ascii 1.0\n" + vhead, "without 'end_header'"},
      {"ply\n" + vhead + fhead + "end_header\n" + verts + "3 0 1 2\n", "no format line"},
      {"ply\nformat utf8 1.0\n" + vhead + "end_header\n", "unknown PLY format"},
      {"ply\nformat ascii 2.0\n" + vhead + "end_header\n", "unsupported PLY version"},
      {"ply\nformat ascii 1.0\nelement vertex many\nend_header\n", "malformed element count"},
      {"ply\nformat ascii 1.0\nproperty float x\nend_header\n", "property before any element"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n",
       "unknown PLY type"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar x\nend_header\n",
       "malformed list property"},
      {"ply\nformat ascii 1.0\nbogus line\nend_header\n", "unknown PLY header line"},
      {"ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int vertex_indices\n"
       "end_header\n", "no 'vertex' element"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
       "end_header\n0 0\n", "no property 'z'"},
      {"ply\nformat ascii 1.0\n" + vhead + "element face 1\nproperty list uchar int indices\n"
       "end_header\n" + verts + "3 0 1 2\n", "no 'vertex_indices'"},
      {"ply\nformat ascii 1.0\n" + vhead + "element face 1\nproperty int vertex_indices\n"
       "end_header\n" + verts + "3\n", "not a list"},
      {"ply\nformat ascii 1.0\n" + vhead + fhead + "end_header\n" + verts + "3 0 1 3\n",
       "out of range"},
      {"ply\nformat ascii 1.0\n" + vhead + fhead + "end_header\n" + verts + "3 0 -1 2\n",
       "out of range"},
      {"ply\nformat ascii 1.0\n" + vhead + fhead + "end_header\n" + verts + "2 0 1\n",
       "at least 3"},
      {"ply\nformat ascii 1.0\n" + vhead + fhead + "end_header\n" + verts + "3 0 1\n",
       "file ends inside element 'face'"},
      {"ply\nformat ascii 1.0\n" + vhead + fhead + "end_header\n0 0 0\n1 0 0\n0 1\n",
       "file ends inside element 'vertex'"},
      {"ply\nformat ascii 1.0\n" + vhead + fhead + "end_header\n" + verts + "3 0 +-1 2\n",
       "malformed integer"},
      {"ply\nformat ascii 1.0\n" + vhead + fhead + "end_header\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n",
       "malformed number 'x'"},
      {"ply\nformat ascii 1.0\n" + vhead + fhead + "end_header\n" + verts + "3 0 1.5 2\n",
       "malformed integer"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].text);
    std::string e = mustFail(write("bad" + std::to_string(i) + ".ply", cases[i].text));
    EXPECT_TRUE(contains(e, cases[i].words));
  }
  // ASCII data errors name the line.
  std::string p = write("line.ply", "ply\nformat ascii 1.0\n" + vhead + fhead + "end_header\n" +
                                        "0 0 0\n1 0 0\n0 oops 0\n3 0 1 2\n");
  EXPECT_TRUE(contains(mustFail(p), p + ":12:"));
}

TEST_F(MeshIoTest, PlyBinaryIndexErrors) {
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\nproperty list uchar int "
      "vertex_indices\nend_header\n";
  auto build = [&](std::vector<int32_t> face, uint8_t count) {
    ByteWriter w;
    for (int i = 0; i < 9; ++i) w.put<float>(static_cast<float>(i));
    w.put(count);
    for (int32_t v : face) w.put(v);
    return header + w.bytes;
  };
  EXPECT_TRUE(contains(mustFail(write("a.ply", build({0, 1, 3}, 3))), "out of range"));
  EXPECT_TRUE(contains(mustFail(write("b.ply", build({0, -1, 2}, 3))), "out of range"));
  EXPECT_TRUE(contains(mustFail(write("c.ply", build({0, 1}, 2))), "at least 3"));
  // A float index that is not an integer.
  ByteWriter w;
  for (int i = 0; i < 9; ++i) w.put<float>(0);
  w.put<uint8_t>(3);
  for (float v : {0.f, 1.5f, 2.f}) w.put(v);
  std::string fheader = header;
  fheader.replace(fheader.find("uchar int"), 9, "uchar float");
  EXPECT_TRUE(contains(mustFail(write("d.ply", fheader + w.bytes)), "non-integer"));
  // A huge vertex count with no data behind it fails cleanly (no giant allocation).
  std::string huge = header;
  huge.replace(huge.find("vertex 3"), 8, "vertex 4000000000");
  EXPECT_TRUE(contains(mustFail(write("e.ply", huge)), "ends inside element 'vertex'"));
  std::string huger = header;
  huger.replace(huger.find("vertex 3"), 8, "vertex 99999999999");
  EXPECT_TRUE(contains(mustFail(write("f.ply", huger)), "too many vertices"));
}

// ==========================================================================================
// STL

// Two triangles sharing an edge: (a b c) and (c b d).
const float kStlTris[2][3][3] = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},
                                 {{0, 1, 0}, {1, 0, 0}, {1, 1, 0}}};

std::string binaryStl(const std::string& header80, const float tris[][3][3], uint32_t n,
                      uint32_t announced) {
  ByteWriter w;
  std::string h = header80;
  h.resize(80, '\0');
  w.bytes = h;
  w.put(announced);
  for (uint32_t t = 0; t < n; ++t) {
    for (int i = 0; i < 3; ++i) w.put<float>(0.5f);  // normal, ignored
    for (int c = 0; c < 3; ++c) {
      for (int i = 0; i < 3; ++i) w.put<float>(tris[t][c][i]);
    }
    w.put<uint16_t>(0);
  }
  return w.bytes;
}

TEST_F(MeshIoTest, StlBinaryWeldsInFirstSeenOrder) {
  // The header starting with "solid" must not make it ASCII.
  for (std::string header : {std::string("binary stl"), std::string("solid but binary")}) {
    SCOPED_TRACE(header);
    meshio::ReadReport report;
    Mesh m = mustRead(write("b.stl", binaryStl(header, kStlTris, 2, 2)), &report);
    expectPositions(m, {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0});
    expectIndices(m, {0, 1, 2, 2, 1, 3});
    EXPECT_EQ(report.format, "STL binary");
    EXPECT_EQ(report.faces, 2u);
    EXPECT_EQ(report.welded, 2u);
  }
}

TEST_F(MeshIoTest, StlWeldsOnlyExactlyEqualPositions) {
  const float eps = std::nextafter(1.0f, 2.0f);
  const float tris[2][3][3] = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},
                               {{-0.0f, 0, 0}, {eps, 0, 0}, {0, 1, -0.0f}}};
  Mesh m = mustRead(write("w.stl", binaryStl("x", tris, 2, 2)));
  // -0 equals 0 (first-seen value kept); 1 and its successor do not.
  expectPositions(m, {0, 0, 0, 1, 0, 0, 0, 1, 0, eps, 0, 0});
  expectIndices(m, {0, 1, 2, 0, 3, 2});
}

TEST_F(MeshIoTest, StlBinaryWrongSizeFails) {
  const std::string good = binaryStl("x", kStlTris, 2, 2);
  EXPECT_TRUE(contains(mustFail(write("short.stl", good.substr(0, good.size() - 1))), "truncated"));
  EXPECT_TRUE(contains(mustFail(write("long.stl", good + "x")), "2 triangles"));
  EXPECT_TRUE(contains(mustFail(write("count.stl", binaryStl("x", kStlTris, 2, 3))), "3 triangles"));
  EXPECT_TRUE(contains(mustFail(write("huge.stl", binaryStl("x", kStlTris, 2, 0xffffffffu))),
                       "truncated"));
  EXPECT_TRUE(contains(mustFail(write("tiny.stl", "abc")), "too short"));
  EXPECT_TRUE(contains(mustFail(write("zero.stl", "")), "too short"));
  for (size_t len = 0; len < good.size(); ++len) {
    SCOPED_TRACE(len);
    mustFail(write("cut.stl", good.substr(0, len)));
  }
  // "solid" header + NUL bytes: still judged binary, so the message is about the size.
  const std::string solid = binaryStl("solid x", kStlTris, 2, 2);
  EXPECT_TRUE(contains(mustFail(write("solidcut.stl", solid.substr(0, solid.size() - 7))),
                       "truncated"));
}

TEST_F(MeshIoTest, StlAscii) {
  std::string text =
      "solid two\r\n"
      "  facet normal 0 0 1\r\n"
      "    outer loop\r\n"
      "      vertex 0 0 0\r\n"
      "      vertex 1 0 0\r\n"
      "      vertex 0 1 0\r\n"
      "    endloop\r\n"
      "  endfacet\r\n"
      "  facet normal 0 0 1\r\n"
      "    outer loop\r\n"
      "      vertex 0 1 0\r\n"
      "      vertex 1.0 0e0 0\r\n"
      "      vertex 1 1 0\r\n"
      "    endloop\r\n"
      "  endfacet\r\n"
      "endsolid two\r\n"
      "solid second\n"
      "facet normal 0 0 0\nouter loop\nvertex 1 1 0\nvertex 2 2 0\nvertex 1 2 0\nvertex 0 1 0\n"
      "endloop\nendfacet\n"
      "endsolid\n";
  meshio::ReadReport report;
  Mesh m = mustRead(write("a.stl", text), &report);
  expectPositions(m, {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 2, 2, 0, 1, 2, 0});
  expectIndices(m, {0, 1, 2, 2, 1, 3, 3, 4, 5, 3, 5, 2});
  EXPECT_EQ(report.format, "STL ascii");
  EXPECT_EQ(report.faces, 3u);
  EXPECT_EQ(report.polygons, 1u);
}

TEST_F(MeshIoTest, StlAsciiErrorsNameTheLine) {
  const std::string head = "solid s\nfacet normal 0 0 1\nouter loop\n";  // lines 1-3
  struct Case {
    std::string body;
    std::string line;
    std::string words;
  };
  const std::vector<Case> cases = {
      {"vertex 0 0 x\n", ":4:", "malformed number"},
      {"vertex 0 0\n", ":4:", "3 coordinates"},
      {"vertex 0 0 0\nvertex 1 0 0\nendloop\n", ":6:", "at least 3"},
      {"vertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n", ":8:",
       "ends inside the solid"},
      {"vertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n", ":6:", "ends inside the facet"},
      {"vertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nvertex 1 1 1\n", ":8:",
       "outside an 'outer loop'"},
      {"bogus\n", ":4:", "unexpected 'bogus'"},
      {"endfacet\n", ":4:", "unexpected 'endfacet'"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].body);
    std::string p = write("bad" + std::to_string(i) + ".stl", head + cases[i].body);
    std::string e = mustFail(p);
    EXPECT_TRUE(contains(e, p + cases[i].line));
    EXPECT_TRUE(contains(e, cases[i].words));
  }
}

// ==========================================================================================
// Files, extensions

TEST_F(MeshIoTest, MissingFileUnknownExtensionAndDirectory) {
  EXPECT_TRUE(contains(mustFail(path("missing.obj")), "cannot open"));
  EXPECT_TRUE(contains(mustFail(write("mesh.xyz", "v 0 0 0\n")), "unknown mesh format"));
  EXPECT_TRUE(contains(mustFail(write("noextension", "v 0 0 0\n")), "unknown mesh format"));
  fs::create_directories(path("dir.obj"));
  EXPECT_TRUE(contains(mustFail(path("dir.obj")), "directory"));
}

TEST_F(MeshIoTest, ExtensionsAreCaseInsensitive) {
  Mesh m = mustRead(write("UPPER.OBJ", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
  expectIndices(m, {0, 1, 2});
  EXPECT_TRUE(meshio::canReadMesh("a.Stl"));
  EXPECT_TRUE(meshio::canWriteMesh("a.PLY"));
  EXPECT_FALSE(meshio::canWriteMesh("a.stl"));
  EXPECT_FALSE(meshio::canReadMesh("dir.obj/file"));
}

// ==========================================================================================
// Writing

Mesh awkwardMesh() {
  Mesh m;
  const std::vector<uint32_t> special = {
      0x00000000u, 0x80000000u, 0x00000001u, 0x80000001u, 0x007fffffu, 0x00800000u, 0x7f7fffffu,
      0xff7fffffu, 0x3dcccccdu, 0x3f800000u, 0x3f800001u, 0x4b7fffffu, 0x0da24260u, 0x7f800000u,
      0xff800000u};
  for (uint32_t b : special) m.positions.push_back(bitsFloat(b));
  std::mt19937 rng(12345);
  while (m.positions.size() < 3 * 500) {
    uint32_t b = rng();
    float f = bitsFloat(b);
    if (std::isnan(f)) continue;
    m.positions.push_back(f);
  }
  std::uniform_real_distribution<float> unit(-1, 1);
  for (int i = 0; i < 300; ++i) m.positions.push_back(unit(rng));
  const uint32_t nv = static_cast<uint32_t>(m.vertexCount());
  m.positions.resize(3 * nv);
  for (int t = 0; t < 1000; ++t) {
    for (int k = 0; k < 3; ++k) m.indices.push_back(rng() % nv);
  }
  m.indices.insert(m.indices.end(), {nv - 1, nv - 1, nv - 1, 0, 0, 1});  // degenerate ones
  return m;
}

TEST_F(MeshIoTest, WriteReadRoundTripsAreBitExact) {
  const Mesh original = awkwardMesh();
  for (std::string name : {"rt.obj", "rt.off", "rt.ply", "RT.PLY"}) {
    SCOPED_TRACE(name);
    std::string error;
    ASSERT_TRUE(meshio::writeMesh(path(name), original, &error)) << error;
    Mesh back = mustRead(path(name));
    ASSERT_EQ(back.positions.size(), original.positions.size());
    EXPECT_EQ(0, std::memcmp(back.positions.data(), original.positions.data(),
                             4 * original.positions.size()));
    EXPECT_EQ(back.indices, original.indices);
    // Writing again over the existing file works and gives the same bytes.
    std::ifstream f1(path(name), std::ios::binary);
    std::string first((std::istreambuf_iterator<char>(f1)), std::istreambuf_iterator<char>());
    ASSERT_TRUE(meshio::writeMesh(path(name), back, &error)) << error;
    std::ifstream f2(path(name), std::ios::binary);
    std::string second((std::istreambuf_iterator<char>(f2)), std::istreambuf_iterator<char>());
    EXPECT_EQ(first, second);
  }
  EXPECT_EQ(listDir(), (std::vector<std::string>{"RT.PLY", "rt.obj", "rt.off", "rt.ply"}));
}

TEST_F(MeshIoTest, WrittenFilesHaveTheDocumentedLayout) {
  Mesh m;
  m.positions = {0.1f, 1, -2.5f, 3, 4, 5, 6, 7, 8};
  m.indices = {0, 1, 2};
  std::string error;
  ASSERT_TRUE(meshio::writeMesh(path("m.obj"), m, &error)) << error;
  ASSERT_TRUE(meshio::writeMesh(path("m.off"), m, &error)) << error;
  ASSERT_TRUE(meshio::writeMesh(path("m.ply"), m, &error)) << error;
  auto slurp = [&](const std::string& n) {
    std::ifstream f(path(n), std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  };
  EXPECT_TRUE(contains(slurp("m.obj"), "\nv 0.100000001 1 -2.5\n"));
  EXPECT_TRUE(contains(slurp("m.obj"), "\nf 1 2 3\n"));
  EXPECT_EQ(slurp("m.off"), "OFF\n3 1 0\n0.100000001 1 -2.5\n3 4 5\n6 7 8\n3 0 1 2\n");
  std::string ply = slurp("m.ply");
  EXPECT_EQ(ply.compare(0, 36, "ply\nformat binary_little_endian 1.0\n"), 0);
  EXPECT_TRUE(contains(ply, "element vertex 3\nproperty float x\nproperty float y\n"
                            "property float z\nelement face 1\n"
                            "property list uchar int vertex_indices\nend_header\n"));
  size_t data = ply.find("end_header\n") + 11;
  ASSERT_EQ(ply.size() - data, 9 * 4 + 1 + 3 * 4u);
  const unsigned char* d = reinterpret_cast<const unsigned char*>(ply.data() + data);
  EXPECT_EQ(d[0] | d[1] << 8 | d[2] << 16 | uint32_t(d[3]) << 24, floatBits(0.1f));  // LE
  EXPECT_EQ(d[36], 3);
  EXPECT_EQ(d[37 + 4 * 2], 2);
}

TEST_F(MeshIoTest, EmptyMeshRoundTrips) {
  Mesh empty;
  for (std::string name : {"e.obj", "e.off", "e.ply"}) {
    std::string error;
    ASSERT_TRUE(meshio::writeMesh(path(name), empty, &error)) << error;
    Mesh back = mustRead(path(name));
    EXPECT_EQ(back.vertexCount(), 0u) << name;
    EXPECT_EQ(back.triangleCount(), 0u) << name;
  }
}

TEST_F(MeshIoTest, WriteErrorsLeaveNoFileBehind) {
  Mesh good;
  good.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  good.indices = {0, 1, 2};
  Mesh bad_index = good;
  bad_index.indices[1] = 3;
  Mesh bad_size = good;
  bad_size.positions.pop_back();
  std::string error;

  EXPECT_FALSE(meshio::writeMesh(path("m.stl"), good, &error));
  EXPECT_TRUE(contains(error, path("m.stl")));
  EXPECT_FALSE(meshio::writeMesh(path("m"), good, &error));
  EXPECT_FALSE(meshio::writeMesh(path("m.obj"), bad_index, &error));
  EXPECT_TRUE(contains(error, "out of range"));
  EXPECT_FALSE(meshio::writeMesh(path("m.ply"), bad_size, &error));
  EXPECT_FALSE(meshio::writeMesh(path("no/such/dir/m.obj"), good, &error));
  EXPECT_TRUE(contains(error, path("no/such/dir/m.obj")));
  // The target is a directory: the rename fails and the temporary file is removed.
  fs::create_directories(path("taken.off"));
  EXPECT_FALSE(meshio::writeMesh(path("taken.off"), good, &error));
  EXPECT_TRUE(contains(error, path("taken.off")));
  EXPECT_EQ(listDir(), std::vector<std::string>{"taken.off"});

  // A failed write keeps the previous file as it was.
  ASSERT_TRUE(meshio::writeMesh(path("keep.obj"), good, &error)) << error;
  EXPECT_FALSE(meshio::writeMesh(path("keep.obj"), bad_index, &error));
  Mesh back = mustRead(path("keep.obj"));
  expectIndices(back, {0, 1, 2});
  EXPECT_EQ(listDir(), (std::vector<std::string>{"keep.obj", "taken.off"}));
}

TEST_F(MeshIoTest, WriteFileAtomicAndReadFile) {
  const std::string bytes("a\0b\xff", 4);
  std::string error, back;
  ASSERT_TRUE(meshio::writeFileAtomic(path("x.bin"), bytes.data(), bytes.size(), &error)) << error;
  ASSERT_TRUE(meshio::readFile(path("x.bin"), &back, &error)) << error;
  EXPECT_EQ(back, bytes);
  ASSERT_TRUE(meshio::writeFileAtomic(path("x.bin"), "z", 1, &error)) << error;
  ASSERT_TRUE(meshio::readFile(path("x.bin"), &back, &error)) << error;
  EXPECT_EQ(back, "z");
  EXPECT_FALSE(meshio::readFile(path("nope.bin"), &back, &error));
  EXPECT_TRUE(contains(error, path("nope.bin")));
  EXPECT_EQ(listDir(), std::vector<std::string>{"x.bin"});
}

// ==========================================================================================
// Robustness: damaged files never crash or hang (most meaningful under the sanitizers).

TEST_F(MeshIoTest, DamagedFilesNeverCrash) {
  Mesh small = awkwardMesh();
  small.positions.resize(3 * 40);
  small.indices.clear();
  for (uint32_t t = 0; t + 2 < 40; ++t) small.indices.insert(small.indices.end(), {t, t + 1, t + 2});
  std::string error;
  std::vector<std::pair<std::string, std::string>> seeds;
  for (std::string name : {"s.obj", "s.off", "s.ply"}) {
    ASSERT_TRUE(meshio::writeMesh(path(name), small, &error)) << error;
    std::string data;
    ASSERT_TRUE(meshio::readFile(path(name), &data, &error));
    seeds.emplace_back(name.substr(1), data);
  }
  seeds.emplace_back(".ply", plyWithExtras("ascii"));
  seeds.emplace_back(".ply", plyWithExtras("binary_big_endian"));
  seeds.emplace_back(".stl", binaryStl("x", kStlTris, 2, 2));
  std::mt19937 rng(7);
  int loaded = 0, failed = 0;
  for (const auto& [ext, seed] : seeds) {
    for (int round = 0; round < 150; ++round) {
      std::string data = seed;
      int edits = 1 + static_cast<int>(rng() % 4);
      for (int k = 0; k < edits && !data.empty(); ++k) {
        size_t at = rng() % data.size();
        switch (rng() % 4) {
          case 0: data[at] = static_cast<char>(rng()); break;
          case 1: data.resize(at); break;
          case 2: data.insert(at, 1, "0123456789 -\n/#.e"[rng() % 17]); break;
          default: data.erase(at, 1 + rng() % 8); break;
        }
      }
      Mesh m;
      std::string e;
      if (meshio::readMesh(write("fuzz" + ext, data), &m, &e)) {
        ++loaded;
        for (uint32_t i : m.indices) ASSERT_LT(i, m.vertexCount());
        ASSERT_EQ(m.positions.size() % 3, 0u);
      } else {
        ++failed;
        ASSERT_FALSE(e.empty());
      }
    }
  }
  EXPECT_GT(failed, 0);
  EXPECT_GT(loaded, 0);
}

// ==========================================================================================
// The shared corpus, when it is there (skipped otherwise): every file loads with the counts
// of index.tsv (a polygon counting as one face).

fs::path corpusDir() {
  if (const char* env = std::getenv("WAVEMESH_CORPUS")) return env;
#ifdef WAVEMESH_CORPUS_DIR
  return WAVEMESH_CORPUS_DIR;
#else
  // tests/ -> the checkout -> its parent, where shared/ sits beside the checkout.
  return fs::path(__FILE__).parent_path() / ".." / ".." / "shared" / "corpus";
#endif
}

TEST(MeshIoCorpus, IndexedFilesLoadWithTheirCounts) {
  const fs::path dir = corpusDir();
  std::ifstream index(dir / "index.tsv");
  if (!index) GTEST_SKIP() << "no corpus at " << dir;
  std::string line;
  std::getline(index, line);  // column names
  int checked = 0;
  while (std::getline(index, line)) {
    std::istringstream fields(line);
    std::string rel, format, vertices, faces;
    std::getline(fields, rel, '\t');
    std::getline(fields, format, '\t');
    std::getline(fields, vertices, '\t');
    std::getline(fields, faces, '\t');
    if (format != "OBJ" && format != "OFF" && format != "PLY" && format != "STL") continue;
    SCOPED_TRACE(rel);
    Mesh m;
    std::string error;
    meshio::ReadReport report;
    ASSERT_TRUE(meshio::readMesh((dir / rel).string(), &m, &error, &report)) << error;
    EXPECT_EQ(std::to_string(m.vertexCount()), vertices);
    EXPECT_EQ(std::to_string(report.faces), faces);
    EXPECT_GE(m.triangleCount(), report.faces);
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

TEST(MeshIoCorpus, EdgeCasesLoad) {
  const fs::path dir = corpusDir() / "edge";
  if (!fs::is_directory(dir)) GTEST_SKIP() << "no corpus at " << dir;
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!meshio::canReadMesh(entry.path().string())) continue;
    SCOPED_TRACE(entry.path().string());
    Mesh m;
    std::string error;
    ASSERT_TRUE(meshio::readMesh(entry.path().string(), &m, &error)) << error;
    const std::string name = entry.path().filename().string();
    if (name == "empty.off") {
      EXPECT_EQ(m.vertexCount(), 1u);
      EXPECT_EQ(m.triangleCount(), 0u);
    } else {
      EXPECT_GT(m.triangleCount(), 0u);
    }
    if (name == "nan-coordinate.off") {
      EXPECT_TRUE(std::any_of(m.positions.begin(), m.positions.end(),
                              [](float f) { return std::isnan(f); }));
    }
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

}  // namespace

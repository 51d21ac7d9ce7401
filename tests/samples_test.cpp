// The committed sample meshes in samples/: they read back, are what the generators make
// (so samples/make_samples.cpp can rebuild them), and round-trip through the codec.
#include <gtest/gtest.h>

#include <cctype>
#include <cstring>
#include <filesystem>
#include <string>

#include "lossless_check.h"
#include "mesh_generators.h"
#include "mesh_io.h"
#include "mesh_stats.h"
#include "test_util.h"

#ifndef WAVEMESH_SAMPLES_DIR
#define WAVEMESH_SAMPLES_DIR "samples"
#endif

namespace {

using namespace wavemesh_test;
using wavemesh::Mesh;

struct SampleCase {
  const char* file;
  Mesh (*make)();
};

const SampleCase kSamples[] = {
    {"bumpy-sphere.obj", [] { return randomIrregular(2500, 2024); }},
    {"subdivided-icosahedron.obj", [] { return loopSubdividedIcosahedron(4); }},
    {"torus-with-boundary.ply", [] { return torusWithHole(48, 24, 6, 4); }},
};

class Samples : public ::testing::TestWithParam<SampleCase> {};

TEST_P(Samples, AreTheGeneratorsOutputAndRoundTrip) {
  const std::string path = std::string(WAVEMESH_SAMPLES_DIR) + "/" + GetParam().file;
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " is missing";
  EXPECT_LT(std::filesystem::file_size(path), 300u * 1024u) << "samples stay small";
  Mesh read;
  std::string error;
  ASSERT_TRUE(meshio::readMesh(path, &read, &error)) << error;
  const Mesh made = GetParam().make();
  EXPECT_EQ(read.indices, made.indices) << "rebuild it with wavemesh-make-samples";
  ASSERT_EQ(read.positions.size(), made.positions.size());
  EXPECT_EQ(0, std::memcmp(read.positions.data(), made.positions.data(),
                           made.positions.size() * sizeof(float)))
      << "positions differ from the generator's";
  for (int bits : {12, 16}) {
    std::vector<uint8_t> stream;
    ASSERT_TRUE(isOk(encodeAt(read, bits, &stream)));
    wavemesh::DecodedMesh out;
    ASSERT_TRUE(isOk(wavemesh::decode(stream.data(), stream.size(), &out)));
    EXPECT_TRUE(isLossless(read, out, bits));
  }
}

INSTANTIATE_TEST_SUITE_P(Committed, Samples, ::testing::ValuesIn(kSamples),
                         [](const ::testing::TestParamInfo<SampleCase>& i) {
                           std::string name;
                           for (const char* c = i.param.file; *c; ++c) {
                             name += std::isalnum(static_cast<unsigned char>(*c)) ? *c : '_';
                           }
                           return name;
                         });

}  // namespace

// DecodeOptions' limits: a stream of a few hundred bytes may describe a huge regularly
// subdivided mesh; a caller's limits refuse it before anything is allocated for it.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <new>

#include "mesh_generators.h"
#include "test_util.h"
#include "wavemesh/wavemesh.h"

// Every allocation of this test binary counted, so that a test can bound what a call takes.
namespace {
std::atomic<size_t> gLive{0}, gPeak{0};
void note(size_t n) {
  const size_t live = gLive.fetch_add(n) + n;
  size_t peak = gPeak.load();
  while (live > peak && !gPeak.compare_exchange_weak(peak, live)) {
  }
}
}  // namespace

// Every non-aligned form, so that no allocation of another form meets these deletes (the
// sanitizers' runtime provides the others, with their own bookkeeping).
namespace {
void* allocate(size_t n) {
  void* p = std::malloc(n + 16);
  if (!p) return nullptr;
  *static_cast<size_t*>(p) = n;
  note(n);
  return static_cast<char*>(p) + 16;
}
void release(void* p) {
  if (!p) return;
  char* base = static_cast<char*>(p) - 16;
  gLive.fetch_sub(*reinterpret_cast<size_t*>(base));
  std::free(base);
}
}  // namespace

void* operator new(size_t n) {
  void* p = allocate(n);
  if (!p) throw std::bad_alloc();
  return p;
}
void* operator new[](size_t n) { return operator new(n); }
void* operator new(size_t n, const std::nothrow_t&) noexcept { return allocate(n); }
void* operator new[](size_t n, const std::nothrow_t&) noexcept { return allocate(n); }
void operator delete(void* p) noexcept { release(p); }
void operator delete[](void* p) noexcept { release(p); }
void operator delete(void* p, size_t) noexcept { release(p); }
void operator delete[](void* p, size_t) noexcept { release(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { release(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { release(p); }

namespace {

using namespace wavemesh_test;

TEST(DecoderLimits, ASmallStreamClaimingAHugeMeshIsRefusedQuickly) {
  // An icosahedron subdivided 7 times: 163842 vertices, every level regular.
  const wavemesh::Mesh mesh = loopSubdividedIcosahedron(7);
  std::vector<uint8_t> stream;
  wavemesh::EncodeOptions options;
  options.position_bits = 8;
  ASSERT_TRUE(isOk(wavemesh::encode(mesh, options, &stream)));
  wavemesh::DecodeOptions limits;
  limits.max_vertices = 5000;
  const size_t before = gLive.load();
  gPeak = before;
  const auto start = std::chrono::steady_clock::now();
  wavemesh::DecodedMesh out;
  const wavemesh::Status s = wavemesh::decode(stream.data(), stream.size(), &out, limits);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(codeName(s.code), std::string("kTooLarge")) << describe(s);
  EXPECT_NE(s.message.find("limits"), std::string::npos) << s.message;
  EXPECT_LT(ms, 10.0);
  EXPECT_LT(gPeak.load() - before, size_t{4} << 20) << "bytes allocated while refusing";
  // The same stream within the limits decodes (the levels below them too).
  limits.max_vertices = 1u << 20;
  EXPECT_TRUE(isOk(wavemesh::decode(stream.data(), stream.size(), &out, limits)));
  EXPECT_EQ(out.mesh.vertexCount(), mesh.vertexCount());
  limits.max_vertices = 5000;
  limits.level = 2;
  EXPECT_TRUE(isOk(wavemesh::decode(stream.data(), stream.size(), &out, limits)));
}

TEST(DecoderLimits, TheStreamDecoderKeepsTheLevelsWithinTheLimits) {
  const wavemesh::Mesh mesh = loopSubdividedIcosahedron(5);
  std::vector<uint8_t> stream;
  ASSERT_TRUE(isOk(wavemesh::encode(mesh, wavemesh::EncodeOptions(), &stream)));
  wavemesh::DecodeOptions limits;
  limits.max_triangles = 2000;
  wavemesh::StreamDecoder decoder(limits);
  const wavemesh::Status s = decoder.feed(stream.data(), stream.size());
  EXPECT_EQ(codeName(s.code), std::string("kTooLarge")) << describe(s);
  ASSERT_GT(decoder.levelsDecoded(), 0);
  EXPECT_FALSE(decoder.complete());
  wavemesh::DecodedMesh out;
  ASSERT_TRUE(isOk(decoder.currentMesh(&out)));
  EXPECT_LE(out.mesh.triangleCount(), 2000u);
  EXPECT_TRUE(isWellFormed(out));
}

}  // namespace

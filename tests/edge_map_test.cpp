// The simplifier's open-addressing edge map must behave exactly like a std::unordered_map
// under any sequence of sets, lookups and erases (backward-shift deletion is easy to get
// wrong at the wrap-around of the table and in long probe runs).
#include <gtest/gtest.h>

#include <random>
#include <unordered_map>
#include <vector>

#include "../codec/src/edge_map.h"

namespace {

// Random operations on keys drawn from `vertexRange` vertex pairs, checked against the
// standard map after every step.
void checkAgainstStdMap(uint32_t vertexRange, int operations, unsigned seed) {
  std::mt19937 rng(seed);
  wavemesh::EdgeMap map;
  std::unordered_map<uint64_t, uint32_t> expected;
  std::vector<uint64_t> keys;
  for (int i = 0; i < operations; ++i) {
    const uint32_t a = rng() % vertexRange, b = rng() % vertexRange;
    const uint64_t key = wavemesh::edgeKey(a, b);
    const unsigned op = rng() % 10;
    if (op < 5) {
      const uint32_t value = rng();
      map.set(key, value);
      expected[key] = value;
      keys.push_back(key);
    } else if (op < 8 && !keys.empty()) {
      const uint64_t victim = keys[rng() % keys.size()];  // mostly present keys
      map.erase(victim);
      expected.erase(victim);
    } else {
      map.erase(key);
      expected.erase(key);
    }
    ASSERT_EQ(map.size(), expected.size());
    const uint64_t probe = keys.empty() ? key : keys[rng() % keys.size()];
    const uint32_t* found = map.find(probe);
    const auto it = expected.find(probe);
    ASSERT_EQ(found != nullptr, it != expected.end()) << "after operation " << i;
    if (found) {
      ASSERT_EQ(*found, it->second);
    }
  }
  for (const auto& [key, value] : expected) {
    const uint32_t* found = map.find(key);
    ASSERT_NE(found, nullptr);
    EXPECT_EQ(*found, value);
  }
  for (uint64_t key : keys)
    EXPECT_EQ(map.contains(key), expected.count(key) != 0);
}

TEST(EdgeMap, MatchesStdMapWithFewKeys) { checkAgainstStdMap(12, 20000, 1); }

TEST(EdgeMap, MatchesStdMapThroughGrowth) { checkAgainstStdMap(4000, 60000, 2); }

TEST(EdgeMap, EdgeKeyIsUndirected) {
  wavemesh::EdgeMap map(4);
  map.set(wavemesh::edgeKey(7, 3), 11);
  ASSERT_NE(map.find(wavemesh::edgeKey(3, 7)), nullptr);
  EXPECT_EQ(*map.find(wavemesh::edgeKey(3, 7)), 11u);
  EXPECT_FALSE(map.contains(wavemesh::edgeKey(3, 8)));
  // The all-ones key is the empty-slot marker: it is never found, even in an empty table.
  EXPECT_FALSE(map.contains(~uint64_t{0}));
  map.erase(wavemesh::edgeKey(3, 7));
  EXPECT_TRUE(map.empty());
}

}  // namespace

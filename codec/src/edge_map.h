// Hash map from undirected edges (edgeKey) to a 32-bit value: open addressing with linear
// probing and backward-shift deletion, so that lookups touch one or two cache lines and
// nothing is allocated per entry. The simplifier asks "is this coarse edge split already?"
// several times per candidate merge; with std::unordered_map those lookups were ~8 % of
// the encoder's time. Iteration order is never exposed, so no output can depend on it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace wavemesh {

// Key of the undirected edge {a, b}, for hash maps of edges.
inline uint64_t edgeKey(uint32_t a, uint32_t b) {
  return a < b ? (uint64_t{a} << 32) | b : (uint64_t{b} << 32) | a;
}

class EdgeMap {
 public:
  explicit EdgeMap(size_t expected = 0) { rehash(capacityFor(expected)); }

  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool contains(uint64_t key) const { return find(key) != nullptr; }

  // The value stored for `key`, or nullptr.
  const uint32_t* find(uint64_t key) const {
    if (key == kEmpty) return nullptr;
    for (size_t i = slot(key);; i = (i + 1) & mask_) {
      if (keys_[i] == key) return &values_[i];
      if (keys_[i] == kEmpty) return nullptr;
    }
  }

  // Inserts `key` or overwrites its value.
  void set(uint64_t key, uint32_t value) {
    if (2 * (size_ + 1) > keys_.size()) rehash(2 * keys_.size());
    size_t i = slot(key);
    while (keys_[i] != kEmpty && keys_[i] != key) i = (i + 1) & mask_;
    if (keys_[i] == kEmpty) ++size_;
    keys_[i] = key;
    values_[i] = value;
  }

  // Removes `key` if present. Entries after it in its probe run are shifted back so that
  // no tombstones accumulate (a long encode inserts and erases millions of times).
  void erase(uint64_t key) {
    size_t i = slot(key);
    while (keys_[i] != key) {
      if (keys_[i] == kEmpty) return;
      i = (i + 1) & mask_;
    }
    --size_;
    for (size_t j = (i + 1) & mask_;; j = (j + 1) & mask_) {
      if (keys_[j] == kEmpty) break;
      // Entry j may move to the hole at i only if its home slot is not in (i, j].
      const size_t home = slot(keys_[j]);
      if (((j - home) & mask_) >= ((j - i) & mask_)) {
        keys_[i] = keys_[j];
        values_[i] = values_[j];
        i = j;
      }
    }
    keys_[i] = kEmpty;
  }

 private:
  // edgeKey(a, b) has min(a, b) in its high half: all ones only for a = b = UINT32_MAX.
  static constexpr uint64_t kEmpty = ~uint64_t{0};

  static size_t capacityFor(size_t expected) {
    size_t c = 16;
    while (c < 2 * expected) c *= 2;
    return c;
  }
  size_t slot(uint64_t key) const { return static_cast<size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_) & mask_; }

  void rehash(size_t capacity) {
    std::vector<uint64_t> oldKeys(capacity, kEmpty);
    std::vector<uint32_t> oldValues(capacity);
    oldKeys.swap(keys_);
    oldValues.swap(values_);
    mask_ = capacity - 1;
    shift_ = 64;
    for (size_t c = capacity; c > 1; c /= 2) --shift_;
    size_ = 0;
    for (size_t i = 0; i < oldKeys.size(); ++i)
      if (oldKeys[i] != kEmpty) set(oldKeys[i], oldValues[i]);
  }

  std::vector<uint64_t> keys_;
  std::vector<uint32_t> values_;
  size_t mask_ = 0;
  int shift_ = 64;
  size_t size_ = 0;
};

}  // namespace wavemesh

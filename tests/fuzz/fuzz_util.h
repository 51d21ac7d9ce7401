// Shared by the libFuzzer targets of this folder: a cursor over the fuzzer's bytes and a
// failure that libFuzzer reports (abort with a message).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace wavemesh_fuzz {

// Reads fixed-size values from the front of the input; past the end every value is 0.
class Bytes {
 public:
  Bytes(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  uint8_t u8() { return pos_ < size_ ? data_[pos_++] : 0; }
  uint16_t u16() { return static_cast<uint16_t>(u8() | u8() << 8); }
  uint32_t u32() { return u16() | static_cast<uint32_t>(u16()) << 16; }
  const uint8_t* rest() const { return data_ + pos_; }
  size_t left() const { return size_ - pos_; }
  void skip(size_t n) { pos_ += n < left() ? n : left(); }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

// A broken promise of the code under test: libFuzzer records the input as a crash.
[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "FINDING: %s\n", what.c_str());
  std::abort();
}

}  // namespace wavemesh_fuzz

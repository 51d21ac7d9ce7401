#include "entropy.h"

#include <array>
#include <cmath>

namespace wavemesh {

void RangeEncoder::shiftLow() {
  if (static_cast<uint32_t>(low_) < 0xFF000000u || (low_ >> 32) != 0) {
    const uint8_t carry = static_cast<uint8_t>(low_ >> 32);
    // Emit the cached byte (plus carry) and the run of 0xFF bytes behind it.
    if (!first_) out_->push_back(static_cast<uint8_t>(cache_ + carry));
    first_ = false;
    for (; pending_ > 0; --pending_) out_->push_back(static_cast<uint8_t>(0xFF + carry));
    cache_ = static_cast<uint8_t>(low_ >> 24);
  } else {
    ++pending_;
  }
  low_ = (low_ & 0x00FFFFFFu) << 8;
}

void RangeEncoder::finish() {
  // Any value in [low, low + range) identifies the stream; range >= 2^24, so rounding low up
  // to a multiple of 2^24 stays inside and leaves zero low bytes. The decoder reads bytes
  // past the end as zeros, so trailing zero bytes need not be stored at all.
  low_ = (low_ + 0xFFFFFFu) & ~static_cast<uint64_t>(0xFFFFFFu);
  for (int i = 0; i < 5; ++i) shiftLow();
  while (!out_->empty() && out_->back() == 0) out_->pop_back();
}

RangeDecoder::RangeDecoder(const uint8_t* data, size_t size) : data_(data), size_(size) {
  // The encoder drops the leading zero byte; four bytes fill the 32-bit code register.
  for (int i = 0; i < 4; ++i) code_ = (code_ << 8) | nextByte();
}

const uint16_t* BitCost::table() {
  static const std::array<uint16_t, 1025> costs = [] {
    std::array<uint16_t, 1025> t{};
    t[0] = 256 * 12;  // p below 1/1024: cost as 1/4096
    for (int p = 1; p <= 1024; ++p) t[p] = static_cast<uint16_t>(std::lround(-256.0 * std::log2(p / 1024.0)));
    return t;
  }();
  return costs.data();
}

}  // namespace wavemesh

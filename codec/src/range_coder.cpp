#include "entropy.h"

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

void UIntModel::encode(RangeEncoder& rc, uint32_t value) {
  const uint64_t v = static_cast<uint64_t>(value) + 1;
  int n = 0;
  while ((v >> (n + 1)) != 0) ++n;  // n = floor(log2(v)); v has n bits below its leading one
  for (int i = 0; i < n; ++i) rc.encode(length[i], 1);
  if (n < kMaxLength - 1) rc.encode(length[n], 0);
  if (n == 0) return;
  const int b1 = static_cast<int>((v >> (n - 1)) & 1);
  rc.encode(high[n][0], b1);
  if (n == 1) return;
  const int b2 = static_cast<int>((v >> (n - 2)) & 1);
  rc.encode(high[n][1 + b1], b2);
  for (int i = n - 3; i >= 0; --i) rc.encodeRaw(static_cast<int>((v >> i) & 1));
}

void SIntModel::encode(RangeEncoder& rc, int32_t value) {
  rc.encode(zero, value == 0);
  if (value == 0) return;
  rc.encode(sign, value < 0);
  const uint32_t mag = value < 0 ? static_cast<uint32_t>(-static_cast<int64_t>(value))
                                 : static_cast<uint32_t>(value);
  magnitude.encode(rc, mag - 1);
}

}  // namespace wavemesh

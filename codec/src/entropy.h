// Adaptive binary range coding: the entropy coder of every Wavemesh sub-stream.
//
// A carry-propagating binary range coder (32-bit range, 16-bit probabilities) with adaptive
// bit models, plus an adaptive Elias-gamma style binarisation for unsigned and signed
// integers. Encoder and decoder are written side by side and must stay exact mirrors.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace wavemesh {

// Probability that the next bit is 0, in 1/65536, adapting faster while young: the rate is
// 1/8 for the first 8 updates, 1/16 until 32, 1/32 until 104, then 1/64. (Measured on the
// corpus: a faster start and a faster final rate than 1/16 .. 1/128 save 0.3 %; most
// contexts see only a few thousand decisions.)
struct BitModel {
  uint16_t p0 = 32768;
  uint16_t shift = 3;  // not a char type: a store to it could alias anything (the coder's state)
  uint16_t countdown = 8;  // updates left at this rate

  void update(int bit) {
    if (bit) {
      p0 -= p0 >> shift;
      if (p0 < kMin) p0 = kMin;
    } else {
      p0 += (65536 - p0) >> shift;
      if (p0 > kMax) p0 = kMax;
    }
    age();
  }
  // update() computing both outcomes and masking one in, without a branch on the bit.
  void updateUnpredictable(int bit) {
    const uint32_t p = p0;
    uint32_t down = p - (p >> shift);
    down = down < kMin ? kMin : down;
    uint32_t up = p + ((65536 - p) >> shift);
    up = up > kMax ? kMax : up;
    p0 = static_cast<uint16_t>(up ^ ((up ^ down) & (0u - static_cast<uint32_t>(bit))));
    age();
  }
  // The rate schedule above, one update older.
  void age() {
    if (shift < 6 && --countdown == 0) {
      ++shift;
      countdown = shift == 4 ? 24 : 72;
    }
  }
  static constexpr uint16_t kMin = 48;
  static constexpr uint16_t kMax = 65536 - 48;
};

// The most decisions one coded bit can hold: a modelled decision costs at least
// log2(65536 / 65488) > 1/1000 bit. Decoders bound counts read from a stream with it.
constexpr uint64_t kDecisionsPerBit = 1000;

class RangeEncoder {
 public:
  explicit RangeEncoder(std::vector<uint8_t>* out) : out_(out) {}

  void encode(BitModel& m, int bit) {
    const uint32_t bound = (range_ >> 16) * m.p0;
    if (bit) {
      low_ += bound;
      range_ -= bound;
    } else {
      range_ = bound;
    }
    m.update(bit);
    normalize();
  }
  // A bit with probability 1/2, no model.
  void encodeRaw(int bit) {
    range_ >>= 1;
    if (bit) low_ += range_;
    normalize();
  }
  void encodeRawBits(uint32_t value, int count) {
    for (int i = count - 1; i >= 0; --i) encodeRaw((value >> i) & 1);
  }
  // Writes the final bytes; the encoder must not be used afterwards.
  void finish();

 private:
  void normalize() {
    while (range_ < (1u << 24)) {
      range_ <<= 8;
      shiftLow();
    }
  }
  void shiftLow();

  std::vector<uint8_t>* out_;
  uint64_t low_ = 0;
  uint32_t range_ = 0xFFFFFFFFu;
  uint8_t cache_ = 0;
  uint64_t pending_ = 0;  // bytes waiting for a possible carry: cache_ then 0xFF bytes
  bool first_ = true;     // the very first byte of the coder is always 0 and is not written
};

class RangeDecoder {
 public:
  // Decodes the sub-stream data[0, size). Bytes past its end read as zeros (the encoder
  // trims trailing zeros), so a corrupt stream never makes the decoder leave the buffer;
  // corruption is caught by the structural checks of the callers.
  RangeDecoder(const uint8_t* data, size_t size);

  int decode(BitModel& m) {
    const uint64_t bound = (range_ >> 16) * m.p0;
    int bit;
    // A branch, not a select: most bits are well predicted, and a predicted branch lets the
    // next decision start before this one is resolved.
    if (code_ < bound) {
      range_ = bound;
      bit = 0;
    } else {
      code_ -= bound;
      range_ -= bound;
      bit = 1;
    }
    m.update(bit);
    normalize();
    return bit;
  }
  // The same decision without a branch on its outcome: faster for bits near 1/2, which a
  // branch would mispredict half the time.
  int decodeUnpredictable(BitModel& m) {
    const uint64_t bound = (range_ >> 16) * m.p0;
    const int bit = code_ >= bound;
    const uint64_t mask = 0 - static_cast<uint64_t>(bit);
    code_ -= bound & mask;
    range_ = bound + ((range_ - 2 * bound) & mask);  // 1: range - bound, 0: bound
    m.updateUnpredictable(bit);
    normalize();
    return bit;
  }
  int decodeRaw() {
    range_ >>= 1;
    const int bit = code_ >= range_;
    code_ -= range_ & (0 - static_cast<uint64_t>(bit));
    normalize();
    return bit;
  }
  uint32_t decodeRawBits(int count) {
    uint32_t v = 0;
    for (int i = 0; i < count; ++i) v = (v << 1) | static_cast<uint32_t>(decodeRaw());
    return v;
  }

 private:
  uint8_t nextByte() { return pos_ < size_ ? data_[pos_++] : 0; }
  void normalize() {
    while (range_ < (1u << 24)) {
      range_ <<= 8;
      code_ = ((code_ << 8) | nextByte()) & 0xFFFFFFFFu;  // 32-bit arithmetic
    }
  }

  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
  // 32-bit values held in 64-bit fields: a store through an int32_t or uint32_t pointer (the
  // decoded positions and indices) cannot alias them, so callers' loops keep them in registers.
  uint64_t code_ = 0;
  uint64_t range_ = 0xFFFFFFFFu;
};

// Adaptive binarisation of unsigned integers: the bit length n of (value + 1) in unary
// (one model per position), then the n - 1 bits below the leading one, the first two of
// them modelled (per length), the rest raw. Values up to 2^32 - 1.
struct UIntModel {
  static constexpr int kMaxLength = 33;
  BitModel length[kMaxLength];
  BitModel high[kMaxLength][3];  // [length][first bit / second bit given first]

  void encode(RangeEncoder& rc, uint32_t value) { binarise(rc, value); }
  // The decisions of `value`, given to coder.encode(model, bit) and coder.encodeRaw(bit):
  // a RangeEncoder, or a BitCost to estimate the size without coding.
  template <class Coder>
  void binarise(Coder& coder, uint32_t value);
  // Returns false when the decoded value exceeds 2^32 - 1 (corrupt data). Inline (below):
  // the geometry decoder calls it for every coordinate.
  inline bool decode(RangeDecoder& rc, uint32_t* value);
};

// Signed integers: a zero flag, a sign, then |value| - 1 through a UIntModel.
struct SIntModel {
  BitModel zero;
  BitModel sign;
  UIntModel magnitude;

  void encode(RangeEncoder& rc, int32_t value) { binarise(rc, value); }
  template <class Coder>
  void binarise(Coder& coder, int32_t value);
  inline bool decode(RangeDecoder& rc, int32_t* value);
};

// What coding a sequence of decisions would cost, in 1/256 bit, the models adapting as in
// a RangeEncoder: the encoder's estimate for choosing between codings (give it copies of
// the models), without producing bytes.
class BitCost {
 public:
  void encode(BitModel& m, int bit) {
    total += costs_[(bit ? 65536 - m.p0 : m.p0) >> 6];
    m.update(bit);
  }
  void encodeRaw(int) { total += 256; }
  uint64_t total = 0;

  static const uint16_t* table();  // -256 log2(p / 1024) for p in 1/1024

 private:
  const uint16_t* costs_ = table();  // looked up once, not per decision
};

// The same estimate with the models as they stand, none of them updated: what one symbol
// would cost now, for choosing among alternatives symbol by symbol (no copies needed).
class FrozenCost {
 public:
  void encode(const BitModel& m, int bit) { total += costs_[(bit ? 65536 - m.p0 : m.p0) >> 6]; }
  void encodeRaw(int) { total += 256; }
  uint64_t total = 0;

 private:
  const uint16_t* costs_ = BitCost::table();
};

template <class Coder>
void UIntModel::binarise(Coder& coder, uint32_t value) {
  const uint64_t v = static_cast<uint64_t>(value) + 1;
  int n = 0;
  while ((v >> (n + 1)) != 0) ++n;  // n = floor(log2(v)); v has n bits below its leading one
  for (int i = 0; i < n; ++i) coder.encode(length[i], 1);
  if (n < kMaxLength - 1) coder.encode(length[n], 0);
  if (n == 0) return;
  const int b1 = static_cast<int>((v >> (n - 1)) & 1);
  coder.encode(high[n][0], b1);
  if (n == 1) return;
  const int b2 = static_cast<int>((v >> (n - 2)) & 1);
  coder.encode(high[n][1 + b1], b2);
  for (int i = n - 3; i >= 0; --i) coder.encodeRaw(static_cast<int>((v >> i) & 1));
}

template <class Coder>
void SIntModel::binarise(Coder& coder, int32_t value) {
  coder.encode(zero, value == 0);
  if (value == 0) return;
  coder.encode(sign, value < 0);
  const uint32_t mag = value < 0 ? static_cast<uint32_t>(-static_cast<int64_t>(value))
                                 : static_cast<uint32_t>(value);
  magnitude.binarise(coder, mag - 1);
}

bool UIntModel::decode(RangeDecoder& rc, uint32_t* value) {
  int n = 0;
  while (n < kMaxLength - 1 && rc.decode(length[n])) ++n;  // n <= 32
  uint64_t v = 1;
  if (n >= 1) {
    const int b1 = rc.decodeUnpredictable(high[n][0]);  // bits below the leading one: near 1/2
    v = (v << 1) | static_cast<uint64_t>(b1);
    if (n >= 2) {
      v = (v << 1) | static_cast<uint64_t>(rc.decodeUnpredictable(high[n][1 + b1]));
      for (int i = n - 3; i >= 0; --i) v = (v << 1) | static_cast<uint64_t>(rc.decodeRaw());
    }
  }
  if (v - 1 > 0xFFFFFFFFull) return false;
  *value = static_cast<uint32_t>(v - 1);
  return true;
}

bool SIntModel::decode(RangeDecoder& rc, int32_t* value) {
  if (rc.decode(zero)) {
    *value = 0;
    return true;
  }
  const int negative = rc.decodeUnpredictable(sign);
  uint32_t m;
  if (!magnitude.decode(rc, &m) || m > 0x7FFFFFFEu) return false;
  const int64_t mag = static_cast<int64_t>(m) + 1;
  *value = static_cast<int32_t>(negative ? -mag : mag);
  return true;
}

}  // namespace wavemesh

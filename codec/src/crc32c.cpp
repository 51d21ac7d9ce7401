#include "crc32c.h"

namespace wavemesh {
namespace {

struct Table {
  uint32_t entry[8][256];
  Table() {
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0x82F63B78u & (0u - (c & 1)));
      entry[0][i] = c;
    }
    // Slicing by 8: entry[k][i] is the CRC of byte i followed by k zero bytes.
    for (uint32_t i = 0; i < 256; ++i)
      for (int k = 1; k < 8; ++k) entry[k][i] = (entry[k - 1][i] >> 8) ^ entry[0][entry[k - 1][i] & 0xFF];
  }
};

const Table& table() {
  static const Table t;  // built once, read-only afterwards (thread-safe initialisation)
  return t;
}

}  // namespace

uint32_t crc32c(uint32_t crc, const uint8_t* data, size_t size) {
  const Table& t = table();
  uint32_t c = ~crc;
  size_t i = 0;
  for (; i + 8 <= size; i += 8) {
    const uint32_t lo = c ^ (uint32_t{data[i]} | uint32_t{data[i + 1]} << 8 | uint32_t{data[i + 2]} << 16 |
                             uint32_t{data[i + 3]} << 24);
    c = t.entry[7][lo & 0xFF] ^ t.entry[6][(lo >> 8) & 0xFF] ^ t.entry[5][(lo >> 16) & 0xFF] ^ t.entry[4][lo >> 24] ^
        t.entry[3][data[i + 4]] ^ t.entry[2][data[i + 5]] ^ t.entry[1][data[i + 6]] ^ t.entry[0][data[i + 7]];
  }
  for (; i < size; ++i) c = (c >> 8) ^ t.entry[0][(c ^ data[i]) & 0xFF];
  return ~c;
}

}  // namespace wavemesh

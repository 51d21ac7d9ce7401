// CRC-32C (Castagnoli polynomial 0x1EDC6F41, reflected 0x82F63B78, initial value and final
// xor 0xFFFFFFFF), the check of every stream chunk (spec/bitstream.md 2.6). Table-driven,
// one byte at a time: the check costs well under 1 % of a decode.
#pragma once

#include <cstddef>
#include <cstdint>

namespace wavemesh {

// Continues a CRC-32C: crc32c(crc32c(0, a), b) is the CRC of a followed by b.
uint32_t crc32c(uint32_t crc, const uint8_t* data, size_t size);

}  // namespace wavemesh

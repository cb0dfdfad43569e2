// The board firmware's CRC-32 (firmware/core/sg_crc32.c): one implementation for host and board.
#include "softgrip/io/crc32.hpp"

#include "sg_crc32.h"

namespace softgrip::io {

std::uint32_t crc32(const std::uint8_t* data, std::size_t n) { return sg_crc32(data, n); }

}  // namespace softgrip::io

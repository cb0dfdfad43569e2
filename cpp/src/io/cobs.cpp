// The board firmware's COBS (firmware/core/sg_cobs.c): one implementation for host and board.
#include "softgrip/io/cobs.hpp"

#include "sg_cobs.h"

namespace softgrip::io {

std::size_t cobsEncode(const std::uint8_t* in, std::size_t n, std::uint8_t* out, std::size_t cap) {
  return sg_cobs_encode(in, n, out, cap);
}

long cobsDecode(const std::uint8_t* in, std::size_t n, std::uint8_t* out, std::size_t cap) {
  return sg_cobs_decode(in, n, out, cap);
}

}  // namespace softgrip::io

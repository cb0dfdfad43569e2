#include "softgrip/io/cobs.hpp"

namespace softgrip::io {

std::size_t cobsEncode(const std::uint8_t* in, std::size_t n, std::uint8_t* out, std::size_t cap) {
  if (cap < cobsMaxEncodedSize(n)) return 0;
  std::size_t code_at = 0, o = 1;
  std::uint8_t code = 1;
  for (std::size_t i = 0; i < n; ++i) {
    if (in[i] == 0) {
      out[code_at] = code;
      code_at = o++;
      code = 1;
    } else {
      out[o++] = in[i];
      if (++code == 0xFF) {  // a full block of 254 non-zero bytes: no implied zero after it
        out[code_at] = code;
        if (i + 1 == n) return o;  // the input ends with a full block: no empty block after it
        code_at = o++;
        code = 1;
      }
    }
  }
  out[code_at] = code;
  return o;
}

long cobsDecode(const std::uint8_t* in, std::size_t n, std::uint8_t* out, std::size_t cap) {
  std::size_t i = 0, o = 0;
  while (i < n) {
    const std::uint8_t code = in[i++];
    if (code == 0) return -1;
    if (i + code - 1 > n) return -1;  // the block claims bytes that are not there
    for (std::uint8_t k = 1; k < code; ++k) {
      if (in[i] == 0 || o >= cap) return -1;
      out[o++] = in[i++];
    }
    // A block shorter than 254 bytes implies a zero, except at the very end of the packet.
    if (code != 0xFF && i < n) {
      if (o >= cap) return -1;
      out[o++] = 0;
    }
  }
  return static_cast<long>(o);
}

}  // namespace softgrip::io

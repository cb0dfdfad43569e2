// Consistent Overhead Byte Stuffing (Cheshire & Baker, IEEE/ACM Trans. Networking 1999):
// removes every 0x00 from a packet so that 0x00 can delimit frames on a byte stream.
// Overhead: at most 1 byte per 254 plus one. No allocation: callers pass the buffers.
#pragma once

#include <cstddef>
#include <cstdint>

namespace softgrip::io {

/// Worst-case encoded size of n input bytes (without the 0x00 delimiter).
constexpr std::size_t cobsMaxEncodedSize(std::size_t n) { return n + n / 254 + 1; }

/// Encodes in[0, n) into out (capacity cap). Returns the encoded size, or 0 if cap is too small.
std::size_t cobsEncode(const std::uint8_t* in, std::size_t n, std::uint8_t* out, std::size_t cap);

/// Decodes in[0, n) (no delimiter) into out (capacity cap). Returns the decoded size, or -1 if
/// the input is not valid COBS (a zero byte, a code pointing past the end) or does not fit.
long cobsDecode(const std::uint8_t* in, std::size_t n, std::uint8_t* out, std::size_t cap);

}  // namespace softgrip::io

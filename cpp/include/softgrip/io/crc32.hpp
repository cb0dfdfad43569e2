// CRC-32 (IEEE 802.3 / zlib: reflected polynomial 0xEDB88320, init and xorout 0xFFFFFFFF).
// Check value crc32("123456789") = 0xCBF43926. Chosen over CRC-16 because the 10^6-frame
// mutation test must see no corrupted frame pass (2^-32 per frame) and because Python's
// zlib.crc32 gives tooling an independent implementation.
#pragma once

#include <cstddef>
#include <cstdint>

namespace softgrip::io {

std::uint32_t crc32(const std::uint8_t* data, std::size_t n);

}  // namespace softgrip::io

/* CRC-32 (IEEE 802.3 / zlib: reflected 0xEDB88320, init and xorout 0xFFFFFFFF);
 * sg_crc32("123456789") = 0xCBF43926. A 256-entry table in flash (const): 1 KiB that buys
 * ~8x fewer instructions per byte than the bitwise loop on a Cortex-M. */
#ifndef SG_CRC32_H
#define SG_CRC32_H
#include <stddef.h>
#include <stdint.h>
#ifdef __cplusplus
extern "C" {
#endif
uint32_t sg_crc32(const uint8_t* data, size_t n);
#ifdef __cplusplus
}
#endif
#endif

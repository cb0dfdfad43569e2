/* Consistent Overhead Byte Stuffing (Cheshire & Baker 1999): no 0x00 inside a frame, so
 * 0x00 delimits frames. Callers pass the buffers; nothing is allocated. */
#ifndef SG_COBS_H
#define SG_COBS_H
#include <stddef.h>
#include <stdint.h>
#include "sg_protocol.h"
#ifdef __cplusplus
extern "C" {
#endif
/* Encodes in[0, n) into out (capacity cap); the encoded size, 0 if cap < SG_COBS_MAX_ENCODED_SIZE(n). */
size_t sg_cobs_encode(const uint8_t* in, size_t n, uint8_t* out, size_t cap);
/* Decodes in[0, n) (no delimiter) into out; the decoded size, or -1 if not valid COBS
 * (a zero byte, a code pointing past the end) or it does not fit. */
long sg_cobs_decode(const uint8_t* in, size_t n, uint8_t* out, size_t cap);
#ifdef __cplusplus
}
#endif
#endif

#include "sg_cobs.h"

size_t sg_cobs_encode(const uint8_t* in, size_t n, uint8_t* out, size_t cap) {
  if (cap < SG_COBS_MAX_ENCODED_SIZE(n)) return 0;
  size_t code_at = 0, o = 1;
  uint8_t code = 1;
  for (size_t i = 0; i < n; ++i) {
    if (in[i] == 0) {
      out[code_at] = code;
      code_at = o++;
      code = 1;
    } else {
      out[o++] = in[i];
      if (++code == 0xFF) { /* a full block of 254 non-zero bytes: no implied zero after it */
        out[code_at] = code;
        if (i + 1 == n) return o; /* the input ends with a full block: no empty block after it */
        code_at = o++;
        code = 1;
      }
    }
  }
  out[code_at] = code;
  return o;
}

long sg_cobs_decode(const uint8_t* in, size_t n, uint8_t* out, size_t cap) {
  size_t i = 0, o = 0;
  while (i < n) {
    const uint8_t code = in[i++];
    if (code == 0) return -1;
    if (i + code - 1 > n) return -1; /* the block claims bytes that are not there */
    for (uint8_t k = 1; k < code; ++k) {
      if (in[i] == 0 || o >= cap) return -1;
      out[o++] = in[i++];
    }
    /* A block shorter than 254 bytes implies a zero, except at the very end of the packet. */
    if (code != 0xFF && i < n) {
      if (o >= cap) return -1;
      out[o++] = 0;
    }
  }
  return (long)o;
}

/* Serial framing of the wire protocol (docs/protocol.md, "Serial framing"):
 *   packet = version u8 | type u8 | seq u16 | len u8 | payload[len] | crc32 u32  (little endian)
 *   frame  = COBS(packet) | 0x00
 * The decoder never trusts the length field: a packet is accepted only if its decoded size,
 * its len byte and the size its type (and channel count) implies all agree and the CRC
 * matches. The one codec of the tree: the board firmware and the host's io layer use it. */
#ifndef SG_CODEC_H
#define SG_CODEC_H

#include "sg_protocol.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Payload size of a message of this type carrying `count` channels (for a HelloAck: a target
 * of `count` characters; the fixed types ignore it); 0 for Vent and for an unknown type
 * (sg_known_type tells them apart). */
size_t sg_payload_size(uint8_t type, int count);
int sg_known_type(uint8_t type);
/* Whether m can be sent: a known type, a SensorFrame / ValveCommand of 1..16 channels, a
 * HelloAck whose target is 0..24 printable ASCII characters without a space. */
int sg_encodable(const sg_msg* m);
/* Writes m's little-endian payload (m encodable) into out (>= SG_MAX_PAYLOAD); its size. */
size_t sg_encode_payload(const sg_msg* m, uint8_t* out);
/* Parses a payload of this type into m (type and payload; not seq): SG_OK, or why not. */
enum sg_reject sg_decode_payload(uint8_t type, const uint8_t* in, size_t n, sg_msg* m);
/* A SensorFrame's payload from its fields (channels 1..16), without a message struct: the
 * host encodes its own arrays in place. Its size. */
size_t sg_encode_sensor_payload(uint32_t board_time_us, uint16_t status, uint8_t channels, const uint16_t* flex,
                                const uint16_t* pressure, uint8_t* out);
/* Completes a packet whose payload of `len` bytes is at pkt + SG_HEADER_SIZE (pkt holds
 * SG_MAX_PACKET bytes): header, CRC, COBS and delimiter into out; the frame's size. */
size_t sg_seal_frame(uint8_t* pkt, uint8_t version, uint8_t type, uint16_t seq, size_t len, uint8_t* out);
/* Encodes m as a complete frame (COBS + 0x00) into out (>= SG_MAX_FRAME); its size, 0 if
 * m is not encodable. `version` is the packet's version byte (SG_PROTOCOL_VERSION but in
 * tests of the version check). */
size_t sg_encode_frame(const sg_msg* m, uint8_t* out, uint8_t version);
/* Decodes one COBS-decoded packet. *version is the packet's version byte once the CRC
 * matched (-1 before); a CRC-valid packet of another version returns SG_OK undecoded. */
enum sg_reject sg_decode_packet(const uint8_t* pkt, size_t n, sg_msg* m, int* version);

/* Streaming decoder: feed bytes as they arrive; every 0x00 ends a frame. */
enum sg_feed { SG_FEED_INCOMPLETE, SG_FEED_MESSAGE, SG_FEED_REJECTED, SG_FEED_FOREIGN_VERSION };
typedef struct {
  uint8_t buf[SG_MAX_FRAME];
  size_t n;
  int overflow;
  enum sg_reject last_reject; /* why the last SG_FEED_REJECTED frame was refused */
  int last_version;           /* the version byte of the last SG_FEED_FOREIGN_VERSION frame */
} sg_decoder;
void sg_decoder_init(sg_decoder* d);
/* Decodes the frame buffered so far (at its delimiter) and empties the buffer. */
enum sg_feed sg_decoder_finish(sg_decoder* d, sg_msg* m);
/* Feeds one byte. On SG_FEED_MESSAGE *m holds the message (unspecified otherwise). Inline:
 * it runs once per received byte, on the board and in the host's receive loop. */
static inline enum sg_feed sg_decoder_feed(sg_decoder* d, uint8_t byte, sg_msg* m) {
  if (byte != 0) {
    if (d->n < sizeof d->buf) d->buf[d->n++] = byte;
    else d->overflow = 1; /* keep swallowing until the delimiter, then refuse the whole frame */
    return SG_FEED_INCOMPLETE;
  }
  if (d->n == 0 && !d->overflow) return SG_FEED_INCOMPLETE; /* idle delimiters are allowed */
  return sg_decoder_finish(d, m);
}

const char* sg_reject_name(enum sg_reject r);

#ifdef __cplusplus
}
#endif
#endif

#include "sg_codec.h"

#include <string.h>

#include "sg_cobs.h"
#include "sg_crc32.h"

static void put16(uint8_t* p, uint16_t v) {
  p[0] = (uint8_t)v;
  p[1] = (uint8_t)(v >> 8);
}
static void put32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = (uint8_t)(v >> (8 * i));
}
static uint16_t get16(const uint8_t* p) { return (uint16_t)(p[0] | (p[1] << 8)); }
static uint32_t get32(const uint8_t* p) {
  return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}
static int valid_channels(int n) { return n >= 1 && n <= SG_MAX_CHANNELS; }
/* Count arrays are little-endian u16 on the wire: on a little-endian machine (every Cortex-M
 * in its default configuration, x86, the usual ARM hosts) their memory image already is the
 * wire image, and one memcpy is ~2x cheaper than the byte loop per frame. */
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
static void put_counts(uint8_t* p, const uint16_t* c, int n) { memcpy(p, c, 2 * (size_t)n); }
static void get_counts(const uint8_t* p, uint16_t* c, int n) {
  memcpy(c, p, 2 * (size_t)n);
  memset(c + n, 0, 2 * (size_t)(SG_MAX_CHANNELS - n));
}
#else
static void put_counts(uint8_t* p, const uint16_t* c, int n) {
  for (int i = 0; i < n; ++i) put16(p + 2 * i, c[i]);
}
static void get_counts(const uint8_t* p, uint16_t* c, int n) {
  for (int i = 0; i < SG_MAX_CHANNELS; ++i) c[i] = i < n ? get16(p + 2 * i) : 0;
}
#endif
static int is_variable(uint8_t type) {
  return type == SG_SENSOR_FRAME || type == SG_VALVE_COMMAND || type == SG_HELLO_ACK;
}
/* Where a variable-size payload says how long its tail is (its last fixed byte). */
static size_t count_offset(uint8_t type) {
  return (type == SG_SENSOR_FRAME ? SG_SENSOR_FIXED : type == SG_VALVE_COMMAND ? SG_VALVE_FIXED : SG_HELLO_ACK_FIXED) - 1;
}
/* A target name is what a console line or a log header can carry as one word. */
static int valid_target(const char* s, size_t n) {
  if (n > SG_MAX_TARGET) return 0;
  for (size_t i = 0; i < n; ++i)
    if (s[i] <= 0x20 || s[i] > 0x7E) return 0;
  return 1;
}
static size_t target_length(const sg_hello_ack* a) {
  size_t n = 0;
  while (n <= SG_MAX_TARGET && a->target[n] != 0) ++n;
  return n;
}

int sg_known_type(uint8_t type) {
  switch (type) {
    case SG_HELLO: case SG_HELLO_ACK: case SG_SENSOR_FRAME: case SG_VALVE_COMMAND:
    case SG_VENT: case SG_HEARTBEAT: case SG_ERROR: return 1;
    default: return 0;
  }
}

size_t sg_payload_size(uint8_t type, int count) {
  const size_t n = (size_t)count;
  switch (type) {
    case SG_HELLO: return 4;
    case SG_HELLO_ACK: return SG_HELLO_ACK_FIXED + n; /* n: the target's length */
    case SG_SENSOR_FRAME: return SG_SENSOR_FIXED + 4 * n; /* flex[n], pressure[n] */
    case SG_VALVE_COMMAND: return SG_VALVE_FIXED + 2 * n;
    case SG_HEARTBEAT: return 6;
    case SG_ERROR: return 4;
    default: return 0; /* Vent, unknown */
  }
}

/* Whether n received payload bytes are the size the type implies (for SensorFrame and
 * ValveCommand: the size their channel count implies, for HelloAck its target's length; the
 * count is read only if received). */
static enum sg_reject check_size(uint8_t type, const uint8_t* p, size_t n) {
  if (!sg_known_type(type)) return SG_UNKNOWN_TYPE;
  if (!is_variable(type)) return n == sg_payload_size(type, 0) ? SG_OK : SG_BAD_LENGTH;
  if (n <= count_offset(type)) return SG_BAD_LENGTH; /* not even the count arrived */
  const int count = p[count_offset(type)];
  if (type == SG_HELLO_ACK ? count > (int)SG_MAX_TARGET : !valid_channels(count)) return SG_BAD_FIELD;
  return n == sg_payload_size(type, count) ? SG_OK : SG_BAD_LENGTH;
}

int sg_encodable(const sg_msg* m) {
  if (!sg_known_type(m->type)) return 0;
  if (m->type == SG_SENSOR_FRAME) return valid_channels(m->u.sensor.channels);
  if (m->type == SG_VALVE_COMMAND) return valid_channels(m->u.valve.channels);
  if (m->type == SG_HELLO_ACK) return valid_target(m->u.hello_ack.target, target_length(&m->u.hello_ack));
  return 1;
}

size_t sg_encode_sensor_payload(uint32_t board_time_us, uint16_t status, uint8_t channels, const uint16_t* flex,
                                const uint16_t* pressure, uint8_t* p) {
  put32(p, board_time_us);
  put16(p + 4, status);
  p[6] = channels;
  put_counts(p + SG_SENSOR_FIXED, flex, channels);
  put_counts(p + SG_SENSOR_FIXED + 2 * channels, pressure, channels);
  return SG_SENSOR_FIXED + 4 * (size_t)channels;
}

size_t sg_encode_payload(const sg_msg* m, uint8_t* p) {
  switch (m->type) {
    case SG_HELLO: put16(p, m->u.hello.version); put16(p + 2, m->u.hello.flags); return 4;
    case SG_HELLO_ACK: {
      const sg_hello_ack* a = &m->u.hello_ack;
      put16(p, a->version);
      p[2] = a->n_flex, p[3] = a->n_pressure, p[4] = a->n_valves, p[5] = 0;
      put16(p + 6, a->sample_rate_hz);
      const size_t n = target_length(a);
      p[8] = (uint8_t)n;
      memcpy(p + SG_HELLO_ACK_FIXED, a->target, n);
      return SG_HELLO_ACK_FIXED + n;
    }
    case SG_SENSOR_FRAME: {
      const sg_sensor_frame* f = &m->u.sensor;
      return sg_encode_sensor_payload(f->board_time_us, f->status, f->channels, f->flex, f->pressure, p);
    }
    case SG_VALVE_COMMAND:
      p[0] = m->u.valve.channels;
      put_counts(p + SG_VALVE_FIXED, m->u.valve.valve, m->u.valve.channels);
      return SG_VALVE_FIXED + 2 * (size_t)m->u.valve.channels;
    case SG_HEARTBEAT:
      put32(p, m->u.heartbeat.time_us);
      p[4] = m->u.heartbeat.state, p[5] = m->u.heartbeat.error_count;
      return 6;
    case SG_ERROR: put16(p, m->u.error.code); put16(p + 2, m->u.error.detail); return 4;
    default: return 0; /* Vent */
  }
}

/* The fields of a payload whose size check_size accepted; SG_BAD_FIELD on a value out of range. */
static enum sg_reject decode_fields(uint8_t type, const uint8_t* p, sg_msg* m) {
  switch (type) {
    case SG_HELLO: m->u.hello.version = get16(p), m->u.hello.flags = get16(p + 2); break;
    case SG_HELLO_ACK:
      if (p[5] != 0) return SG_BAD_FIELD; /* reserved */
      for (int k = 2; k <= 4; ++k)
        if (!valid_channels(p[k])) return SG_BAD_FIELD; /* a board serves 1..16 of each kind */
      m->u.hello_ack.version = get16(p);
      m->u.hello_ack.n_flex = p[2], m->u.hello_ack.n_pressure = p[3], m->u.hello_ack.n_valves = p[4];
      m->u.hello_ack.sample_rate_hz = get16(p + 6);
      if (!valid_target((const char*)p + SG_HELLO_ACK_FIXED, p[8])) return SG_BAD_FIELD;
      memcpy(m->u.hello_ack.target, p + SG_HELLO_ACK_FIXED, p[8]);
      m->u.hello_ack.target[p[8]] = 0;
      break;
    case SG_SENSOR_FRAME: {
      sg_sensor_frame* f = &m->u.sensor;
      if (get16(p + 4) & ~SG_STATUS_DEFINED) return SG_BAD_FIELD; /* reserved status bits */
      f->board_time_us = get32(p), f->status = get16(p + 4), f->channels = p[6];
      get_counts(p + SG_SENSOR_FIXED, f->flex, f->channels);
      get_counts(p + SG_SENSOR_FIXED + 2 * f->channels, f->pressure, f->channels);
      break;
    }
    case SG_VALVE_COMMAND:
      m->u.valve.channels = p[0];
      get_counts(p + SG_VALVE_FIXED, m->u.valve.valve, m->u.valve.channels);
      break;
    case SG_HEARTBEAT:
      if (p[4] > SG_STATE_FAULT) return SG_BAD_FIELD;
      m->u.heartbeat.time_us = get32(p), m->u.heartbeat.state = p[4], m->u.heartbeat.error_count = p[5];
      break;
    case SG_ERROR: m->u.error.code = get16(p), m->u.error.detail = get16(p + 2); break;
    default: break; /* Vent */
  }
  m->type = type;
  return SG_OK;
}

enum sg_reject sg_decode_payload(uint8_t type, const uint8_t* in, size_t n, sg_msg* m) {
  const enum sg_reject r = check_size(type, in, n);
  return r != SG_OK ? r : decode_fields(type, in, m);
}

size_t sg_seal_frame(uint8_t* pkt, uint8_t version, uint8_t type, uint16_t seq, size_t len, uint8_t* out) {
  pkt[0] = version;
  pkt[1] = type;
  put16(pkt + 2, seq);
  pkt[4] = (uint8_t)len;
  put32(pkt + SG_HEADER_SIZE + len, sg_crc32(pkt, SG_HEADER_SIZE + len));
  const size_t n = sg_cobs_encode(pkt, SG_HEADER_SIZE + len + SG_CRC_SIZE, out, SG_MAX_FRAME - 1);
  out[n] = 0;
  return n + 1;
}

size_t sg_encode_frame(const sg_msg* m, uint8_t* out, uint8_t version) {
  if (!sg_encodable(m)) return 0;
  uint8_t pkt[SG_MAX_PACKET];
  const size_t len = sg_encode_payload(m, pkt + SG_HEADER_SIZE);
  return sg_seal_frame(pkt, version, m->type, m->seq, len, out);
}

enum sg_reject sg_decode_packet(const uint8_t* pkt, size_t n, sg_msg* m, int* version) {
  *version = -1;
  if (n < SG_HEADER_SIZE + SG_CRC_SIZE) return SG_TOO_SHORT;
  const size_t body = n - SG_CRC_SIZE;
  if (sg_crc32(pkt, body) != get32(pkt + body)) return SG_BAD_CRC;
  *version = pkt[0];
  if (pkt[0] != SG_PROTOCOL_VERSION) return SG_OK; /* the caller checks *version */
  const uint8_t type = pkt[1];
  if (!sg_known_type(type)) return SG_UNKNOWN_TYPE;
  /* The length byte is only a cross-check: it must agree with the bytes actually received
   * and with the size the type (and its channel count, read from those bytes) implies. */
  if (pkt[4] != body - SG_HEADER_SIZE) return SG_BAD_LENGTH;
  const enum sg_reject r = sg_decode_payload(type, pkt + SG_HEADER_SIZE, pkt[4], m);
  if (r != SG_OK) return r;
  m->seq = get16(pkt + 2);
  return SG_OK;
}

void sg_decoder_init(sg_decoder* d) { memset(d, 0, sizeof *d); }

enum sg_feed sg_decoder_finish(sg_decoder* d, sg_msg* out) {
  const size_t n = d->n;
  const int overflow = d->overflow;
  d->n = 0;
  d->overflow = 0;
  d->last_reject = SG_OVERLONG;
  if (overflow) return SG_FEED_REJECTED;
  uint8_t pkt[SG_MAX_FRAME];
  const long k = sg_cobs_decode(d->buf, n, pkt, sizeof pkt);
  d->last_reject = SG_BAD_COBS;
  if (k < 0) return SG_FEED_REJECTED;
  int version = -1;
  d->last_reject = sg_decode_packet(pkt, (size_t)k, out, &version);
  if (d->last_reject != SG_OK) return SG_FEED_REJECTED;
  if (version != (int)SG_PROTOCOL_VERSION) {
    d->last_version = version;
    return SG_FEED_FOREIGN_VERSION;
  }
  return SG_FEED_MESSAGE;
}

const char* sg_reject_name(enum sg_reject r) {
  static const char* const kNames[SG_REJECT_COUNT] = {"none", "overlong", "bad COBS", "too short", "bad CRC",
                                                      "unknown type", "bad length", "bad field"};
  return (unsigned)r < SG_REJECT_COUNT ? kNames[r] : "?";
}

#include "sg_board.h"

#include <string.h>

#include "sg_hal.h"

/* "sgfw <event> tick=<t>[ <key>=<value>]\n" on the console: the board's own account of what
 * it did and when, on its own clock (the QEMU tests judge the watchdog by these ticks). */
static char* put_u32(char* p, uint32_t v) {
  char digits[10];
  int n = 0;
  do digits[n++] = (char)('0' + v % 10u); while ((v /= 10u) != 0);
  while (n > 0) *p++ = digits[--n];
  return p;
}
static char* put_str(char* p, const char* s) {
  while (*s) *p++ = *s++;
  return p;
}
/* key2 may be NULL (one key), key too (none). */
static void console_event(const char* name, uint32_t tick, const char* key, uint32_t value, const char* key2,
                          uint32_t value2) {
  char line[128]; /* longest: "sgfw " + a name of < 32 + 3 x (" key=" + 10 digits) */
  char* p = put_str(put_str(line, "sgfw "), name);
  p = put_u32(put_str(p, " tick="), tick);
  if (key != NULL) p = put_u32(put_str(put_str(put_str(p, " "), key), "="), value);
  if (key2 != NULL) p = put_u32(put_str(put_str(put_str(p, " "), key2), "="), value2);
  *p++ = '\n';
  *p = '\0';
  sg_hal_console(line);
}

/* Sends m with the next number of the board's one sequence counter; returns that number. */
static uint16_t send(sg_board* b, sg_msg* m) {
  uint8_t frame[SG_MAX_FRAME];
  m->seq = b->seq++;
  sg_hal_uart_write(frame, sg_encode_frame(m, frame, SG_PROTOCOL_VERSION));
  return m->seq;
}

/* "sgfw vent_<why> tick=... last_command_tick=... hello_tick=... sampled_tick=... frames=...
 * skipped_ticks=... overruns=... commands=... rejected=...": the session's account on the
 * board's clock (every tick after the Hello's up to the last sampled one was streamed, or
 * skipped and counted). */
static void console_vent(const sg_board* b, const char* name, uint32_t now) {
  static const char* const kKeys[] = {" last_command_tick=", " hello_tick=", " sampled_tick=", " frames=", " skipped_ticks=",
                                      " overruns=", " commands=", " rejected="};
  const uint32_t values[] = {b->last_command_tick, b->hello_tick, b->tick, b->session.frames_sent, b->session.skipped_ticks,
                             b->session.overruns, b->session.commands, b->session.rejected};
  char line[200];
  char* p = put_u32(put_str(put_str(put_str(line, "sgfw "), name), " tick="), now);
  for (unsigned i = 0; i < sizeof values / sizeof values[0]; ++i) p = put_u32(put_str(p, kKeys[i]), values[i]);
  *p++ = '\n';
  *p = '\0';
  sg_hal_console(line);
}

static void vent(sg_board* b, enum sg_vent_reason why, uint32_t now) {
  sg_hal_vent();
  b->state = SG_STATE_VENTED;
  b->vent_reason = (uint8_t)why;
  b->vent_tick = now;
  console_vent(b, why == SG_VENT_WATCHDOG  ? "vent_watchdog"
                  : why == SG_VENT_COMMAND ? "vent_command"
                                           : "vent_over_pressure",
               now);
}

void sg_board_banner(const sg_board* b, const char* event, uint32_t now, int32_t ack_seq) {
  char line[192]; /* the longest line with a target name of up to 40 characters */
  char* p = put_str(put_str(put_str(line, "sgfw "), event), " target=");
  p = put_str(put_str(p, sg_hal_target()), " protocol=");
  p = put_u32(p, SG_PROTOCOL_VERSION);
  p = put_u32(put_str(p, " tick="), now);
  p = put_u32(put_str(p, " channels="), b->cfg.channels);
  p = put_u32(put_str(p, " rate_hz="), b->cfg.rate_hz);
  p = put_u32(put_str(p, " command_timeout_ticks="), b->cfg.command_timeout_ticks);
  p = put_u32(put_str(p, " max_pressure_counts="), b->cfg.max_pressure_counts);
  if (ack_seq >= 0) p = put_u32(put_str(p, " ack_seq="), (uint32_t)ack_seq);
  *p++ = '\n';
  *p = '\0';
  sg_hal_console(line);
}

void sg_board_init(sg_board* b, const sg_board_config* cfg) {
  memset(b, 0, sizeof *b);
  b->cfg = *cfg;
  sg_decoder_init(&b->dec);
  b->state = SG_STATE_IDLE;
}

/* The HAL's target name up to its first character a HelloAck cannot carry (at most 24). */
static void copy_target(char* out) {
  const char* t = sg_hal_target();
  size_t n = 0;
  for (; n < SG_MAX_TARGET && t[n] > 0x20 && t[n] <= 0x7E; ++n) out[n] = t[n];
  out[n] = 0;
}

/* A Hello ends the session running (if any): its final account, since frames go on after a
 * vent, and the HelloAck below takes a sequence number between its frames and the next's. */
static void on_hello(sg_board* b, const sg_hello* h, uint32_t now) {
  if (b->state != SG_STATE_IDLE) console_vent(b, "session_end", now);
  sg_msg ack;
  ack.type = SG_HELLO_ACK;
  ack.u.hello_ack.version = SG_PROTOCOL_VERSION;
  ack.u.hello_ack.n_flex = ack.u.hello_ack.n_pressure = ack.u.hello_ack.n_valves = b->cfg.channels;
  ack.u.hello_ack.sample_rate_hz = b->cfg.rate_hz;
  copy_target(ack.u.hello_ack.target);
  const uint16_t ack_seq = send(b, &ack); /* a host of another version learns ours from it and refuses */
  if (h->version != SG_PROTOCOL_VERSION) {
    ++b->counts.refused_hello;
    sg_hal_vent();
    b->state = SG_STATE_IDLE;
    console_event("refused_hello", now, "version", h->version, "ack_seq", ack_seq);
    return;
  }
  for (int i = 0; i < b->cfg.channels; ++i) sg_hal_valve_set(i, 0); /* a new session starts closed */
  b->state = SG_STATE_STREAMING;
  b->last_command_tick = now;
  b->vent_reason = SG_VENT_NONE;
  b->tick = now;
  b->hello_tick = now;
  memset(&b->session, 0, sizeof b->session);
  sg_board_banner(b, "hello", now, ack_seq); /* the handshake names the build target on the console */
}

static void on_valve_command(sg_board* b, const sg_valve_command* c, uint32_t now) {
  if (b->state != SG_STATE_STREAMING) return; /* vented or idle: until the next Hello */
  if (c->channels != b->cfg.channels) { /* the host must send the count the HelloAck announced */
    ++b->counts.rejected, ++b->session.rejected;
    return;
  }
  ++b->counts.commands, ++b->session.commands;
  b->last_command_tick = now;
  for (int i = 0; i < c->channels; ++i) sg_hal_valve_set(i, c->valve[i]);
}

static void handle(sg_board* b, const sg_msg* m, uint32_t now) {
  switch (m->type) {
    case SG_HELLO: on_hello(b, &m->u.hello, now); break;
    case SG_VALVE_COMMAND: on_valve_command(b, &m->u.valve, now); break;
    case SG_VENT:
      if (b->state == SG_STATE_STREAMING) vent(b, SG_VENT_COMMAND, now);
      else sg_hal_vent(); /* already vented or idle: vent again, say nothing */
      break;
    default: break; /* HelloAck, SensorFrame, Heartbeat, Error: not for a board */
  }
}

void sg_board_on_byte(sg_board* b, uint8_t byte, uint32_t now) {
  sg_msg m;
  switch (sg_decoder_feed(&b->dec, byte, &m)) {
    case SG_FEED_MESSAGE: handle(b, &m, now); break;
    case SG_FEED_REJECTED: ++b->counts.rejected, ++b->session.rejected; break;
    case SG_FEED_FOREIGN_VERSION:
      ++b->counts.foreign_version;
      console_event("foreign_version", now, "version", (uint32_t)b->dec.last_version, NULL, 0);
      break;
    default: break;
  }
}

/* One sample at tick t: read, guard, stream. */
static void sample(sg_board* b, uint32_t t, uint16_t status) {
  sg_msg f;
  f.type = SG_SENSOR_FRAME;
  sg_sensor_frame* s = &f.u.sensor;
  memset(s, 0, sizeof *s);
  s->channels = b->cfg.channels;
  sg_hal_adc_sample(s->flex, s->pressure, s->channels);
  /* Signed difference: a command stamped after this tick (it arrived while the tick was
   * pending) is fresh, not 2^32 ticks old; the tick counter may wrap. */
  const int32_t silent = (int32_t)(t - b->last_command_tick);
  if (b->state == SG_STATE_STREAMING && silent > 0 && (uint32_t)silent > b->cfg.command_timeout_ticks)
    vent(b, SG_VENT_WATCHDOG, t);
  for (int i = 0; i < s->channels; ++i) {
    if (s->pressure[i] > b->cfg.max_pressure_counts && b->state == SG_STATE_STREAMING) {
      vent(b, SG_VENT_OVER_PRESSURE, t);
      sg_msg e;
      e.type = SG_ERROR;
      e.u.error.code = SG_ERR_OVER_PRESSURE;
      e.u.error.detail = (uint16_t)i;
      console_event("error", t, "code", SG_ERR_OVER_PRESSURE, "seq", send(b, &e));
    }
  }
  s->board_time_us = t * (1000000u / b->cfg.rate_hz); /* the sampling instant; wraps like the tick */
  s->status = status | (b->state == SG_STATE_VENTED ? SG_STATUS_VENTED : 0u);
  send(b, &f);
  ++b->counts.frames_sent, ++b->session.frames_sent;
}

void sg_board_on_ticks(sg_board* b, uint32_t now) {
  if (b->state == SG_STATE_IDLE || now == b->tick) {
    if (b->state == SG_STATE_IDLE) b->tick = now;
    return;
  }
  uint16_t status = 0;
  if (now - b->tick > 1u) { /* ticks went by unsampled: say so instead of stamping a guess */
    status = SG_STATUS_ADC_OVERRUN;
    ++b->counts.overruns, ++b->session.overruns;
    b->counts.skipped_ticks += now - b->tick - 1u;
    b->session.skipped_ticks += now - b->tick - 1u;
  }
  sample(b, now, status);
  b->tick = now; /* after: a vent inside sample() reports the last tick already streamed */
}

void sg_board_poll(sg_board* b) {
  uint8_t byte;
  int busy = 0;
  while (sg_hal_uart_read(&byte)) {
    sg_board_on_byte(b, byte, sg_hal_ticks());
    busy = 1;
  }
  const uint32_t now = sg_hal_ticks();
  if (now != b->tick) {
    sg_board_on_ticks(b, now);
    busy = 1;
  }
  if (!busy) sg_hal_idle(now);
}

void sg_board_run(sg_board* b) {
  for (;;) sg_board_poll(b);
}

/* The board's protocol logic, portable C11 (no heap, no OS): the handshake and version
 * check, command handling, the sample schedule (one SensorFrame per timer tick), the
 * command watchdog that vents when the host goes silent, and the over-pressure vent on raw
 * counts. All of it runs on the board's own tick clock; the hardware is behind sg_hal.h. */
#ifndef SG_BOARD_H
#define SG_BOARD_H

#include "sg_codec.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  uint8_t channels;               /* flex, pressure and valve channels served, 1..16 */
  uint16_t rate_hz;               /* sample rate = tick rate, e.g. 1000 */
  uint32_t command_timeout_ticks; /* no ValveCommand for longer than this while streaming: vent */
  uint16_t max_pressure_counts;   /* a pressure reading above this on any channel: vent */
} sg_board_config;

/* Error codes the board reports (Error message `code`; `detail` in brackets). */
enum sg_board_error { SG_ERR_OVER_PRESSURE = 0x0201 /* (the channel) */ };

/* Why the board vented, for the console and tests. */
enum sg_vent_reason { SG_VENT_NONE = 0, SG_VENT_COMMAND, SG_VENT_WATCHDOG, SG_VENT_OVER_PRESSURE };

/* Since boot; `session` below counts the same since the last accepted Hello. */
typedef struct {
  uint32_t frames_sent, commands, rejected, foreign_version, refused_hello;
  uint32_t overruns;      /* frames sent with the ADC-overrun bit */
  uint32_t skipped_ticks; /* ticks never sampled (each ends in an overrun frame) */
} sg_board_counts;

typedef struct {
  sg_board_config cfg;
  sg_decoder dec;
  uint8_t state;             /* enum sg_board_state */
  uint16_t seq;              /* one counter over every message the board sends */
  uint32_t tick;             /* the last tick sampled */
  uint32_t last_command_tick;
  uint32_t hello_tick;       /* the tick of the Hello that started the session */
  uint8_t vent_reason;       /* enum sg_vent_reason of the last vent */
  uint32_t vent_tick;
  sg_board_counts counts, session;
} sg_board;

void sg_board_init(sg_board* b, const sg_board_config* cfg);
/* "sgfw <event> target=<sg_hal_target()> protocol=3 tick=... channels=... rate_hz=...
 * command_timeout_ticks=... max_pressure_counts=...[ ack_seq=...]" on the console: at boot
 * (ack_seq < 0: none) and at every accepted Hello with the seq of its HelloAck (which names
 * the same target). */
void sg_board_banner(const sg_board* b, const char* event, uint32_t now, int32_t ack_seq);
/* One byte from the protocol UART, at hardware tick `now`. */
void sg_board_on_byte(sg_board* b, uint8_t byte, uint32_t now);
/* The sample schedule: samples, checks and streams for every tick up to `now` (a tick that
 * was missed is not made up: the next frame says ADC overrun). */
void sg_board_on_ticks(sg_board* b, uint32_t now);
/* The main loop's body: drains the UART, runs due ticks, idles. Never returns from sg_board_run. */
void sg_board_poll(sg_board* b);
void sg_board_run(sg_board* b);

#ifdef __cplusplus
}
#endif
#endif

/* Instructions per frame of the board's protocol work, measured in QEMU with `-icount
 * shift=0` (one virtual nanosecond per guest instruction): for each channel count, N board
 * periods of "decode one ValveCommand byte by byte, apply it, sample, encode and send one
 * SensorFrame", timed on SysTick, whose clock is the virtual clock. Printed on the console as
 * "sgfw bench channels=C periods=N instructions_per_period=I". Run: bench/firmware_bench.py */
#include "sg_board.h"
#include "sg_hal.h"

#include "../targets/cortex_m/cortex_m.h"

#ifndef SG_BENCH_CPU_HZ
#error "SG_BENCH_CPU_HZ (the target's SysTick clock) must be defined by the Makefile"
#endif
#define PERIODS 2000u

static sg_board board;

/* Virtual nanoseconds since sg_hal_init: whole ticks from the interrupt count plus the
 * current tick's elapsed SysTick counts (read twice around the count to see a wrap). */
static uint64_t now_ns(void) {
  uint32_t t, v;
  do {
    t = sg_hal_ticks();
    v = SYST_CVR;
  } while (t != sg_hal_ticks());
  const uint32_t reload = SYST_RVR + 1u;
  return (uint64_t)t * 1000000u + (uint64_t)(reload - v) * 1000000000u / SG_BENCH_CPU_HZ;
}

static char* put_u32(char* p, uint32_t v) {
  char d[10];
  int n = 0;
  do d[n++] = (char)('0' + v % 10u); while ((v /= 10u) != 0);
  while (n > 0) *p++ = d[--n];
  return p;
}
static char* put_str(char* p, const char* s) {
  while (*s) *p++ = *s++;
  return p;
}

static uint32_t bench(uint8_t channels) {
  const sg_board_config cfg = {channels, 1000, 0xFFFFFFFFu, 0xFFFFu};
  sg_board_init(&board, &cfg);
  uint8_t frame[SG_MAX_FRAME];
  sg_msg m;
  m.type = SG_HELLO, m.seq = 0, m.u.hello.version = SG_PROTOCOL_VERSION, m.u.hello.flags = 0;
  size_t n = sg_encode_frame(&m, frame, SG_PROTOCOL_VERSION);
  for (size_t i = 0; i < n; ++i) sg_board_on_byte(&board, frame[i], 0);
  m.type = SG_VALVE_COMMAND;
  m.u.valve.channels = channels;
  for (int i = 0; i < SG_MAX_CHANNELS; ++i) m.u.valve.valve[i] = (uint16_t)(1000 + 97 * i);
  n = sg_encode_frame(&m, frame, SG_PROTOCOL_VERSION); /* the host's work: not timed */
  const uint64_t t0 = now_ns();
  for (uint32_t k = 1; k <= PERIODS; ++k) {
    for (size_t i = 0; i < n; ++i) sg_board_on_byte(&board, frame[i], k);
    sg_board_on_ticks(&board, k);
  }
  return (uint32_t)((now_ns() - t0) / PERIODS);
}

int main(void) {
  static const uint8_t kChannels[] = {2, 4, 6, 16};
  sg_hal_init(1000);
  for (unsigned i = 0; i < sizeof kChannels; ++i) {
    const uint32_t insns = bench(kChannels[i]);
    char line[96];
    char* p = put_str(put_str(line, "sgfw bench target="), sg_hal_target());
    p = put_u32(put_str(p, " channels="), kChannels[i]);
    p = put_u32(put_str(p, " periods="), PERIODS);
    p = put_u32(put_str(p, " instructions_per_period="), insns);
    *p++ = '\n';
    *p = '\0';
    sg_hal_console(line);
  }
  sg_hal_console("sgfw bench done\n");
  for (;;) sg_hal_idle(sg_hal_ticks());
}

/* The firmware's entry point on every target: the configuration, then the board's loop. */
#include "sg_board.h"
#include "sg_hal.h"

#ifndef SG_FW_CHANNELS
#define SG_FW_CHANNELS 6 /* a hand of three fingers of two segments, or fewer fingers */
#endif
#ifndef SG_FW_RATE_HZ
#define SG_FW_RATE_HZ 1000
#endif
#ifndef SG_FW_COMMAND_TIMEOUT_MS
#define SG_FW_COMMAND_TIMEOUT_MS 50 /* the virtual rig's default command_timeout_ms */
#endif
#ifndef SG_FW_MAX_PRESSURE_COUNTS
#define SG_FW_MAX_PRESSURE_COUNTS 3400 /* 3.0 bar with the examples' calibration (400 + 1000/bar) */
#endif

static sg_board board; /* static, not on the 4 KiB stack: it holds the decoder's buffer */

int main(void) {
  const sg_board_config cfg = {SG_FW_CHANNELS, SG_FW_RATE_HZ,
                               SG_FW_COMMAND_TIMEOUT_MS * SG_FW_RATE_HZ / 1000u, SG_FW_MAX_PRESSURE_COUNTS};
  sg_hal_init(cfg.rate_hz);
  sg_board_init(&board, &cfg);
  sg_board_banner(&board, "boot", sg_hal_ticks(), -1);
  sg_board_run(&board);
  return 0;
}

/* The board's hardware layer: everything the portable core (sg_board.c) needs from a
 * microcontroller, and nothing else. Port the firmware to another MCU by implementing
 * these functions (docs/firmware.md, "Porting the hardware layer"). On the QEMU targets the
 * ADC and the valves are a small plant model (firmware/targets/qemu/plant.c), since QEMU
 * emulates no pneumatics; the UART and the tick timer are the machines' real registers. */
#ifndef SG_HAL_H
#define SG_HAL_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Clocks, pins, UARTs, the sample timer at rate_hz; valves closed (0 counts). */
void sg_hal_init(uint32_t rate_hz);
/* Sample-timer ticks since sg_hal_init: the board's clock, advanced by the timer interrupt. */
uint32_t sg_hal_ticks(void);
/* Samples the ADC channels [0, n): flex amplifiers and pressure transducers, raw counts. */
void sg_hal_adc_sample(uint16_t* flex, uint16_t* pressure, int n);
/* Sets valve channel ch (0..n-1) to `counts` (the DAC or PWM counts of its set-point). */
void sg_hal_valve_set(int ch, uint16_t counts);
/* Opens every chamber to atmosphere at once (the vent path, not a set-point of 0). */
void sg_hal_vent(void);
/* One received byte of the protocol UART into *byte: 1, or 0 if none is waiting. */
int sg_hal_uart_read(uint8_t* byte);
/* Sends n bytes on the protocol UART (returns when they are queued or sent). */
void sg_hal_uart_write(const uint8_t* data, size_t n);
/* Human-readable diagnostics on a second channel (a second UART, semihosting, nothing). */
void sg_hal_console(const char* text);
/* Sleeps until the next interrupt (WFI), unless a received byte is waiting or the tick
 * count is no longer `seen_tick` (checked with interrupts masked, so that neither can slip
 * in between the check and the sleep); may return at once. */
void sg_hal_idle(uint32_t seen_tick);
/* The name of the build target, e.g. "mps2-an385": 1..24 printable ASCII characters without
 * a space (the HelloAck carries it up to its first character outside that). */
const char* sg_hal_target(void);

#ifdef __cplusplus
}
#endif
#endif

/* The stand-in for the pneumatics on the QEMU targets: QEMU emulates a Cortex-M and its
 * UARTs and timers, not valves and transducers, so the ADC readings and valve outputs of
 * sg_hal.h come from this model. Per channel, in raw counts with the examples' calibration
 * (examples/rig.toml): a valve set-point of v counts (1365 per bar) pulls the chamber
 * pressure towards 400 + v x 1000/1365 counts (1000 per bar above an offset of 400) with a
 * first-order lag of 16 samples; venting pulls it to 400 counts with a lag of 4. The flex
 * reading is 1024 + 0.8 x (pressure - 400) counts, i.e. 0.8 rad per bar. Integer arithmetic
 * only: the Cortex-M3 has no FPU. */
#ifndef SG_QEMU_PLANT_H
#define SG_QEMU_PLANT_H
#include <stdint.h>

void sg_plant_reset(void);
void sg_plant_valve(int ch, uint16_t counts);
void sg_plant_vent(void);
/* Advances one sample period and reads channels [0, n). */
void sg_plant_sample(uint16_t* flex, uint16_t* pressure, int n);
#endif

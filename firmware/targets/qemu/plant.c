#include "plant.h"

#include "sg_protocol.h"

#define P_OFFSET 400
#define Q_OFFSET 1024
#define SHIFT 8 /* pressure kept in 1/256 counts so that the lag does not stall on rounding */

static int32_t p_q8[SG_MAX_CHANNELS];
static uint16_t valve[SG_MAX_CHANNELS];
static int vented;

void sg_plant_reset(void) {
  for (int i = 0; i < SG_MAX_CHANNELS; ++i) p_q8[i] = P_OFFSET << SHIFT, valve[i] = 0;
  vented = 0;
}

void sg_plant_valve(int ch, uint16_t counts) {
  if (ch >= 0 && ch < SG_MAX_CHANNELS) valve[ch] = counts;
  vented = 0;
}

void sg_plant_vent(void) {
  vented = 1;
  for (int i = 0; i < SG_MAX_CHANNELS; ++i) valve[i] = 0;
}

void sg_plant_sample(uint16_t* flex, uint16_t* pressure, int n) {
  for (int i = 0; i < n; ++i) {
    const int32_t target = (P_OFFSET + (int32_t)valve[i] * 1000 / 1365) << SHIFT;
    p_q8[i] += (target - p_q8[i]) / (vented ? 4 : 16);
    const int32_t p = p_q8[i] >> SHIFT;
    pressure[i] = (uint16_t)p;
    flex[i] = (uint16_t)(Q_OFFSET + (p - P_OFFSET) * 4 / 5);
  }
}

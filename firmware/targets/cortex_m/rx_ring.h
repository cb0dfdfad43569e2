/* Single-producer (the UART receive interrupt) single-consumer (the main loop) byte ring.
 * 256 bytes: ten of the longest ValveCommands, far more than arrive between two samples. */
#ifndef SG_RX_RING_H
#define SG_RX_RING_H
#include <stdint.h>

typedef struct {
  volatile uint8_t head, tail; /* uint8_t indices wrap at 256 by themselves */
  volatile uint32_t dropped;   /* bytes lost to a full ring (the decoder then refuses a frame) */
  uint8_t data[256];
} sg_rx_ring;

static inline void sg_rx_push(sg_rx_ring* r, uint8_t byte) {
  if ((uint8_t)(r->head + 1u) == r->tail) {
    ++r->dropped;
    return;
  }
  r->data[r->head] = byte;
  r->head = (uint8_t)(r->head + 1u);
}
static inline int sg_rx_pop(sg_rx_ring* r, uint8_t* byte) {
  if (r->tail == r->head) return 0;
  *byte = r->data[r->tail];
  r->tail = (uint8_t)(r->tail + 1u);
  return 1;
}
static inline int sg_rx_empty(const sg_rx_ring* r) { return r->tail == r->head; }
#endif

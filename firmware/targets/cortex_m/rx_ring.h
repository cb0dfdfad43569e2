/* Single-producer (the UART receive interrupt) single-consumer (the main loop) byte ring.
 * 256 bytes: ten of the longest ValveCommands, far more than arrive between two samples. A
 * HAL stops draining its UART while the ring is full (sg_rx_full) and resumes once the main
 * loop has emptied it, so bytes wait in the UART instead of being lost here. */
#ifndef SG_RX_RING_H
#define SG_RX_RING_H
#include <stdint.h>

typedef struct {
  volatile uint8_t head, tail; /* uint8_t indices wrap at 256 by themselves */
  volatile uint32_t dropped;   /* bytes lost (the decoder then refuses a frame) */
  uint8_t data[256];
} sg_rx_ring;

static inline int sg_rx_empty(const sg_rx_ring* r) { return r->tail == r->head; }
static inline int sg_rx_full(const sg_rx_ring* r) { return (uint8_t)(r->head + 1u) == r->tail; }

static inline void sg_rx_push(sg_rx_ring* r, uint8_t byte) {
  if (sg_rx_full(r)) {
    ++r->dropped;
    return;
  }
  r->data[r->head] = byte;
  r->head = (uint8_t)(r->head + 1u);
}
static inline int sg_rx_pop(sg_rx_ring* r, uint8_t* byte) {
  if (sg_rx_empty(r)) return 0;
  *byte = r->data[r->tail];
  r->tail = (uint8_t)(r->tail + 1u);
  return 1;
}
#endif

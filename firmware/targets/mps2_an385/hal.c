/* Hardware layer of the ARM MPS2 board with the AN385 image (Cortex-M3, 25 MHz), as QEMU's
 * `-M mps2-an385` emulates it: the protocol on CMSDK APB UART0 (0x40004000, receive
 * interrupt 0), the console on UART1 (0x40005000), SysTick as the sample timer. The ADC and
 * valves are the plant model (../qemu/plant.h): the board has neither. */
#include "sg_hal.h"

#include "../cortex_m/cortex_m.h"
#include "../cortex_m/rx_ring.h"
#include "../qemu/plant.h"

#define CPU_HZ 25000000u
#define UART0 0x40004000u
#define UART1 0x40005000u
#define UART_DATA(b) SG_REG((b) + 0x00u)
#define UART_STATE(b) SG_REG((b) + 0x04u) /* bit 0 TX full, 1 RX full, 3 RX overrun (write 1 clears) */
#define UART_CTRL(b) SG_REG((b) + 0x08u)  /* bit 0 TX enable, 1 RX enable, 3 RX interrupt */
#define UART_INTCLR(b) SG_REG((b) + 0x0Cu)
#define UART_BAUDDIV(b) SG_REG((b) + 0x10u)
#define UART0_RX_IRQ 0

static volatile uint32_t ticks;
static sg_rx_ring rx;

void SysTick_Handler(void) { ++ticks; }

/* Acknowledge first, then drain. The RX interrupt status is set only when a byte arrives;
 * acknowledged after the drain, a byte arriving between the last "empty" and the
 * acknowledgement loses its interrupt, and with the holding register full the UART takes
 * nothing more: receive stops for good (seen in QEMU on a loaded host, docs/firmware.md). A
 * full ring pauses receive: the byte waits in the holding register (and QEMU holds the rest
 * back) until the main loop has emptied the ring and drains again. */
static volatile int rx_paused;

static void drain_rx(void) {
  UART_INTCLR(UART0) = 2u;
  while (UART_STATE(UART0) & 2u) {
    if (sg_rx_full(&rx)) {
      UART_CTRL(UART0) = 1u | 2u;
      rx_paused = 1;
      return;
    }
    sg_rx_push(&rx, (uint8_t)UART_DATA(UART0));
  }
  if (UART_STATE(UART0) & 8u) { /* a byte overwritten unread: the decoder then refuses its frame */
    UART_STATE(UART0) = 8u;
    ++rx.dropped;
  }
}

void Irq0_Handler(void) { drain_rx(); }

static void uart_put(uint32_t base, uint8_t byte) {
  while (UART_STATE(base) & 1u) {
  }
  UART_DATA(base) = byte;
}

void sg_hal_init(uint32_t rate_hz) {
  UART_BAUDDIV(UART0) = 25; /* 1 Mbaud at 25 MHz (the rig's transport.baud) */
  UART_CTRL(UART0) = 1u | 2u | 8u;
  UART_BAUDDIV(UART1) = 217; /* 115200 baud */
  UART_CTRL(UART1) = 1u;
  sg_nvic_enable(UART0_RX_IRQ);
  sg_plant_reset();
  sg_systick_start(CPU_HZ, rate_hz);
}

uint32_t sg_hal_ticks(void) { return ticks; }
void sg_hal_adc_sample(uint16_t* flex, uint16_t* pressure, int n) { sg_plant_sample(flex, pressure, n); }
void sg_hal_valve_set(int ch, uint16_t counts) { sg_plant_valve(ch, counts); }
void sg_hal_vent(void) { sg_plant_vent(); }
int sg_hal_uart_read(uint8_t* byte) {
  if (sg_rx_pop(&rx, byte)) return 1;
  if (!rx_paused) return 0;
  sg_irq_disable(); /* the interrupt on before the drain: a byte after its last look still interrupts */
  rx_paused = 0;
  UART_CTRL(UART0) = 1u | 2u | 8u;
  drain_rx();
  sg_irq_enable();
  return sg_rx_pop(&rx, byte);
}

void sg_hal_uart_write(const uint8_t* data, size_t n) {
  for (size_t i = 0; i < n; ++i) uart_put(UART0, data[i]);
}

void sg_hal_console(const char* text) {
  while (*text) uart_put(UART1, (uint8_t)*text++);
}

void sg_hal_idle(uint32_t seen_tick) {
  sg_irq_disable();
  if (sg_rx_empty(&rx) && ticks == seen_tick) sg_wfi();
  sg_irq_enable();
}

const char* sg_hal_target(void) { return "mps2-an385"; }

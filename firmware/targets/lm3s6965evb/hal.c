/* Hardware layer of TI's LM3S6965 evaluation board (Stellaris Cortex-M3), as QEMU's
 * `-M lm3s6965evb` emulates it: the protocol on PL011 UART0 (0x4000C000, interrupt 5,
 * 16-byte FIFOs), the console on UART1 (0x4000D000), SysTick as the sample timer. The ADC and
 * valves are the plant model (../qemu/plant.h): QEMU's Stellaris ADC has no signal source. */
#include "sg_hal.h"

#include "../cortex_m/cortex_m.h"
#include "../cortex_m/rx_ring.h"
#include "../qemu/plant.h"

#define CPU_HZ 12000000u /* the 12 MHz system clock after reset (RCC not reprogrammed) */
#define SYSCTL_RCGC1 SG_REG(0x400FE104u) /* bit 0 UART0, bit 1 UART1 clock gates */
#define UART0 0x4000C000u
#define UART1 0x4000D000u
#define UART_DR(b) SG_REG((b) + 0x000u)
#define UART_FR(b) SG_REG((b) + 0x018u) /* bit 4 RX FIFO empty, bit 5 TX FIFO full */
#define UART_IBRD(b) SG_REG((b) + 0x024u)
#define UART_FBRD(b) SG_REG((b) + 0x028u)
#define UART_LCRH(b) SG_REG((b) + 0x02Cu) /* 0x70: 8 bits, FIFOs on */
#define UART_CTL(b) SG_REG((b) + 0x030u)  /* bit 0 enable, 8 TX, 9 RX */
#define UART_IMSC(b) SG_REG((b) + 0x038u) /* bit 4 RX, bit 6 RX timeout */
#define UART_ICR(b) SG_REG((b) + 0x044u)
#define UART0_IRQ 5

static volatile uint32_t ticks;
static sg_rx_ring rx;

void SysTick_Handler(void) { ++ticks; }

/* Acknowledge first, then drain (as on the mps2-an385): QEMU's PL011 raises the RX interrupt
 * when its FIFO goes from empty to one byte; acknowledged after the drain, a byte arriving in
 * between loses its interrupt and the FIFO fills without another one. A full ring pauses
 * receive: the bytes wait in the FIFO (and QEMU holds the rest back) until the main loop has
 * emptied the ring and drains again. */
static volatile int rx_paused;

static void drain_rx(void) {
  UART_ICR(UART0) = 0x50u;
  while (!(UART_FR(UART0) & 0x10u)) {
    if (sg_rx_full(&rx)) {
      UART_IMSC(UART0) = 0;
      rx_paused = 1;
      return;
    }
    sg_rx_push(&rx, (uint8_t)UART_DR(UART0));
  }
}

void Irq5_Handler(void) { drain_rx(); }

static void uart_put(uint32_t base, uint8_t byte) {
  while (UART_FR(base) & 0x20u) {
  }
  UART_DR(base) = byte;
}

static void uart_setup(uint32_t base, uint32_t baud) {
  const uint32_t div64 = (CPU_HZ * 4u + baud / 2u) / baud; /* 64 x CPU_HZ / (16 x baud) */
  UART_CTL(base) = 0;
  UART_IBRD(base) = div64 >> 6;
  UART_FBRD(base) = div64 & 63u;
  UART_LCRH(base) = 0x70u;
  UART_CTL(base) = 1u | (1u << 8) | (1u << 9);
}

void sg_hal_init(uint32_t rate_hz) {
  SYSCTL_RCGC1 |= 3u;
  uart_setup(UART0, 750000u); /* the fastest standard rate at 12 MHz (16x oversampling) */
  uart_setup(UART1, 115200u);
  UART_IMSC(UART0) = 0x50u;
  sg_nvic_enable(UART0_IRQ);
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
  sg_irq_disable(); /* unmask before the drain: a byte after its last look still interrupts */
  rx_paused = 0;
  UART_IMSC(UART0) = 0x50u;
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

const char* sg_hal_target(void) { return "lm3s6965evb"; }

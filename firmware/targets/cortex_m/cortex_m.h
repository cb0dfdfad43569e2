/* The ARMv7-M core peripherals every Cortex-M target uses the same way: SysTick as the
 * sample timer, the NVIC enable registers, interrupt masking and WFI. */
#ifndef SG_CORTEX_M_H
#define SG_CORTEX_M_H
#include <stdint.h>

#define SG_REG(addr) (*(volatile uint32_t*)(addr))
#define SYST_CSR SG_REG(0xE000E010u)
#define SYST_RVR SG_REG(0xE000E014u)
#define SYST_CVR SG_REG(0xE000E018u)
#define NVIC_ISER0 SG_REG(0xE000E100u)

/* SysTick at rate_hz from the core clock cpu_hz (reload < 2^24: rate_hz >= cpu_hz / 2^24). */
static inline void sg_systick_start(uint32_t cpu_hz, uint32_t rate_hz) {
  SYST_RVR = cpu_hz / rate_hz - 1u;
  SYST_CVR = 0;
  SYST_CSR = 7u; /* enable, interrupt, core clock */
}
static inline void sg_nvic_enable(int irq) { NVIC_ISER0 = 1u << irq; }
static inline void sg_irq_disable(void) { __asm volatile("cpsid i" ::: "memory"); }
static inline void sg_irq_enable(void) { __asm volatile("cpsie i" ::: "memory"); }
/* Wakes on a pending interrupt even while masked, so mask - check - wfi - unmask loses none. */
static inline void sg_wfi(void) { __asm volatile("wfi" ::: "memory"); }
#endif

// Start-up of the processor-in-the-loop image: the STM32F405's vector table (16 core vectors
// and its 82 interrupts), .data copy, .bss clear, FPU enable, main(). A fault ends the image
// through semihosting with a status the simulator reports (PIL_EXIT_* in explore/pil_msg.h).
#include <stdint.h>

#include "explore/pil_msg.h"
#include "semihost.h"
#include "usart.h"

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
int main(void);
void Reset_Handler(void);
void HardFault_Handler(void);
void Fault_Handler(void);
void Default_Handler(void);

#define STM32F405_IRQS 82

void Reset_Handler(void) {
  const uint32_t *src = &_sidata;
  for (uint32_t *dst = &_sdata; dst < &_edata;) {
    *dst++ = *src++;
  }
  for (uint32_t *dst = &_sbss; dst < &_ebss;) {
    *dst++ = 0u;
  }
  // CPACR: full access to CP10 and CP11 (the FPU) before the first float instruction.
  volatile uint32_t *cpacr = (volatile uint32_t *)0xE000ED88u;
  *cpacr |= (0xFu << 20);
  __asm__ volatile("dsb\n\tisb" ::: "memory");
  semihost_exit(main());
}

void HardFault_Handler(void) {
  semihost_exit(PIL_EXIT_HARDFAULT);
}

void Fault_Handler(void) {  // NMI, MemManage, BusFault, UsageFault
  semihost_exit(PIL_EXIT_FAULT);
}

void Default_Handler(void) {  // SVC, PendSV, SysTick and every interrupt but USART1's
  semihost_exit(PIL_EXIT_IRQ);
}

typedef void (*vector_t)(void);

#define D1 Default_Handler
#define D4 D1, D1, D1, D1
#define D8 D4, D4
#define D32 D8, D8, D8, D8

// Core vectors: initial SP, Reset, NMI, HardFault, MemManage, BusFault, UsageFault, 4 reserved,
// SVC, DebugMon, reserved, PendSV, SysTick; then WWDG (IRQ 0) .. FPU (IRQ 81), of which only
// USART1 (IRQ 37) is enabled.
__attribute__((section(".isr_vector"),
               used)) static const vector_t g_vectors[16 + STM32F405_IRQS] = {(vector_t)(&_estack),
                                                                              Reset_Handler,
                                                                              Fault_Handler,
                                                                              HardFault_Handler,
                                                                              Fault_Handler,
                                                                              Fault_Handler,
                                                                              Fault_Handler,
                                                                              0,
                                                                              0,
                                                                              0,
                                                                              0,
                                                                              Default_Handler,
                                                                              Default_Handler,
                                                                              0,
                                                                              Default_Handler,
                                                                              Default_Handler,
                                                                              D32,
                                                                              D4,
                                                                              D1,
                                                                              USART1_IRQHandler,
                                                                              D32,
                                                                              D8,
                                                                              D4};

_Static_assert(sizeof(g_vectors) / sizeof(g_vectors[0]) == 16 + STM32F405_IRQS,
               "one vector per core exception and interrupt");

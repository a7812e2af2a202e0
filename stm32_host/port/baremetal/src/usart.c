// Register-level USART1 driver. Clock enables and pin muxing are what the real chip needs;
// QEMU's netduinoplus2 ignores them (RCC and GPIO are unimplemented devices there).
#include "usart.h"

#include <stddef.h>

#define REG(addr) (*(volatile uint32_t *)(addr))

#define RCC_BASE 0x40023800u
#define RCC_AHB1ENR REG(RCC_BASE + 0x30u)
#define RCC_APB2ENR REG(RCC_BASE + 0x44u)
#define RCC_AHB1ENR_GPIOAEN (1u << 0)
#define RCC_APB2ENR_USART1EN (1u << 4)

#define GPIOA_BASE 0x40020000u
#define GPIOA_MODER REG(GPIOA_BASE + 0x00u)
#define GPIOA_AFRH REG(GPIOA_BASE + 0x24u)

#define USART_SR REG(USART1_BASE + 0x00u)
#define USART_DR REG(USART1_BASE + 0x04u)
#define USART_BRR REG(USART1_BASE + 0x08u)
#define USART_CR1 REG(USART1_BASE + 0x0Cu)
#define USART_CR2 REG(USART1_BASE + 0x10u)
#define USART_CR3 REG(USART1_BASE + 0x14u)

#define SR_ORE (1u << 3)
#define SR_RXNE (1u << 5)
#define SR_TXE (1u << 7)
#define CR1_RE (1u << 2)
#define CR1_TE (1u << 3)
#define CR1_RXNEIE (1u << 5)
#define CR1_UE (1u << 13)

#define NVIC_ISER(n) REG(0xE000E100u + 4u * (n))

static uint32_t g_overruns;
static uint32_t g_dropped;
static ring_t *g_rx;
static volatile bool g_rx_paused;  // the ISR found the ring full and stopped itself

uint32_t usart_brr(uint32_t pclk_hz, uint32_t baud) {
  return (pclk_hz + baud / 2u) / baud;
}

void usart1_init(uint32_t pclk_hz, uint32_t baud) {
  RCC_AHB1ENR |= RCC_AHB1ENR_GPIOAEN;
  RCC_APB2ENR |= RCC_APB2ENR_USART1EN;
  // PA9, PA10: alternate function mode (0b10), AF7 (USART1).
  GPIOA_MODER = (GPIOA_MODER & ~((3u << 18) | (3u << 20))) | (2u << 18) | (2u << 20);
  GPIOA_AFRH = (GPIOA_AFRH & ~((0xFu << 4) | (0xFu << 8))) | (7u << 4) | (7u << 8);
  USART_CR1 = 0u;  // 8 data bits, no parity, 16x oversampling
  USART_CR2 = 0u;  // 1 stop bit
  USART_CR3 = 0u;  // no flow control, no DMA
  USART_BRR = usart_brr(pclk_hz, baud);
  USART_CR1 = CR1_UE | CR1_TE | CR1_RE;
}

void usart1_putc(uint8_t byte) {
  while ((USART_SR & SR_TXE) == 0u) {
  }
  USART_DR = byte;
}

void usart1_write(const uint8_t *bytes, uint32_t n) {
  for (uint32_t i = 0; i < n; ++i) {
    usart1_putc(bytes[i]);
  }
}

uint8_t usart1_getc(void) {
  uint32_t sr;
  do {
    sr = USART_SR;
  } while ((sr & SR_RXNE) == 0u);
  if ((sr & SR_ORE) != 0u) {
    ++g_overruns;  // reading SR then DR clears it
  }
  return (uint8_t)(USART_DR & 0xFFu);
}

uint32_t usart1_overruns(void) {
  return g_overruns;
}

void usart1_rx_irq_start(ring_t *rx) {
  g_rx = rx;
  USART_CR1 |= CR1_RXNEIE;
  NVIC_ISER(USART1_IRQN / 32u) = 1u << (USART1_IRQN % 32u);
}

void USART1_IRQHandler(void) {
  const uint32_t sr = USART_SR;
  if ((sr & SR_RXNE) == 0u) {
    return;
  }
  if (g_rx != NULL && ring_space(g_rx) == 0u) {
    // Full: leave the byte in DR and stop the interrupt. The sender is held back (RXNE stays
    // set: on the real chip the next byte would overrun, under QEMU it simply waits) until
    // usart1_wait_byte has made room.
    USART_CR1 &= ~CR1_RXNEIE;
    g_rx_paused = true;
    return;
  }
  if ((sr & SR_ORE) != 0u) {
    ++g_overruns;
  }
  const uint8_t byte = (uint8_t)(USART_DR & 0xFFu);  // clears RXNE: QEMU offers the next byte
  if (g_rx == NULL || ring_put(g_rx, byte) != SCOUT_OK) {
    ++g_dropped;
  }
}

uint32_t usart1_rx_dropped(void) {
  return g_dropped;
}

uint8_t usart1_wait_byte(ring_t *rx) {
  uint8_t byte = 0u;
  for (;;) {
    // PRIMASK set: an interrupt that comes after the check still ends the WFI, and is taken
    // once PRIMASK is cleared, so no byte can slip in between the check and the sleep.
    __asm__ volatile("cpsid i" ::: "memory");
    if (ring_count(rx) == 0u) {
      __asm__ volatile("dsb\n\twfi" ::: "memory");
    }
    __asm__ volatile("cpsie i\n\tisb" ::: "memory");
    if (ring_get(rx, &byte) == SCOUT_OK) {
      if (g_rx_paused) {  // the ISR is off, so this read-modify-write cannot race it
        g_rx_paused = false;
        USART_CR1 |= CR1_RXNEIE;
      }
      return byte;
    }
  }
}

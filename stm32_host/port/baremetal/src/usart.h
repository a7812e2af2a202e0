/// @file usart.h
/// Polled driver for the STM32F4 USART (RM0090 section 30: SR, DR, BRR, CR1), 8N1, no
/// interrupts, no DMA. On the Crazyflie's STM32F405 and under qemu-system-arm -M netduinoplus2
/// (whose first -serial is USART1). QEMU's model (hw/char/stm32f2xx_usart.c) drops every byte
/// received while CR1.UE or CR1.RE is clear, and offers the next byte only after DR was read
/// (RXNE back-pressure), so the host may write a whole message at once once UE | RE are set.
#ifndef PIL_USART_H
#define PIL_USART_H

#include <stdbool.h>
#include <stdint.h>

#include "scout/ring.h"

/// USART1 registers (APB2).
#define USART1_BASE 0x40011000u

/// Bus clock after reset: the 16 MHz HSI, no PLL (the image never changes the clock tree).
#define USART_PCLK_RESET_HZ 16000000u

/// Enables the clocks of USART1 and GPIOA, routes PA9 (TX) / PA10 (RX) to AF7, sets the baud
/// rate from pclk_hz (> 0) and baud (> 0, <= pclk_hz / 16) and enables transmitter and receiver.
void usart1_init(uint32_t pclk_hz, uint32_t baud);

/// BRR value for 16x oversampling: mantissa << 4 | fraction, i.e. round(pclk_hz / baud).
uint32_t usart_brr(uint32_t pclk_hz, uint32_t baud);

/// Writes one byte (waits for TXE).
void usart1_putc(uint8_t byte);

/// Writes n bytes.
void usart1_write(const uint8_t *bytes, uint32_t n);

/// USART1 interrupt number on the STM32F405 (vector 16 + 37).
#define USART1_IRQN 37u

/// Receives by interrupt from now on: every byte goes into `rx` (which must outlive the
/// driver). A full ring pauses the interrupt with the byte left in DR until
/// usart1_wait_byte() has taken one out (no byte is lost under QEMU, whose sender waits while
/// RXNE is set). usart1_getc() must not be used after this.
void usart1_rx_irq_start(ring_t *rx);

/// The USART1 interrupt: RXNE -> one byte into the ring.
void USART1_IRQHandler(void);

/// Bytes dropped because no ring was set (0 in normal use).
uint32_t usart1_rx_dropped(void);

/// Waits (WFI, interrupts masked around the check so that no wake-up is lost) until the ring
/// has a byte, and returns it.
uint8_t usart1_wait_byte(ring_t *rx);

/// Waits for one received byte (RXNE) and returns it; a lost byte (overrun, ORE) counts in
/// usart1_overruns().
uint8_t usart1_getc(void);

/// Bytes lost to receiver overruns so far.
uint32_t usart1_overruns(void);

#endif

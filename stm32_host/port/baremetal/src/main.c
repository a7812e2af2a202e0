// The processor-in-the-loop image: USART1 bytes -> link frames -> PIL messages -> pil_fw, whose
// answers go back as link frames. Lockstep: the simulator's PIL_MSG_CLOCK is the fixed-rate
// tick (one explore_step each); on the drone the Crazyflie app's task delay plays that role.
#include <stddef.h>
#include <stdint.h>

#include "explore/pil_msg.h"
#include "pil_fw.h"
#include "scout/link.h"
#include "usart.h"

/// The emulated line rate does not matter (QEMU moves bytes as fast as they are read); this is
/// the rate a real board would run the link at.
#define PIL_BAUD 115200u

/// Receive ring (ISR -> main loop); a full ring holds the sender back (usart.h), so its size
/// only sets how far the ISR may run ahead of the decoder.
#define RX_RING_BYTES 512u

static pil_fw_t g_fw;
static link_decoder_t g_dec;
static uint8_t g_rx_buf[RX_RING_BYTES];
static ring_t g_rx;

static void send_msg(const pil_msg_t *msg, void *user) {
  (void)user;
  uint8_t frame[LINK_FRAME_MAX];
  size_t n = 0;
  if (pil_msg_frame(msg, frame, sizeof frame, &n) == SCOUT_OK) {
    usart1_write(frame, (uint32_t)n);
  }
}

static void send_hello(void) {
  pil_msg_t m;
  m.type = PIL_MSG_HELLO;
  m.u.hello.version = (uint8_t)PIL_MSG_VERSION;
  send_msg(&m, NULL);
}

int main(void) {
  usart1_init(USART_PCLK_RESET_HZ, PIL_BAUD);
  (void)ring_init(&g_rx, g_rx_buf, RX_RING_BYTES);
  usart1_rx_irq_start(&g_rx);
  link_decoder_init(&g_dec);
  pil_fw_init(&g_fw, send_msg, NULL);
  send_hello();  // the receiver is on: the simulator may send
  while (!g_fw.quit) {
    pil_fw_feed(&g_fw, &g_dec, usart1_wait_byte(&g_rx));
  }
  return PIL_EXIT_OK;
}

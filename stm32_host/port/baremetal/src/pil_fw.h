/// @file pil_fw.h
/// The firmware's application layer in the processor-in-the-loop image: one PIL message in,
/// its answer out, over the same exploration library, target map and GAP8 link dispatch as the
/// Crazyflie app (port/crazyflie/src/scout_app.c) and the simulator's host-compiled node
/// (sim_host/src/stm32_node.cpp), step for step. No I/O here: main.c owns the USART, so the
/// same file could run on the host.
#ifndef PIL_FW_H
#define PIL_FW_H

#include <stdbool.h>
#include <stdint.h>

#include "explore/explore.h"
#include "explore/pil_msg.h"
#include "explore/target_link.h"
#include "explore/target_map.h"

/// Sends one message (main.c: encode, frame, USART).
typedef void (*pil_fw_send_fn)(const pil_msg_t *msg, void *user);

typedef struct pil_fw {
  explore_t ex;
  target_map_t map;
  target_link_t link;
  pil_tof_t tof;      ///< the latest Multi-ranger reading
  bool have_tof;      ///< one arrived since the mission start
  pil_state_t state;  ///< the latest state estimate
  /// The frozen-driver rule: the last range of each sensor and since when (-1 unset), ms.
  uint16_t frozen_mm[EXPLORE_TOF_COUNT];
  int32_t frozen_since_ms[EXPLORE_TOF_COUNT];
  bool running;  ///< a mission is configured and started
  bool quit;     ///< PIL_MISSION_QUIT received: main() ends the image
  int32_t mission_id;
  bool gap8_stale;  ///< target_link_gap8_stale at the latest step
  uint32_t gap8_stale_events;
  uint32_t chunks, bytes;  ///< PIL_MSG_LINK messages and their bytes fed this mission
  pil_fw_send_fn send;
  void *user;
} pil_fw_t;

/// Resets everything (no mission); answers go through send(msg, user).
void pil_fw_init(pil_fw_t *fw, pil_fw_send_fn send, void *user);

/// Handles one decoded message from the simulator: MISSION start -> ACK, CLOCK -> one
/// explore_step and its SETPOINT (nothing while no mission runs), REPORT -> the targets and
/// counters, TOF / STATE / LINK -> stored or fed, no answer.
void pil_fw_handle(pil_fw_t *fw, const pil_msg_t *msg);

/// Answers a frame that did not decode (PIL_MSG_ERROR with status and type byte).
void pil_fw_reject(pil_fw_t *fw, scout_status_t status, uint8_t type);

/// One byte from the simulator's serial line: fed to the link decoder `dec`; a complete frame is
/// decoded and handled (pil_fw_handle), a bad frame or message answered (pil_fw_reject). Not
/// reentrant (the decoded packet and message are static, off the image's stack).
void pil_fw_feed(pil_fw_t *fw, link_decoder_t *dec, uint8_t byte);

#endif

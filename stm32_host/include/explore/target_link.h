/// @file target_link.h
/// The STM32's receiving end of the GAP8 link, shared by the Crazyflie app (packets from the
/// firmware's CPX stack) and the simulator (UART bytes from the GAP8 node through the same
/// streaming decoder). Each packet is dispatched by message type: detections go to the target
/// map (with their arrival time, for the clock offset), heartbeats update the clock offset and
/// the detector status; everything else is counted and dropped. No heap, no globals.
#ifndef EXPLORE_TARGET_LINK_H
#define EXPLORE_TARGET_LINK_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "scout/link.h"
#include "scout/status.h"
#include "explore/target_map.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Packet-level counters (the byte-level ones are in decoder.stats).
typedef struct target_link_counters {
  uint32_t packets;        ///< packets handed to target_link_packet()
  uint32_t detections;     ///< detection messages decoded and passed to the map
  uint32_t statuses;       ///< heartbeats decoded
  uint32_t decode_errors;  ///< APP packets of a known type that failed to decode (length, range,
                           ///< version)
  uint32_t ignored;        ///< not function APP, an unknown type, a command (STM32 -> GAP8), NULL
  uint32_t gap8_reboots;   ///< heartbeats whose uptime went backwards (the clock offset restarts)
} target_link_counters_t;

typedef struct target_link {
  link_decoder_t decoder;  ///< UART frames -> packets (target_link_feed only)
  link_packet_t rx;        ///< the decoder's last packet (here, not on the caller's stack)
  link_detections_t det;   ///< the last detections decoded (idem)
  target_link_counters_t counters;
  link_status_t status;  ///< last heartbeat
  bool have_status;
  uint32_t status_arrival_ms;  ///< STM32 time of the last heartbeat
} target_link_t;

/// The GAP8 counts as stale when its last heartbeat arrived longer ago than this, ms: it sends
/// one about every second (nn_detector_config_t.status_every_ms), so three missed ones mean its
/// application or the link is down. Detections keep being used when they come; the exploration
/// never depends on the GAP8.
#define TARGET_LINK_STALE_MS 3000u

/// Resets the counters and the decoder.
void target_link_init(target_link_t *tl);

/// True when no heartbeat arrived within TARGET_LINK_STALE_MS before now_ms (STM32 clock), none
/// ever did, or tl is NULL. Modular time: right across the 49-day wrap of the ms clock.
bool target_link_gap8_stale(const target_link_t *tl, uint32_t now_ms);

/// Dispatches one packet that arrived at arrival_ms (STM32 clock) to tm. SCOUT_OK for an accepted
/// detection or heartbeat, the decoder's error for a bad message, SCOUT_ERR_UNSUPPORTED for a
/// packet that is not ours, SCOUT_ERR_ARG for NULL tl / tm (every case counted when tl is set).
scout_status_t target_link_packet(target_link_t *tl, target_map_t *tm, const link_packet_t *pkt,
                                  uint32_t arrival_ms);

/// Feeds n UART bytes, all arrived by arrival_ms, through tl->decoder and dispatches every
/// complete frame. Returns the number of frames decoded (rejected ones are counted in
/// tl->decoder.stats). NULL tl, tm or bytes (with n > 0) feed nothing.
uint32_t target_link_feed(target_link_t *tl, target_map_t *tm, const uint8_t *bytes, size_t n,
                          uint32_t arrival_ms);

#ifdef __cplusplus
}
#endif
#endif

#include "explore/target_link.h"

#include <string.h>

void target_link_init(target_link_t *tl) {
  if (tl == NULL) {
    return;
  }
  memset(tl, 0, sizeof(*tl));
  link_decoder_init(&tl->decoder);
}

bool target_link_gap8_stale(const target_link_t *tl, uint32_t now_ms) {
  if (tl == NULL || !tl->have_status) {
    return true;
  }
  // A heartbeat stamped after now_ms (a caller's clock behind the link's) is not old.
  const int32_t age = (int32_t)(now_ms - tl->status_arrival_ms);
  return age > (int32_t)TARGET_LINK_STALE_MS;
}

static scout_status_t on_detections(target_link_t *tl, target_map_t *tm, const link_packet_t *pkt,
                                    uint32_t arrival_ms) {
  const scout_status_t st = link_detections_decode(pkt, &tl->det);
  if (st != SCOUT_OK) {
    ++tl->counters.decode_errors;
    return st;
  }
  ++tl->counters.detections;
  (void)target_map_add_detections(tm, &tl->det, arrival_ms);
  return SCOUT_OK;
}

static scout_status_t on_status(target_link_t *tl, target_map_t *tm, const link_packet_t *pkt,
                                uint32_t arrival_ms) {
  link_status_t s;
  const scout_status_t st = link_status_decode(pkt, &s);
  if (st != SCOUT_OK) {
    ++tl->counters.decode_errors;
    return st;
  }
  if (tl->have_status && (int32_t)(s.uptime_ms - tl->status.uptime_ms) < 0) {
    // The GAP8 restarted: its clock began again from 0, the old offset is wrong.
    ++tl->counters.gap8_reboots;
    target_map_clock_reset(tm);
  }
  ++tl->counters.statuses;
  tl->status = s;
  tl->have_status = true;
  tl->status_arrival_ms = arrival_ms;
  // uptime is read when the heartbeat is sent: this sample is the offset + the transport delay.
  target_map_clock_sample(tm, s.uptime_ms, arrival_ms);
  return SCOUT_OK;
}

scout_status_t target_link_packet(target_link_t *tl, target_map_t *tm, const link_packet_t *pkt,
                                  uint32_t arrival_ms) {
  if (tl == NULL) {
    return SCOUT_ERR_ARG;
  }
  ++tl->counters.packets;
  if (tm == NULL || pkt == NULL) {
    ++tl->counters.ignored;
    return SCOUT_ERR_ARG;
  }
  const uint8_t type = pkt->length > 0u ? pkt->data[0] : 0u;
  if (pkt->route.function == LINK_FUNC_APP && type == LINK_MSG_DETECTIONS) {
    return on_detections(tl, tm, pkt, arrival_ms);
  }
  if (pkt->route.function == LINK_FUNC_APP && type == LINK_MSG_STATUS) {
    return on_status(tl, tm, pkt, arrival_ms);
  }
  ++tl->counters.ignored;
  return SCOUT_ERR_UNSUPPORTED;
}

uint32_t target_link_feed(target_link_t *tl, target_map_t *tm, const uint8_t *bytes, size_t n,
                          uint32_t arrival_ms) {
  if (tl == NULL || tm == NULL || bytes == NULL) {
    return 0u;
  }
  uint32_t frames = 0u;
  for (size_t i = 0; i < n; ++i) {
    if (link_decoder_feed(&tl->decoder, bytes[i], &tl->rx) == SCOUT_OK) {
      ++frames;
      (void)target_link_packet(tl, tm, &tl->rx, arrival_ms);
    }
  }
  return frames;
}

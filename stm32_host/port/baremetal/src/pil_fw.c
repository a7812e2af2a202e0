// Mirrors the simulator's host-compiled STM32 node message for message (stm32_node.cpp), so
// that both fly the same trajectory from the same bytes: the same start rules (a repeated start
// of the running mission only re-acknowledges), the same frozen-driver rule, the same order in
// a step (GAP8 staleness, ToF inputs, pose into the target map, explore_step).
#include "pil_fw.h"

#include <string.h>

// The Crazyflie app's frozen-driver rule (scout_app.c, read_ranger).
#define FROZEN_MS ((int32_t)EXPLORE_TOF_FROZEN_MS)

static void send(pil_fw_t *fw, const pil_msg_t *m) {
  fw->send(m, fw->user);
}

static void reset_targets(pil_fw_t *fw) {
  target_map_config_t cfg;
  target_map_config_default(&cfg);
  (void)target_map_init(&fw->map, &cfg);
  target_link_init(&fw->link);
  fw->chunks = 0u;
  fw->bytes = 0u;
  fw->gap8_stale = true;
  fw->gap8_stale_events = 0u;
}

void pil_fw_init(pil_fw_t *fw, pil_fw_send_fn send_fn, void *user) {
  memset(fw, 0, sizeof *fw);
  fw->send = send_fn;
  fw->user = user;
  reset_targets(fw);
  for (int i = 0; i < EXPLORE_TOF_COUNT; ++i) {
    fw->frozen_since_ms[i] = -1;
  }
}

static void configure(pil_fw_t *fw, const pil_mission_t *m) {
  explore_config_t cfg;
  explore_config_default(&cfg);
  cfg.policy = (explore_policy_id_t)m->policy;
  cfg.speed_mps = m->speed_mps;
  cfg.seed = m->seed;
  cfg.mission_time_s = m->mission_time_s;
  if (m->step_period_ms > 0u) {
    cfg.step_period_ms = m->step_period_ms;
  }
  const char *field = NULL;
  if (explore_config_check(&cfg, &field) != SCOUT_OK) {
    fw->running = false;
    return;
  }
  (void)explore_init(&fw->ex, &cfg);
  explore_start(&fw->ex);
  fw->running = true;
  reset_targets(fw);
}

static void on_mission(pil_fw_t *fw, const pil_mission_t *m) {
  if (m->command == PIL_MISSION_QUIT) {
    fw->quit = true;
    fw->running = false;
    return;
  }
  if (!(fw->running && m->mission_id == fw->mission_id)) {
    configure(fw, m);
    fw->mission_id = m->mission_id;
    fw->have_tof = false;
    for (int i = 0; i < EXPLORE_TOF_COUNT; ++i) {
      fw->frozen_since_ms[i] = -1;
    }
  }
  pil_msg_t ack;
  memset(&ack, 0, sizeof ack);
  ack.type = PIL_MSG_ACK;
  ack.u.ack.mission_id = fw->mission_id;
  ack.u.ack.mode = (uint8_t)(fw->running ? EXPLORE_MODE_IDLE : EXPLORE_MODE_EMERGENCY);
  send(fw, &ack);
}

static void tof_input(pil_fw_t *fw, int i, int32_t now_ms, explore_tof_reading_t *r) {
  const int32_t measured = fw->tof.measured_ms[i];
  if (!fw->have_tof || measured < 0 || measured > now_ms) {
    r->range_mm = (uint16_t)EXPLORE_RANGE_NO_READING;
    r->status = (uint8_t)EXPLORE_RANGE_STATUS_NONE;
    r->age_ms = UINT32_MAX;
    return;
  }
  r->range_mm = fw->tof.range_mm[i];
  r->status = fw->tof.status[i];
  r->age_ms = (uint32_t)(now_ms - measured);
  if (fw->frozen_since_ms[i] < 0 || r->range_mm != fw->frozen_mm[i]) {
    fw->frozen_mm[i] = r->range_mm;
    fw->frozen_since_ms[i] = now_ms;
  }
  const int32_t same = now_ms - fw->frozen_since_ms[i];
  if (r->range_mm != EXPLORE_RANGE_NO_READING && same > FROZEN_MS && (uint32_t)same > r->age_ms) {
    r->age_ms = (uint32_t)same;
  }
}

// The app's view of the GAP8: a GAP8 heard from that goes quiet is counted once per silence.
static void gap8_watch(pil_fw_t *fw, uint32_t now_ms) {
  const bool stale = target_link_gap8_stale(&fw->link, now_ms);
  if (stale && !fw->gap8_stale && fw->link.have_status) {
    ++fw->gap8_stale_events;
  }
  fw->gap8_stale = stale;
}

static uint32_t map_changes(const target_map_t *map) {
  const target_map_counters_t *c = &map->counters;
  return c->created + c->merged + c->map_full;
}

static void on_clock(pil_fw_t *fw, const pil_clock_t *clk) {
  if (!fw->running) {
    return;  // like the host node: no mission, no step, no answer
  }
  const uint32_t now = (uint32_t)clk->time_ms;
  gap8_watch(fw, now);
  explore_input_t in;
  memset(&in, 0, sizeof in);
  for (int i = 0; i < EXPLORE_TOF_COUNT; ++i) {
    tof_input(fw, i, clk->time_ms, &in.tof[i]);
  }
  const pil_state_t *s = &fw->state;
  in.state.x = s->x;
  in.state.y = s->y;
  in.state.z = s->z;
  in.state.yaw_deg = s->yaw_deg;
  in.state.vx = s->vx;
  in.state.vy = s->vy;
  in.battery_v = s->battery_v;
  in.time_ms = now;
  (void)target_map_push_pose(&fw->map, now, &in.state, &in.tof[EXPLORE_TOF_FRONT]);
  const explore_output_t out = explore_step(&fw->ex, &in);

  pil_msg_t m;
  memset(&m, 0, sizeof m);
  m.type = PIL_MSG_SETPOINT;
  pil_setpoint_t *sp = &m.u.setpoint;
  sp->step = clk->step;
  sp->time_ms = clk->time_ms;
  sp->vx = out.vx;
  sp->vy = out.vy;
  sp->yaw_rate_dps = out.yaw_rate_dps;
  sp->z_m = out.z_m;
  sp->mode = (uint8_t)out.mode;
  sp->policy_state = out.policy_state;
  sp->motors_on = out.motors_on;
  sp->mission_id = fw->mission_id;
  sp->map_changes = map_changes(&fw->map);
  send(fw, &m);
}

static void on_link(pil_fw_t *fw, const pil_link_t *l) {
  ++fw->chunks;
  fw->bytes += l->length;
  (void)target_link_feed(&fw->link, &fw->map, l->data, l->length, (uint32_t)l->time_ms);
}

static void report_targets(pil_fw_t *fw, pil_msg_t *m) {
  const uint32_t n = target_map_count(&fw->map);
  for (uint32_t i = 0; i < n; ++i) {
    memset(m, 0, sizeof *m);
    m->type = PIL_MSG_TARGET;
    m->u.target.index = (uint8_t)i;
    m->u.target.count = (uint8_t)n;
    m->u.target.target = *target_map_get(&fw->map, i);
    send(fw, m);
  }
}

static void on_report(pil_fw_t *fw) {
  pil_msg_t m;
  report_targets(fw, &m);
  memset(&m, 0, sizeof m);
  m.type = PIL_MSG_LINK_STATS;
  m.u.link_stats.decoder = fw->link.decoder.stats;
  m.u.link_stats.counters = fw->link.counters;
  m.u.link_stats.chunks = fw->chunks;
  m.u.link_stats.bytes = fw->bytes;
  m.u.link_stats.gap8_stale = fw->gap8_stale;
  m.u.link_stats.gap8_stale_events = fw->gap8_stale_events;
  send(fw, &m);
  memset(&m, 0, sizeof m);
  m.type = PIL_MSG_MAP_STATS;
  m.u.map_stats.counters = fw->map.counters;
  m.u.map_stats.clock_valid = fw->map.clock.valid;
  m.u.map_stats.clock_offset_ms = fw->map.clock.offset_ms;
  m.u.map_stats.target_count = (uint8_t)target_map_count(&fw->map);
  send(fw, &m);
  memset(&m, 0, sizeof m);
  m.type = PIL_MSG_REPORT_END;
  m.u.report_end.counters = fw->ex.counters;
  m.u.report_end.mode = (uint8_t)fw->ex.mode;
  send(fw, &m);
}

void pil_fw_handle(pil_fw_t *fw, const pil_msg_t *msg) {
  switch (msg->type) {
    case PIL_MSG_MISSION:
      on_mission(fw, &msg->u.mission);
      break;
    case PIL_MSG_TOF:
      fw->tof = msg->u.tof;
      fw->have_tof = fw->have_tof || msg->u.tof.decoded;
      break;
    case PIL_MSG_STATE:
      fw->state = msg->u.state;
      break;
    case PIL_MSG_CLOCK:
      on_clock(fw, &msg->u.clock);
      break;
    case PIL_MSG_LINK:
      on_link(fw, &msg->u.link);
      break;
    case PIL_MSG_REPORT:
      on_report(fw);
      break;
    default:  // a firmware -> simulator type sent to the firmware
      pil_fw_reject(fw, SCOUT_ERR_FORMAT, (uint8_t)msg->type);
      break;
  }
}

void pil_fw_reject(pil_fw_t *fw, scout_status_t status, uint8_t type) {
  pil_msg_t m;
  memset(&m, 0, sizeof m);
  m.type = PIL_MSG_ERROR;
  m.u.error.status = (int32_t)status;
  m.u.error.type = type;
  send(fw, &m);
}

void pil_fw_feed(pil_fw_t *fw, link_decoder_t *dec, uint8_t byte) {
  static link_packet_t pkt;
  static pil_msg_t msg;
  const scout_status_t st = link_decoder_feed(dec, byte, &pkt);
  if (st == SCOUT_ERR_EMPTY) {
    return;
  }
  if (st != SCOUT_OK) {
    pil_fw_reject(fw, st, 0u);
    return;
  }
  const scout_status_t ds = pil_msg_decode(&pkt, &msg);
  if (ds != SCOUT_OK) {
    pil_fw_reject(fw, ds, pkt.length > 0u ? pkt.data[0] : 0u);
    return;
  }
  pil_fw_handle(fw, &msg);
}

// Crazyflie app layer of the scout exploration firmware: reads the Multi-ranger and the state
// estimate through the log API, runs one explore_step() per period and sends its setpoint to
// the commander. cfclient drives it with the "scout" parameter group and watches it with the
// "scout" log group. Detections of the AI-deck's GAP8 arrive over CPX (function APP) and are
// mapped to floor positions (target_map), logged in the "scoutTgt" and "scoutLink" groups.
#include <stdint.h>
#include <string.h>

// Before debug.h, as the firmware's modules do: DEBUG_PRINT prefixes it.
#define DEBUG_MODULE "SCOUT"

#include "FreeRTOS.h"
#include "app.h"
#include "commander.h"
#include "cpx.h"
#include "debug.h"
#include "log.h"
#include "param.h"
#include "pm.h"
#include "stabilizer_types.h"
#include "task.h"

// The layout the app was written against (the real headers in a firmware build, fw_api/ in CI).
#include "fw_layout.h"

#include "explore/explore.h"
#include "explore/target_link.h"
#include "explore/target_map.h"
#include "scout/ring.h"

// A range value that does not change for this long is a frozen driver, not a still drone: the
// VL53L1x noise (a few mm) changes real readings (explore_tof.h, EXPLORE_TOF_FROZEN_MS).
#define FROZEN_MS EXPLORE_TOF_FROZEN_MS

/* --- parameters (scout.*), applied at the next start --- */
// 0 random, 1 wall, 2 spiral, 3 rotate, 4 frontier (explore_policy_id_t); checked at start.
static uint8_t p_policy = EXPLORE_POLICY_RANDOM;
static float p_speed = 0.5f;
static float p_front = 1.0f;
static float p_side = 0.6f;
static float p_wall = 0.5f;
static float p_guard = 0.25f;
static float p_mission = 180.0f;
static float p_height = 0.5f;
static uint8_t p_wall_side = EXPLORE_SIDE_LEFT;
static uint32_t p_seed = 1u;
static uint8_t p_start = 0;
static uint8_t p_stop = 0;

/* --- logs (scout.*) --- */
static uint8_t l_mode = EXPLORE_MODE_IDLE;
static uint8_t l_pstate = 0;
static uint32_t l_turns = 0;
static uint32_t l_guard = 0;
static uint32_t l_hovers = 0;
static uint32_t l_faults = 0;
static float l_vx = 0.0f;
static float l_vy = 0.0f;
static float l_yawrate = 0.0f;
static float l_z = 0.0f;

static explore_t g_ex;
static explore_config_t g_cfg;

/* --- detections from the GAP8 (CPX task -> app task) --- */
// One record per CPX packet: data length, function, source, destination, version | last << 7,
// arrival time (u32, little-endian), data. The CPX task only writes the ring and the app task
// only reads it (ring.h: single producer, single consumer, no lock).
#define RX_RECORD_HEAD 9u
#define RX_RING_BYTES 1024u  // about 9 full packets; the GAP8 sends a few per second
static uint8_t g_rx_buf[RX_RING_BYTES];
static ring_t g_rx;
static volatile uint32_t g_rx_overflow;  // written by the CPX task only
static volatile uint32_t g_rx_oversize;  // written by the CPX task only
static target_map_t g_map;
static target_link_t g_link;

/* --- logs (scoutTgt.*, scoutLink.*) --- */
static uint8_t l_tgt_n = 0;
static uint8_t l_tgt_c[TARGET_MAP_MAX_TARGETS];
static float l_tgt_x[TARGET_MAP_MAX_TARGETS];
static float l_tgt_y[TARGET_MAP_MAX_TARGETS];
static uint16_t l_tgt_s[TARGET_MAP_MAX_TARGETS];
static uint32_t l_tgt_t[TARGET_MAP_MAX_TARGETS];
static uint32_t l_lk_packets, l_lk_det, l_lk_hb, l_lk_decerr, l_lk_ignored, l_lk_overflow;
static uint32_t l_lk_boxes, l_lk_created, l_lk_merged, l_lk_rejected, l_lk_full;
static int32_t l_lk_offset;

typedef struct ranger {
  logVarId_t id;
  uint16_t last_mm;
  uint32_t changed_ms;
} ranger_t;

static uint32_t now_ms(void) {
  return (uint32_t)((uint64_t)xTaskGetTickCount() * 1000u / configTICK_RATE_HZ);
}

static void config_from_params(explore_config_t *c) {
  explore_config_default(c);
  c->policy = (explore_policy_id_t)p_policy;
  c->speed_mps = p_speed;
  c->front_threshold_m = p_front;
  c->side_distance_m = p_side;
  c->wall_distance_m = p_wall;
  c->spiral_start_m = p_wall;
  c->guard_distance_m = p_guard;
  c->guard_release_m = p_guard + 0.1f;
  c->mission_time_s = p_mission;
  c->takeoff_height_m = p_height;
  c->wall_side = p_wall_side != 0u ? EXPLORE_SIDE_RIGHT : EXPLORE_SIDE_LEFT;
  c->seed = p_seed;
}

static void read_ranger(ranger_t *r, uint32_t t, explore_tof_reading_t *out) {
  if (!logVarIdIsValid(r->id)) {
    // No Multi-ranger deck: the supervisor sees a silent sensor and refuses to fly.
    out->range_mm = (uint16_t)EXPLORE_RANGE_NO_READING;
    out->status = (uint8_t)EXPLORE_RANGE_STATUS_NONE;
    out->age_ms = UINT32_MAX;
    return;
  }
  uint16_t mm = (uint16_t)logGetUint(r->id);
  if (mm != r->last_mm) {
    r->last_mm = mm;
    r->changed_ms = t;
  }
  out->range_mm = mm;
  // The deck driver already turns a non-valid range status into 32767.
  out->status = (uint8_t)EXPLORE_RANGE_STATUS_VALID;
  uint32_t same = t - r->changed_ms;
  out->age_ms = (mm != EXPLORE_RANGE_NO_READING && same > FROZEN_MS) ? same : 0u;
}

// CPX task: copy the packet out as fast as possible; the app task does the work.
static void cpx_rx(const CPXPacket_t *cpxRx) {
  static uint8_t rec[RX_RECORD_HEAD + LINK_MAX_DATA];  // CPX task only (its stack is small)
  if (cpxRx->dataLength > LINK_MAX_DATA) {
    g_rx_oversize = g_rx_oversize + 1u;
    return;
  }
  const uint32_t n = cpxRx->dataLength;
  const uint32_t t = now_ms();
  rec[0] = (uint8_t)n;
  rec[1] = (uint8_t)cpxRx->route.function;
  rec[2] = (uint8_t)cpxRx->route.source;
  rec[3] = (uint8_t)cpxRx->route.destination;
  rec[4] = (uint8_t)((cpxRx->route.version & 0x3u) | (cpxRx->route.lastPacket ? 0x80u : 0u));
  for (uint32_t i = 0; i < 4u; ++i) {
    rec[5u + i] = (uint8_t)(t >> (8u * i));
  }
  memcpy(&rec[RX_RECORD_HEAD], cpxRx->data, n);
  if (ring_space(&g_rx) < RX_RECORD_HEAD + n) {
    g_rx_overflow = g_rx_overflow + 1u;
    return;
  }
  // One write: the reader sees the whole record or none of it.
  (void)ring_write(&g_rx, rec, RX_RECORD_HEAD + n);
}

// App task: every queued packet to the target map, with its arrival time.
static void drain_rx(void) {
  static link_packet_t pkt;  // keeps the app task's stack small
  uint8_t head[RX_RECORD_HEAD];
  while (ring_count(&g_rx) >= RX_RECORD_HEAD) {
    (void)ring_read(&g_rx, head, RX_RECORD_HEAD);
    pkt.length = head[0];
    pkt.route.function = head[1];
    pkt.route.source = head[2];
    pkt.route.destination = head[3];
    pkt.route.version = (uint8_t)(head[4] & 0x3u);
    pkt.route.last_packet = (head[4] & 0x80u) != 0u;
    const uint32_t t = (uint32_t)head[5] | (uint32_t)head[6] << 8 | (uint32_t)head[7] << 16 |
                       (uint32_t)head[8] << 24;
    (void)ring_read(&g_rx, pkt.data, pkt.length);
    (void)target_link_packet(&g_link, &g_map, &pkt, t);
  }
}

static void targets_init(void) {
  target_map_config_t map_cfg;
  target_map_config_default(&map_cfg);
  (void)target_map_init(&g_map, &map_cfg);
  target_link_init(&g_link);
  (void)ring_init(&g_rx, g_rx_buf, RX_RING_BYTES);
  cpxRegisterAppMessageHandler(cpx_rx);
}

// Every step: the pose for the capture-time lookup, then the packets that arrived.
static void targets_step(uint32_t t, const explore_input_t *in) {
  (void)target_map_push_pose(&g_map, t, &in->state, &in->tof[EXPLORE_TOF_FRONT]);
  drain_rx();
}

static void update_target_logs(void) {
  const target_map_counters_t *c = &g_map.counters;
  l_tgt_n = (uint8_t)target_map_count(&g_map);
  for (uint32_t i = 0; i < l_tgt_n; ++i) {
    const target_map_target_t *tg = target_map_get(&g_map, i);
    l_tgt_c[i] = tg->class_id;
    l_tgt_x[i] = tg->x;
    l_tgt_y[i] = tg->y;
    l_tgt_s[i] = (uint16_t)(tg->sightings > 0xFFFFu ? 0xFFFFu : tg->sightings);
    l_tgt_t[i] = tg->last_seen_ms;
  }
  l_lk_packets = g_link.counters.packets;
  l_lk_det = g_link.counters.detections;
  l_lk_hb = g_link.counters.statuses;
  l_lk_decerr = g_link.counters.decode_errors;
  l_lk_ignored = g_link.counters.ignored + g_rx_oversize;
  l_lk_overflow = g_rx_overflow;
  l_lk_boxes = c->boxes;
  l_lk_created = c->created;
  l_lk_merged = c->merged;
  l_lk_rejected = c->bad_box + c->low_score + c->no_pose + c->no_range;
  l_lk_full = c->map_full;
  l_lk_offset = (int32_t)g_map.clock.offset_ms;
}

static void send_setpoint(const explore_output_t *o) {
  setpoint_t sp;
  memset(&sp, 0, sizeof(sp));
  sp.mode.x = modeVelocity;
  sp.mode.y = modeVelocity;
  sp.mode.z = modeAbs;
  sp.mode.yaw = modeVelocity;
  sp.velocity.x = o->vx;
  sp.velocity.y = o->vy;
  sp.velocity_body = true;
  sp.position.z = o->z_m;
  // attitudeRate.yaw is counter-clockwise positive in deg/s, like explore's yaw rate.
  sp.attitudeRate.yaw = o->yaw_rate_dps;
  commanderSetSetpoint(&sp, COMMANDER_PRIORITY_EXTRX);
}

static void send_stop(void) {
  setpoint_t sp;
  // All modes disabled and no thrust: motors off.
  memset(&sp, 0, sizeof(sp));
  commanderSetSetpoint(&sp, COMMANDER_PRIORITY_EXTRX);
  commanderRelaxPriority();
}

// The scout.start / scout.stop parameters, written by cfclient.
static void handle_start_stop(void) {
  if (p_start != 0u) {
    p_start = 0;
    if (g_ex.mode == EXPLORE_MODE_IDLE || g_ex.mode == EXPLORE_MODE_LANDED) {
      // Static: keeps the app task's stack small (the config is ~200 bytes).
      static explore_config_t c;
      config_from_params(&c);
      const char *bad = NULL;
      // set_config keeps the sensor history: a deck found dead keeps the drone on the ground.
      if (explore_set_config(&g_ex, &c, &bad) != SCOUT_OK) {
        DEBUG_PRINT("start refused: bad parameter %s\n", bad != NULL ? bad : "?");
      } else {
        g_cfg = c;
        explore_start(&g_ex);
        DEBUG_PRINT("start: policy %s\n", explore_policy_name(g_cfg.policy));
      }
    }
  }
  if (p_stop != 0u) {
    p_stop = 0;
    explore_stop(&g_ex);
  }
}

void appMain(void) {
  static const char *const names[EXPLORE_TOF_COUNT] = {"front", "back", "left", "right", "up"};
  ranger_t rangers[EXPLORE_TOF_COUNT];
  uint32_t t0 = now_ms();
  for (int i = 0; i < EXPLORE_TOF_COUNT; ++i) {
    rangers[i].id = logGetVarId("range", names[i]);
    rangers[i].last_mm = 0;
    rangers[i].changed_ms = t0;
  }
  logVarId_t id_x = logGetVarId("stateEstimate", "x");
  logVarId_t id_y = logGetVarId("stateEstimate", "y");
  logVarId_t id_z = logGetVarId("stateEstimate", "z");
  logVarId_t id_yaw = logGetVarId("stateEstimate", "yaw");
  logVarId_t id_vx = logGetVarId("stateEstimate", "vx");
  logVarId_t id_vy = logGetVarId("stateEstimate", "vy");

  config_from_params(&g_cfg);
  (void)explore_init(&g_ex, &g_cfg);
  targets_init();
  bool was_on = false;
  DEBUG_PRINT("scout exploration app ready\n");

  while (1) {
    TickType_t period = (TickType_t)((uint64_t)g_cfg.step_period_ms * configTICK_RATE_HZ / 1000u);
    vTaskDelay(period > 0u ? period : 1u);
    handle_start_stop();

    explore_input_t in;
    uint32_t t = now_ms();
    for (int i = 0; i < EXPLORE_TOF_COUNT; ++i) {
      read_ranger(&rangers[i], t, &in.tof[i]);
    }
    in.state.x = logGetFloat(id_x);
    in.state.y = logGetFloat(id_y);
    in.state.z = logGetFloat(id_z);
    in.state.yaw_deg = logGetFloat(id_yaw);
    in.state.vx = logGetFloat(id_vx);
    in.state.vy = logGetFloat(id_vy);
    in.battery_v = pmGetBatteryVoltage();
    in.time_ms = t;
    targets_step(t, &in);

    explore_output_t out = explore_step(&g_ex, &in);
    if (out.motors_on) {
      send_setpoint(&out);
    } else if (was_on) {
      send_stop();
    }
    was_on = out.motors_on;

    l_mode = (uint8_t)out.mode;
    l_pstate = out.policy_state;
    l_turns = g_ex.counters.turns;
    l_guard = g_ex.counters.guard;
    l_hovers = g_ex.counters.hovers;
    l_faults = g_ex.counters.input_faults + g_ex.counters.time_faults;
    l_vx = out.vx;
    l_vy = out.vy;
    l_yawrate = out.yaw_rate_dps;
    l_z = out.z_m;
    update_target_logs();
  }
}

PARAM_GROUP_START(scout)
PARAM_ADD(PARAM_UINT8, policy, &p_policy)
PARAM_ADD(PARAM_FLOAT, speed, &p_speed)
PARAM_ADD(PARAM_FLOAT, frontThr, &p_front)
PARAM_ADD(PARAM_FLOAT, sideDist, &p_side)
PARAM_ADD(PARAM_FLOAT, wallDist, &p_wall)
PARAM_ADD(PARAM_FLOAT, guardDist, &p_guard)
PARAM_ADD(PARAM_FLOAT, missionTime, &p_mission)
PARAM_ADD(PARAM_FLOAT, height, &p_height)
PARAM_ADD(PARAM_UINT8, wallSide, &p_wall_side)
PARAM_ADD(PARAM_UINT32, seed, &p_seed)
PARAM_ADD(PARAM_UINT8, start, &p_start)
PARAM_ADD(PARAM_UINT8, stop, &p_stop)
PARAM_GROUP_STOP(scout)

LOG_GROUP_START(scout)
LOG_ADD(LOG_UINT8, mode, &l_mode)
LOG_ADD(LOG_UINT8, pstate, &l_pstate)
LOG_ADD(LOG_UINT32, turns, &l_turns)
LOG_ADD(LOG_UINT32, guard, &l_guard)
LOG_ADD(LOG_UINT32, hovers, &l_hovers)
LOG_ADD(LOG_UINT32, faults, &l_faults)
LOG_ADD(LOG_FLOAT, vx, &l_vx)
LOG_ADD(LOG_FLOAT, vy, &l_vy)
LOG_ADD(LOG_FLOAT, yawrate, &l_yawrate)
LOG_ADD(LOG_FLOAT, z, &l_z)
LOG_GROUP_STOP(scout)

#define TARGET_LOG(i)                    \
  LOG_ADD(LOG_UINT8, c##i, &l_tgt_c[i])  \
  LOG_ADD(LOG_FLOAT, x##i, &l_tgt_x[i])  \
  LOG_ADD(LOG_FLOAT, y##i, &l_tgt_y[i])  \
  LOG_ADD(LOG_UINT16, s##i, &l_tgt_s[i]) \
  LOG_ADD(LOG_UINT32, t##i, &l_tgt_t[i])

_Static_assert(TARGET_MAP_MAX_TARGETS == 12u, "scoutTgt logs list 12 targets");

LOG_GROUP_START(scoutTgt)
LOG_ADD(LOG_UINT8, n, &l_tgt_n)
TARGET_LOG(0)
TARGET_LOG(1)
TARGET_LOG(2)
TARGET_LOG(3)
TARGET_LOG(4)
TARGET_LOG(5)
TARGET_LOG(6)
TARGET_LOG(7)
TARGET_LOG(8)
TARGET_LOG(9)
TARGET_LOG(10)
TARGET_LOG(11)
LOG_GROUP_STOP(scoutTgt)

LOG_GROUP_START(scoutLink)
LOG_ADD(LOG_UINT32, packets, &l_lk_packets)
LOG_ADD(LOG_UINT32, det, &l_lk_det)
LOG_ADD(LOG_UINT32, hb, &l_lk_hb)
LOG_ADD(LOG_UINT32, decErr, &l_lk_decerr)
LOG_ADD(LOG_UINT32, ignored, &l_lk_ignored)
LOG_ADD(LOG_UINT32, overflow, &l_lk_overflow)
LOG_ADD(LOG_UINT32, boxes, &l_lk_boxes)
LOG_ADD(LOG_UINT32, created, &l_lk_created)
LOG_ADD(LOG_UINT32, merged, &l_lk_merged)
LOG_ADD(LOG_UINT32, rejected, &l_lk_rejected)
LOG_ADD(LOG_UINT32, full, &l_lk_full)
LOG_ADD(LOG_INT32, clkOffset, &l_lk_offset)
LOG_GROUP_STOP(scoutLink)

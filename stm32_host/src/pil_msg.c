// Every message is a table of fields (offset into pil_msg_t, wire kind, count, range): one
// generic encoder and one generic decoder walk it, so a range check cannot be forgotten on one
// side only, and the wire layout is the table's order.
#include "explore/pil_msg.h"

#include <stddef.h>
#include <string.h>

typedef enum pil_kind {
  PIL_U8 = 0,
  PIL_BOOL,  // one byte, 0 or 1
  PIL_U16,
  PIL_U32,
  PIL_I32,
  PIL_F32,  // IEEE-754 bits, any pattern
} pil_kind_t;

typedef struct pil_field {
  uint16_t offset;  // into pil_msg_t
  uint8_t kind;     // pil_kind_t
  uint8_t count;    // array elements (1 for a scalar)
  int32_t lo;       // PIL_I32: smallest value allowed
  uint32_t hi;      // PIL_U8 / PIL_U16 / PIL_U32: largest value allowed
} pil_field_t;

typedef struct pil_spec {
  uint8_t type;
  uint8_t nfields;
  const pil_field_t *fields;
} pil_spec_t;

#define OFF(m) ((uint16_t)offsetof(pil_msg_t, u.m))
#define U8(m, hi) \
  { OFF(m), PIL_U8, 1u, 0, (hi) }
#define BOOL(m) \
  { OFF(m), PIL_BOOL, 1u, 0, 1u }
#define U16(m) \
  { OFF(m), PIL_U16, 1u, 0, 0xFFFFu }
#define U32(m) \
  { OFF(m), PIL_U32, 1u, 0, UINT32_MAX }
#define U32R(m, hi) \
  { OFF(m), PIL_U32, 1u, 0, (hi) }
#define I32(m, lo) \
  { OFF(m), PIL_I32, 1u, (lo), 0u }
#define F32(m) \
  { OFF(m), PIL_F32, 1u, 0, 0u }
#define ARR(m, kind, n, hi) \
  { OFF(m), (kind), (n), INT32_MIN, (hi) }
#define SPEC(t, f) \
  { (uint8_t)(t), (uint8_t)(sizeof(f) / sizeof(f[0])), f }

static const pil_field_t k_mission[] = {U8(mission.command, PIL_MISSION_QUIT),
                                        I32(mission.mission_id, INT32_MIN),
                                        U8(mission.policy, EXPLORE_POLICY_COUNT - 1u),
                                        F32(mission.speed_mps),
                                        U32(mission.seed),
                                        F32(mission.mission_time_s),
                                        U32R(mission.step_period_ms, 60000u)};
static const pil_field_t k_tof[] = {ARR(tof.range_mm, PIL_U16, EXPLORE_TOF_COUNT, 0xFFFFu),
                                    ARR(tof.status, PIL_U8, EXPLORE_TOF_COUNT, 0xFFu),
                                    ARR(tof.measured_ms, PIL_I32, EXPLORE_TOF_COUNT, 0u),
                                    BOOL(tof.decoded)};
static const pil_field_t k_state[] = {I32(state.time_ms, INT32_MIN),
                                      F32(state.x),
                                      F32(state.y),
                                      F32(state.z),
                                      F32(state.yaw_deg),
                                      F32(state.vx),
                                      F32(state.vy),
                                      F32(state.battery_v)};
static const pil_field_t k_clock[] = {I32(clock.step, 0), I32(clock.time_ms, 0)};
static const pil_field_t k_link[] = {I32(link.time_ms, INT32_MIN)};  // + link.data
static const pil_field_t k_hello[] = {U8(hello.version, 0xFFu)};
static const pil_field_t k_ack[] = {I32(ack.mission_id, INT32_MIN),
                                    U8(ack.mode, EXPLORE_MODE_COUNT - 1u)};
static const pil_field_t k_setpoint[] = {I32(setpoint.step, 0),
                                         I32(setpoint.time_ms, 0),
                                         F32(setpoint.vx),
                                         F32(setpoint.vy),
                                         F32(setpoint.yaw_rate_dps),
                                         F32(setpoint.z_m),
                                         U8(setpoint.mode, EXPLORE_MODE_COUNT - 1u),
                                         U8(setpoint.policy_state, 0xFFu),
                                         BOOL(setpoint.motors_on),
                                         I32(setpoint.mission_id, INT32_MIN),
                                         U32(setpoint.map_changes)};
static const pil_field_t k_target[] = {U8(target.index, TARGET_MAP_MAX_TARGETS - 1u),
                                       U8(target.count, TARGET_MAP_MAX_TARGETS),
                                       U8(target.target.class_id, 0xFFu),
                                       U8(target.target.best_score, 0xFFu),
                                       F32(target.target.x),
                                       F32(target.target.y),
                                       F32(target.target.var_m2),
                                       U32(target.target.sightings),
                                       U32(target.target.first_seen_ms),
                                       U32(target.target.last_seen_ms)};
static const pil_field_t k_link_stats[] = {U32(link_stats.decoder.frames_ok),
                                           U32(link_stats.decoder.garbage_bytes),
                                           U32(link_stats.decoder.bad_length),
                                           U32(link_stats.decoder.bad_checksum),
                                           U32(link_stats.decoder.bad_header),
                                           U32(link_stats.decoder.flow_control),
                                           U32(link_stats.counters.packets),
                                           U32(link_stats.counters.detections),
                                           U32(link_stats.counters.statuses),
                                           U32(link_stats.counters.decode_errors),
                                           U32(link_stats.counters.ignored),
                                           U32(link_stats.counters.gap8_reboots),
                                           U32(link_stats.chunks),
                                           U32(link_stats.bytes),
                                           BOOL(link_stats.gap8_stale),
                                           U32(link_stats.gap8_stale_events)};
static const pil_field_t k_map_stats[] = {U32(map_stats.counters.boxes),
                                          U32(map_stats.counters.created),
                                          U32(map_stats.counters.merged),
                                          U32(map_stats.counters.tof_used),
                                          U32(map_stats.counters.bad_box),
                                          U32(map_stats.counters.low_score),
                                          U32(map_stats.counters.no_pose),
                                          U32(map_stats.counters.no_range),
                                          U32(map_stats.counters.map_full),
                                          U32(map_stats.counters.bad_pose),
                                          BOOL(map_stats.clock_valid),
                                          U32(map_stats.clock_offset_ms),
                                          U8(map_stats.target_count, TARGET_MAP_MAX_TARGETS)};
static const pil_field_t k_report_end[] = {U32(report_end.counters.steps),
                                           U32(report_end.counters.turns),
                                           U32(report_end.counters.guard),
                                           U32(report_end.counters.hovers),
                                           U32(report_end.counters.input_faults),
                                           U32(report_end.counters.time_faults),
                                           U8(report_end.mode, EXPLORE_MODE_COUNT - 1u)};

static const pil_field_t k_error[] = {I32(error.status, INT32_MIN), U8(error.type, 0xFFu)};

static const pil_spec_t k_specs[] = {SPEC(PIL_MSG_MISSION, k_mission),
                                     SPEC(PIL_MSG_TOF, k_tof),
                                     SPEC(PIL_MSG_STATE, k_state),
                                     SPEC(PIL_MSG_CLOCK, k_clock),
                                     SPEC(PIL_MSG_LINK, k_link),
                                     {PIL_MSG_REPORT, 0u, NULL},
                                     SPEC(PIL_MSG_HELLO, k_hello),
                                     SPEC(PIL_MSG_ACK, k_ack),
                                     SPEC(PIL_MSG_SETPOINT, k_setpoint),
                                     SPEC(PIL_MSG_TARGET, k_target),
                                     SPEC(PIL_MSG_LINK_STATS, k_link_stats),
                                     SPEC(PIL_MSG_MAP_STATS, k_map_stats),
                                     SPEC(PIL_MSG_REPORT_END, k_report_end),
                                     SPEC(PIL_MSG_ERROR, k_error)};

static const char *const k_names[] = {"mission",    "tof",       "state",      "clock",    "link",
                                      "report",     "hello",     "ack",        "setpoint", "target",
                                      "link_stats", "map_stats", "report_end", "error"};

_Static_assert(sizeof(k_names) / sizeof(k_names[0]) == sizeof(k_specs) / sizeof(k_specs[0]),
               "one name per message type");

static const pil_spec_t *spec_of(int type) {
  for (size_t i = 0; i < sizeof(k_specs) / sizeof(k_specs[0]); ++i) {
    if (k_specs[i].type == type) {
      return &k_specs[i];
    }
  }
  return NULL;
}

bool pil_msg_to_firmware(pil_msg_type_t type) {
  return (type & 0xF0) == 0x10;
}

const char *pil_msg_type_name(int type) {
  const pil_spec_t *s = spec_of(type);
  return s != NULL ? k_names[s - k_specs] : "unknown";
}

static size_t kind_size(uint8_t kind) {
  static const uint8_t k_size[] = {1u, 1u, 2u, 4u, 4u, 4u};
  return k_size[kind];
}

static size_t spec_size(const pil_spec_t *s) {
  size_t n = 1u;  // the type byte
  for (uint8_t i = 0; i < s->nfields; ++i) {
    n += kind_size(s->fields[i].kind) * s->fields[i].count;
  }
  return n;
}

// A field's value as 32 bits (the wire's); its memory kind is that of the struct member.
static uint32_t load(const uint8_t *p, uint8_t kind) {
  uint8_t v8;
  uint16_t v16;
  uint32_t v32;
  bool b;
  switch (kind) {
    case PIL_U8:
      memcpy(&v8, p, 1u);
      return v8;
    case PIL_BOOL:
      memcpy(&b, p, sizeof b);
      return b ? 1u : 0u;
    case PIL_U16:
      memcpy(&v16, p, 2u);
      return v16;
    default:  // U32, I32 and F32: four bytes, the bit pattern
      memcpy(&v32, p, 4u);
      return v32;
  }
}

static void store(uint8_t *p, uint8_t kind, uint32_t v) {
  if (kind == PIL_BOOL) {
    const bool b = v != 0u;
    memcpy(p, &b, sizeof b);
  } else if (kind == PIL_U8) {
    const uint8_t v8 = (uint8_t)v;
    memcpy(p, &v8, 1u);
  } else if (kind == PIL_U16) {
    const uint16_t v16 = (uint16_t)v;
    memcpy(p, &v16, 2u);
  } else {
    memcpy(p, &v, 4u);
  }
}

static size_t mem_size(uint8_t kind) {
  return kind == PIL_BOOL ? sizeof(bool) : kind_size(kind);
}

static bool in_range(const pil_field_t *f, uint32_t v) {
  switch (f->kind) {
    case PIL_F32:
      return true;
    case PIL_I32:
      return (int32_t)v >= f->lo;
    default:
      return v <= f->hi;
  }
}

static void put(uint8_t *p, uint32_t v, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    p[i] = (uint8_t)(v >> (8u * i));
  }
}

static uint32_t get(const uint8_t *p, size_t n) {
  uint32_t v = 0u;
  for (size_t i = 0; i < n; ++i) {
    v |= (uint32_t)p[i] << (8u * i);
  }
  return v;
}

// Walks the fields: to the wire (out != NULL) or from it (in != NULL); checks every range.
static scout_status_t walk(const pil_spec_t *s, uint8_t *base, uint8_t *out, const uint8_t *in) {
  size_t w = 1u;
  for (uint8_t i = 0; i < s->nfields; ++i) {
    const pil_field_t *f = &s->fields[i];
    const size_t ws = kind_size(f->kind);
    for (uint8_t e = 0; e < f->count; ++e) {
      uint8_t *m = base + f->offset + (size_t)e * mem_size(f->kind);
      const uint32_t v = in != NULL ? get(in + w, ws) : load(m, f->kind);
      if (!in_range(f, v)) {
        return SCOUT_ERR_RANGE;
      }
      if (in != NULL) {
        store(m, f->kind, v);
      } else {
        put(out + w, v, ws);
      }
      w += ws;
    }
  }
  return SCOUT_OK;
}

static void route_of(pil_msg_type_t type, link_route_t *r) {
  const bool down = pil_msg_to_firmware(type);
  r->destination = (uint8_t)(down ? LINK_TARGET_STM32 : LINK_TARGET_WIFI_HOST);
  r->source = (uint8_t)(down ? LINK_TARGET_WIFI_HOST : LINK_TARGET_STM32);
  r->last_packet = true;
  r->function = (uint8_t)LINK_FUNC_TEST;
  r->version = 0u;
}

scout_status_t pil_msg_encode(const pil_msg_t *msg, link_packet_t *pkt) {
  if (msg == NULL || pkt == NULL) {
    return SCOUT_ERR_ARG;
  }
  const pil_spec_t *s = spec_of((int)msg->type);
  if (s == NULL) {
    return SCOUT_ERR_FORMAT;
  }
  link_packet_t tmp;
  pil_msg_t copy = *msg;  // walk() reads through a non-const pointer
  scout_status_t st = walk(s, (uint8_t *)&copy, tmp.data, NULL);
  size_t n = spec_size(s);
  if (st == SCOUT_OK && msg->type == PIL_MSG_LINK) {
    if (msg->u.link.length > PIL_LINK_MAX_BYTES) {
      return SCOUT_ERR_RANGE;
    }
    memcpy(&tmp.data[n], msg->u.link.data, msg->u.link.length);
    n += msg->u.link.length;
  }
  if (st != SCOUT_OK) {
    return st;
  }
  tmp.data[0] = (uint8_t)msg->type;
  tmp.length = (uint8_t)n;
  route_of(msg->type, &tmp.route);
  *pkt = tmp;
  return SCOUT_OK;
}

static scout_status_t check_route(const link_packet_t *pkt, const pil_spec_t **spec) {
  // A length beyond the packet's array would read past it (and a link message's bytes past
  // pil_link_t.data): refused like the link's own decoders do.
  if (pkt->route.function != LINK_FUNC_TEST || pkt->length < 1u || pkt->length > LINK_MAX_DATA) {
    return SCOUT_ERR_FORMAT;
  }
  if (pkt->route.version != 0u) {
    return SCOUT_ERR_VERSION;
  }
  const pil_spec_t *s = spec_of(pkt->data[0]);
  if (s == NULL) {
    return SCOUT_ERR_FORMAT;
  }
  link_route_t want;
  route_of((pil_msg_type_t)s->type, &want);
  if (pkt->route.source != want.source || pkt->route.destination != want.destination ||
      !pkt->route.last_packet) {
    return SCOUT_ERR_FORMAT;
  }
  *spec = s;
  return SCOUT_OK;
}

scout_status_t pil_msg_decode(const link_packet_t *pkt, pil_msg_t *msg) {
  if (pkt == NULL || msg == NULL) {
    return SCOUT_ERR_ARG;
  }
  const pil_spec_t *s = NULL;
  scout_status_t st = check_route(pkt, &s);
  if (st != SCOUT_OK) {
    return st;
  }
  const size_t n = spec_size(s);
  const bool bytes = s->type == PIL_MSG_LINK;
  if (pkt->length < n || (!bytes && pkt->length != n)) {
    return SCOUT_ERR_FORMAT;
  }
  pil_msg_t tmp;
  memset(&tmp, 0, sizeof tmp);
  tmp.type = (pil_msg_type_t)s->type;
  st = walk(s, (uint8_t *)&tmp, NULL, pkt->data);
  if (st != SCOUT_OK) {
    return st;
  }
  if (bytes) {
    tmp.u.link.length = (uint8_t)(pkt->length - n);
    memcpy(tmp.u.link.data, &pkt->data[n], tmp.u.link.length);
  }
  *msg = tmp;
  return SCOUT_OK;
}

scout_status_t pil_msg_frame(const pil_msg_t *msg, uint8_t *out, size_t cap, size_t *written) {
  link_packet_t pkt;
  const scout_status_t st = pil_msg_encode(msg, &pkt);
  if (st != SCOUT_OK) {
    return st;
  }
  return link_frame_encode(&pkt, out, cap, written);
}

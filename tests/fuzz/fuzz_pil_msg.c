// Processor-in-the-loop messages (explore/pil_msg.h) and the bare-metal image's dispatch
// (port/baremetal/src/pil_fw.c, compiled for the host: it has no I/O). The first input byte
// picks what the rest is:
//
//   0  one raw packet: [function][version][source][destination][last][length][data...], any
//      length byte (0..255) whatever the data that follows; pil_msg_decode must refuse it with
//      FORMAT, RANGE or VERSION, or accept it, and then the message must keep its type's ranges
//      and encode back to the same route and bytes (and decode again to the same bytes);
//   1  a raw serial byte stream, fed to the firmware byte by byte as main.c does (pil_fw_feed)
//      and through a link decoder + pil_msg_decode as the simulator's QEMU node reads the
//      firmware (qemu_node.cpp, QemuNode::receive), every packet that decodes checked as in 0;
//   2  records [kind][length: 1 byte][payload]: kind & 7 picks a message (mission, ToF, state,
//      clock, link, report, a firmware -> simulator type, raw line bytes) whose fields come from
//      the payload in the wire's order (a mission's command byte: 7 QUIT, else START; policy
//      and step period reduced to their ranges, clock values to >= 0); it is framed as the
//      simulator frames it (with kind & 0x80 one byte of the frame flipped) and fed to the
//      firmware, which must answer it as docs/sim.md says.
//
// Every answer of the firmware must encode (main.c drops one that does not: the simulator
// would wait for it), be of the firmware's direction and round-trip; a setpoint answers the
// clock just sent, of the running mission, finite and within the mission's limits. A crash, a
// sanitizer report or a broken invariant aborts.
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "explore/pil_msg.h"
#include "pil_fw.h"
#include "scout/angle.h"
#include "scout/link.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define CHECK(c) \
  do {           \
    if (!(c)) {  \
      abort();   \
    }            \
  } while (0)

// ---- one packet ---------------------------------------------------------------------------

static bool same_packet(const link_packet_t *a, const link_packet_t *b) {
  return a->route.destination == b->route.destination && a->route.source == b->route.source &&
         a->route.last_packet == b->route.last_packet && a->route.function == b->route.function &&
         a->route.version == b->route.version && a->length == b->length &&
         memcmp(a->data, b->data, a->length) == 0;
}

static void check_down_ranges(const pil_msg_t *m) {
  switch (m->type) {
    case PIL_MSG_MISSION:
      CHECK(m->u.mission.command <= PIL_MISSION_QUIT);
      CHECK(m->u.mission.policy < EXPLORE_POLICY_COUNT);
      CHECK(m->u.mission.step_period_ms <= 60000u);
      break;
    case PIL_MSG_TOF:
      CHECK(m->u.tof.decoded == false || m->u.tof.decoded == true);
      break;
    case PIL_MSG_CLOCK:
      CHECK(m->u.clock.step >= 0 && m->u.clock.time_ms >= 0);
      break;
    case PIL_MSG_LINK:
      CHECK(m->u.link.length <= PIL_LINK_MAX_BYTES);
      break;
    default:  // state: any value; report: no fields
      break;
  }
}

static void check_up_ranges(const pil_msg_t *m) {
  switch (m->type) {
    case PIL_MSG_ACK:
      CHECK(m->u.ack.mode < EXPLORE_MODE_COUNT);
      break;
    case PIL_MSG_SETPOINT:
      CHECK(m->u.setpoint.step >= 0 && m->u.setpoint.time_ms >= 0);
      CHECK(m->u.setpoint.mode < EXPLORE_MODE_COUNT);
      break;
    case PIL_MSG_TARGET:  // QemuNode::take_report stores targets[index]
      CHECK(m->u.target.index < TARGET_MAP_MAX_TARGETS);
      CHECK(m->u.target.count <= TARGET_MAP_MAX_TARGETS);
      break;
    case PIL_MSG_MAP_STATS:
      CHECK(m->u.map_stats.target_count <= TARGET_MAP_MAX_TARGETS);
      break;
    case PIL_MSG_REPORT_END:
      CHECK(m->u.report_end.mode < EXPLORE_MODE_COUNT);
      break;
    case PIL_MSG_ERROR:  // the simulator names both in its message
      CHECK(scout_status_name((scout_status_t)m->u.error.status) != NULL);
      CHECK(pil_msg_type_name(m->u.error.type) != NULL);
      break;
    default:  // hello, link / map counters: any value
      break;
  }
}

// The frame of a message, through a fresh stream decoder: exactly one packet, at the last byte.
static void check_frame(const pil_msg_t *m, const link_packet_t *want) {
  uint8_t frame[LINK_FRAME_MAX];
  size_t n = 0;
  CHECK(pil_msg_frame(m, frame, sizeof frame, &n) == SCOUT_OK);
  link_decoder_t dec;
  link_decoder_init(&dec);
  link_packet_t pkt;
  for (size_t i = 0; i < n; ++i) {
    const scout_status_t st = link_decoder_feed(&dec, frame[i], &pkt);
    CHECK(i + 1 < n ? st == SCOUT_ERR_EMPTY : st == SCOUT_OK);
  }
  CHECK(same_packet(&pkt, want));
}

// A message decoded from pkt: its type's ranges, and encode -> the same packet -> the same bytes.
static void check_decoded(const link_packet_t *pkt, const pil_msg_t *m) {
  CHECK(strcmp(pil_msg_type_name(m->type), "unknown") != 0);
  CHECK(pkt->route.function == LINK_FUNC_TEST && pkt->route.version == 0u);
  CHECK(pkt->route.last_packet);
  const bool down = pil_msg_to_firmware(m->type);
  CHECK(pkt->route.destination == (down ? LINK_TARGET_STM32 : LINK_TARGET_WIFI_HOST));
  CHECK(pkt->route.source == (down ? LINK_TARGET_WIFI_HOST : LINK_TARGET_STM32));
  if (down) {
    check_down_ranges(m);
  } else {
    check_up_ranges(m);
  }
  link_packet_t again;
  CHECK(pil_msg_encode(m, &again) == SCOUT_OK);
  CHECK(same_packet(&again, pkt));
  pil_msg_t m2;
  CHECK(pil_msg_decode(&again, &m2) == SCOUT_OK && m2.type == m->type);
  link_packet_t third;
  CHECK(pil_msg_encode(&m2, &third) == SCOUT_OK && same_packet(&third, pkt));
  check_frame(m, pkt);
}

static void decode_one(const link_packet_t *pkt) {
  pil_msg_t m;
  const scout_status_t st = pil_msg_decode(pkt, &m);
  if (st == SCOUT_OK) {
    check_decoded(pkt, &m);
  } else {
    CHECK(st == SCOUT_ERR_FORMAT || st == SCOUT_ERR_RANGE || st == SCOUT_ERR_VERSION);
  }
}

static void fuzz_packet(const uint8_t *p, size_t n) {
  uint8_t head[6] = {0};
  memcpy(head, p, n < sizeof head ? n : sizeof head);
  link_packet_t pkt;
  memset(&pkt, 0, sizeof pkt);
  pkt.route.function = head[0];
  pkt.route.version = head[1];
  pkt.route.source = head[2];
  pkt.route.destination = head[3];
  pkt.route.last_packet = (head[4] & 1u) != 0u;
  pkt.length = head[5];  // may exceed LINK_MAX_DATA: the decoder must not believe it
  if (n > sizeof head) {
    const size_t k = n - sizeof head < LINK_MAX_DATA ? n - sizeof head : LINK_MAX_DATA;
    memcpy(pkt.data, p + sizeof head, k);
  }
  decode_one(&pkt);
}

// ---- the firmware ---------------------------------------------------------------------------

typedef struct fw_ctx {
  pil_fw_t fw;
  link_decoder_t dec;
  link_decoder_t shadow;  // fed the firmware's bytes too: which clock the firmware is handling
  int32_t clock_step, clock_ms;  // the clock message being fed
  uint32_t answers[0x28];        // answers so far, per type
  pil_msg_type_t last_type;      // the latest answer
} fw_ctx_t;

static void check_setpoint(const fw_ctx_t *c, const pil_setpoint_t *sp) {
  const explore_config_t *cfg = &c->fw.ex.cfg;
  CHECK(c->fw.running);
  CHECK(sp->step == c->clock_step && sp->time_ms == c->clock_ms);
  CHECK(sp->mission_id == c->fw.mission_id);
  CHECK(angle_isfinite(sp->vx) && angle_isfinite(sp->vy) && angle_isfinite(sp->yaw_rate_dps) &&
        angle_isfinite(sp->z_m));
  CHECK(sp->vx <= cfg->max_speed_mps && sp->vx >= -cfg->max_speed_mps);
  CHECK(sp->vy <= cfg->max_speed_mps && sp->vy >= -cfg->max_speed_mps);
  CHECK(sp->yaw_rate_dps <= cfg->max_yaw_rate_dps && sp->yaw_rate_dps >= -cfg->max_yaw_rate_dps);
  CHECK(sp->z_m >= 0.0f && sp->z_m <= cfg->max_height_m);
}

static void check_answer(const fw_ctx_t *c, const pil_msg_t *m) {
  switch (m->type) {
    case PIL_MSG_SETPOINT:
      check_setpoint(c, &m->u.setpoint);
      break;
    case PIL_MSG_ACK:
      CHECK(m->u.ack.mission_id == c->fw.mission_id);
      CHECK(m->u.ack.mode == (c->fw.running ? EXPLORE_MODE_IDLE : EXPLORE_MODE_EMERGENCY));
      break;
    case PIL_MSG_TARGET:
      CHECK(m->u.target.index < m->u.target.count);
      CHECK(m->u.target.count == target_map_count(&c->fw.map));
      break;
    case PIL_MSG_ERROR:
      CHECK(m->u.error.status < 0);
      break;
    default:
      break;
  }
}

// The firmware's send callback: what main.c frames and writes to the USART.
static void on_answer(const pil_msg_t *m, void *user) {
  fw_ctx_t *c = (fw_ctx_t *)user;
  CHECK(!pil_msg_to_firmware(m->type) && (unsigned)m->type < 0x28u);
  link_packet_t pkt;
  CHECK(pil_msg_encode(m, &pkt) == SCOUT_OK);  // else main.c would send nothing
  pil_msg_t back;
  CHECK(pil_msg_decode(&pkt, &back) == SCOUT_OK);
  check_decoded(&pkt, &back);
  check_answer(c, m);
  c->answers[m->type]++;
  c->last_type = m->type;
}

static void fw_start(fw_ctx_t *c) {
  memset(c, 0, sizeof *c);
  pil_fw_init(&c->fw, on_answer, c);
  link_decoder_init(&c->dec);
  link_decoder_init(&c->shadow);
  c->clock_step = -1;
  c->clock_ms = -1;
}

// One byte to the firmware; a clock it completes is the one its setpoint must answer.
static void feed_byte(fw_ctx_t *c, uint8_t byte) {
  link_packet_t pkt;
  pil_msg_t m;
  if (link_decoder_feed(&c->shadow, byte, &pkt) == SCOUT_OK &&
      pil_msg_decode(&pkt, &m) == SCOUT_OK && m.type == PIL_MSG_CLOCK) {
    c->clock_step = m.u.clock.step;
    c->clock_ms = m.u.clock.time_ms;
  }
  pil_fw_feed(&c->fw, &c->dec, byte);
}

// Raw bytes to the firmware until it quits, and the same bytes as the simulator reads them.
static void fuzz_stream(const uint8_t *p, size_t n) {
  static fw_ctx_t c;
  fw_start(&c);
  link_decoder_t sim_dec;
  link_decoder_init(&sim_dec);
  for (size_t i = 0; i < n; ++i) {
    if (!c.fw.quit) {
      feed_byte(&c, p[i]);
    }
    link_packet_t pkt;
    if (link_decoder_feed(&sim_dec, p[i], &pkt) == SCOUT_OK) {
      decode_one(&pkt);
    }
  }
}

// ---- records: well-framed messages to the firmware -----------------------------------------

typedef struct reader {
  const uint8_t *p;
  size_t n;
} reader_t;

static uint32_t rd(reader_t *r, size_t k) {
  uint32_t v = 0u;
  for (size_t i = 0; i < k && r->n > 0; ++i, --r->n) {
    v |= (uint32_t)*r->p++ << (8u * i);
  }
  return v;
}

static float rd_f32(reader_t *r) {
  const uint32_t u = rd(r, 4);
  float f;
  memcpy(&f, &u, sizeof f);
  return f;
}

static void make_mission(pil_msg_t *m, reader_t *r) {
  const uint32_t cmd = rd(r, 1);
  m->u.mission.command = (uint8_t)(cmd % 8u == 7u ? PIL_MISSION_QUIT : PIL_MISSION_START);
  m->u.mission.mission_id = (int32_t)rd(r, 4);
  m->u.mission.policy = (uint8_t)(rd(r, 1) % EXPLORE_POLICY_COUNT);
  m->u.mission.speed_mps = rd_f32(r);
  m->u.mission.seed = rd(r, 4);
  m->u.mission.mission_time_s = rd_f32(r);
  m->u.mission.step_period_ms = rd(r, 4) % 60001u;
}

static void make_tof(pil_msg_t *m, reader_t *r) {  // the wire's order: arrays one by one
  for (int i = 0; i < EXPLORE_TOF_COUNT; ++i) {
    m->u.tof.range_mm[i] = (uint16_t)rd(r, 2);
  }
  for (int i = 0; i < EXPLORE_TOF_COUNT; ++i) {
    m->u.tof.status[i] = (uint8_t)rd(r, 1);
  }
  for (int i = 0; i < EXPLORE_TOF_COUNT; ++i) {
    m->u.tof.measured_ms[i] = (int32_t)rd(r, 4);
  }
  m->u.tof.decoded = (rd(r, 1) & 1u) != 0u;
}

static void make_state(pil_msg_t *m, reader_t *r) {
  pil_state_t *s = &m->u.state;
  s->time_ms = (int32_t)rd(r, 4);
  s->x = rd_f32(r);
  s->y = rd_f32(r);
  s->z = rd_f32(r);
  s->yaw_deg = rd_f32(r);
  s->vx = rd_f32(r);
  s->vy = rd_f32(r);
  s->battery_v = rd_f32(r);
}

static void make_link(pil_msg_t *m, reader_t *r) {
  m->u.link.time_ms = (int32_t)rd(r, 4);
  const size_t k = r->n < PIL_LINK_MAX_BYTES ? r->n : PIL_LINK_MAX_BYTES;
  m->u.link.length = (uint8_t)k;
  memcpy(m->u.link.data, r->p, k);
}

// The message of a record; false for raw line bytes (kind 7).
static bool make_msg(uint8_t kind, reader_t *r, pil_msg_t *m) {
  static const pil_msg_type_t k_types[7] = {PIL_MSG_MISSION, PIL_MSG_TOF,  PIL_MSG_STATE,
                                            PIL_MSG_CLOCK,   PIL_MSG_LINK, PIL_MSG_REPORT,
                                            PIL_MSG_SETPOINT};
  if ((kind & 7u) == 7u) {
    return false;
  }
  memset(m, 0, sizeof *m);
  m->type = k_types[kind & 7u];
  if (m->type == PIL_MSG_MISSION) {
    make_mission(m, r);
  } else if (m->type == PIL_MSG_TOF) {
    make_tof(m, r);
  } else if (m->type == PIL_MSG_STATE) {
    make_state(m, r);
  } else if (m->type == PIL_MSG_CLOCK) {
    m->u.clock.step = (int32_t)(rd(r, 4) & 0x7FFFFFFFu);
    m->u.clock.time_ms = (int32_t)(rd(r, 4) & 0x7FFFFFFFu);
  } else if (m->type == PIL_MSG_LINK) {
    make_link(m, r);
  } else if (m->type == PIL_MSG_SETPOINT) {
    m->u.setpoint.step = (int32_t)(rd(r, 4) & 0x7FFFFFFFu);  // firmware type: refused
  }
  return true;
}

// What the firmware must have answered to one whole message (docs/sim.md, pil_fw.h).
static void check_answers(const fw_ctx_t *c, const pil_msg_t *m, const uint32_t *before,
                          bool was_running) {
  uint32_t total = 0;
  for (size_t t = 0; t < 0x28u; ++t) {
    total += c->answers[t] - before[t];
  }
  const uint32_t targets = c->answers[PIL_MSG_TARGET] - before[PIL_MSG_TARGET];
  switch (m->type) {
    case PIL_MSG_MISSION:
      CHECK(m->u.mission.command == PIL_MISSION_QUIT ? total == 0u && c->fw.quit
                                                     : total == 1u && c->last_type == PIL_MSG_ACK);
      break;
    case PIL_MSG_CLOCK:
      CHECK(total == (was_running ? 1u : 0u));
      break;
    case PIL_MSG_REPORT:
      CHECK(targets == target_map_count(&c->fw.map) && total == targets + 3u);
      CHECK(c->last_type == PIL_MSG_REPORT_END);
      break;
    case PIL_MSG_SETPOINT:
      CHECK(total == 1u && c->last_type == PIL_MSG_ERROR);
      break;
    default:  // ToF, state, link: stored or fed, no answer
      CHECK(total == 0u);
  }
}

static void feed_bytes(fw_ctx_t *c, const uint8_t *p, size_t n) {
  for (size_t i = 0; i < n && !c->fw.quit; ++i) {
    feed_byte(c, p[i]);
  }
}

static void feed_record(fw_ctx_t *c, uint8_t kind, const uint8_t *p, size_t n) {
  reader_t r = {p, n};
  pil_msg_t m;
  if (!make_msg(kind, &r, &m)) {
    feed_bytes(c, p, n);
    return;
  }
  uint8_t frame[LINK_FRAME_MAX];
  size_t len = 0;
  if (pil_msg_frame(&m, frame, sizeof frame, &len) != SCOUT_OK) {
    return;  // fields out of range (the simulator would refuse to send them)
  }
  const bool corrupt = (kind & 0x80u) != 0u;
  if (corrupt) {
    frame[(kind >> 3) % len] ^= (uint8_t)(1u << (kind & 7u));
  }
  uint32_t before[0x28];
  memcpy(before, c->answers, sizeof before);
  const bool was_running = c->fw.running;
  // After raw or corrupted bytes the decoder may be inside a frame that swallows this one.
  const bool in_sync = c->dec.state == LINK_DEC_WAIT_START;
  feed_bytes(c, frame, len);
  if (!corrupt && in_sync) {
    check_answers(c, &m, before, was_running);
  }
}

static void fuzz_records(const uint8_t *p, size_t n) {
  static fw_ctx_t c;
  fw_start(&c);
  size_t at = 0;
  while (at + 2u <= n && !c.fw.quit) {
    const uint8_t kind = p[at];
    const size_t len = p[at + 1] < n - at - 2u ? p[at + 1] : n - at - 2u;
    feed_record(&c, kind, p + at + 2, len);
    at += 2u + len;
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size < 1) {
    return 0;
  }
  switch (data[0] % 3u) {
    case 0:
      fuzz_packet(data + 1, size - 1);
      break;
    case 1:
      fuzz_stream(data + 1, size - 1);
      break;
    default:
      fuzz_records(data + 1, size - 1);
  }
  return 0;
}

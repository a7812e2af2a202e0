// Processor-in-the-loop messages (explore/pil_msg.h): every type survives encode -> UART frame
// -> streaming decoder -> decode unchanged (floats bit for bit, NaN payloads included), the
// clock's bytes are pinned, and every kind of bad frame or out-of-range field is refused with
// its own status, on both sides.
#include <math.h>
#include <string.h>

#include "explore/pil_msg.h"
#include "scout/link.h"
#include "unit.h"

static uint32_t bits(float f) {
  uint32_t u;
  memcpy(&u, &f, 4);
  return u;
}

static float from_bits(uint32_t u) {
  float f;
  memcpy(&f, &u, 4);
  return f;
}

// msg -> frame bytes -> decoder -> packet -> msg.
static scout_status_t round_trip(const pil_msg_t *in, pil_msg_t *out) {
  uint8_t frame[LINK_FRAME_MAX];
  size_t n = 0;
  scout_status_t st = pil_msg_frame(in, frame, sizeof frame, &n);
  if (st != SCOUT_OK) {
    return st;
  }
  link_decoder_t dec;
  link_decoder_init(&dec);
  link_packet_t pkt;
  for (size_t i = 0; i < n; ++i) {
    st = link_decoder_feed(&dec, frame[i], &pkt);
    if (st != SCOUT_ERR_EMPTY && i + 1 < n) {
      return SCOUT_ERR_STATE;  // the frame ended early
    }
  }
  return st == SCOUT_OK ? pil_msg_decode(&pkt, out) : st;
}

static pil_msg_t zero(pil_msg_type_t type) {
  pil_msg_t m;
  memset(&m, 0, sizeof m);
  m.type = type;
  return m;
}

static void test_round_trip_all_types(void) {
  static const pil_msg_type_t types[] = {
      PIL_MSG_MISSION,    PIL_MSG_TOF,       PIL_MSG_STATE,      PIL_MSG_CLOCK,    PIL_MSG_LINK,
      PIL_MSG_REPORT,     PIL_MSG_HELLO,     PIL_MSG_ACK,        PIL_MSG_SETPOINT, PIL_MSG_TARGET,
      PIL_MSG_LINK_STATS, PIL_MSG_MAP_STATS, PIL_MSG_REPORT_END, PIL_MSG_ERROR};
  for (size_t t = 0; t < sizeof types / sizeof types[0]; ++t) {
    pil_msg_t in = zero(types[t]);
    // A recognisable byte pattern in every field that takes any value.
    if (types[t] == PIL_MSG_TARGET) {
      in.u.target.count = 3;
      in.u.target.index = 2;
      in.u.target.target.x = 1.25f;
      in.u.target.target.sightings = 0xDEADBEEFu;
    } else if (types[t] == PIL_MSG_LINK_STATS) {
      in.u.link_stats.decoder.garbage_bytes = 77u;
      in.u.link_stats.gap8_stale = true;
    } else if (types[t] == PIL_MSG_MISSION) {
      in.u.mission.command = PIL_MISSION_START;
      in.u.mission.policy = EXPLORE_POLICY_COUNT - 1;
      in.u.mission.mission_id = -5;
      in.u.mission.seed = 0xFFFFFFFFu;
    }
    pil_msg_t out;
    UT_EQ(round_trip(&in, &out), SCOUT_OK);
    UT_EQ(out.type, types[t]);
    UT_CHECK(memcmp(&in.u, &out.u, sizeof in.u) == 0);
    UT_EQ(pil_msg_to_firmware(types[t]), (types[t] & 0xF0) == 0x10);
    UT_CHECK(strcmp(pil_msg_type_name(types[t]), "unknown") != 0);
  }
  UT_CHECK(strcmp(pil_msg_type_name(0x42), "unknown") == 0);
}

static void test_floats_bit_exact(void) {
  pil_msg_t in = zero(PIL_MSG_STATE);
  in.u.state.time_ms = -7;
  in.u.state.x = from_bits(0x7FC01234u);  // quiet NaN with a payload
  in.u.state.y = -0.0f;
  in.u.state.z = INFINITY;
  in.u.state.yaw_deg = from_bits(0x00000001u);  // smallest subnormal
  in.u.state.vx = 0.1f;
  in.u.state.vy = -3.4028235e38f;
  in.u.state.battery_v = 4.15f;
  pil_msg_t out;
  UT_EQ(round_trip(&in, &out), SCOUT_OK);
  UT_EQ(out.u.state.time_ms, -7);
  UT_EQ(bits(out.u.state.x), 0x7FC01234u);
  UT_EQ(bits(out.u.state.y), 0x80000000u);
  UT_EQ(bits(out.u.state.z), 0x7F800000u);
  UT_EQ(bits(out.u.state.yaw_deg), 1u);
  UT_EQ(bits(out.u.state.vx), bits(0.1f));
  UT_EQ(bits(out.u.state.vy), bits(-3.4028235e38f));
  UT_EQ(bits(out.u.state.battery_v), bits(4.15f));
}

static void test_clock_bytes(void) {
  pil_msg_t in = zero(PIL_MSG_CLOCK);
  in.u.clock.step = 1;
  in.u.clock.time_ms = 20;
  uint8_t frame[LINK_FRAME_MAX];
  size_t n = 0;
  UT_EQ(pil_msg_frame(&in, frame, sizeof frame, &n), SCOUT_OK);
  // start, length, route (STM32 <- WIFI_HOST, last), TEST, type, step, time, XOR
  static const uint8_t want[] = {0xFF, 0x0B, 0x59, 0x0E, 0x13, 1, 0, 0, 0, 20, 0, 0, 0, 0xA5};
  UT_EQ(n, sizeof want);
  UT_CHECK(memcmp(frame, want, sizeof want) == 0);
}

static void test_link_bytes(void) {
  pil_msg_t in = zero(PIL_MSG_LINK);
  in.u.link.time_ms = 1234;
  in.u.link.length = PIL_LINK_MAX_BYTES;
  for (uint32_t i = 0; i < PIL_LINK_MAX_BYTES; ++i) {
    in.u.link.data[i] = (uint8_t)(0xFFu - i);  // 0xFF inside the data is no start byte
  }
  pil_msg_t out;
  UT_EQ(round_trip(&in, &out), SCOUT_OK);
  UT_EQ(out.u.link.length, PIL_LINK_MAX_BYTES);
  UT_CHECK(memcmp(out.u.link.data, in.u.link.data, PIL_LINK_MAX_BYTES) == 0);
  in.u.link.length = PIL_LINK_MAX_BYTES + 1u;
  link_packet_t pkt;
  UT_EQ(pil_msg_encode(&in, &pkt), SCOUT_ERR_RANGE);
}

static void test_encode_ranges(void) {
  link_packet_t pkt;
  pil_msg_t m = zero(PIL_MSG_MISSION);
  m.u.mission.command = PIL_MISSION_START;
  m.u.mission.policy = EXPLORE_POLICY_COUNT;
  UT_EQ(pil_msg_encode(&m, &pkt), SCOUT_ERR_RANGE);
  m.u.mission.policy = 0;
  m.u.mission.command = 3;
  UT_EQ(pil_msg_encode(&m, &pkt), SCOUT_ERR_RANGE);
  m.u.mission.command = PIL_MISSION_QUIT;
  m.u.mission.step_period_ms = 60001u;
  UT_EQ(pil_msg_encode(&m, &pkt), SCOUT_ERR_RANGE);
  m = zero(PIL_MSG_CLOCK);
  m.u.clock.step = -1;
  UT_EQ(pil_msg_encode(&m, &pkt), SCOUT_ERR_RANGE);
  m = zero(PIL_MSG_SETPOINT);
  m.u.setpoint.mode = EXPLORE_MODE_COUNT;
  UT_EQ(pil_msg_encode(&m, &pkt), SCOUT_ERR_RANGE);
  m = zero(PIL_MSG_TARGET);
  m.u.target.index = TARGET_MAP_MAX_TARGETS;
  UT_EQ(pil_msg_encode(&m, &pkt), SCOUT_ERR_RANGE);
  m.type = (pil_msg_type_t)0x30;
  UT_EQ(pil_msg_encode(&m, &pkt), SCOUT_ERR_FORMAT);
  UT_EQ(pil_msg_encode(NULL, &pkt), SCOUT_ERR_ARG);
  UT_EQ(pil_msg_decode(NULL, &m), SCOUT_ERR_ARG);
}

static link_packet_t good_setpoint(void) {
  pil_msg_t m = zero(PIL_MSG_SETPOINT);
  m.u.setpoint.motors_on = true;
  link_packet_t pkt;
  (void)pil_msg_encode(&m, &pkt);
  return pkt;
}

static void test_decode_rejects(void) {
  pil_msg_t out = zero(PIL_MSG_HELLO);
  out.u.hello.version = 99;
  link_packet_t pkt = good_setpoint();
  UT_EQ(pil_msg_decode(&pkt, &out), SCOUT_OK);
  UT_EQ(out.u.setpoint.motors_on, 1);
  pkt.data[27] = 2;  // motors_on: a bool that is neither 0 nor 1
  UT_EQ(pil_msg_decode(&pkt, &out), SCOUT_ERR_RANGE);
  pkt = good_setpoint();
  pkt.data[25] = EXPLORE_MODE_COUNT;  // mode
  UT_EQ(pil_msg_decode(&pkt, &out), SCOUT_ERR_RANGE);
  pkt = good_setpoint();
  pkt.data[1] = 0xFF;  // step -1 (int32 little-endian 0xFFFFFFFF)
  pkt.data[2] = 0xFF;
  pkt.data[3] = 0xFF;
  pkt.data[4] = 0xFF;
  UT_EQ(pil_msg_decode(&pkt, &out), SCOUT_ERR_RANGE);
  pkt = good_setpoint();
  pkt.length = (uint8_t)(pkt.length - 1u);
  UT_EQ(pil_msg_decode(&pkt, &out), SCOUT_ERR_FORMAT);
  pkt = good_setpoint();
  pkt.route.version = 1;
  UT_EQ(pil_msg_decode(&pkt, &out), SCOUT_ERR_VERSION);
  pkt = good_setpoint();
  pkt.route.function = LINK_FUNC_APP;
  UT_EQ(pil_msg_decode(&pkt, &out), SCOUT_ERR_FORMAT);
  pkt = good_setpoint();
  pkt.route.source = LINK_TARGET_WIFI_HOST;  // a firmware message from the simulator's side
  pkt.route.destination = LINK_TARGET_STM32;
  UT_EQ(pil_msg_decode(&pkt, &out), SCOUT_ERR_FORMAT);
  pkt = good_setpoint();
  pkt.data[0] = 0x2F;  // unknown type
  UT_EQ(pil_msg_decode(&pkt, &out), SCOUT_ERR_FORMAT);
  pkt.length = 0;
  UT_EQ(pil_msg_decode(&pkt, &out), SCOUT_ERR_FORMAT);
  // Nothing was written by the failures.
  UT_EQ(out.type, PIL_MSG_SETPOINT);
}

int main(void) {
  static const ut_case_t cases[] = {
      UT_CASE(test_round_trip_all_types), UT_CASE(test_floats_bit_exact),
      UT_CASE(test_clock_bytes),          UT_CASE(test_link_bytes),
      UT_CASE(test_encode_ranges),        UT_CASE(test_decode_rejects)};
  return ut_run("sim_pil_msg", cases, UT_COUNT(cases));
}

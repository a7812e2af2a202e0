// Host test of the Crazyflie app (stm32_host/port/crazyflie/src/scout_app.c) against a fake
// firmware: the log API serves the kinematic fixture's ranges and state, vTaskDelay advances
// time and moves the fixture with the last setpoint, commanderSetSetpoint records it. The app
// source is included so that the test can drive its parameters like cfclient does. Host only
// (setjmp leaves the app's endless loop).
#include <setjmp.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "../../stm32_host/port/crazyflie/src/scout_app.c"

#include "fixture.h"
#include "unit.h"

static void tick(void);

static fixture_t g_f;
static TickType_t g_ticks;
static jmp_buf g_exit;
static bool g_deck = true;
static bool g_freeze = false;
static uint16_t g_frozen_mm[5];
static setpoint_t g_sp;
static int g_setpoints;
static int g_stops;
static int g_relax;
static char g_console[256];

enum { ID_RANGE = 0, ID_STATE = 10 };

logVarId_t logGetVarId(const char *group, const char *name) {
  static const char *const ranges[5] = {"front", "back", "left", "right", "up"};
  static const char *const states[6] = {"x", "y", "z", "yaw", "vx", "vy"};
  if (strcmp(group, "range") == 0 && g_deck) {
    for (int i = 0; i < 5; ++i) {
      if (strcmp(name, ranges[i]) == 0) {
        return (logVarId_t)(ID_RANGE + i);
      }
    }
  }
  if (strcmp(group, "stateEstimate") == 0) {
    for (int i = 0; i < 6; ++i) {
      if (strcmp(name, states[i]) == 0) {
        return (logVarId_t)(ID_STATE + i);
      }
    }
  }
  return 0xffffu;
}

unsigned int logGetUint(logVarId_t id) {
  explore_input_t in;
  fx_input(&g_f, &in);
  int i = (int)id - ID_RANGE;
  if (i < 0 || i >= 5) {
    return 0;
  }
  // The deck driver publishes 32767 for any non-valid reading; real readings carry a few mm of
  // noise (a fixed pattern here).
  static const int8_t noise[7] = {0, 2, -1, 3, -2, 1, -3};
  static unsigned k;
  uint16_t mm = in.tof[i].status == 0 ? (uint16_t)(in.tof[i].range_mm + noise[k++ % 7u])
                                      : (uint16_t)EXPLORE_RANGE_NO_READING;
  if (g_freeze) {
    return g_frozen_mm[i];
  }
  g_frozen_mm[i] = mm;
  return mm;
}

int logGetInt(logVarId_t id) {
  return (int)logGetUint(id);
}

float logGetFloat(logVarId_t id) {
  switch ((int)id - ID_STATE) {
    case 0:
      return g_f.x;
    case 1:
      return g_f.y;
    case 2:
      return g_f.z;
    case 3:
      return g_f.yaw_deg;
    default:
      return 0.0f;
  }
}

float pmGetBatteryVoltage(void) {
  return 3.9f;
}
TickType_t xTaskGetTickCount(void) {
  return g_ticks;
}

void vTaskDelay(const TickType_t ticks) {
  // The last setpoint acts for one period (modeDisable everywhere = motors off).
  float dt_ms = (float)ticks;
  g_f.dt_ms = (uint32_t)dt_ms;
  if (g_sp.mode.z == modeAbs) {
    fx_move(&g_f, g_sp.velocity.x, g_sp.velocity.y, g_sp.attitudeRate.yaw, g_sp.position.z);
  } else {
    fx_move(&g_f, 0.0f, 0.0f, 0.0f, 0.0f);
  }
  g_ticks += ticks;
  tick();
}

void commanderSetSetpoint(setpoint_t *setpoint, int priority) {
  UT_EQ(priority, COMMANDER_PRIORITY_EXTRX);
  g_sp = *setpoint;
  g_setpoints++;
  if (setpoint->mode.x == modeDisable && setpoint->mode.z == modeDisable &&
      setpoint->thrust == 0.0f) {
    g_stops++;
  }
}

void commanderRelaxPriority(void) {
  g_relax++;
}

// The firmware's CPX task calls the registered handler for every APP packet to the STM32.
static cpxAppMessageHandlerCallback_t g_cpx_handler;
void cpxRegisterAppMessageHandler(cpxAppMessageHandlerCallback_t callback) {
  g_cpx_handler = callback;
}

// The firmware's consolePrintf is a macro over eprintf(consolePutchar, ...).
int consolePutchar(int ch) {
  return ch;
}

int eprintf(putc_t putcf, const char *fmt, ...) {
  UT_CHECK(putcf == consolePutchar);
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(g_console, sizeof(g_console), fmt, ap);
  va_end(ap);
  return n;
}

static void reset_world(void) {
  fx_init(&g_f, 3.25f, 2.75f, 0.0f);
  fx_room(&g_f, 6.5f, 5.5f);
  g_ticks = 1000;
  memset(&g_sp, 0, sizeof(g_sp));
  g_setpoints = g_stops = g_relax = 0;
  g_console[0] = 0;
  g_deck = true;
  g_freeze = false;
  p_policy = EXPLORE_POLICY_RANDOM;
  p_speed = 0.5f;
  p_mission = 180.0f;
  p_start = 0;
  p_stop = 0;
}

// Runs appMain with a script called once per period (loop index); the script returns false to
// end the scenario.
static bool (*g_script)(int loop);
static int g_loop;

static void run(bool (*script)(int loop)) {
  g_script = script;
  g_loop = 0;
  if (setjmp(g_exit) == 0) {
    appMain();
  }
}

static void tick(void) {
  if (!g_script(g_loop++)) {
    longjmp(g_exit, 1);
  }
}

static int g_phase_loop;
static float g_max_z;
static float g_min_yaw_rate;

static bool mission_script(int i) {
  if (i < 50) {
    // Idle: nothing is sent.
    UT_EQ(g_setpoints, 0);
    UT_EQ(l_mode, EXPLORE_MODE_IDLE);
    return true;
  }
  if (i == 50) {
    p_policy = EXPLORE_POLICY_WALL;
    p_start = 1;
    return true;
  }
  if (i == 51) {
    UT_EQ(l_mode, EXPLORE_MODE_TAKEOFF);
    UT_CHECK(strstr(g_console, "start: policy wall") != NULL);
  }
  if (g_setpoints > 0 && l_mode != EXPLORE_MODE_LANDED) {
    // The setpoint as the commander expects it.
    UT_EQ(g_sp.mode.x, modeVelocity);
    UT_EQ(g_sp.mode.y, modeVelocity);
    UT_EQ(g_sp.mode.z, modeAbs);
    UT_EQ(g_sp.mode.yaw, modeVelocity);
    UT_CHECK(g_sp.velocity_body);
    UT_NEAR(g_sp.velocity.x, l_vx, 0);
    UT_NEAR(g_sp.attitudeRate.yaw, l_yawrate, 0);
    UT_NEAR(g_sp.position.z, l_z, 0);
    g_max_z = g_sp.position.z > g_max_z ? g_sp.position.z : g_max_z;
    g_min_yaw_rate =
        g_sp.attitudeRate.yaw < g_min_yaw_rate ? g_sp.attitudeRate.yaw : g_min_yaw_rate;
  }
  if (i == 50 + 50 * 20) {
    // 20 s of wall-following: it explores and has turned right (away from the left wall).
    UT_EQ(l_mode, EXPLORE_MODE_EXPLORE);
    UT_CHECK(l_turns >= 1);
    UT_CHECK(g_min_yaw_rate < 0.0f);
    UT_NEAR(g_max_z, 0.5f, 1e-6f);
    p_stop = 1;
    return true;
  }
  if (i > 50 + 50 * 20 && l_mode == EXPLORE_MODE_LANDED) {
    if (g_phase_loop == 0) {
      g_phase_loop = i;
      // Motors off: one all-disabled setpoint, then the priority is released.
      UT_EQ(g_stops, 1);
      UT_EQ(g_relax, 1);
      g_setpoints = 0;
    }
    if (i > g_phase_loop + 50) {
      UT_EQ(g_setpoints, 0);
      UT_EQ(g_relax, 1);
      return false;
    }
  }
  return i < 50 * 60;
}

static void test_port_mission(void) {
  reset_world();
  g_phase_loop = 0;
  g_max_z = 0.0f;
  g_min_yaw_rate = 0.0f;
  run(mission_script);
  UT_CHECK(g_phase_loop > 0);
  UT_CHECK(g_f.z < 0.1f);
}

static bool bad_param_script(int i) {
  if (i == 5) {
    p_speed = 7.0f;
    p_start = 1;
  }
  if (i == 6) {
    UT_EQ(l_mode, EXPLORE_MODE_IDLE);
    UT_CHECK(strstr(g_console, "start refused: bad parameter speed_mps") != NULL);
    UT_EQ(g_setpoints, 0);
  }
  return i < 10;
}

static void test_port_bad_param(void) {
  reset_world();
  run(bad_param_script);
}

static bool no_deck_script(int i) {
  if (i == 50 * 3) {
    p_start = 1;
  }
  if (i > 50 * 3) {
    // Without the Multi-ranger the sensors are dead: the start is refused, nothing is sent.
    UT_EQ(l_mode, EXPLORE_MODE_IDLE);
    UT_EQ(g_setpoints, 0);
  }
  return i < 50 * 3 + 10;
}

static void test_port_no_deck(void) {
  reset_world();
  g_deck = false;
  run(no_deck_script);
}

static int g_hover_at;
static int g_land_at;
static bool frozen_script(int i) {
  if (i == 1) {
    p_start = 1;
  }
  if (i == 50 * 4) {
    UT_EQ(l_mode, EXPLORE_MODE_EXPLORE);
    g_freeze = true;
  }
  if (g_freeze && l_mode == EXPLORE_MODE_HOVER && g_hover_at < 0) {
    g_hover_at = i - 50 * 4;
  }
  if (g_freeze && l_mode == EXPLORE_MODE_LAND) {
    g_land_at = i - 50 * 4;
    return false;
  }
  return i < 50 * 12;
}

static void test_port_frozen_driver(void) {
  reset_world();
  g_hover_at = -1;
  g_land_at = -1;
  p_policy = EXPLORE_POLICY_ROTATE;
  run(frozen_script);
  // Frozen readings age after FROZEN_MS (0.5 s), are stale 300 ms later: hover; dead 2 s after
  // the last usable one: land. In steps of 20 ms.
  const int frozen = (int)(FROZEN_MS / 20u);
  UT_CHECK(g_hover_at >= frozen + 15 && g_hover_at <= frozen + 20);
  UT_CHECK(g_land_at >= frozen + 100 && g_land_at <= frozen + 110);
  UT_EQ(l_mode, EXPLORE_MODE_LAND);
}

// A GAP8 packet as the CPX stack hands it to the app.
static void deliver(const link_packet_t *pkt, uint16_t length) {
  static CPXPacket_t cpx;
  memset(&cpx, 0, sizeof(cpx));
  cpx.route.destination = CPX_T_STM32;
  cpx.route.source = CPX_T_GAP8;
  cpx.route.lastPacket = true;
  cpx.route.function = CPX_F_APP;
  cpx.route.version = 0;
  cpx.dataLength = length;
  memcpy(cpx.data, pkt->data, pkt->length);
  UT_CHECK(g_cpx_handler != NULL);
  if (g_cpx_handler != NULL) {
    g_cpx_handler(&cpx);
  }
}

static bool detections_script(int i) {
  static link_packet_t pkt;
  if (i == 10) {
    // Heartbeat: GAP8 uptime 100 ms now, so GAP8 = STM32 - (now - 100).
    link_status_t hb;
    memset(&hb, 0, sizeof(hb));
    hb.state = LINK_DETECTOR_RUNNING;
    hb.uptime_ms = 100u;
    UT_EQ(link_status_encode(&hb, &pkt), SCOUT_OK);
    deliver(&pkt, pkt.length);
  }
  if (i == 20) {
    // A tin can 30 px tall straight ahead, captured 5 steps after the heartbeat. On the ground
    // the floor method is out (camera below 5 cm): the size gives 0.706 m to its near side
    // (focal 176.5 px: 87 deg over 320 px with the default k1 = -0.05).
    link_detections_t det;
    memset(&det, 0, sizeof(det));
    det.timestamp_ms = 100u + 5u * 20u;
    det.count = 1u;
    det.boxes[0] = (link_box_t){2u, 180u, 150u, 100u, 170u, 130u};
    UT_EQ(link_detections_encode(&det, &pkt), SCOUT_OK);
    deliver(&pkt, pkt.length);
    deliver(&pkt, 99u);  // longer than any link message: dropped in the CPX task
  }
  if (i == 21) {
    UT_EQ(l_lk_packets, 2);
    UT_EQ(l_lk_hb, 1);
    UT_EQ(l_lk_det, 1);
    UT_EQ(l_lk_ignored, 1);
    UT_EQ(l_lk_boxes, 1);
    UT_EQ(l_tgt_n, 1);
    UT_EQ(l_tgt_c[0], 2);
    UT_NEAR(l_tgt_x[0], 3.25f + 0.03f + 0.706f + 0.033f, 0.01f);
    UT_NEAR(l_tgt_y[0], 2.75f, 0.01f);
    UT_EQ(l_tgt_s[0], 1);
    UT_EQ(l_tgt_t[0], 1000u + 11u * 20u + 100u);  // the heartbeat came at tick 1000 + 11 * 20
    // A burst larger than the queue between the CPX task and the app (1024 bytes, 27 per
    // record): the excess is counted.
    for (int k = 0; k < 40; ++k) {
      deliver(&pkt, pkt.length);
    }
  }
  if (i == 22) {
    UT_EQ(l_lk_det, 1 + 37);
    UT_EQ(l_lk_overflow, 3);
    UT_EQ(l_tgt_n, 1);
    UT_EQ(l_tgt_s[0], 38);
  }
  return i < 23;
}

static void test_port_detections(void) {
  reset_world();
  run(detections_script);
}

static const ut_case_t k_cases[] = {
    UT_CASE(test_port_mission),       UT_CASE(test_port_bad_param),  UT_CASE(test_port_no_deck),
    UT_CASE(test_port_frozen_driver), UT_CASE(test_port_detections),
};

int main(void) {
  return ut_run("explore_port", k_cases, UT_COUNT(k_cases));
}

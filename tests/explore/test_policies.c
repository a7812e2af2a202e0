// Policy-level tests: each policy state machine closed around the kinematic fixture or driven
// with scripted sensor views.
#include "tests.h"

#include "fixture.h"
#include "scout/angle.h"
#include "unit.h"

static explore_config_t cfg_default(void) {
  explore_config_t c;
  explore_config_default(&c);
  return c;
}

static float absf(float v) {
  return v < 0.0f ? -v : v;
}

static explore_tof_reading_t rd(uint16_t mm, uint8_t status, uint32_t age) {
  explore_tof_reading_t r = {mm, status, age};
  return r;
}

void test_tof_classify(void) {
  explore_config_t c = cfg_default();
  UT_EQ(explore_tof_classify(&(explore_tof_reading_t){1234, 0, 0}, &c), EXPLORE_TOF_VALID);
  explore_tof_reading_t r = rd(EXPLORE_RANGE_NO_READING, 0, 0);
  UT_EQ(explore_tof_classify(&r, &c), EXPLORE_TOF_FAR);
  r = rd(EXPLORE_RANGE_NO_READING, EXPLORE_RANGE_STATUS_SIGNAL_FAIL, 0);
  UT_EQ(explore_tof_classify(&r, &c), EXPLORE_TOF_FAR);
  r = rd(8000, 0, 0);
  UT_EQ(explore_tof_classify(&r, &c), EXPLORE_TOF_FAR);
  r = rd(900, EXPLORE_RANGE_STATUS_OUT_OF_BOUNDS, 0);
  UT_EQ(explore_tof_classify(&r, &c), EXPLORE_TOF_FAR);
  r = rd(0, EXPLORE_RANGE_STATUS_NO_SIGNAL, 0);
  UT_EQ(explore_tof_classify(&r, &c), EXPLORE_TOF_FAR);
  r = rd(30, EXPLORE_RANGE_STATUS_MIN_CLIPPED, 0);
  UT_EQ(explore_tof_classify(&r, &c), EXPLORE_TOF_VALID);
  const uint8_t bad[] = {1, 2, 5, 7, 14, 255, 99};
  for (unsigned i = 0; i < sizeof(bad); ++i) {
    r = rd(700, bad[i], 0);
    UT_EQ(explore_tof_classify(&r, &c), EXPLORE_TOF_INVALID);
  }
  r = rd(700, 0, c.stale_ms + 1u);
  UT_EQ(explore_tof_classify(&r, &c), EXPLORE_TOF_STALE);
}

void test_tof_health(void) {
  explore_config_t c = cfg_default();
  explore_tof_t t;
  explore_tof_reset(&t);
  explore_tof_reading_t ok = rd(1500, 0, 0);
  explore_tof_reading_t bad = rd(1500, EXPLORE_RANGE_STATUS_HARDWARE_FAIL, 0);
  explore_tof_reading_t far = rd(EXPLORE_RANGE_NO_READING, 0, 0);
  // Never seen: stale at once, dead after dead_ms.
  UT_EQ(explore_tof_update(&t, &bad, 10000u, &c), EXPLORE_TOF_HEALTH_STALE);
  UT_EQ(explore_tof_update(&t, &bad, 10000u + c.dead_ms + 1u, &c), EXPLORE_TOF_HEALTH_DEAD);
  UT_EQ(explore_tof_update(&t, &ok, 20000u, &c), EXPLORE_TOF_HEALTH_FRESH);
  UT_NEAR(t.range_m, 1.5f, 1e-6f);
  // Far is a usable reading: a far wall is not a dead sensor.
  for (uint32_t ms = 20020u; ms < 30000u; ms += 20u) {
    if (explore_tof_update(&t, &far, ms, &c) != EXPLORE_TOF_HEALTH_FRESH) {
      UT_CHECK(0);
      break;
    }
  }
  UT_NEAR(t.range_m, 4.0f, 1e-6f);
  UT_EQ(explore_tof_update(&t, &ok, 30000u, &c), EXPLORE_TOF_HEALTH_FRESH);
  UT_EQ(explore_tof_update(&t, &bad, 30000u + c.stale_ms, &c), EXPLORE_TOF_HEALTH_FRESH);
  UT_EQ(explore_tof_update(&t, &bad, 30000u + c.stale_ms + 1u, &c), EXPLORE_TOF_HEALTH_STALE);
  UT_EQ(explore_tof_update(&t, &bad, 30000u + c.dead_ms, &c), EXPLORE_TOF_HEALTH_STALE);
  UT_EQ(explore_tof_update(&t, &bad, 30000u + c.dead_ms + 1u, &c), EXPLORE_TOF_HEALTH_DEAD);
  // An old reading (age) counts from when it was measured.
  explore_tof_reading_t aged = rd(1200, 0, 250);
  UT_EQ(explore_tof_update(&t, &aged, 40000u, &c), EXPLORE_TOF_HEALTH_FRESH);
  UT_EQ(explore_tof_update(&t, &bad, 40000u + c.stale_ms - 250u + 1u, &c),
        EXPLORE_TOF_HEALTH_STALE);
}

void test_turn_crosses_180(void) {
  explore_config_t c = cfg_default();
  fixture_t f;
  fx_init(&f, 0.0f, 0.0f, 170.0f);
  explore_turn_t t;
  explore_turn_begin(&t, 135.0f, f.yaw_deg, &c);
  float turned = 0.0f;
  int steps = 0;
  float rate = 0.0f;
  float max_rate = 0.0f;
  while (!explore_turn_step(&t, f.yaw_deg, f.dt_ms, &c, &rate) && steps < 1000) {
    UT_CHECK(rate > 0.0f);
    max_rate = rate > max_rate ? rate : max_rate;
    float before = f.yaw_deg;
    fx_move(&f, 0.0f, 0.0f, rate, 0.0f);
    turned += angle_diff_deg(f.yaw_deg, before);
    steps++;
  }
  UT_EQ(rate, 0);
  UT_NEAR(turned, 135.0f, c.turn_tolerance_deg + 0.5f);
  UT_NEAR(max_rate, c.turn_rate_dps, 1e-3f);
  UT_NEAR(f.yaw_deg, angle_wrap_deg(170.0f + 135.0f), c.turn_tolerance_deg + 0.5f);
  // Nominal 1.5 s at 90 deg/s plus the slow end: well under 2.5 s.
  UT_CHECK(steps > 70 && steps < 125);
  // Negative turn.
  explore_turn_begin(&t, -90.0f, f.yaw_deg, &c);
  turned = 0.0f;
  while (!explore_turn_step(&t, f.yaw_deg, f.dt_ms, &c, &rate)) {
    UT_CHECK(rate < 0.0f);
    float before = f.yaw_deg;
    fx_move(&f, 0.0f, 0.0f, rate, 0.0f);
    turned += angle_diff_deg(f.yaw_deg, before);
  }
  UT_NEAR(turned, -90.0f, c.turn_tolerance_deg + 0.5f);
}

void test_turn_timeout(void) {
  explore_config_t c = cfg_default();
  explore_turn_t t;
  explore_turn_begin(&t, 90.0f, 0.0f, &c);
  float rate = 0.0f;
  uint32_t ms = 0;
  // A yaw estimate that never moves: the turn ends at its timeout (3 x 1 s + 2 s).
  while (!explore_turn_step(&t, 0.0f, 20u, &c, &rate)) {
    ms += 20u;
    if (ms > 60000u) {
      break;
    }
  }
  UT_EQ(ms, 5000);
}

void test_guard(void) {
  explore_config_t c = cfg_default();
  explore_guard_t g;
  explore_guard_reset(&g);
  explore_sense_t s = {{2.0f, 2.0f, 2.0f, 2.0f}, 0x0F, 0.0f, 0.0f, 0.0f, 20u};
  explore_cmd_t cmd = {0.5f, 0.0f, 30.0f};
  UT_CHECK(!explore_guard_step(&g, &c, &s, &cmd));
  s.range_m[EXPLORE_TOF_LEFT] = 0.2f;
  UT_CHECK(explore_guard_step(&g, &c, &s, &cmd));
  UT_NEAR(cmd.vy, -c.guard_speed_mps, 1e-6f);
  UT_NEAR(cmd.vx, 0.0f, 1e-6f);
  UT_NEAR(cmd.yaw_rate_dps, 0.0f, 1e-6f);
  UT_EQ(g.activations, 1);
  // Hysteresis: still active between the two distances.
  s.range_m[EXPLORE_TOF_LEFT] = 0.3f;
  UT_CHECK(explore_guard_step(&g, &c, &s, &cmd));
  s.range_m[EXPLORE_TOF_LEFT] = 0.4f;
  UT_CHECK(!explore_guard_step(&g, &c, &s, &cmd));
  // Front and back close: no forward motion; a stale sensor is ignored.
  s.range_m[EXPLORE_TOF_FRONT] = 0.1f;
  s.range_m[EXPLORE_TOF_BACK] = 0.1f;
  s.range_m[EXPLORE_TOF_RIGHT] = 0.1f;
  s.fresh = 0x0F & ~EXPLORE_TOF_BIT(EXPLORE_TOF_BACK);
  UT_CHECK(explore_guard_step(&g, &c, &s, &cmd));
  UT_NEAR(cmd.vx, -c.guard_speed_mps, 1e-6f);
  UT_NEAR(cmd.vy, c.guard_speed_mps, 1e-6f);
  UT_EQ(g.activations, 2);
}

// Sensor view at the origin, heading yaw_deg, every horizontal range far but the ones given.
static explore_sense_t edge_view(float yaw_deg, float front_m, float back_m) {
  explore_sense_t s = {{front_m, back_m, 4.0f, 4.0f}, 0x0F, 0.0f, 0.0f, yaw_deg, 20u};
  return s;
}

// Lateral distance between a body-frame point (ahead, lat) and the path of slope vy / vx.
static float edge_miss(float ahead, float lat, const explore_cmd_t *cmd) {
  return absf(lat - cmd->vy / cmd->vx * ahead);
}

// As after a long straight run along body axis `axis`: the ramp then allows nearly tan 13.5 deg.
static void edge_long_run(explore_edge_t *e, const explore_sense_t *s, int8_t axis) {
  e->run_axis = axis;
  e->run_m = 100.0f;
  e->run_x = s->x;
  e->run_y = s->y;
}

void test_edge_ramp(void) {
  explore_edge_t e;
  explore_edge_reset(&e);
  explore_sense_t s = edge_view(0.0f, 4.0f, 4.0f);
  // From rest no sideways component: the footprint's edge ahead has not been in a cone yet.
  explore_cmd_t cmd = {0.5f, 0.1f, 0.0f};
  UT_CHECK(explore_edge_limit(&e, &s, &cmd));
  UT_NEAR(cmd.vx, 0.5f, 1e-6f);
  UT_NEAR(cmd.vy, 0.0f, 1e-6f);
  // After 0.5 m along the axis: tan 13.5 - 0.1 / (0.5 + 0.1 / tan 13.5), about 0.13.
  for (int i = 0; i < 50; ++i) {
    s.x += 0.01f;
    cmd = (explore_cmd_t){0.5f, 0.1f, 0.0f};
    explore_edge_limit(&e, &s, &cmd);
  }
  float lim = 0.24f - EXPLORE_EDGE_CLEAR_M / (0.5f + EXPLORE_EDGE_CLEAR_M / 0.24f);
  UT_NEAR(e.run_m, 0.5f, 1e-3f);
  UT_NEAR(cmd.vy, 0.5f * lim, 1e-3f);
  // Far enough, the policy's own slope (0.2) passes unchanged.
  s.x += 3.0f;
  cmd = (explore_cmd_t){0.5f, 0.1f, 0.0f};
  UT_CHECK(!explore_edge_limit(&e, &s, &cmd));
  // A stop, or another axis, starts a new run.
  cmd = (explore_cmd_t){0.0f, 0.0f, 45.0f};
  UT_CHECK(!explore_edge_limit(&e, &s, &cmd));
  UT_NEAR(e.run_m, 0.0f, 1e-6f);
  cmd = (explore_cmd_t){0.1f, -0.5f, 0.0f};
  UT_CHECK(explore_edge_limit(&e, &s, &cmd));
  UT_NEAR(cmd.vx, 0.0f, 1e-6f);
  UT_NEAR(cmd.vy, -0.5f, 1e-6f);
}

void test_edge(void) {
  const float half = EXPLORE_EDGE_HALF_FOV_DEG;
  explore_edge_t e;
  explore_edge_reset(&e);
  // A range that grows slowly stores nothing; one that jumps stores the cone's two edges.
  explore_sense_t s = edge_view(0.0f, 0.47f, 4.0f);
  explore_edge_update(&e, &s);
  s.range_m[EXPLORE_TOF_FRONT] = 0.55f;
  explore_edge_update(&e, &s);
  UT_EQ(e.stored, 0);
  s.range_m[EXPLORE_TOF_FRONT] = 0.47f;
  explore_edge_update(&e, &s);
  s.range_m[EXPLORE_TOF_FRONT] = 2.8f;
  explore_edge_update(&e, &s);
  UT_EQ(e.stored, 2);
  float ahead = 0.47f * angle_cos_deg(half);
  float lat = 0.47f * angle_sin_deg(half);
  UT_NEAR(e.pt[0].x, ahead, 1e-4f);
  UT_NEAR(e.pt[0].y, lat, 1e-4f);
  UT_NEAR(e.pt[1].y, -lat, 1e-4f);
  // The wall follower's push to the left (slope 0.2) would pass the left point 0.02 m off:
  // bounded to pass it at the clearance, forward speed kept.
  edge_long_run(&e, &s, 0);
  explore_cmd_t cmd = {0.5f, 0.1f, 0.0f};
  UT_CHECK(edge_miss(ahead, lat, &cmd) < EXPLORE_EDGE_CLEAR_M);
  UT_CHECK(explore_edge_limit(&e, &s, &cmd));
  UT_NEAR(cmd.vx, 0.5f, 1e-6f);
  UT_CHECK(cmd.vy >= 0.0f && cmd.vy < 0.1f);
  UT_NEAR(edge_miss(ahead, lat, &cmd), EXPLORE_EDGE_CLEAR_M, 1e-4f);
  // Which edge the target left by is unknown: a push to the right gets the mirror bound, and a
  // straight path, which passes both points 0.11 m off, is left alone.
  float vy_left = cmd.vy;
  cmd = (explore_cmd_t){0.5f, -0.1f, 0.0f};
  UT_CHECK(explore_edge_limit(&e, &s, &cmd));
  UT_NEAR(cmd.vy, -vy_left, 1e-6f);
  cmd = (explore_cmd_t){0.5f, 0.0f, 0.0f};
  UT_CHECK(!explore_edge_limit(&e, &s, &cmd));
  // Turned round, the points are behind: left alone.
  s.yaw_deg = 180.0f;
  cmd = (explore_cmd_t){0.5f, 0.1f, 0.0f};
  UT_CHECK(!explore_edge_limit(&e, &s, &cmd));
  // Flying backward to the right (the frontier's holonomic moves) toward a point the back cone
  // lost: the same bound on the other axis.
  explore_edge_reset(&e);
  s = edge_view(0.0f, 4.0f, 0.5f);
  explore_edge_update(&e, &s);
  s.range_m[EXPLORE_TOF_BACK] = 3.0f;
  explore_edge_update(&e, &s);
  UT_EQ(e.stored, 2);
  edge_long_run(&e, &s, 1);
  cmd = (explore_cmd_t){-0.9f, -0.18f, 0.0f};
  UT_CHECK(explore_edge_limit(&e, &s, &cmd));
  UT_NEAR(cmd.vx, -0.9f, 1e-6f);
  UT_CHECK(cmd.vy < 0.0f && cmd.vy > -0.18f);
  UT_NEAR(edge_miss(-0.5f * angle_cos_deg(half), -0.5f * angle_sin_deg(half), &cmd),
          EXPLORE_EDGE_CLEAR_M, 1e-4f);
  // A point that even a straight path would touch: braked along the axis, a sidestep away.
  explore_edge_reset(&e);
  s = edge_view(0.0f, 0.12f, 4.0f);
  explore_edge_update(&e, &s);
  s.range_m[EXPLORE_TOF_FRONT] = 4.0f;
  explore_edge_update(&e, &s);
  edge_long_run(&e, &s, 0);
  cmd = (explore_cmd_t){0.3f, 0.0f, 0.0f};
  UT_CHECK(explore_edge_limit(&e, &s, &cmd));
  float a = 0.12f * angle_cos_deg(half);
  UT_NEAR(cmd.vx, EXPLORE_EDGE_BRAKE_GAIN * (a - EXPLORE_EDGE_CLEAR_M), 1e-4f);
  UT_NEAR(absf(cmd.vy), 0.1f, 1e-6f);
  // Two edge points less than twice the clearance apart across the path (a target lost at
  // 0.33 m): no slope passes both, so the drone brakes along the axis, straight.
  explore_edge_reset(&e);
  s = edge_view(0.0f, 0.33f, 4.0f);
  explore_edge_update(&e, &s);
  s.range_m[EXPLORE_TOF_FRONT] = 1.85f;
  explore_edge_update(&e, &s);
  edge_long_run(&e, &s, 0);
  cmd = (explore_cmd_t){1.0f, 0.08f, 0.0f};
  UT_CHECK(explore_edge_limit(&e, &s, &cmd));
  a = 0.33f * angle_cos_deg(half);
  UT_NEAR(cmd.vx, EXPLORE_EDGE_BRAKE_GAIN * (a - EXPLORE_EDGE_CLEAR_M), 1e-4f);
  UT_NEAR(cmd.vy, 0.0f, 1e-6f);
  // Hover and turns are not touched; a point is forgotten after EXPLORE_EDGE_KEEP_MS.
  cmd = (explore_cmd_t){0.0f, 0.0f, 30.0f};
  UT_CHECK(!explore_edge_limit(&e, &s, &cmd));
  for (uint32_t t = 0; t <= EXPLORE_EDGE_KEEP_MS; t += s.dt_ms) {
    explore_edge_update(&e, &s);
  }
  edge_long_run(&e, &s, 0);
  cmd = (explore_cmd_t){0.3f, 0.0f, 0.0f};
  UT_CHECK(!explore_edge_limit(&e, &s, &cmd));
  // So is a point farther than EXPLORE_EDGE_NEAR_M, and a stale sensor stores nothing.
  explore_edge_reset(&e);
  s = edge_view(0.0f, 0.47f, 4.0f);
  explore_edge_update(&e, &s);
  s.range_m[EXPLORE_TOF_FRONT] = 2.8f;
  explore_edge_update(&e, &s);
  s.x = -2.0f;
  explore_edge_update(&e, &s);
  edge_long_run(&e, &s, 0);
  cmd = (explore_cmd_t){0.5f, 0.1f, 0.0f};
  UT_CHECK(!explore_edge_limit(&e, &s, &cmd));
  s.fresh = 0x0F & ~EXPLORE_TOF_BIT(EXPLORE_TOF_FRONT);
  s.range_m[EXPLORE_TOF_FRONT] = 0.3f;
  explore_edge_update(&e, &s);
  s.fresh = 0x0F;
  s.range_m[EXPLORE_TOF_FRONT] = 3.0f;
  explore_edge_update(&e, &s);
  UT_EQ(e.stored, 2);
}

void test_random_turns(void) {
  explore_config_t c = cfg_default();
  c.seed = 7u;
  fixture_t f;
  fx_init(&f, 3.25f, 2.75f, 0.0f);
  fx_room(&f, 6.5f, 5.5f);
  explore_random_t p;
  explore_random_reset(&p, &c);
  int turns_checked = 0;
  int pos = 0;
  int neg = 0;
  float turned = 0.0f;
  float front_at_trigger = 0.0f;
  explore_random_state_t prev = p.state;
  for (int i = 0; i < 60 * 50; ++i) {
    explore_sense_t s;
    fx_sense(&f, &s);
    explore_cmd_t cmd;
    explore_random_step(&p, &c, &s, &cmd);
    if (prev == EXPLORE_RANDOM_FORWARD && p.state == EXPLORE_RANDOM_TURN) {
      turned = 0.0f;
      front_at_trigger = s.range_m[EXPLORE_TOF_FRONT];
      UT_CHECK(front_at_trigger < c.front_threshold_m);
      UT_CHECK(absf(p.last_turn_deg) >= 90.0f && absf(p.last_turn_deg) < 180.0f);
    }
    if (prev == EXPLORE_RANDOM_TURN && p.state == EXPLORE_RANDOM_FORWARD) {
      // The executed turn (integrated from the yaw) lies in +/-[90, 180] and matches the draw.
      UT_CHECK(absf(turned) >= 90.0f - c.turn_tolerance_deg - 0.5f);
      UT_CHECK(absf(turned) <= 180.0f + 0.5f);
      UT_NEAR(turned, p.last_turn_deg, c.turn_tolerance_deg + 0.5f);
      if (turned > 0.0f) {
        pos++;
      } else {
        neg++;
      }
      turns_checked++;
    }
    if (p.state == EXPLORE_RANDOM_FORWARD && prev == EXPLORE_RANDOM_FORWARD) {
      UT_CHECK(cmd.vx == c.speed_mps);
      UT_CHECK(absf(cmd.vy) <= c.side_speed_mps);
    } else {
      UT_NEAR(cmd.vx, 0.0f, 1e-6f);
      UT_NEAR(cmd.vy, 0.0f, 1e-6f);
    }
    prev = p.state;
    float before = f.yaw_deg;
    fx_move(&f, cmd.vx, cmd.vy, cmd.yaw_rate_dps, 0.5f);
    turned += angle_diff_deg(f.yaw_deg, before);
  }
  UT_CHECK(turns_checked >= 8);
  UT_CHECK(pos > 0 && neg > 0);
  UT_EQ(p.turns, (uint32_t)turns_checked + (p.state == EXPLORE_RANDOM_TURN ? 1u : 0u));
  // Stopping at the 1 m threshold and the side push keep it out of the guard's range.
  UT_CHECK(f.min_clearance_m > 0.3f);
  ut_print("  random: turns ");
  ut_print_u64(p.turns);
  ut_print(" end x ");
  ut_print_f(f.x, 4);
  ut_print(" y ");
  ut_print_f(f.y, 4);
  ut_print(" yaw ");
  ut_print_f(f.yaw_deg, 3);
  ut_print("\n");
}

void test_random_seeded(void) {
  explore_config_t c = cfg_default();
  explore_random_t a, b;
  c.seed = 42u;
  explore_random_reset(&a, &c);
  explore_random_reset(&b, &c);
  c.seed = 43u;
  explore_random_t d;
  explore_random_reset(&d, &c);
  c.seed = 42u;
  explore_sense_t s = {{0.5f, 2.0f, 2.0f, 2.0f}, 0x0F, 0.0f, 0.0f, 0.0f, 20u};
  explore_cmd_t cmd;
  int differ = 0;
  for (int k = 0; k < 5; ++k) {
    for (int i = 0; i < 20 && a.state == EXPLORE_RANDOM_FORWARD; ++i) {
      explore_random_step(&a, &c, &s, &cmd);
      explore_random_step(&b, &c, &s, &cmd);
      explore_random_step(&d, &c, &s, &cmd);
    }
    UT_EQ(a.state, EXPLORE_RANDOM_TURN);
    UT_CHECK(a.last_turn_deg == b.last_turn_deg);
    differ += a.last_turn_deg != d.last_turn_deg;
    ut_print("  seed 42 turn ");
    ut_print_f(a.last_turn_deg, 4);
    ut_print("\n");
    a.state = b.state = d.state = EXPLORE_RANDOM_FORWARD;
  }
  UT_CHECK(differ > 0);
}

void test_random_side_push(void) {
  explore_config_t c = cfg_default();
  explore_random_t p;
  explore_random_reset(&p, &c);
  explore_sense_t s = {{3.0f, 2.0f, 0.4f, 2.0f}, 0x0F, 0.0f, 0.0f, 0.0f, 20u};
  explore_cmd_t cmd;
  explore_random_step(&p, &c, &s, &cmd);
  UT_NEAR(cmd.vx, c.speed_mps, 1e-6f);
  UT_NEAR(cmd.vy, -c.side_speed_mps, 1e-6f);
  s.range_m[EXPLORE_TOF_LEFT] = 2.0f;
  s.range_m[EXPLORE_TOF_RIGHT] = 0.3f;
  explore_random_step(&p, &c, &s, &cmd);
  UT_NEAR(cmd.vy, c.side_speed_mps, 1e-6f);
  s.range_m[EXPLORE_TOF_LEFT] = 0.5f;
  explore_random_step(&p, &c, &s, &cmd);
  UT_NEAR(cmd.vy, c.side_speed_mps, 1e-6f);
  s.range_m[EXPLORE_TOF_LEFT] = 1.0f;
  s.range_m[EXPLORE_TOF_RIGHT] = 1.0f;
  explore_random_step(&p, &c, &s, &cmd);
  UT_NEAR(cmd.vy, 0.0f, 1e-6f);
  UT_EQ(p.state, EXPLORE_RANDOM_FORWARD);
}

// Runs wall-following in the fixture for max_steps; returns the final state.
static void wall_run(fixture_t *f, explore_wall_t *p, const explore_config_t *c, int max_steps,
                     float *max_err_after, float settle_x, float *turned_total, int *turn_events,
                     int *toward_events) {
  explore_wall_params_t par = explore_wall_base_params(c);
  for (int i = 0; i < max_steps; ++i) {
    explore_sense_t s;
    fx_sense(f, &s);
    explore_cmd_t cmd;
    explore_wall_event_t ev = explore_wall_step(p, c, &par, &s, &cmd);
    if (ev == EXPLORE_WALL_EV_TURN_AWAY) {
      (*turn_events)++;
    } else if (ev == EXPLORE_WALL_EV_TURN_TOWARD) {
      (*toward_events)++;
    }
    if (p->state == EXPLORE_WALL_FOLLOW && f->x > settle_x && *turn_events == 0) {
      float e = absf(s.range_m[EXPLORE_TOF_LEFT] - par.distance_m);
      *max_err_after = e > *max_err_after ? e : *max_err_after;
    }
    UT_CHECK(absf(cmd.vy) <= c->side_speed_mps + 1e-6f);
    float before = f->yaw_deg;
    fx_move(f, cmd.vx, cmd.vy, cmd.yaw_rate_dps, 0.5f);
    *turned_total += angle_diff_deg(f->yaw_deg, before);
  }
}

void test_wall_holds_distance(void) {
  explore_config_t c = cfg_default();
  fixture_t f;
  // Wall on the left at 0.9 m, 12 m long, a front wall at its end.
  fx_init(&f, 0.0f, 0.0f, 0.0f);
  fx_add_wall(&f, -1.0f, 0.9f, 12.0f, 0.9f);
  fx_add_wall(&f, 12.0f, 0.9f, 12.0f, -6.0f);
  explore_wall_t p;
  explore_wall_reset(&p);
  float max_err = 0.0f;
  float turned = 0.0f;
  int away = 0;
  int toward = 0;
  wall_run(&f, &p, &c, 50 * 21, &max_err, 3.0f, &turned, &away, &toward);
  // 21 s at 0.5 m/s: 10.5 m along the wall; converged from 0.9 m and held.
  UT_EQ(p.state, EXPLORE_WALL_FOLLOW);
  UT_EQ(away, 0);
  UT_CHECK(max_err <= c.wall_tolerance_m + 0.01f);
  UT_NEAR(0.9f - f.y, c.wall_distance_m, c.wall_tolerance_m + 0.01f);
  UT_NEAR(f.yaw_deg, 0.0f, 1e-6f);
  ut_print("  wall: max |error| after 3 m ");
  ut_print_f(max_err, 3);
  ut_print(" m\n");
  // The front wall: stop, turn 90 deg away from the wall (to the right), follow the new wall.
  // 9 s: the turn, then 0.5 m out to the wall distance at the slope-limited 0.1 m/s.
  wall_run(&f, &p, &c, 50 * 9, &max_err, 1e9f, &turned, &away, &toward);
  UT_EQ(away, 1);
  UT_EQ(toward, 0);
  UT_NEAR(turned, -90.0f, c.turn_tolerance_deg + 0.5f);
  UT_EQ(p.state, EXPLORE_WALL_FOLLOW);
  UT_CHECK(f.min_clearance_m > 0.4f);
  UT_NEAR(12.0f - f.x, c.wall_distance_m, c.wall_tolerance_m + 0.01f);
}

void test_wall_lost_wall(void) {
  explore_config_t c = cfg_default();
  fixture_t f;
  // The left wall ends at x = 4: an outer corner; the wall goes on along x = 4 toward +y.
  fx_init(&f, 0.0f, 0.0f, 0.0f);
  fx_add_wall(&f, -1.0f, 0.5f, 4.0f, 0.5f);
  fx_add_wall(&f, 4.0f, 0.5f, 4.0f, 8.0f);
  explore_wall_t p;
  explore_wall_reset(&p);
  explore_wall_params_t par = explore_wall_base_params(&c);
  float turned = 0.0f;
  bool seen_advance = false, seen_toward = false, seen_reacquire = false, back_to_follow = false;
  for (int i = 0; i < 50 * 20; ++i) {
    explore_sense_t s;
    fx_sense(&f, &s);
    explore_cmd_t cmd;
    explore_wall_state_t before_state = p.state;
    (void)explore_wall_step(&p, &c, &par, &s, &cmd);
    if (before_state == EXPLORE_WALL_FOLLOW && p.state == EXPLORE_WALL_ADVANCE) {
      seen_advance = true;
      UT_CHECK(f.x > 4.0f);
    }
    if (p.state == EXPLORE_WALL_TURN_TOWARD && before_state == EXPLORE_WALL_ADVANCE) {
      seen_toward = true;
      turned = 0.0f;
    }
    if (before_state == EXPLORE_WALL_TURN_TOWARD && p.state == EXPLORE_WALL_REACQUIRE) {
      seen_reacquire = true;
      UT_NEAR(turned, 90.0f, c.turn_tolerance_deg + 0.5f);
    }
    if (seen_reacquire && p.state == EXPLORE_WALL_FOLLOW) {
      back_to_follow = true;
      break;
    }
    float y0 = f.yaw_deg;
    fx_move(&f, cmd.vx, cmd.vy, cmd.yaw_rate_dps, 0.5f);
    turned += angle_diff_deg(f.yaw_deg, y0);
  }
  UT_CHECK(seen_advance);
  UT_CHECK(seen_toward);
  UT_CHECK(seen_reacquire);
  UT_CHECK(back_to_follow);
  // It now follows the wall x = 4 heading +y, with that wall on its left.
  UT_NEAR(f.yaw_deg, 90.0f, 3.0f);
  UT_CHECK(f.x > 4.0f);
}

void test_spiral_laps(void) {
  explore_config_t c = cfg_default();
  explore_wall_params_t p1 = explore_spiral_params(&c, 1);
  explore_wall_params_t p3 = explore_spiral_params(&c, 3);
  UT_NEAR(p1.distance_m, 0.5f, 1e-6f);
  UT_NEAR(p1.front_m, 1.0f, 1e-6f);
  UT_NEAR(p3.distance_m, 1.5f, 1e-6f);
  UT_NEAR(p3.front_m, 2.0f, 1e-6f);
  explore_wall_params_t p9 = explore_spiral_params(&c, 9);
  UT_CHECK(p9.lost_m < 4.0f && p9.front_m < 4.0f);

  fixture_t f;
  fx_init(&f, 1.0f, 5.0f, 0.0f);
  fx_room(&f, 6.5f, 5.5f);
  explore_spiral_t p;
  explore_spiral_reset(&p);
  uint8_t seq[16];
  int n = 0;
  seq[n++] = p.lap;
  for (int i = 0; i < 50 * 400 && n < 9; ++i) {
    explore_sense_t s;
    fx_sense(&f, &s);
    explore_cmd_t cmd;
    explore_spiral_step(&p, &c, &s, &cmd);
    if (p.lap != seq[n - 1]) {
      seq[n++] = p.lap;
    }
    fx_move(&f, cmd.vx, cmd.vy, cmd.yaw_rate_dps, 0.5f);
  }
  ut_print("  spiral laps:");
  for (int i = 0; i < n; ++i) {
    ut_print(" ");
    ut_print_u64(seq[i]);
  }
  ut_print("\n");
  static const uint8_t expect[9] = {1, 2, 3, 4, 3, 2, 1, 2, 3};
  UT_EQ(n, 9);
  UT_EQ_MEM(seq, expect, 9);
  UT_CHECK(f.min_clearance_m > 0.3f);
}

void test_spiral_centre(void) {
  explore_config_t c = cfg_default();
  explore_spiral_t p;
  explore_spiral_reset(&p);
  p.lap = 3;
  p.wall.state = EXPLORE_WALL_FOLLOW;
  // Lap 3 wants 1.5 m from the wall, but the walls are 2.4 m apart: the centre is reached.
  explore_sense_t s = {{3.0f, 3.0f, 1.2f, 1.2f}, 0x0F, 0.0f, 0.0f, 0.0f, 20u};
  explore_cmd_t cmd;
  explore_spiral_step(&p, &c, &s, &cmd);
  UT_EQ(p.dir, EXPLORE_SPIRAL_DOWN);
  UT_EQ(p.lap, 2);
}

void test_rotate_scan_and_leg(void) {
  explore_config_t c = cfg_default();
  fixture_t f;
  fx_init(&f, 1.0f, 1.0f, 90.0f);
  fx_room(&f, 5.0f, 3.0f);
  explore_sense_t s;
  fx_sense(&f, &s);
  explore_rotate_t p;
  explore_rotate_reset(&p, &s);
  float hold_yaw[8];
  int holds = 0;
  float leg_x0 = 0.0f, leg_y0 = 0.0f;
  float leg_len = -1.0f;
  for (int i = 0; i < 50 * 30 && leg_len < 0.0f; ++i) {
    fx_sense(&f, &s);
    explore_cmd_t cmd;
    explore_rotate_state_t before = p.state;
    uint8_t idx = p.index;
    explore_rotate_step(&p, &c, &s, &cmd);
    if (before == EXPLORE_ROTATE_SCAN_HOLD && p.index != idx && holds < 8) {
      hold_yaw[holds++] = f.yaw_deg;
    }
    if (before == EXPLORE_ROTATE_TURN_TO_BEST && p.state == EXPLORE_ROTATE_LEG) {
      leg_x0 = f.x;
      leg_y0 = f.y;
    }
    if (before == EXPLORE_ROTATE_LEG && p.state == EXPLORE_ROTATE_LEG_HOLD) {
      float dx = f.x - leg_x0, dy = f.y - leg_y0;
      leg_len = angle_sqrtf(dx * dx + dy * dy);
    }
    if (p.state == EXPLORE_ROTATE_SCAN_HOLD || p.state == EXPLORE_ROTATE_SCAN_TURN) {
      UT_NEAR(cmd.vx, 0.0f, 1e-6f);
    }
    fx_move(&f, cmd.vx, cmd.vy, cmd.yaw_rate_dps, 0.5f);
  }
  // 8 headings 45 deg apart, each with its own averaged front distance.
  UT_EQ(holds, 8);
  for (int k = 1; k < holds; ++k) {
    UT_NEAR(angle_diff_deg(hold_yaw[k], hold_yaw[k - 1]), 45.0f, c.turn_tolerance_deg + 1.0f);
  }
  // From (1, 1) facing 90 deg: the longest is east (index 6: 90 + 270 = 0 deg, 4.0 m).
  static const float expect[8] = {2.0f, 1.4142f, 1.0f, 1.4142f, 1.0f, 1.4142f, 4.0f, 2.8284f};
  for (int k = 0; k < 8; ++k) {
    UT_NEAR(p.dist_m[k], expect[k], 0.06f);
  }
  UT_EQ(p.best, 6);
  UT_EQ(p.scans, 1);
  // The leg is capped at 2 m.
  UT_NEAR(leg_len, c.rotate_leg_m, 0.03f);
  UT_NEAR(f.yaw_deg, 0.0f, c.turn_tolerance_deg + 1.0f);
}

void test_rotate_leg_watches_front(void) {
  explore_config_t c = cfg_default();
  fixture_t f;
  // Room 2.6 m long: the freest heading has a wall 1.6 m ahead, closer than the 2 m leg.
  fx_init(&f, 1.0f, 0.8f, 0.0f);
  fx_room(&f, 2.6f, 1.6f);
  explore_sense_t s;
  fx_sense(&f, &s);
  explore_rotate_t p;
  explore_rotate_reset(&p, &s);
  bool stopped = false;
  for (int i = 0; i < 50 * 30; ++i) {
    fx_sense(&f, &s);
    explore_cmd_t cmd;
    explore_rotate_state_t before = p.state;
    explore_rotate_step(&p, &c, &s, &cmd);
    if (before == EXPLORE_ROTATE_LEG && p.state == EXPLORE_ROTATE_LEG_HOLD) {
      stopped = true;
      UT_CHECK(s.range_m[EXPLORE_TOF_FRONT] < c.front_threshold_m);
      UT_CHECK(s.range_m[EXPLORE_TOF_FRONT] > c.front_threshold_m - 0.15f);
      break;
    }
    fx_move(&f, cmd.vx, cmd.vy, cmd.yaw_rate_dps, 0.5f);
  }
  UT_CHECK(stopped);
  UT_EQ(p.best, 0);
  UT_CHECK(f.min_clearance_m > 0.5f);
}

void test_rotate_ignores_back(void) {
  explore_config_t c = cfg_default();
  explore_rotate_t p;
  explore_sense_t s = {{1.0f, 1.0f, 1.0f, 1.0f}, 0x0F, 0.0f, 0.0f, 0.0f, 20u};
  explore_rotate_reset(&p, &s);
  // Scripted scan (the yaw follows every command exactly): heading 4 is the longest.
  static const float d[8] = {1.0f, 1.5f, 1.2f, 0.9f, 3.5f, 2.5f, 1.1f, 1.3f};
  p.after_leg = true;
  for (int i = 0; i < 5000 && p.state != EXPLORE_ROTATE_TURN_TO_BEST; ++i) {
    s.range_m[EXPLORE_TOF_FRONT] = d[p.index < 8 ? p.index : 7];
    explore_cmd_t cmd;
    explore_rotate_step(&p, &c, &s, &cmd);
    s.yaw_deg = angle_wrap_deg(s.yaw_deg + cmd.yaw_rate_dps * 0.02f);
  }
  UT_EQ(p.state, EXPLORE_ROTATE_TURN_TO_BEST);
  UT_EQ(p.best, 5);
  c.rotate_ignore_back = false;
  p.state = EXPLORE_ROTATE_SCAN_HOLD;
  p.index = 0;
  p.after_leg = true;
  for (int i = 0; i < 5000 && p.state != EXPLORE_ROTATE_TURN_TO_BEST; ++i) {
    s.range_m[EXPLORE_TOF_FRONT] = d[p.index < 8 ? p.index : 7];
    explore_cmd_t cmd;
    explore_rotate_step(&p, &c, &s, &cmd);
    s.yaw_deg = angle_wrap_deg(s.yaw_deg + cmd.yaw_rate_dps * 0.02f);
  }
  UT_EQ(p.best, 4);
}

void test_wall_aligns_heading(void) {
  explore_config_t c = cfg_default();
  for (int k = 0; k < 2; ++k) {
    // Start 8 deg off the wall direction (away from it, then toward it).
    float yaw0 = k == 0 ? -8.0f : 8.0f;
    fixture_t f;
    fx_init(&f, 0.0f, 0.0f, yaw0);
    fx_add_wall(&f, -1.0f, 0.6f, 40.0f, 0.6f);
    explore_wall_t p;
    explore_wall_reset(&p);
    explore_wall_params_t par = explore_wall_base_params(&c);
    float max_err = 0.0f;
    for (int i = 0; i < 50 * 40; ++i) {
      explore_sense_t s;
      fx_sense(&f, &s);
      explore_cmd_t cmd;
      (void)explore_wall_step(&p, &c, &par, &s, &cmd);
      UT_CHECK(absf(cmd.yaw_rate_dps) <= c.wall_align_rate_dps + 1e-3f);
      if (i > 50 * 20) {
        float e = absf(s.range_m[EXPLORE_TOF_LEFT] - par.distance_m);
        max_err = e > max_err ? e : max_err;
      }
      fx_move(&f, cmd.vx, cmd.vy, cmd.yaw_rate_dps, 0.5f);
    }
    UT_EQ(p.state, EXPLORE_WALL_FOLLOW);
    UT_CHECK(p.aligns >= 1);
    // Parallel to the wall within the deadband, and at the wall distance.
    UT_CHECK(absf(f.yaw_deg) <= c.wall_align_deadband_deg + 0.5f);
    UT_CHECK(max_err <= c.wall_tolerance_m + 0.02f);
    UT_CHECK(f.min_clearance_m > 0.3f);
  }
  // Without the alignment the same start ends far from parallel: the test is not vacuous.
  c.wall_align_gain = 0.0f;
  fixture_t f;
  fx_init(&f, 0.0f, 0.0f, -8.0f);
  fx_add_wall(&f, -1.0f, 0.6f, 40.0f, 0.6f);
  explore_wall_t p;
  explore_wall_reset(&p);
  explore_wall_params_t par = explore_wall_base_params(&c);
  for (int i = 0; i < 50 * 40; ++i) {
    explore_sense_t s;
    fx_sense(&f, &s);
    explore_cmd_t cmd;
    (void)explore_wall_step(&p, &c, &par, &s, &cmd);
    fx_move(&f, cmd.vx, cmd.vy, cmd.yaw_rate_dps, 0.5f);
  }
  UT_NEAR(f.yaw_deg, -8.0f, 0.01f);
}

void test_wall_follows_recess(void) {
  explore_config_t c = cfg_default();
  fixture_t f;
  // Wall on the left at y = 0.5 with a 1.5 m wide, 1 m deep recess between x = 4 and 5.5.
  fx_init(&f, 0.0f, 0.0f, 0.0f);
  fx_add_wall(&f, -1.0f, 0.5f, 4.0f, 0.5f);
  fx_add_wall(&f, 4.0f, 0.5f, 4.0f, 1.5f);
  fx_add_wall(&f, 4.0f, 1.5f, 5.5f, 1.5f);
  fx_add_wall(&f, 5.5f, 1.5f, 5.5f, 0.5f);
  fx_add_wall(&f, 5.5f, 0.5f, 30.0f, 0.5f);
  explore_wall_t p;
  explore_wall_reset(&p);
  explore_wall_params_t par = explore_wall_base_params(&c);
  float max_y = -10.0f;
  int i = 0;
  for (; i < 50 * 60 && !(f.x > 9.0f); ++i) {
    explore_sense_t s;
    fx_sense(&f, &s);
    explore_cmd_t cmd;
    (void)explore_wall_step(&p, &c, &par, &s, &cmd);
    fx_move(&f, cmd.vx, cmd.vy, cmd.yaw_rate_dps, 0.5f);
    max_y = f.y > max_y ? f.y : max_y;
  }
  // It went into the recess (beyond the wall line) and came back to follow the wall past it.
  UT_CHECK(max_y > 0.5f);
  UT_CHECK(f.x > 9.0f);
  UT_EQ(p.state, EXPLORE_WALL_FOLLOW);
  UT_NEAR(f.yaw_deg, 0.0f, 2.0f);
  UT_NEAR(0.5f - f.y, c.wall_distance_m, c.wall_tolerance_m + 0.05f);
  UT_CHECK(f.min_clearance_m > 0.25f);
  ut_print("  recess: back on the wall after ");
  ut_print_f((float)i * 0.02f, 2);
  ut_print(" s, turns ");
  ut_print_u64(p.turns);
  ut_print("\n");
}

// Closest approach of the drone's centre to the end of a door frame (a 0.1 m thick partition
// whose end lies between the front and the left sensors' views), following the left wall
// beyond it from the situation the simulator found: after a turn, the wall at 0.875 m on the
// left, the frame end 0.233 m ahead and 0.125 m to the left, the far wall 1.75 m ahead.
static float door_frame_clearance(const explore_config_t *c, float *vy_first) {
  fixture_t f;
  fx_init(&f, 0.0f, 0.0f, 0.0f);
  fx_add_wall(&f, -2.0f, 0.875f, 0.233f, 0.875f);   // side-room wall
  fx_add_wall(&f, 0.233f, 0.875f, 0.233f, 0.125f);  // partition, near face
  fx_add_wall(&f, 0.233f, 0.125f, 0.333f, 0.125f);  // partition end
  fx_add_wall(&f, 0.333f, 0.125f, 0.333f, 0.875f);  // partition, far face
  fx_add_wall(&f, 1.75f, -3.0f, 1.75f, 3.0f);       // far wall
  explore_wall_t p;
  explore_wall_reset(&p);
  explore_wall_params_t par = explore_spiral_params(c, 1);
  float min_d = 100.0f;
  *vy_first = 0.0f;
  for (int i = 0; i < 50 && f.x < 0.333f; ++i) {
    explore_sense_t s;
    fx_sense(&f, &s);
    explore_cmd_t cmd;
    explore_wall_step(&p, c, &par, &s, &cmd);
    if (p.state == EXPLORE_WALL_FOLLOW && *vy_first == 0.0f) {
      *vy_first = cmd.vy;
    }
    fx_move(&f, cmd.vx, cmd.vy, cmd.yaw_rate_dps, 0.5f);
    // Distance to the partition end segment (x in [0.233, 0.333], y = 0.125).
    float px = f.x < 0.233f ? 0.233f : (f.x > 0.333f ? 0.333f : f.x);
    float dx = f.x - px;
    float dy = f.y - 0.125f;
    float d = angle_sqrtf(dx * dx + dy * dy);
    min_d = d < min_d ? d : min_d;
  }
  return min_d;
}

void test_wall_door_frame(void) {
  explore_config_t c = cfg_default();
  // Scripted view of that situation: the wall on the left too far (0.875 m for 0.5 m), front
  // clear to 1.75 m. The lateral command toward the wall keeps the direction of travel inside
  // the front sensor's half field of view (13.5 deg, tan = 0.2401).
  explore_wall_t p;
  explore_wall_reset(&p);
  p.state = EXPLORE_WALL_FOLLOW;
  explore_wall_params_t par = explore_spiral_params(&c, 1);
  explore_sense_t s = {{1.75f, 1.2f, 0.875f, 0.875f}, 0x0f, 0.0f, 0.0f, -88.0f, 20};
  explore_cmd_t cmd;
  explore_wall_step(&p, &c, &par, &s, &cmd);
  UT_NEAR(cmd.vx, 0.5f, 1e-6f);
  UT_NEAR(cmd.vy, c.wall_slope_max * 0.5f, 1e-6f);
  UT_CHECK(cmd.vy > 0.0f && cmd.vy <= 0.2401f * cmd.vx);
  // Too close: away from the wall (to the right, toward the other diagonal) at the same bound.
  s.range_m[EXPLORE_TOF_LEFT] = 0.3f;
  explore_wall_step(&p, &c, &par, &s, &cmd);
  UT_NEAR(cmd.vy, -c.wall_slope_max * 0.5f, 1e-6f);
  // At 0.1 m/s the floor keeps converging; at 1.0 m/s side_speed_mps is the tighter bound.
  c.speed_mps = 0.1f;
  s.range_m[EXPLORE_TOF_LEFT] = 0.875f;
  explore_wall_step(&p, &c, &par, &s, &cmd);
  UT_NEAR(cmd.vy, c.wall_slope_min_mps, 1e-6f);
  c.speed_mps = 1.0f;
  explore_wall_step(&p, &c, &par, &s, &cmd);
  UT_NEAR(cmd.vy, c.side_speed_mps, 1e-6f);
  UT_EQ(p.state, EXPLORE_WALL_FOLLOW);

  // Closed loop at 0.5 m/s: the limited slope passes the frame end with more than the 0.05 m
  // radius of the drone's disc; without the limit (the release's 0.2 m/s push) it touches it.
  c = cfg_default();
  float vy = 0.0f;
  float safe = door_frame_clearance(&c, &vy);
  UT_NEAR(vy, 0.1f, 1e-6f);
  UT_CHECK(safe > 0.07f);
  c.wall_slope_max = 10.0f;
  float unsafe = door_frame_clearance(&c, &vy);
  UT_NEAR(vy, c.side_speed_mps, 1e-6f);
  UT_CHECK(unsafe < 0.05f);
  ut_print("  door frame: closest approach ");
  ut_print_f(safe, 3);
  ut_print(" m (without the slope limit ");
  ut_print_f(unsafe, 3);
  ut_print(" m)\n");
}

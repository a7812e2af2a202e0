// Target map and link receiver tests: floor positions of synthetic detections (objects projected
// with the same pinhole model, independently written here), merging of repeated sightings, the
// capture-time pose lookup through the GAP8 clock offset, corrupted link bytes, hostile input and
// the full map. Runs on the host and on the emulated Cortex-M4F with identical output.
#include <stddef.h>
#include <string.h>

#include "explore/target_link.h"
#include "explore/target_map.h"
#include "scout/angle.h"
#include "scout/rng.h"
#include "unit.h"

static float absf(float v) {
  return v < 0.0f ? -v : v;
}

static float dist2d(float ax, float ay, float bx, float by) {
  return angle_sqrtf((ax - bx) * (ax - bx) + (ay - by) * (ay - by));
}

static int32_t round_px(float v) {
  return (int32_t)(v < 0.0f ? v - 0.5f : v + 0.5f);
}

/* --- the camera, written out independently of target_map.c --- */

typedef struct object {
  uint8_t class_id;
  float x, y;
} object_t;

static const float k_height[2] = {0.25f, 0.12f};
static const float k_radius[2] = {0.035f, 0.033f};

// Camera coordinates of a world point at height zz: forward along the optical axis, up, left.
static void to_camera(const target_map_config_t *cfg, const target_map_pose_t *p, float wx,
                      float wy, float zz, float *fc, float *upc, float *left) {
  const float c = angle_cos_deg(p->yaw_deg);
  const float s = angle_sin_deg(p->yaw_deg);
  const float camx = p->x + c * cfg->camera.forward_m;
  const float camy = p->y + s * cfg->camera.forward_m;
  const float fwd_b = c * (wx - camx) + s * (wy - camy);
  const float left_b = -s * (wx - camx) + c * (wy - camy);
  const float up_b = zz - (p->z + cfg->camera.up_m);
  // Pitch positive = looking up: the optical axis is (cos, sin) in the (forward, up) plane.
  const float cp = angle_cos_deg(cfg->camera.pitch_deg);
  const float sp = angle_sin_deg(cfg->camera.pitch_deg);
  *fc = cp * fwd_b + sp * up_b;
  *upc = -sp * fwd_b + cp * up_b;
  *left = left_b;
}

static float radial(const target_map_config_t *cfg, float r2) {
  return 1.0f + cfg->camera.k1 * r2 + cfg->camera.k2 * r2 * r2;
}

// The field of view spans the frame edge to edge; the edge sees the distorted tan(hfov / 2).
static float focal(const target_map_config_t *cfg) {
  const float half = 0.5f * cfg->camera.hfov_deg;
  const float xu = angle_sin_deg(half) / angle_cos_deg(half);
  return 0.5f * (float)cfg->camera.width_px / (xu * radial(cfg, xu * xu));
}

// Pixel of a camera-frame point (forward fc, up, left): distorted pinhole, pixel centres at
// integers, principal point at the frame centre. Points beyond the horizontal field of view are
// flagged in g_outside (the distortion polynomial would fold them back into the frame).
static int g_outside;
static void to_pixel(const target_map_config_t *cfg, float fc, float upc, float left, float *u,
                     float *v) {
  const float xu = -left / fc;
  const float yu = -upc / fc;
  const float half = 0.5f * cfg->camera.hfov_deg;
  const float edge = angle_sin_deg(half) / angle_cos_deg(half);
  g_outside |= xu > edge || xu < -edge || yu > edge || yu < -edge;
  const float k = radial(cfg, xu * xu + yu * yu);
  *u = 0.5f * (float)(cfg->camera.width_px - 1u) + focal(cfg) * xu * k;
  *v = 0.5f * (float)(cfg->camera.height_px - 1u) + focal(cfg) * yu * k;
}

// The box a renderer would draw around an upright cylinder: bottom = nearest point of the base,
// top = highest image point of the top disc (its far rim when seen from above), sides = the
// near side +/- the radius. Returns 0 when the box leaves the frame.
static int project(const target_map_config_t *cfg, const target_map_pose_t *p, const object_t *o,
                   float px_noise, link_box_t *box) {
  const float c = angle_cos_deg(p->yaw_deg);
  const float s = angle_sin_deg(p->yaw_deg);
  const float camx = p->x + c * cfg->camera.forward_m;
  const float camy = p->y + s * cfg->camera.forward_m;
  const float d = dist2d(o->x, o->y, camx, camy);
  const float r = k_radius[o->class_id - 1];
  const float ux = (o->x - camx) / d;
  const float uy = (o->y - camy) / d;
  float fc, upc, left;
  to_camera(cfg, p, o->x - r * ux, o->y - r * uy, 0.0f, &fc, &upc, &left);
  if (fc <= 0.05f) {
    return 0;
  }
  g_outside = 0;
  float u_left, u_right, u_mid, v_bottom, v_side;
  to_pixel(cfg, fc, upc, left + r, &u_left, &v_side);
  to_pixel(cfg, fc, upc, left - r, &u_right, &v_side);
  to_pixel(cfg, fc, upc, left, &u_mid, &v_bottom);
  (void)u_mid;
  float v_top = 1e9f;
  for (int k = -1; k <= 1; k += 2) {
    float fc2, upc2, left2, u2, v2;
    to_camera(cfg, p, o->x + (float)k * r * ux, o->y + (float)k * r * uy, k_height[o->class_id - 1],
              &fc2, &upc2, &left2);
    to_pixel(cfg, fc2, upc2, left2, &u2, &v2);
    v_top = v2 < v_top ? v2 : v_top;
  }
  const int32_t xmin = round_px(u_left + px_noise);
  const int32_t xmax = round_px(u_right + px_noise);
  const int32_t ymin = round_px(v_top - px_noise);
  const int32_t ymax = round_px(v_bottom + px_noise);
  if (g_outside || xmin < 0 || ymin < 0 || xmax > (int32_t)cfg->camera.width_px - 1 ||
      ymax > (int32_t)cfg->camera.height_px - 1) {
    return 0;
  }
  box->class_id = o->class_id;
  box->score = 200u;
  box->xmin = (uint16_t)xmin;
  box->xmax = (uint16_t)xmax;
  box->ymin = (uint16_t)ymin;
  box->ymax = (uint16_t)ymax;
  return 1;
}

static target_map_pose_t mk_pose(uint32_t t, float x, float y, float z, float yaw) {
  target_map_pose_t p;
  memset(&p, 0, sizeof(p));
  p.time_ms = t;
  p.x = x;
  p.y = y;
  p.z = z;
  p.yaw_deg = yaw;
  return p;
}

static void push(target_map_t *tm, uint32_t t, float x, float y, float z, float yaw,
                 uint16_t front_mm) {
  explore_state_t s = {x, y, z, yaw, 0.0f, 0.0f};
  explore_tof_reading_t front = {front_mm, 0u, 0u};
  UT_EQ(target_map_push_pose(tm, t, &s, front_mm != 0u ? &front : NULL), SCOUT_OK);
}

static target_map_t g_tm;  // static: the map is larger than the M4's default test stack likes

static void init_map(void) {
  target_map_config_t cfg;
  target_map_config_default(&cfg);
  UT_EQ(target_map_init(&g_tm, &cfg), SCOUT_OK);
}

/* --- single estimates --- */

static void check_fix(const target_map_pose_t *p, const object_t *o, float tol) {
  link_box_t box;
  if (!UT_CHECK(project(&g_tm.cfg, p, o, 0.0f, &box))) {
    return;
  }
  target_map_fix_t fix;
  UT_EQ(target_map_estimate(&g_tm, &box, p, &fix), SCOUT_OK);
  const float err = dist2d(fix.x, fix.y, o->x, o->y);
  UT_CHECK(err < tol);
  UT_CHECK((fix.sources & TARGET_MAP_SRC_FLOOR) != 0u);
  ut_print("    fix at ");
  ut_print_f(fix.range_m, 3);
  ut_print(" m, bearing ");
  ut_print_f(fix.bearing_deg, 2);
  ut_print(" deg: error ");
  ut_print_f(err, 4);
  ut_print(" m\n");
}

static void test_tm_floor_estimate(void) {
  init_map();
  const target_map_pose_t p1 = mk_pose(0u, 0.5f, 0.2f, 0.5f, 10.0f);
  const object_t bottle_ahead = {1u, 2.0f, 0.5f};
  const object_t bottle_left = {1u, 1.4f, 1.0f};
  const object_t can_right = {2u, 1.6f, -0.4f};
  const object_t can_far = {2u, 3.3f, 0.9f};
  check_fix(&p1, &bottle_ahead, 0.05f);
  check_fix(&p1, &bottle_left, 0.05f);
  check_fix(&p1, &can_right, 0.05f);
  check_fix(&p1, &can_far, 0.08f);
  // Another pose: facing -x, lower, across the +/-180 deg yaw.
  const target_map_pose_t p2 = mk_pose(0u, 4.0f, 3.0f, 0.3f, 178.0f);
  const object_t bottle_behind = {1u, 2.7f, 3.2f};
  check_fix(&p2, &bottle_behind, 0.05f);

  // The floor source alone is good to about one pixel; the size source to the size spread.
  link_box_t box;
  target_map_fix_t fix;
  UT_CHECK(project(&g_tm.cfg, &p1, &bottle_ahead, 0.0f, &box));
  UT_EQ(target_map_estimate(&g_tm, &box, &p1, &fix), SCOUT_OK);
  const float camx = 0.5f + 0.03f * angle_cos_deg(10.0f);
  const float camy = 0.2f + 0.03f * angle_sin_deg(10.0f);
  const float near = dist2d(2.0f, 0.5f, camx, camy) - 0.035f;
  UT_NEAR(fix.range_floor_m, near, 0.03f);
  UT_NEAR(fix.range_size_m, near, 0.1f * near);
  UT_EQ(fix.sources, TARGET_MAP_SRC_FLOOR | TARGET_MAP_SRC_SIZE);
  UT_NEAR(fix.range_m, near, 0.03f);

  // A camera pitched down 10 deg: the floor ray still lands on the object.
  target_map_config_t cfg;
  target_map_config_default(&cfg);
  cfg.camera.pitch_deg = -10.0f;
  UT_EQ(target_map_init(&g_tm, &cfg), SCOUT_OK);
  UT_CHECK(project(&g_tm.cfg, &p1, &bottle_ahead, 0.0f, &box));
  UT_EQ(target_map_estimate(&g_tm, &box, &p1, &fix), SCOUT_OK);
  UT_NEAR(fix.range_floor_m, near, 0.03f);
  UT_CHECK(dist2d(fix.x, fix.y, 2.0f, 0.5f) < 0.06f);

  // Too low for the floor method (5 cm minimum): only the size source is left.
  init_map();
  const target_map_pose_t low = mk_pose(0u, 0.0f, 0.0f, 0.02f, 0.0f);
  const object_t can = {2u, 1.0f, 0.0f};
  UT_CHECK(project(&g_tm.cfg, &low, &can, 0.0f, &box));
  UT_EQ(target_map_estimate(&g_tm, &box, &low, &fix), SCOUT_OK);
  UT_EQ(fix.sources, TARGET_MAP_SRC_SIZE);
  UT_CHECK(dist2d(fix.x, fix.y, 1.0f, 0.0f) < 0.1f);
}

static void test_tm_tof(void) {
  init_map();
  // Low enough for the front cone to reach a bottle 1 m ahead (it spans +/-13.5 deg).
  target_map_pose_t p = mk_pose(0u, 0.0f, 0.0f, 0.3f, 0.0f);
  const object_t bottle = {1u, 1.1f, 0.0f};
  link_box_t box;
  UT_CHECK(project(&g_tm.cfg, &p, &bottle, 0.0f, &box));
  const float sensor_range = 1.1f - 0.035f - 0.02f;
  p.front_mm = (uint16_t)round_px(sensor_range * 1000.0f);
  target_map_fix_t fix;
  UT_EQ(target_map_estimate(&g_tm, &box, &p, &fix), SCOUT_OK);
  UT_EQ(fix.sources, TARGET_MAP_SRC_FLOOR | TARGET_MAP_SRC_SIZE | TARGET_MAP_SRC_TOF);
  UT_NEAR(fix.range_tof_m, 1.1f - 0.035f - 0.03f, 0.002f);
  UT_NEAR(fix.x, 1.1f, 0.02f);
  UT_NEAR(fix.y, 0.0f, 0.02f);
  // A much closer echo is something else (a wall, another object): not used.
  p.front_mm = 500u;
  UT_EQ(target_map_estimate(&g_tm, &box, &p, &fix), SCOUT_OK);
  UT_EQ(fix.sources & TARGET_MAP_SRC_TOF, 0u);
  // Outside the cone sideways: not used.
  const object_t aside = {1u, 1.0f, 0.5f};
  p.front_mm = 1080u;
  UT_CHECK(project(&g_tm.cfg, &p, &aside, 0.0f, &box));
  UT_EQ(target_map_estimate(&g_tm, &box, &p, &fix), SCOUT_OK);
  UT_EQ(fix.sources & TARGET_MAP_SRC_TOF, 0u);
  // Flying at 1 m the cone passes above a 0.25 m bottle 2 m away: not used.
  target_map_pose_t high = mk_pose(0u, 0.0f, 0.0f, 1.0f, 0.0f);
  const object_t far_bottle = {1u, 2.0f, 0.0f};
  high.front_mm = 1945u;
  UT_CHECK(project(&g_tm.cfg, &high, &far_bottle, 0.0f, &box));
  UT_EQ(target_map_estimate(&g_tm, &box, &high, &fix), SCOUT_OK);
  UT_EQ(fix.sources & TARGET_MAP_SRC_TOF, 0u);

  // Through add_box: the front reading comes from the pose history at capture time.
  init_map();
  push(&g_tm, 1000u, 0.0f, 0.0f, 0.3f, 0.0f, (uint16_t)round_px(sensor_range * 1000.0f));
  push(&g_tm, 1040u, 0.0f, 0.0f, 0.3f, 0.0f, 0u);
  UT_CHECK(project(&g_tm.cfg, &p, &bottle, 0.0f, &box));
  UT_EQ(target_map_add_box(&g_tm, &box, 1010u), SCOUT_OK);
  UT_EQ(g_tm.counters.tof_used, 1);
  UT_EQ(target_map_add_box(&g_tm, &box, 1040u), SCOUT_OK);
  UT_EQ(g_tm.counters.tof_used, 1);
}

/* --- merging --- */

static void test_tm_merge(void) {
  init_map();
  const object_t a = {1u, 2.0f, 1.0f};
  const object_t b = {1u, 2.0f, 2.2f};  // same class, 1.2 m away
  const object_t c = {2u, 2.1f, 1.1f};  // other class, 0.14 m from a
  rng_t rng;
  rng_seed(&rng, 7u);
  uint32_t t = 0u;
  for (int i = 0; i < 20; ++i) {
    const float yaw = -20.0f + 4.0f * (float)i;
    push(&g_tm, t, 0.2f + 0.02f * (float)i, 1.5f, 0.5f, yaw, 0u);
    const target_map_pose_t *p = &g_tm.latest;
    const object_t *objs[3] = {&a, &b, &c};
    for (int k = 0; k < 3; ++k) {
      link_box_t box;
      if (project(&g_tm.cfg, p, objs[k], rng_uniform_range(&rng, -1.0f, 1.0f), &box)) {
        UT_EQ(target_map_add_box(&g_tm, &box, t), SCOUT_OK);
      }
    }
    t += 40u;
  }
  UT_EQ(target_map_count(&g_tm), 3);
  UT_EQ(g_tm.counters.created, 3);
  uint32_t total = 0u;
  const object_t *objs[3] = {&a, &b, &c};
  for (uint32_t i = 0; i < target_map_count(&g_tm); ++i) {
    const target_map_target_t *tg = target_map_get(&g_tm, i);
    total += tg->sightings;
    UT_CHECK(tg->sightings >= 5u);
    float best = 1e9f;
    for (int k = 0; k < 3; ++k) {
      if (objs[k]->class_id == tg->class_id) {
        const float d = dist2d(tg->x, tg->y, objs[k]->x, objs[k]->y);
        best = d < best ? d : best;
      }
    }
    UT_CHECK(best < 0.05f);
    UT_CHECK(tg->var_m2 > 0.0f && tg->var_m2 < 0.01f);
    UT_EQ(tg->first_seen_ms <= tg->last_seen_ms, 1);
    ut_print("    target class ");
    ut_print_u64(tg->class_id);
    ut_print(" sightings ");
    ut_print_u64(tg->sightings);
    ut_print(" error ");
    ut_print_f(best, 4);
    ut_print(" m\n");
  }
  UT_EQ(total, g_tm.counters.created + g_tm.counters.merged);
  UT_CHECK(target_map_get(&g_tm, 3u) == NULL);
}

/* --- pose history and the GAP8 clock --- */

static void test_tm_pose_history(void) {
  init_map();
  target_map_pose_t p;
  UT_EQ(target_map_pose_at(&g_tm, 0u, &p), SCOUT_ERR_EMPTY);
  // 50 Hz steps; the ring keeps one pose per 40 ms (interval 30 ms), 64 of them.
  for (uint32_t t = 0u; t <= 4000u; t += 20u) {
    push(&g_tm, t, 0.001f * (float)t, 0.0f, 0.5f, angle_wrap_deg(0.09f * (float)t), 0u);
  }
  UT_EQ(g_tm.pose_count, TARGET_MAP_POSES);
  UT_EQ(target_map_pose_at(&g_tm, 3000u, &p), SCOUT_OK);
  UT_NEAR(p.x, 3.0f, 1e-4f);
  UT_EQ(target_map_pose_at(&g_tm, 3010u, &p), SCOUT_OK);  // between two stored poses
  UT_NEAR(p.x, 3.01f, 1e-4f);
  UT_NEAR(angle_diff_deg(p.yaw_deg, 270.9f), 0.0f, 0.01f);
  UT_EQ(target_map_pose_at(&g_tm, 4000u, &p), SCOUT_OK);  // the latest
  UT_NEAR(p.x, 4.0f, 1e-4f);
  UT_EQ(target_map_pose_at(&g_tm, 4060u, &p), SCOUT_OK);  // just ahead: the latest
  UT_EQ(target_map_pose_at(&g_tm, 4061u, &p), SCOUT_ERR_EMPTY);
  UT_EQ(target_map_pose_at(&g_tm, 1000u, &p), SCOUT_ERR_EMPTY);  // older than the ring
  // Yaw interpolates along the short arc across +/-180.
  init_map();
  push(&g_tm, 0u, 0.0f, 0.0f, 0.5f, 170.0f, 0u);
  push(&g_tm, 100u, 0.0f, 0.0f, 0.5f, -170.0f, 0u);
  UT_EQ(target_map_pose_at(&g_tm, 50u, &p), SCOUT_OK);
  UT_NEAR(absf(p.yaw_deg), 180.0f, 0.01f);
  // A gap longer than pose_max_gap_ms is not bridged.
  push(&g_tm, 400u, 1.0f, 0.0f, 0.5f, 0.0f, 0u);
  UT_EQ(target_map_pose_at(&g_tm, 200u, &p), SCOUT_ERR_EMPTY);
  // The clock going backwards restarts the history.
  push(&g_tm, 300u, 2.0f, 0.0f, 0.5f, 0.0f, 0u);
  UT_EQ(g_tm.pose_count, 1);
  UT_EQ(target_map_pose_at(&g_tm, 300u, &p), SCOUT_OK);
  UT_NEAR(p.x, 2.0f, 1e-6f);
  // The 49-day wrap of the ms clock is not a step back.
  init_map();
  push(&g_tm, 0xFFFFFFF0u, 0.0f, 0.0f, 0.5f, 0.0f, 0u);
  push(&g_tm, 0x00000020u, 1.0f, 0.0f, 0.5f, 0.0f, 0u);
  UT_EQ(target_map_pose_at(&g_tm, 0x00000000u, &p), SCOUT_OK);
  UT_NEAR(p.x, 1.0f / 3.0f, 1e-4f);
}

static void test_tm_clock(void) {
  init_map();
  uint32_t m = 0u;
  UT_EQ(target_map_clock_map(&g_tm, 100u, &m), SCOUT_ERR_EMPTY);
  // STM32 = GAP8 + 3000; transport 2..9 ms, detections carry ~650 ms of inference.
  target_map_clock_sample(&g_tm, 1000u, 4650u);  // a detection first
  UT_EQ(g_tm.clock.offset_ms, 3650u);
  target_map_clock_sample(&g_tm, 1100u, 4109u);  // heartbeats
  target_map_clock_sample(&g_tm, 1600u, 4602u);
  target_map_clock_sample(&g_tm, 2100u, 5105u);
  UT_EQ(g_tm.clock.offset_ms, 3002u);
  UT_EQ(target_map_clock_map(&g_tm, 200u, &m), SCOUT_OK);
  UT_EQ(m, 3202u);
  // A drifting GAP8 clock: the minimum over the last two windows follows it.
  for (uint32_t k = 0u; k < 30u; ++k) {
    const uint32_t gap8 = 3000u + 1000u * k;
    target_map_clock_sample(&g_tm, gap8, gap8 + 3010u + 2u);  // offset now 3010
  }
  UT_EQ(g_tm.clock.offset_ms, 3012u);
  // A negative offset (the GAP8 booted first) works modulo 2^32.
  target_map_clock_reset(&g_tm);
  UT_EQ(g_tm.clock.resets, 1);
  target_map_clock_sample(&g_tm, 50000u, 20003u);
  UT_EQ(target_map_clock_map(&g_tm, 50100u, &m), SCOUT_OK);
  UT_EQ(m, 20103u);
}

// The same detection placed with the pose at capture time, not at arrival: the drone turns
// 90 deg/s and moves while the GAP8 runs its ~650 ms inference.
static void test_tm_capture_time(void) {
  init_map();
  target_link_t tl;
  target_link_init(&tl);
  const uint32_t offset = 3000u;  // STM32 = GAP8 + 3000
  const object_t o = {1u, 1.5f, 0.6f};
  link_detections_t det;
  memset(&det, 0, sizeof(det));
  det.frame_id = 1u;
  det.timestamp_ms = 300u;  // GAP8 clock
  det.count = 1u;
  for (uint32_t t = 3000u; t <= 4000u; t += 20u) {
    const float yaw = 0.09f * (float)(t - 3000u);  // 0 -> 90 deg
    push(&g_tm, t, 0.0005f * (float)(t - 3000u), 0.0f, 0.5f, yaw, 0u);
    if (t == 3100u) {
      link_status_t hb;
      memset(&hb, 0, sizeof(hb));
      hb.state = LINK_DETECTOR_RUNNING;
      hb.uptime_ms = 100u;
      link_packet_t pkt;
      UT_EQ(link_status_encode(&hb, &pkt), SCOUT_OK);
      UT_EQ(target_link_packet(&tl, &g_tm, &pkt, t + 2u), SCOUT_OK);  // 2 ms transport
    }
    if (t == offset + det.timestamp_ms) {
      UT_CHECK(project(&g_tm.cfg, &g_tm.latest, &o, 0.0f, &det.boxes[0]));
    }
  }
  link_packet_t pkt;
  UT_EQ(link_detections_encode(&det, &pkt), SCOUT_OK);
  UT_EQ(target_link_packet(&tl, &g_tm, &pkt, 3950u), SCOUT_OK);
  UT_EQ(tl.counters.detections, 1);
  UT_EQ(tl.counters.statuses, 1);
  UT_EQ(g_tm.clock.offset_ms, 3002u);
  UT_EQ(target_map_count(&g_tm), 1);
  const target_map_target_t *tg = target_map_get(&g_tm, 0u);
  UT_CHECK(tg != NULL && dist2d(tg->x, tg->y, o.x, o.y) < 0.05f);
  UT_EQ(tg != NULL ? tg->last_seen_ms : 0u, 3302u);
  // Placed with the arrival-time pose (yaw 85.5 deg) the same box lands far from the object.
  target_map_pose_t at_arrival;
  UT_EQ(target_map_pose_at(&g_tm, 3950u, &at_arrival), SCOUT_OK);
  target_map_fix_t wrong;
  UT_EQ(target_map_estimate(&g_tm, &det.boxes[0], &at_arrival, &wrong), SCOUT_OK);
  UT_CHECK(dist2d(wrong.x, wrong.y, o.x, o.y) > 1.0f);
  // A GAP8 reboot (uptime going back) forgets the offset and starts again.
  link_status_t hb;
  memset(&hb, 0, sizeof(hb));
  hb.uptime_ms = 10u;
  UT_EQ(link_status_encode(&hb, &pkt), SCOUT_OK);
  UT_EQ(target_link_packet(&tl, &g_tm, &pkt, 3990u), SCOUT_OK);
  UT_EQ(tl.counters.gap8_reboots, 1);
  UT_EQ(g_tm.clock.resets, 1);
  UT_EQ(g_tm.clock.offset_ms, 3980u);
}

// The GAP8 is stale without a heartbeat for TARGET_LINK_STALE_MS, fresh again with the next.
static void test_tm_gap8_stale(void) {
  init_map();
  target_link_t tl;
  target_link_init(&tl);
  UT_CHECK(target_link_gap8_stale(NULL, 0u));
  UT_CHECK(target_link_gap8_stale(&tl, 0u));  // never heard of
  link_status_t hb;
  memset(&hb, 0, sizeof(hb));
  hb.state = LINK_DETECTOR_RUNNING;
  hb.uptime_ms = 500u;
  link_packet_t pkt;
  UT_EQ(link_status_encode(&hb, &pkt), SCOUT_OK);
  UT_EQ(target_link_packet(&tl, &g_tm, &pkt, 1000u), SCOUT_OK);
  UT_CHECK(!target_link_gap8_stale(&tl, 1000u));
  UT_CHECK(!target_link_gap8_stale(&tl, 999u));  // a caller's clock behind the arrival
  UT_CHECK(!target_link_gap8_stale(&tl, 1000u + TARGET_LINK_STALE_MS));
  UT_CHECK(target_link_gap8_stale(&tl, 1001u + TARGET_LINK_STALE_MS));
  // A detection is not a heartbeat: it does not make the GAP8 fresh.
  link_detections_t det;
  memset(&det, 0, sizeof(det));
  det.timestamp_ms = 4000u;
  UT_EQ(link_detections_encode(&det, &pkt), SCOUT_OK);
  UT_EQ(target_link_packet(&tl, &g_tm, &pkt, 4500u), SCOUT_OK);
  UT_CHECK(target_link_gap8_stale(&tl, 4500u));
  hb.uptime_ms = 4100u;
  UT_EQ(link_status_encode(&hb, &pkt), SCOUT_OK);
  UT_EQ(target_link_packet(&tl, &g_tm, &pkt, 4600u), SCOUT_OK);
  UT_CHECK(!target_link_gap8_stale(&tl, 4600u));
  // Across the wrap of the 32-bit ms clock.
  hb.uptime_ms = 4200u;
  UT_EQ(link_status_encode(&hb, &pkt), SCOUT_OK);
  UT_EQ(target_link_packet(&tl, &g_tm, &pkt, 0xFFFFFF00u), SCOUT_OK);
  UT_CHECK(!target_link_gap8_stale(&tl, 0x00000100u));
  UT_CHECK(target_link_gap8_stale(&tl, 0xFFFFFF00u + TARGET_LINK_STALE_MS + 1u));
}

/* --- link bytes --- */

#define STREAM_FRAMES 16
static uint8_t g_stream[STREAM_FRAMES * LINK_FRAME_MAX];
static size_t g_frame_at[STREAM_FRAMES + 1];

// Heartbeat, detection, heartbeat, ... of one bottle seen from a still drone.
static size_t build_stream(const object_t *o) {
  size_t n = 0u;
  for (int i = 0; i < STREAM_FRAMES; ++i) {
    link_packet_t pkt;
    g_frame_at[i] = n;
    if (i % 2 == 0) {
      link_status_t hb;
      memset(&hb, 0, sizeof(hb));
      hb.state = LINK_DETECTOR_RUNNING;
      hb.uptime_ms = (uint32_t)(100 * i);
      UT_EQ(link_status_encode(&hb, &pkt), SCOUT_OK);
    } else {
      link_detections_t det;
      memset(&det, 0, sizeof(det));
      det.frame_id = (uint32_t)i;
      det.timestamp_ms = (uint32_t)(100 * i);
      det.count = 1u;
      UT_CHECK(project(&g_tm.cfg, &g_tm.latest, o, 0.0f, &det.boxes[0]));
      UT_EQ(link_detections_encode(&det, &pkt), SCOUT_OK);
    }
    size_t w = 0u;
    UT_EQ(link_frame_encode(&pkt, g_stream + n, sizeof(g_stream) - n, &w), SCOUT_OK);
    n += w;
  }
  g_frame_at[STREAM_FRAMES] = n;
  return n;
}

static void still_drone(void) {
  init_map();
  for (uint32_t t = 0u; t <= 2000u; t += 20u) {
    push(&g_tm, t, 0.0f, 0.0f, 0.5f, 0.0f, 0u);
  }
}

static void test_tm_link_bytes(void) {
  const object_t o = {1u, 1.2f, 0.3f};
  target_link_t tl;
  // Clean stream, fed in uneven chunks: every frame decodes, one target.
  still_drone();
  size_t n = build_stream(&o);
  target_link_init(&tl);
  uint32_t frames = 0u;
  for (size_t at = 0u; at < n; at += 7u) {
    frames += target_link_feed(&tl, &g_tm, g_stream + at, n - at < 7u ? n - at : 7u, 1700u);
  }
  UT_EQ(frames, STREAM_FRAMES);
  UT_EQ(tl.decoder.stats.frames_ok, STREAM_FRAMES);
  UT_EQ(tl.counters.detections, STREAM_FRAMES / 2);
  UT_EQ(tl.counters.statuses, STREAM_FRAMES / 2);
  UT_EQ(target_map_count(&g_tm), 1);
  UT_EQ(target_map_get(&g_tm, 0u)->sightings, STREAM_FRAMES / 2);

  // One data byte flipped in every third frame: exactly those are dropped as bad checksums.
  still_drone();
  n = build_stream(&o);
  uint32_t corrupted = 0u;
  uint32_t lost_detections = 0u;
  for (int i = 0; i < STREAM_FRAMES; i += 3) {
    const size_t len = g_frame_at[i + 1] - g_frame_at[i];
    g_stream[g_frame_at[i] + 4u + (size_t)i % (len - 5u)] ^= 0x5Au;
    ++corrupted;
    lost_detections += (uint32_t)(i % 2);
  }
  target_link_init(&tl);
  UT_EQ(target_link_feed(&tl, &g_tm, g_stream, n, 1700u), STREAM_FRAMES - corrupted);
  UT_EQ(tl.decoder.stats.bad_checksum, corrupted);
  UT_EQ(tl.counters.detections, STREAM_FRAMES / 2 - lost_detections);
  UT_EQ(target_map_count(&g_tm), 1);

  // Random single-byte corruptions anywhere (start bytes and lengths too), seeded: whatever
  // is lost, nothing wrong gets through and every damaged frame is counted somewhere.
  rng_t rng;
  rng_seed(&rng, 11u);
  for (int round = 0; round < 20; ++round) {
    still_drone();
    n = build_stream(&o);
    uint32_t hit = 0u;
    for (int i = 0; i < STREAM_FRAMES; ++i) {
      if (rng_uniform_int(&rng, 0, 1) == 1) {
        const int32_t len = (int32_t)(g_frame_at[i + 1] - g_frame_at[i]);
        const size_t at = g_frame_at[i] + (size_t)rng_uniform_int(&rng, 0, len - 1);
        g_stream[at] ^= (uint8_t)rng_uniform_int(&rng, 1, 255);
        ++hit;
      }
    }
    target_link_init(&tl);
    const uint32_t ok = target_link_feed(&tl, &g_tm, g_stream, n, 1700u);
    const link_decoder_stats_t *s = &tl.decoder.stats;
    UT_CHECK(ok <= STREAM_FRAMES - hit);
    UT_CHECK(hit == 0u || s->bad_checksum + s->bad_length + s->bad_header + s->garbage_bytes > 0u);
    UT_CHECK(target_map_count(&g_tm) <= 1u);
    if (target_map_count(&g_tm) == 1u) {
      const target_map_target_t *tg = target_map_get(&g_tm, 0u);
      UT_CHECK(dist2d(tg->x, tg->y, o.x, o.y) < 0.05f);
    }
  }
}

/* --- hostile input --- */

static float g_bad[4];  // NaN, +inf, -inf, FLT_MAX

static void make_bad_floats(void) {
  const uint32_t bits[4] = {0x7FC00000u, 0x7F800000u, 0xFF800000u, 0x7F7FFFFFu};
  memcpy(g_bad, bits, sizeof(g_bad));
}

static void test_tm_hostile_pose(void) {
  init_map();
  make_bad_floats();
  const float *bad = g_bad;
  for (int i = 0; i < 4; ++i) {
    explore_state_t s = {0.0f, 0.0f, 0.5f, 0.0f, 0.0f, 0.0f};
    s.x = bad[i];
    UT_EQ(target_map_push_pose(&g_tm, 0u, &s, NULL), SCOUT_ERR_ARG);
    s.x = 0.0f;
    s.yaw_deg = bad[i];
    UT_EQ(target_map_push_pose(&g_tm, 0u, &s, NULL), i == 3 ? SCOUT_OK : SCOUT_ERR_ARG);
    s.yaw_deg = 0.0f;
    s.z = bad[i];
    UT_EQ(target_map_push_pose(&g_tm, 0u, &s, NULL), SCOUT_ERR_ARG);
  }
  UT_EQ(target_map_push_pose(&g_tm, 0u, NULL, NULL), SCOUT_ERR_ARG);
  UT_EQ(g_tm.counters.bad_pose, 12);
  UT_EQ(target_map_push_pose(NULL, 0u, NULL, NULL), SCOUT_ERR_ARG);
  // Front readings that are not usable are not stored.
  init_map();
  explore_state_t s = {0.0f, 0.0f, 0.3f, 0.0f, 0.0f, 0.0f};
  const explore_tof_reading_t fronts[4] = {
      {1000u, 1u, 0u}, {32767u, 0u, 0u}, {1000u, 0u, 500u}, {1000u, 0u, 20u}};
  const uint16_t stored[4] = {0u, 0u, 0u, 1000u};
  for (int i = 0; i < 4; ++i) {
    UT_EQ(target_map_push_pose(&g_tm, (uint32_t)(100 * i), &s, &fronts[i]), SCOUT_OK);
    UT_EQ(g_tm.latest.front_mm, stored[i]);
  }
}

static const link_box_t k_ok_box = {1u, 200u, 150u, 100u, 170u, 160u};

static void test_tm_hostile_box(void) {
  init_map();
  push(&g_tm, 0u, 0.0f, 0.0f, 0.5f, 0.0f, 0u);
  link_box_t boxes[7] = {
      {0u, 200u, 100u, 100u, 120u, 150u},  // class 0 (background)
      {3u, 200u, 100u, 100u, 120u, 150u},  // class 3
      {1u, 200u, 100u, 100u, 321u, 150u},  // beyond the right edge
      {1u, 200u, 100u, 100u, 120u, 241u},  // beyond the bottom
      {1u, 200u, 120u, 100u, 100u, 150u},  // xmin > xmax
      {1u, 200u, 100u, 100u, 100u, 150u},  // zero width
      {1u, 200u, 4095u, 4095u, 4095u, 4095u},
  };
  for (int i = 0; i < 7; ++i) {
    UT_EQ(target_map_add_box(&g_tm, &boxes[i], 0u), SCOUT_ERR_ARG);
  }
  UT_EQ(target_map_add_box(&g_tm, NULL, 0u), SCOUT_ERR_ARG);
  UT_EQ(g_tm.counters.bad_box, 8);
  UT_EQ(target_map_add_box(NULL, &boxes[0], 0u), SCOUT_ERR_ARG);
  // Above the horizon and clipped at the top: no range source.
  const link_box_t sky = {1u, 200u, 150u, 0u, 170u, 100u};
  UT_EQ(target_map_add_box(&g_tm, &sky, 0u), SCOUT_ERR_RANGE);
  UT_EQ(g_tm.counters.no_range, 1);
  // Just below the horizon: a floor point far beyond max_range_m.
  const link_box_t far = {1u, 200u, 150u, 118u, 170u, 121u};
  UT_EQ(target_map_add_box(&g_tm, &far, 0u), SCOUT_ERR_RANGE);
  UT_EQ(g_tm.counters.no_range, 2);
  // No pose at that time.
  const link_box_t ok = k_ok_box;
  UT_EQ(target_map_add_box(&g_tm, &ok, 5000u), SCOUT_ERR_EMPTY);
  UT_EQ(g_tm.counters.no_pose, 1);
  UT_EQ(target_map_add_box(&g_tm, &ok, 0u), SCOUT_OK);
  // Below the score threshold.
  g_tm.cfg.min_score = 201u;
  UT_EQ(target_map_add_box(&g_tm, &ok, 0u), SCOUT_ERR_EMPTY);
  UT_EQ(g_tm.counters.low_score, 1);
  UT_EQ(target_map_count(&g_tm), 1);
  UT_EQ(target_map_add_detections(&g_tm, NULL, 0u), 0);
  UT_EQ(target_map_count(NULL), 0);
  UT_CHECK(target_map_get(NULL, 0u) == NULL);
}

static void test_tm_hostile_config(void) {
  make_bad_floats();
  // Configuration: each bad field is named; a bad config leaves a usable map with the defaults.
  target_map_config_t cfg;
  target_map_config_default(&cfg);
  const char *field = NULL;
  UT_EQ(target_map_config_check(&cfg, &field), SCOUT_OK);
  UT_CHECK(field == NULL);
  cfg.camera.hfov_deg = g_bad[0];
  UT_EQ(target_map_config_check(&cfg, &field), SCOUT_ERR_ARG);
  UT_CHECK(field != NULL && strcmp(field, "camera.hfov_deg") == 0);
  target_map_config_default(&cfg);
  cfg.object_height_m[1] = -0.1f;
  UT_EQ(target_map_config_check(&cfg, &field), SCOUT_ERR_ARG);
  UT_CHECK(field != NULL && strcmp(field, "object_height_m[1]") == 0);
  target_map_config_default(&cfg);
  cfg.camera.width_px = 0u;
  UT_EQ(target_map_init(&g_tm, &cfg), SCOUT_ERR_ARG);
  UT_EQ(g_tm.cfg.camera.width_px, 320);
  UT_EQ(target_map_config_check(NULL, &field), SCOUT_ERR_ARG);
  UT_EQ(target_map_init(NULL, &cfg), SCOUT_ERR_ARG);
}

static void test_tm_hostile_packets(void) {
  // Packets that are not ours, or malformed messages: counted, nothing added.
  init_map();
  push(&g_tm, 0u, 0.0f, 0.0f, 0.5f, 0.0f, 0u);
  target_link_t tl;
  target_link_init(&tl);
  link_packet_t pkt;
  link_command_t cmd = {LINK_CMD_START, 0u};
  UT_EQ(link_command_encode(&cmd, &pkt), SCOUT_OK);
  UT_EQ(target_link_packet(&tl, &g_tm, &pkt, 0u), SCOUT_ERR_UNSUPPORTED);
  link_detections_t det;
  memset(&det, 0, sizeof(det));
  det.count = 1u;
  det.boxes[0] = k_ok_box;
  UT_EQ(link_detections_encode(&det, &pkt), SCOUT_OK);
  pkt.route.function = LINK_FUNC_CONSOLE;
  UT_EQ(target_link_packet(&tl, &g_tm, &pkt, 0u), SCOUT_ERR_UNSUPPORTED);
  pkt.route.function = LINK_FUNC_APP;
  pkt.length = (uint8_t)(pkt.length - 1u);
  UT_EQ(target_link_packet(&tl, &g_tm, &pkt, 0u), SCOUT_ERR_FORMAT);
  pkt.length = (uint8_t)(pkt.length + 1u);
  pkt.data[10] = 7u;  // class 7
  UT_EQ(target_link_packet(&tl, &g_tm, &pkt, 0u), SCOUT_ERR_RANGE);
  pkt.route.version = 1u;
  UT_EQ(target_link_packet(&tl, &g_tm, &pkt, 0u), SCOUT_ERR_VERSION);
  pkt.length = 0u;
  UT_EQ(target_link_packet(&tl, &g_tm, &pkt, 0u), SCOUT_ERR_UNSUPPORTED);
  UT_EQ(target_link_packet(&tl, &g_tm, NULL, 0u), SCOUT_ERR_ARG);
  UT_EQ(target_link_packet(&tl, NULL, &pkt, 0u), SCOUT_ERR_ARG);
  UT_EQ(target_link_packet(NULL, &g_tm, &pkt, 0u), SCOUT_ERR_ARG);
  UT_EQ(tl.counters.packets, 8);
  UT_EQ(tl.counters.decode_errors, 3);
  UT_EQ(tl.counters.ignored, 5);
  UT_EQ(target_map_count(&g_tm), 0);
  UT_EQ(target_link_feed(&tl, &g_tm, NULL, 5u, 0u), 0);
}

/* --- the full map --- */

static void test_tm_full(void) {
  init_map();
  push(&g_tm, 0u, 0.0f, 0.0f, 0.5f, 0.0f, 0u);
  // 13 objects in two rows in front of the drone, classes alternating (objects of one class
  // at least 0.6 m apart); 12 fit.
  object_t objs[TARGET_MAP_MAX_TARGETS + 1u];
  for (uint32_t i = 0; i <= TARGET_MAP_MAX_TARGETS; ++i) {
    objs[i].class_id = (uint8_t)(1u + i % 2u);
    objs[i].x = i < 7u ? 1.3f : 2.2f;
    objs[i].y = i < 7u ? -0.9f + 0.3f * (float)i : -1.25f + 0.5f * (float)(i - 7u);
  }
  for (uint32_t i = 0; i <= TARGET_MAP_MAX_TARGETS; ++i) {
    link_box_t box;
    UT_CHECK(project(&g_tm.cfg, &g_tm.latest, &objs[i], 0.0f, &box));
    UT_EQ(target_map_add_box(&g_tm, &box, 0u),
          i < TARGET_MAP_MAX_TARGETS ? SCOUT_OK : SCOUT_ERR_FULL);
  }
  UT_EQ(target_map_count(&g_tm), TARGET_MAP_MAX_TARGETS);
  UT_EQ(g_tm.counters.map_full, 1);
  // A known object still merges when the map is full.
  link_box_t box;
  UT_CHECK(project(&g_tm.cfg, &g_tm.latest, &objs[3], 0.0f, &box));
  UT_EQ(target_map_add_box(&g_tm, &box, 0u), SCOUT_OK);
  UT_EQ(target_map_get(&g_tm, 3u)->sightings, 2);
  UT_EQ(g_tm.counters.map_full, 1);
}

static const ut_case_t k_cases[] = {
    UT_CASE(test_tm_floor_estimate),  UT_CASE(test_tm_tof),
    UT_CASE(test_tm_merge),           UT_CASE(test_tm_pose_history),
    UT_CASE(test_tm_clock),           UT_CASE(test_tm_capture_time),
    UT_CASE(test_tm_link_bytes),      UT_CASE(test_tm_hostile_pose),
    UT_CASE(test_tm_hostile_box),     UT_CASE(test_tm_hostile_config),
    UT_CASE(test_tm_hostile_packets), UT_CASE(test_tm_full),
    UT_CASE(test_tm_gap8_stale),
};

int main(void) {
  return ut_run("explore_target_map", k_cases, UT_COUNT(k_cases));
}

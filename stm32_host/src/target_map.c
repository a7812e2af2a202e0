#include "explore/target_map.h"

#include <stddef.h>
#include <string.h>

#include "scout/angle.h"

// A ray this close to horizontal (or above it) never meets the floor within any useful range.
#define FLOOR_MIN_DOWN 1e-3f
// Fewer pixels than this make the size method's relative error larger than the size spread.
#define SIZE_MIN_PX 4.0f
// Poses beyond these are a broken estimate, not a flight.
#define POSE_MAX_ABS_XY_M 1000.0f
#define POSE_MIN_Z_M (-10.0f)
#define POSE_MAX_Z_M 100.0f

void target_map_config_default(target_map_config_t *cfg) {
  if (cfg == NULL) {
    return;
  }
  memset(cfg, 0, sizeof(*cfg));
  cfg->camera.width_px = 320u;
  cfg->camera.height_px = 240u;
  cfg->camera.hfov_deg = 87.0f;
  cfg->camera.pitch_deg = 0.0f;
  cfg->camera.forward_m = 0.03f;
  cfg->camera.up_m = 0.0f;
  cfg->camera.k1 = -0.05f;
  cfg->camera.k2 = 0.0f;
  cfg->object_height_m[0] = 0.25f;
  cfg->object_height_m[1] = 0.12f;
  cfg->object_radius_m[0] = 0.035f;
  cfg->object_radius_m[1] = 0.033f;
  cfg->min_score = 0u;
  cfg->gate_m = 0.5f;
  cfg->max_range_m = 4.0f;
  cfg->min_height_m = 0.05f;
  cfg->pixel_sigma_px = 1.5f;
  cfg->size_sigma_rel = 0.1f;
  cfg->tof_cone_deg = 27.0f;
  cfg->tof_forward_m = 0.02f;
  cfg->tof_sigma_m = 0.03f;
  cfg->tof_agree_m = 0.15f;
  cfg->tof_max_age_ms = 100u;
  cfg->pose_interval_ms = 30u;
  cfg->pose_max_gap_ms = 250u;
  cfg->pose_max_ahead_ms = 60u;
  cfg->clock_window_ms = 10000u;
  cfg->process_var_m2 = 1e-4f;
}

typedef struct float_rule {
  const char *name;
  size_t offset;
  float lo, hi;  // inclusive; NaN fails every comparison
} float_rule_t;

#define RULE(field, lo, hi) \
  { #field, offsetof(target_map_config_t, field), lo, hi }

static const float_rule_t k_float_rules[] = {
    RULE(camera.hfov_deg, 10.0f, 170.0f),
    RULE(camera.pitch_deg, -45.0f, 45.0f),
    RULE(camera.forward_m, -1.0f, 1.0f),
    RULE(camera.up_m, -1.0f, 1.0f),
    RULE(camera.k1, -0.5f, 0.5f),
    RULE(camera.k2, -0.5f, 0.5f),
    RULE(object_height_m[0], 0.01f, 5.0f),
    RULE(object_height_m[1], 0.01f, 5.0f),
    RULE(object_radius_m[0], 0.0f, 1.0f),
    RULE(object_radius_m[1], 0.0f, 1.0f),
    RULE(gate_m, 0.01f, 10.0f),
    RULE(max_range_m, 0.1f, 20.0f),
    RULE(min_height_m, 0.0f, 5.0f),
    RULE(pixel_sigma_px, 0.01f, 50.0f),
    RULE(size_sigma_rel, 0.0f, 1.0f),
    RULE(tof_cone_deg, 0.0f, 90.0f),
    RULE(tof_forward_m, -1.0f, 1.0f),
    RULE(tof_sigma_m, 0.001f, 5.0f),
    RULE(tof_agree_m, 0.0f, 10.0f),
    RULE(process_var_m2, 0.0f, 10.0f),
};

static const char *check_ints(const target_map_config_t *cfg) {
  if (cfg->camera.width_px < 2u || cfg->camera.width_px > LINK_MAX_COORD + 1u) {
    return "camera.width_px";
  }
  if (cfg->camera.height_px < 2u || cfg->camera.height_px > LINK_MAX_COORD + 1u) {
    return "camera.height_px";
  }
  if (cfg->pose_interval_ms > 10000u) {
    return "pose_interval_ms";
  }
  if (cfg->pose_max_gap_ms == 0u || cfg->pose_max_gap_ms > 60000u) {
    return "pose_max_gap_ms";
  }
  if (cfg->pose_max_ahead_ms > 60000u) {
    return "pose_max_ahead_ms";
  }
  if (cfg->clock_window_ms == 0u || cfg->clock_window_ms > 3600000u) {
    return "clock_window_ms";
  }
  return NULL;
}

static float radial(const target_map_camera_t *cam, float r2) {
  return 1.0f + cam->k1 * r2 + cam->k2 * r2 * r2;
}

// Normalised distorted radius of the frame's left / right edge (the field of view spans the frame
// edge to edge, as in the simulator); not positive when k1, k2 fold the edge back.
static float edge_radius(const target_map_camera_t *cam) {
  const float half = 0.5f * cam->hfov_deg;
  const float xu = angle_sin_deg(half) / angle_cos_deg(half);
  return xu * radial(cam, xu * xu);
}

scout_status_t target_map_config_check(const target_map_config_t *cfg, const char **field) {
  const char *bad = cfg == NULL ? "cfg" : check_ints(cfg);
  for (size_t i = 0; bad == NULL && i < sizeof(k_float_rules) / sizeof(k_float_rules[0]); ++i) {
    const float_rule_t *r = &k_float_rules[i];
    float v;
    memcpy(&v, (const uint8_t *)cfg + r->offset, sizeof(v));
    if (!(v >= r->lo && v <= r->hi)) {
      bad = r->name;
    }
  }
  if (bad == NULL && !(edge_radius(&cfg->camera) > 0.0f)) {
    bad = "camera.k1";
  }
  if (field != NULL) {
    *field = bad;
  }
  return bad == NULL ? SCOUT_OK : SCOUT_ERR_ARG;
}

scout_status_t target_map_init(target_map_t *tm, const target_map_config_t *cfg) {
  if (tm == NULL) {
    return SCOUT_ERR_ARG;
  }
  memset(tm, 0, sizeof(*tm));
  scout_status_t st = target_map_config_check(cfg, NULL);
  if (st == SCOUT_OK) {
    tm->cfg = *cfg;
  } else {
    target_map_config_default(&tm->cfg);
  }
  tm->focal_px = 0.5f * (float)tm->cfg.camera.width_px / edge_radius(&tm->cfg.camera);
  return st;
}

/* --- pose history --- */

static bool pose_valid(const explore_state_t *s) {
  if (!angle_isfinite(s->x) || !angle_isfinite(s->y) || !angle_isfinite(s->z) ||
      !angle_isfinite(s->yaw_deg)) {
    return false;
  }
  const bool xy_ok = s->x >= -POSE_MAX_ABS_XY_M && s->x <= POSE_MAX_ABS_XY_M &&
                     s->y >= -POSE_MAX_ABS_XY_M && s->y <= POSE_MAX_ABS_XY_M;
  return xy_ok && s->z >= POSE_MIN_Z_M && s->z <= POSE_MAX_Z_M;
}

static uint16_t front_usable_mm(const target_map_t *tm, const explore_tof_reading_t *front) {
  if (front == NULL || front->status != EXPLORE_RANGE_STATUS_VALID || front->range_mm == 0u ||
      front->range_mm >= EXPLORE_RANGE_NO_READING || front->age_ms > tm->cfg.tof_max_age_ms) {
    return 0u;
  }
  return front->range_mm;
}

static const target_map_pose_t *ring_newest(const target_map_t *tm) {
  if (tm->pose_count == 0u) {
    return NULL;
  }
  return &tm->poses[(tm->pose_next + TARGET_MAP_POSES - 1u) % TARGET_MAP_POSES];
}

scout_status_t target_map_push_pose(target_map_t *tm, uint32_t time_ms,
                                    const explore_state_t *state,
                                    const explore_tof_reading_t *front) {
  if (tm == NULL) {
    return SCOUT_ERR_ARG;
  }
  if (state == NULL || !pose_valid(state)) {
    ++tm->counters.bad_pose;
    return SCOUT_ERR_ARG;
  }
  target_map_pose_t p = {time_ms,
                         state->x,
                         state->y,
                         state->z,
                         angle_wrap_deg(state->yaw_deg),
                         front_usable_mm(tm, front)};
  const target_map_pose_t *newest = ring_newest(tm);
  const int32_t dt = newest != NULL ? (int32_t)(time_ms - newest->time_ms) : 0;
  if (dt < 0) {
    // The clock went backwards: the old poses no longer describe these times.
    tm->pose_count = 0u;
    newest = NULL;
  }
  tm->latest = p;
  tm->have_latest = true;
  if (newest == NULL || (uint32_t)dt >= tm->cfg.pose_interval_ms) {
    tm->poses[tm->pose_next] = p;
    tm->pose_next = (tm->pose_next + 1u) % TARGET_MAP_POSES;
    if (tm->pose_count < TARGET_MAP_POSES) {
      ++tm->pose_count;
    }
  }
  return SCOUT_OK;
}

// The history oldest first: the ring, then the latest pose when it is newer than the ring.
static uint32_t history_len(const target_map_t *tm) {
  const target_map_pose_t *newest = ring_newest(tm);
  const bool extra = tm->have_latest && (newest == NULL || tm->latest.time_ms != newest->time_ms);
  return tm->pose_count + (extra ? 1u : 0u);
}

static const target_map_pose_t *history_at(const target_map_t *tm, uint32_t k) {
  if (k >= tm->pose_count) {
    return &tm->latest;
  }
  const uint32_t oldest = (tm->pose_next + TARGET_MAP_POSES - tm->pose_count) % TARGET_MAP_POSES;
  return &tm->poses[(oldest + k) % TARGET_MAP_POSES];
}

static void pose_lerp(const target_map_pose_t *a, const target_map_pose_t *b, uint32_t t,
                      target_map_pose_t *out) {
  const float w = (float)(t - a->time_ms) / (float)(b->time_ms - a->time_ms);
  out->time_ms = t;
  out->x = a->x + w * (b->x - a->x);
  out->y = a->y + w * (b->y - a->y);
  out->z = a->z + w * (b->z - a->z);
  out->yaw_deg = angle_wrap_deg(a->yaw_deg + w * angle_diff_deg(b->yaw_deg, a->yaw_deg));
  out->front_mm = a->front_mm;
}

scout_status_t target_map_pose_at(const target_map_t *tm, uint32_t time_ms,
                                  target_map_pose_t *out) {
  if (tm == NULL || out == NULL) {
    return SCOUT_ERR_ARG;
  }
  const uint32_t n = history_len(tm);
  if (n == 0u) {
    return SCOUT_ERR_EMPTY;
  }
  const target_map_pose_t *last = history_at(tm, n - 1u);
  const int32_t ahead = (int32_t)(time_ms - last->time_ms);
  if (ahead >= 0) {
    if ((uint32_t)ahead > tm->cfg.pose_max_ahead_ms) {
      return SCOUT_ERR_EMPTY;
    }
    *out = *last;
    return SCOUT_OK;
  }
  for (uint32_t k = n - 1u; k > 0u; --k) {
    const target_map_pose_t *a = history_at(tm, k - 1u);
    if ((int32_t)(time_ms - a->time_ms) >= 0) {
      const target_map_pose_t *b = history_at(tm, k);
      if (b->time_ms - a->time_ms > tm->cfg.pose_max_gap_ms) {
        return SCOUT_ERR_EMPTY;
      }
      pose_lerp(a, b, time_ms, out);
      return SCOUT_OK;
    }
  }
  return SCOUT_ERR_EMPTY;
}

/* --- GAP8 clock --- */

// Modular order of ms clocks: a before b.
static bool ms_less(uint32_t a, uint32_t b) {
  return (int32_t)(a - b) < 0;
}

void target_map_clock_sample(target_map_t *tm, uint32_t gap8_ms, uint32_t arrival_ms) {
  if (tm == NULL) {
    return;
  }
  target_map_clock_t *c = &tm->clock;
  const uint32_t s = arrival_ms - gap8_ms;
  if (!c->valid) {
    c->valid = true;
    c->prev_valid = false;
    c->window_min = s;
    c->window_start = arrival_ms;
  } else if (arrival_ms - c->window_start >= tm->cfg.clock_window_ms) {
    c->prev_min = c->window_min;
    c->prev_valid = true;
    c->window_min = s;
    c->window_start = arrival_ms;
  } else if (ms_less(s, c->window_min)) {
    c->window_min = s;
  }
  c->offset_ms =
      (c->prev_valid && ms_less(c->prev_min, c->window_min)) ? c->prev_min : c->window_min;
  ++c->samples;
}

void target_map_clock_reset(target_map_t *tm) {
  if (tm == NULL) {
    return;
  }
  const uint32_t samples = tm->clock.samples;
  const uint32_t resets = tm->clock.resets + 1u;
  memset(&tm->clock, 0, sizeof(tm->clock));
  tm->clock.samples = samples;
  tm->clock.resets = resets;
}

scout_status_t target_map_clock_map(const target_map_t *tm, uint32_t gap8_ms, uint32_t *stm32_ms) {
  if (tm == NULL || stm32_ms == NULL) {
    return SCOUT_ERR_ARG;
  }
  if (!tm->clock.valid) {
    return SCOUT_ERR_EMPTY;
  }
  *stm32_ms = gap8_ms + tm->clock.offset_ms;
  return SCOUT_OK;
}

/* --- one box -> floor position --- */

// Everything the range sources of one box share.
typedef struct box_geom {
  float uc, vc;        // box centre, pixels
  float bx, by;        // unit horizontal bearing (body frame) of the centre ray from the camera
  float cam_h;         // camera height above the floor, m
  float obj_h, obj_r;  // class height and radius, m
  float r[3], var[3];  // range and variance per source (floor, size, ToF); var 0 = unused
} box_geom_t;

static bool box_valid(const target_map_t *tm, const link_box_t *box) {
  const target_map_camera_t *cam = &tm->cfg.camera;
  if (box->class_id < 1u || box->class_id > TARGET_MAP_CLASSES) {
    return false;
  }
  if (box->xmax > cam->width_px || box->ymax > cam->height_px) {
    return false;
  }
  return box->xmin < box->xmax && box->ymin < box->ymax;
}

// Undistorted / distorted radius ratio at normalised distorted radius rd: Newton's method on
// r (1 + k1 r^2 + k2 r^4) = rd, a fixed number of steps (converged to float precision well before).
static float undistort_scale(const target_map_camera_t *cam, float rd) {
  if (rd < 1e-9f) {
    return 1.0f;
  }
  float r = rd;
  for (int i = 0; i < 8; ++i) {
    const float r2 = r * r;
    const float df = 1.0f + 3.0f * cam->k1 * r2 + 5.0f * cam->k2 * r2 * r2;
    if (df > 0.0f) {
      r -= (r * radial(cam, r2) - rd) / df;
    }
  }
  return r / rd;
}

// Body-frame direction (forward, left, up) of the ray through pixel (u, v), camera forward = 1.
static void cam_ray(const target_map_t *tm, float u, float v, float dir[3]) {
  const target_map_camera_t *cam = &tm->cfg.camera;
  const float xd = (u - 0.5f * (float)(cam->width_px - 1u)) / tm->focal_px;
  const float yd = (v - 0.5f * (float)(cam->height_px - 1u)) / tm->focal_px;
  const float k = undistort_scale(cam, angle_sqrtf(xd * xd + yd * yd));
  const float left = -xd * k;
  const float up = -yd * k;
  const float c = angle_cos_deg(cam->pitch_deg);
  const float s = angle_sin_deg(cam->pitch_deg);
  dir[0] = c - up * s;
  dir[1] = left;
  dir[2] = s + up * c;
}

static void floor_source(const target_map_t *tm, const link_box_t *box, box_geom_t *g) {
  if (box->ymax + 1u >= tm->cfg.camera.height_px || g->cam_h < tm->cfg.min_height_m) {
    return;  // base below the frame (clipped box) or too low to see the floor's slope
  }
  float d[3];
  cam_ray(tm, g->uc, (float)box->ymax, d);
  if (d[2] > -FLOOR_MIN_DOWN) {
    return;
  }
  const float r = g->cam_h / -d[2] * angle_sqrtf(d[0] * d[0] + d[1] * d[1]);
  // First order: r = h f / (v - cy), so dr/dv = r^2 / (h f).
  const float sigma = r * r / (g->cam_h * tm->focal_px) * tm->cfg.pixel_sigma_px;
  g->r[0] = r;
  g->var[0] = sigma * sigma;
}

static void size_source(const target_map_t *tm, const link_box_t *box, box_geom_t *g) {
  const float px = (float)(box->ymax - box->ymin);
  if (box->ymin == 0u || box->ymax + 1u >= tm->cfg.camera.height_px || px < SIZE_MIN_PX) {
    return;  // clipped at the top or bottom: the pixel height is not the object's
  }
  float d[3];
  cam_ray(tm, g->uc, g->vc, d);
  const float depth = tm->focal_px * g->obj_h / px;  // along the optical axis
  const float r = depth * angle_sqrtf(d[0] * d[0] + d[1] * d[1]);
  const float rel_px = tm->cfg.pixel_sigma_px / px;
  const float rel = 2.0f * rel_px * rel_px + tm->cfg.size_sigma_rel * tm->cfg.size_sigma_rel;
  g->r[1] = r;
  g->var[1] = r * r * rel;
}

// Inverse-variance mean of the sources with var > 0; false when there is none.
static bool fuse(const box_geom_t *g, float *r, float *var) {
  float wsum = 0.0f;
  float rsum = 0.0f;
  for (int i = 0; i < 3; ++i) {
    if (g->var[i] > 0.0f) {
      wsum += 1.0f / g->var[i];
      rsum += g->r[i] / g->var[i];
    }
  }
  if (!(wsum > 0.0f)) {
    return false;
  }
  *r = rsum / wsum;
  *var = 1.0f / wsum;
  return true;
}

// The front ToF at capture time, used when the object is inside its cone (horizontally and in
// height: the cone reaches down to z - r tan(half) at distance r) and agrees with the camera.
static void tof_source(const target_map_t *tm, const target_map_pose_t *pose, box_geom_t *g) {
  float cam_r, cam_var;
  if (pose->front_mm == 0u || tm->cfg.tof_cone_deg <= 0.0f || !fuse(g, &cam_r, &cam_var)) {
    return;
  }
  const float cam_fwd = tm->cfg.camera.forward_m;
  const float qx = cam_fwd + cam_r * g->bx - tm->cfg.tof_forward_m;
  const float qy = cam_r * g->by;
  const float rs = angle_sqrtf(qx * qx + qy * qy);
  const float half = 0.5f * tm->cfg.tof_cone_deg;
  const float bearing = angle_atan2_deg(qy, qx);
  const float tan_half = angle_sin_deg(half) / angle_cos_deg(half);
  if (bearing > half || bearing < -half || pose->z - rs * tan_half > g->obj_h) {
    return;
  }
  const float tof = (float)pose->front_mm * 0.001f;
  const float sigma3 = 3.0f * angle_sqrtf(cam_var);
  const float tol = tm->cfg.tof_agree_m > sigma3 ? tm->cfg.tof_agree_m : sigma3;
  if (tof - rs > tol || rs - tof > tol) {
    return;
  }
  // The same point seen from the camera instead of the sensor.
  const float px = tm->cfg.tof_forward_m + tof * qx / rs - cam_fwd;
  const float py = tof * qy / rs;
  g->r[2] = angle_sqrtf(px * px + py * py);
  g->var[2] = tm->cfg.tof_sigma_m * tm->cfg.tof_sigma_m;
}

static void geom_init(const target_map_t *tm, const link_box_t *box, const target_map_pose_t *pose,
                      box_geom_t *g) {
  memset(g, 0, sizeof(*g));
  g->uc = 0.5f * (float)(box->xmin + box->xmax);
  g->vc = 0.5f * (float)(box->ymin + box->ymax);
  float d[3];
  cam_ray(tm, g->uc, g->vc, d);
  const float n = angle_sqrtf(d[0] * d[0] + d[1] * d[1]);
  g->bx = d[0] / n;
  g->by = d[1] / n;
  g->cam_h = pose->z + tm->cfg.camera.up_m;
  g->obj_h = tm->cfg.object_height_m[box->class_id - 1u];
  g->obj_r = tm->cfg.object_radius_m[box->class_id - 1u];
}

static void fix_world(const target_map_t *tm, const target_map_pose_t *pose, const box_geom_t *g,
                      target_map_fix_t *out) {
  const float rc = out->range_m + g->obj_r;  // near side -> centre
  const float bxb = tm->cfg.camera.forward_m + rc * g->bx;
  const float byb = rc * g->by;
  const float c = angle_cos_deg(pose->yaw_deg);
  const float s = angle_sin_deg(pose->yaw_deg);
  out->x = pose->x + c * bxb - s * byb;
  out->y = pose->y + s * bxb + c * byb;
  out->bearing_deg = angle_atan2_deg(g->by, g->bx);
  const float sb = rc * tm->cfg.pixel_sigma_px / tm->focal_px;  // lateral error of the bearing
  out->var_m2 += sb * sb;
  out->range_floor_m = g->r[0];
  out->range_size_m = g->r[1];
  out->range_tof_m = g->r[2];
  for (unsigned i = 0; i < 3u; ++i) {
    out->sources |= g->var[i] > 0.0f ? (uint8_t)(1u << i) : 0u;
  }
}

scout_status_t target_map_estimate(const target_map_t *tm, const link_box_t *box,
                                   const target_map_pose_t *pose, target_map_fix_t *out) {
  if (tm == NULL || box == NULL || pose == NULL || out == NULL || !box_valid(tm, box)) {
    return SCOUT_ERR_ARG;
  }
  box_geom_t g;
  geom_init(tm, box, pose, &g);
  floor_source(tm, box, &g);
  size_source(tm, box, &g);
  tof_source(tm, pose, &g);
  memset(out, 0, sizeof(*out));
  if (!fuse(&g, &out->range_m, &out->var_m2) || out->range_m + g.obj_r > tm->cfg.max_range_m) {
    return SCOUT_ERR_RANGE;
  }
  fix_world(tm, pose, &g, out);
  return SCOUT_OK;
}

/* --- merging into targets --- */

static target_map_target_t *nearest_target(target_map_t *tm, uint8_t class_id, float x, float y) {
  target_map_target_t *best = NULL;
  float best_d2 = tm->cfg.gate_m * tm->cfg.gate_m;
  for (uint32_t i = 0; i < tm->target_count; ++i) {
    target_map_target_t *t = &tm->targets[i];
    const float dx = t->x - x;
    const float dy = t->y - y;
    const float d2 = dx * dx + dy * dy;
    if (t->class_id == class_id && d2 <= best_d2) {
      best = t;
      best_d2 = d2;
    }
  }
  return best;
}

static void target_update(const target_map_t *tm, target_map_target_t *t, const target_map_fix_t *f,
                          uint8_t score, uint32_t capture_ms) {
  const float p = t->var_m2 + tm->cfg.process_var_m2;
  const float k = p / (p + f->var_m2);
  t->x += k * (f->x - t->x);
  t->y += k * (f->y - t->y);
  t->var_m2 = (1.0f - k) * p;
  ++t->sightings;
  t->best_score = score > t->best_score ? score : t->best_score;
  if (ms_less(t->last_seen_ms, capture_ms)) {
    t->last_seen_ms = capture_ms;
  }
}

static scout_status_t merge_or_create(target_map_t *tm, const link_box_t *box,
                                      const target_map_fix_t *f, uint32_t capture_ms) {
  target_map_target_t *t = nearest_target(tm, box->class_id, f->x, f->y);
  if (t != NULL) {
    target_update(tm, t, f, box->score, capture_ms);
    ++tm->counters.merged;
    return SCOUT_OK;
  }
  if (tm->target_count >= TARGET_MAP_MAX_TARGETS) {
    ++tm->counters.map_full;
    return SCOUT_ERR_FULL;
  }
  t = &tm->targets[tm->target_count++];
  t->class_id = box->class_id;
  t->best_score = box->score;
  t->x = f->x;
  t->y = f->y;
  t->var_m2 = f->var_m2;
  t->sightings = 1u;
  t->first_seen_ms = capture_ms;
  t->last_seen_ms = capture_ms;
  ++tm->counters.created;
  return SCOUT_OK;
}

scout_status_t target_map_add_box(target_map_t *tm, const link_box_t *box, uint32_t capture_ms) {
  if (tm == NULL) {
    return SCOUT_ERR_ARG;
  }
  ++tm->counters.boxes;
  if (box == NULL || !box_valid(tm, box)) {
    ++tm->counters.bad_box;
    return SCOUT_ERR_ARG;
  }
  if (box->score < tm->cfg.min_score) {
    ++tm->counters.low_score;
    return SCOUT_ERR_EMPTY;
  }
  target_map_pose_t pose;
  if (target_map_pose_at(tm, capture_ms, &pose) != SCOUT_OK) {
    ++tm->counters.no_pose;
    return SCOUT_ERR_EMPTY;
  }
  target_map_fix_t fix;
  if (target_map_estimate(tm, box, &pose, &fix) != SCOUT_OK) {
    ++tm->counters.no_range;
    return SCOUT_ERR_RANGE;
  }
  if ((fix.sources & TARGET_MAP_SRC_TOF) != 0u) {
    ++tm->counters.tof_used;
  }
  return merge_or_create(tm, box, &fix, capture_ms);
}

uint32_t target_map_add_detections(target_map_t *tm, const link_detections_t *det,
                                   uint32_t arrival_ms) {
  if (tm == NULL) {
    return 0u;
  }
  if (det == NULL || det->count > LINK_MAX_BOXES) {
    ++tm->counters.bad_box;
    return 0u;
  }
  target_map_clock_sample(tm, det->timestamp_ms, arrival_ms);
  uint32_t capture = 0u;
  (void)target_map_clock_map(tm, det->timestamp_ms, &capture);
  uint32_t added = 0u;
  for (uint32_t i = 0; i < det->count; ++i) {
    added += target_map_add_box(tm, &det->boxes[i], capture) == SCOUT_OK ? 1u : 0u;
  }
  return added;
}

uint32_t target_map_count(const target_map_t *tm) {
  return tm != NULL ? tm->target_count : 0u;
}

const target_map_target_t *target_map_get(const target_map_t *tm, uint32_t i) {
  if (tm == NULL || i >= tm->target_count) {
    return NULL;
  }
  return &tm->targets[i];
}

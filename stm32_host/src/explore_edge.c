#include "explore/explore_edge.h"

#include "explore/explore_math.h"
#include "scout/angle.h"

// The largest slope of a bounded path: tan 13.5 deg, the direction of travel inside the cone.
#define EDGE_SLOPE_MAX 0.24f
// Commands slower than this along both axes are left alone (hover, turns).
#define EDGE_MOVING_MPS 0.01f
// Sideways speed away from a point that a straight path would touch.
#define EDGE_SIDESTEP_MPS 0.1f

void explore_edge_reset(explore_edge_t *e) {
  for (int i = 0; i < EXPLORE_EDGE_POINTS; ++i) {
    e->pt[i].x = 0.0f;
    e->pt[i].y = 0.0f;
    e->pt[i].age_ms = 0;
    e->pt[i].used = false;
  }
  for (int i = 0; i < 4; ++i) {
    e->last_m[i] = 0.0f;
  }
  e->last_x = 0.0f;
  e->last_y = 0.0f;
  e->last_yaw_deg = 0.0f;
  e->run_m = 0.0f;
  e->run_x = 0.0f;
  e->run_y = 0.0f;
  e->run_axis = -1;
  e->have = 0;
  e->next = 0;
  e->stored = 0;
  e->limited = 0;
}

static void edge_store(explore_edge_t *e, float dir_deg, float range_m) {
  explore_edge_point_t *p = &e->pt[e->next];
  p->x = e->last_x + range_m * angle_cos_deg(dir_deg);
  p->y = e->last_y + range_m * angle_sin_deg(dir_deg);
  p->age_ms = 0;
  p->used = true;
  e->next = (uint8_t)((e->next + 1u) % EXPLORE_EDGE_POINTS);
  e->stored++;
}

static void edge_forget(explore_edge_t *e, const explore_sense_t *s) {
  for (int i = 0; i < EXPLORE_EDGE_POINTS; ++i) {
    explore_edge_point_t *p = &e->pt[i];
    p->age_ms = explore_add_sat_u32(p->age_ms, s->dt_ms);
    float dx = p->x - s->x;
    float dy = p->y - s->y;
    bool far = dx * dx + dy * dy > EXPLORE_EDGE_NEAR_M * EXPLORE_EDGE_NEAR_M;
    if (p->age_ms > EXPLORE_EDGE_KEEP_MS || far) {
      p->used = false;
    }
  }
}

void explore_edge_update(explore_edge_t *e, const explore_sense_t *s) {
  static const float k_rel[4] = {0.0f, 180.0f, 90.0f, -90.0f};  // EXPLORE_TOF_* order
  edge_forget(e, s);
  for (int i = EXPLORE_TOF_FRONT; i <= EXPLORE_TOF_RIGHT; ++i) {
    uint8_t bit = (uint8_t)EXPLORE_TOF_BIT(i);
    if ((s->fresh & bit) == 0u) {
      e->have = (uint8_t)(e->have & ~bit);
      continue;
    }
    float r = s->range_m[i];
    float prev = e->last_m[i];
    if ((e->have & bit) != 0u && prev < EXPLORE_EDGE_NEAR_M && r - prev > EXPLORE_EDGE_JUMP_M) {
      // The target was at prev on one of the cone's two edges as it left: keep both.
      float axis = e->last_yaw_deg + k_rel[i];
      edge_store(e, axis + EXPLORE_EDGE_HALF_FOV_DEG, prev);
      edge_store(e, axis - EXPLORE_EDGE_HALF_FOV_DEG, prev);
    }
    e->last_m[i] = r;
    e->have = (uint8_t)(e->have | bit);
  }
  e->last_x = s->x;
  e->last_y = s->y;
  e->last_yaw_deg = s->yaw_deg;
}

// The command split along its larger body axis: speed along it (u >= 0, sign sigma) and the
// slope of the smaller component.
typedef struct edge_path {
  bool x_major;
  float sigma;  // +1 or -1: the direction along the major axis
  float u;      // speed along the major axis, m/s, >= 0
  float slope;  // minor / u
  float minor;  // set directly when u is braked to 0 (a sidestep)
  bool sidestep;
  bool changed;
} edge_path_t;

// Along-axis (ahead) and lateral coordinates of a stored point in the path's frame.
static void edge_point_frame(const edge_path_t *pa, const explore_sense_t *s,
                             const explore_edge_point_t *p, float *ahead, float *lat) {
  float dx = p->x - s->x;
  float dy = p->y - s->y;
  float c = angle_cos_deg(s->yaw_deg);
  float sn = angle_sin_deg(s->yaw_deg);
  float bx = c * dx + sn * dy;
  float by = -sn * dx + c * dy;
  *ahead = pa->sigma * (pa->x_major ? bx : by);
  *lat = pa->x_major ? by : bx;
}

// One point ahead: the slope leaves the band of slopes whose path passes within the clearance,
// by its nearer end; where that end is steeper than the cone, brake along the axis and step
// sideways away from the point instead.
static void edge_bound(edge_path_t *pa, float ahead, float lat) {
  const float clr = EXPLORE_EDGE_CLEAR_M;
  float lo = (lat - clr) / ahead;
  float hi = (lat + clr) / ahead;
  if (!(pa->slope > lo && pa->slope < hi)) {
    return;
  }
  float to = explore_absf(lo) <= explore_absf(hi) ? lo : hi;
  pa->changed = true;
  if (explore_absf(to) <= EDGE_SLOPE_MAX) {
    pa->slope = to;
    return;
  }
  pa->u = explore_minf(pa->u, explore_maxf(EXPLORE_EDGE_BRAKE_GAIN * (ahead - clr), 0.0f));
  pa->slope = 0.0f;
  pa->sidestep = true;
  pa->minor = lat >= 0.0f ? -EDGE_SIDESTEP_MPS : EDGE_SIDESTEP_MPS;
}

// The command as a path; false when it hardly moves.
static bool edge_path_of(const explore_cmd_t *cmd, edge_path_t *pa) {
  float ax = explore_absf(cmd->vx);
  float ay = explore_absf(cmd->vy);
  if (!(ax > EDGE_MOVING_MPS || ay > EDGE_MOVING_MPS)) {
    return false;
  }
  pa->x_major = ax >= ay;
  float major = pa->x_major ? cmd->vx : cmd->vy;
  float minor = pa->x_major ? cmd->vy : cmd->vx;
  pa->sigma = major < 0.0f ? -1.0f : 1.0f;
  pa->u = explore_absf(major);
  pa->slope = minor / pa->u;
  pa->minor = 0.0f;
  pa->sidestep = false;
  pa->changed = false;
  return true;
}

// The bounded path back as a command.
static void edge_path_to(const edge_path_t *pa, explore_cmd_t *cmd) {
  float vx = pa->x_major ? pa->sigma * pa->u : pa->slope * pa->u;
  float vy = pa->x_major ? pa->slope * pa->u : pa->sigma * pa->u;
  if (pa->sidestep) {
    vx = pa->x_major ? vx : pa->minor;
    vy = pa->x_major ? pa->minor : vy;
  }
  cmd->vx = vx;
  cmd->vy = vy;
}

// The distance flown along the path's axis (a new axis or a stop starts a new run), and the
// slope that run allows.
static void edge_run(explore_edge_t *e, const explore_sense_t *s, edge_path_t *pa, bool moving) {
  int8_t axis = -1;
  if (moving) {
    axis = (int8_t)((pa->x_major ? 0 : 2) + (pa->sigma < 0.0f ? 1 : 0));
  }
  float dx = s->x - e->run_x;
  float dy = s->y - e->run_y;
  e->run_m = axis >= 0 && axis == e->run_axis ? e->run_m + angle_sqrtf(dx * dx + dy * dy) : 0.0f;
  e->run_axis = axis;
  e->run_x = s->x;
  e->run_y = s->y;
  if (!moving) {
    return;
  }
  const float clr = EXPLORE_EDGE_CLEAR_M;
  float lim = EDGE_SLOPE_MAX - clr / (e->run_m + clr / EDGE_SLOPE_MAX);
  if (explore_absf(pa->slope) > lim) {
    pa->slope = explore_clampf(pa->slope, -lim, lim);
    pa->changed = true;
  }
}

// The bounds of several points can contradict each other (two edge points less than twice the
// clearance apart across the path): a slope still inside some point's band brakes along the axis
// instead, straight.
static void edge_check(const explore_edge_t *e, const explore_sense_t *s, edge_path_t *pa) {
  if (pa->sidestep) {
    return;
  }
  const float clr = EXPLORE_EDGE_CLEAR_M;
  for (int i = 0; i < EXPLORE_EDGE_POINTS; ++i) {
    if (!e->pt[i].used) {
      continue;
    }
    float ahead = 0.0f;
    float lat = 0.0f;
    edge_point_frame(pa, s, &e->pt[i], &ahead, &lat);
    if (ahead > 0.0f && pa->slope > (lat - clr) / ahead && pa->slope < (lat + clr) / ahead) {
      pa->u = explore_minf(pa->u, explore_maxf(EXPLORE_EDGE_BRAKE_GAIN * (ahead - clr), 0.0f));
      pa->slope = 0.0f;
      pa->changed = true;
    }
  }
}

bool explore_edge_limit(explore_edge_t *e, const explore_sense_t *s, explore_cmd_t *cmd) {
  edge_path_t pa;
  bool moving = edge_path_of(cmd, &pa);
  edge_run(e, s, &pa, moving);
  if (!moving) {
    return false;
  }
  for (int i = 0; i < EXPLORE_EDGE_POINTS && !pa.sidestep; ++i) {
    if (!e->pt[i].used) {
      continue;
    }
    float ahead = 0.0f;
    float lat = 0.0f;
    edge_point_frame(&pa, s, &e->pt[i], &ahead, &lat);
    if (ahead > 0.0f) {
      edge_bound(&pa, ahead, lat);
    }
  }
  edge_check(e, s, &pa);
  if (!pa.changed) {
    return false;
  }
  edge_path_to(&pa, cmd);
  e->limited++;
  return true;
}

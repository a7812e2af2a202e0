#include "explore/explore_wall.h"

#include "explore/explore_math.h"
#include "scout/angle.h"

explore_wall_params_t explore_wall_base_params(const explore_config_t *cfg) {
  explore_wall_params_t par;
  par.distance_m = cfg->wall_distance_m;
  par.front_m = cfg->front_threshold_m;
  par.lost_m = cfg->wall_distance_m + cfg->wall_indentation_m;
  return par;
}

void explore_wall_reset(explore_wall_t *p) {
  p->state = EXPLORE_WALL_SEEK;
  p->front_ms = 0;
  p->lost_ms = 0;
  p->seen_ms = 0;
  p->x0 = 0.0f;
  p->y0 = 0.0f;
  p->turns = 0;
  p->win_valid = false;
  p->win_d0 = 0.0f;
  p->win_s = 0.0f;
  p->win_lat = 0.0f;
  p->align_deg = 0.0f;
  p->aligns = 0;
  p->turn.target_deg = 0.0f;
  p->turn.done_deg = 0.0f;
  p->turn.last_yaw_deg = 0.0f;
  p->turn.elapsed_ms = 0;
  p->turn.timeout_ms = 0;
}

// What one explore_wall_step() call works on, handed from stage to stage.
typedef struct wall_ctx {
  explore_wall_t *p;
  const explore_config_t *cfg;
  const explore_wall_params_t *par;
  const explore_sense_t *s;
  explore_cmd_t *cmd;
  float side;    // +1 when the wall is on the left (positive vy and positive yaw go toward it)
  float d_side;  // range of the side sensor, m
} wall_ctx_t;

static float travelled(const explore_wall_t *p, const explore_sense_t *s) {
  float dx = s->x - p->x0;
  float dy = s->y - p->y0;
  return angle_sqrtf(dx * dx + dy * dy);
}

static void mark(explore_wall_t *p, const explore_sense_t *s) {
  p->x0 = s->x;
  p->y0 = s->y;
}

// Applies what is left of a heading correction with a bounded yaw rate; the last step asks for
// exactly the remainder.
static void align_turn(explore_wall_t *p, const explore_config_t *cfg, uint32_t dt_ms,
                       explore_cmd_t *cmd) {
  float dt_s = (float)dt_ms * 0.001f;
  float rate = explore_clampf(cfg->wall_align_gain * p->align_deg, -cfg->wall_align_rate_dps,
                              cfg->wall_align_rate_dps);
  float left = p->align_deg - rate * dt_s;
  if (dt_s > 0.0f && (left * p->align_deg <= 0.0f || explore_absf(left) < 0.05f)) {
    rate = p->align_deg / dt_s;
    left = 0.0f;
  }
  p->align_deg = left;
  cmd->yaw_rate_dps = rate;
}

// Opens a window, or closes a full one and turns its unexplained drift into a correction.
static void align_measure(explore_wall_t *p, const explore_config_t *cfg, float d_side,
                          float side) {
  if (!p->win_valid) {
    p->win_valid = true;
    p->win_d0 = d_side;
    p->win_s = 0.0f;
    p->win_lat = 0.0f;
    return;
  }
  if (p->win_s < cfg->wall_align_window_m) {
    return;
  }
  float drift = (d_side - p->win_d0) + side * p->win_lat;
  p->win_valid = false;
  // A drift steeper than 1:2 is a corner or a gap, not a heading error.
  if (explore_absf(drift) > 0.5f * p->win_s) {
    return;
  }
  float err = angle_atan2_deg(drift, p->win_s);
  if (explore_absf(err) > cfg->wall_align_deadband_deg) {
    p->align_deg = side * err;
    p->aligns++;
  }
}

// Keeps the heading parallel to the wall. Over a window of wall_align_window_m flown, the change
// of the side distance that the lateral command does not explain is the drift toward or away
// from the wall: its angle to the distance flown is the heading error, removed with a bounded
// yaw rate before the next window opens.
static void align(explore_wall_t *p, const explore_config_t *cfg, float d_side, float side,
                  uint32_t dt_ms, explore_cmd_t *cmd) {
  if (p->align_deg != 0.0f) {
    align_turn(p, cfg, dt_ms, cmd);
  } else {
    align_measure(p, cfg, d_side, side);
  }
}

// Stage 1: the side sensor, a zero command, and no alignment window outside FOLLOW.
static wall_ctx_t wall_begin(explore_wall_t *p, const explore_config_t *cfg,
                             const explore_wall_params_t *par, const explore_sense_t *s,
                             explore_cmd_t *cmd) {
  bool left = cfg->wall_side == EXPLORE_SIDE_LEFT;
  wall_ctx_t x = {p,
                  cfg,
                  par,
                  s,
                  cmd,
                  left ? 1.0f : -1.0f,
                  s->range_m[left ? EXPLORE_TOF_LEFT : EXPLORE_TOF_RIGHT]};
  cmd->vx = 0.0f;
  cmd->vy = 0.0f;
  cmd->yaw_rate_dps = 0.0f;
  if (p->state != EXPLORE_WALL_FOLLOW) {
    p->win_valid = false;
    p->align_deg = 0.0f;
  }
  return x;
}

static bool wall_flying_straight(explore_wall_state_t st) {
  return st == EXPLORE_WALL_SEEK || st == EXPLORE_WALL_FOLLOW || st == EXPLORE_WALL_ADVANCE ||
         st == EXPLORE_WALL_REACQUIRE;
}

// Stage 2: an obstacle ahead for confirm_ms while flying straight (not turning).
static bool wall_front_blocked(const wall_ctx_t *x) {
  explore_wall_t *p = x->p;
  if (!wall_flying_straight(p->state)) {
    return false;
  }
  p->front_ms =
      explore_hold_ms(p->front_ms, x->s->range_m[EXPLORE_TOF_FRONT] < x->par->front_m, x->s->dt_ms);
  return p->front_ms > x->cfg->confirm_ms;
}

static explore_wall_event_t wall_start_turn_away(const wall_ctx_t *x) {
  explore_wall_t *p = x->p;
  p->front_ms = 0;
  p->lost_ms = 0;
  p->turns++;
  explore_turn_begin(&p->turn, -x->side * 90.0f, x->s->yaw_deg, x->cfg);
  p->state = EXPLORE_WALL_TURN_AWAY;
  return EXPLORE_WALL_EV_TURN_AWAY;
}

static explore_wall_event_t wall_start_turn_toward(explore_wall_t *p, const explore_config_t *cfg,
                                                   const explore_sense_t *s, float side) {
  p->turns++;
  explore_turn_begin(&p->turn, side * 90.0f, s->yaw_deg, cfg);
  p->state = EXPLORE_WALL_TURN_TOWARD;
  return EXPLORE_WALL_EV_TURN_TOWARD;
}

// Lateral speed that holds the wall distance: proportional outside the tolerance, bounded by
// side_speed_mps and by the slope limit. Diagonal travel steeper than the front cone would fly
// into what neither the front nor the side sensor sees (the end of a door frame).
static float follow_lateral_mps(const wall_ctx_t *x) {
  const explore_config_t *cfg = x->cfg;
  float err = x->d_side - x->par->distance_m;
  float v = explore_absf(err) > cfg->wall_tolerance_m ? cfg->wall_gain * err : 0.0f;
  v = explore_clampf(v, -cfg->side_speed_mps, cfg->side_speed_mps);
  float vmax = explore_maxf(cfg->wall_slope_max * cfg->speed_mps, cfg->wall_slope_min_mps);
  return explore_clampf(v, -vmax, vmax);
}

static explore_wall_event_t wall_seek(const wall_ctx_t *x) {
  x->cmd->vx = x->cfg->speed_mps;
  if (x->d_side < x->par->lost_m) {
    x->p->state = EXPLORE_WALL_FOLLOW;
  }
  return EXPLORE_WALL_EV_NONE;
}

static explore_wall_event_t wall_follow(const wall_ctx_t *x) {
  explore_wall_t *p = x->p;
  const explore_sense_t *s = x->s;
  align(p, x->cfg, x->d_side, x->side, s->dt_ms, x->cmd);
  float v = follow_lateral_mps(x);
  x->cmd->vx = x->cfg->speed_mps;
  x->cmd->vy = x->side * v;
  if (p->win_valid) {
    p->win_s += x->cmd->vx * (float)s->dt_ms * 0.001f;
    p->win_lat += x->cmd->vy * (float)s->dt_ms * 0.001f;
  }
  bool lost = x->d_side > x->par->lost_m;
  p->lost_ms = explore_hold_ms(p->lost_ms, lost, s->dt_ms);
  if (lost) {
    p->win_valid = false;
  }
  if (p->lost_ms > x->cfg->confirm_ms) {
    p->lost_ms = 0;
    mark(p, s);
    p->state = EXPLORE_WALL_ADVANCE;
  }
  return EXPLORE_WALL_EV_NONE;
}

static bool wall_turn_done(const wall_ctx_t *x) {
  const explore_sense_t *s = x->s;
  return explore_turn_step(&x->p->turn, s->yaw_deg, s->dt_ms, x->cfg, &x->cmd->yaw_rate_dps);
}

static explore_wall_event_t wall_turn_away(const wall_ctx_t *x) {
  if (wall_turn_done(x)) {
    x->p->state = EXPLORE_WALL_FOLLOW;
  }
  return EXPLORE_WALL_EV_NONE;
}

static explore_wall_event_t wall_advance(const wall_ctx_t *x) {
  x->cmd->vx = x->cfg->speed_mps;
  if (travelled(x->p, x->s) >= x->cfg->wall_advance_m) {
    return wall_start_turn_toward(x->p, x->cfg, x->s, x->side);
  }
  return EXPLORE_WALL_EV_NONE;
}

static explore_wall_event_t wall_turn_toward(const wall_ctx_t *x) {
  if (wall_turn_done(x)) {
    mark(x->p, x->s);
    x->p->seen_ms = 0;
    x->p->state = EXPLORE_WALL_REACQUIRE;
  }
  return EXPLORE_WALL_EV_NONE;
}

static explore_wall_event_t wall_reacquire(const wall_ctx_t *x) {
  explore_wall_t *p = x->p;
  x->cmd->vx = x->cfg->speed_mps;
  p->seen_ms = explore_hold_ms(p->seen_ms, x->d_side < x->par->lost_m, x->s->dt_ms);
  if (p->seen_ms > x->cfg->confirm_ms) {
    p->state = EXPLORE_WALL_FOLLOW;
  } else if (travelled(p, x->s) >= x->cfg->wall_reacquire_m) {
    return wall_start_turn_toward(x->p, x->cfg, x->s, x->side);
  }
  return EXPLORE_WALL_EV_NONE;
}

// Stage 3: the handler of the current state.
static explore_wall_event_t wall_run_state(const wall_ctx_t *x) {
  switch (x->p->state) {
    case EXPLORE_WALL_SEEK:
      return wall_seek(x);
    case EXPLORE_WALL_FOLLOW:
      return wall_follow(x);
    case EXPLORE_WALL_TURN_AWAY:
      return wall_turn_away(x);
    case EXPLORE_WALL_ADVANCE:
      return wall_advance(x);
    case EXPLORE_WALL_TURN_TOWARD:
      return wall_turn_toward(x);
    case EXPLORE_WALL_REACQUIRE:
      return wall_reacquire(x);
  }
  return EXPLORE_WALL_EV_NONE;
}

explore_wall_event_t explore_wall_step(explore_wall_t *p, const explore_config_t *cfg,
                                       const explore_wall_params_t *par, const explore_sense_t *s,
                                       explore_cmd_t *cmd) {
  wall_ctx_t x = wall_begin(p, cfg, par, s, cmd);
  if (wall_front_blocked(&x)) {
    return wall_start_turn_away(&x);
  }
  return wall_run_state(&x);
}

#include "explore/explore.h"

#include <stddef.h>

#include "scout/angle.h"

// Motors stay on this long with the emergency height setpoint at 0 before they are cut.
#define EMERGENCY_CUT_MS 1000u
// Landing: the setpoint at 0 for this long and the drone low, or for GROUND_FORCE_MS anyway.
#define GROUND_SETTLE_MS 500u
#define GROUND_FORCE_MS 3000u

// True when lo <= v <= hi (false for NaN).
static bool in_range(float v, float lo, float hi) {
  return angle_isfinite(v) && v >= lo && v <= hi;
}

static void zero_state(explore_t *ex) {
  ex->mode = EXPLORE_MODE_IDLE;
  ex->start_req = false;
  ex->stop_req = false;
  ex->have_time = false;
  ex->last_ms = 0;
  ex->mission_ms = 0;
  ex->mode_ms = 0;
  ex->est_bad_ms = 0;
  ex->batt_low_ms = 0;
  ex->back_steps = 0;
  ex->ground_ms = 0;
  ex->battery_low = false;
  ex->fatal = false;
  ex->z_sp = 0.0f;
  for (int i = 0; i < EXPLORE_TOF_COUNT; ++i) {
    explore_tof_reset(&ex->tof[i]);
  }
  explore_guard_reset(&ex->guard);
  ex->policy_ready = false;
  ex->counters.steps = 0;
  ex->counters.turns = 0;
  ex->counters.guard = 0;
  ex->counters.hovers = 0;
  ex->counters.input_faults = 0;
  ex->counters.time_faults = 0;
  ex->last_out.vx = 0.0f;
  ex->last_out.vy = 0.0f;
  ex->last_out.yaw_rate_dps = 0.0f;
  ex->last_out.z_m = 0.0f;
  ex->last_out.mode = EXPLORE_MODE_IDLE;
  ex->last_out.policy_state = 0;
  ex->last_out.motors_on = false;
}

scout_status_t explore_init(explore_t *ex, const explore_config_t *cfg) {
  if (ex == NULL) {
    return SCOUT_ERR_ARG;
  }
  scout_status_t st = explore_config_check(cfg, NULL);
  if (st != SCOUT_OK) {
    // A usable config keeps every clamp in explore_step() meaningful; the mode stays latched.
    explore_config_default(&ex->cfg);
    zero_state(ex);
    ex->fatal = true;
    ex->mode = EXPLORE_MODE_EMERGENCY;
    ex->ground_ms = EMERGENCY_CUT_MS;
    return st;
  }
  ex->cfg = *cfg;
  zero_state(ex);
  return SCOUT_OK;
}

scout_status_t explore_set_config(explore_t *ex, const explore_config_t *cfg, const char **field) {
  if (ex == NULL) {
    if (field != NULL) {
      *field = "ex";
    }
    return SCOUT_ERR_ARG;
  }
  scout_status_t st = explore_config_check(cfg, field);
  if (st != SCOUT_OK) {
    return st;
  }
  if (ex->mode != EXPLORE_MODE_IDLE && ex->mode != EXPLORE_MODE_LANDED) {
    return SCOUT_ERR_STATE;
  }
  ex->cfg = *cfg;
  ex->policy_ready = false;
  return SCOUT_OK;
}

void explore_start(explore_t *ex) {
  if (ex != NULL) {
    ex->start_req = true;
  }
}

void explore_stop(explore_t *ex) {
  if (ex != NULL) {
    ex->stop_req = true;
  }
}

const char *explore_policy_name(explore_policy_id_t policy) {
  switch (policy) {
    case EXPLORE_POLICY_RANDOM:
      return "random";
    case EXPLORE_POLICY_WALL:
      return "wall";
    case EXPLORE_POLICY_SPIRAL:
      return "spiral";
    case EXPLORE_POLICY_ROTATE:
      return "rotate";
    default:
      return "unknown";
  }
}

static bool estimate_ok(const explore_config_t *c, const explore_state_t *s) {
  return in_range(s->x, -c->max_abs_position_m, c->max_abs_position_m) &&
         in_range(s->y, -c->max_abs_position_m, c->max_abs_position_m) &&
         in_range(s->z, -1.0f, c->max_height_m + 1.0f) && in_range(s->yaw_deg, -720.0f, 720.0f) &&
         in_range(s->vx, -c->max_abs_velocity_mps, c->max_abs_velocity_mps) &&
         in_range(s->vy, -c->max_abs_velocity_mps, c->max_abs_velocity_mps);
}

static uint32_t add_sat(uint32_t a, uint32_t b) {
  return a > UINT32_MAX - b ? UINT32_MAX : a + b;
}

static float clampf(float v, float lim) {
  if (!angle_isfinite(v)) {
    return 0.0f;
  }
  return v > lim ? lim : (v < -lim ? -lim : v);
}

static void reset_policy(explore_t *ex, const explore_sense_t *s) {
  switch (ex->cfg.policy) {
    case EXPLORE_POLICY_RANDOM:
      explore_random_reset(&ex->policy.random, &ex->cfg);
      break;
    case EXPLORE_POLICY_WALL:
      explore_wall_reset(&ex->policy.wall);
      break;
    case EXPLORE_POLICY_SPIRAL:
      explore_spiral_reset(&ex->policy.spiral);
      break;
    default:
      explore_rotate_reset(&ex->policy.rotate, s);
      break;
  }
  ex->policy_ready = true;
}

static void step_policy(explore_t *ex, const explore_sense_t *s, explore_cmd_t *cmd) {
  switch (ex->cfg.policy) {
    case EXPLORE_POLICY_RANDOM:
      explore_random_step(&ex->policy.random, &ex->cfg, s, cmd);
      break;
    case EXPLORE_POLICY_WALL: {
      explore_wall_params_t par = explore_wall_base_params(&ex->cfg);
      (void)explore_wall_step(&ex->policy.wall, &ex->cfg, &par, s, cmd);
      break;
    }
    case EXPLORE_POLICY_SPIRAL:
      explore_spiral_step(&ex->policy.spiral, &ex->cfg, s, cmd);
      break;
    default:
      explore_rotate_step(&ex->policy.rotate, &ex->cfg, s, cmd);
      break;
  }
}

static void policy_report(const explore_t *ex, uint8_t *state, uint32_t *turns) {
  *state = 0;
  *turns = 0;
  if (!ex->policy_ready) {
    return;
  }
  switch (ex->cfg.policy) {
    case EXPLORE_POLICY_RANDOM:
      *state = (uint8_t)ex->policy.random.state;
      *turns = ex->policy.random.turns;
      break;
    case EXPLORE_POLICY_WALL:
      *state = (uint8_t)ex->policy.wall.state;
      *turns = ex->policy.wall.turns;
      break;
    case EXPLORE_POLICY_SPIRAL:
      // Lap in the high nibble, wall-following state in the low one.
      *state = (uint8_t)((ex->policy.spiral.lap << 4) | (uint8_t)ex->policy.spiral.wall.state);
      *turns = ex->policy.spiral.wall.turns;
      break;
    default:
      *state = (uint8_t)ex->policy.rotate.state;
      *turns = ex->policy.rotate.scans;
      break;
  }
}

static void enter_mode(explore_t *ex, explore_mode_t next, const explore_input_t *in, bool est_ok) {
  switch (next) {
    case EXPLORE_MODE_TAKEOFF: {
      ex->mission_ms = 0;
      float z = est_ok ? in->state.z : 0.0f;
      ex->z_sp = z < 0.0f ? 0.0f : (z > ex->cfg.takeoff_height_m ? ex->cfg.takeoff_height_m : z);
      ex->policy_ready = false;
      explore_guard_reset(&ex->guard);
      break;
    }
    case EXPLORE_MODE_HOVER:
      ex->counters.hovers++;
      break;
    case EXPLORE_MODE_LANDED:
    case EXPLORE_MODE_IDLE:
      ex->z_sp = 0.0f;
      break;
    case EXPLORE_MODE_EMERGENCY:
      ex->fatal = true;
      break;
    default:
      break;
  }
  ex->mode = next;
  ex->mode_ms = 0;
  ex->ground_ms = 0;
}

explore_output_t explore_step(explore_t *ex, const explore_input_t *in) {
  explore_output_t out = {0.0f, 0.0f, 0.0f, 0.0f, EXPLORE_MODE_EMERGENCY, 0, false};
  if (ex == NULL) {
    return out;
  }
  const explore_config_t *c = &ex->cfg;
  ex->counters.steps++;
  uint32_t conds = 0;
  uint32_t dt = c->step_period_ms;
  uint32_t elapsed = 0;
  bool time_ok = in != NULL;
  if (in == NULL) {
    ex->counters.input_faults++;
    conds |= EXPLORE_COND_HOLD;
  } else if (!ex->have_time) {
    ex->have_time = true;
    ex->last_ms = in->time_ms;
  } else if ((int32_t)(in->time_ms - ex->last_ms) < 0) {
    // Modular comparison: the 49-day wrap of the ms clock is not a step back.
    // Time went backwards: nothing that depends on it can be trusted this step.
    ex->counters.time_faults++;
    ex->back_steps++;
    time_ok = false;
    conds |= EXPLORE_COND_HOLD;
  } else {
    ex->back_steps = 0;
    elapsed = in->time_ms - ex->last_ms;
    ex->last_ms = in->time_ms;
    // A long gap (a starved task) must not make ramps or policy timers jump.
    dt = elapsed < 5u * c->step_period_ms ? elapsed : 5u * c->step_period_ms;
  }

  bool est_ok = in != NULL && estimate_ok(c, &in->state);
  if (!est_ok) {
    if (in != NULL) {
      ex->counters.input_faults++;
    }
    ex->est_bad_ms = add_sat(ex->est_bad_ms, dt);
    conds |= EXPLORE_COND_HOLD;
  } else {
    ex->est_bad_ms = 0;
  }

  if (in != NULL && time_ok) {
    bool batt_ok = in_range(in->battery_v, c->low_battery_v, EXPLORE_BATTERY_MAX_V);
    ex->batt_low_ms = batt_ok ? 0u : add_sat(ex->batt_low_ms, elapsed);
    if (ex->batt_low_ms > c->battery_low_ms) {
      ex->battery_low = true;
    }
  }

  explore_sense_t s;
  float max_m = (float)c->max_range_mm * 0.001f;
  s.fresh = 0;
  s.dt_ms = dt;
  s.x = est_ok ? in->state.x : 0.0f;
  s.y = est_ok ? in->state.y : 0.0f;
  s.yaw_deg = est_ok ? angle_wrap_deg(in->state.yaw_deg) : 0.0f;
  for (int i = 0; i < EXPLORE_TOF_COUNT; ++i) {
    explore_tof_health_t h = EXPLORE_TOF_HEALTH_STALE;
    if (in != NULL && time_ok) {
      h = explore_tof_update(&ex->tof[i], &in->tof[i], in->time_ms, c);
    }
    bool required = (c->required_tof_mask & EXPLORE_TOF_BIT(i)) != 0u;
    if (h == EXPLORE_TOF_HEALTH_FRESH && i < 4) {
      s.fresh |= (uint8_t)EXPLORE_TOF_BIT(i);
    }
    if (required && h == EXPLORE_TOF_HEALTH_DEAD) {
      conds |= EXPLORE_COND_SENSOR_DEAD;
    }
    if (required && h != EXPLORE_TOF_HEALTH_FRESH) {
      conds |= EXPLORE_COND_HOLD;
    }
    if (i < 4) {
      s.range_m[i] = h == EXPLORE_TOF_HEALTH_FRESH ? ex->tof[i].range_m : max_m;
    }
  }

  bool airborne = ex->mode == EXPLORE_MODE_TAKEOFF || ex->mode == EXPLORE_MODE_EXPLORE ||
                  ex->mode == EXPLORE_MODE_HOVER || ex->mode == EXPLORE_MODE_LAND;
  if (airborne) {
    ex->mission_ms = add_sat(ex->mission_ms, elapsed);
  }
  if (ex->start_req) {
    conds |= EXPLORE_COND_START;
  }
  if (ex->stop_req) {
    conds |= EXPLORE_COND_STOP;
  }
  ex->start_req = false;
  ex->stop_req = false;
  if (ex->mode == EXPLORE_MODE_TAKEOFF) {
    if (est_ok && in->state.z >= c->takeoff_height_m - c->height_tol_m) {
      conds |= EXPLORE_COND_AT_HEIGHT;
    }
    if ((float)ex->mode_ms > c->takeoff_timeout_s * 1000.0f) {
      conds |= EXPLORE_COND_TAKEOFF_TIMEOUT;
    }
  }
  if ((float)ex->mission_ms >= c->mission_time_s * 1000.0f) {
    conds |= EXPLORE_COND_TIMER;
  }
  if (ex->mode == EXPLORE_MODE_LAND && ex->z_sp <= 0.0f) {
    bool low = !est_ok || in->state.z < c->landed_height_m;
    if ((low && ex->ground_ms >= GROUND_SETTLE_MS) || ex->ground_ms >= GROUND_FORCE_MS) {
      conds |= EXPLORE_COND_ON_GROUND;
    }
  }
  if (ex->battery_low) {
    conds |= EXPLORE_COND_BATTERY_LOW;
  }
  if (ex->fatal || ex->est_bad_ms > c->estimate_bad_ms || ex->back_steps > c->time_fault_steps) {
    conds |= EXPLORE_COND_FATAL;
  }

  explore_mode_t next = explore_supervisor_next(ex->mode, conds);
  if (next != ex->mode) {
    enter_mode(ex, next, in, est_ok);
  } else {
    ex->mode_ms = add_sat(ex->mode_ms, dt);
  }

  float dt_s = (float)dt * 0.001f;
  explore_cmd_t cmd = {0.0f, 0.0f, 0.0f};
  out.mode = ex->mode;
  out.motors_on = true;
  switch (ex->mode) {
    case EXPLORE_MODE_TAKEOFF:
      ex->z_sp += c->climb_rate_mps * dt_s;
      if (ex->z_sp > c->takeoff_height_m) {
        ex->z_sp = c->takeoff_height_m;
      }
      break;
    case EXPLORE_MODE_EXPLORE:
      ex->z_sp = c->takeoff_height_m;
      if (!ex->policy_ready) {
        reset_policy(ex, &s);
      }
      if (!explore_guard_step(&ex->guard, c, &s, &cmd)) {
        step_policy(ex, &s, &cmd);
      }
      break;
    case EXPLORE_MODE_HOVER:
      // Hover keeps backing off from a wall seen by a sensor that is still fresh.
      (void)explore_guard_step(&ex->guard, c, &s, &cmd);
      break;
    case EXPLORE_MODE_LAND:
    case EXPLORE_MODE_EMERGENCY: {
      float rate = ex->mode == EXPLORE_MODE_LAND ? c->land_rate_mps : c->emergency_descent_mps;
      ex->z_sp -= rate * dt_s;
      if (!(ex->z_sp > 0.0f)) {
        ex->z_sp = 0.0f;
        ex->ground_ms = add_sat(ex->ground_ms, dt);
      }
      if (ex->mode == EXPLORE_MODE_EMERGENCY && ex->ground_ms >= EMERGENCY_CUT_MS) {
        out.motors_on = false;
      }
      break;
    }
    default:
      out.motors_on = false;
      ex->z_sp = 0.0f;
      break;
  }
  ex->counters.guard = ex->guard.activations;
  uint32_t turns = 0;
  policy_report(ex, &out.policy_state, &turns);
  if (ex->policy_ready) {
    ex->counters.turns = turns;
  }

  if (out.motors_on) {
    out.vx = clampf(cmd.vx, c->max_speed_mps);
    out.vy = clampf(cmd.vy, c->max_speed_mps);
    out.yaw_rate_dps = clampf(cmd.yaw_rate_dps, c->max_yaw_rate_dps);
    float z = clampf(ex->z_sp, c->max_height_m);
    out.z_m = z < 0.0f ? 0.0f : z;
  }
  ex->last_out = out;
  return out;
}

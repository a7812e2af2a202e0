// explore_step() runs named stages over one explore_step_ctx_t, in this order: clock, input
// checks, sense view, conditions (one named predicate per supervisor bit), transition (the
// supervisor table), mode action, output. Each stage reads what the earlier ones left in the
// context; the order is the contract (a stage may depend on any earlier one).
#include "explore/explore.h"

#include <stddef.h>

#include "explore/explore_math.h"
#include "scout/angle.h"

// Motors stay on this long with the emergency height setpoint at 0 before they are cut.
#define EMERGENCY_CUT_MS 1000u
// Landing: the setpoint at 0 for this long and the drone low, or for GROUND_FORCE_MS anyway.
#define GROUND_SETTLE_MS 500u
#define GROUND_FORCE_MS 3000u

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
  explore_edge_reset(&ex->edge);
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
    case EXPLORE_POLICY_FRONTIER:
      return "frontier";
    default:
      return "unknown";
  }
}

static bool estimate_ok(const explore_config_t *c, const explore_state_t *s) {
  return explore_in_rangef(s->x, -c->max_abs_position_m, c->max_abs_position_m) &&
         explore_in_rangef(s->y, -c->max_abs_position_m, c->max_abs_position_m) &&
         explore_in_rangef(s->z, -1.0f, c->max_height_m + 1.0f) &&
         explore_in_rangef(s->yaw_deg, -720.0f, 720.0f) &&
         explore_in_rangef(s->vx, -c->max_abs_velocity_mps, c->max_abs_velocity_mps) &&
         explore_in_rangef(s->vy, -c->max_abs_velocity_mps, c->max_abs_velocity_mps);
}

static bool mode_airborne(explore_mode_t m) {
  return m == EXPLORE_MODE_TAKEOFF || m == EXPLORE_MODE_EXPLORE || m == EXPLORE_MODE_HOVER ||
         m == EXPLORE_MODE_LAND;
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
    case EXPLORE_POLICY_FRONTIER:
      explore_frontier_reset(&ex->policy.frontier, &ex->cfg, s);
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
    case EXPLORE_POLICY_FRONTIER:
      explore_frontier_step(&ex->policy.frontier, &ex->cfg, s, cmd);
      break;
    default:
      explore_rotate_step(&ex->policy.rotate, &ex->cfg, s, cmd);
      break;
  }
}

// The spiral's policy_state packs the lap (1..15) and the wall-following state in nibbles.
_Static_assert(EXPLORE_WALL_REACQUIRE < 16, "a wall-following state fits the low nibble");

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
    case EXPLORE_POLICY_FRONTIER: {
      const explore_frontier_t *f = &ex->policy.frontier;
      *state = (uint8_t)f->state;
      *turns = f->turns + (f->state == EXPLORE_FRONTIER_WALL ? f->wall.turns : 0u);
      break;
    }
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
      ex->z_sp = explore_clampf(z, 0.0f, ex->cfg.takeoff_height_m);
      ex->policy_ready = false;
      explore_guard_reset(&ex->guard);
      explore_edge_reset(&ex->edge);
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

// What one explore_step() call has learnt so far, handed from stage to stage.
typedef struct explore_step_ctx {
  explore_t *ex;
  const explore_config_t *cfg;
  const explore_input_t *in;  // may be NULL
  bool time_ok;               // in is not NULL and its time did not go backwards
  bool est_ok;                // in is not NULL and its state estimate is within bounds
  bool tof_hold;              // a required sensor is not fresh
  bool tof_dead;              // a required sensor is dead
  uint32_t elapsed_ms;        // time since the previous step; 0 when unknown or not trusted
  uint32_t dt_ms;             // elapsed_ms bounded, for ramps and timers
  uint32_t conds;             // EXPLORE_COND_* bits
  // The view and the command live in explore_step()'s frame: only they are handed to the guard
  // and the policies, so the compiler keeps the rest of the context in registers.
  explore_sense_t *sense;
  explore_cmd_t *cmd;
  explore_output_t out;
} explore_step_ctx_t;

// Zero setpoint, motors off: the output before a mode action, and without an explore_t.
static explore_output_t output_off(void) {
  explore_output_t out = {0.0f, 0.0f, 0.0f, 0.0f, EXPLORE_MODE_EMERGENCY, 0, false};
  return out;
}

static void step_begin(explore_step_ctx_t *x, explore_t *ex, const explore_input_t *in,
                       explore_sense_t *sense, explore_cmd_t *cmd) {
  x->ex = ex;
  x->cfg = &ex->cfg;
  x->in = in;
  x->time_ok = in != NULL;
  x->est_ok = false;
  x->tof_hold = false;
  x->tof_dead = false;
  x->elapsed_ms = 0;
  x->dt_ms = ex->cfg.step_period_ms;
  x->conds = 0;
  x->sense = sense;
  x->cmd = cmd;
  x->cmd->vx = 0.0f;
  x->cmd->vy = 0.0f;
  x->cmd->yaw_rate_dps = 0.0f;
  x->out = output_off();
  ex->counters.steps++;
}

// Clock: the step time, and the mission time of an airborne drone.
static void step_clock(explore_step_ctx_t *x) {
  explore_t *ex = x->ex;
  const explore_input_t *in = x->in;
  if (in == NULL) {
    ex->counters.input_faults++;
  } else if (!ex->have_time) {
    ex->have_time = true;
    ex->last_ms = in->time_ms;
  } else if ((int32_t)(in->time_ms - ex->last_ms) < 0) {
    // Modular comparison: the 49-day wrap of the ms clock is not a step back.
    // Time went backwards: nothing that depends on it can be trusted this step.
    ex->counters.time_faults++;
    ex->back_steps++;
    x->time_ok = false;
  } else {
    ex->back_steps = 0;
    x->elapsed_ms = in->time_ms - ex->last_ms;
    ex->last_ms = in->time_ms;
    // A long gap (a starved task) must not make ramps or policy timers jump.
    uint32_t max_dt = 5u * x->cfg->step_period_ms;
    x->dt_ms = x->elapsed_ms < max_dt ? x->elapsed_ms : max_dt;
  }
  if (mode_airborne(ex->mode)) {
    ex->mission_ms = explore_add_sat_u32(ex->mission_ms, x->elapsed_ms);
  }
}

static void check_estimate(explore_step_ctx_t *x) {
  explore_t *ex = x->ex;
  x->est_ok = x->in != NULL && estimate_ok(x->cfg, &x->in->state);
  if (x->est_ok) {
    ex->est_bad_ms = 0;
    return;
  }
  if (x->in != NULL) {
    ex->counters.input_faults++;
  }
  ex->est_bad_ms = explore_add_sat_u32(ex->est_bad_ms, x->dt_ms);
}

// The low-battery latch counts real time only: a step whose time is not trusted leaves it as is.
static void check_battery(explore_step_ctx_t *x) {
  explore_t *ex = x->ex;
  const explore_config_t *c = x->cfg;
  if (!x->time_ok) {
    return;
  }
  bool ok = explore_in_rangef(x->in->battery_v, c->low_battery_v, EXPLORE_BATTERY_MAX_V);
  ex->batt_low_ms = ok ? 0u : explore_add_sat_u32(ex->batt_low_ms, x->elapsed_ms);
  if (ex->batt_low_ms > c->battery_low_ms) {
    ex->battery_low = true;
  }
}

// Input checks: the state estimate and the battery, each with the time it has been bad.
static void step_check_inputs(explore_step_ctx_t *x) {
  check_estimate(x);
  check_battery(x);
}

// One multi-ranger sensor: its health (a step without trusted time learns nothing new: stale)
// and, for the four horizontal ones, the range the policies see.
static void sense_tof(explore_step_ctx_t *x, int i, float max_m) {
  explore_t *ex = x->ex;
  explore_tof_health_t h = EXPLORE_TOF_HEALTH_STALE;
  if (x->time_ok) {
    h = explore_tof_update(&ex->tof[i], &x->in->tof[i], x->in->time_ms, x->cfg);
  }
  bool fresh = h == EXPLORE_TOF_HEALTH_FRESH;
  if ((x->cfg->required_tof_mask & EXPLORE_TOF_BIT(i)) != 0u) {
    x->tof_dead = x->tof_dead || h == EXPLORE_TOF_HEALTH_DEAD;
    x->tof_hold = x->tof_hold || !fresh;
  }
  if (i <= EXPLORE_TOF_RIGHT) {
    x->sense->fresh |= fresh ? (uint8_t)EXPLORE_TOF_BIT(i) : 0u;
    x->sense->range_m[i] = fresh ? ex->tof[i].range_m : max_m;
  }
}

// Sense view: the pose and ranges the guard and the policies read (zeros for a bad estimate).
static void step_sense(explore_step_ctx_t *x) {
  explore_sense_t *s = x->sense;
  const explore_state_t *st = x->est_ok ? &x->in->state : NULL;
  s->fresh = 0;
  s->dt_ms = x->dt_ms;
  s->x = st != NULL ? st->x : 0.0f;
  s->y = st != NULL ? st->y : 0.0f;
  s->yaw_deg = st != NULL ? angle_wrap_deg(st->yaw_deg) : 0.0f;
  float max_m = (float)x->cfg->max_range_mm * 0.001f;
  for (int i = 0; i < EXPLORE_TOF_COUNT; ++i) {
    sense_tof(x, i, max_m);
  }
}

// --- Conditions: one predicate per supervisor bit ---

static bool cond_hold(const explore_step_ctx_t *x) {
  return !x->time_ok || !x->est_ok || x->tof_hold;
}

static bool cond_at_height(const explore_step_ctx_t *x) {
  const explore_config_t *c = x->cfg;
  return x->ex->mode == EXPLORE_MODE_TAKEOFF && x->est_ok &&
         x->in->state.z >= c->takeoff_height_m - c->height_tol_m;
}

static bool cond_takeoff_timeout(const explore_step_ctx_t *x) {
  return x->ex->mode == EXPLORE_MODE_TAKEOFF &&
         (float)x->ex->mode_ms > x->cfg->takeoff_timeout_s * 1000.0f;
}

static bool cond_timer(const explore_step_ctx_t *x) {
  return (float)x->ex->mission_ms >= x->cfg->mission_time_s * 1000.0f;
}

static bool cond_on_ground(const explore_step_ctx_t *x) {
  const explore_t *ex = x->ex;
  if (ex->mode != EXPLORE_MODE_LAND || !(ex->z_sp <= 0.0f)) {
    return false;
  }
  bool low = !x->est_ok || x->in->state.z < x->cfg->landed_height_m;
  return (low && ex->ground_ms >= GROUND_SETTLE_MS) || ex->ground_ms >= GROUND_FORCE_MS;
}

static bool cond_fatal(const explore_step_ctx_t *x) {
  const explore_t *ex = x->ex;
  return ex->fatal || ex->est_bad_ms > x->cfg->estimate_bad_ms ||
         ex->back_steps > x->cfg->time_fault_steps;
}

// Conditions: a flat list, one named predicate per supervisor bit.
static void step_conditions(explore_step_ctx_t *x) {
  explore_t *ex = x->ex;
  uint32_t c = 0;
  if (ex->start_req) {
    c |= EXPLORE_COND_START;
  }
  if (ex->stop_req) {
    c |= EXPLORE_COND_STOP;
  }
  if (cond_at_height(x)) {
    c |= EXPLORE_COND_AT_HEIGHT;
  }
  if (cond_takeoff_timeout(x)) {
    c |= EXPLORE_COND_TAKEOFF_TIMEOUT;
  }
  if (cond_timer(x)) {
    c |= EXPLORE_COND_TIMER;
  }
  if (cond_hold(x)) {
    c |= EXPLORE_COND_HOLD;
  }
  if (x->tof_dead) {
    c |= EXPLORE_COND_SENSOR_DEAD;
  }
  if (ex->battery_low) {
    c |= EXPLORE_COND_BATTERY_LOW;
  }
  if (cond_fatal(x)) {
    c |= EXPLORE_COND_FATAL;
  }
  if (cond_on_ground(x)) {
    c |= EXPLORE_COND_ON_GROUND;
  }
  x->conds = c;
  // A request is taken by the step that sees it, whatever the supervisor makes of it.
  ex->start_req = false;
  ex->stop_req = false;
}

// Transition: the supervisor table picks the mode; entering one resets its timers.
static void step_transition(explore_step_ctx_t *x) {
  explore_t *ex = x->ex;
  explore_mode_t next = explore_supervisor_next(ex->mode, x->conds);
  if (next != ex->mode) {
    enter_mode(ex, next, x->in, x->est_ok);
  } else {
    ex->mode_ms = explore_add_sat_u32(ex->mode_ms, x->dt_ms);
  }
}

// --- Mode actions ---

static void mode_explore(explore_step_ctx_t *x) {
  explore_t *ex = x->ex;
  ex->z_sp = x->cfg->takeoff_height_m;
  if (!ex->policy_ready) {
    reset_policy(ex, x->sense);
  }
  explore_edge_update(&ex->edge, x->sense);
  if (!explore_guard_step(&ex->guard, x->cfg, x->sense, x->cmd)) {
    step_policy(ex, x->sense, x->cmd);
    (void)explore_edge_limit(&ex->edge, x->sense, x->cmd);
  }
}

// Land and emergency ramp the height setpoint down; an emergency then cuts the motors.
static void mode_descend(explore_step_ctx_t *x, float dt_s) {
  explore_t *ex = x->ex;
  bool emergency = ex->mode == EXPLORE_MODE_EMERGENCY;
  float rate = emergency ? x->cfg->emergency_descent_mps : x->cfg->land_rate_mps;
  ex->z_sp -= rate * dt_s;
  if (!(ex->z_sp > 0.0f)) {
    ex->z_sp = 0.0f;
    ex->ground_ms = explore_add_sat_u32(ex->ground_ms, x->dt_ms);
  }
  if (emergency && ex->ground_ms >= EMERGENCY_CUT_MS) {
    x->out.motors_on = false;
  }
}

static void step_mode_action(explore_step_ctx_t *x) {
  explore_t *ex = x->ex;
  float dt_s = (float)x->dt_ms * 0.001f;
  x->out.mode = ex->mode;
  x->out.motors_on = true;
  switch (ex->mode) {
    case EXPLORE_MODE_TAKEOFF:
      ex->z_sp = explore_minf(ex->z_sp + x->cfg->climb_rate_mps * dt_s, x->cfg->takeoff_height_m);
      break;
    case EXPLORE_MODE_EXPLORE:
      mode_explore(x);
      break;
    case EXPLORE_MODE_HOVER:
      // Hover keeps backing off from a wall seen by a sensor that is still fresh.
      (void)explore_guard_step(&ex->guard, x->cfg, x->sense, x->cmd);
      break;
    case EXPLORE_MODE_LAND:
    case EXPLORE_MODE_EMERGENCY:
      mode_descend(x, dt_s);
      break;
    default:
      x->out.motors_on = false;
      ex->z_sp = 0.0f;
      break;
  }
}

// Output: the counters for the logs and the setpoint, clamped to the flight envelope.
static void step_output(explore_step_ctx_t *x) {
  explore_t *ex = x->ex;
  const explore_config_t *c = x->cfg;
  explore_output_t *out = &x->out;
  ex->counters.guard = ex->guard.activations;
  uint32_t turns = 0;
  policy_report(ex, &out->policy_state, &turns);
  if (ex->policy_ready) {
    ex->counters.turns = turns;
  }
  if (out->motors_on) {
    out->vx = explore_clamp_finitef(x->cmd->vx, c->max_speed_mps);
    out->vy = explore_clamp_finitef(x->cmd->vy, c->max_speed_mps);
    out->yaw_rate_dps = explore_clamp_finitef(x->cmd->yaw_rate_dps, c->max_yaw_rate_dps);
    out->z_m = explore_maxf(explore_clamp_finitef(ex->z_sp, c->max_height_m), 0.0f);
  }
  ex->last_out = *out;
}

explore_output_t explore_step(explore_t *ex, const explore_input_t *in) {
  if (ex == NULL) {
    return output_off();
  }
  explore_sense_t sense;
  explore_cmd_t cmd;
  explore_step_ctx_t x;
  step_begin(&x, ex, in, &sense, &cmd);
  step_clock(&x);
  step_check_inputs(&x);
  step_sense(&x);
  step_conditions(&x);
  step_transition(&x);
  step_mode_action(&x);
  step_output(&x);
  return x.out;
}

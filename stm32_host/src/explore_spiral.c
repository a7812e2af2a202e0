#include "explore/explore_spiral.h"

#include "explore/explore_math.h"

explore_wall_params_t explore_spiral_params(const explore_config_t *cfg, uint8_t lap) {
  float k = lap > 0u ? (float)(lap - 1u) : 0.0f;
  float max_m = (float)cfg->max_range_mm * 0.001f;
  explore_wall_params_t par;
  // Keep the lost-wall threshold inside the sensor range, or the wall is never seen.
  float cap = max_m - cfg->wall_indentation_m - 0.1f;
  par.distance_m = explore_minf(cfg->spiral_start_m + k * cfg->spiral_step_m, cap);
  par.lost_m = par.distance_m + cfg->wall_indentation_m;
  par.front_m = explore_minf(cfg->front_threshold_m + k * cfg->spiral_step_m, max_m - 0.1f);
  return par;
}

void explore_spiral_reset(explore_spiral_t *p) {
  explore_wall_reset(&p->wall);
  p->dir = EXPLORE_SPIRAL_UP;
  p->lap = 1;
  p->net_turns = 0;
  p->laps_done = 0;
}

static void next_lap(explore_spiral_t *p, const explore_config_t *cfg) {
  p->net_turns = 0;
  p->laps_done++;
  if (p->dir == EXPLORE_SPIRAL_UP) {
    if (p->lap < cfg->spiral_laps) {
      p->lap++;
    } else {
      p->dir = EXPLORE_SPIRAL_DOWN;
      if (p->lap > 1u) {
        p->lap--;
      }
    }
  } else {
    if (p->lap > 1u) {
      p->lap--;
    } else {
      p->dir = EXPLORE_SPIRAL_UP;
      if (p->lap < cfg->spiral_laps) {
        p->lap++;
      }
    }
  }
}

void explore_spiral_step(explore_spiral_t *p, const explore_config_t *cfg, const explore_sense_t *s,
                         explore_cmd_t *cmd) {
  explore_wall_params_t par = explore_spiral_params(cfg, p->lap);
  explore_wall_event_t ev = explore_wall_step(&p->wall, cfg, &par, s, cmd);
  if (ev == EXPLORE_WALL_EV_TURN_AWAY) {
    p->net_turns++;
    if (p->net_turns >= cfg->spiral_turns_per_lap) {
      next_lap(p, cfg);
    }
  } else if (ev == EXPLORE_WALL_EV_TURN_TOWARD && p->net_turns > 0u) {
    p->net_turns--;
  }
  // Centre reached: the lap distance no longer fits between the side walls; head back out.
  if (p->dir == EXPLORE_SPIRAL_UP && p->lap > 1u && p->wall.state == EXPLORE_WALL_FOLLOW &&
      s->range_m[EXPLORE_TOF_LEFT] + s->range_m[EXPLORE_TOF_RIGHT] < 2.0f * par.distance_m) {
    p->dir = EXPLORE_SPIRAL_DOWN;
    p->lap--;
    p->net_turns = 0;
    p->laps_done++;
  }
}

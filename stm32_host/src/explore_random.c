#include "explore/explore_random.h"

#include "explore/explore_math.h"

void explore_random_reset(explore_random_t *p, const explore_config_t *cfg) {
  p->state = EXPLORE_RANDOM_FORWARD;
  p->front_ms = 0;
  p->last_turn_deg = 0.0f;
  p->turns = 0;
  p->turn.target_deg = 0.0f;
  p->turn.done_deg = 0.0f;
  p->turn.last_yaw_deg = 0.0f;
  p->turn.elapsed_ms = 0;
  p->turn.timeout_ms = 0;
  rng_seed(&p->rng, cfg->seed);
}

// Lateral push away from close side walls, bounded by side_speed_mps; in a corridor narrower
// than twice side_distance_m the drone moves toward the freer side.
static float side_push(const explore_config_t *cfg, const explore_sense_t *s) {
  bool left = s->range_m[EXPLORE_TOF_LEFT] < cfg->side_distance_m;
  bool right = s->range_m[EXPLORE_TOF_RIGHT] < cfg->side_distance_m;
  if (left && right) {
    float d = s->range_m[EXPLORE_TOF_LEFT] - s->range_m[EXPLORE_TOF_RIGHT];
    return d > 0.0f ? cfg->side_speed_mps : (d < 0.0f ? -cfg->side_speed_mps : 0.0f);
  }
  if (left) {
    return -cfg->side_speed_mps;
  }
  if (right) {
    return cfg->side_speed_mps;
  }
  return 0.0f;
}

void explore_random_step(explore_random_t *p, const explore_config_t *cfg, const explore_sense_t *s,
                         explore_cmd_t *cmd) {
  cmd->vx = 0.0f;
  cmd->vy = 0.0f;
  cmd->yaw_rate_dps = 0.0f;
  switch (p->state) {
    case EXPLORE_RANDOM_FORWARD:
      p->front_ms = explore_hold_ms(
          p->front_ms, s->range_m[EXPLORE_TOF_FRONT] < cfg->front_threshold_m, s->dt_ms);
      if (p->front_ms > cfg->confirm_ms) {
        float mag = rng_uniform_range(&p->rng, cfg->random_min_deg, cfg->random_max_deg);
        float angle = (rng_next_u32(&p->rng) & 1u) != 0u ? mag : -mag;
        p->last_turn_deg = angle;
        p->turns++;
        p->front_ms = 0;
        explore_turn_begin(&p->turn, angle, s->yaw_deg, cfg);
        p->state = EXPLORE_RANDOM_TURN;
        // Stop now; the turn itself starts on the next step.
        break;
      }
      cmd->vx = cfg->speed_mps;
      cmd->vy = side_push(cfg, s);
      break;
    case EXPLORE_RANDOM_TURN:
      if (explore_turn_step(&p->turn, s->yaw_deg, s->dt_ms, cfg, &cmd->yaw_rate_dps)) {
        p->state = EXPLORE_RANDOM_FORWARD;
      }
      break;
  }
}

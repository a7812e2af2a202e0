#include "explore/explore_rotate.h"

#include "explore/explore_math.h"
#include "scout/angle.h"

#define ROTATE_STEP_DEG 45.0f

static void begin_scan(explore_rotate_t *p, const explore_sense_t *s) {
  p->state = EXPLORE_ROTATE_SCAN_HOLD;
  p->index = 0;
  p->start_yaw_deg = s->yaw_deg;
  p->sum_m = 0.0f;
  p->samples = 0;
  p->hold_ms = 0;
}

void explore_rotate_reset(explore_rotate_t *p, const explore_sense_t *s) {
  for (int i = 0; i < EXPLORE_ROTATE_HEADINGS; ++i) {
    p->dist_m[i] = 0.0f;
  }
  p->best = 0;
  p->after_leg = false;
  p->front_ms = 0;
  p->x0 = s->x;
  p->y0 = s->y;
  p->scans = 0;
  p->turn.target_deg = 0.0f;
  p->turn.done_deg = 0.0f;
  p->turn.last_yaw_deg = s->yaw_deg;
  p->turn.elapsed_ms = 0;
  p->turn.timeout_ms = 0;
  begin_scan(p, s);
}

static uint8_t pick_best(const explore_rotate_t *p, const explore_config_t *cfg) {
  uint8_t best = 0;
  float best_m = -1.0f;
  for (uint8_t i = 0; i < EXPLORE_ROTATE_HEADINGS; ++i) {
    // Heading 4 points back along the leg just flown.
    if (cfg->rotate_ignore_back && p->after_leg && i == EXPLORE_ROTATE_HEADINGS / 2) {
      continue;
    }
    if (p->dist_m[i] > best_m) {
      best_m = p->dist_m[i];
      best = i;
    }
  }
  return best;
}

void explore_rotate_step(explore_rotate_t *p, const explore_config_t *cfg, const explore_sense_t *s,
                         explore_cmd_t *cmd) {
  cmd->vx = 0.0f;
  cmd->vy = 0.0f;
  cmd->yaw_rate_dps = 0.0f;
  switch (p->state) {
    case EXPLORE_ROTATE_SCAN_HOLD:
      p->sum_m += s->range_m[EXPLORE_TOF_FRONT];
      p->samples++;
      p->hold_ms += s->dt_ms;
      if (p->hold_ms >= cfg->rotate_hold_ms) {
        p->dist_m[p->index] = p->sum_m / (float)p->samples;
        p->index++;
        p->sum_m = 0.0f;
        p->samples = 0;
        p->hold_ms = 0;
        if (p->index < EXPLORE_ROTATE_HEADINGS) {
          // Aim at the absolute heading so that the turn tolerance does not accumulate.
          float goal = angle_wrap_deg(p->start_yaw_deg + ROTATE_STEP_DEG * (float)p->index);
          explore_turn_begin(&p->turn, angle_diff_deg(goal, s->yaw_deg), s->yaw_deg, cfg);
          p->state = EXPLORE_ROTATE_SCAN_TURN;
        } else {
          p->scans++;
          p->best = pick_best(p, cfg);
          float goal = angle_wrap_deg(p->start_yaw_deg + ROTATE_STEP_DEG * (float)p->best);
          explore_turn_begin(&p->turn, angle_diff_deg(goal, s->yaw_deg), s->yaw_deg, cfg);
          p->state = EXPLORE_ROTATE_TURN_TO_BEST;
        }
      }
      break;
    case EXPLORE_ROTATE_SCAN_TURN:
      if (explore_turn_step(&p->turn, s->yaw_deg, s->dt_ms, cfg, &cmd->yaw_rate_dps)) {
        p->state = EXPLORE_ROTATE_SCAN_HOLD;
      }
      break;
    case EXPLORE_ROTATE_TURN_TO_BEST:
      if (explore_turn_step(&p->turn, s->yaw_deg, s->dt_ms, cfg, &cmd->yaw_rate_dps)) {
        p->x0 = s->x;
        p->y0 = s->y;
        p->front_ms = 0;
        p->state = EXPLORE_ROTATE_LEG;
      }
      break;
    case EXPLORE_ROTATE_LEG: {
      float dx = s->x - p->x0;
      float dy = s->y - p->y0;
      p->front_ms = explore_hold_ms(
          p->front_ms, s->range_m[EXPLORE_TOF_FRONT] < cfg->front_threshold_m, s->dt_ms);
      if (p->front_ms > cfg->confirm_ms || angle_sqrtf(dx * dx + dy * dy) >= cfg->rotate_leg_m) {
        p->hold_ms = 0;
        p->state = EXPLORE_ROTATE_LEG_HOLD;
        break;
      }
      cmd->vx = cfg->speed_mps;
      break;
    }
    case EXPLORE_ROTATE_LEG_HOLD:
      p->hold_ms += s->dt_ms;
      if (p->hold_ms >= cfg->rotate_hold_ms) {
        begin_scan(p, s);
        p->after_leg = true;
      }
      break;
  }
}

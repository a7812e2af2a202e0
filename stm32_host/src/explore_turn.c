#include "explore/explore_turn.h"

#include "explore/explore_math.h"
#include "scout/angle.h"

void explore_turn_begin(explore_turn_t *t, float angle_deg, float yaw_deg,
                        const explore_config_t *cfg) {
  angle_deg = explore_clamp_finitef(angle_deg, 360.0f);
  t->target_deg = angle_deg;
  t->done_deg = 0.0f;
  t->last_yaw_deg = yaw_deg;
  t->elapsed_ms = 0;
  // Three times the nominal duration plus 2 s: a yaw estimate that does not follow the command
  // must not keep the drone spinning forever.
  float nominal_ms = explore_absf(angle_deg) / cfg->turn_rate_dps * 1000.0f;
  t->timeout_ms = (uint32_t)(3.0f * nominal_ms) + 2000u;
}

bool explore_turn_step(explore_turn_t *t, float yaw_deg, uint32_t dt_ms,
                       const explore_config_t *cfg, float *rate_dps) {
  t->done_deg += angle_diff_deg(yaw_deg, t->last_yaw_deg);
  t->last_yaw_deg = yaw_deg;
  t->elapsed_ms += dt_ms;
  float sign = t->target_deg < 0.0f ? -1.0f : 1.0f;
  float remaining = sign * (t->target_deg - t->done_deg);
  if (remaining <= cfg->turn_tolerance_deg || t->elapsed_ms > t->timeout_ms) {
    *rate_dps = 0.0f;
    return true;
  }
  // The cap first, then the floor (the floor wins should a configuration invert them).
  float rate = explore_maxf(explore_minf(cfg->turn_gain * remaining, cfg->turn_rate_dps),
                            cfg->turn_min_rate_dps);
  // The last step asks for exactly what is left, so the turns do not leave a systematic
  // residue that would add up over a mission.
  float step_s = (float)(dt_ms > 0u ? dt_ms : cfg->step_period_ms) * 0.001f;
  if (rate * step_s > remaining) {
    rate = remaining / step_s;
  }
  *rate_dps = sign * rate;
  return false;
}

// Configuration defaults and their check, apart from the step so that the mission code reads
// as the stages it runs.
#include <stddef.h>

#include "explore/explore.h"
#include "explore/explore_math.h"

#define REQUIRED_DEFAULT                                                    \
  (EXPLORE_TOF_BIT(EXPLORE_TOF_FRONT) | EXPLORE_TOF_BIT(EXPLORE_TOF_LEFT) | \
   EXPLORE_TOF_BIT(EXPLORE_TOF_RIGHT))

void explore_config_default(explore_config_t *c) {
  if (c == NULL) {
    return;
  }
  c->policy = EXPLORE_POLICY_RANDOM;
  c->speed_mps = 0.5f;
  c->seed = 1u;
  c->mission_time_s = 180.0f;
  c->step_period_ms = 20u;

  c->takeoff_height_m = 0.5f;
  c->climb_rate_mps = 0.3f;
  c->land_rate_mps = 0.2f;
  c->height_tol_m = 0.05f;
  c->landed_height_m = 0.08f;
  c->takeoff_timeout_s = 6.0f;
  c->max_speed_mps = 1.2f;
  c->max_yaw_rate_dps = 120.0f;
  c->max_height_m = 1.5f;

  c->max_range_mm = 4000u;
  c->required_tof_mask = (uint8_t)REQUIRED_DEFAULT;
  c->stale_ms = 300u;
  c->dead_ms = 2000u;
  c->confirm_ms = 150u;

  c->guard_distance_m = 0.25f;
  c->guard_release_m = 0.35f;
  c->guard_speed_mps = 0.3f;

  c->low_battery_v = 3.2f;
  c->battery_low_ms = 2000u;
  c->max_abs_position_m = 100.0f;
  c->max_abs_velocity_mps = 5.0f;
  c->estimate_bad_ms = 1000u;
  c->time_fault_steps = 25u;
  c->emergency_descent_mps = 0.3f;

  c->turn_rate_dps = 90.0f;
  c->turn_min_rate_dps = 15.0f;
  c->turn_gain = 3.0f;
  c->turn_tolerance_deg = 0.2f;

  c->front_threshold_m = 1.0f;
  c->side_distance_m = 0.6f;
  c->side_speed_mps = 0.2f;
  c->random_min_deg = 90.0f;
  c->random_max_deg = 180.0f;

  c->wall_side = EXPLORE_SIDE_LEFT;
  c->wall_distance_m = 0.5f;
  c->wall_tolerance_m = 0.05f;
  c->wall_gain = 1.0f;
  c->wall_slope_max = 0.2f;
  c->wall_slope_min_mps = 0.05f;
  c->wall_indentation_m = 0.5f;
  c->wall_advance_m = 0.3f;
  c->wall_reacquire_m = 1.0f;
  c->wall_align_window_m = 0.3f;
  c->wall_align_deadband_deg = 1.0f;
  c->wall_align_gain = 2.0f;
  c->wall_align_rate_dps = 15.0f;

  c->spiral_start_m = 0.5f;
  c->spiral_step_m = 0.5f;
  c->spiral_laps = 4u;
  c->spiral_turns_per_lap = 4u;

  c->rotate_hold_ms = 500u;
  c->rotate_leg_m = 2.0f;
  c->rotate_ignore_back = true;

  c->frontier_cell_m = 0.5f;
  c->frontier_clearance_m = 0.4f;
  c->frontier_stop_m = 0.3f;
  c->frontier_brake_gain = 2.0f;
}

scout_status_t explore_config_check(const explore_config_t *c, const char **field) {
  const char *bad = NULL;
#define CHECK(cond, name)       \
  if (bad == NULL && !(cond)) { \
    bad = name;                 \
  }
// The field name is the message: CHECK_RANGE(speed_mps, ...) reports "speed_mps".
#define CHECK_RANGE(f, lo, hi) CHECK(explore_in_rangef(c->f, (lo), (hi)), #f)
  if (c == NULL) {
    bad = "cfg";
  } else {
    CHECK((unsigned)c->policy < (unsigned)EXPLORE_POLICY_COUNT, "policy");
    CHECK_RANGE(max_speed_mps, 0.01f, 5.0f);
    CHECK_RANGE(speed_mps, 0.01f, c->max_speed_mps);
    CHECK_RANGE(mission_time_s, 1.0f, 86400.0f);
    CHECK(c->step_period_ms >= 1u && c->step_period_ms <= 1000u, "step_period_ms");
    CHECK_RANGE(max_height_m, 0.1f, 10.0f);
    CHECK_RANGE(takeoff_height_m, 0.1f, c->max_height_m);
    CHECK_RANGE(climb_rate_mps, 0.01f, 2.0f);
    CHECK_RANGE(land_rate_mps, 0.01f, 2.0f);
    CHECK_RANGE(emergency_descent_mps, 0.01f, 2.0f);
    CHECK_RANGE(height_tol_m, 0.0f, c->takeoff_height_m);
    CHECK_RANGE(landed_height_m, 0.0f, c->takeoff_height_m);
    CHECK_RANGE(takeoff_timeout_s, 0.1f, 600.0f);
    CHECK_RANGE(max_yaw_rate_dps, 1.0f, 1000.0f);
    CHECK(c->max_range_mm >= 100u && c->max_range_mm < EXPLORE_RANGE_NO_READING, "max_range_mm");
    CHECK((c->required_tof_mask & ~0x1Fu) == 0u, "required_tof_mask");
    CHECK(c->stale_ms >= 1u && c->stale_ms < c->dead_ms, "stale_ms");
    CHECK(c->dead_ms <= 600000u, "dead_ms");
    CHECK(c->confirm_ms <= 10000u, "confirm_ms");
    CHECK_RANGE(guard_distance_m, 0.0f, 2.0f);
    CHECK_RANGE(guard_release_m, c->guard_distance_m, 3.0f);
    CHECK_RANGE(guard_speed_mps, 0.0f, c->max_speed_mps);
    CHECK_RANGE(low_battery_v, 0.0f, EXPLORE_BATTERY_MAX_V);
    CHECK(c->battery_low_ms <= 600000u, "battery_low_ms");
    CHECK_RANGE(max_abs_position_m, 1.0f, 10000.0f);
    CHECK_RANGE(max_abs_velocity_mps, 0.1f, 100.0f);
    CHECK(c->estimate_bad_ms <= 600000u, "estimate_bad_ms");
    CHECK(c->time_fault_steps >= 1u, "time_fault_steps");
    CHECK_RANGE(turn_rate_dps, 1.0f, c->max_yaw_rate_dps);
    CHECK_RANGE(turn_min_rate_dps, 0.1f, c->turn_rate_dps);
    CHECK_RANGE(turn_gain, 0.0f, 100.0f);
    CHECK_RANGE(turn_tolerance_deg, 0.01f, 45.0f);
    CHECK_RANGE(front_threshold_m, 0.05f, 4.0f);
    CHECK_RANGE(side_distance_m, 0.0f, 4.0f);
    CHECK_RANGE(side_speed_mps, 0.0f, c->max_speed_mps);
    CHECK_RANGE(random_min_deg, 0.0f, 360.0f);
    CHECK_RANGE(random_max_deg, c->random_min_deg, 360.0f);
    CHECK(c->wall_side == EXPLORE_SIDE_LEFT || c->wall_side == EXPLORE_SIDE_RIGHT, "wall_side");
    CHECK_RANGE(wall_distance_m, 0.05f, 3.5f);
    CHECK_RANGE(wall_tolerance_m, 0.0f, 1.0f);
    CHECK_RANGE(wall_gain, 0.0f, 100.0f);
    CHECK_RANGE(wall_slope_max, 0.01f, 10.0f);
    CHECK_RANGE(wall_slope_min_mps, 0.0f, c->max_speed_mps);
    CHECK_RANGE(wall_indentation_m, 0.05f, 3.0f);
    CHECK_RANGE(wall_advance_m, 0.0f, 5.0f);
    CHECK_RANGE(wall_reacquire_m, 0.05f, 10.0f);
    CHECK_RANGE(wall_align_window_m, 0.05f, 5.0f);
    CHECK_RANGE(wall_align_deadband_deg, 0.0f, 45.0f);
    CHECK_RANGE(wall_align_gain, 0.0f, 100.0f);
    CHECK_RANGE(wall_align_rate_dps, 0.0f, c->max_yaw_rate_dps);
    CHECK_RANGE(spiral_start_m, 0.05f, 3.5f);
    CHECK_RANGE(spiral_step_m, 0.0f, 3.0f);
    CHECK(c->spiral_laps >= 1u && c->spiral_laps <= 15u, "spiral_laps");
    CHECK(c->spiral_turns_per_lap >= 1u, "spiral_turns_per_lap");
    CHECK(c->rotate_hold_ms >= 1u && c->rotate_hold_ms <= 60000u, "rotate_hold_ms");
    CHECK_RANGE(rotate_leg_m, 0.05f, 100.0f);
    CHECK_RANGE(frontier_cell_m, 0.2f, 1.0f);
    CHECK_RANGE(frontier_clearance_m, 0.0f, 1.0f);
    CHECK_RANGE(frontier_stop_m, 0.0f, 2.0f);
    CHECK_RANGE(frontier_brake_gain, 0.0f, 100.0f);
  }
#undef CHECK_RANGE
#undef CHECK
  if (field != NULL) {
    *field = bad;
  }
  return bad == NULL ? SCOUT_OK : SCOUT_ERR_ARG;
}

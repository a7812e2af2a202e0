#include "tests.h"
#include "unit.h"

static const ut_case_t k_cases[] = {
    UT_CASE(test_tof_classify),
    UT_CASE(test_tof_health),
    UT_CASE(test_turn_crosses_180),
    UT_CASE(test_turn_timeout),
    UT_CASE(test_guard),
    UT_CASE(test_random_turns),
    UT_CASE(test_random_seeded),
    UT_CASE(test_random_side_push),
    UT_CASE(test_wall_holds_distance),
    UT_CASE(test_wall_lost_wall),
    UT_CASE(test_wall_aligns_heading),
    UT_CASE(test_wall_follows_recess),
    UT_CASE(test_wall_door_frame),
    UT_CASE(test_spiral_laps),
    UT_CASE(test_spiral_centre),
    UT_CASE(test_rotate_scan_and_leg),
    UT_CASE(test_rotate_leg_watches_front),
    UT_CASE(test_rotate_ignores_back),
    UT_CASE(test_supervisor_table),
    UT_CASE(test_config_check),
    UT_CASE(test_mission_timer),
    UT_CASE(test_stale_hover_and_recover),
    UT_CASE(test_dead_sensor_lands),
    UT_CASE(test_far_is_not_dead),
    UT_CASE(test_collision_guard),
    UT_CASE(test_battery_low_lands),
    UT_CASE(test_time_backwards),
    UT_CASE(test_bad_estimate),
    UT_CASE(test_null_input),
    UT_CASE(test_clock_wrap),
    UT_CASE(test_full_missions),
    UT_CASE(test_set_config),
    UT_CASE(test_realistic_missions),
    UT_CASE(test_frontier_grid),
    UT_CASE(test_frontier_search),
    UT_CASE(test_frontier_states),
    UT_CASE(test_frontier_blocked),
    UT_CASE(test_frontier_livelock),
    UT_CASE(test_frontier_mission),
};

int main(void) {
  return ut_run("explore", k_cases, UT_COUNT(k_cases));
}

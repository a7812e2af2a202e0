// Test cases of the exploration library (one declaration per case).
#ifndef EXPLORE_TESTS_H
#define EXPLORE_TESTS_H

void test_tof_classify(void);
void test_tof_health(void);
void test_turn_crosses_180(void);
void test_turn_timeout(void);
void test_guard(void);
void test_edge(void);
void test_edge_ramp(void);
void test_random_turns(void);
void test_random_seeded(void);
void test_random_side_push(void);
void test_wall_holds_distance(void);
void test_wall_lost_wall(void);
void test_wall_aligns_heading(void);
void test_wall_follows_recess(void);
void test_wall_door_frame(void);
void test_spiral_laps(void);
void test_spiral_centre(void);
void test_rotate_scan_and_leg(void);
void test_rotate_leg_watches_front(void);
void test_rotate_ignores_back(void);
void test_supervisor_table(void);
void test_config_check(void);
void test_mission_timer(void);
void test_stale_hover_and_recover(void);
void test_dead_sensor_lands(void);
void test_far_is_not_dead(void);
void test_collision_guard(void);
void test_battery_low_lands(void);
void test_time_backwards(void);
void test_bad_estimate(void);
void test_null_input(void);
void test_clock_wrap(void);
void test_full_missions(void);
void test_set_config(void);
void test_realistic_missions(void);
void test_frontier_grid(void);
void test_frontier_search(void);
void test_frontier_states(void);
void test_frontier_blocked(void);
void test_frontier_livelock(void);
void test_frontier_mission(void);

#endif

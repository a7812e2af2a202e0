/// @file explore.h
/// Public interface of the STM32 exploration library (libexplore.a): the four bio-inspired
/// policies of the paper, the frontier policy, and the mission supervisor, as one pure step
/// function called at a fixed rate. No I/O, no globals, no heap: all state lives in the
/// caller-owned explore_t.
///
/// Frames and units: body frame x forward, y left; yaw in degrees, counter-clockwise positive;
/// distances in metres unless the name says _mm; times in milliseconds.
///
/// Use: explore_config_default(&cfg); change fields; explore_init(&ex, &cfg) (checks the
/// configuration); explore_start(&ex); then every cfg.step_period_ms call explore_step(&ex, &in)
/// and send the returned setpoint while out.motors_on. explore_stop() lands at any time.
/// The types (inputs, outputs, config) are in explore_types.h, included here.
#ifndef EXPLORE_EXPLORE_H
#define EXPLORE_EXPLORE_H

#include <stdbool.h>
#include <stdint.h>

#include "scout/status.h"
#include "explore/explore_types.h"
#include "explore/explore_tof.h"
#include "explore/explore_guard.h"
#include "explore/explore_edge.h"
#include "explore/explore_random.h"
#include "explore/explore_wall.h"
#include "explore/explore_spiral.h"
#include "explore/explore_rotate.h"
#include "explore/explore_frontier.h"
#include "explore/explore_supervisor.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Highest plausible battery reading (one LiPo cell), V: the battery check treats a reading
/// above it as low, and low_battery_v must not exceed it.
#define EXPLORE_BATTERY_MAX_V 5.0f

/// Counters exposed to the logs.
typedef struct explore_counters {
  uint32_t steps;         ///< explore_step() calls
  uint32_t turns;         ///< policy turns started
  uint32_t guard;         ///< collision-guard activations
  uint32_t hovers;        ///< entries into hover (stale data, bad estimate, time fault)
  uint32_t input_faults;  ///< steps with non-finite / out-of-range inputs or a NULL input
  uint32_t time_faults;   ///< steps whose time went backwards
} explore_counters_t;

/// The whole state of the library (caller-owned; treat as opaque, read it only for logs).
typedef struct explore {
  explore_config_t cfg;
  explore_mode_t mode;
  bool start_req, stop_req;
  bool have_time;       ///< last_ms is valid
  uint32_t last_ms;     ///< time of the previous step
  uint32_t mission_ms;  ///< time since explore_start()
  uint32_t mode_ms;     ///< time in the current mode
  uint32_t est_bad_ms;  ///< time the estimate has been bad
  uint32_t batt_low_ms;
  uint32_t back_steps;  ///< consecutive steps with time going backwards
  uint32_t ground_ms;   ///< time spent with the height setpoint at 0 (land, emergency)
  bool battery_low;     ///< latched
  bool fatal;           ///< latched
  float z_sp;           ///< current height setpoint, m
  explore_tof_t tof[EXPLORE_TOF_COUNT];
  explore_guard_t guard;
  explore_edge_t edge;  ///< corners seen leaving a cone (explore_edge.h)
  union {
    explore_random_t random;
    explore_wall_t wall;
    explore_spiral_t spiral;
    explore_rotate_t rotate;
    explore_frontier_t frontier;
  } policy;
  bool policy_ready;  ///< the policy state was reset for this flight
  explore_counters_t counters;
  explore_output_t last_out;
} explore_t;

/// Fills cfg with the defaults (paper / release values, see explore_types.h).
void explore_config_default(explore_config_t *cfg);

/// Checks a configuration; SCOUT_OK or SCOUT_ERR_ARG (NULL, non-finite, negative or
/// inconsistent values). *field, if not NULL, receives the name of the first bad field.
scout_status_t explore_config_check(const explore_config_t *cfg, const char **field);

/// Resets ex with a copy of cfg (mode idle). SCOUT_ERR_ARG for a NULL pointer or a bad config
/// (then ex is left in the emergency mode with motors off, so that stepping it stays safe).
scout_status_t explore_init(explore_t *ex, const explore_config_t *cfg);

/// Replaces the configuration of an initialised ex on the ground (idle or landed), keeping what
/// it knows about the sensors, the battery and the clock (a sensor found dead stays dead).
/// SCOUT_ERR_ARG for NULL or a bad config (*field as in explore_config_check), SCOUT_ERR_STATE
/// when not on the ground; ex is unchanged on error.
scout_status_t explore_set_config(explore_t *ex, const explore_config_t *cfg, const char **field);

/// Requests a mission: idle / landed -> takeoff -> explore (taken at the next step).
void explore_start(explore_t *ex);
/// Requests a landing from any airborne mode (taken at the next step).
void explore_stop(explore_t *ex);

/// One control step. Always returns finite values within the configured limits; on any bad
/// input the output is the safe one of the current mode (hover, land or motors off).
explore_output_t explore_step(explore_t *ex, const explore_input_t *in);

/// Stable name of a policy ("random", "wall", "spiral", "rotate", "frontier"); "unknown"
/// otherwise.
const char *explore_policy_name(explore_policy_id_t policy);

#ifdef __cplusplus
}
#endif
#endif

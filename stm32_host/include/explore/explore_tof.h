/// @file explore_tof.h
/// Classification of Multi-ranger readings and per-sensor health tracking.
/// A reading is valid (a target at range_mm), far (the sensor sees nothing within range: the
/// 32767 value, an out-of-bounds / no-signal status, or a range beyond max_range_mm), invalid
/// (a status that says nothing about the distance), or stale (older than stale_ms). A sensor
/// whose last usable (valid or far) reading is older than stale_ms is stale, older than dead_ms
/// dead: a far wall and a dead sensor are not the same thing.
#ifndef EXPLORE_EXPLORE_TOF_H
#define EXPLORE_EXPLORE_TOF_H

#include "explore/explore_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/// A port whose readings carry no measurement time (the Crazyflie's range log) treats a range
/// value that has not changed for this long as frozen, an old reading whatever it claims (the
/// library's classification then makes the sensor stale and dead as for a silent one), ms.
/// Real VL53L1x readings change by a few mm from one measurement to the next, so 5 identical
/// ones at 10 Hz do not happen; 0.5 s of flight on a frozen front range at 1 m/s still leaves the
/// collision guard room to stop (3 s did not: docs/sim.md, "Faults").
#define EXPLORE_TOF_FROZEN_MS 500u

typedef enum explore_tof_class {
  EXPLORE_TOF_VALID = 0,
  EXPLORE_TOF_FAR = 1,
  EXPLORE_TOF_INVALID = 2,
  EXPLORE_TOF_STALE = 3,
} explore_tof_class_t;

typedef enum explore_tof_health {
  EXPLORE_TOF_HEALTH_FRESH = 0,  ///< a usable reading within stale_ms
  EXPLORE_TOF_HEALTH_STALE = 1,  ///< none within stale_ms (but within dead_ms)
  EXPLORE_TOF_HEALTH_DEAD = 2,   ///< none within dead_ms
} explore_tof_health_t;

/// Health tracker of one sensor.
typedef struct explore_tof {
  uint32_t last_ok_ms;  ///< measurement time of the last usable reading (or of the reset)
  float range_m;        ///< last usable distance, m (far = max range)
  bool started;         ///< false until the first update after a reset
  bool have_ok;         ///< a usable reading arrived since the reset
  uint8_t last_class;   ///< explore_tof_class_t of the last reading
} explore_tof_t;

/// Classifies one reading. Never fails: unknown status codes are invalid.
explore_tof_class_t explore_tof_classify(const explore_tof_reading_t *r,
                                         const explore_config_t *cfg);

/// Forgets the history: the dead timer restarts at the next update.
void explore_tof_reset(explore_tof_t *t);

/// Feeds the reading of this step (taken age_ms before now_ms) and returns the sensor health.
explore_tof_health_t explore_tof_update(explore_tof_t *t, const explore_tof_reading_t *r,
                                        uint32_t now_ms, const explore_config_t *cfg);

#ifdef __cplusplus
}
#endif
#endif

#include "explore/explore_supervisor.h"

#define M(mode) ((uint8_t)(1u << (unsigned)(mode)))
#define AIRBORNE \
  (M(EXPLORE_MODE_TAKEOFF) | M(EXPLORE_MODE_EXPLORE) | M(EXPLORE_MODE_HOVER) | M(EXPLORE_MODE_LAND))
#define FLYING (M(EXPLORE_MODE_TAKEOFF) | M(EXPLORE_MODE_EXPLORE) | M(EXPLORE_MODE_HOVER))

#define COND_ALL                                                              \
  (EXPLORE_COND_START | EXPLORE_COND_STOP | EXPLORE_COND_AT_HEIGHT |          \
   EXPLORE_COND_TAKEOFF_TIMEOUT | EXPLORE_COND_TIMER | EXPLORE_COND_HOLD |    \
   EXPLORE_COND_SENSOR_DEAD | EXPLORE_COND_BATTERY_LOW | EXPLORE_COND_FATAL | \
   EXPLORE_COND_ON_GROUND)

// The table stores modes as bits of a uint8_t and conditions in uint16_t fields.
_Static_assert(EXPLORE_MODE_COUNT <= 8, "from_modes (uint8_t) needs one bit per explore_mode_t");
_Static_assert(sizeof(((explore_supervisor_rule_t *)0)->from_modes) == 1, "from_modes is 8 bits");
_Static_assert(EXPLORE_MODE_EMERGENCY < EXPLORE_MODE_COUNT, "the fault mode is a table mode");
_Static_assert(COND_ALL <= UINT16_MAX, "every condition bit fits all_of / any_of / none_of");
_Static_assert(sizeof(((explore_supervisor_rule_t *)0)->all_of) == 2 &&
                   sizeof(((explore_supervisor_rule_t *)0)->any_of) == 2 &&
                   sizeof(((explore_supervisor_rule_t *)0)->none_of) == 2,
               "condition fields are 16 bits");

// Order matters: the first matching rule wins, so faults come before progress.
static const explore_supervisor_rule_t k_rules[] = {
    {AIRBORNE, EXPLORE_COND_FATAL, 0, 0, EXPLORE_MODE_EMERGENCY},
    {M(EXPLORE_MODE_IDLE) | M(EXPLORE_MODE_LANDED), EXPLORE_COND_START, 0,
     EXPLORE_COND_FATAL | EXPLORE_COND_BATTERY_LOW | EXPLORE_COND_SENSOR_DEAD,
     EXPLORE_MODE_TAKEOFF},
    {FLYING, 0,
     EXPLORE_COND_STOP | EXPLORE_COND_TIMER | EXPLORE_COND_SENSOR_DEAD | EXPLORE_COND_BATTERY_LOW |
         EXPLORE_COND_TAKEOFF_TIMEOUT,
     0, EXPLORE_MODE_LAND},
    {M(EXPLORE_MODE_TAKEOFF), EXPLORE_COND_AT_HEIGHT, 0, EXPLORE_COND_HOLD, EXPLORE_MODE_EXPLORE},
    {M(EXPLORE_MODE_TAKEOFF), EXPLORE_COND_AT_HEIGHT | EXPLORE_COND_HOLD, 0, 0, EXPLORE_MODE_HOVER},
    {M(EXPLORE_MODE_EXPLORE), EXPLORE_COND_HOLD, 0, 0, EXPLORE_MODE_HOVER},
    {M(EXPLORE_MODE_HOVER), 0, 0, EXPLORE_COND_HOLD, EXPLORE_MODE_EXPLORE},
    {M(EXPLORE_MODE_LAND), EXPLORE_COND_ON_GROUND, 0, 0, EXPLORE_MODE_LANDED},
};

explore_mode_t explore_supervisor_next(explore_mode_t mode, uint32_t conds) {
  if ((unsigned)mode >= (unsigned)EXPLORE_MODE_COUNT) {
    return EXPLORE_MODE_EMERGENCY;
  }
  for (unsigned i = 0; i < sizeof(k_rules) / sizeof(k_rules[0]); ++i) {
    const explore_supervisor_rule_t *r = &k_rules[i];
    if ((r->from_modes & M(mode)) == 0u) {
      continue;
    }
    if ((conds & r->all_of) != r->all_of) {
      continue;
    }
    if (r->any_of != 0u && (conds & r->any_of) == 0u) {
      continue;
    }
    if ((conds & r->none_of) != 0u) {
      continue;
    }
    return r->next;
  }
  return mode;
}

const char *explore_mode_name(explore_mode_t mode) {
  switch (mode) {
    case EXPLORE_MODE_IDLE:
      return "idle";
    case EXPLORE_MODE_TAKEOFF:
      return "takeoff";
    case EXPLORE_MODE_EXPLORE:
      return "explore";
    case EXPLORE_MODE_HOVER:
      return "hover";
    case EXPLORE_MODE_LAND:
      return "land";
    case EXPLORE_MODE_LANDED:
      return "landed";
    case EXPLORE_MODE_EMERGENCY:
      return "emergency";
    default:
      return "unknown";
  }
}

/// @file log.h
/// CI stand-in for src/modules/interface/log.h of crazyflie-firmware 2026.08 (commit 54f31e24):
/// the log variable API the scout app reads and the LOG_* macros, which emit the same table as
/// the firmware's: one const `struct log_s` array per group, in section ".log.<group>" (the
/// firmware's linker script keeps `.log` and `.log.*` between _log_start and _log_stop), opened
/// by a LOG_GROUP | LOG_START entry named after the group and closed by a LOG_GROUP | LOG_STOP
/// entry named "stop_<group>". (The firmware's UNIT_TEST_MODE variant, empty macros, is left out.)
#ifndef SCOUT_CF_LOG_H
#define SCOUT_CF_LOG_H

#include <stdbool.h>
#include <stdint.h>

/// Opaque id of a log variable, from logGetVarId(); 0xffff is invalid.
typedef uint16_t logVarId_t;

/// The id of variable `name` of log group `group`, or an invalid id (logVarIdIsValid()).
logVarId_t logGetVarId(const char *group, const char *name);

static inline bool logVarIdIsValid(logVarId_t varId) {
  return varId != 0xffffu;
}

/// The current value of a log variable, converted to float / int / unsigned int.
float logGetFloat(logVarId_t varid);
int logGetInt(logVarId_t varid);
unsigned int logGetUint(logVarId_t varid);

/// One entry of a log table (group marker or variable).
struct log_s {
  uint8_t type;   ///< LOG_* type, or LOG_GROUP | LOG_START / LOG_STOP
  char *name;     ///< variable or group name
  void *address;  ///< the variable (0 for group markers)
};

/* Variable types */
#define LOG_UINT8 1
#define LOG_UINT16 2
#define LOG_UINT32 3
#define LOG_INT8 4
#define LOG_INT16 5
#define LOG_INT32 6
#define LOG_FLOAT 7
#define LOG_FP16 8

/* Type flags and group markers */
#define LOG_CORE 0x20
#define LOG_GROUP 0x80
#define LOG_BY_FUNCTION 0x40
#define LOG_START 1
#define LOG_STOP 0

#define LOG_ADD(TYPE, NAME, ADDRESS) {.type = TYPE, .name = #NAME, .address = (void *)(ADDRESS)},
#define LOG_ADD_CORE(TYPE, NAME, ADDRESS) LOG_ADD(TYPE | LOG_CORE, NAME, ADDRESS)
#define LOG_ADD_GROUP(TYPE, NAME, ADDRESS) \
  {.type = TYPE, .name = #NAME, .address = (void *)(ADDRESS)},

#define LOG_GROUP_START(NAME)                                                                 \
  static const struct log_s __logs_##NAME[] __attribute__((section(".log." #NAME), used)) = { \
      LOG_ADD_GROUP(LOG_GROUP | LOG_START, NAME, 0x0)

#define LOG_GROUP_STOP(NAME)                            \
  LOG_ADD_GROUP(LOG_GROUP | LOG_STOP, stop_##NAME, 0x0) \
  }                                                     \
  ;

#endif

/// @file param.h
/// CI stand-in for src/modules/interface/param.h of crazyflie-firmware 2026.08 (commit
/// 54f31e24): `struct param_s` field for field and the PARAM_* macros, which emit the same table
/// as the firmware's: one (writable) `struct param_s` array per group in section
/// ".param.<group>" (kept by the firmware's linker script between _param_start and _param_stop),
/// opened by a PARAM_GROUP | PARAM_START entry named after the group and closed by a
/// PARAM_GROUP | PARAM_STOP entry named "stop_<group>". Like the firmware's, it includes
/// param_logic.h (paramVarId_t and the access functions).
#ifndef SCOUT_CF_PARAM_H
#define SCOUT_CF_PARAM_H

#include <stdint.h>

#include "param_logic.h"

/// One entry of a parameter table (group marker or variable).
struct param_s {
  uint8_t type;            ///< PARAM_* type bits, or PARAM_GROUP | PARAM_START / PARAM_STOP
  uint8_t extended_type;   ///< bits 8..15 of the type (PARAM_PERSISTENT)
  char *name;              ///< variable or group name
  void *address;           ///< the variable (0 for group markers)
  void (*callback)(void);  ///< called from the param task after a write, or 0
  void *(*getter)(void);   ///< returns the default value, or 0
};

/* Type bits */
#define PARAM_BYTES_MASK 0x03
#define PARAM_1BYTE 0x00
#define PARAM_2BYTES 0x01
#define PARAM_4BYTES 0x02
#define PARAM_8BYTES 0x03

#define PARAM_TYPE_MASK 0x0F
#define PARAM_TYPE_INT (0x00 << 2)
#define PARAM_TYPE_FLOAT (0x01 << 2)

#define PARAM_SIGNED (0x00 << 3)
#define PARAM_UNSIGNED (0x01 << 3)

#define PARAM_VARIABLE (0x00 << 7)
#define PARAM_GROUP (0x01 << 7)

#define PARAM_EXTENDED (1 << 4)
#define PARAM_CORE (1 << 5)
#define PARAM_RONLY (1 << 6)

/* Group markers */
#define PARAM_START 1
#define PARAM_STOP 0

/* Extended type bits */
#define PARAM_PERSISTENT (1 << 8)

#define PARAM_UINT8 (PARAM_1BYTE | PARAM_TYPE_INT | PARAM_UNSIGNED)
#define PARAM_INT8 (PARAM_1BYTE | PARAM_TYPE_INT | PARAM_SIGNED)
#define PARAM_UINT16 (PARAM_2BYTES | PARAM_TYPE_INT | PARAM_UNSIGNED)
#define PARAM_INT16 (PARAM_2BYTES | PARAM_TYPE_INT | PARAM_SIGNED)
#define PARAM_UINT32 (PARAM_4BYTES | PARAM_TYPE_INT | PARAM_UNSIGNED)
#define PARAM_INT32 (PARAM_4BYTES | PARAM_TYPE_INT | PARAM_SIGNED)
#define PARAM_FLOAT (PARAM_4BYTES | PARAM_TYPE_FLOAT | PARAM_SIGNED)

// A type above 0xFF (PARAM_PERSISTENT) sets PARAM_EXTENDED in `type` and its high byte in
// `extended_type`, as the firmware does.
#define PARAM_ADD_FULL(TYPE, NAME, ADDRESS, CALLBACK, DEFAULT_GETTER)             \
  {.type = ((TYPE) <= 0xFF) ? ((TYPE)&0xFF) : (((TYPE) | PARAM_EXTENDED) & 0xFF), \
   .extended_type = (((TYPE)&0xFF00) >> 8),                                       \
   .name = #NAME,                                                                 \
   .address = (void *)(ADDRESS),                                                  \
   .callback = (void (*)(void))CALLBACK,                                          \
   .getter = (void *(*)(void))DEFAULT_GETTER},

#define PARAM_ADD(TYPE, NAME, ADDRESS) PARAM_ADD_FULL(TYPE, NAME, ADDRESS, 0, 0)
/// CALLBACK runs in the param task after a write: it must not block.
#define PARAM_ADD_WITH_CALLBACK(TYPE, NAME, ADDRESS, CALLBACK) \
  PARAM_ADD_FULL(TYPE, NAME, ADDRESS, CALLBACK, 0)
#define PARAM_ADD_CORE(TYPE, NAME, ADDRESS) PARAM_ADD(TYPE | PARAM_CORE, NAME, ADDRESS)
#define PARAM_ADD_GROUP(TYPE, NAME, ADDRESS) \
  {.type = TYPE, .name = #NAME, .address = (void *)(ADDRESS), .callback = 0, .getter = 0},

#define PARAM_GROUP_START(NAME)                                                               \
  static struct param_s __params_##NAME[] __attribute__((section(".param." #NAME), used)) = { \
      PARAM_ADD_GROUP(PARAM_GROUP | PARAM_START, NAME, 0x0)

#define PARAM_GROUP_STOP(NAME)                                \
  PARAM_ADD_GROUP(PARAM_GROUP | PARAM_STOP, stop_##NAME, 0x0) \
  }                                                           \
  ;

#endif

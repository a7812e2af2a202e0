// Compile-time check of the firmware types the scout app shares with the firmware: sizes and
// offsets of crazyflie-firmware 2026.08 (tag 2026.08, commit
// 54f31e243a0b28b67efef5ba20dbb6d9890a5478), measured with arm-none-eabi-gcc 12.2 (-mcpu=cortex-m4
// -mfloat-abi=hard; AAPCS: 4-byte pointers, 1-byte enums) on the real headers, one file each as
// named below. Included by scout_app.c after the firmware headers, so it checks the real headers in
// a Kbuild build and fw_api/ in CI. The offsets that do not depend on the size of a pointer or an
// enum are checked on every target (the host test compiles the app too); the others on the
// Cortex-M4 only.
#ifndef SCOUT_CF_FW_LAYOUT_H
#define SCOUT_CF_FW_LAYOUT_H

#include <stddef.h>

/* src/modules/interface/stabilizer_types.h @ 54f31e24: quaternion_t has no timestamp */
_Static_assert(sizeof(attitude_t) == 16, "attitude_t: 16 bytes");
_Static_assert(sizeof(struct vec3_s) == 16, "vec3_s: 16 bytes");
_Static_assert(sizeof(quaternion_t) == 16, "quaternion_t: 16 bytes (no timestamp)");
_Static_assert(offsetof(setpoint_t, timestamp) == 0, "setpoint_t.timestamp at 0");
_Static_assert(offsetof(setpoint_t, attitude) == 4, "setpoint_t.attitude at 4");
_Static_assert(offsetof(setpoint_t, attitudeRate) == 20, "setpoint_t.attitudeRate at 20");
_Static_assert(offsetof(setpoint_t, attitudeQuaternion) == 36, "setpoint_t.attitudeQuaternion");
_Static_assert(offsetof(setpoint_t, thrust) == 52, "setpoint_t.thrust at 52");
_Static_assert(offsetof(setpoint_t, position) == 56, "setpoint_t.position at 56");
_Static_assert(offsetof(setpoint_t, velocity) == 72, "setpoint_t.velocity at 72");
_Static_assert(offsetof(setpoint_t, acceleration) == 88, "setpoint_t.acceleration at 88");
_Static_assert(offsetof(setpoint_t, jerk) == 104, "setpoint_t.jerk at 104");
_Static_assert(offsetof(setpoint_t, velocity_body) == 120, "setpoint_t.velocity_body at 120");

/* src/modules/interface/log.h @ 54f31e24 */
_Static_assert(sizeof(logVarId_t) == 2, "logVarId_t: uint16_t");
_Static_assert(offsetof(struct log_s, type) == 0, "log_s.type at 0");
_Static_assert((LOG_GROUP | LOG_START) == 0x81 && (LOG_GROUP | LOG_STOP) == 0x80,
               "log group markers 0x81 / 0x80");
_Static_assert(LOG_UINT8 == 1 && LOG_UINT16 == 2 && LOG_UINT32 == 3 && LOG_INT32 == 6 &&
                   LOG_FLOAT == 7,
               "log types");

/* src/modules/interface/param.h @ 54f31e24 */
_Static_assert(offsetof(struct param_s, type) == 0, "param_s.type at 0");
_Static_assert(offsetof(struct param_s, extended_type) == 1, "param_s.extended_type at 1");
_Static_assert((PARAM_GROUP | PARAM_START) == 0x81 && (PARAM_GROUP | PARAM_STOP) == 0x80,
               "param group markers 0x81 / 0x80");
_Static_assert(PARAM_UINT8 == 0x08 && PARAM_UINT32 == 0x0A && PARAM_FLOAT == 0x06, "param types");

/* src/modules/interface/param_logic.h @ 54f31e24: packed */
_Static_assert(sizeof(paramVarId_t) == 4 && _Alignof(paramVarId_t) == 1, "paramVarId_t packed");
_Static_assert(offsetof(paramVarId_t, id) == 0 && offsetof(paramVarId_t, index) == 2,
               "paramVarId_t.id at 0, index at 2");

/* src/modules/interface/cpx/cpx.h @ 54f31e24 */
_Static_assert(sizeof(((CPXPacket_t *)0)->data) == CPX_MAX_PAYLOAD_SIZE, "CPXPacket_t.data");
_Static_assert(offsetof(CPXPacket_t, data) == offsetof(CPXPacket_t, dataLength) + 2,
               "CPXPacket_t.data follows dataLength");

/* FreeRTOS portmacro.h (ARM_CM4F) and src/config/FreeRTOSConfig.h @ 54f31e24 */
_Static_assert(sizeof(TickType_t) == 4 && configTICK_RATE_HZ == 1000, "1 kHz 32-bit ticks");

#if defined(__ARM_EABI__) && __SIZEOF_POINTER__ == 4 && defined(__ARM_SIZEOF_MINIMAL_ENUM) && \
    __ARM_SIZEOF_MINIMAL_ENUM == 1
/* stabilizer_types.h: 1-byte stab_mode_t, so mode packs right after velocity_body */
_Static_assert(sizeof(stab_mode_t) == 1, "stab_mode_t: 1 byte");
_Static_assert(sizeof(setpoint_mode_t) == 7, "setpoint_mode_t: 7 bytes");
_Static_assert(offsetof(setpoint_t, mode) == 121, "setpoint_t.mode at 121");
_Static_assert(sizeof(setpoint_t) == 128, "setpoint_t: 128 bytes");
/* log.h */
_Static_assert(offsetof(struct log_s, name) == 4, "log_s.name at 4");
_Static_assert(offsetof(struct log_s, address) == 8, "log_s.address at 8");
_Static_assert(sizeof(struct log_s) == 12, "log_s: 12 bytes");
/* param.h */
_Static_assert(offsetof(struct param_s, name) == 4, "param_s.name at 4");
_Static_assert(offsetof(struct param_s, address) == 8, "param_s.address at 8");
_Static_assert(offsetof(struct param_s, callback) == 12, "param_s.callback at 12");
_Static_assert(offsetof(struct param_s, getter) == 16, "param_s.getter at 16");
_Static_assert(sizeof(struct param_s) == 20, "param_s: 20 bytes");
/* cpx/cpx.h: 1-byte enums */
_Static_assert(sizeof(CPXTarget_t) == 1 && sizeof(CPXFunction_t) == 1, "CPX enums: 1 byte");
_Static_assert(sizeof(CPXRouting_t) == 5, "CPXRouting_t: 5 bytes");
_Static_assert(offsetof(CPXRouting_t, lastPacket) == 2 && offsetof(CPXRouting_t, function) == 3 &&
                   offsetof(CPXRouting_t, version) == 4,
               "CPXRouting_t fields");
_Static_assert(offsetof(CPXPacket_t, dataLength) == 6, "CPXPacket_t.dataLength at 6");
_Static_assert(sizeof(CPXPacket_t) == 108, "CPXPacket_t: 108 bytes");
#endif

#endif

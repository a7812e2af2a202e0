/// @file crazyflie_fw_api.h
/// The part of the Crazyflie firmware API (bitcraze/crazyflie-firmware, release 2026.08) that
/// the scout app uses, declared with the firmware's own type names and signatures so that CI can
/// compile the app without the firmware. With the real firmware these declarations come from its
/// headers (app.h, commander.h, stabilizer_types.h, log.h, param.h, pm.h, FreeRTOS.h, task.h,
/// debug.h, cpx.h) and this folder is not on the include path. The PARAM / LOG macros here build a
/// plain table instead of the firmware's linker-section tables, with the same arguments.
#ifndef SCOUT_CRAZYFLIE_FW_API_H
#define SCOUT_CRAZYFLIE_FW_API_H

#include <stdbool.h>
#include <stdint.h>

/* --- FreeRTOS.h / task.h --- */
typedef uint32_t TickType_t;
#define configTICK_RATE_HZ 1000u
/// Blocks the calling task for xTicksToDelay ticks.
void vTaskDelay(const TickType_t xTicksToDelay);
/// Ticks since the scheduler started.
TickType_t xTaskGetTickCount(void);

/* --- app.h --- */
/// Entry point of the app task; must never return. (The firmware declares it `void appMain();`;
/// the prototype form is compatible and keeps -Wstrict-prototypes quiet.)
void appMain(void);

/* --- stabilizer_types.h --- */
typedef struct attitude_s {
  uint32_t timestamp;
  float roll;
  float pitch;
  float yaw;
} attitude_t;

struct vec3_s {
  uint32_t timestamp;
  float x;
  float y;
  float z;
};
typedef struct vec3_s point_t;
typedef struct vec3_s velocity_t;
typedef struct vec3_s acc_t;
typedef struct vec3_s jerk_t;

typedef struct quaternion_s {
  uint32_t timestamp;
  union {
    struct {
      float q0;
      float q1;
      float q2;
      float q3;
    };
    struct {
      float x;
      float y;
      float z;
      float w;
    };
  };
} quaternion_t;

typedef enum mode_e { modeDisable = 0, modeAbs, modeVelocity } stab_mode_t;

typedef struct {
  stab_mode_t x;
  stab_mode_t y;
  stab_mode_t z;
  stab_mode_t roll;
  stab_mode_t pitch;
  stab_mode_t yaw;
  stab_mode_t quat;
} setpoint_mode_t;

typedef struct setpoint_s {
  uint32_t timestamp;
  attitude_t attitude;      ///< deg
  attitude_t attitudeRate;  ///< deg/s
  quaternion_t attitudeQuaternion;
  float thrust;
  point_t position;     ///< m
  velocity_t velocity;  ///< m/s
  acc_t acceleration;   ///< m/s^2
  jerk_t jerk;          ///< m/s^3
  bool velocity_body;   ///< true if velocity is given in the body frame
  setpoint_mode_t mode;
} setpoint_t;

/* --- commander.h --- */
#define COMMANDER_PRIORITY_DISABLE 0
#define COMMANDER_PRIORITY_LOWEST 1
#define COMMANDER_PRIORITY_HIGHLEVEL 1
#define COMMANDER_PRIORITY_CRTP 2
#define COMMANDER_PRIORITY_EXTRX 3
/// The setpoint cannot be const: the commander writes its timestamp.
void commanderSetSetpoint(setpoint_t *setpoint, int priority);
/// Drops the current setpoint to the lowest priority so that any source can take over again.
void commanderRelaxPriority(void);

/* --- pm.h --- */
/// Battery voltage, V.
float pmGetBatteryVoltage(void);

/* --- debug.h --- */
int consolePrintf(const char *pString, ...);
#ifndef DEBUG_MODULE
#define DEBUG_MODULE "NULL"
#endif
#define DEBUG_PRINT(fmt, ...) consolePrintf(DEBUG_MODULE ": " fmt, ##__VA_ARGS__)

/* --- cpx.h (modules/interface/cpx/cpx.h: routing, packets, the APP message handler) --- */
#define CPX_VERSION (0)
typedef enum { CPX_T_STM32 = 1, CPX_T_ESP32 = 2, CPX_T_WIFI_HOST = 3, CPX_T_GAP8 = 4 } CPXTarget_t;

typedef enum {
  CPX_F_SYSTEM = 1,
  CPX_F_CONSOLE = 2,
  CPX_F_CRTP = 3,
  CPX_F_WIFI_CTRL = 4,
  CPX_F_APP = 5,
  CPX_F_TEST = 0x0E,
  CPX_F_BOOTLOADER = 0x0F,
  CPX_F_LAST
} CPXFunction_t;

/// Unpacked route of a packet (the wire form is the 2-byte CPXRoutingPacked_t).
typedef struct {
  CPXTarget_t destination;
  CPXTarget_t source;
  bool lastPacket;
  CPXFunction_t function;
  uint8_t version;
} CPXRouting_t;

#define CPX_HEADER_SIZE (2)
/// The largest MTU of any CPX link (bytes, route header included).
#define CPX_MAX_PAYLOAD_SIZE 100

typedef struct {
  CPXRouting_t route;
  uint16_t dataLength;  ///< bytes used in data
  uint8_t data[CPX_MAX_PAYLOAD_SIZE];
} CPXPacket_t;

/// Called from the firmware's CPX task for every packet of function CPX_F_APP to the STM32.
typedef void (*cpxAppMessageHandlerCallback_t)(const CPXPacket_t *cpxRx);
/// One handler for the whole firmware; a later call replaces it.
void cpxRegisterAppMessageHandler(cpxAppMessageHandlerCallback_t callback);

// Layout as the firmware's arm-none-eabi build lays out its cpx.h (GCC's AAPCS default of
// minimal-size enums, no -fshort-enums flag needed; checked by compiling the 2026.08 header):
// route 5 bytes, dataLength at 6, data at 8, 108 bytes. On x86-64 (int enums) 20 / 20 / 22 / 124.
_Static_assert(sizeof(((CPXPacket_t *)0)->data) == CPX_MAX_PAYLOAD_SIZE, "CPXPacket_t.data");
_Static_assert(__builtin_offsetof(CPXPacket_t, data) ==
                   __builtin_offsetof(CPXPacket_t, dataLength) + sizeof(uint16_t),
               "CPXPacket_t.data follows dataLength");
#if defined(__ARM_EABI__) && defined(__ARM_SIZEOF_MINIMAL_ENUM) && __ARM_SIZEOF_MINIMAL_ENUM == 1
_Static_assert(sizeof(CPXTarget_t) == 1 && sizeof(CPXFunction_t) == 1, "CPX enums: 1 byte");
_Static_assert(sizeof(CPXRouting_t) == 5, "CPXRouting_t: 5 bytes");
_Static_assert(__builtin_offsetof(CPXRouting_t, lastPacket) == 2 &&
                   __builtin_offsetof(CPXRouting_t, function) == 3 &&
                   __builtin_offsetof(CPXRouting_t, version) == 4,
               "CPXRouting_t fields");
_Static_assert(__builtin_offsetof(CPXPacket_t, dataLength) == 6, "CPXPacket_t.dataLength at 6");
_Static_assert(__builtin_offsetof(CPXPacket_t, data) == 8, "CPXPacket_t.data at 8");
_Static_assert(sizeof(CPXPacket_t) == 108, "CPXPacket_t: 108 bytes");
#elif defined(__x86_64__)
_Static_assert(sizeof(CPXRouting_t) == 20, "CPXRouting_t: 20 bytes");
_Static_assert(__builtin_offsetof(CPXPacket_t, dataLength) == 20, "CPXPacket_t.dataLength at 20");
_Static_assert(__builtin_offsetof(CPXPacket_t, data) == 22, "CPXPacket_t.data at 22");
_Static_assert(sizeof(CPXPacket_t) == 124, "CPXPacket_t: 124 bytes");
#endif

/* --- log.h --- */
typedef uint16_t logVarId_t;
logVarId_t logGetVarId(const char *group, const char *name);
static inline bool logVarIdIsValid(logVarId_t varId) {
  return varId != 0xffffu;
}
float logGetFloat(logVarId_t varid);
int logGetInt(logVarId_t varid);
unsigned int logGetUint(logVarId_t varid);

#define LOG_UINT8 1
#define LOG_UINT16 2
#define LOG_UINT32 3
#define LOG_INT8 4
#define LOG_INT16 5
#define LOG_INT32 6
#define LOG_FLOAT 7
#define LOG_GROUP 0x80

struct log_s {
  uint8_t type;
  const char *name;
  void *address;
};
#define LOG_GROUP_START(NAME) \
  static const struct log_s __logs_##NAME[] __attribute__((used)) = {{LOG_GROUP, #NAME, 0},
#define LOG_ADD(TYPE, NAME, ADDRESS) {TYPE, #NAME, (void *)(ADDRESS)},
#define LOG_GROUP_STOP(NAME) \
  { LOG_GROUP, "stop", 0 }   \
  }                          \
  ;

/* --- param.h --- */
#define PARAM_1BYTE 0x00
#define PARAM_2BYTES 0x01
#define PARAM_4BYTES 0x02
#define PARAM_TYPE_INT 0x00
#define PARAM_TYPE_FLOAT 0x04
#define PARAM_SIGNED 0x00
#define PARAM_UNSIGNED 0x08
#define PARAM_GROUP 0x80
#define PARAM_UINT8 (PARAM_1BYTE | PARAM_TYPE_INT | PARAM_UNSIGNED)
#define PARAM_UINT16 (PARAM_2BYTES | PARAM_TYPE_INT | PARAM_UNSIGNED)
#define PARAM_UINT32 (PARAM_4BYTES | PARAM_TYPE_INT | PARAM_UNSIGNED)
#define PARAM_FLOAT (PARAM_4BYTES | PARAM_TYPE_FLOAT)

struct param_s {
  uint8_t type;
  const char *name;
  void *address;
};
#define PARAM_GROUP_START(NAME) \
  static const struct param_s __params_##NAME[] __attribute__((used)) = {{PARAM_GROUP, #NAME, 0},
#define PARAM_ADD(TYPE, NAME, ADDRESS) {TYPE, #NAME, (void *)(ADDRESS)},
#define PARAM_GROUP_STOP(NAME) \
  { PARAM_GROUP, "stop", 0 }   \
  }                            \
  ;

#endif

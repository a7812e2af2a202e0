/// @file stabilizer_types.h
/// CI stand-in for src/modules/interface/stabilizer_types.h of crazyflie-firmware 2026.08
/// (commit 54f31e24): the types of setpoint_t, field for field. Since 2023 quaternion_t has no
/// timestamp, so setpoint_t is 128 bytes on the Cortex-M4 (stm32_host/port/crazyflie/src/
/// fw_layout.h checks the layout against both this file and the real header).
#ifndef SCOUT_CF_STABILIZER_TYPES_H
#define SCOUT_CF_STABILIZER_TYPES_H

#include <stdbool.h>
#include <stdint.h>

/// Attitude in Euler angles.
typedef struct attitude_s {
  uint32_t timestamp;  ///< ticks when computed
  float roll;
  float pitch;
  float yaw;
} attitude_t;

/// x, y, z vector.
struct vec3_s {
  uint32_t timestamp;  ///< ticks when computed
  float x;
  float y;
  float z;
};
typedef struct vec3_s vector_t;
typedef struct vec3_s point_t;
typedef struct vec3_s velocity_t;
typedef struct vec3_s acc_t;
typedef struct vec3_s jerk_t;

/// Orientation as a quaternion (no timestamp).
typedef struct quaternion_s {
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

/// How the controller uses one axis of a setpoint. An enum of minimal size on arm-none-eabi
/// (1 byte: the AAPCS default there), an int on x86-64.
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
  uint32_t timestamp;  ///< set by the commander

  attitude_t attitude;      ///< deg
  attitude_t attitudeRate;  ///< deg/s
  quaternion_t attitudeQuaternion;
  float thrust;
  point_t position;     ///< m
  velocity_t velocity;  ///< m/s
  acc_t acceleration;   ///< m/s^2
  jerk_t jerk;          ///< m/s^3
  bool velocity_body;   ///< true: velocity in the body frame; false: in the world frame

  setpoint_mode_t mode;
} setpoint_t;

#endif

/// @file FreeRTOS.h
/// CI stand-in for the firmware's FreeRTOS.h (vendor/FreeRTOS, with src/config/FreeRTOSConfig.h
/// and the ARM_CM4F portmacro.h of crazyflie-firmware 2026.08, commit 54f31e24): only what the
/// scout app uses, with the same names, types and values. Not on the include path of a real build.
#ifndef SCOUT_CF_FREERTOS_H
#define SCOUT_CF_FREERTOS_H

#include <stdint.h>

/// Scheduler ticks (portmacro.h: uint32_t, configUSE_16_BIT_TICKS is 0).
typedef uint32_t TickType_t;
/// Legacy name that FreeRTOSConfig.h uses (FreeRTOS.h maps it to TickType_t).
#define portTickType TickType_t
/// Ticks per second (FreeRTOSConfig.h: configTICK_RATE_HZ_RAW 1000, so 1 tick = 1 ms).
#define configTICK_RATE_HZ ((portTickType)1000)

#endif

/// @file task.h
/// CI stand-in for FreeRTOS's task.h as crazyflie-firmware 2026.08 (commit 54f31e24) pins it
/// (vendor/FreeRTOS at 3604527e): the two task functions the scout app calls.
#ifndef SCOUT_CF_TASK_H
#define SCOUT_CF_TASK_H

#include "FreeRTOS.h"

/// Blocks the calling task for xTicksToDelay ticks (1 ms each).
void vTaskDelay(const TickType_t xTicksToDelay);
/// Ticks since the scheduler started (wraps after 2^32 ticks, about 49.7 days).
TickType_t xTaskGetTickCount(void);

#endif

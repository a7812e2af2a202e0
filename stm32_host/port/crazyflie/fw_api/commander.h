/// @file commander.h
/// CI stand-in for src/modules/interface/commander.h of crazyflie-firmware 2026.08 (commit
/// 54f31e24): the setpoint priorities and the two functions the scout app calls.
#ifndef SCOUT_CF_COMMANDER_H
#define SCOUT_CF_COMMANDER_H

#include <stdbool.h>
#include <stdint.h>

#include "stabilizer_types.h"

#define COMMANDER_PRIORITY_DISABLE 0
/// The lowest non-disabled priority, whatever the source.
#define COMMANDER_PRIORITY_LOWEST 1
#define COMMANDER_PRIORITY_HIGHLEVEL 1
#define COMMANDER_PRIORITY_CRTP 2
#define COMMANDER_PRIORITY_EXTRX 3

/// Sends a setpoint at a priority (COMMANDER_PRIORITY_*). Not const: the commander writes its
/// timestamp.
void commanderSetSetpoint(setpoint_t *setpoint, int priority);
/// Drops the current setpoint to the lowest non-disabled priority so that any source can take
/// over again.
void commanderRelaxPriority(void);

#endif

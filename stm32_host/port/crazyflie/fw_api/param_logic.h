/// @file param_logic.h
/// CI stand-in for src/modules/interface/param_logic.h of crazyflie-firmware 2026.08 (commit
/// 54f31e24): the run-time access to parameters by id (the CRTP handlers are left out). The scout
/// app does not call these; they are declared so that code written against them builds the same.
#ifndef SCOUT_CF_PARAM_LOGIC_H
#define SCOUT_CF_PARAM_LOGIC_H

#include <stdbool.h>
#include <stdint.h>

/// Id of a parameter, from paramGetVarId(); `id` 0xffff is invalid (PARAM_VARID_IS_VALID).
/// Packed: 4 bytes, alignment 1.
typedef struct paramVarId_s {
  uint16_t id;     ///< index among the variables (the TOC id)
  uint16_t index;  ///< index in the table, group markers included
} __attribute__((packed)) paramVarId_t;

/// The id of parameter `name` of group `group`, or an invalid id.
paramVarId_t paramGetVarId(const char *group, const char *name);
#define PARAM_VARID_IS_VALID(varId) (varId.id != 0xffffu)

float paramGetFloat(paramVarId_t varid);
int paramGetInt(paramVarId_t varid);
unsigned int paramGetUint(paramVarId_t varid);
void paramSetInt(paramVarId_t varid, int valuei);
void paramSetFloat(paramVarId_t varid, float valuef);

#endif

/// @file debug.h
/// CI stand-in for src/utils/interface/debug.h of crazyflie-firmware 2026.08 (commit 54f31e24),
/// in its default configuration (debug output over the radio/USB console).
#ifndef SCOUT_CF_DEBUG_H
#define SCOUT_CF_DEBUG_H

#include "console.h"

// DEBUG_MODULE, defined before this header, prefixes every message ("SCOUT: ...").
#ifdef DEBUG_MODULE
#define DEBUG_FMT(fmt) DEBUG_MODULE ": " fmt
#endif
#ifndef DEBUG_FMT
#define DEBUG_FMT(fmt) fmt
#endif

/// printf to the console, with the module's prefix.
#define DEBUG_PRINT(fmt, ...) consolePrintf(DEBUG_FMT(fmt), ##__VA_ARGS__)

#endif

/// @file console.h
/// CI stand-in for src/modules/interface/console.h of crazyflie-firmware 2026.08 (commit
/// 54f31e24): the console (CRTP port 0, shown by cfclient) and consolePrintf, which is a macro
/// over eprintf, so an app object references eprintf and consolePutchar, not consolePrintf.
#ifndef SCOUT_CF_CONSOLE_H
#define SCOUT_CF_CONSOLE_H

#include <stdbool.h>

#include "eprintf.h"

/// Queues one character for the console; returns it.
int consolePutchar(int ch);
/// Queues a string for the console; returns the number of characters queued.
int consolePuts(const char *str);

/// printf to the console.
#define consolePrintf(FMT, ...) eprintf(consolePutchar, FMT, ##__VA_ARGS__)

#endif

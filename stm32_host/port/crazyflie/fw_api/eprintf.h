/// @file eprintf.h
/// CI stand-in for src/utils/interface/eprintf.h of crazyflie-firmware 2026.08 (commit 54f31e24):
/// the firmware's own printf, which writes through a putchar function.
#ifndef SCOUT_CF_EPRINTF_H
#define SCOUT_CF_EPRINTF_H

#include <stdarg.h>

/// Writes one character; returns it.
typedef int (*putc_t)(int c);

/// Formats like printf (the firmware's subset) and writes every character with putcf; returns the
/// number of characters written.
int eprintf(putc_t putcf, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/// eprintf with a va_list.
int evprintf(putc_t putcf, const char *fmt, va_list ap);

#endif

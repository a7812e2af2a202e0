/// @file semihost.h
/// ARM semihosting exit: under qemu-system-arm -semihosting-config enable=on QEMU ends with the
/// given status; on a board without a debugger the BKPT halts the core (HardFault).
#ifndef PIL_SEMIHOST_H
#define PIL_SEMIHOST_H

/// Ends the image with `code` (0 = a clean quit). Never returns.
void semihost_exit(int code) __attribute__((noreturn));

#endif

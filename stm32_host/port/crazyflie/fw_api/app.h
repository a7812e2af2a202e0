/// @file app.h
/// CI stand-in for src/modules/interface/app.h of crazyflie-firmware 2026.08 (commit 54f31e24).
#ifndef SCOUT_CF_APP_H
#define SCOUT_CF_APP_H

/// Entry point of the app task (CONFIG_APP_ENABLE); must never return. The firmware declares it
/// `void appMain();`; the prototype form is compatible and keeps -Wstrict-prototypes quiet.
void appMain(void);

#endif

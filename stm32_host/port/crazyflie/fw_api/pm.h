/// @file pm.h
/// CI stand-in for src/hal/interface/pm.h of crazyflie-firmware 2026.08 (commit 54f31e24): the
/// one power-management function the scout app calls.
#ifndef SCOUT_CF_PM_H
#define SCOUT_CF_PM_H

/// Battery voltage, V (filtered; about 3.0 .. 4.2 for the 1S LiPo).
float pmGetBatteryVoltage(void);

#endif

// Stand-in for the firmware header of the same name (see crazyflie_fw_api.h).
#include "crazyflie_fw_api.h"

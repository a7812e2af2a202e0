/// @file cpx.h
/// CI stand-in for src/modules/interface/cpx/cpx.h of crazyflie-firmware 2026.08 (commit
/// 54f31e24): routing, packets and the APP message handler. The layout (route 5 bytes on the
/// Cortex-M4, where enums are 1 byte) is checked in src/fw_layout.h.
#ifndef SCOUT_CF_CPX_H
#define SCOUT_CF_CPX_H

#include <stdbool.h>
#include <stdint.h>

#define CPX_VERSION (0)  // upstream writes (0b00)

/// Source and destination of a packet.
typedef enum {
  CPX_T_STM32 = 1,      ///< the STM32 of the Crazyflie
  CPX_T_ESP32 = 2,      ///< the ESP32 of the AI-deck
  CPX_T_WIFI_HOST = 3,  ///< a computer connected over Wi-Fi
  CPX_T_GAP8 = 4        ///< the GAP8 of the AI-deck
} CPXTarget_t;

typedef enum {
  CPX_F_SYSTEM = 1,
  CPX_F_CONSOLE = 2,
  CPX_F_CRTP = 3,
  CPX_F_WIFI_CTRL = 4,
  CPX_F_APP = 5,
  CPX_F_TEST = 0x0E,
  CPX_F_BOOTLOADER = 0x0F,
  CPX_F_LAST
} CPXFunction_t;

/// Unpacked route of a packet (the wire form is the 2-byte CPXRoutingPacked_t).
typedef struct {
  CPXTarget_t destination;
  CPXTarget_t source;
  bool lastPacket;
  CPXFunction_t function;
  uint8_t version;
} CPXRouting_t;

#define CPX_HEADER_SIZE (2)
/// The largest MTU of any CPX link (bytes, route header included).
#define CPX_MAX_PAYLOAD_SIZE 100

typedef struct {
  CPXRouting_t route;
  uint16_t dataLength;  ///< bytes used in data
  uint8_t data[CPX_MAX_PAYLOAD_SIZE];
} CPXPacket_t;

/// Called from the firmware's CPX task for every packet of function CPX_F_APP to the STM32.
typedef void (*cpxAppMessageHandlerCallback_t)(const CPXPacket_t *cpxRx);
/// One handler for the whole firmware; a later call replaces it.
void cpxRegisterAppMessageHandler(cpxAppMessageHandlerCallback_t callback);

#endif

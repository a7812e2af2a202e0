/// @file pil_msg.h
/// Processor-in-the-loop messages: what the simulator and the bare-metal firmware image
/// (port/baremetal) exchange over the emulated STM32's USART, each message one link frame
/// (scout/link.h: CPX route + data in the 0xFF / length / XOR UART frame). Both sides compile
/// this file, so the bytes are the same on the host and on the Cortex-M4.
///
/// Route: function LINK_FUNC_TEST, version 0, last packet; simulator -> firmware messages go
/// from LINK_TARGET_WIFI_HOST to LINK_TARGET_STM32, firmware -> simulator the other way. Data:
/// the type byte (pil_msg_type_t), then the fields in declaration order, little-endian, floats
/// as their IEEE-754 bit patterns (nothing is rounded; NaN and inf pass unchanged). The layout
/// of every message is in docs/sim.md, "Processor in the loop".
#ifndef EXPLORE_PIL_MSG_H
#define EXPLORE_PIL_MSG_H

#include <stdbool.h>
#include <stdint.h>

#include "explore/explore.h"
#include "explore/target_link.h"
#include "explore/target_map.h"
#include "scout/link.h"
#include "scout/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Protocol version, carried by PIL_MSG_HELLO; the simulator refuses another one.
#define PIL_MSG_VERSION 1u
/// GAP8 UART bytes carried by one PIL_MSG_LINK (98 data bytes - type - time).
#define PIL_LINK_MAX_BYTES (LINK_MAX_DATA - 5u)
/// Mission commands (the values of scout_lcm::mission_t).
#define PIL_MISSION_START 1u
#define PIL_MISSION_QUIT 2u

/// Exit statuses of the image (QEMU's status, through semihosting SYS_EXIT_EXTENDED).
#define PIL_EXIT_OK 0          ///< a QUIT mission message: a clean end
#define PIL_EXIT_MAIN 1        ///< main() returned otherwise (cannot happen today)
#define PIL_EXIT_HARDFAULT 90  ///< HardFault
#define PIL_EXIT_FAULT 91      ///< NMI, MemManage, BusFault or UsageFault
#define PIL_EXIT_IRQ 92        ///< an exception or interrupt that is never enabled

/// First data byte of every PIL frame. 0x1x: simulator -> firmware, 0x2x: firmware -> simulator.
typedef enum pil_msg_type {
  PIL_MSG_MISSION = 0x10,     ///< start (configure) or quit; answered by PIL_MSG_ACK (start only)
  PIL_MSG_TOF = 0x11,         ///< the latest Multi-ranger reading
  PIL_MSG_STATE = 0x12,       ///< the latest state estimate and battery voltage
  PIL_MSG_CLOCK = 0x13,       ///< one firmware step (the tick); answered by PIL_MSG_SETPOINT
  PIL_MSG_LINK = 0x14,        ///< GAP8 UART bytes that reached the STM32 by time_ms
  PIL_MSG_REPORT = 0x15,      ///< asks for the targets and counters (PIL_MSG_TARGET.. REPORT_END)
  PIL_MSG_HELLO = 0x20,       ///< the firmware is up, its USART receives
  PIL_MSG_ACK = 0x21,         ///< mission start acknowledged (or refused: mode EMERGENCY)
  PIL_MSG_SETPOINT = 0x22,    ///< the output of one step
  PIL_MSG_TARGET = 0x23,      ///< one target of the map (report)
  PIL_MSG_LINK_STATS = 0x24,  ///< GAP8 link counters (report)
  PIL_MSG_MAP_STATS = 0x25,   ///< target-map counters and clock (report)
  PIL_MSG_REPORT_END = 0x26,  ///< exploration counters; the last frame of a report
  PIL_MSG_ERROR = 0x27,       ///< a frame the firmware could not use (it answers nothing else)
} pil_msg_type_t;

typedef struct pil_mission {
  uint8_t command;          ///< PIL_MISSION_START or PIL_MISSION_QUIT
  int32_t mission_id;       ///< echoed in every answer
  uint8_t policy;           ///< explore_policy_id_t, 0..EXPLORE_POLICY_COUNT-1
  float speed_mps;          ///< checked by explore_config_check on the firmware
  uint32_t seed;            ///< the policy's PRNG seed
  float mission_time_s;     ///< checked by explore_config_check on the firmware
  uint32_t step_period_ms;  ///< 0 = the library's default, else 1..60000
} pil_mission_t;

/// Raw Multi-ranger reading as the deck driver delivers it; the firmware derives ages and the
/// frozen-driver rule itself at each step.
typedef struct pil_tof {
  uint16_t range_mm[EXPLORE_TOF_COUNT];    ///< mm, EXPLORE_RANGE_NO_READING = none (any value)
  uint8_t status[EXPLORE_TOF_COUNT];       ///< VL53L1x range status (any value)
  int32_t measured_ms[EXPLORE_TOF_COUNT];  ///< mission ms of the measurement (any value)
  /// The message decoded whole (a reading counts from now on); false: a damaged message whose
  /// decoded part replaced the fields anyway, as in the host node (stm32_node.cpp, on_tof).
  bool decoded;
} pil_tof_t;

typedef struct pil_state {
  int32_t time_ms;  ///< mission ms (any value)
  float x, y, z;    ///< world frame, m
  float yaw_deg;    ///< deg, counter-clockwise positive
  float vx, vy;     ///< world frame, m/s
  float battery_v;  ///< V
} pil_state_t;

typedef struct pil_clock {
  int32_t step;     ///< firmware step index, >= 0
  int32_t time_ms;  ///< mission ms of this step, >= 0
} pil_clock_t;

typedef struct pil_link {
  int32_t time_ms;  ///< mission ms at which the last byte reached the STM32 (any value)
  uint8_t length;   ///< bytes used, 0..PIL_LINK_MAX_BYTES
  uint8_t data[PIL_LINK_MAX_BYTES];
} pil_link_t;

typedef struct pil_hello {
  uint8_t version;  ///< PIL_MSG_VERSION (any value on the wire: the simulator checks it)
} pil_hello_t;

typedef struct pil_ack {
  int32_t mission_id;  ///< the mission acknowledged
  uint8_t mode;        ///< EXPLORE_MODE_IDLE (started) or EXPLORE_MODE_EMERGENCY (refused)
} pil_ack_t;

typedef struct pil_setpoint {
  int32_t step;          ///< the clock step answered, >= 0
  int32_t time_ms;       ///< its time, >= 0
  float vx, vy;          ///< body frame, m/s
  float yaw_rate_dps;    ///< deg/s, counter-clockwise positive
  float z_m;             ///< absolute height, m
  uint8_t mode;          ///< explore_mode_t, < EXPLORE_MODE_COUNT
  uint8_t policy_state;  ///< the active policy's state
  bool motors_on;
  int32_t mission_id;    ///< the mission running
  uint32_t map_changes;  ///< target_map created + merged + map_full so far: a change asks for a
                         ///< report
} pil_setpoint_t;

typedef struct pil_target {
  uint8_t index;  ///< 0..count-1
  uint8_t count;  ///< targets in the map, 1..TARGET_MAP_MAX_TARGETS
  target_map_target_t target;
} pil_target_t;

typedef struct pil_link_stats {
  link_decoder_stats_t decoder;     ///< the firmware's GAP8 frame decoder
  target_link_counters_t counters;  ///< packet dispatch
  uint32_t chunks;                  ///< PIL_MSG_LINK messages fed
  uint32_t bytes;                   ///< GAP8 bytes fed
  bool gap8_stale;                  ///< target_link_gap8_stale at the latest step
  uint32_t gap8_stale_events;       ///< times a GAP8 heard from went stale
} pil_link_stats_t;

typedef struct pil_map_stats {
  target_map_counters_t counters;
  bool clock_valid;          ///< a GAP8 clock offset is known
  uint32_t clock_offset_ms;  ///< STM32 - GAP8 time, ms (modulo 2^32)
  uint8_t target_count;      ///< 0..TARGET_MAP_MAX_TARGETS
} pil_map_stats_t;

typedef struct pil_report_end {
  explore_counters_t counters;  ///< the exploration library's counters
  uint8_t mode;                 ///< explore_mode_t, < EXPLORE_MODE_COUNT
} pil_report_end_t;

typedef struct pil_error {
  int32_t status;  ///< scout_status_t of the rejection (< 0)
  uint8_t type;    ///< first data byte of the rejected frame (0 when it had none)
} pil_error_t;

/// One message of either direction; `type` selects the member.
typedef struct pil_msg {
  pil_msg_type_t type;
  union {
    pil_mission_t mission;
    pil_tof_t tof;
    pil_state_t state;
    pil_clock_t clock;
    pil_link_t link;
    pil_hello_t hello;
    pil_ack_t ack;
    pil_setpoint_t setpoint;
    pil_target_t target;
    pil_link_stats_t link_stats;
    pil_map_stats_t map_stats;
    pil_report_end_t report_end;
    pil_error_t error;
  } u;
} pil_msg_t;

/// True for the types the simulator sends (0x10..0x15), false for the firmware's.
bool pil_msg_to_firmware(pil_msg_type_t type);

/// Short name of a type ("clock", "setpoint", ...); "unknown" for anything else.
const char *pil_msg_type_name(int type);

/// msg -> packet (route of its direction, type byte, fields). SCOUT_ERR_ARG for NULL,
/// SCOUT_ERR_FORMAT for an unknown type, SCOUT_ERR_RANGE for a field out of its documented range
/// (nothing is clamped); *pkt is written only on SCOUT_OK.
scout_status_t pil_msg_encode(const pil_msg_t *msg, link_packet_t *pkt);

/// packet -> msg. Checks function and version (SCOUT_ERR_VERSION), the route of the type's
/// direction, the type and the exact length (SCOUT_ERR_FORMAT) and every field range
/// (SCOUT_ERR_RANGE); *msg is written only on SCOUT_OK. NULL gives SCOUT_ERR_ARG.
scout_status_t pil_msg_decode(const link_packet_t *pkt, pil_msg_t *msg);

/// msg -> one UART frame in out[cap] (LINK_FRAME_MAX is always enough); *written its length.
scout_status_t pil_msg_frame(const pil_msg_t *msg, uint8_t *out, size_t cap, size_t *written);

#ifdef __cplusplus
}
#endif
#endif

/// @file qemu_node.hpp
/// Processor in the loop: the STM32 node's role (stm32_node.hpp) played by the bare-metal
/// firmware image (stm32_host/port/baremetal) on an emulated STM32F405. The node spawns
///   qemu-system-arm -M netduinoplus2 -nographic -monitor none -serial stdio
///                   -semihosting-config enable=on,target=native -kernel IMAGE
/// with the emulated USART1 on a socket pair, and bridges LCM and the serial bytes: each LCM
/// message the host node would take (mission, ToF, state, clock, GAP8 link bytes) becomes one
/// PIL message (explore/pil_msg.h) in a link frame, and each clock step blocks for the
/// firmware's setpoint, which it publishes like the host node. The GAP8's bytes reach the
/// firmware at the step at which the host node would have fed them (the bridge holds the chunks
/// still on the wire). Lockstep: the emulated firmware runs only on the bytes it is given, so
/// the same seed flies the same trajectory. docs/sim.md, "Processor in the loop".
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "sim/explore_api.hpp"
#include "explore/pil_msg.h"
#include "scout_lcm/link_bytes_t.hpp"
#include "scout_lcm/setpoint_t.hpp"
#include "scout_lcm/state_t.hpp"
#include "scout_lcm/tof_t.hpp"
#include "sim/bus.hpp"
#include "sim/firmware_view.hpp"
#include "sim/stm32_node.hpp"

namespace sim {

struct QemuConfig {
  std::string image;                       ///< the firmware image (.elf)
  std::string binary = "qemu-system-arm";  ///< found on PATH unless it has a '/'
  int start_timeout_ms = 5000;             ///< longest wait for the firmware's HELLO, ms
  int reply_timeout_ms = 2000;             ///< longest wait for any answer, ms (a stall)
};

/// The bridge failed: QEMU or the image missing, QEMU exited or stalled, bad bytes from it.
class QemuError : public LinkError {
 public:
  using LinkError::LinkError;
};

class FlightNode;
struct FlightContext;

/// The firmware node of a flight under QEMU (flight_add_nodes with cfg.qemu_image set): a
/// QemuNode on ctx.bus, also ctx.stm32; at finish it reports and quits. Throws QemuError.
std::unique_ptr<FlightNode> make_qemu_node(FlightContext &ctx);

/// The default image of this build (the host build's nested stm32 build), "" when none is.
const char *qemu_default_image();

class QemuNode : public FirmwareView {
 public:
  /// Starts QEMU on cfg.image and waits for the firmware's HELLO; subscribes to the link
  /// channels on `lcm` (which must outlive the node). Throws QemuError.
  QemuNode(lcm::LCM &lcm, const QemuConfig &cfg);
  ~QemuNode() override;
  QemuNode(const QemuNode &) = delete;
  QemuNode &operator=(const QemuNode &) = delete;

  /// Setpoints (and mission acknowledgements) published so far.
  uint64_t published() const { return published_; }
  int64_t steps() const { return steps_; }
  bool running() const { return running_; }
  /// The first failure inside an LCM handler ("" when none); the node answers nothing after it.
  const std::string &error() const { return error_; }
  /// Asks the firmware for its targets and counters now (blocks). Throws QemuError.
  void report();
  /// Ends the image (QUIT) and waits for QEMU's exit; its status, or -1 while it runs.
  int quit();

  std::vector<target_map_target_t> targets() const override;
  Stm32LinkStats link_stats() const override;
  const target_map_t &target_map() const override { return map_; }
  const explore_t &explore() const override { return ex_; }

 private:
  struct Proc;  // the QEMU process and its serial socket
  void on_mission(const void *data, int size);
  void on_tof(const void *data, int size);
  void on_state(const void *data, int size);
  void on_clock(const void *data, int size);
  void on_link(const void *data, int size);
  void start_mission(const scout_lcm::mission_t &m);
  void step(int64_t step, int32_t time_ms);
  void send_link(const scout_lcm::link_bytes_t &m);
  void send(const pil_msg_t &msg);
  /// The next message from the firmware (a PIL_MSG_ERROR throws). Throws QemuError.
  pil_msg_t receive(const char *waiting_for);
  void take_report(const pil_msg_t &first);
  void publish(const scout_lcm::setpoint_t &sp);
  void fail(const std::exception &e);

  lcm::LCM &lcm_;
  QemuConfig cfg_;
  std::unique_ptr<Proc> proc_;
  std::vector<lcm_subscription_t *> subs_;
  link_decoder_t dec_{};
  std::vector<uint8_t> rx_;  ///< bytes read from QEMU, not decoded yet
  size_t rx_pos_ = 0;
  scout_lcm::tof_t tof_{};
  scout_lcm::state_t state_{};
  bool running_ = false;
  int32_t mission_id_ = 0;
  int64_t steps_ = 0;
  uint64_t published_ = 0;
  std::string error_;
  std::vector<uint8_t> buf_;
  /// The GAP8 link as the host node keeps it: chunks still on the wire, the latest step time.
  std::deque<scout_lcm::link_bytes_t> in_flight_;
  int32_t clock_ms_ = -1;
  uint64_t link_chunks_ = 0, link_bytes_ = 0, link_bad_chunks_ = 0;
  /// The firmware's state as it last reported it.
  explore_t ex_{};
  target_map_t map_{};
  target_link_t link_{};
  bool gap8_stale_ = true;
  uint32_t gap8_stale_events_ = 0;
  uint32_t map_changes_ = 0;  ///< pil_setpoint_t.map_changes of the last report
};

}  // namespace sim
